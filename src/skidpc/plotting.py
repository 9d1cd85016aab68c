"""Pictures of a result (matplotlib): profile with speeds, slip, rut depth curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .results import RunResult
from .trail import profile
from .units import label

FORMATS = (".png", ".svg", ".pdf")


def plot_result(
    result: RunResult,
    out: Path,
    rut_curves: list[np.ndarray] | None = None,
    rut_limits: list[float] | None = None,
) -> None:
    """Draw the elevation profile with loaded and unloaded speeds, slip per segment and,
    when given, rut depth against round trips per segment with its limit; write ``out``.

    matplotlib is imported here, not with the module: it takes a while to load."""
    import matplotlib

    matplotlib.use("Agg")  # files only; never a window
    import matplotlib.pyplot as plt

    u = result.units
    segs = result.segments
    panels = 3 if rut_curves else 2
    fig, axes = plt.subplots(panels, 1, figsize=(9, 3.2 * panels), constrained_layout=True)
    ax = axes[0]
    trail_unit = label("trail_length", u)
    if segs:
        p = profile([s.distance for s in segs], [s.slope for s in segs])
        ax.plot(p.horizontal, p.elevation, color="saddlebrown", lw=2, label="trail")
        ax.set_xlabel(f"horizontal distance from the loading point ({trail_unit})")
        ax.set_ylabel(f"elevation ({trail_unit})")
        speed_ax = ax.twinx()
        edges = p.horizontal
        loaded = [s.loaded.speed for s in segs]
        unloaded = [s.unloaded.speed for s in segs]
        speed_ax.stairs(
            loaded, edges, baseline=None, color="tab:blue", lw=1.5, label="speed loaded"
        )
        speed_ax.stairs(
            unloaded,
            edges,
            baseline=None,
            color="tab:orange",
            lw=1.5,
            ls="--",
            label="speed unloaded",
        )
        speed_ax.set_ylabel(f"speed ({label('speed', u)})")
        speed_ax.set_ylim(bottom=0)
        lines = ax.get_legend_handles_labels()
        more = speed_ax.get_legend_handles_labels()
        ax.legend(lines[0] + more[0], lines[1] + more[1], loc="best", fontsize="small")
    ax.set_title(result.title or result.vehicle_kind)
    ax = axes[1]
    idx = np.arange(1, len(segs) + 1)
    ax.bar(idx - 0.2, [s.loaded.slip * 100 for s in segs], width=0.4, label="loaded")
    ax.bar(idx + 0.2, [s.unloaded.slip * 100 for s in segs], width=0.4, label="unloaded")
    ax.set_xticks(idx)
    ax.set_xlabel("segment")
    ax.set_ylabel("slip (%)")
    ax.legend(fontsize="small")
    if rut_curves:
        ax = axes[2]
        unit = label("machine_length", u)
        for j, curve in enumerate(rut_curves, start=1):
            (line,) = ax.plot(np.arange(1, curve.size + 1), curve, label=f"segment {j}")
            if rut_limits:
                ax.axhline(rut_limits[j - 1], color=line.get_color(), ls=":", lw=1)
        ax.set_xlabel("round trips")
        ax.set_ylabel(f"rut depth ({unit})")
        ax.set_title("Rut depth (Wronski and Humphreys 1994); dotted: limit", fontsize="medium")
        ax.legend(fontsize="small", ncol=2)
    fig.savefig(out)
    plt.close(fig)


# --------------------------------------------------------------------------- uncertainty
from typing import TYPE_CHECKING, Any  # noqa: E402  (this section's own)

if TYPE_CHECKING:  # pragma: no cover
    from .uncertainty import MonteCarloResult, SensitivityResult


def _distribution_panels(axes: Any, values: np.ndarray, name: str, unit: str) -> None:
    """A histogram and the cumulative curve of ``values`` with p5, p50 and p95 marked."""
    hist, cum = axes
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        hist.set_title(f"{name}: no successful draw", fontsize="medium")
        return
    marks = np.percentile(finite, [5, 50, 95])
    hist.hist(finite, bins=min(60, max(10, finite.size // 50)), color="tab:blue", alpha=0.75)
    x = np.sort(finite)
    cum.plot(x, np.arange(1, x.size + 1) / x.size, color="tab:blue")
    for ax in axes:
        for q, m in zip(("p5", "p50", "p95"), marks, strict=True):
            ax.axvline(m, color="black", ls=":" if q != "p50" else "--", lw=1)
            ax.annotate(q, (m, 1.0), xycoords=("data", "axes fraction"), fontsize="small")
        ax.set_xlabel(f"{name} ({unit})")
    hist.set_ylabel("draws")
    cum.set_ylabel("share of draws ≤ x")


def plot_mc(result: MonteCarloResult, out: Path) -> None:
    """A Monte Carlo result: histograms and cumulative curves of production and cost per
    unit (successful draws) with p5/p50/p95 marked, and the failure probability per
    segment along the trail profile; write ``out`` (.png, .svg or .pdf)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .uncertainty.montecarlo import summary_label

    fig, axes = plt.subplots(3, 2, figsize=(11, 10), constrained_layout=True)
    ok = result.outcome.ok
    for row, name in enumerate(("production_mbf_per_hour", "cost_per_mbf")):
        title, unit, _ = summary_label(name, result.units)
        _distribution_panels(axes[row], result.outcome.summary[name][ok], title, unit)
    gs = axes[2, 0].get_gridspec()
    for ax in axes[2]:
        ax.remove()
    ax = fig.add_subplot(gs[2, :])
    segs = result.segments
    u = result.units
    p = profile([s.distance for s in segs], [s.slope for s in segs])
    ax.plot(p.horizontal, p.elevation, color="saddlebrown", lw=2, label="trail (central)")
    ax.set_xlabel(f"horizontal distance from the loading point ({label('trail_length', u)})")
    ax.set_ylabel(f"elevation ({label('trail_length', u)})")
    share = ax.twinx()
    share.stairs(
        [s.failure_probability * 100 for s in segs], p.horizontal, fill=True, alpha=0.3,
        color="tab:red", label="failure probability",
    )  # fmt: skip
    share.set_ylabel("draws failing on the segment (%)")
    share.set_ylim(bottom=0)
    ax.set_title(
        f"{result.title}: {result.draws:,} draws, failure probability "
        f"{result.failure_probability:.1%}",
        fontsize="medium",
    )
    fig.savefig(out)
    plt.close(fig)


def plot_sensitivity(result: SensitivityResult, out: Path) -> None:
    """A sensitivity result: a tornado (``oat``: the output at each input's p5 and p95
    around the central value) or bars of the indices (Sobol S1 and ST with their
    confidence intervals; Morris μ* with σ); write ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(reversed(result.inputs))  # the most important on top
    names = [r.input for r in rows]
    y = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(9, 1.2 + 0.45 * max(1, len(rows))), constrained_layout=True)

    def get(key: str) -> np.ndarray:
        return np.array([np.nan if r.indices[key] is None else r.indices[key] for r in rows])

    if result.method == "oat":
        base = np.nan if result.base is None else result.base
        for key, color in (("output_low", "tab:blue"), ("output_high", "tab:orange")):
            ax.barh(
                y,
                get(key) - base,
                left=base,
                color=color,
                label=f"input at {key[7:]} (p{5 if key.endswith('low') else 95})",
            )
        ax.axvline(base, color="black", lw=1)
        ax.set_xlabel(f"{result.output} (central {base:.4g})")
    elif result.method == "sobol":
        ax.barh(y - 0.2, get("S1"), height=0.4, xerr=get("S1_conf"), label="first order S1")
        ax.barh(y + 0.2, get("ST"), height=0.4, xerr=get("ST_conf"), label="total ST")
        ax.set_xlabel(f"Sobol index of {result.output} (95 % confidence)")
    else:
        ax.barh(y, get("mu_star"), xerr=get("mu_star_conf"), label="μ*")
        ax.plot(get("sigma"), y, "o", color="black", label="σ")
        ax.set_xlabel(f"Morris elementary effects on {result.output} (per unit of quantile)")
    ax.set_yticks(y, names)
    ax.legend(fontsize="small")
    ax.set_title(f"{result.title}: sensitivity ({result.method})", fontsize="medium")
    fig.savefig(out)
    plt.close(fig)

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

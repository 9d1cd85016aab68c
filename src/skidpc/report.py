"""Text renderings of a result: the SkidPC results grid, summary, rut table (rich)."""

from __future__ import annotations

from collections.abc import Sequence
from itertools import repeat
from operator import itemgetter
from typing import TYPE_CHECKING, Any

from rich.console import Console, Group
from rich.table import Table
from rich.text import Text

from . import writers
from .models.rut import MAX_ROUND_TRIPS
from .precision import RUT_DEPTH_DECIMALS, sensitivity_text, wood_decimals
from .results import MaxLoad, RunResult, TrackedDirection
from .travel import SIGN_CONVENTION
from .units import UnitSystem, label
from .writers import Diagnostics, TextTable, diagnostic_text

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from .compare import Comparison
    from .sale_unit import SaleUnitResult

#: The grid's rows per direction: (field, quantity, unit kind, decimals shown). Decimals
#: are what a planner reads (speeds, stresses and lengths to 0.1, slip in % to 0.1);
#: forces are :data:`FORCE_DECIMALS`. Values keep full precision (JSON, CSV, workbook
#: cells, the page's hover); slip is given in percent.
_MOTION_ROWS: list[tuple[str, str, str, int]] = [
    ("speed", "Speed", "speed", 1),
    ("slip", "Slip", "percent", 1),
]  # every machine's, wheeled or tracked; then each family's own
WHEELED_DIRECTION_ROWS: list[tuple[str, str, str, int]] = [
    *_MOTION_ROWS,
    ("front_load", "Front axle load", "force", 0),
    ("rear_load", "Rear axle load", "force", 0),
    ("contact_stress_front", "Mean contact stress, front", "pressure", 1),
    ("contact_stress_rear", "Mean contact stress, rear", "pressure", 1),
]
TRACKED_DIRECTION_ROWS: list[tuple[str, str, str, int]] = [
    *_MOTION_ROWS,
    ("resultant_location", "Resultant location", "machine_length", 1),
    ("contact_length", "Track contact length", "machine_length", 1),
    ("max_pressure", "Maximum track pressure", "pressure", 1),
]
#: Forces to the nearest 10 lb (``-1``: tens) or 0.1 kN.
FORCE_DECIMALS: dict[UnitSystem, int] = {"us": -1, "si": 1}
#: SkidPC 2000's lowest slip (its search starts at 0.09000001 and first tries
#: 0.09100001): a slip at this floor says "below 9.1 %", not "9.1 %".
SLIP_FLOOR = 0.09100001


def fmt(value: float | None, decimals: int) -> str:
    """``value`` with ``decimals`` decimals; negative decimals round to tens (``-1``)."""
    if value is None:
        return "—"
    if decimals < 0:
        return f"{round(value, decimals):,.0f}"
    return f"{value:,.{decimals}f}"


def fmt_all(values: list[float | None], decimals: int) -> list[str]:
    """:func:`fmt` of each of ``values`` (a column of 10,000 segments formatted by
    ``map``, without a Python frame a value, when none is None)."""
    if None in values:
        return [fmt(v, decimals) for v in values]
    if decimals < 0:
        return _rounded_to_tens(values, decimals)  # type: ignore[arg-type]
    # below 999 no value has a thousands separator, rounded or not (and without asking
    # for one, format is quicker)
    grouped = "" if values and max(map(abs, values)) < 999 else ","  # type: ignore[arg-type]
    return list(map(format, values, repeat(f"{grouped}.{decimals}f")))


def _rounded_to_tens(values: list[float], decimals: int) -> list[str]:
    """``format(round(v, decimals), ",.0f")`` of each value (``decimals`` < 0), the
    rounding done on the array and checked exactly: NumPy's ``round`` (scaled, rounded
    half to even, scaled back) is Python's correctly rounded one wherever the value is
    less than half a step from it (the difference of two so close floats is exact), and
    where it is half a step, when it is an even multiple; the rest (and zeros, whose sign
    the integers lose) is rounded by Python. Then the integers are formatted, quicker
    than floats."""
    import numpy as np

    x = np.asarray(values, dtype=float)
    step = 10.0**-decimals
    if not (np.isfinite(x).all() and np.abs(x).max(initial=0.0) < 2.0**52):
        return list(map(format, map(round, values, repeat(decimals)), repeat(",.0f")))
    c = np.round(x, decimals)
    d = np.abs(x - c)
    exact = (d < step / 2) | ((d == step / 2) & (np.fmod(c, 2 * step) == 0))
    texts = list(map(format, c.astype(np.int64).tolist(), repeat(",")))
    for i in np.flatnonzero(~exact | (c == 0)).tolist():
        texts[i] = format(round(values[i], decimals), ",.0f")
    return texts


def at_slip_floor(slip: float | None) -> bool:
    """True when a slip (a fraction) is the model's floor, SkidPC 2000's 9.1 %."""
    return slip is not None and abs(slip - SLIP_FLOOR) < 1e-7


def slip_floor_note(result: RunResult) -> str | None:
    """The note shown under a grid whose slip is at the model's floor on some segment."""
    where = []
    rows = [vars(s) for s in result.segments]
    for direction in ("loaded", "unloaded"):
        at_floor = map(at_slip_floor, [vars(r[direction])["slip"] for r in rows])
        segs = [r["index"] for r, floor in zip(rows, at_floor, strict=True) if floor]
        if segs:
            where.append(f"{direction} on segment{'s' if len(segs) > 1 else ''} {_list(segs)}")
    if not where:
        return None
    return (
        f"Slip 9.1 % ({'; '.join(where)}) is the model's floor (SkidPC 2000's slip search "
        "starts there): read it as 9.1 % or less."
    )


#: The warning of a segment whose rut limit comes before the required round trips.
RUT_SHORT = "rut_limit_before_required_trips"


def rut_short_segments(result: RunResult) -> set[int]:
    """Segments whose rut limit is reached before the trail's required round trips."""
    return {d.segment for d in result.diagnostics if d.code == RUT_SHORT and d.segment}


#: A list of segments is shortened past this many runs (the note of a 10,000-segment trail
#: named every one: 20,000 numbers in a table).
LISTED_RUNS = 12


def _list(items: list[int]) -> str:
    """Segment numbers (ascending) as runs: ``1–3, 5, 7–9``; past :data:`LISTED_RUNS` runs,
    the first ten, ``…``, the last, and how many segments in all."""
    runs: list[list[int]] = []
    for i in items:
        if runs and i == runs[-1][1] + 1:
            runs[-1][1] = i
        else:
            runs.append([i, i])
    text = [f"{a:,}" if a == b else f"{a:,}{'–' if b > a + 1 else ', '}{b:,}" for a, b in runs]
    if len(runs) <= LISTED_RUNS:
        return ", ".join(text)
    return f"{', '.join(text[:10])}, …, {text[-1]} ({len(items):,} segments)"


def grid_rows(result: RunResult) -> list[tuple[str, str, list[float | None], int]]:
    """The results grid as (quantity, unit, values per segment, decimals) rows."""
    u: UnitSystem = result.units
    segs = result.segments
    rows: list[tuple[str, str, list[float | None], int]] = [
        ("Distance", label("trail_length", u), [s.distance for s in segs], 1),
        ("Slope", "%", [s.slope for s in segs], 1),
        ("Cone index", label("pressure", u), [s.cone_index for s in segs], 1),
    ]
    tracked = bool(segs) and isinstance(segs[0].loaded, TrackedDirection)
    table = TRACKED_DIRECTION_ROWS if tracked else WHEELED_DIRECTION_ROWS
    force = FORCE_DECIMALS[u]
    rows_of = [vars(s) for s in segs]  # the fields' values, read as dicts (quicker)
    for direction in ("loaded", "unloaded"):
        sides = [vars(r[direction]) for r in rows_of]
        for attr, name, kind, dec in table:
            values = list(map(itemgetter(attr), sides))
            if attr == "slip":
                values = [None if v is None else 100 * v for v in values]
            rows.append(
                (
                    f"{name} ({direction})",
                    label(kind, u),
                    values,
                    force if kind == "force" else dec,
                )
            )
    rows += [
        ("Log normal force", label("force", u), [s.log_normal_force for s in segs], force),
        ("Log tangential force", label("force", u), [s.log_tangential_force for s in segs], force),
        ("Winch tension", label("force", u), [s.winch_tension for s in segs], force),
    ]
    return rows


def summary_rows(result: RunResult) -> list[tuple[str, str, float | None, int]]:
    """The production summary: turn weight and time, then production and cost per unit
    of volume; m³ first in SI, last in US; a volume unit without its log weight in the
    scenario (a null production) is left out."""
    s = result.summary
    if s is None:
        return []
    m3 = [
        ("Production", "m³/hr", s.production_m3_per_hour, 2),
        ("Cost", "$/m³", s.cost_per_m3, 2),
    ]
    us = [
        ("Production", "MBF/hr", s.production_mbf_per_hour, 2),
        ("Production", "CCF/hr", s.production_ccf_per_hour, 2),
        ("Cost", "$/MBF", s.cost_per_mbf, 2),
        ("Cost", "$/CCF", s.cost_per_ccf, 2),
    ]
    volume = m3 + us if result.units == "si" else us + m3
    return [
        ("Turn weight", label("mass", result.units), s.turn_weight, 0),
        ("Turn time", "min", s.turn_time, 1),
        *(row for row in volume if row[2] is not None),
    ]


def render(result: RunResult, source: str = "", travel: str | None = None) -> Group:
    """The results grid, production summary, rut table and diagnostics for a console;
    under the grid, the travel check (``travel``, :func:`skidpc.travel.travel_line`) and
    the slopes' sign convention."""
    title = result.title or source
    parts: list[Any] = []
    grid = TextTable(
        title,
        [("Quantity", "left"), ("Unit", "left")]
        + [(f"Seg {s.index}", "right") for s in result.segments],
        key_columns=2,
        subtitle=f"{result.vehicle_kind}, {result.units.upper()} units",
    )
    for name, unit, values, dec in grid_rows(result):
        grid.add_row(name, unit, *fmt_all(values, dec))
    if result.segments:
        parts.append(grid)
        if travel is not None:
            parts.append(Text(travel))
        parts.append(Text(SIGN_CONVENTION, style="dim"))
        note = slip_floor_note(result)
        if note:
            parts.append(Text(note, style="dim"))
    if result.summary is not None:
        summary = Table(title="Production summary", title_justify="left")
        summary.add_column("Quantity")
        summary.add_column("Unit")
        summary.add_column("Value", justify="right")
        for name, unit, value, dec in summary_rows(result):
            summary.add_row(name, unit, fmt(value, dec))
        parts.append(summary)
    if result.rut is not None:
        end = f"End rut depth ({label('machine_length', result.units)})"
        rut = TextTable(
            "Rut depth (Wronski and Humphreys 1994)",
            [("Segment", "right"), ("Round trips to limit", "right"), (end, "right")],
        )
        short = rut_short_segments(result)
        depths = fmt_all([r.end_rut_depth for r in result.rut], 2)
        for r, depth in zip(result.rut, depths, strict=True):
            trips = f"> {r.passes}" if r.passes_exceed_limit else str(r.passes)
            style = "bold red" if r.index in short else ""
            rut.add_row(str(r.index), trips, depth, style=style)
        parts.append(rut)
    diagnostics = writers.grouped(result.diagnostics)
    if len(diagnostics) > writers.FAST_DIAGNOSTICS:
        parts.append(Diagnostics(diagnostics))
    else:
        parts += [diagnostic_text(d) for d in diagnostics]
    if result.ok:
        parts.append(Text("OK", style="green"))
    return Group(*parts)


def print_result(
    result: RunResult, console: Console, source: str = "", travel: str | None = None
) -> None:
    writers.print_all(console, render(result, source, travel).renderables)


def rut_table_trips(step: int, round_trips: int = MAX_ROUND_TRIPS) -> list[int]:
    """Round trips shown in the rut-curve table: every ``step`` (0: about 20 rows), plus
    the first and the last."""
    every = step or max(1, round_trips // 20)
    return sorted({1, *range(every, round_trips + 1, every), round_trips})


def rut_curve_table(
    result: RunResult, curves: Sequence[np.ndarray], title: str, step: int = 0
) -> TextTable:
    """Rut depth after each round trip per segment, and the round trips to each limit."""
    assert result.rut is not None
    unit = label("machine_length", result.units)
    table = TextTable(
        f"Rut depth after each round trip ({unit}) — {title}",
        [("Round trip", "right")] + [(f"Seg {r.index}", "right") for r in result.rut],
    )
    import numpy as np

    trips = rut_table_trips(step)
    rows = np.asarray(curves).reshape(len(curves), -1)[:, [m - 1 for m in trips]].T.tolist()
    spec = f".{RUT_DEPTH_DECIMALS}f"
    for m, depths in zip(trips, rows, strict=True):  # round trip m, every segment
        table.add_row(str(m), *map(format, depths, repeat(spec)))
    to_limit = [f"> {r.passes}" if r.passes_exceed_limit else str(r.passes) for r in result.rut]
    table.add_row("trips to limit", *to_limit, style="bold")
    return table


def comparison_table(comparison: Comparison, title: str) -> Table:
    """Machines side by side, one column each: first what each was run with (hourly cost
    and turn weight, ``est.`` for a catalogue estimate), then the results, the best value
    of a row marked ``*``; a rut limit not reached is ``> 500``."""
    table = Table(
        title=f"{title}: machines compared (* best)",
        title_justify="left",
        caption=comparison.winner,
        caption_justify="left",
    )
    table.add_column("Quantity")
    table.add_column("Unit")
    for name in comparison.machines:
        table.add_column(name, justify="right")
    if comparison.settings:
        weight = label("weight", comparison.trails[0].scenario.units)
        for attr, quantity, unit, dec in (
            ("operating_cost", "Operating cost", "$/hr", 2),
            ("turn_weight", "Turn weight", weight, 0),
        ):
            cells = []
            for s in comparison.settings:
                v = getattr(s, attr)
                est = " est." if s.origin.get(attr) == "catalogue estimate" else ""
                cells.append(f"{fmt(v, dec)}{est}")
            table.add_row(quantity, unit, *cells, style="dim")
    for row in comparison.rows:
        dec = 0 if row.unit == "trips" else 2 if row.unit[0] == "$" or "/hr" in row.unit else 1
        marked: list[Text | str] = []
        for i in range(len(row.values)):
            text = row.text(i, dec)
            marked.append(Text(f"{text} *", style="bold green") if i in row.best else text)
        table.add_row(row.quantity, row.unit, *marked)
    return table


def sale_unit_table(unit: SaleUnitResult, title: str) -> Table:
    """Each trail of a sale unit, then the unit's volume-weighted totals."""
    from .units import VOLUME_LABELS

    vu = VOLUME_LABELS[unit.volume_unit]
    table = Table(title=f"Sale unit: {title}", title_justify="left")
    for col in ("Trail", f"Volume ({vu})", f"{vu}/hr", "Hours", "Cost ($)", f"$/{vu}"):
        table.add_column(col, justify="left" if col == "Trail" else "right")

    def num(v: float | None, d: int = 2) -> str:
        return "—" if v is None else f"{v:,.{d}f}"

    for t in unit.trails:
        table.add_row(
            t.name,
            num(t.volume, 1),
            num(t.production, 3),
            num(t.hours, 1),
            num(t.cost, 0),
            num(t.cost_per_unit),
        )
    table.add_row(
        "Unit (volume-weighted)",
        num(unit.total_volume, 1),
        num(unit.production, 3),
        num(unit.total_hours, 1),
        num(unit.total_cost, 0),
        num(unit.cost_per_unit),
        style="bold",
    )
    return table


def max_load_table(found: MaxLoad, units: UnitSystem, title: str) -> TextTable:
    """The maximum load for the conditions (extensions.md C-3): the trail, then each segment."""
    unit = label("mass", units)
    heads = ("", f"Max turn weight ({unit})", "Binding", f"Min turn weight ({unit})")
    table = TextTable(
        title,
        [(h, "right" if "weight" in h else "left") for h in heads] + [("Contiguous", "left")],
    )

    def row(
        name: str, weight: float | None, binding: str | None, low: float | None, c: bool
    ) -> None:
        table.add_row(name, fmt(weight, 0), binding or "", fmt(low, 0), "yes" if c else "no")

    where = f" (segment {found.segment})" if found.segment else ""
    row(
        "Trail",
        found.turn_weight,
        (found.binding or "") + where,
        found.min_turn_weight,
        found.contiguous,
    )
    for s in found.segments:
        row(f"Segment {s.index}", s.turn_weight, s.binding, s.min_turn_weight, s.contiguous)
    return table


# --------------------------------------------------------------------------- uncertainty
if TYPE_CHECKING:  # pragma: no cover
    from .uncertainty import MonteCarloResult, SensitivityResult


def _stat_cells(s: Any, decimals: int) -> list[str]:
    """mean, sd, p5, p50, p95 of a :class:`skidpc.uncertainty.Stats` (— for None)."""
    if s is None:
        return ["—"] * 5
    return [fmt(v, decimals) for v in (s.mean, s.sd, s.p5, s.p50, s.p95)]


def _mc_inputs(result: MonteCarloResult) -> Table:
    table = Table(title="Distributions", title_justify="left")
    for head in ("Field", "Distribution", "Truncated to"):
        table.add_column(head)
    for path, d in result.distributions.items():
        table.add_row(path, d.describe(), d.interval())
    if result.distributions.correlate_segments:
        table.caption = "correlate_segments: each field's segments drawn at one quantile"
    return table


def _mc_segments(result: MonteCarloResult) -> Table:
    from .uncertainty.montecarlo import DIRECTION_FIELDS

    u = result.units
    table = Table(title="Segments: mean (p5 – p95) over the successful draws", title_justify="left")
    table.add_column("Seg", justify="right")
    units = {"speed": label("speed", u), "slip": ""}
    for direction in ("loaded", "unloaded"):
        for name in DIRECTION_FIELDS:
            table.add_column(
                f"{name.capitalize()} {direction} {units[name]}".strip(), justify="right"
            )
    table.add_column("Rut round trips p50", justify="right")
    table.add_column("Fails here", justify="right")

    def cell(s: Any, dec: int) -> str:
        return "—" if s is None else f"{s.mean:.{dec}f} ({s.p5:.{dec}f} – {s.p95:.{dec}f})"

    for seg in result.segments:
        cells = [
            cell(getattr(seg, d)[n], 2 if n == "speed" else 4)
            for d in ("loaded", "unloaded")
            for n in DIRECTION_FIELDS
        ]
        rut = "—" if seg.rut_passes is None else f"{seg.rut_passes.p50:.0f}"
        if seg.rut_passes is not None and seg.rut_passes.p50 >= MAX_ROUND_TRIPS:
            rut = f"> {MAX_ROUND_TRIPS}"
        table.add_row(str(seg.index), *cells, rut, f"{seg.failure_probability:.1%}")
    return table


def mc_render(result: MonteCarloResult, source: str = "") -> Group:
    """A Monte Carlo result (:class:`skidpc.uncertainty.MonteCarloResult`) for a console:
    the distributions, the failure probability by code and segment, the summary's and
    the segments' statistics."""
    from .uncertainty.montecarlo import summary_label, summary_order

    head = Text(
        f"{result.title or source}\nMonte Carlo: {result.draws:,} draws, seed {result.seed}, "
        f"{result.units.upper()} units",
        style="bold",
    )
    parts: list[Any] = [head, _mc_inputs(result)]
    fails = Table(
        title=f"Failure probability {result.failure_probability:.2%}", title_justify="left"
    )
    for col in ("Code", "Segment", "Probability", "Draws"):
        fails.add_column(col, justify="left" if col == "Code" else "right")
    for f in result.failures:
        seg = "—" if f.segment is None else str(f.segment)
        fails.add_row(f.code, seg, f"{f.probability:.2%}", f"{f.count:,}")
    parts.append(fails if result.failures else Text("No draw failed.", style="green"))
    summary = Table(title="Summary over the successful draws", title_justify="left")
    for col in ("Quantity", "Unit", "Mean", "SD", "P5", "P50", "P95"):
        summary.add_column(col, justify="left" if col in ("Quantity", "Unit") else "right")
    for name in summary_order(list(result.summary), result.units):
        stats = result.summary[name]
        title, unit, dec = summary_label(name, result.units)
        summary.add_row(title, unit, *_stat_cells(stats, wood_decimals(unit, dec)))
    parts += [summary, _mc_segments(result)]
    return Group(*parts)


def sensitivity_render(result: SensitivityResult, source: str = "") -> Group:
    """A sensitivity result (:class:`skidpc.uncertainty.SensitivityResult`), inputs
    ranked by importance (Sobol ST, Morris μ*, or the tornado's swing)."""
    from .uncertainty.montecarlo import summary_label

    quantity = result.output
    unit, dec = "", 3
    if quantity != "failure":
        name, unit, dec = summary_label(quantity, result.units)
        dec = wood_decimals(unit, dec)
    base = "—" if result.base is None else f"{result.base:.6g}"
    head = Text(
        f"{result.title or source}\nSensitivity ({result.method}) of {quantity}"
        f"{f' [{unit}]' if unit else ''}: central value {base}; {result.rows:,} rows "
        f"evaluated, {result.failure_share:.1%} failing",
        style="bold",
    )
    table = Table(title="Inputs by importance", title_justify="left")
    table.add_column("Rank", justify="right")
    table.add_column("Input")
    keys = list(result.inputs[0].indices) if result.inputs else []
    for k in keys:
        table.add_column(k, justify="right")
    for rank, row in enumerate(result.inputs, start=1):
        cells = (sensitivity_text(k, v, dec) for k, v in row.indices.items())
        table.add_row(str(rank), row.input, *cells)
    parts: list[Any] = [head, table]
    if result.note:
        parts.append(Text(f"note: {result.note}", style="yellow"))
    return Group(*parts)

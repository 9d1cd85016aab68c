"""Files for spreadsheets: CSV and Excel workbooks (openpyxl) of one or many results.

Numbers are stored as numbers at full precision; only the display formats round.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import precision
from .field_labels import field_label
from .models.rut import MAX_ROUND_TRIPS
from .precision import RUT_DEPTH_DECIMALS, number_format, wood_decimals
from .results import RunResult
from .scenario import FIELD_UNITS
from .trail import Trail, profile
from .units import label

if TYPE_CHECKING:  # pragma: no cover
    from openpyxl.styles import Font
    from openpyxl.worksheet.worksheet import Worksheet

# openpyxl is imported inside the functions that write workbooks: it takes a while to
# load and only ``-o FILE.xlsx`` needs it.


@cache
def _red() -> Font:
    from openpyxl.styles import Font

    return Font(bold=True, color="C01C28")


@cache
def _bold() -> Font:
    from openpyxl.styles import Font

    return Font(bold=True)


def result_csv(result: RunResult, source: str = "") -> str:
    """The results grid, summary and rut table as CSV (one block per section)."""
    from .report import grid_rows, summary_rows  # imports rich: not at the rut JSON's start

    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["scenario", result.title or source])
    w.writerow(["vehicle_kind", result.vehicle_kind])
    w.writerow(["units", result.units])
    w.writerow([])
    w.writerow(["quantity", "unit"] + [f"segment {s.index}" for s in result.segments])
    for name, unit, values, _ in grid_rows(result):
        w.writerow([name, unit] + ["" if v is None else repr(float(v)) for v in values])
    if result.summary is not None:
        w.writerow([])
        w.writerow(["production", "unit", "value"])
        for name, unit, value, _ in summary_rows(result):
            w.writerow([name, unit, "" if value is None else repr(float(value))])
    if result.rut is not None:
        w.writerow([])
        w.writerow(
            [
                "segment",
                "round trips to limit",
                "limit not reached in 500",
                f"end rut depth ({label('machine_length', result.units)})",
            ]
        )
        for r in result.rut:
            w.writerow([r.index, r.passes, r.passes_exceed_limit, repr(r.end_rut_depth)])
    if result.diagnostics:
        w.writerow([])
        w.writerow(["severity", "code", "segment", "message", "suggestion"])
        for d in result.diagnostics:
            w.writerow([d.severity, d.code, d.segment or "", d.message, d.suggestion or ""])
    return buf.getvalue()


def rut_curve_data(
    result: RunResult,
    curves: Sequence[np.ndarray],
    limits: Sequence[float],
    arrays: bool = False,
    source: str | None = None,
) -> dict[str, Any]:
    """The rut curves as the JSON of ``skidpc rut --format json``; ``arrays``: each curve
    a NumPy array (for :func:`skidpc.writers.array_json`), else a list; ``source``: the
    scenario's file (default the result's). The ``not_finite`` diagnostics say why a
    number is null (the key appears only then)."""
    from .results import provenance
    from .units import PLAIN_UNITS

    assert result.rut is not None
    if arrays:
        curves = [np.ascontiguousarray(c, dtype=float) for c in curves]
    rut_unit = label("machine_length", result.units)
    nulls = [d.model_dump() for d in result.diagnostics if d.code == "not_finite"]
    return {
        "units": result.units,
        "rut_unit": rut_unit,
        "segments": [
            {
                "index": r.index,
                "max_rut_depth": limits[r.index - 1],
                "passes": r.passes,
                "passes_exceed_limit": r.passes_exceed_limit,
                "rut_depth_after_round_trip": c if arrays else c.tolist(),
            }
            for r, c in zip(result.rut, curves, strict=True)
        ],
        **({"diagnostics": nulls} if nulls else {}),
        **provenance(
            {
                "segments": {
                    "max_rut_depth": rut_unit,
                    "passes": PLAIN_UNITS["passes"],
                    "rut_depth_after_round_trip": rut_unit,
                }
            },
            result.source if source is None else source,
        ),
    }


def rut_curve_csv(result: RunResult, curves: Sequence[np.ndarray]) -> str:
    """The rut curves as CSV: one row per round trip, one column per segment."""
    assert result.rut is not None
    unit = label("machine_length", result.units)
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["round_trip"] + [f"segment_{r.index}_rut_{unit}" for r in result.rut])
    for m in range(MAX_ROUND_TRIPS):
        w.writerow([m + 1] + [repr(float(c[m])) for c in curves])
    return buf.getvalue()


# ----------------------------------------------------------------------------- xlsx
def _autosize(ws: Worksheet, minimum: int = 8, maximum: int = 60) -> None:
    from openpyxl.utils import get_column_letter

    widths: dict[int, int] = {}
    for row in ws.iter_rows():
        for cell in row:
            if cell.value is not None:
                text = f"{cell.value:.4f}" if isinstance(cell.value, float) else str(cell.value)
                widths[cell.column] = max(widths.get(cell.column, 0), len(text))
    for col, width in widths.items():
        ws.column_dimensions[get_column_letter(col)].width = max(minimum, min(maximum, width + 2))


def _header(ws: Worksheet, values: Sequence[Any]) -> None:
    ws.append(list(values))
    for cell in ws[ws.max_row]:
        cell.font = _bold()


_number_format = number_format


def _inputs_sheet(ws: Worksheet, trail: Trail) -> None:
    """The scenario in the page's words: each field's label (:mod:`skidpc.field_labels`),
    value and unit, then its table and key as the scenario file writes them."""
    sc = trail.scenario
    u = sc.units
    ws.append(["Title", sc.title])
    ws.append(["Unit system", u])
    ws.append([])
    _header(ws, ["Field", "Value", "Unit", "Table", "Key"])

    def unit_of(section: str, key: str) -> str:
        kind = FIELD_UNITS.get((section, key))
        if kind is None:
            return "%" if key in {"slope", "driveline_efficiency", "workpace", "delay"} else ""
        return label(kind, u)

    def add(table: str, section: str, key: str, value: Any, where: str = "") -> None:
        name = field_label(section, key)
        ws.append([f"{where}{name}", value, unit_of(section, key), table, key])

    def rows(section: str, table: dict[str, Any], prefix: str = "", where: str = "") -> None:
        for key, value in table.items():
            if isinstance(value, dict):
                rows(key, value, f"{prefix}{key}.", where)
            elif isinstance(value, list):
                for i, item in enumerate(value, start=1):
                    rows(key, item, f"{prefix}{key}[{i}].", f"{where}{_ordinal(key, i)}: ")
            elif value is not None:
                add(section if not prefix else prefix.rstrip("."), section, key, value, where)

    data = sc.model_dump()
    rows("vehicle", data["vehicle"])
    rows("operation", data["operation"])
    for section in ("model", "max_load"):  # the Part C choices, when the file has them
        if data.get(section):
            rows(section, data[section])
    for i, seg in enumerate(data["segment"], start=1):
        for key, value in seg.items():
            if value is not None:
                add(f"segment[{i}]", "segment", key, value, f"Segment {i}: ")
    _autosize(ws)


def _ordinal(table: str, i: int) -> str:
    """How a row of a list table is named: "Gear 2"."""
    return f"{'Gear' if table == 'gears' else table.capitalize()} {i}"


def _segments_sheet(ws: Worksheet, result: RunResult) -> None:
    from .report import grid_rows  # imports rich: not at the rut JSON's start

    _header(ws, ["Quantity", "Unit"] + [f"Segment {s.index}" for s in result.segments])
    for name, unit, values, decimals in grid_rows(result):
        ws.append([name, unit] + list(values))
        for cell in ws[ws.max_row][2:]:
            cell.number_format = _number_format(decimals)
    if result.diagnostics:
        ws.append([])
        _header(ws, ["Severity", "Code", "Segment", "Message", "Suggestion"])
        for d in result.diagnostics:
            ws.append([d.severity, d.code, d.segment, d.message, d.suggestion])
    _autosize(ws)
    ws.freeze_panes = "C2"


def _profile_sheet(ws: Worksheet, result: RunResult) -> None:
    """Trail geometry and speeds by segment, with native charts."""
    from openpyxl.chart import BarChart, Reference, ScatterChart, Series

    u = result.units
    tl, sp = label("trail_length", u), label("speed", u)
    _header(
        ws,
        [
            "Segment",
            f"Horizontal distance ({tl})",
            f"Elevation ({tl})",
            f"Speed loaded ({sp})",
            f"Speed unloaded ({sp})",
            "Slip loaded (%)",
            "Slip unloaded (%)",
        ],
    )
    segs = result.segments
    p = profile([s.distance for s in segs], [s.slope for s in segs])
    ws.append([0, 0.0, 0.0, None, None, None, None])
    kinds = ("trail_length", "trail_length", "speed", "speed", "percent", "percent")
    formats = [number_format(precision.decimals(k, u)) for k in kinds]
    for j, s in enumerate(segs, start=1):
        ws.append(
            [
                j,
                float(p.horizontal[j]),
                float(p.elevation[j]),
                s.loaded.speed,
                s.unloaded.speed,
                s.loaded.slip * 100,
                s.unloaded.slip * 100,
            ]
        )
        for cell, fmt in zip(ws[ws.max_row][1:], formats, strict=True):
            cell.number_format = fmt
    _autosize(ws)
    n = len(segs)
    if n == 0:
        return
    elevation = ScatterChart()
    elevation.title = "Trail profile (loading point to landing)"
    elevation.x_axis.title = f"horizontal distance ({tl})"
    elevation.y_axis.title = f"elevation ({tl})"
    xs = Reference(ws, min_col=2, min_row=2, max_row=n + 2)
    series = Series(Reference(ws, min_col=3, min_row=1, max_row=n + 2), xs, title_from_data=True)
    elevation.series.append(series)
    elevation.style = 13
    ws.add_chart(elevation, "I2")
    speeds = BarChart()
    speeds.title = f"Speed by segment ({sp})"
    speeds.add_data(
        Reference(ws, min_col=4, max_col=5, min_row=1, max_row=n + 2), titles_from_data=True
    )
    speeds.set_categories(Reference(ws, min_col=1, min_row=3, max_row=n + 2))
    ws.add_chart(speeds, "I18")
    slips = BarChart()
    slips.title = "Slip by segment (%)"
    slips.add_data(
        Reference(ws, min_col=6, max_col=7, min_row=1, max_row=n + 2), titles_from_data=True
    )
    slips.set_categories(Reference(ws, min_col=1, min_row=3, max_row=n + 2))
    ws.add_chart(slips, "I34")


def _production_sheet(ws: Worksheet, result: RunResult) -> None:
    from .report import summary_rows  # imports rich: not at the rut JSON's start

    _header(ws, ["Quantity", "Unit", "Value"])
    for name, unit, value, decimals in summary_rows(result):
        ws.append([name, unit, value])
        ws.cell(ws.max_row, 3).number_format = _number_format(decimals)
    if result.summary is None:
        ws.append(["(no production: the run stopped on an error)"])
    _autosize(ws)


def _rut_sheet(ws: Worksheet, trail: Trail) -> None:
    from openpyxl.chart import LineChart, Reference

    from .report import rut_short_segments  # imports rich: not at the rut JSON's start

    result = trail.result
    unit = label("machine_length", result.units)
    _header(
        ws,
        [
            "Segment",
            "Round trips to limit",
            "Limit not reached in 500 trips",
            f"End rut depth ({unit})",
        ],
    )
    short = rut_short_segments(result)
    if short:  # a finding: the segments whose limit comes before the required trips
        ws.cell(1, 5, "Limit before the required round trips").font = _bold()
    for r in result.rut or []:
        ws.append([r.index, r.passes, r.passes_exceed_limit, r.end_rut_depth])
        ws.cell(ws.max_row, 4).number_format = number_format(RUT_DEPTH_DECIMALS)
        if short:
            ws.cell(ws.max_row, 5, r.index in short)
        if r.index in short:
            for col in range(1, 6):
                ws.cell(ws.max_row, col).font = _red()
    if not trail.rut_curves:
        _autosize(ws)
        return
    start = ws.max_row + 2
    ws.cell(start, 1, "Round trip").font = _bold()
    for j, _ in enumerate(trail.rut_curves, start=1):
        ws.cell(start, 1 + j, f"Segment {j} rut ({unit})").font = _bold()
    for m in range(trail.rut_curves[0].size):
        ws.cell(start + 1 + m, 1, m + 1)
        for j, curve in enumerate(trail.rut_curves, start=1):
            ws.cell(start + 1 + m, 1 + j, float(curve[m])).number_format = "0.0000"
    chart = LineChart()
    chart.title = "Rut depth against round trips"
    chart.x_axis.title = "round trips"
    chart.y_axis.title = f"rut depth ({unit})"
    last = start + trail.rut_curves[0].size
    chart.add_data(
        Reference(ws, min_col=2, max_col=1 + len(trail.rut_curves), min_row=start, max_row=last),
        titles_from_data=True,
    )
    chart.set_categories(Reference(ws, min_col=1, min_row=start + 1, max_row=last))
    ws.add_chart(chart, "G2")
    _autosize(ws, maximum=24)


SUMMARY_HEADERS = [
    "Trail",
    "Source",
    "Machine",
    "Trail length",
    "Turn time (min)",
    "MBF/hr",
    "CCF/hr",
    "$/MBF",
    "$/CCF",
    "Fewest round trips to rut limit",
    "OK",
]


def _unit_sheet(ws: Worksheet, unit: Any) -> None:
    """Sale unit: volume-weighted production and cost (see :mod:`skidpc.sale_unit`)."""
    from .units import VOLUME_LABELS

    vu = VOLUME_LABELS[unit.volume_unit]
    ws.append(["Sale unit", unit.title])
    ws.append([])
    _header(
        ws,
        [
            "Trail",
            f"Volume ({vu})",
            f"Production ({vu}/hr)",
            "Hours",
            "Cost ($)",
            f"Cost ($/{vu})",
            "OK",
        ],
    )
    for t in unit.trails:
        ws.append(
            [
                t.name,
                t.volume,
                t.production,
                t.hours,
                t.cost,
                t.cost_per_unit,
                t.trail.result.ok,
            ]
        )
    ws.append(
        [
            "Unit (volume-weighted)",
            unit.total_volume,
            unit.production,
            unit.total_hours,
            unit.total_cost,
            unit.cost_per_unit,
            unit.ok,
        ]
    )
    for cell in ws[ws.max_row]:
        cell.font = _bold()
    for row in ws.iter_rows(min_row=4, min_col=2, max_col=6):
        for cell in row:
            cell.number_format = "#,##0.00"
    _autosize(ws)


def write_workbook(trails: Sequence[Trail], out: Path, unit: Any = None) -> None:
    """One workbook: a summary sheet when there are several trails (and a sale-unit sheet
    for a unit), then per trail the inputs, segment results, profile (with charts),
    production and rut depth."""
    from openpyxl import Workbook

    wb = Workbook()
    first = wb.active
    assert first is not None
    if unit is not None:
        first.title = "Sale unit"
        _unit_sheet(first, unit)
        first = wb.create_sheet()
    several = len(trails) > 1
    if several:
        ws = first
        ws.title = "Summary"
        units = {t.result.units for t in trails}
        tl = label("trail_length", trails[0].result.units) if len(units) == 1 else "ft | m"
        headers = list(SUMMARY_HEADERS)
        headers[3] = f"Trail length ({tl})"
        _header(ws, headers)
        for t in trails:
            s = t.result.summary
            ws.append(
                [
                    t.title,
                    t.source,
                    t.machine,
                    t.trail_length,
                    s.turn_time if s else None,
                    s.production_mbf_per_hour if s else None,
                    s.production_ccf_per_hour if s else None,
                    s.cost_per_mbf if s else None,
                    s.cost_per_ccf if s else None,
                    # "> 500" as text when no limit is reached: never the number 500
                    t.fewest_round_trips_text if t.rut_limit_not_reached else t.fewest_round_trips,
                    t.result.ok,
                ]
            )
            for col, fmt in zip(
                range(4, 10), ["#,##0", "0.00", "0.000", "0.000", "0.00", "0.00"], strict=True
            ):
                ws.cell(ws.max_row, col).number_format = fmt
        _autosize(ws)
    for i, t in enumerate(trails, start=1):
        prefix = f"T{i} " if several else ""
        inputs = first if not several else wb.create_sheet()
        inputs.title = f"{prefix}Inputs"
        _inputs_sheet(inputs, t)
        _segments_sheet(wb.create_sheet(f"{prefix}Segments"), t.result)
        _profile_sheet(wb.create_sheet(f"{prefix}Profile"), t.result)
        _production_sheet(wb.create_sheet(f"{prefix}Production"), t.result)
        if t.result.rut is not None or t.rut_curves:
            _rut_sheet(wb.create_sheet(f"{prefix}Rut depth"), t)
    wb.save(out)


# --------------------------------------------------------------------------- uncertainty
if TYPE_CHECKING:  # pragma: no cover
    from .uncertainty import MonteCarloResult

#: Rows of the draws sheet of a Monte Carlo workbook, at most.
MC_DRAW_ROWS = 100_000


def _stats_row(s: Any) -> list[float | None]:
    return [None] * 5 if s is None else [s.mean, s.sd, s.p5, s.p50, s.p95]


def _mc_summary_sheet(ws: Worksheet, result: MonteCarloResult) -> None:
    from .uncertainty.montecarlo import summary_label

    ws.append([result.title])
    ws.append(["Draws", result.draws, "Seed", result.seed, "Units", result.units])
    ws.append(["Failure probability", result.failure_probability])
    ws.cell(ws.max_row, 2).number_format = "0.00%"
    ws.append([])
    _header(ws, ["Quantity", "Unit", "Mean", "SD", "P5", "P50", "P95"])
    for name, stats in result.summary.items():
        title, unit, decimals = summary_label(name, result.units)
        ws.append([f"{title} ({name})", unit, *_stats_row(stats)])
        for col in range(3, 8):
            ws.cell(ws.max_row, col).number_format = number_format(wood_decimals(unit, decimals))
    ws.append([])
    _header(ws, ["Failure code", "Segment", "Probability", "Draws"])
    for f in result.failures:
        ws.append([f.code, f.segment, f.probability, f.count])
        ws.cell(ws.max_row, 3).number_format = "0.00%"
    _autosize(ws)


def _mc_segments_sheet(ws: Worksheet, result: MonteCarloResult) -> None:
    from .uncertainty.montecarlo import DIRECTION_FIELDS

    u = result.units
    head = ["Segment", f"Distance ({label('trail_length', u)})", "Slope (%)", "Fails here"]
    stats = ("mean", "sd", "p5", "p50", "p95")
    names = [f"{n} {d}" for d in ("loaded", "unloaded") for n in DIRECTION_FIELDS]
    names.append("rut round trips")
    _header(ws, head + [f"{n} {s}" for n in names for s in stats])
    for seg in result.segments:
        cells: list[Any] = [seg.index, seg.distance, seg.slope, seg.failure_probability]
        for d in ("loaded", "unloaded"):
            for n in DIRECTION_FIELDS:
                cells += _stats_row(getattr(seg, d)[n])
        cells += _stats_row(seg.rut_passes)
        ws.append(cells)
    _autosize(ws, maximum=24)


def write_mc_workbook(result: MonteCarloResult, out: Path) -> None:
    """A Monte Carlo result (:class:`skidpc.uncertainty.MonteCarloResult`) as a workbook:
    the summary statistics and failures, the segments' statistics, the distributions
    and one row per draw (its inputs, outcome and summary; the first
    :data:`MC_DRAW_ROWS`)."""
    from openpyxl import Workbook

    wb = Workbook()
    ws = wb.active
    assert ws is not None
    ws.title = "Monte Carlo"
    _mc_summary_sheet(ws, result)
    _mc_segments_sheet(wb.create_sheet("Segments"), result)
    dist = wb.create_sheet("Distributions")
    _header(dist, ["Field", "Distribution", "Lower", "Upper", "Central"])
    for path, d in result.distributions.items():
        lower, upper = (v if np.isfinite(v) else None for v in (d.lower, d.upper))
        dist.append([path, d.describe(), lower, upper, d.central])
    _autosize(dist)
    draws = wb.create_sheet("Draws")
    frame = result.frame().head(MC_DRAW_ROWS)
    _header(draws, ["draw", *frame.columns])
    for i, row in enumerate(frame.itertuples(index=False), start=1):
        draws.append(
            [i, *(None if isinstance(v, float) and not np.isfinite(v) else v for v in row)]
        )
    wb.save(out)

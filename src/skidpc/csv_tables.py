"""CSV of the commands whose result is not a run: ``maxload``, ``compare``, ``unit`` and
``sensitivity`` (``-o x.csv`` or ``--format csv``). One header row, one row per item,
units in the column names; numbers written in full (``repr``), empty where undefined.

A round-trip count that reached the rut model's limit (500, "the limit not reached in
500") is written ``>500`` where a cell holds it, as the tables write ``> 500``.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from .units import UnitSystem, label


def _cell(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return value


def _csv(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in rows:
        w.writerow([_cell(v) for v in row])
    return buf.getvalue()


def max_load_csv(found: Any, system: UnitSystem) -> str:
    """The maximum load: a ``trail`` row (the trail's maximum, what binds it and on which
    segment), then one row per segment (that segment's own maximum)."""
    w = label("weight", system)
    header = ["segment", f"turn_weight_{w}", "binding", "binding_segment"]
    header += [f"min_turn_weight_{w}", "contiguous"]
    rows: list[list[Any]] = [
        [
            "trail",
            found.turn_weight,
            found.binding,
            found.segment,
            found.min_turn_weight,
            found.contiguous,
        ]
    ]
    for s in found.segments:
        rows.append([s.index, s.turn_weight, s.binding, None, s.min_turn_weight, s.contiguous])
    return _csv(header, rows)


def comparison_csv(data: Mapping[str, Any]) -> str:
    """The comparison (``Comparison.to_dict()``): one row per quantity, one column per
    machine, and the machines best on it (separated by ``;``)."""
    machines = list(data["machines"])
    rows = []
    for r in data["rows"]:
        cells = [
            f">{v:g}" if beyond and v is not None else v
            for v, beyond in zip(r["values"], r["exceeds"], strict=True)
        ]
        rows.append([r["quantity"], r["unit"], *cells, ";".join(r["best"])])
    return _csv(["quantity", "unit", *machines, "best"], rows)


def sale_unit_csv(data: Mapping[str, Any]) -> str:
    """The sale unit (``SaleUnitResult.to_dict()``): one row per trail, then the unit's
    volume-weighted row (``name`` = ``unit``)."""
    vu = data["volume_unit"]
    header = ["name", "ok", f"volume_{vu}", f"production_{vu}_per_hour", "hours", "cost"]
    header.append(f"cost_per_{vu}")
    rows: list[list[Any]] = []
    for t in data["trails"]:
        cost, volume = t.get("cost"), t.get("volume")
        per = cost / volume if cost is not None and volume else None
        ok = bool(t["result"]["ok"])
        rows.append([t["name"], ok, volume, t["production_per_hour"], t["hours"], cost, per])
    total = data.get("total_hours")
    rows.append(
        [
            "unit",
            data["ok"],
            data["total_volume"],
            data["production_per_hour"],
            total,
            None,
            data["cost_per_unit"],
        ]
    )
    return _csv(header, rows)


def sensitivity_csv(data: Mapping[str, Any]) -> str:
    """The sensitivity (``SensitivityResult.to_json()`` parsed): one row per input with the
    method's columns (OAT: low, high, output at each, swing; Sobol: S1, ST and their
    confidence; Morris: mu*, sigma), in the order the result lists them."""
    inputs = list(data["sensitivity"]["inputs"])
    columns: list[str] = []
    for row in inputs:
        for key, value in row.items():
            if key not in columns and not isinstance(value, Mapping | list):
                columns.append(key)
    # the units (the JSON's quantity_units): the input's values' (OAT's low and high) and
    # the quantity's (its outputs and swing; Morris' mu* and sigma)
    units = data.get("quantity_units", {})
    output = data["sensitivity"]["output"]
    output_unit = units.get("output", {}).get(output, "")
    input_units = units.get("inputs", {})
    header = [columns[0], "input_unit", *columns[1:], "quantity", "quantity_unit"]
    return _csv(
        header,
        (
            [row.get(columns[0]), input_units.get(row["input"], "")]
            + [row.get(c) for c in columns[1:]]
            + [output, output_unit]
            for row in inputs
        ),
    )


def mc_csv(data: Mapping[str, Any]) -> str:
    """The Monte Carlo result (``MonteCarloResult.to_dict()``): one row per statistic
    (``table`` ``summary`` or ``segment``, with the segment's index; quantities of a
    segment as ``loaded.speed``), its unit, mean, sd, p5, p50 and p95 over the successful
    draws; then the failure probabilities (``table`` ``failure``: all draws, then by code
    and segment)."""
    from .uncertainty.montecarlo import summary_order

    mc = data["mc"]
    units = data.get("quantity_units", {})
    stats = ("mean", "sd", "p5", "p50", "p95")
    header = ["table", "segment", "quantity", "unit", *stats, "probability"]
    no_stats = [None] * len(stats)
    rows: list[list[Any]] = []

    def add(table: str, segment: Any, name: str, unit: str, s: Mapping[str, Any] | None) -> None:
        cells = no_stats if s is None else [s[k] for k in stats]
        rows.append([table, segment, name, unit, *cells, None])

    summary_units = units.get("summary", {})
    for name in summary_order(list(mc["summary"]), data["units"]):
        add("summary", None, name, summary_units.get(name, ""), mc["summary"][name])
    seg_units = units.get("segments", {})
    for seg in mc["segments"]:
        quantities = [
            (f"{direction}.{name}", s)
            for direction in ("loaded", "unloaded")
            for name, s in seg[direction].items()
        ]
        for key, s in [*quantities, ("rut_passes", seg["rut_passes"])]:
            add("segment", seg["index"], key, seg_units.get(key, ""), s)
    rows.append(["failure", None, "all", "", *no_stats, mc["failure_probability"]])
    rows += [
        ["failure", f["segment"], f["code"], "", *no_stats, f["probability"]]
        for f in mc["failures"]
    ]
    return _csv(header, rows)

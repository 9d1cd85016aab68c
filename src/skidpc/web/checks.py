"""The answers of the page's checks and drafts (issue 12), computed in a worker process of
:class:`.limits.Analyses` like every analysis (issue 24): validating 10,000 invalid
segments takes seconds, and on the event loop it would stall every other request.

Each ``*_answer`` function takes the request's body as bytes, parses it here (a parse
error or a body too deep for the parser is a refusal naming the problem, never an
exception) and returns the answer's bytes or raises :class:`.middleware.ScenarioProblemError`;
:mod:`.trust` registers the endpoints. The catalogue's presets are the worker's
(:func:`.render.init_worker`).
"""

from __future__ import annotations

import json
import math
import tomllib
from typing import Any

import tomli_w

from ..api import load
from ..compare import compare, machines_on_trail
from ..plausibility import plausibility_warnings
from ..scenario import ScenarioError
from ..scenario.shape import data_shape_problems
from .limits import check_budget, check_raw_size
from .middleware import ScenarioProblemError
from .render import _preset, answer, to_json

__all__ = [
    "check_answer",
    "check_json",
    "draft_open_answer",
    "draft_toml",
    "draft_toml_answer",
    "fair_compare_answer",
    "file_distributions",
    "finite",
    "import_answer",
    "rank_by",
    "scenario_answer",
    "read_json",
    "read_file",
]


def read_json(body: bytes) -> Any:
    """A request's JSON body; a refusal (``body: ...``) when it is not JSON or nests
    too deep for the parser."""
    problem, data = None, None
    try:
        data = json.loads(body)
    except (ValueError, UnicodeDecodeError):  # JSONDecodeError, a number too long
        problem = "body: the body is not JSON"
    except RecursionError:
        problem = "body: nested too deep to read"
    return _read_or_refused(data, problem)


def _read_or_refused(data: Any, problem: str | None) -> Any:
    """``data`` when it parsed (``problem`` None) and has a scenario's shape; else the
    refusal, raised here, without the parser's deep traceback."""
    if problem is not None:
        raise ScenarioProblemError([problem])
    problems = data_shape_problems(data)
    if problems:
        raise ScenarioProblemError(problems)
    return data


def read_file(body: bytes) -> Any:
    """The data of an uploaded TOML or JSON file (JSON when it starts with ``{``); a
    refusal when it is not UTF-8, parses as neither, nests too deep or holds a number
    too long to read. A byte-order mark at the start is passed over."""
    try:
        text = body.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ScenarioProblemError(["the file is not UTF-8 text"]) from None
    problem, data = None, None
    try:
        data = json.loads(text) if text.lstrip().startswith("{") else tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as exc:
        problem = f"neither TOML nor JSON: {str(exc)[:200]}"
    except RecursionError:
        problem = "the file nests lists or tables too deep to read"
    except ValueError as exc:  # an integer of more than 4,300 digits
        problem = f"the file cannot be read: {str(exc)[:100]}"
    return _read_or_refused(data, problem)


def check_json(raw: Any, preset: Any) -> dict[str, Any]:
    """``{"ok", "problems", "warnings"}`` of a scenario's data (never raises)."""
    if not isinstance(raw, dict):
        return {"ok": False, "problems": ["the scenario must be a JSON object"], "warnings": []}
    try:
        sc = load(raw, preset)
    except ScenarioError as exc:
        return {"ok": False, "problems": list(exc.problems), "warnings": []}
    warnings = [d.model_dump() for d in plausibility_warnings(sc)]
    return {"ok": True, "problems": [], "warnings": warnings}


def file_distributions(data: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any], list[str]]:
    """(the scenario at its central values, ``{"distributions": {path: table},
    "correlate_segments"}``, problems) of a file's data: a field written as a
    distribution (``[segment.cone_index] dist = "normal" ...``) is its central value in
    the scenario, and its table is kept for the page's uncertainty panel."""
    from ..scenario.distributions import split_distributions

    try:
        central, found = split_distributions(data, "scenario")
    except ScenarioError as exc:
        return (
            _without_tables(data),
            {"distributions": {}, "correlate_segments": False},
            [*exc.problems],
        )
    tables = {
        p: {k: v for k, v in d.parameters().items() if v is not None} for p, d in found.items()
    }
    return (
        dict(central),
        {"distributions": tables, "correlate_segments": found.correlate_segments},
        [],
    )


def _without_tables(value: Any, top: bool = True) -> Any:
    """Data with every ``{"dist": ...}`` table and the ``[uncertainty]`` table left out."""
    if isinstance(value, dict):
        return {
            k: _without_tables(v, False)
            for k, v in value.items()
            if not (isinstance(v, dict) and "dist" in v) and not (top and k == "uncertainty")
        }
    if isinstance(value, list):
        return [_without_tables(v, False) for v in value]
    return value


def draft_toml(raw: dict[str, Any], problems: list[str]) -> str:
    """The scenario as TOML, its problems as comments at the top."""
    head = ""
    if problems:
        lines = ["# DRAFT — this scenario does not run yet; fix:"]
        lines += [f"#   {p}" for p in problems]
        head = "\n".join(lines) + "\n\n"
    return head + tomli_w.dumps(_plain(raw))


def _plain(value: Any) -> Any:
    """JSON data TOML can write: null dropped, lists and tables kept."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_plain(v) for v in value if v is not None]
    return value


def scenario_answer(endpoint: str, body: bytes, *args: Any) -> bytes:
    """The answer of an analysis endpoint (:func:`.render.answer`) whose body is the
    scenario, parsed here rather than on the event loop (840 kB of JSON take 25 ms)."""
    raw = read_json(body)
    if not isinstance(raw, dict):
        raise ScenarioProblemError(["body: the scenario must be a JSON object"])
    return answer(endpoint, raw, *args)


def check_answer(body: bytes) -> bytes:
    """``POST /api/check``: always an answer, never a refusal."""
    try:
        raw = read_json(body)
    except ScenarioProblemError as exc:
        return to_json({"ok": False, "problems": exc.problems, "warnings": []})
    if isinstance(raw, dict):
        try:
            check_raw_size(raw)
        except ScenarioProblemError as exc:
            return to_json({"ok": False, "problems": exc.problems, "warnings": []})
    return to_json(check_json(raw, _preset))


def draft_toml_answer(body: bytes) -> bytes:
    """``POST /api/draft/toml``: any scenario as TOML, its problems as comments."""
    raw = read_json(body)
    if not isinstance(raw, dict):
        raise ScenarioProblemError(["the scenario must be a JSON object"])
    check_raw_size(raw)
    return draft_toml(raw, check_json(raw, _preset)["problems"]).encode("utf-8")


def draft_open_answer(body: bytes) -> bytes:
    """``POST /api/draft/open``: a file's scenario at its central values, its problems
    and its distributions."""
    data = read_file(body)
    if not isinstance(data, dict):
        raise ScenarioProblemError(["the file must hold one scenario (a table)"])
    check_raw_size(data)
    central, found, refused = file_distributions(data)
    checked = check_json(data, _preset)
    if refused:  # a distribution the library refuses: its problem, the field empty
        checked = {**checked, "ok": False, "problems": refused + checked["problems"]}
    # NaN and the infinities (JSON cannot carry them): the field empty, its problem listed
    return to_json(finite({"scenario": central, **checked, **found}))


def finite(value: Any) -> Any:
    """``value`` with every NaN or infinite number as null (the data nests at most
    :data:`.bodies.MAX_DEPTH` levels)."""
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def import_answer(body: bytes) -> bytes:
    """``POST /api/import/toml``: the scenario JSON of a valid TOML or JSON file."""
    from .render import scenario_of

    data = read_file(body)
    scenario_of(data)
    return to_json(data)


def fair_compare_answer(
    raw: dict[str, Any],
    chosen: list[tuple[str, dict[str, float], float | None, float | None]],
    units: str | None,
    rank: str,
) -> bytes:
    """``POST /api/compare/machines``: each machine of ``chosen`` (preset, catalogue
    operation, hourly cost, turn weight) on the trail, ranked by ``rank``."""
    check_raw_size(raw)
    try:
        sc = load(raw, _preset)  # the trail itself must be valid
        picked, origins = machines_on_trail(raw, sc.units, chosen, _preset)
    except ScenarioError as exc:
        raise ScenarioProblemError(exc.problems) from None
    check_budget([scenario for _, scenario in picked])  # 413 over the request budget
    result = compare(picked, units, origins)
    out = result.to_dict()
    for row, data in zip(result.rows, out["rows"], strict=True):
        dec = 0 if row.unit == "trips" else 2 if row.unit[0] == "$" or "/hr" in row.unit else 1
        data["texts"] = [row.text(i, dec) for i in range(len(row.values))]
    required = (raw.get("operation") or {}).get("required_trips")
    return to_json(rank_by(out, rank, required if isinstance(required, int) else None))


def rank_by(out: dict[str, Any], rank: str, required: int | None) -> dict[str, Any]:
    """The comparison with the soil damage beside the cost: ``rut`` (each machine's round
    trips to the rut limit and whether they come before the ``required`` trips),
    ``caveats`` (a line per machine that ruts the trail first) and the winner ranked by
    ``rank``: ``cost`` (the library's line), ``soil`` (most round trips to the rut
    limit, then cost) or ``both`` (the lowest cost of the machines that carry the
    required round trips)."""
    machines: list[str] = out["machines"]
    trips = next((r for r in out["rows"] if r["unit"] == "trips"), None)
    cost = next((r for r in out["rows"] if str(r["unit"]).startswith("$/")), None)
    rut = []
    for i, m in enumerate(machines):
        passes = trips["values"][i] if trips else None
        exceeds = bool(trips and trips.get("exceeds") and trips["exceeds"][i])
        short = required is not None and passes is not None and not exceeds and passes < required
        rut.append({"machine": m, "passes": passes, "exceeds": exceeds, "short": short})
    out["rut"] = rut
    out["required_trips"] = required
    out["rank"] = rank
    caveats = []
    for r in rut:
        if r["passes"] is None or r["exceeds"]:
            continue
        if r["short"]:
            caveats.append(
                f"{r['machine']} reaches the rut limit after {r['passes']:,.0f} round trips, "
                f"before the {required:,} required."
            )
        elif required is None:
            caveats.append(
                f"{r['machine']} reaches the rut limit after {r['passes']:,.0f} round trips."
            )
    out["caveats"] = caveats
    if rank == "cost" or cost is None:
        return out
    unit = cost["unit"]
    runs = [i for i, v in enumerate(cost["values"]) if v is not None]

    def trips_of(i: int) -> float:
        r = rut[i]
        return float("inf") if r["exceeds"] else float(r["passes"] or 0)

    if rank == "soil":
        pool = sorted(runs, key=lambda i: (-trips_of(i), cost["values"][i]))
        if not pool:
            out["winner"] = "No machine runs the trail."
            return out
        i = pool[0]
        t = rut[i]
        text = "more than 500" if t["exceeds"] else f"{t['passes']:,.0f}"
        out["winner"] = (
            f"Least soil damage: {machines[i]} ({text} round trips to the rut limit) at "
            f"{cost['values'][i]:,.2f} {unit}."
        )
        return out
    ok = [i for i in runs if not rut[i]["short"]]
    if not ok:
        out["winner"] = (
            f"No machine carries the {required:,} required round trips before the rut limit."
            if required is not None
            else "No machine runs the trail."
        )
        return out
    i = min(ok, key=lambda k: cost["values"][k])
    carried = (
        f" of the machines that carry the {required:,} required round trips"
        if required is not None
        else ""
    )
    out["winner"] = f"Lowest cost{carried}: {machines[i]} at {cost['values'][i]:,.2f} {unit}."
    return out

"""Fuzz harness of issues 15 and 24: hostile and extreme scenarios through validation,
analysis and Monte Carlo.

Library-free (the standard library and skidpc only). Each case is either a single-field
mutation of a seed scenario (the examples and the worked cases, Part C included) or a
scenario generated inside the documented ranges from a seed of each vehicle kind. Every
case must end in one of:

* ``refused`` — validation raises :class:`skidpc.ScenarioError`, every line starts with a
  field path, and for a single-field mutation one line names that field (or a table
  holding it, with the field's name in the line, or a part of it);
* ``ran`` / ``ran_error`` — the analysis returns a result (ok, or stopped on a physical
  failure) whose numbers are all finite, whose rut curves are finite, whose summary nulls
  (a volume unit with its log weight given) carry a diagnostic, and whose JSON encodes
  to UTF-8;

with no exception, within a per-case time budget and no stage (load, run, Monte Carlo,
JSON) over 5 s of CPU, and no refusal echoing more than about 100 characters of one input
value. About a third of the cases (``fuzz_uncertain.py``) carry distributions — valid,
extreme or with one hostile part — loaded by ``skidpc.load_uncertain`` from a mapping or a
TOML or JSON file, drawn by ``skidpc.monte_carlo`` and encoded; their draws and every
number of the result must be finite. Seeds get Part D fields (surfaces, speed ceilings,
tire sizes, the rut model, no terminal time) now and then. Anything else is a failure,
counted by kind, with the smallest example of each distinct failure::

    python benchmarks/fuzz.py --n 100000 --seed 1 [--workers 2] [--report fuzz.json]
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import random
import re
import signal
import sys
import time
import traceback
import warnings
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import fuzz_uncertain as fu  # noqa: E402  (the distribution cases, beside this file)

SEED_GLOBS = ("examples/*.toml", "tests/cases/*.toml", "tests/cases/ext/*.toml")
UNCERTAIN_GLOBS = ("examples/uncertain/*.toml",)
#: Share of the cases that carry distributions.
UNCERTAIN_SHARE = 0.3
#: A line of a refusal starts with a field path: ``segment[3].cone_index``, ``vehicle``.
PATH_RE = re.compile(r"^([A-Za-z_]\w*(?:\[\d+\])*(?:\.[A-Za-z_]\w*(?:\[\d+\])*)*)(?=[ :=(]|$)")
#: The diagnostics that say why a number of a result is null.
REASONS = {"not_finite", "cost_undefined"}
#: The keys of a distribution's table.
DIST_KEYS = ("dist", "mean", "sd", "low", "high", "mode")
#: The line that ends a capped report.
MORE_RE = re.compile(r"^… and \d+ more problems?$")
Loc = tuple[int | str, ...]

_PATH_CACHE: dict[str, list[dict[str, Any]]] = {}


def seeds(globs: tuple[str, ...] = SEED_GLOBS) -> list[tuple[str, dict[str, Any]]]:
    """(name, raw data) of every seed scenario file."""
    from skidpc.scenario import read_raw

    out = []
    for pattern in globs:
        for path in sorted(ROOT.glob(pattern)):
            out.append((str(path.relative_to(ROOT)), read_raw(path)))
    return out


def fmt(loc: Loc) -> str:
    """``('segment', 2, 'cone_index')`` → ``segment[3].cone_index``."""
    out = ""
    for part in loc:
        out += f"[{part + 1}]" if isinstance(part, int) else ("." if out else "") + str(part)
    return out


def leaves(data: Any, at: Loc = ()) -> Iterator[Loc]:
    """Every field of the scenario (tables' own fields and scalars), depth first."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield (*at, k)
            yield from leaves(v, (*at, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            if isinstance(v, dict):
                yield from leaves(v, (*at, i))


def get(data: Any, loc: Loc) -> Any:
    for part in loc:
        data = data[part]
    return data


def deep(depth: int) -> Any:
    value: Any = 1
    for _ in range(depth):
        value = [value]
    return value


# --------------------------------------------------------------------------- mutations
def _number_mutations(value: float) -> list[tuple[str, Any]]:
    mag = abs(value) or 1.0
    return [
        ("out_of_range", -mag * 1000),
        ("out_of_range", mag * 1e6),
        ("out_of_range", 150.0),
        ("huge", 1e308),
        ("huge", 1.7e308),
        ("huge", 1e200),
        ("huge_int", 10**400),
        ("huge_int", 2**64),
        ("huge_int", 10**18),
        ("tiny", 1e-300),
        ("tiny", 5e-324),
        ("tiny", mag * 1e-9),
        ("negative", -mag),
        ("negative", -1e-12),
        ("zero", 0),
        ("zero", 0.0),
        ("scaled", value * 10),
        ("scaled", value / 10),
    ]


_GENERIC = [
    ("wrong_type", "abc"),
    ("wrong_type", [1, 2]),
    ("wrong_type", {"a": 1}),
    ("wrong_type", True),
    ("wrong_type", None),
    ("nan_string", "NaN"),
    ("nan_string", "inf"),
    ("nan_string", "-Infinity"),
    ("nan_float", math.nan),
    ("nan_float", math.inf),
    ("long_string", "x" * 200_000),
    ("long_string", "9" * 5000),
    ("markup", "Unit 7 [north] [/x] :smile: [bold]b[/bold]"),  # rich markup, an emoji code
    ("markup", "[/]"),
    ("lone_surrogate", "\ud800"),
    ("lone_surrogate", "ok\udfff"),
    ("deep_nesting", deep(5000)),
    ("deep_nesting", {"a": {"b": {"c": {"d": {"e": {"f": {"g": {"h": {"i": 1}}}}}}}}}),
]


def mutation(rng: random.Random, raw: dict[str, Any]) -> tuple[dict[str, Any], str, Loc, Any]:
    """A single-field mutation of ``raw``: (data, kind, the field's location, value)."""
    data = copy.deepcopy(raw)
    locs = list(leaves(data))
    loc = rng.choice(locs)
    parent, key = get(data, loc[:-1]), loc[-1]
    roll = rng.random()
    if roll < 0.06:
        del parent[key]
        return data, "missing", loc, None
    if roll < 0.10:
        table = parent if not isinstance(get(data, loc), dict) else get(data, loc)
        at = loc[:-1] if table is parent else loc
        name = rng.choice(["zzz_extra", "weight_", "\ud800", "x" * 500])
        table[name] = 1
        return data, "extra", (*at, name), 1
    value = parent[key]
    options = list(_GENERIC)
    if isinstance(value, int | float) and not isinstance(value, bool):
        options += _number_mutations(float(value)) * 2
    kind, new = rng.choice(options)
    parent[key] = new
    return data, kind, loc, new


# --------------------------------------------------------------------------- generation
def _perturb(rng: random.Random, section: str, key: str, value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return value
    if key == "slope":
        return round(rng.uniform(-60, 60), 2)
    if key == "cone_index":
        psi = rng.uniform(15, 400)
        return psi * (6.894757 if section == "si" else 1.0)
    if key == "turn_weight":
        return rng.choice([0.0, value * rng.uniform(0, 3)])
    if key in ("driveline_efficiency", "workpace"):
        return rng.uniform(30, 100)
    if key == "delay":
        return rng.uniform(0, 60)
    if key in ("ply_rating",) or isinstance(value, int):
        return max(1, int(value * rng.uniform(0.5, 2)))
    if key in ("cg_x", "hitch_x"):
        return value * rng.uniform(-1, 2)
    if value == 0:
        return rng.choice([0.0, rng.uniform(0, 10)])
    return value * math.exp(rng.uniform(-1.2, 1.2))


def _walk_perturb(rng: random.Random, data: Any, units: str) -> Any:
    if isinstance(data, dict):
        return {
            k: _walk_perturb(rng, v, units)
            if isinstance(v, dict | list)
            else _perturb(rng, units, k, v)
            for k, v in data.items()
        }
    if isinstance(data, list):
        return [_walk_perturb(rng, v, units) for v in data]
    return data


def generated(rng: random.Random, raw: dict[str, Any]) -> dict[str, Any]:
    """A scenario inside the documented ranges built on a seed's machine and operation."""
    units = raw.get("units", "us")
    data = _walk_perturb(rng, copy.deepcopy(raw), units)
    segs = data["segment"]
    data["segment"] = [copy.deepcopy(rng.choice(segs)) for _ in range(rng.randint(1, 12))]
    for s in data["segment"]:
        s.update(_walk_perturb(rng, s, units))
        s["soil"] = rng.choice(["fine", "coarse"])
        s["traffic"] = rng.choice(["single", "multiple"])
    tracked = data["vehicle"].get("kind") == "tracked_skidder"
    if rng.random() < 0.2:
        data["max_load"] = {}
    if not tracked and rng.random() < 0.3:
        data.setdefault("model", {})["traction"] = rng.choice(["ashmore", "brixius", "wismer_luth"])
    if not tracked and rng.random() < 0.3:
        data["operation"]["stopping_distance"] = rng.uniform(1, 60)
    if rng.random() < 0.1:
        data.setdefault("model", {})["log"] = "rigid"
    if rng.random() < 0.5:
        fu.part_d(rng, data)
    return data


# --------------------------------------------------------------------------- checks
def _numbers(data: Any, at: str = "") -> Iterator[tuple[str, Any]]:
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _numbers(v, f"{at}.{k}" if at else str(k))
    elif isinstance(data, list):
        for v in data:
            yield from _numbers(v, f"{at}[*]")
    else:
        yield at, data


def _inside(path: str, table: str) -> bool:
    """``path`` is ``table`` or a field of it (``scenario`` holds everything)."""
    return table in ("", "scenario") or path == table or path.startswith((table + ".", table + "["))


def _names(path: str, line: str, kind: str | None, loc: Loc) -> bool:
    """The line at ``path`` names the mutated field ``loc``."""
    target, name = fmt(loc), str(loc[-1])
    if _inside(path, target) or target in line:  # the field, a part of it, or its path
        return True
    if name in DIST_KEYS and (_inside(target, path) or fmt(loc[:-1]) in line):
        return True  # a distribution's parameter: refused at (or naming) the field it is on
    if path.rpartition(".")[0] == target.rpartition(".")[0] and name in line:
        return True  # a rule between two fields of one table (low below high), at the other
    if not _inside(target, path):
        return kind == "missing" and _inside(path, fmt(loc[:-1]))  # what it made required
    # a table holding the field: its name in the line (cross-field rules, unknown names)
    spoken = name.replace("_", " ")
    unknown = "field" in line or "parameter" in line
    return name in line or spoken in line or kind in ("missing", "extra") and unknown


def _at_field(path: str, target: str) -> bool:
    """A line at ``path`` is at the field ``target`` or at a part of it."""
    return path == target or path.startswith((target + ".", target + "["))


def _unechoable(kind: str | None, loc: Loc) -> bool:
    """An unknown name no line may echo in full (over 100 characters, or not valid
    Unicode): refused at its table, with the name cut or escaped."""
    name = str(loc[-1])
    return kind == "extra" and (len(name) > 100 or not name.isprintable() or not name.isascii())


def _strictly_at_field(problems: list[str], kind: str | None, loc: Loc) -> bool:
    """Some line of the refusal starts with the mutated field's path (issue 24: a rule
    between fields is said at each of them); for a distribution's parameter, the path of
    the field it is on or of one of its parameters (a distribution is the field's value:
    "no probability within the field's range" is said at the field). A missing field,
    whose refusal may be a rule of its table ("give at least one of …"), and an
    unechoable name are spared."""
    target = fmt(loc)
    if kind == "missing" or _unechoable(kind, loc) or not target:
        return True
    if str(loc[-1]) in DIST_KEYS:  # a parameter: its distribution is the field's value
        target = fmt(loc[:-1])
    starts = (m.group(1) for line in problems if (m := PATH_RE.match(line)) is not None)
    return any(_at_field(p, target) for p in starts)


def check_refusal(problems: list[str], kind: str | None, loc: Loc | None) -> str | None:
    """None when the refusal is well formed, else the failure's key."""
    if not problems:
        return "refusal_without_problems"
    named = False
    for line in problems:
        if len(line) > 1000:
            return "refusal_line_too_long"
        try:
            line.encode("utf-8")
        except UnicodeEncodeError:
            return "refusal_not_utf8"
        if MORE_RE.match(line):
            continue
        m = PATH_RE.match(line)
        if m is None:
            return "refusal_line_without_path"
        if loc is not None and _names(m.group(1), line, kind, loc):
            named = True
    if loc is not None and not named:
        return "refusal_names_another_field"
    if loc is not None and not _strictly_at_field(problems, kind, loc):
        return "refusal_not_at_the_field"
    return None


def check_result(sc: Any, curves: Any, result: Any) -> str | None:
    """None when every number is finite and every summary null has its reason."""
    dump = result.model_dump(mode="python")
    for at, value in _numbers(dump):
        if isinstance(value, float) and not math.isfinite(value):
            return f"non_finite:{at}"
    codes = {d.code for d in result.diagnostics}
    if curves is not None and "not_finite" not in codes:
        for c in curves:
            if not all(math.isfinite(float(x)) for x in c):
                return "non_finite:rut_curve"
    summary = dump.get("summary")
    if summary is not None:
        codes = {d["code"] for d in dump["diagnostics"]}
        for unit in ("mbf", "ccf", "m3"):
            given = getattr(sc.operation, f"weight_per_{unit}") is not None
            for field in (f"production_{unit}_per_hour", f"cost_per_{unit}"):
                if given and summary.get(field) is None and not codes & REASONS:
                    return f"null_without_diagnostic:summary.{field}"
    try:
        result.to_json().encode("utf-8")
        json.dumps(result.in_units("si").to_dict(), allow_nan=False).encode("utf-8")
    except (UnicodeEncodeError, ValueError) as exc:
        return f"json:{type(exc).__name__}"
    return check_text(sc, result)


def check_text(sc: Any, result: Any) -> str | None:
    """The table ``skidpc run`` prints and the CSV it writes: made without an exception,
    the title printed as written (never read as markup); None when so."""
    import io

    from skidpc.export import result_csv
    from skidpc.report import print_result
    from skidpc.writers import literal_console

    console = literal_console(file=io.StringIO(), width=200, highlight=False)
    print_result(result, console, "fuzz.toml")
    text = console.file.getvalue()
    result_csv(result, "fuzz.toml")
    title = " ".join(sc.title.split("\n")[0][:20].split())
    if result.segments and title and title not in " ".join(text.split()):
        return "table:title_not_printed_as_written"
    return None


class CaseTimeoutError(Exception):
    pass


def _alarm(signum: int, frame: Any) -> None:
    raise CaseTimeoutError


def _where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    inside = [f for f in frames if "skidpc" in f.filename] or frames
    last = inside[-1] if inside else None
    at = f"{Path(last.filename).name}:{last.name}" if last else "?"
    return f"exception:{type(exc).__name__}:{at}"


def _deterministic(
    raw: Any, kind: str | None, loc: Loc | None, value: Any, slow: list[str]
) -> tuple[str, str | None]:
    """Load, run (with rut curves) and encode one scenario."""
    import skidpc
    from skidpc.analysis import rut_curves
    from skidpc.scenario import scenario_in_units

    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        try:
            sc = fu._timed("load", lambda: skidpc.load(raw), slow)
        except skidpc.ScenarioError as exc:
            return fu._refusal(exc, kind, loc, value, check_refusal)
        if kind == "to_si":  # a valid US scenario written in SI must stay valid
            try:
                sc = skidpc.load(scenario_in_units(sc, "si"))
            except skidpc.ScenarioError as exc:
                return "refused", "si_form_refused:" + exc.problems[0][:60]
        result, curves, _ = fu._timed("run", lambda: rut_curves(sc), slow)
    outcome = "ran" if result.ok else "ran_error"
    nulled = sorted({d.code for d in result.diagnostics} & {"not_finite", "cost_undefined"})
    if nulled:  # a result with nulls and their reasons: counted apart, not a failure
        outcome += "+" + "+".join(nulled)
    if seen:  # a warning on the terminal (an error under python -W error)
        w = seen[0]
        return outcome, f"warning:{w.category.__name__}:{Path(w.filename).name}:{w.lineno}"
    return outcome, fu._timed("to_json", lambda: check_result(sc, curves, result), slow)


def run_case(
    raw: Any, kind: str | None, loc: Loc | None, budget: float, value: Any = None
) -> tuple[str, str | None]:
    """(outcome, failure key or None) of one case (``value``: the mutated value)."""
    signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, budget)
    slow: list[str] = []
    try:
        if isinstance(raw, fu.UncertainCase):
            with warnings.catch_warnings(record=True) as seen:
                warnings.simplefilter("always")
                outcome, failure = fu.run_uncertain(raw, kind, loc, check_refusal)
            if seen and failure is None:
                w = seen[0]
                failure = f"warning:{w.category.__name__}:{Path(w.filename).name}:{w.lineno}"
        else:
            outcome, failure = _deterministic(raw, kind, loc, value, slow)
        return outcome, failure or (slow[0] if slow else None)
    except CaseTimeoutError:
        return "timeout", "timeout"
    except Exception as exc:  # the harness's purpose: every exception is a finding
        return "exception", _where(exc)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)


def describe(value: Any) -> str:
    if isinstance(value, list) and value and isinstance(value[0], list):
        return "[[[...]]] (deeply nested)"
    try:
        text = ascii(value)
    except ValueError:
        text = f"<int of {value.bit_length()} bits>"
    return text if len(text) <= 80 else text[:77] + "..."


def cases(n: int, seed: int) -> Iterator[tuple[int, Any, str | None, Loc | None, str, Any]]:
    """(i, raw, mutation kind or None, location or None, description, value) of n cases."""
    rng = random.Random(seed)
    pool = seeds()
    uncertain_pool = pool + seeds(UNCERTAIN_GLOBS)
    for i in range(n):
        if rng.random() < UNCERTAIN_SHARE:
            case, kind, loc, text = fu.uncertain_case(rng, uncertain_pool, mutation)
            yield i, case, kind, loc, text, case.value
            continue
        name, raw = pool[rng.randrange(len(pool))]
        if rng.random() < 0.25:
            to_si = raw.get("units", "us") == "us" and rng.random() < 0.3
            kind = "to_si" if to_si else None
            yield i, generated(rng, raw), kind, None, f"{name}: generated" + " to SI" * to_si, None
        else:
            if rng.random() < 0.3:
                raw = fu.part_d(rng, copy.deepcopy(raw))
            data, kind, loc, value = mutation(rng, raw)
            text = f"{name}: {kind} {ascii(fmt(loc))[1:-1][:120]} = {describe(value)}"
            yield i, data, kind, loc, text, value


def _worker(args: tuple[int, int, int, float]) -> dict[str, Any]:
    start, count, seed, budget = args
    outcomes: Counter[str] = Counter()
    failures: dict[str, tuple[int, str]] = {}
    slowest = (0.0, "")
    for i, raw, kind, loc, text, value in cases(start + count, seed):
        if i < start:
            continue
        t0 = time.perf_counter()
        outcome, failure = run_case(raw, kind, loc, budget, value)
        took = time.perf_counter() - t0
        if took > slowest[0]:
            slowest = (took, text)
        outcomes[outcome] += 1
        if "+not_finite" in outcome:  # where the equations overflow: examples to read
            key = "note:not_finite:" + ("generated" if kind is None else str(kind))
            if key not in failures or len(text) < failures[key][0]:
                failures[key] = (len(text), text)
            failures[key + "#count"] = (failures.get(key + "#count", (0, ""))[0] + 1, "")
        if failure is not None:
            outcomes["failures"] += 1
            size = len(text)
            if failure not in failures or size < failures[failure][0]:
                failures[failure] = (size, text)
            failures[failure + "#count"] = (failures.get(failure + "#count", (0, ""))[0] + 1, "")
    return {"outcomes": dict(outcomes), "failures": failures, "slowest": slowest}


def fuzz(n: int, seed: int, budget: float = 10.0, workers: int = 1) -> dict[str, Any]:
    """Run ``n`` cases; counts by outcome and the distinct failures (count, example)."""
    chunks = max(1, workers)
    step = -(-n // chunks)
    jobs = [(k * step, min(step, n - k * step), seed, budget) for k in range(chunks)]
    jobs = [j for j in jobs if j[1] > 0]
    if workers > 1:
        import multiprocessing

        with multiprocessing.get_context("fork").Pool(workers) as pool:
            parts = pool.map(_worker, jobs)
    else:
        parts = [_worker(j) for j in jobs]
    outcomes: Counter[str] = Counter()
    merged: dict[str, dict[str, Any]] = {}
    for part in parts:
        outcomes.update(part["outcomes"])
        for key, (size, text) in part["failures"].items():
            if key.endswith("#count"):
                continue
            entry = merged.setdefault(key, {"count": 0, "example": text, "size": size})
            entry["count"] += part["failures"][key + "#count"][0]
            if size < entry["size"]:
                entry.update(example=text, size=size)
    for entry in merged.values():
        del entry["size"]
    notes = {k: merged.pop(k) for k in [k for k in merged if k.startswith("note:")]}
    took, text = max(part["slowest"] for part in parts)
    return {
        "cases": n,
        "seed": seed,
        "outcomes": dict(outcomes),
        "failures": merged,
        "notes": notes,
        "slowest_case": {"seconds": round(took, 3), "example": text},
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--budget", type=float, default=10.0, help="seconds per case")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--report", type=Path, help="write the figures as JSON here")
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    report = fuzz(args.n, args.seed, args.budget, args.workers)
    report["seconds"] = round(time.perf_counter() - t0, 1)
    print(f"{report['cases']} cases, seed {report['seed']}, {report['seconds']} s")
    for outcome, count in sorted(report["outcomes"].items()):
        print(f"  {outcome:12s} {count}")
    for key, entry in sorted(report["notes"].items()):
        print(f"  {key} {entry['count']}, e.g. {entry['example']}")
    slow = report["slowest_case"]
    print(f"  slowest case {slow['seconds']} s (budget {args.budget} s): {slow['example']}")
    print(f"distinct failures: {len(report['failures'])}")
    for key, entry in sorted(report["failures"].items(), key=lambda kv: -kv[1]["count"]):
        print(f"  {entry['count']:6d}  {key}\n          e.g. {entry['example']}")
    if args.report is not None:
        args.report.write_text(json.dumps(report, indent=2, ensure_ascii=True) + "\n")
    return 1 if report["failures"] else 0


if __name__ == "__main__":
    sys.exit(main())

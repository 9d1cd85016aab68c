"""Batch runs: a table of variants, one row each, through the array path (``skidpc batch``).

A table (a pandas DataFrame, read from CSV or Parquet by :func:`read_table`) has one column
per field path (``vehicle.weight``, ``operation.turn_weight``, ``segment[2].cone_index``,
``segment[*].cone_index``), optionally ``scenario`` (a scenario file, relative to the
table's folder) and ``vehicle.preset`` (a catalogue machine). :func:`run_batch` gives one
result row per input row, in input order; every row is validated like a file and a bad row
is reported with its row number and the field path, without stopping the others.

How rows are evaluated: rows are grouped by their base (scenario file, preset and any text
value that changes the scenario's structure, e.g. ``operation.suspension``); one base
scenario is built per group, and bases of one kind and segment count that differ only in
numbers are merged (:mod:`.merge`). The rows of a base are split by which columns they give
(an empty cell keeps the base value) and then into partitions of at most
:data:`PARTITION_ROWS` rows, and each partition is one :func:`skidpc.sweep` — one
evaluation of the array core — of its own table (:meth:`Part.table`). With a
``dask.distributed`` client the same partitions are tasks that call :func:`run_batch` on
that table on a worker, so the results are identical to an in-process run.

Modules: :mod:`.cells` (reading cells), :mod:`.files` (tables on disk), :mod:`.merge`,
:mod:`.mc` (Monte Carlo per row).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..api import MAX_SWEEP_EVALUATIONS, SUMMARY_FIELDS, PresetResolver, sweep
from ..file_names import name_problem
from ..scenario import Scenario, ScenarioError, read_raw
from ..scenario.distributions import Distributions
from ..scenario.paths import parse_path
from ..uncertainty import UncertainScenario, load_uncertain
from .cells import Cells, column_values, covers, is_missing, name_of
from .files import (
    OUTPUT_SUFFIXES,
    TABLE_SUFFIXES,
    TableError,
    read_table,
    with_units,
    write_table,
)
from .merge import merge

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = [
    "MAX_LOAD_COLUMNS",
    "OUTPUT_SUFFIXES",
    "PARTITION_ROWS",
    "PARTITION_ROWS_SEARCH",
    "Options",
    "PRESET",
    "SCENARIO",
    "TABLE_SUFFIXES",
    "TableError",
    "read_table",
    "run_batch",
    "with_units",
    "write_table",
]

SCENARIO = "scenario"
PRESET = "vehicle.preset"
#: Rows of one base and one set of given columns per evaluation (and per Dask task).
PARTITION_ROWS = 2_500
#: The same with ``max_load`` (a search per row, some 40-150 ms) or ``mc`` (a Monte Carlo
#: per row): small tasks keep every Dask worker busy and the progress bar moving.
PARTITION_ROWS_SEARCH = 20
#: Columns added by ``max_load=True`` (extensions.md C-3, in the row's units).
MAX_LOAD_COLUMNS = ("max_load", "max_load_binding", "max_load_segment")
_RESULT_COLUMNS = ("units", "ok", "error_code", "error_segment", "error_message")

Progress = Callable[[int], None]


# --------------------------------------------------------------------------- cells
def field_columns(table: pd.DataFrame) -> list[str]:
    """The table's field-path columns (all but ``scenario``); raises :class:`TableError`
    naming every column that is no field path."""
    problems: list[str] = []
    paths: list[str] = []
    twice = table.columns[table.columns.duplicated()].unique().tolist()
    problems += [f"column {name}: given twice" for name in twice]
    for name in table.columns:
        if name == SCENARIO:
            continue
        if not isinstance(name, str):
            problems.append(f"column {name!r}: a column is named by a field path")
            continue
        try:
            parse_path(name)
        except ScenarioError as exc:
            problems += [f"column {p}" for p in exc.problems]
            continue
        paths.append(name)
    if problems:
        raise TableError(problems)
    return paths


# --------------------------------------------------------------------------- plan
@dataclass
class Group:
    """Rows of one base scenario (or the reason no base could be made for them)."""

    base: Scenario | None
    refusal: str | None
    positions: list[int] = field(default_factory=list)
    distributions: Distributions = field(default_factory=Distributions)

    def uncertain(self) -> UncertainScenario:
        assert self.base is not None
        return UncertainScenario(self.base, self.distributions)


@dataclass(frozen=True)
class Options:
    """What each row gets besides its run: the maximum load, Monte Carlo draws."""

    max_load: bool = False
    mc: int | None = None
    seed: int | None = 1


@dataclass(frozen=True)
class Part:
    """Rows of one base (or of bases merged with it) that give the same columns, evaluated
    in one sweep; ``extra`` holds each row's own base's values of the paths in which merged
    bases differ (:mod:`.merge`), applied before the row's cells."""

    group: int
    columns: tuple[str, ...]
    positions: npt.NDArray[np.intp]
    extra: dict[str, list[Any]] = field(default_factory=dict)

    def table(self, table: pd.DataFrame) -> pd.DataFrame:
        """The part's rows as a table of their own: the extra columns, then the cells."""
        import pandas as pd

        sub = table.iloc[self.positions][list(self.columns)].reset_index(drop=True)
        return pd.concat([pd.DataFrame(self.extra), sub], axis=1) if self.extra else sub


class _Bases:
    """Builds (and caches) the base scenario of each (scenario file, preset, fixed values)."""

    def __init__(self, base: Any, root: Path, resolver: PresetResolver | None) -> None:
        self.base, self.root, self.resolver = base, root, resolver
        self.raw: dict[str | None, Any] = {}

    def raw_of(self, source: str | None) -> tuple[Any, str]:
        if source is None:
            if isinstance(self.base, UncertainScenario):
                return self.base.scenario.model_dump(exclude_none=True), "scenario"
            if isinstance(self.base, Scenario):
                return self.base.model_dump(exclude_none=True), "scenario"
            if isinstance(self.base, Mapping):
                return dict(self.base), "scenario"
            if self.base is None:
                raise ScenarioError(SCENARIO, ["no scenario: give a scenario column or a base"])
            source_name = str(self.base)
            path = Path(self.base)
        else:
            source_name, path = source, self.root / source
        if source not in self.raw:
            self.raw[source] = _read_file(path, source_name)
        return self.raw[source], source_name

    def given(self) -> UncertainScenario | None:
        """The base given as a scenario object, with its distributions (if any)."""
        if isinstance(self.base, UncertainScenario):
            return self.base
        if isinstance(self.base, Scenario):
            return UncertainScenario(self.base, Distributions())
        return None

    def build(
        self, source: str | None, preset: str | None, fixed: tuple[Any, ...]
    ) -> UncertainScenario:
        given = self.given() if source is None else None
        if given is not None and preset is None:
            unc = given
        else:
            raw, name = self.raw_of(source)
            if preset is not None:  # the catalogue machine replaces the base's [vehicle]
                if not isinstance(raw, Mapping):
                    raise ScenarioError(name, ["not a scenario (a table of tables)"])
                raw = {**raw, "vehicle": {"preset": preset}}
            try:
                unc = load_uncertain(raw, self.resolver)
            except ScenarioError as exc:
                raise ScenarioError(name, exc.problems) from None
            if given is not None:  # the given base's distributions, but the machine's
                fields = {
                    p: d for p, d in given.distributions.items() if p.split(".")[0] != "vehicle"
                }
                unc = UncertainScenario(
                    unc.scenario, Distributions(fields, given.distributions.correlate_segments)
                )
        if not fixed:
            return unc
        return UncertainScenario(unc.scenario.replace(dict(fixed)), unc.distributions)


#: Characters of a scenario cell a refusal shows (the rest is counted, not echoed).
SHOWN_NAME = 100


def _read_file(path: Path, name: str) -> Any:
    """``read_raw`` of a scenario file; a name that cannot be looked up (a part of it
    over 255 bytes, a NUL byte; :func:`skidpc.file_names.lookup_problem`) is refused as a
    :class:`ScenarioError` of the ``scenario`` cell, a line with at most
    :data:`SHOWN_NAME` characters of the name."""
    problem = name_problem(path)  # looked up first: read_raw would word it without the cell
    if problem is None:
        return read_raw(path)  # "file not found", in read_raw's words, when it is not there
    shown = repr(name[:SHOWN_NAME])
    if len(name) > SHOWN_NAME:
        shown += f"… ({len(name)} characters)"
    raise ScenarioError(SCENARIO, [f"{SCENARIO} = {shown}: {problem}"])


def _names(table: pd.DataFrame, column: str) -> list[str | None]:
    """Each row's scenario file or preset name (None where empty or absent)."""
    import pandas as pd

    if column not in table.columns:
        return [None] * len(table)
    codes, uniques = pd.factorize(table[column], use_na_sentinel=True)
    names = [name_of(v) for v in uniques]
    return [None if c < 0 else names[c] for c in codes.tolist()]


def plan(
    table: pd.DataFrame,
    base: Any,
    root: Path,
    resolver: PresetResolver | None,
    partition_rows: int = PARTITION_ROWS,
) -> tuple[list[Group], list[Part]]:
    """The groups (one base each) and the parts (one sweep each) of ``table``."""
    paths = [p for p in field_columns(table) if p != PRESET]
    if SCENARIO not in table.columns and base is None:
        raise TableError(["no scenario: give a 'scenario' column or a base scenario"])
    n = len(table)
    cells = {p: Cells.of(p, table[p]) for p in paths}
    texts = {p: c.fixed for p, c in cells.items() if c.fixed is not None}
    given = np.zeros((n, len(paths)), dtype=bool)
    for j, c in enumerate(cells.values()):
        given[:, j] = c.given
    pattern = np.unique(given, axis=0, return_inverse=True)[1].reshape(-1).tolist()
    groups, row_group, patterns = _assign(table, base, root, resolver, texts, pattern)
    lead, extra = merge([None if g.base is None else (g.base, g.distributions) for g in groups])
    sets: dict[tuple[int, int], list[int]] = {}
    for (g, k), rows in patterns.items():
        if groups[g].base is not None:
            sets.setdefault((lead[g], k), []).extend(rows)
    parts = []
    for (g, _), rows in sets.items():
        rows.sort()
        columns = tuple(p for j, p in enumerate(paths) if given[rows[0], j])
        drawn = [p for p in extra[g] if not any(covers(c, p) for c in columns)]
        for start in range(0, len(rows), partition_rows):
            chunk = np.asarray(rows[start : start + partition_rows], dtype=np.intp)
            values = {p: [extra[row_group[i]][p] for i in chunk] for p in drawn}
            parts.append(Part(g, columns, chunk, values))
    return groups, parts


def _assign(
    table: pd.DataFrame,
    base: Any,
    root: Path,
    resolver: PresetResolver | None,
    texts: dict[str, list[Any]],
    pattern: list[int],
) -> tuple[list[Group], list[int], dict[tuple[int, int], list[int]]]:
    """Each row's group (one base each, built here) and the rows of each (group, given
    columns) pattern."""
    sources, presets = _names(table, SCENARIO), _names(table, PRESET)
    bases = _Bases(base, root, resolver)
    groups: list[Group] = []
    index: dict[tuple[Any, ...], int] = {}
    row_group: list[int] = []
    patterns: dict[tuple[int, int], list[int]] = {}
    for i in range(len(table)):
        fixed = tuple((p, f[i]) for p, f in texts.items() if f[i] is not None)
        key = (sources[i], presets[i], fixed)
        if key not in index:
            index[key] = len(groups)
            try:
                unc = bases.build(*key)
                groups.append(Group(unc.scenario, None, distributions=unc.distributions))
            except ScenarioError as exc:
                groups.append(Group(None, _refusal_text(exc)))
        g = index[key]
        groups[g].positions.append(i)
        row_group.append(g)
        patterns.setdefault((g, pattern[i]), []).append(i)
    return groups, row_group, patterns


def _refusal_text(exc: ScenarioError) -> str:
    lines = "; ".join(exc.problems)
    prefix = exc.source if exc.source not in ("scenario", "replace") else ""
    return f"{prefix}: {lines}" if prefix else lines


# --------------------------------------------------------------------------- evaluation
def _evaluate(
    group: Group, variations: dict[str, npt.NDArray[Any]], n: int, options: Options
) -> pd.DataFrame:
    """One sweep of ``n`` variants of the group's base: the result columns, rows 0..n-1."""
    base = group.base
    assert base is not None
    swept = variations or {"operation.turn_weight": np.full(n, base.operation.turn_weight)}
    if options.max_load:  # a search over its budget stops the batch before the sweep
        _check_max_load_budget(base, variations)
    try:
        frame = _swept(base, swept, n)
    except ScenarioError as exc:  # a path this base does not have (a segment, a field…)
        return _refused(n, base.units, "; ".join(exc.problems))
    frame.insert(0, "units", base.units)
    frame = frame.drop(columns=list(swept))
    if options.max_load:
        _add_max_load(frame, base, variations)
    if options.mc is not None:
        from .mc import add_mc

        add_mc(frame, base, group.distributions, variations, options.mc, options.seed)
    return frame


def _swept(base: Scenario, swept: dict[str, npt.NDArray[Any]], n: int) -> pd.DataFrame:
    """:func:`skidpc.sweep` of the ``n`` variants in chunks of at most
    :data:`~skidpc.api.MAX_SWEEP_EVALUATIONS` segment evaluations (rows are independent:
    the same numbers as one sweep)."""
    import pandas as pd

    rows = max(1, MAX_SWEEP_EVALUATIONS // len(base.segment))
    if n <= rows:
        return sweep(base, swept, messages=True)
    frames = [
        sweep(base, {p: v[i : i + rows] for p, v in swept.items()}, messages=True)
        for i in range(0, n, rows)
    ]
    return pd.concat(frames, ignore_index=True)


def _check_max_load_budget(base: Scenario, variations: dict[str, npt.NDArray[Any]]) -> None:
    """Refuse the batch before anything is evaluated when the search of any row would be
    over :data:`~skidpc.analysis.maxload.MAX_SEARCH_EVALUATIONS`: the search's grid grows
    with the machine's weight, so the row of the heaviest machine is the one checked."""
    from ..analysis.maxload import check_budget

    weights = variations.get("vehicle.weight")
    heaviest = base
    if weights is not None and len(weights):
        numbers = np.asarray(weights, dtype=float)
        finite = numbers[np.isfinite(numbers)]
        if finite.size and finite.max() > base.vehicle.weight:
            try:
                heaviest = base.replace({"vehicle.weight": float(finite.max())})
            except ScenarioError:  # an invalid weight: that row is refused on its own
                heaviest = base
    check_budget(heaviest.to_us())


def _add_max_load(
    frame: pd.DataFrame, base: Scenario, variations: dict[str, npt.NDArray[Any]]
) -> None:
    from ..api import max_load

    found: list[tuple[float, str | None, int]] = []
    for k, code in enumerate(frame["error_code"].tolist()):
        if code == "invalid_input":
            found.append((math.nan, None, -1))
            continue
        sc = base.replace({p: v[k] for p, v in variations.items()}) if variations else base
        ml = max_load(sc)
        weight = math.nan if ml.turn_weight is None else ml.turn_weight
        found.append((weight, ml.binding, -1 if ml.segment is None else ml.segment))
    weights, bindings, segments = zip(*found, strict=True) if found else ((), (), ())
    frame["max_load"] = np.asarray(weights, dtype=float)
    frame["max_load_binding"] = np.asarray(bindings, dtype=object)
    frame["max_load_segment"] = np.asarray(segments, dtype=np.int64)


def _refused(n: int, units: str | None, message: str) -> pd.DataFrame:
    import pandas as pd

    return pd.DataFrame(
        {
            "units": np.full(n, units, dtype=object),
            "ok": np.zeros(n, dtype=bool),
            "error_code": np.full(n, "invalid_input", dtype=object),
            "error_segment": np.full(n, -1, dtype=np.int64),
            "error_message": np.full(n, message, dtype=object),
        }
    )


def evaluate_part(table: pd.DataFrame, part: Part, group: Group, options: Options) -> pd.DataFrame:
    """The result columns of one part's rows (in the part's order), evaluated on the part's
    own table (:meth:`Part.table`), as a Dask worker evaluates it."""
    sub = part.table(table)
    rows = np.arange(len(sub), dtype=np.intp)
    variations = {p: column_values(sub[p], rows) for p in sub.columns}
    return _evaluate(group, variations, rows.size, options)


# --------------------------------------------------------------------------- run
def run_batch(
    table: pd.DataFrame,
    base: Scenario | UncertainScenario | str | Path | Mapping[str, Any] | None = None,
    *,
    root: Path | None = None,
    max_load: bool = False,
    mc: int | None = None,
    seed: int | None = 1,
    client: Any = None,
    progress: Progress | None = None,
    preset_resolver: PresetResolver | None = None,
    row_numbers: Sequence[int] | None = None,
    partition_rows: int | None = None,
) -> pd.DataFrame:
    """Every row of ``table`` as a variant of its base scenario; one result row per input
    row, in input order.

    table : columns named by field path (values in the base scenario's units), optionally
        ``scenario`` (a file relative to ``root``, default the working folder) and
        ``vehicle.preset`` (a catalogue machine: it replaces the base's ``[vehicle]``
        table; the row's other ``vehicle.*`` cells then apply). An empty cell keeps the
        base value.
    base : the scenario of rows without a ``scenario`` cell (a :class:`Scenario`, an
        :class:`~skidpc.uncertainty.UncertainScenario`, a file or a mapping of its tables).
    max_load : also give each row's maximum load (C-3), its binding constraint and segment.
    mc, seed : also ``mc`` Monte Carlo draws per row of its scenario's distributions
        (:mod:`skidpc.batch.mc`), seeded by ``seed``; the ``mc.`` columns.
    client : a ``dask.distributed.Client``; the partitions are then tasks calling this
        function on the workers (which need skidpc installed), gathered in input order.
    progress : called with the number of rows each finished partition held.
    row_numbers : the numbers messages give the rows (default 1, 2, … as a user counts).
    partition_rows : rows per evaluation and per task (default :data:`PARTITION_ROWS`, or
        :data:`PARTITION_ROWS_SEARCH` with ``max_load`` or ``mc``); the results do not
        depend on it.

    Returns the ``row`` number, the table's columns, ``units``, ``ok``, ``error_code``,
    ``error_segment`` (1-based, -1 for none), ``error_message`` (``"row N: …"``, with the
    field path for a refused row), the summary fields, with ``max_load`` the columns of
    :data:`MAX_LOAD_COLUMNS`, with ``mc`` the ``mc.`` columns, and ``rut[j].passes`` when
    a base asks for rut depth (-1 where the row has none). Raises :class:`TableError` for
    a table that cannot be run at all.
    """
    import pandas as pd

    n = len(table)
    numbers = np.arange(1, n + 1) if row_numbers is None else np.asarray(row_numbers)
    if numbers.shape != (n,):
        raise ValueError("row_numbers: give one number per row")
    if mc is not None and mc < 1:
        raise ValueError("mc: give at least 1 draw")
    options = Options(max_load, mc, seed)
    slow = max_load or mc is not None
    size = partition_rows or (PARTITION_ROWS_SEARCH if slow else PARTITION_ROWS)
    groups, parts = plan(table, base, root or Path.cwd(), preset_resolver, size)
    tick = progress or (lambda _: None)
    pieces = _refusals(groups, tick)
    if client is None:
        for part in parts:
            frame = evaluate_part(table, part, groups[part.group], options)
            pieces.append(_placed(frame, part.positions))
            tick(part.positions.size)
    else:
        pieces += _on_dask(client, table, groups, parts, numbers, options, tick)
    results = _assemble(pieces, n, options)
    messages = results["error_message"].to_numpy(dtype=object)
    results["error_message"] = [
        None if is_missing(m) else f"row {k}: {m}" for k, m in zip(numbers, messages, strict=True)
    ]
    inputs = table.reset_index(drop=True)
    return pd.concat([pd.DataFrame({"row": numbers.astype(np.int64)}), inputs, results], axis=1)


def _refusals(groups: list[Group], tick: Progress) -> list[pd.DataFrame]:
    pieces = []
    for g in groups:
        if g.refusal is not None:
            units = g.base.units if g.base is not None else None
            pieces.append(_placed(_refused(len(g.positions), units, g.refusal), g.positions))
            tick(len(g.positions))
    return pieces


def _placed(frame: pd.DataFrame, positions: Sequence[int] | npt.NDArray[np.intp]) -> pd.DataFrame:
    frame.index = np.asarray(positions, dtype=np.intp)
    return frame


def _on_dask(
    client: Any,
    table: pd.DataFrame,
    groups: list[Group],
    parts: list[Part],
    numbers: npt.NDArray[Any],
    options: Options,
    tick: Progress,
) -> list[pd.DataFrame]:
    """Each part as a task running :func:`run_batch` on a worker; the result columns."""
    from distributed import as_completed

    futures = {}
    for part in parts:
        rows = part.positions
        sub = part.table(table)
        future = client.submit(
            run_batch,
            sub,
            groups[part.group].uncertain(),
            max_load=options.max_load,
            mc=options.mc,
            seed=options.seed,
            row_numbers=numbers[rows],
            partition_rows=max(rows.size, 1),
            pure=False,
        )
        futures[future] = part
    pieces = []
    for future in as_completed(list(futures)):
        part = futures[future]
        done = future.result()
        frame = done.drop(columns=["row", *part.extra, *part.columns]).reset_index(drop=True)
        # the worker numbered the messages; run_batch numbers them once, for every row
        frame["error_message"] = [
            None if is_missing(m) else m.split(": ", 1)[1] for m in frame["error_message"]
        ]
        pieces.append(_placed(frame, part.positions))
        tick(part.positions.size)
    return pieces


def _rut_order(name: str) -> int:
    return int(name[len("rut[") : name.index("]")])


def _assemble(pieces: list[pd.DataFrame], n: int, options: Options) -> pd.DataFrame:
    """The result columns of every row, in input order, with one dtype per column."""
    import pandas as pd

    from .mc import column_key

    frame = pd.concat(pieces).sort_index() if pieces else pd.DataFrame(index=range(n))
    frame = frame.reindex(range(n))
    rut = sorted((c for c in frame.columns if c.startswith("rut[")), key=_rut_order)
    mc = sorted((c for c in frame.columns if c.startswith("mc.")), key=column_key)
    extra = MAX_LOAD_COLUMNS if options.max_load else ()
    frame = frame.reindex(columns=[*_RESULT_COLUMNS, *SUMMARY_FIELDS, *extra, *mc, *rut])
    frame["ok"] = frame["ok"].fillna(False).astype(bool)
    for name in ("error_segment", *rut, *(("max_load_segment",) if extra else ())):
        frame[name] = frame[name].fillna(-1).astype(np.int64)
    for name in (*SUMMARY_FIELDS, *(("max_load",) if extra else ()), *mc):
        frame[name] = frame[name].astype(float)
    text = ["units", "error_code", "error_message", *(["max_load_binding"] if extra else [])]
    for name in text:
        frame[name] = np.asarray([None if is_missing(v) else v for v in frame[name]], dtype=object)
    return frame.reset_index(drop=True)

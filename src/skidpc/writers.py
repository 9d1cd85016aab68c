"""Writers of big outputs (issue 24, item 3): the text rich and ``json`` write, quicker.

:func:`json_text` writes ``json.dumps(data, indent=2)``'s text with the C encoder;
:class:`TextTable` prints a table of plain cells as rich prints it, by its own writer when
it is big; :class:`Diagnostics` prints many diagnostics as rich prints them. Each gives the
same text as the slow way (``tests/test_scale_outputs.py`` compares them). Rich is imported
only when something is printed.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from itertools import filterfalse
from operator import itemgetter
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from rich.console import Console, ConsoleOptions, RenderResult
    from rich.table import Table
    from rich.text import Text


def json_text(data: Any, indent: int = 2, allow_nan: bool = False) -> str:
    """``json.dumps(data, indent=indent, allow_nan=allow_nan)``: the same text, made with the
    C encoder for every list and table of plain values (the standard library writes
    indented JSON in Python, some 2 µs a value: 10 s for the rut curves of 10,000
    segments)."""
    from json import encoder

    out: list[str] = []
    _write(data, 0, indent, out, {"allow_nan": allow_nan}, encoder)
    return "".join(out)


_SCALARS = frozenset((str, int, float, bool, type(None)))


def array_json(data: Any, newline: bool = False) -> bytes:
    """The JSON of ``data`` as UTF-8 bytes, indented by 2, whose long lists may be NumPy
    float arrays (C order), written by orjson straight from the arrays, each on one line
    (``"rut_depth_after_round_trip": [0.61,0.86,…]``): ``skidpc rut`` writes 5 million
    numbers for 10,000 segments: 92 MB so, 137 MB with a line a number. Non-finite
    numbers are null; numbers are spelt as :func:`skidpc.results.finite_json_text`
    spells them; text is UTF-8, not escaped. ``newline``: with a newline at the end
    (written with the text, not by copying it)."""
    import orjson

    option = orjson.OPT_INDENT_2 | orjson.OPT_APPEND_NEWLINE if newline else orjson.OPT_INDENT_2
    out: bytes = orjson.dumps(data, default=_one_line, option=option)
    return out


def _one_line(value: Any) -> Any:
    """orjson's ``default``: a NumPy array as its JSON on one line, put in as it is."""
    import numpy as np
    import orjson

    if isinstance(value, np.ndarray):
        return orjson.Fragment(orjson.dumps(value, option=orjson.OPT_SERIALIZE_NUMPY))
    raise TypeError(f"not JSON: {type(value).__name__}")


#: Items of the long list :func:`array_json_pieces` writes per orjson call.
ARRAY_JSON_CHUNK = 500


def array_json_pieces(
    data: dict[str, Any], key: str, newline: bool = False, chunk: int = ARRAY_JSON_CHUNK
) -> Iterator[bytes | memoryview]:
    """:func:`array_json` of ``data``, whose top-level ``key`` holds a long list, made and
    yielded ``chunk`` items at a time: the same bytes, joined, without the whole text in
    memory at once (92 MB for the rut curves of 10,000 segments, every page of it
    touched afresh). Each chunk is ``data`` with a slice of the list (the keys after
    ``key`` in the last chunk only); its items are its text between the line that opens
    the list (``\\n  "key": [\\n``: no string holds a raw newline, so the line is found
    only there) and the list's closing line."""
    import orjson

    items = data[key]
    if not isinstance(items, list) or len(items) <= chunk:
        yield array_json(data, newline)
        return
    names = list(data)
    head = {k: data[k] for k in names[: names.index(key)]}
    tail = {k: data[k] for k in names[names.index(key) + 1 :]}
    opening = b"\n  " + orjson.dumps(key) + b": [\n    "  # the items are indented by 4
    close = b"\n  ]\n}"  # the list's closing line, then the table's (no key after it)
    for at in range(0, len(items), chunk):
        last = at + chunk >= len(items)
        text = array_json(
            {**head, key: items[at : at + chunk], **(tail if last else {})}, newline and last
        )
        start = text.index(opening) + len(opening)
        if not (last or text.endswith(close)):
            raise AssertionError("array_json_pieces: an unexpected layout")  # never seen
        yield text[:start] if at == 0 else b",\n    "
        # a view, not a copy: the chunk's megabytes are written as orjson made them
        piece = memoryview(text)
        yield piece[start:] if last else piece[start : -len(close)]


def _write(
    data: Any, level: int, indent: int, out: list[str], seps: dict[Any, Any], encoder: Any
) -> None:
    """Append the indented JSON of ``data`` at depth ``level`` to ``out``."""
    if isinstance(data, dict):
        items: Any = data.items()
        if not data:
            out.append("{}")
            return
        plain = set(map(type, data.values())) <= _SCALARS and set(map(type, data)) <= {str}
    elif isinstance(data, list | tuple):
        items = data
        if not data:
            out.append("[]")
            return
        plain = set(map(type, data)) <= _SCALARS
    else:
        out.append(_scalar(data, seps["allow_nan"]))
        return
    inner = "\n" + " " * (indent * (level + 1))
    if level not in seps:  # the separators carry the newline and the indent
        seps[level] = encoder.JSONEncoder(
            separators=("," + inner, ": "), allow_nan=seps["allow_nan"]
        )
    c_encode = seps[level].encode
    if plain:  # one C call
        text = c_encode(data)
        out.append(text[0] + inner + text[1:-1] + "\n" + " " * (indent * level) + text[-1])
        return
    is_dict = isinstance(data, dict)
    out.append("{" if is_dict else "[")
    sep = inner
    run: dict[str, Any] = {}  # plain items of a table, written by one C call
    for item in items:
        if is_dict:
            key, item = item
            if type(key) is str and type(item) in _SCALARS:
                run[key] = item
                continue
            if run:
                out.append(sep + c_encode(run)[1:-1])
                sep, run = "," + inner, {}
            out.append(sep + encoder.encode_basestring_ascii(_key(key)) + ": ")
        else:
            out.append(sep)
        sep = "," + inner
        if type(item) in _SCALARS:
            out.append(_scalar(item, seps["allow_nan"]))
        else:
            _write(item, level + 1, indent, out, seps, encoder)
    if run:
        out.append(sep + c_encode(run)[1:-1])
    out.append("\n" + " " * (indent * level) + ("}" if is_dict else "]"))


def _key(key: Any) -> str:
    """A table key as the standard library's encoder turns it into a string."""
    if isinstance(key, str):
        return key
    if isinstance(key, float):
        return _scalar(key, True)
    if key is True or key is False or key is None:
        return {True: "true", False: "false", None: "null"}[key]
    if isinstance(key, int):
        return int.__repr__(key)
    raise TypeError(f"keys must be str, int, float, bool or None, not {type(key).__name__}")


def _scalar(value: Any, allow_nan: bool) -> str:
    """One plain value as the standard library's indented encoder writes it."""
    if isinstance(value, str):
        from json.encoder import encode_basestring_ascii

        return encode_basestring_ascii(value)
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, int):
        return int.__repr__(value)
    if isinstance(value, float):
        if math.isfinite(value):
            return float.__repr__(value)
        if not allow_nan:
            raise ValueError(f"Out of range float values are not JSON compliant: {value!r}")
        return "NaN" if value != value else "Infinity" if value > 0 else "-Infinity"
    raise TypeError(f"Object of type {type(value).__name__} is not JSON serializable")


#: A table of more cells than this is written by :class:`TextTable`'s own writer when
#: its columns fit the width at their natural widths (the same text as rich's, which
#: takes some 0.1 ms a cell); smaller tables go through rich.
FAST_CELLS = 2_000


class TextTable:
    """A table of plain-text cells (no markup) printed as rich prints a ``Table`` with a
    left-justified title: through rich when it is small, else by a plain writer that gives
    the same text (:data:`FAST_CELLS`). A table wider than the console is printed in
    blocks of as many data columns as fit, each block with the ``key_columns`` leading
    columns that name the rows (rich would squeeze every column to a few characters)."""

    def __init__(
        self,
        title: str,
        columns: list[tuple[str, str]],
        key_columns: int = 1,
        subtitle: str = "",
    ):
        self.title = title  # printed as written, as every cell (no rich markup)
        self.subtitle = subtitle  # a dim line under the title
        self.columns = columns  # (header, "left" | "right")
        self.key_columns = key_columns
        self.rows: list[list[str]] = []
        self.styles: list[str] = []
        self._made: tuple[list[int], list[list[str]]] | None = None  # _columns, once

    def add_row(self, *cells: str, style: str = "") -> None:
        self.rows.append(list(cells))
        self.styles.append(style)
        self._made = None

    def rich_table(self, first: int = 0, stop: int | None = None, title: bool = True) -> Table:
        """The rich ``Table`` of the key columns and data columns ``first:stop``."""
        return self._rich_table(self._keep(first, stop), title)

    def _rich_table(self, keep: list[int], title: bool) -> Table:
        from rich.table import Table
        from rich.text import Text

        table = Table(title=self.heading() if title else None, title_justify="left")
        for k in keep:
            header, justify = self.columns[k]
            table.add_column(Text(header), justify=justify)  # type: ignore[arg-type]
        for row, style in zip(self.rows, self.styles, strict=True):
            table.add_row(*(Text(row[k]) for k in keep), style=style)
        return table

    def heading(self) -> Text | None:
        """The title as rich prints a table's (style ``table.title``), its subtitle dim;
        None without a title."""
        if not self.title:
            return None
        from rich.text import Text

        heading = Text(self.title, style="table.title")
        if self.subtitle:
            heading.append("\n" + self.subtitle, style="dim")
        return heading

    def _keep(self, first: int, stop: int | None) -> list[int]:
        n, k = len(self.columns), self.key_columns
        end = n if stop is None else min(n, k + stop)
        return [*range(k), *range(k + first, end)]

    def _blocks(self, max_width: int) -> list[tuple[list[int], list[int], bool]] | None:
        """The blocks of columns printed at ``max_width``, each as (columns, widths, with
        the title): the whole table when it fits (and is big enough for the plain
        writer), else as many data columns a block as fit, the key columns in each (a
        grid of 40 segments is not squeezed to 4 characters a column); None when rich
        prints the table as it is (small and fitting, or too narrow a width for even one
        data column beside the key columns)."""
        widths = self._widths()
        n = len(widths)
        small = self._small()
        if sum(widths) + n + 1 <= max_width:
            return None if small else [(list(range(n)), widths, True)]
        if (
            small
            and sum(self._narrowest_keys()) + sum(widths[self.key_columns :]) + n + 1 <= max_width
        ):
            return None  # rich fits it by wrapping the row names
        data = n - self.key_columns
        key = widths[: self.key_columns]
        widest = max(widths[self.key_columns :], default=0) + 1
        per = (max_width - sum(key) - len(key) - 1) // widest
        if data <= 1 or per < 1:
            return None
        blocks = []
        for first in range(0, data, per):
            keep = self._keep(first, first + per)
            blocks.append((keep, [widths[k] for k in keep], first == 0))
        return blocks

    def _small(self) -> bool:
        """Few enough cells for rich to print (:data:`FAST_CELLS`)."""
        return len(self.columns) * (len(self.rows) + 1) <= FAST_CELLS

    def _narrowest_keys(self) -> list[int]:
        """The key columns' widths with their texts wrapped at every space (their longest
        word), padding included: as narrow as rich makes them before it cuts cells."""
        k = self.key_columns
        texts = [[header for header, _ in self.columns[:k]], *(row[:k] for row in self.rows)]
        columns = zip(*texts, strict=True)
        return [2 + max(len(w) for t in column for w in t.split() or [""]) for column in columns]

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        blocks = self._blocks(options.max_width)
        if blocks is None:
            yield self.rich_table()
            return
        small = self._small()
        for keep, widths, title in blocks:
            if small:  # each block as rich prints it
                yield self._rich_table(keep, title)
            else:
                yield from self._render(console, options, keep, widths, title)

    def print_plain(self, console: Console) -> bool:
        """Print the table on a console that writes no styles (a file, a pipe) as rich
        would, its lines written straight to the console's file (rich measures and crops
        every line it prints: 0.5 s for the grid of 10,000 segments); False, printing
        nothing, when rich must print it (:meth:`_blocks`)."""
        blocks = self._blocks(console.width)
        if blocks is None:
            return False
        box = _box(console, console.options)
        for keep, widths, title in blocks:
            heading = self.heading() if title else None
            if heading is not None:
                width = sum(widths) + len(widths) + 1
                console.print(heading, width=width, justify="left", highlight=False)
            console.file.write("\n".join(line for line, _ in self._lines(box, keep, widths)))
            console.file.write("\n")
        return True

    def _widths(self) -> list[int]:
        """Each column's natural width, padding included."""
        return self._columns()[0]

    def _columns(self) -> tuple[list[int], list[list[str]]]:
        """Each column's width (padding included), and the header and every row with each
        cell padded to its column's width, made once (a grid in blocks repeats its key
        columns in every block). Row by row: a grid of 10,000 segments has 10,000
        columns of some twenty cells."""
        if self._made is not None:
            return self._made
        rows = [[h for h, _ in self.columns], *self.rows]
        odd = _odd_widths(rows)
        lengths = [list(map(len, row)) for row in rows]
        if odd:
            for row, length in zip(rows, lengths, strict=True):
                for i, text in enumerate(row):
                    if text in odd:
                        length[i] = odd[text]
        widths = list(map(max, *lengths)) if len(lengths) > 1 else lengths[0]
        left = [k for k, (_, justify) in enumerate(self.columns) if justify != "right"]
        padded = []
        for row in rows:
            cells = list(map(str.rjust, row, widths))
            for k in left:
                cells[k] = row[k].ljust(widths[k])
            if odd:  # wide or zero-width characters: padded by cells, not by characters
                for i, text in enumerate(row):
                    if text in odd:
                        pad = " " * (widths[i] - odd[text])
                        cells[i] = text + pad if i in left else pad + text
            padded.append(cells)
        self._made = [2 + w for w in widths], padded
        return self._made

    def _lines(self, box: Any, keep: list[int], widths: list[int]) -> list[tuple[str, str]]:
        """Columns ``keep`` (of ``widths``) as rich's ``Table._render`` writes them, line by
        line with each line's style (a row's style over the whole line)."""
        padded = self._columns()[1]
        pick = itemgetter(*keep) if len(keep) > 1 else lambda row: (row[keep[0]],)
        out = [(box.get_top(widths), "")]
        vertical = f" {box.head_vertical} "
        out.append(
            (f"{box.head_left} {vertical.join(pick(padded[0]))} {box.head_right}", "table.header")
        )
        out.append((box.get_row(widths, "head", edge=True), ""))
        mid = (f"{box.mid_left} ", f" {box.mid_vertical} ", f" {box.mid_right}")
        foot = (f"{box.foot_left} ", f" {box.foot_vertical} ", f" {box.foot_right}")
        last = len(self.rows) - 1
        for i, (cells, style) in enumerate(zip(padded[1:], self.styles, strict=True)):
            left, sep, right = foot if i == last else mid
            out.append((left + sep.join(pick(cells)) + right, style))
        out.append((box.get_bottom(widths), ""))
        return out

    def _render(
        self,
        console: Console,
        options: ConsoleOptions,
        keep: list[int],
        widths: list[int],
        title: bool,
    ) -> RenderResult:
        """Columns ``keep`` (of ``widths``) as rich's ``Table._render`` writes them: one
        segment a line, the unstyled lines in one segment."""
        from rich.segment import Segment

        table_width = sum(widths) + len(widths) + 1
        render_options = options.update(width=table_width, highlight=False, height=None)
        heading = self.heading() if title else None
        if heading is not None:
            yield from console.render(heading, render_options.update(justify="left"))
        new_line = Segment.line()
        plain: list[str] = []  # unstyled lines, given to rich together
        for text, style in self._lines(_box(console, options), keep, widths):
            if not style:
                plain.append(text)
                continue
            if plain:
                yield Segment("\n".join(plain) + "\n")
                plain = []
            yield Segment(text, console.get_style(style))
            yield new_line
        yield Segment("\n".join(plain) + "\n")


def literal_console(**options: Any) -> Console:
    """A rich ``Console`` (``options`` as rich's) that prints text as written: a title
    such as ``Unit 7 [north]`` or ``ridge :smile:`` is the user's, not rich markup or an
    emoji code (styles come from ``Text`` and ``style=``, never from a string)."""
    from rich.console import Console

    return Console(markup=False, emoji=False, **options)


def _box(console: Console, options: ConsoleOptions) -> Any:
    from rich.box import HEAVY_HEAD

    return HEAVY_HEAD.substitute(options, safe=console.safe_box)


def print_all(console: Console, parts: Sequence[Any]) -> None:
    """``console.print(Group(*parts))``: the same text, a big :class:`TextTable` written by
    its plain writer when the console writes no styles (:meth:`TextTable.print_plain`)."""
    plain = console.color_system is None and not console.record
    for part in parts:
        if not (plain and isinstance(part, TextTable) and part.print_plain(console)):
            console.print(part)


def _odd_widths(rows: list[list[str]]) -> dict[str, int]:
    """The cells of ``rows`` whose terminal width is not their length (wide or zero-width
    characters), with their widths; a row of ASCII text is passed over at once."""
    from rich.cells import cell_len

    odd: dict[str, int] = {}
    for row in rows:
        if not "".join(row).isascii():
            for text in set(filterfalse(str.isascii, row)) - odd.keys():
                odd[text] = cell_len(text)
    return {t: w for t, w in odd.items() if w != len(t)}


#: More diagnostics than this are printed by :class:`Diagnostics` (the same text).
FAST_DIAGNOSTICS = 100
_STYLES = {"error": "bold red", "warning": "yellow"}


def diagnostic_text(d: Any) -> Text:
    """A diagnostic as the console prints it: severity, code, message, suggestion."""
    from rich.text import Text

    line = Text(f"{d.severity.upper()} [{d.code}] {d.message}", style=_STYLES.get(d.severity, ""))
    if d.suggestion:
        line.append(f"\n  suggestion: {d.suggestion}", style="dim")
    return line


#: A table shows this many diagnostics of one code on different segments in full, then one
#: line for the rest (the JSON and CSV outputs keep every one).
REPEATS_SHOWN = 5


@dataclass(frozen=True)
class Repeated:
    """The line that stands for the diagnostics of one code left out of a table."""

    severity: str
    code: str
    message: str
    suggestion: str | None = None


def grouped(diagnostics: Sequence[Any], shown: int = REPEATS_SHOWN) -> list[Any]:
    """``diagnostics`` for a table: of those of one severity, code and suggestion on
    different segments, the first ``shown`` in full, then one :class:`Repeated` line
    naming the other segments (a 10,000-segment trail may warn on each)."""
    members: dict[tuple[str, str, str | None], list[Any]] = {}
    for d in diagnostics:
        if d.segment is not None:
            members.setdefault((d.severity, d.code, d.suggestion), []).append(d)
    out: list[Any] = []
    seen: dict[tuple[str, str, str | None], int] = {}
    for d in diagnostics:
        key = (d.severity, d.code, d.suggestion)
        group = members.get(key) if d.segment is not None else None
        if group is None or len(group) <= shown + 1:
            out.append(d)
            continue
        at = seen[key] = seen.get(key, -1) + 1  # d's place in its group
        if at < shown:
            out.append(d)
        elif at == shown:
            out.append(_repeated(group[shown:]))
    return out


def _repeated(rest: Sequence[Any]) -> Repeated:
    numbers = [f"{d.segment:,}" for d in rest]
    listed = ", ".join(numbers if len(numbers) <= 12 else [*numbers[:10], "…", numbers[-1]])
    first = rest[0]
    return Repeated(
        first.severity,
        first.code,
        f"the same {first.severity} on {len(rest):,} more segments: {listed} (every one "
        "is in the JSON and CSV outputs)",
    )


class Diagnostics:
    """Many diagnostics, each line that rich would print as it is (printable ASCII that
    fits the width) given to it as a plain segment, any other through
    :func:`diagnostic_text` (a trail of 10,000 segments can have thousands of warnings)."""

    def __init__(self, diagnostics: Sequence[Any]):
        self.diagnostics = diagnostics

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        from rich.segment import Segment

        width = options.max_width
        for d in self.diagnostics:
            head = f"{d.severity.upper()} [{d.code}] {d.message}"
            tail = f"  suggestion: {d.suggestion}" if d.suggestion else None
            lines = [head] if tail is None else [head, tail]
            if not all(_as_is(line, width) for line in lines):
                yield diagnostic_text(d)
                continue
            yield Segment(head, console.get_style(_STYLES.get(d.severity, "")))
            yield Segment.line()
            if tail is not None:
                yield Segment(tail, console.get_style("dim"))
                yield Segment.line()


def _as_is(line: str, width: int) -> bool:
    """A line rich prints unchanged: printable ASCII, within the width, no spaces at its
    ends that wrapping could drop."""
    return len(line) <= width and line.isascii() and line.isprintable() and line == line.rstrip()

"""Wrong-typed and outsized arguments of the public entry points are refused in words,
never with an exception of the internals (issue 24, item 1)."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import pytest

import skidpc
from skidpc.scenario.errors import MAX_ECHO

from .conftest import EXAMPLES

SC = skidpc.load(EXAMPLES / "cable_skidder.toml")
UNCERTAIN = EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml"


def _deep(depth: int) -> list[Any]:
    nested: list[Any] = [1]
    for _ in range(depth):
        nested = [nested]
    return nested


@pytest.mark.parametrize(
    ("call", "line"),
    [
        (lambda: skidpc.load(None), "give a scenario file's path or a mapping of its tables, not NoneType"),
        (lambda: skidpc.load([]), "give a scenario file's path or a mapping of its tables, not list"),
        (lambda: skidpc.load(1), "give a scenario file's path or a mapping of its tables, not int"),
        (lambda: skidpc.load_uncertain(b"x"), "give a scenario file's path or a mapping of its tables, not bytes"),
        (lambda: skidpc.monte_carlo(None), "give a scenario file's path or a mapping of its tables, not NoneType"),
        (lambda: SC.replace(None), "give a mapping of field paths to values, not NoneType"),
        (lambda: SC.replace({1: 2}), "1: a path is a string"),
        (lambda: skidpc.sweep(SC, 1), "give a mapping of field paths to values, not int"),
        (lambda: skidpc.grid(SC, None), "give a mapping of field paths to values, not NoneType"),
        (lambda: skidpc.sweep(SC, {1: [1]}), "1: a field path is text"),
        (lambda: skidpc.sweep(SC, {"segment[1].slope": [[1, 2], [3]]}), "segment[1].slope: give a 1-D array of values"),
        (lambda: skidpc.grid(SC, {"segment[1].slope": _deep(5000)}), "segment[1].slope: give a 1-D array of values"),
        (lambda: skidpc.monte_carlo(UNCERTAIN, float("nan")), "draws = nan: give a whole number of at least 1"),
        (lambda: skidpc.monte_carlo(UNCERTAIN, True), "draws = True: give a whole number of at least 1"),
        (lambda: skidpc.monte_carlo(UNCERTAIN, 50, chunk=0), "chunk = 0: give a whole number of at least 1"),
        (lambda: skidpc.sensitivity(UNCERTAIN, "sobol", samples=-5), "samples = -5: give a whole number of at least 1"),
    ],
)  # fmt: skip
def test_a_wrong_argument_is_refused_in_one_line(call: Callable[[], Any], line: str) -> None:
    with pytest.raises(skidpc.ScenarioError) as refused:
        call()
    assert refused.value.problems == [line]


def test_a_scenario_argument_that_is_not_one_is_a_type_error_naming_it() -> None:
    for call, name in ((lambda: skidpc.sweep(None, {}), "sweep"), (lambda: skidpc.max_load(None), "max_load")):  # fmt: skip
        with pytest.raises(
            TypeError, match=f"^{name} takes a Scenario \\(skidpc.load\\), not NoneType$"
        ):
            call()


def test_a_count_past_any_float_is_refused_by_the_budget_in_words() -> None:
    """10**400 draws of a 3-segment trail: 3 × 10^400 evaluations, said by their number of
    digits (a float cannot hold them)."""
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.monte_carlo(UNCERTAIN, 10**400)
    (line,) = refused.value.problems
    assert line.startswith("draws: 3 segments × about 10^400 draws is about 10^400 segment")
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.sensitivity(UNCERTAIN, "sobol", samples=10**400)
    assert "× about 10^400 rows" in refused.value.problems[0]


@pytest.mark.parametrize(
    "call",
    [
        lambda: SC.replace({"x" * 3000: 1}),
        lambda: skidpc.sweep(SC, {"x" * 3000: [1]}),
        lambda: skidpc.sweep(SC, {"vehicle." + "x" * 3000: [1]}),
        lambda: skidpc.load({"vehicle": {"preset": "p" * 3000}}),
        lambda: skidpc.sensitivity(UNCERTAIN, "oat", "q" * 3000),
    ],
)
def test_a_long_name_is_echoed_cut_to_the_limit(call: Callable[[], Any]) -> None:
    """A line quotes at most MAX_ECHO (100) characters of a name given, then '…': the
    longest run of the repeated letter is under 100."""
    with pytest.raises(skidpc.ScenarioError) as refused:
        call()
    for line in refused.value.problems:
        longest = max(len(run) for run in re.findall("[a-z]+", line))
        assert longest <= MAX_ECHO, line[:200]


def test_a_file_name_too_long_for_the_system_is_refused_cut() -> None:
    """A name of 300 bytes (over the 255 of a file name): refused naming it cut to 100
    characters, as a sale unit's trail file too (skidpc unit reads it with load)."""
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.load("x" * 300 + ".toml")
    assert refused.value.source == "x" * 99 + "…"
    assert refused.value.problems == [
        "the name is too long (a folder or file name in it is 305 bytes; each may have at most 255)"
    ]

"""The travel check of ``skidpc run`` and the reversed-profile warning (issue 22, item 10)."""

from __future__ import annotations

from typer.testing import CliRunner

import skidpc
from skidpc.cli import app
from skidpc.plausibility import plausibility_warnings
from skidpc.travel import SIGN_CONVENTION, reversed_profile, travel_line

from .conftest import EXAMPLES

CABLE = EXAMPLES / "cable_skidder.toml"


def test_travel_line_in_the_scenario_and_the_output_units() -> None:
    sc = skidpc.load(CABLE)
    assert travel_line(sc) == (
        "loaded: 800 ft downhill, 200 ft uphill, from the loading point to the landing"
    )
    assert travel_line(sc, "si").startswith("loaded: 244 m downhill, 61 m uphill")
    tracked = skidpc.load(EXAMPLES / "tracked_skidder.toml")
    assert "350 ft level" in travel_line(tracked)


def test_run_prints_the_travel_check_and_the_sign_convention() -> None:
    r = CliRunner().invoke(app, ["run", str(CABLE)])
    assert r.exit_code == 0
    assert "loaded: 800 ft downhill, 200 ft uphill, from the loading point to the landing" in (
        r.output
    )
    assert SIGN_CONVENTION in r.output


def test_no_bundled_example_looks_reversed() -> None:
    for path in sorted(EXAMPLES.glob("*.toml")):
        if "unit" not in path.stem:
            assert reversed_profile(skidpc.load(path)) is None, path


def test_a_profile_listed_from_the_landing_is_warned() -> None:
    sc = skidpc.load(CABLE)
    flipped = sc.replace(
        {
            f"segment[{i}].{k}": getattr(s, k)
            for i, s in enumerate(sc.segment[::-1], 1)
            for k in ("distance", "cone_index", "max_rut_depth")
        }
        | {f"segment[{i}].slope": -s.slope for i, s in enumerate(sc.segment[::-1], 1)}
    )
    # the title says downhill, the loaded travel now climbs overall
    (d,) = [w for w in plausibility_warnings(flipped) if w.code == "profile_looks_reversed"]
    assert "title says downhill" in d.message and "reverse their order" in d.message
    assert d.severity == "warning"
    # uphill skidding on every segment is common: not flagged without a title saying so
    climbing = sc.replace({"title": "Trail 7", "segment[*].slope": 8.0})
    assert [w for w in plausibility_warnings(climbing) if w.code == "profile_looks_reversed"] == []


def test_without_a_title_swapped_ends_are_warned_by_surface_and_traffic() -> None:
    """A trail runs from unprepared ground (or single-pass traffic) at the loading point
    to the landing beside a road (where the turns converge): a profile that starts on the
    road, or with the multiple-pass traffic, looks listed from the landing."""
    sc = skidpc.load(EXAMPLES / "cable_skidder.toml").replace({"title": ""})
    assert reversed_profile(sc) is None
    road_first = sc.replace(
        {"segment[1].surface": "forest_road", "segment[3].surface": "unprepared"}
    )
    why = reversed_profile(road_first)
    assert why is not None and why.startswith(
        "the profile looks reversed: the first segment is on a forest road and the last on "
        "unprepared ground (a landing is at the road end)"
    )
    road_last = sc.replace(
        {"segment[1].surface": "unprepared", "segment[3].surface": "forest_road"}
    )
    assert reversed_profile(road_last) is None
    # [operation] surface fills the segments without their own: a skid road from the middle
    mixed = sc.replace({"operation.surface": "skid_road", "segment[1].surface": "unprepared"})
    assert reversed_profile(mixed) is None
    busy_first = sc.replace({"segment[1].traffic": "multiple"})
    why = reversed_profile(busy_first)
    assert why is not None and "first segment has multiple-pass traffic" in why
    assert reversed_profile(sc.replace({"segment[3].traffic": "multiple"})) is None
    codes = [d.code for d in plausibility_warnings(busy_first)]
    assert codes == ["profile_looks_reversed"]

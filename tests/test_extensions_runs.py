"""Part C through whole runs: properties the issue names (hypothesis) and the places the
extensions enter the wheeled and tracked models."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import skidpc
from skidpc.analysis.pipeline import evaluate
from skidpc.analysis.values import ScenarioValues

from .conftest import CASES, EXAMPLES

EXT = CASES / "ext"


@settings(max_examples=40, deadline=None)
@given(
    slope=st.floats(-40, 20),
    cone=st.floats(60, 250),
    distance=st.floats(1, 30),
    reaction=st.floats(0, 3),
    braked=st.sampled_from(["all", "rear", "front"]),
)
def test_braking_never_raises_a_speed(
    slope: float, cone: float, distance: float, reaction: float, braked: str
) -> None:
    # The same skidder with and without the braking analysis: every speed with braking is
    # at most Part A's speed (C-2 rule 5: min(V, v_stop, v_cap)).
    base = skidpc.load(EXAMPLES / "cable_skidder.toml").replace(
        {"segment[*].slope": slope, "segment[*].cone_index": cone}
    )
    plain = skidpc.run(base)
    braked_run = skidpc.run(
        base.replace(
            {
                "operation.stopping_distance": distance,
                "operation.reaction_time": reaction,
                "vehicle.brakes.braked": braked,
            }
        )
    )
    for a, b in zip(plain.segments, braked_run.segments, strict=False):
        assert b.loaded.speed <= a.loaded.speed
        assert b.unloaded.speed <= a.unloaded.speed


def test_bogie_tracks_raise_the_rear_numeric_and_lower_the_rut() -> None:
    # A 30 in track with 75 in on the ground around 64 in tires (extensions.md C-5 check):
    # its footprint exceeds the bogie tires' own contact area, so the rear Freitag numeric
    # rises and the rut of each rear pass falls.
    fw = skidpc.load(EXAMPLES / "forwarder.toml").to_us()
    tracked = fw.replace(
        {"vehicle.bogie_tracks.width": 30, "vehicle.bogie_tracks.contact_length": 75}
    )
    plain_ev = evaluate(ScenarioValues(fw))
    track_ev = evaluate(ScenarioValues(tracked))
    S = len(fw.segment)
    plain_ruts = plain_ev.model.pass_ruts(plain_ev.values, plain_ev.segments)
    track_ruts = track_ev.model.pass_ruts(track_ev.values, track_ev.segments)
    # rear passes: tires 2 bogie axles per direction (columns 1, 2 and 4, 5); tracks one pass
    # per side and direction (columns 1 and 3).
    assert np.all(track_ruts[0, :, 1] < plain_ruts[0, :, 1])
    assert np.all(track_ruts[0, :, 3] < plain_ruts[0, :, 4])
    assert np.all(track_ev.segments.rear_bd > plain_ev.segments.rear_bd)  # 2·b·d < BD_track
    assert track_ruts.shape == (1, S, 4) and plain_ruts.shape == (1, S, 6)


def test_tracked_rigid_log_lifts_off() -> None:
    # A crawler holding a 12 ft log 10 ft up on +100 % (45°): α = asin(10/12) = 56.4°, and
    # α + T = 101.4° ≥ 90°, so the far end lifts (C-4, any machine).
    sc = skidpc.load(EXAMPLES / "tracked_skidder.toml").replace(
        {
            "model.log": "rigid",
            "vehicle.hitch_height": 120,
            "operation.log_length": 12,
            "segment[1].slope": 100,
        }
    )
    error = skidpc.run(sc).error
    assert error is not None and (error.code, error.segment) == ("log_lifts_off", 1)
    assert math.degrees(math.asin(10 / 12)) + 45 >= 90


def test_no_max_load_table_no_search_and_empty_table_searches() -> None:
    sc = skidpc.load(EXT / "maxload_noncontiguous_skidder_us.toml")
    assert skidpc.run(sc).max_load is not None
    assert skidpc.run(skidpc.load(EXAMPLES / "cable_skidder.toml")).max_load is None


@settings(max_examples=15, deadline=None)
@given(
    slopes=st.lists(st.floats(-30, 25), min_size=1, max_size=3),
    cone=st.floats(70, 250),
)
def test_reported_maximum_is_feasible_and_two_pounds_more_is_not(
    slopes: list[float], cone: float
) -> None:
    # C-3 on random trails: the maximum passes every segment; 2 lb more fails one (unless
    # the search stopped at its cap, 3 × the machine's weight).
    from skidpc.analysis.maxload import Limits, binding_codes, max_load

    base = skidpc.load(EXAMPLES / "cable_skidder.toml").to_us()
    segments = [base.segment[0].model_copy(update={"slope": g, "cone_index": cone}) for g in slopes]
    us = base.model_copy(update={"segment": segments})
    found = max_load(us)
    if found.turn_weight is None:
        return
    loads = np.array([found.turn_weight, found.turn_weight + 2.0])
    ev = evaluate(ScenarioValues(us, {("operation", "turn_weight", None): loads}))
    binding = binding_codes(ev, Limits.of(us))
    assert all(b is None for b in binding[0])
    if found.binding != "search_limit":
        assert any(b is not None for b in binding[1])

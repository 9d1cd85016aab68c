"""Hand-worked tests of the Part C physics (extensions.md C-1, C-2, C-4, C-5).

Every expected number was worked from ``extensions.md`` alone, with the arithmetic in the
comment (a separate calculation, never the function under test). The worked cases
``shared/spec/cases/ext/*.json`` (an independent implementation's results) are checked where
a value can be isolated from the loads they also list: the braking numbers per segment and
direction, the slip bracket and speed of the traction models, the bogie track's contact
stress and rut, the rigid log forces.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from skidpc.models import bogie_tracks as bt
from skidpc.models import braking as br
from skidpc.models import logforces, rut, tires, traction
from skidpc.models import rigid_log as rl
from skidpc.models import traction_models as tm

from .conftest import CASES

REL = 1e-9
CASE_REL = 1e-6  # the worked cases' tolerance (cases/ext/README.md)
EXT = CASES / "ext"
needs_ext_cases = pytest.mark.skipif(not EXT.is_dir(), reason="Part C worked cases not found")
G = 32.174
MPH = 88.0


def approx(value: float, rel: float = REL) -> Any:
    return pytest.approx(value, rel=rel)


def load_case(name: str) -> dict[str, Any]:
    return json.loads(Path(EXT / f"{name}.json").read_text())


# ---------------------------------------------------------------------------------------
# C-1 traction models: hand values
# ---------------------------------------------------------------------------------------


def test_ashmore_hand_values():
    # GT = 0.47(1 - e^(-0.2*25*0.2)) + 0.28*0.6 = 0.47*(1 - e^-1) + 0.168
    #    = 0.47*0.6321205588 + 0.168 = 0.2970966626 + 0.168 = 0.4650966626
    assert float(tm.ashmore_gross_traction(25, 0.2, 0.6)) == approx(0.4650966626, 1e-9)
    # MR = -0.1*0.6 + 0.22/25 + 0.2 = -0.06 + 0.0088 + 0.2 = 0.1488
    assert float(tm.ashmore_motion_resistance(25, 0.6)) == approx(0.1488)
    # mu0 = 0.47*(1 - e^(-0.2*25)) = 0.47*(1 - 0.006737947) = 0.47*0.993262053 = 0.466833165
    assert float(tm.ashmore_traction_limit(25)) == approx(0.466833165, 1e-9)


def test_wismer_luth_hand_values():
    # GT = 0.75(1 - e^(-0.3*20*0.05)) = 0.75*(1 - e^-0.3) = 0.75*0.2591817793 = 0.1943863345
    assert float(tm.wismer_luth_gross_traction(20, 0.05)) == approx(0.1943863345, 1e-9)
    # MR = 1.2/20 + 0.04 = 0.1
    assert float(tm.wismer_luth_motion_resistance(20)) == approx(0.1)
    # mu0 = 0.75*(1 - e^-6) = 0.75*(1 - 0.0024787522) = 0.7481409359
    assert float(tm.wismer_luth_traction_limit(20)) == approx(0.7481409359, 1e-9)


def test_brixius_hand_values():
    # Bn = C(1 + 5*0.2)/(1 + 3*28.1/64): 28.1/64 = 0.4390625, 1 + 1.3171875 = 2.3171875;
    #   C = 25 -> 25*2/2.3171875 = 50/2.3171875 = 21.577882670
    bn = tm.brixius_mobility_number(25, 0.2, 28.1, 64)
    assert float(bn) == approx(50 / 2.3171875)
    assert float(bn) == approx(21.577882670, 1e-9)
    # Bn = 20: GT(0.1) = 0.88(1 - e^-2)(1 - e^-0.75) + 0.04
    #   = 0.88*0.8646647168*0.5276334473 + 0.04 = 0.4014742... + 0.04 = 0.4414742...
    assert float(tm.brixius_gross_traction(20, 0.1)) == approx(
        0.88 * 0.8646647168 * 0.5276334473 + 0.04, 1e-9
    )
    # MR(0.1) = 1/20 + 0.04 + 0.5*0.1/sqrt(20) = 0.05 + 0.04 + 0.0111803399 = 0.1011803399
    assert float(tm.brixius_motion_resistance(20, 0.1)) == approx(0.1011803399, 1e-9)
    # mu0 = 0.88*0.8646647168*(1 - 0.0005530844) + 0.04 = 0.7604848... + 0.04
    assert float(tm.brixius_traction_limit(20)) == approx(
        0.88 * 0.8646647168 * (1 - 0.0005530844) + 0.04, 1e-9
    )


def test_traction_limits_are_full_slip_traction():
    # mu0 is GT at s = 1 without Ashmore's load-ratio term (C-2).
    c = np.array([2.0, 10.0, 50.0])
    np.testing.assert_allclose(
        tm.wismer_luth_traction_limit(c), tm.wismer_luth_gross_traction(c, 1.0)
    )
    np.testing.assert_allclose(tm.ashmore_traction_limit(c), tm.ashmore_gross_traction(c, 1.0, 0.0))
    np.testing.assert_allclose(tm.brixius_traction_limit(c), tm.brixius_gross_traction(c, 1.0))


@given(
    hnp.arrays(float, 8, elements=st.floats(0.5, 500)),
    hnp.arrays(float, 8, elements=st.floats(0, 0.6)),
    hnp.arrays(float, 8, elements=st.floats(0, 2)),
)
def test_ashmore_bit_for_bit_with_seed_tires(c, s, lr):
    # C-1: Ashmore is Part A unchanged, so the new module equals tires.py bit for bit,
    # directly and through the dispatcher.
    seed_gt = tires.gross_thrust_coefficient(c, s, lr)
    seed_mr = tires.motion_resistance_coefficient(c, lr)
    assert np.array_equal(tm.ashmore_gross_traction(c, s, lr), seed_gt)
    assert np.array_equal(tm.gross_traction("ashmore", c, s, lr), seed_gt)
    assert np.array_equal(tm.gross_traction(np.zeros(8, int), c, s, lr), seed_gt)
    assert np.array_equal(tm.ashmore_motion_resistance(c, lr), seed_mr)
    assert np.array_equal(tm.motion_resistance("ashmore", c, s, lr), seed_mr)


def test_dispatch_by_name_and_by_code():
    c = np.array([20.0, 20.0, 20.0])
    s = 0.1
    kw = {"deflection_ratio": 0.2, "width": 28.1, "diameter": 64}
    mixed = tm.gross_traction(np.array([0, 1, 2]), c, s, 0.5, **kw)
    assert mixed[0] == tm.gross_traction("ashmore", 20.0, s, 0.5, **kw)
    assert mixed[1] == tm.gross_traction("brixius", 20.0, s, 0.5, **kw)
    assert mixed[2] == tm.gross_traction("wismer_luth", 20.0, s, 0.5, **kw)
    # Brixius through the dispatcher: Bn = 20*2/2.3171875 = 17.26251...
    bn = 40 / 2.3171875
    assert mixed[1] == approx(0.88 * (1 - math.exp(-0.1 * bn)) * (1 - math.exp(-0.75)) + 0.04)
    mr = tm.motion_resistance(np.array([0, 1, 2]), c, s, 0.5, **kw)
    # Ashmore -0.05 + 0.011 + 0.2; Brixius 1/Bn + 0.04 + 0.05/sqrt(Bn); Wismer-Luth 0.1
    np.testing.assert_allclose(mr, [0.161, 1 / bn + 0.04 + 0.05 / math.sqrt(bn), 0.1], rtol=REL)
    mu = tm.soil_traction_limit(np.array([[0], [2]]), c)
    assert mu.shape == (2, 3)
    # 0.47(1 - e^-4) = 0.47*(1 - 0.0183156389) = 0.4613916497; 0.75(1 - e^-6) = 0.7481409359
    np.testing.assert_allclose(mu[:, 0], [0.4613916497, 0.7481409359], rtol=1e-9)
    assert tm.traction_method_code("wismer_luth") == 2
    assert tm.TRACTION_METHODS.index("ashmore") == 0


def test_dispatch_refusals():
    with pytest.raises(ValueError, match="unknown traction model"):
        tm.gross_traction("bekker", 20, 0.1, 0.5)
    with pytest.raises(ValueError, match="codes are 0 to 2"):
        tm.gross_traction(np.array([3]), 20, 0.1, 0.5)
    with pytest.raises(TypeError):
        tm.gross_traction(np.array([0.0]), 20, 0.1, 0.5)
    with pytest.raises(ValueError, match="width and diameter"):
        tm.motion_resistance("brixius", 20, 0.1, 0.5)
    # Brixius is not evaluated where no element uses it: no width needed.
    assert tm.motion_resistance(np.array([0, 2]), 20, 0.1, 0.5).shape == (2,)


def test_slip_start_and_ranges():
    assert tm.SLIP_SEARCH_START == {
        "ashmore": 0.09000001,
        "brixius": 0.00000001,
        "wismer_luth": 0.00000001,
    }
    assert tm.TRACTION_RANGES["brixius"] == {
        "width_diameter_ratio": (0.1, 0.7),
        "deflection_ratio": (0.1, 0.3),
    }
    assert tm.TRACTION_RANGES["wismer_luth"] == {
        "width_diameter_ratio": (0.2, 0.5),
        "deflection_ratio": (0.15, 0.25),
    }
    # 28.1/64 = 0.439 and 0.2: inside both; bounds are inclusive (0.5 = 32/64, 0.25).
    assert not any(tm.traction_range_violations("brixius", 28.1, 64, 0.2).values())
    assert not any(tm.traction_range_violations("wismer_luth", 32, 64, 0.25).values())
    v = tm.traction_range_violations("brixius", 50, 64, 0.05)  # b/d 0.78 > 0.7, 0.05 < 0.1
    assert bool(v["width_diameter_ratio"]) and bool(v["deflection_ratio"])
    assert tm.traction_range_violations("ashmore", 50, 64, 0.05) == {}


# ---------------------------------------------------------------------------------------
# C-1 properties
# ---------------------------------------------------------------------------------------


def _net(method: str, numeric, slip) -> np.ndarray:
    kw = {"deflection_ratio": 0.2, "width": 28.1, "diameter": 64}
    return tm.gross_traction(method, numeric, slip, 0.0, **kw) - tm.motion_resistance(
        method, numeric, slip, 0.0, **kw
    )


def brixius_peak_slip(bn: float) -> float:
    """Slip of the largest Brixius net traction: d(GT - MR)/ds = 0 at
    6.6(1 - e^(-0.1 Bn)) e^(-7.5 s) = 0.5/sqrt(Bn)."""
    return math.log(13.2 * (1 - math.exp(-0.1 * bn)) * math.sqrt(bn)) / 7.5


@given(st.floats(0.5, 300), st.floats(0, 1), st.floats(0, 1))
def test_wismer_luth_net_traction_rises_with_slip(c, s1, s2):
    lo, hi = sorted((s1, s2))
    assert _net("wismer_luth", c, hi) >= _net("wismer_luth", c, lo) - 1e-12


@given(st.floats(0.5, 300), st.floats(0.5, 300), st.floats(0, 1))
def test_net_traction_rises_with_cone_index(c1, c2, s):
    # C = CI*b*d/Wt grows with the cone index, so a larger C is a stronger soil.
    lo, hi = sorted((c1, c2))
    for method in ("wismer_luth", "brixius"):
        assert _net(method, hi, s) >= _net(method, lo, s) - 1e-12


@given(st.floats(1.0, 300), st.floats(0, 1), st.floats(0, 1))
def test_brixius_net_traction_rises_with_slip_up_to_its_peak(c, f1, f2):
    # Brixius's MR grows with slip (0.5 s/sqrt(Bn)), so GT - MR rises only up to the
    # peak slip; the property holds on [0, s*].
    bn = float(tm.brixius_mobility_number(c, 0.2, 28.1, 64))
    peak = brixius_peak_slip(bn)
    if peak <= 0:
        return
    lo, hi = sorted((f1 * peak, f2 * peak))
    assert _net("brixius", c, hi) >= _net("brixius", c, lo) - 1e-12


def test_brixius_net_traction_falls_past_its_peak():
    # Bn = 5: s* = ln(13.2*(1 - e^-0.5)*sqrt 5)/7.5 = ln(13.2*0.3934693*2.2360680)/7.5
    #   = ln(11.613679)/7.5 = 2.4521837/7.5 = 0.3269578: the net traction at 0.5 is lower than
    #   at 0.33, inside the slip search's range (up to 0.55). A search that assumes F(S)
    #   increasing (a bisection) can miss the first positive slip here.
    assert brixius_peak_slip(5.0) == approx(0.3269578, 1e-6)
    gt = lambda s: 0.88 * (1 - math.exp(-0.5)) * (1 - math.exp(-7.5 * s)) + 0.04  # noqa: E731
    mr = lambda s: 1 / 5 + 0.04 + 0.5 * s / math.sqrt(5)  # noqa: E731
    # s = 0.33: 0.88*0.3934693*0.9158 + 0.04 = 0.357103 ; MR 0.313790 ; net 0.043313
    # s = 0.50: 0.88*0.3934693*0.97648 + 0.04 = 0.378115 ; MR 0.351803 ; net 0.026312
    assert gt(0.33) - mr(0.33) > gt(0.5) - mr(0.5)
    assert float(tm.brixius_gross_traction(5, 0.33) - tm.brixius_motion_resistance(5, 0.33)) == (
        approx(gt(0.33) - mr(0.33))
    )
    assert float(tm.brixius_gross_traction(5, 0.5) - tm.brixius_motion_resistance(5, 0.5)) == (
        approx(gt(0.5) - mr(0.5))
    )


# ---------------------------------------------------------------------------------------
# C-1 against the worked cases: the slip found brackets F = 0, and the speed
# ---------------------------------------------------------------------------------------

FORWARDER = {"W": 36000.0, "b": 28.0, "d": 54.0, "rim": 26.5, "h1": 0.78 * 170, "cap": 5 * MPH}


def _forwarder_net(method, dr, ci, front, rear, s, pull):
    """N1(GT - MR) + N2(GT - MR) - pull, front tire N1/2, bogie tire N2/4 (Part A §3.3)."""
    b, d = FORWARDER["b"], FORWARDER["d"]
    kw = {"deflection_ratio": dr, "width": b, "diameter": d}
    out = -pull
    for n, share in ((front, 0.5), (rear, 0.25)):
        c = tires.freitag_numeric(ci, b, d, n * share)
        out = out + n * (
            tm.gross_traction(method, c, s, 0, **kw) - tm.motion_resistance(method, c, s, 0, **kw)
        )
    return out


def _forwarder_resistance(method, dr, ci, front, rear, s):
    b, d = FORWARDER["b"], FORWARDER["d"]
    kw = {"deflection_ratio": dr, "width": b, "diameter": d}
    return sum(
        n * tm.motion_resistance(method, tires.freitag_numeric(ci, b, d, n * share), s, 0, **kw)
        for n, share in ((front, 0.5), (rear, 0.25))
    )


@needs_ext_cases
def test_wismer_luth_forwarder_case_slips_and_speeds():
    case = load_case("traction_wismer_luth_forwarder_warn_us")
    W = FORWARDER["W"]
    for seg in case["segments"]:
        T = math.atan(seg["slope"] / 100)
        P2 = seg["log_tangential_force"]  # full suspension: TurnWt sin T
        for direction, pull, grade in (
            ("loaded", 1.1 * P2 + W * math.sin(T), P2 + W * math.sin(T)),
            ("unloaded", W * math.sin(-T), W * math.sin(-T)),
        ):
            r = seg[direction]
            args = ("wismer_luth", 0.30, seg["cone_index"], r["front_load"], r["rear_load"])
            S = r["slip"]
            assert _forwarder_net(*args, S, pull) > 0
            if S > 0.002:  # the lowest slip 0.00100001 has no grid point below it
                assert _forwarder_net(*args, S - 0.001, pull) <= 0
            V = (1 - S) * FORWARDER["h1"] * 33000 / (_forwarder_resistance(*args[:5], S) + grade)
            V = FORWARDER["cap"] if V < 0 or FORWARDER["cap"] < V else V
            assert approx(r["speed"], CASE_REL) == V / MPH


@needs_ext_cases
def test_brixius_forwarder_case_slip_and_immobile_segment():
    case = load_case("traction_brixius_immobile_forwarder_us")
    W = FORWARDER["W"]
    seg = case["segments"][0]
    T = math.atan(seg["slope"] / 100)
    P2 = seg["log_tangential_force"]
    r = seg["loaded"]
    args = ("brixius", 0.20, seg["cone_index"], r["front_load"], r["rear_load"])
    pull = 1.1 * P2 + W * math.sin(T)
    assert _forwarder_net(*args, r["slip"], pull) > 0
    assert _forwarder_net(*args, r["slip"] - 0.001, pull) <= 0
    V = (
        (1 - r["slip"])
        * FORWARDER["h1"]
        * 33000
        / (_forwarder_resistance(*args[:5], r["slip"]) + P2 + W * math.sin(T))
    )
    assert approx(r["speed"], CASE_REL) == V / MPH
    # Segment 2, level, CI 35, loaded: N1 = (36000*90 + 24000*10)/170 = 3480000/170
    # = 20470.588 lb, N2 = 60000 - N1 = 39529.412 lb (logs carried, P2 = 0). The net
    # traction is negative at every slip of the search: insufficient_traction.
    n1 = 3480000 / 170
    n2 = 60000 - n1
    slips = np.arange(0.00100001, 0.55, 0.001)
    assert np.all(_forwarder_net("brixius", 0.20, 35, n1, n2, slips, 0.0) <= 0)


# ---------------------------------------------------------------------------------------
# C-2 braking: hand values
# ---------------------------------------------------------------------------------------


def test_braking_hand_values_rear_brakes_with_load_transfer():
    # Unloaded, level, N_f = 10000, N_r = 12000, W_m = 22000, Yc = 42, L = 120; rear braked
    # with mu = 0.5, front rolling with MR(0) = 0.1.
    e_f = float(br.braking_coefficient(False, 0.5, 0.1))
    e_r = float(br.braking_coefficient(True, 0.5, 0.1))
    assert (e_f, e_r) == (0.1, 0.5)
    # F_hold = 12000*0.5 + 0 + 0 = 6000 (the unbraked front holds nothing)
    f_hold = br.holding_force(10000, 12000, 0.5, 0.5, 0, 22000, 0.0, front_braked=False)
    assert float(f_hold) == approx(6000.0)
    # K = 22000*42/120 = 7700
    K = br.load_transfer_factor(22000, 42, 120)
    assert float(K) == approx(7700.0)
    # F0 = 0.1*10000 + 0.5*12000 = 7000
    F0 = br.braking_force(e_f, e_r, 10000, 12000, 0, 22000, 0.0)
    assert float(F0) == approx(7000.0)
    # denominator 22000 - (0.1 - 0.5)*7700 = 22000 + 3080 = 25080
    assert float(br.braking_denominator(22000, e_f, e_r, K)) == approx(25080.0)
    # a = 32.174*7000/25080 = 225218/25080 = 8.979984051
    a = br.braking_deceleration(F0, 22000, e_f, e_r, K)
    assert float(a) == approx(8.979984051, 1e-9)
    # dN = 7700*a/g = 7700*7000/25080 = 2149.122807 < 12000: the rear stays down
    assert float(br.braking_load_transfer(K, a)) == approx(2149.122807, 1e-9)
    assert not bool(br.rear_axle_lifts(K, a, 12000))
    assert not bool(br.brakes_cannot_hold(f_hold, a))


def test_braking_hand_values_front_brakes_and_lift():
    # Front braked mu = 0.5, rear rolling 0.1: denominator 22000 - 0.4*7700 = 18920,
    # F0 = 5000 + 1200 = 6200, a = 32.174*6200/18920 = 199478.8/18920 = 10.543276956
    a = br.braking_deceleration(6200, 22000, 0.5, 0.1, 7700)
    assert float(a) == approx(10.543276956, 1e-9)
    # With all axles equal the load transfer cancels: a = g*F0/W_d = 32.174*0.5 = 16.087
    assert float(br.braking_deceleration(11000, 22000, 0.5, 0.5, 7700)) == approx(16.087)
    # denominator 10000 - (0.8 - 0)*13000 = -400 <= 0: NaN, the rear axle lifts
    a = br.braking_deceleration(8000, 10000, 0.8, 0.0, 13000)
    assert np.isnan(a)
    assert bool(br.rear_axle_lifts(13000, a, 5000))
    # dN = K*a/g: 13000*16.087/32.174 = 6500 > 6000 lifts, > 7000 does not
    assert br.rear_axle_lifts(13000, 16.087, [6000, 7000]).tolist() == [True, False]


def test_holding_rule_and_stopping_speed():
    # F_hold <= 0 -> cannot hold; F_hold > 0 with a <= 0 -> cannot hold (rule 1)
    assert br.brakes_cannot_hold([0.0, 10.0, 10.0], [1.0, 0.0, 1.0]).tolist() == [
        True,
        True,
        False,
    ]
    # a = 8, t_r = 1.5, d_s = 20: a t_r = 12, sqrt(144 + 320) = sqrt(464) = 21.540659;
    # (21.540659 - 12)*60 = 572.43955 ft/min
    assert float(br.stopping_speed(8, 1.5, 20)) == approx((math.sqrt(464) - 12) * 60)
    assert float(br.stopping_speed(8, 1.5, 20)) == approx(572.43955, 1e-7)
    # t_r = 0: sqrt(2 a d_s)*60 = sqrt(320)*60 = 1073.3126
    assert float(br.stopping_speed(8, 0, 20)) == approx(math.sqrt(320) * 60)
    assert np.isnan(br.stopping_speed([0.0, -1.0, np.nan], 1.5, 20)).all()


def test_capacity_speed_hitch_force_and_free_rolling():
    # 80*33000/9148.0099646688 = 2640000/9148.00996 = 288.58735 ft/min = 3.279401 mph
    assert float(br.brake_capacity_speed(80, -9148.0099646688)) == approx(2640000 / 9148.0099646688)
    assert br.brake_capacity_speed(80, [0.0, 12.0]).tolist() == [math.inf, math.inf]
    assert float(br.brake_capacity_speed(np.inf, -100)) == math.inf
    # P2 - TurnWt a/g = 365.2 - 8000*(16.087/32.174) = 365.2 - 4000 = -3634.8
    assert float(br.braking_hitch_force(365.2, 8000, 16.087)) == approx(-3634.8)
    # F_free = 0.15*10000 + 0.12*12000 + 365.2 + 22000*sin(atan(-0.2))
    #        = 1500 + 1440 + 365.2 - 22000*0.196116135 = 3305.2 - 4314.554970 = -1009.354970
    f = br.free_rolling_force(10000, 12000, 0.15, 0.12, 365.2, 22000, math.atan(-0.2))
    assert float(f) == approx(-1009.354970, 1e-8)


def test_governing_speed_limit_ties_and_cap():
    S3 = 616.0  # 7 mph
    V = np.array([616.0, 700.0, 400.0, 400.0, 400.0, 400.0, -5.0])
    vs = np.array([900.0, 900.0, 400.0, 900.0, 300.0, 300.0, np.nan])
    vc = np.array([np.inf, 616.0, np.inf, 400.0, 300.0, np.inf, np.inf])
    got = [br.SPEED_LIMITS[k] for k in br.governing_speed_limit(V, S3, vs, vc)]
    assert got == [
        "power",  # V = S3 exactly: not capped, tie goes to power
        "max_speed",  # 700 > S3 capped; v_cap = S3 ties, max_speed first
        "power",  # V = v_stop: power first
        "power",  # V = v_cap
        "stopping_distance",  # v_stop = v_cap = 300: stopping_distance first
        "stopping_distance",
        "max_speed",  # V < 0 is capped to S3 (Part A); NaN v_stop is no limit
    ]


@given(
    st.floats(-2000, 5000) | st.just(math.inf),
    st.floats(10, 2000),
    st.floats(0, 3000),
    st.floats(1, 5000) | st.just(math.inf),
)
def test_braking_never_raises_a_speed(v_power, cap, v_stop, v_cap):
    V = np.where((v_power < 0) | (v_power > cap), cap, v_power)  # Part A's cap
    v = br.braked_speed(V, v_stop, v_cap)
    assert v <= V
    # the governing limit is the smallest candidate and its value is the braked speed
    k = int(br.governing_speed_limit(v_power, cap, v_stop, v_cap))
    value = [v_power, cap, v_stop, v_cap][k]
    assert value == v
    if k == 0:
        assert 0 <= v_power <= cap


@given(st.floats(0.01, 40), st.floats(0, 5), st.floats(0.1, 200))
def test_stopping_speed_stops_within_the_distance(a, t_r, d_s):
    # v t_r + v^2/(2a) = d_s with v in ft/s: reaction at constant speed, then braking.
    v = float(br.stopping_speed(a, t_r, d_s)) / 60
    assert v * t_r + v**2 / (2 * a) == pytest.approx(d_s, rel=1e-9, abs=1e-9)


# ---------------------------------------------------------------------------------------
# C-2 against the worked case brake_limits_skidder_us: every segment and direction
# ---------------------------------------------------------------------------------------

SKIDDER = {
    "W": 22000.0,
    "TurnWt": 8000.0,
    "Yc": 42.0,
    "Yp": 60.0,
    "L": 120.0,
    "b": 28.1,
    "d": 64.0,
    "WR": float(tires.rated_tire_load(20, 28.1, 26)),  # 10266 lb, both axles at 20 psi
    "h1": 0.80 * 120,
    "cap": 7 * MPH,
    "t_r": 1.0,
    "d_s": 15.0,
    "brake_power": 50.0,
}


def _skidder_direction(seg: dict[str, Any], direction: str) -> dict[str, Any]:
    """The case's loads with the Ashmore coefficients of each axle (two tires, N/2 each)."""
    m = SKIDDER
    T = math.atan(seg["slope"] / 100)
    r = seg[direction]
    loaded = direction == "loaded"
    out: dict[str, Any] = {"r": r, "theta": T if loaded else -T}
    out["P2"] = seg["log_tangential_force"] if loaded else 0.0
    out["Wd"] = m["W"] + m["TurnWt"] if loaded else m["W"]
    out["K"] = br.load_transfer_factor(
        m["W"], m["Yc"], m["L"], m["TurnWt"] if loaded else 0.0, m["Yp"]
    )
    for axle, n in (("front", r["front_load"]), ("rear", r["rear_load"])):
        c = tires.freitag_numeric(seg["cone_index"], m["b"], m["d"], n * 0.5)
        out[axle] = n
        out[f"mu_{axle}"] = tm.soil_traction_limit("ashmore", c)
        out[f"mr_{axle}"] = tm.motion_resistance("ashmore", c, 0.0, n * 0.5 / m["WR"])
    return out


@needs_ext_cases
@pytest.mark.parametrize("direction", ["loaded", "unloaded"])
def test_brake_limits_case(direction):
    m = SKIDDER
    case = load_case("brake_limits_skidder_us")
    for seg in case["segments"]:
        x = _skidder_direction(seg, direction)
        r = x["r"]
        common = (x["P2"], m["W"], x["theta"])
        F0 = br.braking_force(x["mu_front"], x["mu_rear"], x["front"], x["rear"], *common)
        a = br.braking_deceleration(F0, x["Wd"], x["mu_front"], x["mu_rear"], x["K"])
        assert float(a) == approx(r["braking_deceleration"], CASE_REL)
        hold = br.holding_force(x["front"], x["rear"], x["mu_front"], x["mu_rear"], *common)
        assert not bool(br.brakes_cannot_hold(hold, a))
        assert not bool(br.rear_axle_lifts(x["K"], a, x["rear"]))
        v_stop = br.stopping_speed(a, m["t_r"], m["d_s"])
        assert float(v_stop) / MPH == approx(r["stopping_speed"], CASE_REL)
        f_free = br.free_rolling_force(x["front"], x["rear"], x["mr_front"], x["mr_rear"], *common)
        assert float(f_free) == approx(r["free_rolling_force"], CASE_REL)
        v_cap = br.brake_capacity_speed(m["brake_power"], f_free)
        if r["brake_capacity_speed"] is None:
            assert float(v_cap) == math.inf
        else:
            assert float(v_cap) / MPH == approx(r["brake_capacity_speed"], CASE_REL)
        # Part A's power speed at the slip found (Ashmore MR does not depend on slip)
        resistance = x["front"] * x["mr_front"] + x["rear"] * x["mr_rear"] + x["P2"]
        resistance = resistance + m["W"] * math.sin(x["theta"])
        V_power = (1 - r["slip"]) * m["h1"] * 33000 / resistance
        V = m["cap"] if V_power < 0 or V_power > m["cap"] else V_power
        k = int(br.governing_speed_limit(V_power, m["cap"], v_stop, v_cap))
        assert br.SPEED_LIMITS[k] == r["speed_limit"]
        assert float(br.braked_speed(V, v_stop, v_cap)) / MPH == approx(r["speed"], CASE_REL)


@needs_ext_cases
def test_brake_limits_case_logs_overrun():
    # logs_overrun on segments 3, 4, 5 with P2 - TurnWt a/g = -290, -1389, -1596 lb.
    case = load_case("brake_limits_skidder_us")
    hitch = []
    for seg in case["segments"]:
        r = seg["loaded"]
        hitch.append(
            float(
                br.braking_hitch_force(
                    seg["log_tangential_force"], SKIDDER["TurnWt"], r["braking_deceleration"]
                )
            )
        )
    assert [h < 0 for h in hitch] == [False, False, True, True, True]
    assert [round(h) for h in hitch[2:]] == [-290, -1389, -1596]


# ---------------------------------------------------------------------------------------
# C-4 rigid log
# ---------------------------------------------------------------------------------------


def test_rigid_log_lever_rule_level_without_friction():
    # Level, u = 0: q = W (c - g)/(l3 - g) = 3000*(4 - 1.5)/(10 - 1.5) = 7500/8.5 = 882.352941
    f = rl.rigid_log_forces(3000, 10, 7, 0.0, 0.0, 1.5, 4)
    assert float(f.normal) == approx(882.352941176, 1e-10)
    assert float(f.vertical) == approx(3000 - 882.352941176, 1e-10)
    assert float(f.tangential) == 0.0


def test_rigid_log_herrick_form_at_the_end_of_the_log():
    # g = 0 (choker at the end) is Herrick's rigid log held at its end:
    #   q = c W cos(alpha + T)/(l3 cos alpha + u H), alpha = asin(H/l3).
    # W = 8000, l3 = 40, H = 4, T = atan(-0.2), u = 0.6, c = 0.4*40 = 16:
    #   alpha = asin(0.1) = 0.100167421, cos alpha = 0.994987437,
    #   cos(alpha + T) = cos a cos T - sin a sin T = 0.994987437*0.980580676 + 0.1*0.196116135
    #                  = 0.975665453 + 0.019611614 = 0.995277067,
    #   q = 16*8000*0.995277067/(40*0.994987437 + 2.4) = 127395.4645/42.199497484 = 3018.88582
    #   P1 = 8000*0.980580676 - q = 7844.645406 - 3018.885820 = 4825.759586
    #   P2 = 8000*(-0.196116135) + 0.6*q = -1568.929081 + 1811.331492 = 242.402411
    f = rl.rigid_log_forces(8000, 40, 4, math.atan(-0.2), 0.6, 0.0, 16)
    assert float(f.normal) == approx(3018.88582, 1e-8)
    assert float(f.vertical) == approx(4825.759586, 1e-8)
    assert float(f.tangential) == approx(242.402411, 1e-8)


def _olsen_gibbons_q(W, l3, H, T, u, l1, l2, C8):
    """Part A §3.1's arch q, transcribed from model-notes (x = l3 - l1 - l2)."""
    x = l3 - l1 - l2
    q1 = (1 - (H / x) ** 2) ** 0.5
    q2 = math.sin(T) * H * ((l3 - l2 - C8) / x - 1)
    q3 = q1 * (C8 - l1) * math.cos(T)
    q4 = u * H + l2 / 2 + x * q1
    return W * (q3 + q2) / q4


@given(
    st.floats(10, 60),
    st.floats(0, 0.3),
    st.floats(0.1, 0.9),
    st.floats(-0.6, 0.6),
    st.floats(0, 1),
    st.floats(0.05, 0.9),
)
def test_rigid_log_equals_the_arch_model_without_contact_length(l3, gf, cf, T, u, hf):
    # C-4: with the hook offset g as l1, no contact length (l2 = 0) and C8 = c, Part A's
    # Olsen-Gibbons arch q is the rigid log's q.
    g = gf * l3
    c = g + cf * (l3 - g)
    H = hf * (l3 - g)
    f = rl.rigid_log_forces(5000, l3, H, T, u, g, c)
    assert float(f.normal) == pytest.approx(
        _olsen_gibbons_q(5000, l3, H, T, u, g, 0.0, c), rel=1e-9, abs=1e-6
    )


@given(
    st.floats(1, 20000),
    st.floats(5, 60),
    st.floats(0, 0.5),
    st.floats(0.01, 0.99),
    st.floats(0, 0.99),
)
def test_rigid_log_lever_rule_property(W, l3, gf, cf, hf):
    g = gf * l3
    c = g + cf * (l3 - g)
    H = hf * (l3 - g)
    assert bool(rl.rigid_log_valid(H, l3, g, c))
    f = rl.rigid_log_forces(W, l3, H, 0.0, 0.0, g, c)
    assert float(f.normal) == pytest.approx(W * (c - g) / (l3 - g), rel=1e-9)
    assert float(f.normal + f.vertical) == pytest.approx(W, rel=1e-12)


def test_rigid_log_validity_and_defaults():
    # l3 - g = 10 - 1.5 = 8.5: H = 8.5 hangs free, c <= g tips, c >= l3 refused
    got = rl.rigid_log_valid([7, 8.5, 7, 7, 7], 10, 1.5, [4, 4, 1.5, 10, 9.99])
    assert got.tolist() == [True, False, False, False, True]
    # c = 0.4*l3*T8: 0.4*10 = 4 butt first, 0.4*10*1.5 = 6 top first
    assert rl.default_log_cg_distance(10, [True, False]).tolist() == [4.0, 6.0]
    assert float(rl.hold_point_height(84)) == 7.0
    # undefined geometry gives NaN, not a warning (pytest turns RuntimeWarnings into errors)
    f = rl.rigid_log_forces(3000, 10, 9, 0.0, 0.5, 1.5, 4)
    assert np.isnan(f.normal)


@needs_ext_cases
def test_rigid_log_case_forces_and_lift_off():
    case = load_case("rigid_log_lifts_off_us")
    # grapple 84 in up: H = 7 ft; l3 = 10, g = 1.5, c = 0.4*10 = 4, u = 0.55, TurnWt 3000
    W, l3, g, u = 3000.0, 10.0, 1.5, 0.55
    H = float(rl.hold_point_height(84))
    c = float(rl.default_log_cg_distance(l3, True))
    assert bool(rl.rigid_log_valid(H, l3, g, c))
    for seg in case["segments"]:
        T = math.atan(seg["slope"] / 100)
        f = rl.rigid_log_forces(W, l3, H, T, u, g, c)
        assert float(f.normal) == approx(seg["log_normal_force"], CASE_REL)
        assert float(f.tangential) == approx(seg["log_tangential_force"], CASE_REL)
        tension = logforces.winch_tension(f.vertical, f.tangential, W, T)
        assert float(tension) == approx(seg["winch_tension"], CASE_REL)
        # the axle loads of Part A §3.2 from these P1, P2 (Yp = 84 in, ballast 500/wheel)
        loads = traction.loaded_axle_loads(
            34000, 144, 58, 48, 30, 84, f.vertical, f.tangential, T, 500
        )
        assert float(loads.front) == approx(seg["loaded"]["front_load"], CASE_REL)
        assert float(loads.rear) == approx(seg["loaded"]["rear_load"], CASE_REL)
    # segment 3, +75 %: alpha = asin(7/8.5) = 0.967 rad, T = atan(0.75) = 0.6435 rad;
    # alpha + T = 1.6105 > pi/2 = 1.5708, so cos(alpha + T) < 0 and q <= 0: log_lifts_off
    assert case["diagnostics"][0]["code"] == "log_lifts_off"
    assert math.asin(7 / 8.5) + math.atan(0.75) > math.pi / 2
    assert float(rl.rigid_log_forces(W, l3, H, math.atan(0.75), u, g, c).normal) <= 0


# ---------------------------------------------------------------------------------------
# C-5 bogie tracks
# ---------------------------------------------------------------------------------------


def test_bogie_track_footprint_hand_values():
    # h = (64 - 26)/2 = 19, delta = 0.2*19 = 3.8, l_c = 2 sqrt(64*3.8 - 3.8^2)
    #   = 2 sqrt(243.2 - 14.44) = 2 sqrt(228.76) = 2*15.124814048 = 30.249628097
    assert float(bt.section_height(64, 26)) == 19.0
    lc = bt.tire_contact_length(64, 0.2, 26)
    assert float(lc) == approx(30.249628097, 1e-10)
    # BD_track = 30*70*64/30.249628097 = 134400/30.249628097 = 4443.029831
    bd = bt.track_bd(30, 70, 64, lc)
    assert float(bd) == approx(4443.029831, 1e-9)
    # a 28.1 x 64 tire's b*d = 1798.4 in^2: the track counts for 2.47 times as much
    assert float(bd) / (28.1 * 64) == approx(4443.029831 / 1798.4, 1e-9)
    # d for Brixius = 4443.029831/30 = 148.100994; b/d = 30/148.100994 = 0.202565
    assert float(bt.track_equivalent_diameter(bd, 30)) == approx(148.1009944, 1e-9)
    # C3 = 60*4443.029831/(40000*0.5) = 266581.7899/20000 = 13.3290895
    assert float(bt.track_freitag_numeric(60, bd, 20000)) == approx(13.3290895, 1e-8)
    # mean pressure 20000/(30*70) = 9.5238095
    assert float(bt.track_contact_stress(20000, 30, 70)) == approx(20000 / 2100)
    # NGP = 20000/4443.029831*1.08 = 4.5014328*1.08 = 4.8615474
    assert float(bt.track_ground_pressure(20000, bd, 1.08)) == approx(4.8615474, 1e-7)


def test_bogie_track_raises_the_numeric_and_lowers_the_rut():
    # C-5's check: 30 in wide, 75 in on the ground, 64 in tires (rim 26, delta/h 0.2).
    # BD_track = 30*75*64/30.249628 = 4760.39 in^2 per side (load N2/2) against the bogie
    # tire's 28.1*64 = 1798.4 in^2 (load N2/4): per unit load 4760.39/0.5 = 9520.8 > 1798.4/0.25
    # = 7193.6, so C3 rises by 9520.8/7193.6 = 1.3235 and NGP falls by the same factor.
    bd = bt.track_bd(30, 75, 64, bt.tire_contact_length(64, 0.2, 26))
    n2 = 40000.0
    c_track = bt.track_freitag_numeric(100, bd, n2 * 0.5)
    c_tire = tires.freitag_numeric(100, 28.1, 64, n2 * 0.25)
    assert float(c_track / c_tire) == approx(1.3235, 1e-4)
    ngp_track = bt.track_ground_pressure(n2 * 0.5, bd, 1.08)
    ngp_tire = rut.wheel_ground_pressure(n2 * 0.25, 28.1, 64, 1.08)
    assert float(rut.rut_per_pass(100, ngp_track, 64)) < float(rut.rut_per_pass(100, ngp_tire, 64))


CLAMBUNK = {
    "W": 42000.0,
    "TurnWt": 30000.0,
    "Yc": 52.0,
    "Yp": 90.0,
    "L": 180.0,
    "b": 28.1,
    "d": 64.0,
    "rim": 26.0,
    "track_width": 30.0,
    "track_length": 70.0,
    "h1": 0.78 * 200,
    "cap": 5 * MPH,
    "t_r": 1.2,
    "d_s": 40.0,
    "brake_power": 80.0,
}


def _clambunk_axles(seg: dict[str, Any], r: dict[str, Any]):
    """(load, numeric, width, diameter) of the front tire and of one side's track."""
    m = CLAMBUNK
    bd = bt.track_bd(
        m["track_width"], m["track_length"], m["d"], bt.tire_contact_length(m["d"], 0.2, m["rim"])
    )
    ci = seg["cone_index"]
    n1, n2 = r["front_load"], r["rear_load"]
    front = (n1, tires.freitag_numeric(ci, m["b"], m["d"], n1 * 0.5), m["b"], m["d"])
    d_track = bt.track_equivalent_diameter(bd, m["track_width"])
    rear = (n2, bt.track_freitag_numeric(ci, bd, n2 * 0.5), m["track_width"], d_track)
    return front, rear


def _brixius(fn, axle, s):
    n, c, b, d = axle
    return fn("brixius", c, s, 0.0, deflection_ratio=0.2, width=b, diameter=d)


@needs_ext_cases
@pytest.mark.parametrize("direction", ["loaded", "unloaded"])
def test_bogie_tracks_case_traction_braking_and_speed(direction):
    m = CLAMBUNK
    case = load_case("bogie_tracks_clambunk_us")
    for seg in case["segments"]:
        r = seg[direction]
        loaded = direction == "loaded"
        T = math.atan(seg["slope"] / 100)
        theta = T if loaded else -T
        P2 = seg["log_tangential_force"] if loaded else 0.0
        front, rear = _clambunk_axles(seg, r)
        # contact stress: the track's mean pressure N2*0.5/(30*70)
        stress = bt.track_contact_stress(r["rear_load"] * 0.5, m["track_width"], m["track_length"])
        assert float(stress) == approx(r["contact_stress_rear"], CASE_REL)
        # the slip found brackets F = 0 (Part A §3.3/3.4 with Brixius GT - MR)
        pull = (1.1 * P2 if loaded else 0.0) + m["W"] * math.sin(theta)

        def net(s, front=front, rear=rear, pull=pull):
            return (
                sum(
                    a[0]
                    * (_brixius(tm.gross_traction, a, s) - _brixius(tm.motion_resistance, a, s))
                    for a in (front, rear)
                )
                - pull
            )

        S = r["slip"]
        assert net(S) > 0
        if S > 0.002:
            assert net(S - 0.001) <= 0
        # braking, all axles braked with mu0 of each axle's Bn
        mu = [
            tm.soil_traction_limit("brixius", a[1], deflection_ratio=0.2, width=a[2], diameter=a[3])
            for a in (front, rear)
        ]
        mr0 = [_brixius(tm.motion_resistance, a, 0.0) for a in (front, rear)]
        common = (P2, m["W"], theta)
        K = br.load_transfer_factor(m["W"], m["Yc"], m["L"], m["TurnWt"] if loaded else 0, m["Yp"])
        Wd = m["W"] + (m["TurnWt"] if loaded else 0.0)
        F0 = br.braking_force(mu[0], mu[1], front[0], rear[0], *common)
        a = br.braking_deceleration(F0, Wd, mu[0], mu[1], K)
        assert float(a) == approx(r["braking_deceleration"], CASE_REL)
        v_stop = br.stopping_speed(a, m["t_r"], m["d_s"])
        assert float(v_stop) / MPH == approx(r["stopping_speed"], CASE_REL)
        f_free = br.free_rolling_force(front[0], rear[0], mr0[0], mr0[1], *common)
        assert float(f_free) == approx(r["free_rolling_force"], CASE_REL)
        v_cap = br.brake_capacity_speed(m["brake_power"], f_free)
        expected_cap = r["brake_capacity_speed"]
        assert float(v_cap) / MPH == (
            math.inf if expected_cap is None else approx(expected_cap, CASE_REL)
        )
        # Part A's speed with MR at the slip found, the cap, and the braking limits
        resistance = sum(ax[0] * _brixius(tm.motion_resistance, ax, S) for ax in (front, rear))
        V_power = (1 - S) * m["h1"] * 33000 / (resistance + P2 + m["W"] * math.sin(theta))
        V = m["cap"] if V_power < 0 or V_power > m["cap"] else V_power
        k = int(br.governing_speed_limit(V_power, m["cap"], v_stop, v_cap))
        assert br.SPEED_LIMITS[k] == r["speed_limit"]
        assert float(br.braked_speed(V, v_stop, v_cap)) / MPH == approx(r["speed"], CASE_REL)


@needs_ext_cases
def test_bogie_tracks_case_rut():
    # Round trip: front unloaded N5/2 (tire), one track pass N6*0.5 per side, front loaded
    # N1/2, track N2*0.5 (C-5), each rut = 4.61*D1/(BCI/NGP)^2.6 with the tire's D1 = 64,
    # z = sqrt(z^2 + rut^2); passes = complete round trips before z >= max_rut_depth (8 in).
    m = CLAMBUNK
    case = load_case("bogie_tracks_clambunk_us")
    bd = bt.track_bd(30, 70, 64, bt.tire_contact_length(64, 0.2, 26))
    toml_slash = {1: 4.0, 2: 0.0, 3: 10.0, 4: 0.0}
    for seg, expected in zip(case["segments"], case["rut"], strict=True):
        sf = rut.slash_factor(toml_slash[seg["index"]])
        u, lo = seg["unloaded"], seg["loaded"]
        ngp = [
            rut.wheel_ground_pressure(u["front_load"] / 2, m["b"], m["d"], sf),
            bt.track_ground_pressure(u["rear_load"] * 0.5, bd, sf),
            rut.wheel_ground_pressure(lo["front_load"] / 2, m["b"], m["d"], sf),
            bt.track_ground_pressure(lo["rear_load"] * 0.5, bd, sf),
        ]
        per_pass = [float(rut.rut_per_pass(seg["cone_index"], p, m["d"])) for p in ngp]
        z, trips, stopped = 0.0, 0, False
        while trips < 500 and not stopped:
            for depth in per_pass:
                z = math.sqrt(z * z + depth * depth)
                if z >= 8.0:
                    stopped = True
                    break
            else:
                trips += 1
        assert trips == expected["passes"]
        assert (not stopped) == expected["passes_exceed_limit"]
        assert z == approx(expected["end_rut_depth"], CASE_REL)


# ---------------------------------------------------------------------------------------
# C-2 with rear-only brakes and C-0 ratings: maxload_rear_brakes_skidder_us
# ---------------------------------------------------------------------------------------

REAR_BRAKED = {**SKIDDER, "WR": 14000.0, "cap": 6 * MPH, "t_r": 1.5, "d_s": 6.0}


def _rear_braked_limits(seg_slope, ci, front, rear, P2, turn_weight, loaded):
    """a, v_stop, F_free, F_hold, K of the rear-braked skidder (front rolls with MR(0))."""
    m = REAR_BRAKED
    T = math.atan(seg_slope / 100)
    theta = T if loaded else -T
    c_f = tires.freitag_numeric(ci, m["b"], m["d"], front * 0.5)
    c_r = tires.freitag_numeric(ci, m["b"], m["d"], rear * 0.5)
    mr_f = tm.motion_resistance("ashmore", c_f, 0.0, front * 0.5 / m["WR"])
    mr_r = tm.motion_resistance("ashmore", c_r, 0.0, rear * 0.5 / m["WR"])
    front_braked, rear_braked = br.BRAKED_AXLES["rear"]
    e_f = br.braking_coefficient(front_braked, tm.soil_traction_limit("ashmore", c_f), mr_f)
    e_r = br.braking_coefficient(rear_braked, tm.soil_traction_limit("ashmore", c_r), mr_r)
    K = br.load_transfer_factor(m["W"], m["Yc"], m["L"], turn_weight, m["Yp"])
    common = (P2, m["W"], theta)
    a = br.braking_deceleration(
        br.braking_force(e_f, e_r, front, rear, *common), m["W"] + turn_weight, e_f, e_r, K
    )
    hold = br.holding_force(
        front, rear, e_f, e_r, *common, front_braked=front_braked, rear_braked=rear_braked
    )
    return {
        "a": a,
        "v_stop": br.stopping_speed(a, m["t_r"], m["d_s"]),
        "f_free": br.free_rolling_force(front, rear, mr_f, mr_r, *common),
        "hold": hold,
        "K": K,
    }


@needs_ext_cases
def test_rear_brakes_case_with_load_transfer_and_ratings():
    case = load_case("maxload_rear_brakes_skidder_us")
    for seg in case["segments"]:
        for direction in ("loaded", "unloaded"):
            r = seg[direction]
            loaded = direction == "loaded"
            x = _rear_braked_limits(
                seg["slope"],
                seg["cone_index"],
                r["front_load"],
                r["rear_load"],
                seg["log_tangential_force"] if loaded else 0.0,
                REAR_BRAKED["TurnWt"] if loaded else 0.0,
                loaded,
            )
            assert float(x["a"]) == approx(r["braking_deceleration"], CASE_REL)
            assert float(x["v_stop"]) / MPH == approx(r["stopping_speed"], CASE_REL)
            assert float(x["f_free"]) == approx(r["free_rolling_force"], CASE_REL)
            assert not bool(br.brakes_cannot_hold(x["hold"], x["a"]))
            assert not bool(br.rear_axle_lifts(x["K"], x["a"], r["rear_load"]))
    # segment 1 loaded: v_stop = 1.94 mph < min_speed 2.0 (stopping_speed_below_min)
    assert case["diagnostics"][0]["code"] == "stopping_speed_below_min"
    assert case["segments"][0]["loaded"]["stopping_speed"] < 2.0


@needs_ext_cases
def test_rear_brakes_case_minimum_turn_weight_is_the_stopping_limit():
    # C-3's min_turn_weight 9909.375 lb (segment 1, -25 %): the bisection's last pair is
    # 9908.59375 (infeasible) and 9909.375 (feasible); the constraint there is v_stop >=
    # min_speed = 2 mph: the logs load the braked rear axle, so a heavier turn stops better.
    case = load_case("maxload_rear_brakes_skidder_us")
    assert case["max_load"]["min_turn_weight"] == 9909.375
    T = math.atan(-0.25)

    def v_stop_mph(turn_weight):
        f = logforces.arch_log_forces(turn_weight, 40, logforces.hook_height(60), T, 0.6)
        ax = traction.loaded_axle_loads(22000, 120, 48, 42, 20, 60, f.vertical, f.tangential, T)
        x = _rear_braked_limits(
            -25, 200, float(ax.front), float(ax.rear), f.tangential, turn_weight, True
        )
        return float(x["v_stop"]) / MPH

    assert v_stop_mph(8000) == approx(case["segments"][0]["loaded"]["stopping_speed"], CASE_REL)
    assert v_stop_mph(9908.59375) < 2.0 <= v_stop_mph(9909.375)


@needs_ext_cases
def test_ashmore_with_published_ratings_case_slips_and_speeds():
    # C-0: WR = 14000 lb per tire in the load-ratio terms (N/2/14000), Ashmore via the
    # dispatcher; the slip found brackets F = 0 on the seed's grid (start 0.09000001).
    case = load_case("maxload_noncontiguous_skidder_us")
    W, WR, h1, cap = 22000.0, 14000.0, 0.8 * 120, 6 * MPH
    for seg in case["segments"]:
        T = math.atan(seg["slope"] / 100)
        P2 = seg["log_tangential_force"]
        for direction in ("loaded", "unloaded"):
            r = seg[direction]
            theta = T if direction == "loaded" else -T
            p2 = P2 if direction == "loaded" else 0.0
            axles = [
                (n, tires.freitag_numeric(seg["cone_index"], 28.1, 64, n * 0.5), n * 0.5 / WR)
                for n in (r["front_load"], r["rear_load"])
            ]

            def net(s, axles=axles, p2=p2, theta=theta):
                thrust = sum(
                    n
                    * (
                        tm.gross_traction("ashmore", c, s, lr)
                        - tm.motion_resistance("ashmore", c, s, lr)
                    )
                    for n, c, lr in axles
                )
                return thrust - 1.1 * p2 - W * math.sin(theta)

            S = r["slip"]
            assert net(S) > 0
            if S > 0.0915:  # 0.09100001 is the seed grid's lowest slip
                assert net(S - 0.001) <= 0
            resistance = sum(n * tm.motion_resistance("ashmore", c, S, lr) for n, c, lr in axles)
            V = (1 - S) * h1 * 33000 / (resistance + p2 + W * math.sin(theta))
            V = cap if V < 0 or cap < V else V
            assert approx(r["speed"], CASE_REL) == V / MPH


@needs_ext_cases
def test_traction_range_warnings_of_the_cases():
    # traction_wismer_luth_forwarder_warn_us: b/d = 28/54 = 0.519 > 0.5 and delta/h = 0.30
    # > 0.25, one warning for the run (segment null) naming both.
    case = load_case("traction_wismer_luth_forwarder_warn_us")
    (warning,) = [d for d in case["diagnostics"] if d["code"] == "traction_model_out_of_range"]
    assert warning["segment"] is None
    assert "0.519" in warning["message"] and "0.3" in warning["message"]
    v = tm.traction_range_violations("wismer_luth", 28, 54, 0.30)
    assert bool(v["width_diameter_ratio"]) and bool(v["deflection_ratio"])
    # bogie_tracks_clambunk_us (brixius, default 0.2): the tire 28.1/64 = 0.439 and the
    # track 30/148.10 = 0.2026 are inside 0.1..0.7; no warning.
    case = load_case("bogie_tracks_clambunk_us")
    assert not [d for d in case["diagnostics"] if d["code"] == "traction_model_out_of_range"]
    assert not any(tm.traction_range_violations("brixius", 28.1, 64, 0.2).values())
    assert not any(tm.traction_range_violations("brixius", 30, 148.10099, 0.2).values())


@given(st.floats(0.5, 300), st.floats(0, 1), st.floats(0, 1), st.floats(0, 1))
def test_brixius_net_traction_is_concave_in_slip(bn, s1, s2, w):
    # GT is a(1 - e^(-7.5 s)) + 0.04 (concave) and MR linear in s, so GT - MR is concave:
    # {s: F(s) > 0} is one interval and the first positive slip is its left end. A search
    # that assumes F increasing may probe right of that interval and report a failure.
    def net(s):
        return float(tm.brixius_gross_traction(bn, s) - tm.brixius_motion_resistance(bn, s))

    mid = w * s1 + (1 - w) * s2
    assert net(mid) >= w * net(s1) + (1 - w) * net(s2) - 1e-12

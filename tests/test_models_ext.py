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

from skidpc.models import tires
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

"""Hand-worked tests of the wheeled/shared physics (model-notes Part A §2-§5 and rulings).

Every expected value below was worked from the spec ``model-notes.md`` alone,
independently of the implementation; the arithmetic is given in the comments. The slip
search and the cumulative rut are checked against literal transcriptions of the VB loops
of §3.3 and §5 (steps 4-5).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from skidpc.models import logforces, production, rut, tires, traction

REL = 1e-9


def approx(value):
    return pytest.approx(value, rel=REL)


# Slope angles used below: T = atan(slope/100).
T_M20 = math.atan(-0.2)  # -0.19739555984988078; cos = 0.98058068, sin = -0.19611614
T_P15 = math.atan(0.15)  # cos = 1/sqrt(1.0225) = 0.98893635, sin = 0.14834045
T_P10 = math.atan(0.1)  # cos = 0.99503719, sin = 0.09950372, tan = 0.1


# ---------------------------------------------------------------------------------------
# logforces (§3.1)
# ---------------------------------------------------------------------------------------


def test_slope_angle():
    assert float(logforces.slope_angle(-20)) == approx(-0.19739555984988078)
    assert float(logforces.slope_angle(0)) == 0.0
    # atan(1) = pi/4
    assert float(logforces.slope_angle(100)) == approx(math.pi / 4)


def test_slope_angle_array():
    out = logforces.slope_angle(np.array([-100.0, -20.0, 0.0, 15.0]))
    np.testing.assert_allclose(
        out, [-math.pi / 4, -0.19739555984988078, 0.0, 0.14888994760949725], rtol=REL
    )


def test_hook_height():
    # H = Yp/12 - 1 (wheeled), Yp/12 - 1.4 (crawler, B-35)
    assert float(logforces.hook_height(60)) == approx(4.0)
    assert float(logforces.hook_height(60, 1.4)) == approx(3.6)
    np.testing.assert_allclose(
        logforces.hook_height(np.array([18.0, 48.0, 72.0])), [0.5, 3.0, 5.0], rtol=REL
    )


def test_arch_span():
    # x = l3 - 1 - 0.2*l3: 40 -> 31, 32 -> 24.6, 5 -> 3
    np.testing.assert_allclose(
        logforces.arch_span(np.array([40.0, 32.0, 5.0])), [31.0, 24.6, 3.0], rtol=REL
    )
    # l3 = 2.5: x = 2.5 - 1 - 0.5 = 1 -> wheeled code "If x = 1 Then x = 1.1"; crawler keeps 1
    assert float(logforces.arch_span(2.5)) == approx(1.1)
    assert float(logforces.arch_span(2.5, wheeled=False)) == approx(1.0)


def test_arch_log_forces_worked_example():
    # §3.1: 8000 lb, l3 = 40 ft, Yp = 60 in (H = 4 ft), -20 %, u = 0.6, butt first (T8 = 1)
    # l1 = 1, l2 = 8, C8 = 16, x = 31
    # q1 = sqrt(1 - (4/31)^2) = 0.99164040
    # q2 = sinT*4*((40-8-16)/31 - 1) = -0.19611614*4*(-15/31) = 0.37957962
    # q3 = q1*(16-1)*cosT = 0.99164040*15*0.98058068 = 14.58575115
    # q4 = 0.6*4 + 8/2 + 31*q1 = 37.14085230
    # q  = 8000*(14.58575115 + 0.37957962)/37.14085230 = 3223.4760043
    # P1 = 8000*0.98058068 - q = 7844.6454 - 3223.4760 = 4621.1694013
    # P2 = 8000*(-0.19611614) + 0.6*q = -1568.9291 + 1934.0856 = 365.1565215
    f = logforces.arch_log_forces(8000, 40, 4.0, T_M20, 0.6)
    assert float(f.normal) == pytest.approx(3223.5, abs=0.05)
    assert float(f.vertical) == pytest.approx(4621.2, abs=0.05)
    assert float(f.tangential) == pytest.approx(365.2, abs=0.05)
    assert float(f.normal) == approx(3223.4760042732782)
    assert float(f.vertical) == approx(4621.169401254083)
    assert float(f.tangential) == approx(365.1565214584946)


def test_arch_log_forces_top_first():
    # 12000 lb, l3 = 32, H = 4, +15 %, u = 0.5, top first (T8 = 1.5)
    # l2 = 6.4, C8 = 0.4*32*1.5 = 19.2, x = 32 - 1 - 6.4 = 24.6
    # q1 = sqrt(1 - (4/24.6)^2) = 0.98669180
    # q2 = 0.14834045*4*((32 - 6.4 - 19.2)/24.6 - 1) = 0.14834045*4*(-0.73983740) = -0.43899126
    # q3 = q1*(19.2 - 1)*0.98893635 = 17.75911213
    # q4 = 0.5*4 + 3.2 + 24.6*q1 = 29.47261832
    # q  = 12000*(17.75911213 - 0.43899126)/29.47261832 = 7052.0185271
    # P1 = 12000*0.98893635 - q = 11867.2362 - 7052.0185 = 4815.2177073
    # P2 = 12000*0.14834045 + 0.5*q = 1780.0854 + 3526.0093 = 5306.0946987
    f = logforces.arch_log_forces(12000, 32, 4.0, T_P15, 0.5, False)
    assert float(f.normal) == approx(7052.018527127399)
    assert float(f.vertical) == approx(4815.217707292171)
    assert float(f.tangential) == approx(5306.094698726635)


def test_arch_log_forces_x_equal_one():
    # l3 = 2.5 (x = 1), H = 0.5, level, u = 0.6, top first: l2 = 0.5, C8 = 1.5, q2 = 0
    # wheeled, x = 1.1: q1 = sqrt(1 - (0.5/1.1)^2) = 0.89072354; q3 = q1*0.5 = 0.44536177
    #   q4 = 0.3 + 0.25 + 1.1*q1 = 1.52979590; q = 5000*0.44536177/1.52979590 = 1455.6248067
    # crawler, x = 1: q1 = sqrt(0.75) = 0.86602540; q3 = 0.43301270; q4 = 0.55 + q1 = 1.41602540
    #   q = 5000*0.43301270/1.41602540 = 1528.9722230
    f = logforces.arch_log_forces(5000, 2.5, 0.5, 0.0, 0.6, False)
    assert float(f.normal) == approx(1455.6248067324605)
    assert float(f.vertical) == approx(5000 - 1455.6248067324605)
    assert float(f.tangential) == approx(0.6 * 1455.6248067324605)
    g = logforces.arch_log_forces(5000, 2.5, 0.5, 0.0, 0.6, False, wheeled=False)
    assert float(g.normal) == approx(1528.9722230087082)
    assert float(g.vertical) == approx(3471.027776991292)
    assert float(g.tangential) == approx(917.3833338052249)


def test_arch_log_forces_array():
    f = logforces.arch_log_forces(
        np.array([8000.0, 12000.0, 0.0]),
        np.array([40.0, 32.0, 40.0]),
        np.array([4.0, 4.0, 4.0]),
        np.array([T_M20, T_P15, T_M20]),
        np.array([0.6, 0.5, 0.6]),
        np.array([True, False, True]),
    )
    np.testing.assert_allclose(
        f.normal, [3223.4760042732782, 7052.018527127399, 0.0], rtol=REL, atol=1e-9
    )
    np.testing.assert_allclose(
        f.vertical, [4621.169401254083, 4815.217707292171, 0.0], rtol=REL, atol=1e-9
    )
    np.testing.assert_allclose(
        f.tangential, [365.1565214584946, 5306.094698726635, 0.0], rtol=REL, atol=1e-9
    )


def test_ground_skidding_log_forces():
    # 10000 lb, +10 %: cos = 0.99503719, sin = 0.09950372, C7 = 0.9 + 1.667*0.1 = 1.0667
    # P1 = 0.2*10000*cos = 1990.0743804
    # P2 = 0.8*1.0667*10000*cos + 10000*sin = 8491.2824 + 995.0372 = 9486.2865566
    # q  = 0.8*10000*cos = 7960.2975217
    f = logforces.ground_skidding_log_forces(10000, T_P10)
    assert float(f.normal) == approx(7960.297521679913)
    assert float(f.vertical) == approx(1990.0743804199783)
    assert float(f.tangential) == approx(9486.286556585952)


def test_ground_skidding_log_forces_array():
    # -30 %: cos = 0.95782629, sin = -0.28734789, C7 = 0.9 - 0.5001 = 0.3999
    # P2 = 0.8*0.3999*10000*0.95782629 - 2873.4789 = 3064.2775 - 2873.4789 = 190.7989960
    # level: P1 = 2000, P2 = 0.8*0.9*10000 = 7200, q = 8000
    f = logforces.ground_skidding_log_forces(
        np.array([10000.0, 10000.0]), np.array([math.atan(-0.3), 0.0])
    )
    np.testing.assert_allclose(f.normal, [7662.610281769212, 8000.0], rtol=REL)
    np.testing.assert_allclose(f.vertical, [1915.652570442303, 2000.0], rtol=REL)
    np.testing.assert_allclose(f.tangential, [190.79899601605348, 7200.0], rtol=REL)


def test_suspended_log_forces():
    # P1 = 24000*cos = 23880.8925650, P2 = 24000*sin = 2388.0892565, q NaN
    f = logforces.suspended_log_forces(np.array([24000.0, 24000.0]), np.array([T_P10, 0.0]))
    np.testing.assert_allclose(f.vertical, [23880.89256503974, 24000.0], rtol=REL)
    np.testing.assert_allclose(f.tangential, [2388.0892565039744, 0.0], rtol=REL, atol=1e-12)
    assert np.all(np.isnan(f.normal))


def test_breakout_force():
    # 1.1*(365.2 - 8000*(-0.19611614)) + 8000*(-0.19611614)
    #   = 1.1*1934.1291 - 1568.9291 = 558.6129081
    assert float(logforces.breakout_force(365.2, 8000, T_M20)) == approx(558.6129081105476)
    # 1.1*(2000 - 497.5186) + 497.5186 = 2150.2481405
    out = logforces.breakout_force(
        np.array([2000.0, 7200.0]), np.array([5000.0, 10000.0]), np.array([T_P10, 0.0])
    )
    np.testing.assert_allclose(out, [2150.2481404895007, 7920.0], rtol=REL)


def test_winch_tension_worked_example():
    # sqrt((1.1*(365.15652 + 1568.92908) - 1568.92908)^2 + 4621.16940^2)
    #   = sqrt(558.56508^2 + 4621.16940^2) = 4654.8041404
    f = logforces.arch_log_forces(8000, 40, 4.0, T_M20, 0.6)
    mt = float(logforces.winch_tension(f.vertical, f.tangential, 8000, T_M20))
    assert mt == pytest.approx(4654.8, abs=0.05)
    assert mt == approx(4654.8041404121595)


def test_winch_tension_array():
    # sqrt(2150.24814^2 + 3000^2) = 3691.0116588 ; level and no logs: sqrt(0 + 4000^2) = 4000
    # level: breakout 1.1*P2 -> sqrt(1.1^2*1000^2 + 0) = 1100 (A-14: same as the seed on level)
    out = logforces.winch_tension(
        np.array([3000.0, 4000.0, 0.0]),
        np.array([2000.0, 0.0, 1000.0]),
        np.array([5000.0, 0.0, 3000.0]),
        np.array([T_P10, 0.0, 0.0]),
    )
    np.testing.assert_allclose(out, [3691.0116588380693, 4000.0, 1100.0], rtol=REL)


# ---------------------------------------------------------------------------------------
# tires (§2, §3.3, §3.5)
# ---------------------------------------------------------------------------------------


def test_rated_tire_load_worked_examples():
    # 28.1-26 at 20 psi: (6.894*20)^0.585 = 17.8487680, (25.4*28.1)^1.39 = 9255.94256,
    #   (26 + 28.1)*25.4 = 1374.14; WR = 2.2046*0.75*2.735e-5*17.84877*9255.943*1374.14
    #   = 10266.1658
    assert float(tires.rated_tire_load(20, 28.1, 26)) == approx(10266.16583446788)
    # 23.1-26 at 20 psi: (25.4*23.1)^1.39 = 7049.19490, (26 + 23.1)*25.4 = 1247.14 -> 7095.9634
    assert float(tires.rated_tire_load(20, 23.1, 26)) == approx(7095.963448290484)
    assert round(float(tires.rated_tire_load(20, 28.1, 26))) == 10266
    assert round(float(tires.rated_tire_load(20, 23.1, 26))) == 7096


def test_rated_tire_load_array():
    out = tires.rated_tire_load(
        np.array([20.0, 18.0, 25.0]), np.array([28.1, 30.5, 16.9]), np.array([26.0, 32.0, 24.0])
    )
    np.testing.assert_allclose(
        out, [10266.16583446788, 12496.773189023152, 4362.017570473924], rtol=REL
    )


def test_contact_stress_factor_boundaries():
    # 1.10 for PR <= 6, 1.15 for 6 < PR < 10, 1.20 for 10 <= PR < 16, 1.25 for PR >= 16
    pr = np.array([2.0, 6.0, 6.5, 8.0, 9.99, 10.0, 14.0, 15.99, 16.0, 24.0])
    np.testing.assert_allclose(
        tires.contact_stress_factor(pr),
        [1.10, 1.10, 1.15, 1.15, 1.15, 1.20, 1.20, 1.20, 1.25, 1.25],
        rtol=REL,
    )


def test_mean_contact_stress():
    # MCS = k*IP: 20*1.10, 20*1.15, 20*1.20, 20*1.25, 32*1.20
    out = tires.mean_contact_stress(
        np.array([20.0, 20.0, 20.0, 20.0, 32.0]), np.array([6, 8, 12, 18, 10])
    )
    np.testing.assert_allclose(out, [22.0, 23.0, 24.0, 25.0, 38.4], rtol=REL)


def test_freitag_numeric():
    # C = CI*b*d/W: 100*28.1*64/8000 = 22.48 ; 80*23.1*61.5/5200 = 21.8561538
    out = tires.freitag_numeric(
        np.array([100.0, 80.0]),
        np.array([28.1, 23.1]),
        np.array([64.0, 61.5]),
        np.array([8000.0, 5200.0]),
    )
    np.testing.assert_allclose(out, [22.48, 21.856153846153845], rtol=REL)


def test_motion_resistance_coefficient():
    # R = -0.1*ratio + 0.22/C + 0.2: -0.04 + 0.0146667 + 0.2 = 0.1746667
    #                               -0.075 + 0.0073333 + 0.2 = 0.1323333
    out = tires.motion_resistance_coefficient(np.array([15.0, 30.0]), np.array([0.4, 0.75]))
    np.testing.assert_allclose(out, [0.17466666666666666, 0.13233333333333333], rtol=REL)


def test_gross_thrust_coefficient():
    # P = 0.47*(1 - exp(-0.2*C*S)) + 0.28*ratio (exponent 0.2 also unloaded, A-4)
    # C 15, S 0.12: exp(-0.36) = 0.69767633 -> 0.47*0.30232367 + 0.112 = 0.2540921
    # C 30, S 0.091: exp(-0.546) = 0.57926223 -> 0.47*0.42073777 + 0.21 = 0.4077468
    # S = 0: just 0.28*ratio
    out = tires.gross_thrust_coefficient(
        np.array([15.0, 30.0, 30.0]), np.array([0.12, 0.091, 0.0]), np.array([0.4, 0.75, 0.5])
    )
    np.testing.assert_allclose(out, [0.2540921267466154, 0.40774675125103244, 0.14], rtol=REL)


def test_rear_tire_sinkage():
    # S8 = d/(-30.94 + 6.62*C - 0.13*(0.45*C)^2), d = 64
    # C 10: 64/(-30.94 + 66.2 - 2.6325) = 64/32.6275 = 1.96153551
    # C 4: 64/(-30.94 + 26.48 - 0.4212) = 64/(-4.8812) = -13.11152995
    # C 5: 64/(-30.94 + 33.1 - 0.658125) = 64/1.501875 = 42.61339992
    # C 300: 64/(-30.94 + 1986 - 2369.25) = 64/(-414.19) = -0.15451846
    out = tires.rear_tire_sinkage(64.0, np.array([10.0, 4.0, 5.0, 300.0]))
    np.testing.assert_allclose(
        out,
        [1.9615355145199598, -13.111529951651232, 42.6133999167707, -0.15451845771264394],
        rtol=1e-8,
    )


def test_excessive_sinkage():
    # excessive iff C < 125.73 and (S8 < 0 or S8 > 20); roots of the denominator at
    # C = 4.764 and 246.708, vertex at 125.736.
    c = np.array([4.0, 5.0, 6.0, 10.0, 125.0, 200.0, 250.0, 300.0])
    out = tires.excessive_sinkage(64.0, c)
    assert out.dtype == np.bool_
    # C 6: 64/(-30.94 + 39.72 - 0.947700) = 64/7.8323 = 8.17 -> fine; C >= 246.7 negative but
    # on the strong side -> not excessive
    assert out.tolist() == [True, True, False, False, False, False, False, False]
    # with d = 200 the same C = 6 sinks 200/7.8323 = 25.5 > 20 -> excessive
    assert tires.excessive_sinkage(np.array([64.0, 200.0]), 6.0).tolist() == [False, True]


# ---------------------------------------------------------------------------------------
# traction: axle loads (§3.2, §3.4)
# ---------------------------------------------------------------------------------------

# Machine: W 30000 lb, L 130 in, Xc 50, Yc 45, Xp 30, Yp 60; logs P1 4621.2, P2 365.2.
MACHINE = (30000.0, 130.0, 50.0, 45.0)


def test_loaded_axle_loads_with_ballast():
    # T = -20 %: W(L-Xc)cosT = 30000*80*0.98058068 = 2353393.62
    #   -W*Yc*sinT = +30000*45*0.19611614 = 264756.78; -P1*Xp = -138636; -P2*Yp = -21912
    #   N1 = 2457602.40/130 = 18904.63388 ; + 2*500 ballast = 19904.63388
    #   N2 = 30000*0.98058068 + 4621.2 - 18904.63388 = 15133.98639 (ballast not in N2)
    n = traction.loaded_axle_loads(*MACHINE, 30.0, 60.0, 4621.2, 365.2, T_M20, 500.0)
    assert float(n.front) == approx(19904.633877651973)
    assert float(n.rear) == approx(15133.98639307563)


def test_loaded_axle_loads_array():
    # level: N1 = (2400000 - 138636 - 21912)/130 = 17226.55385, N2 = 34621.2 - N1 = 17394.64615
    # +25 %: cos = 0.97014250, sin = 0.24253563 -> N1 = 14156.69928, N2 = 19568.77572
    slopes = np.array([T_M20, 0.0, math.atan(0.25)])
    n = traction.loaded_axle_loads(*MACHINE, 30.0, 60.0, 4621.2, 365.2, slopes)
    np.testing.assert_allclose(
        n.front, [18904.633877651973, 17226.553846153845, 14156.699281151901], rtol=REL
    )
    np.testing.assert_allclose(
        n.rear, [15133.98639307563, 17394.64615384615, 19568.775723208055], rtol=REL
    )


def test_loaded_axle_loads_bogie_negated_hitch():
    # forwarder: the caller passes Xp_model = -30; +25 %:
    #   N1 = (30000*80*0.9701425 - 30000*45*0.24253563 + 4621.2*30 - 365.2*60)/130 = 16289.56082
    #   N2 = 30000*0.9701425 + 4621.2 - N1 = 17435.91418
    n = traction.loaded_axle_loads(*MACHINE, -30.0, 60.0, 4621.2, 365.2, math.atan(0.25))
    assert float(n.front) == approx(16289.56081961344)
    assert float(n.rear) == approx(17435.914184746514)


def test_unloaded_axle_loads():
    # loaded T = +20 %, return at -T: N5 = (30000*80*0.98058068 - 30000*45*sin(-T))/130
    #   = (2353393.62 + 264756.78)/130 = 20139.61849 ; + 2*500 = 21139.61849
    #   N6 = 29417.42027 - 20139.61849 = 9277.80178
    n = traction.unloaded_axle_loads(*MACHINE, math.atan(0.2), 500.0)
    assert float(n.front) == approx(21139.61849303659)
    assert float(n.rear) == approx(9277.801777691013)


def test_unloaded_axle_loads_array():
    # level: N5 = 30000*80/130 = 18461.53846, N6 = 11538.46154
    # loaded -30 % (return uphill): cos = 0.95782629, sin(-T) = +0.28734789
    #   N5 = (2298783.08 - 387919.65)/130 = 14698.94953, N6 = 28734.78856 - N5 = 14035.83903
    n = traction.unloaded_axle_loads(*MACHINE, np.array([math.atan(-0.3), 0.0, math.atan(0.2)]))
    np.testing.assert_allclose(
        n.front, [14698.949530893822, 18461.53846153846, 20139.61849303659], rtol=REL
    )
    np.testing.assert_allclose(
        n.rear, [14035.83902574072, 11538.461538461539, 9277.801777691013], rtol=REL
    )


# ---------------------------------------------------------------------------------------
# traction: slip search (§3.3, A-5, A-6) against the literal VB loop
# ---------------------------------------------------------------------------------------


def vb_slip_search(f):
    """Literal transcription of the §3.3 loop for one problem; (S, failed)."""
    S = 0.09000001
    F = 0.0
    inc = 0.01
    first_time = True
    while F <= 0 or first_time:
        if F > 0:
            S = S - inc
            inc = inc / 10
            first_time = False
        S = S + inc
        if S > 0.55:
            return math.nan, True
        F = f(S)
    return S, False


def _broadcast_rows(values, rows, s):
    # elementwise, as slip_search's net force must be: S is (n,) or (k, n)
    return np.asarray(values)[rows], np.asarray(s, dtype=float)


@pytest.fixture(params=["bisection", "grid scan"])
def search_path(request, monkeypatch):
    """Each search test runs both ways of finding the first positive grid point: the
    bisection (many problems) and one evaluation of the whole grid (a few problems)."""
    monkeypatch.setattr(traction, "SCAN_POINTS", 0 if request.param == "bisection" else 10**9)
    return request.param


def linear_net_force(roots):
    roots = np.asarray(roots, dtype=float)

    def f(rows, s):
        r, s = _broadcast_rows(roots, rows, s)
        return s - r

    return f


def traction_net_force(params):
    """F(S) = N1(P5 - R5) + N2(P6 - R6) - 1.1 P2 - W sinT with per-problem parameters."""
    c2, c3, lr1, lr2, n1, n2, drag = (np.asarray(p, dtype=float) for p in params)

    def f(rows, s):
        a, s = _broadcast_rows(c2, rows, s)
        b, _ = _broadcast_rows(c3, rows, s)
        k1, _ = _broadcast_rows(lr1, rows, s)
        k2, _ = _broadcast_rows(lr2, rows, s)
        m1, _ = _broadcast_rows(n1, rows, s)
        m2, _ = _broadcast_rows(n2, rows, s)
        d, _ = _broadcast_rows(drag, rows, s)
        r5 = -0.1 * k1 + 0.22 / a + 0.2
        r6 = -0.1 * k2 + 0.22 / b + 0.2
        p5 = 0.47 * (1 - np.exp(-(0.2 * a * s))) + 0.28 * k1
        p6 = 0.47 * (1 - np.exp(-(0.2 * b * s))) + 0.28 * k2
        return m1 * (p5 - r5) + m2 * (p6 - r6) - d

    return f


def reference(f, n):
    out = [
        vb_slip_search(lambda s, i=i: float(np.asarray(f(np.array([i]), np.array([s]))).ravel()[0]))
        for i in range(n)
    ]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])


def assert_same_as_vb(f, n):
    slip, failed = traction.slip_search(lambda s: f(np.arange(n), s), n)
    ref_slip, ref_failed = reference(f, n)
    slip = np.asarray(slip)
    np.testing.assert_array_equal(np.asarray(failed), ref_failed)
    ok = ~ref_failed
    # exact float equality with the repeated-addition grid
    np.testing.assert_array_equal(slip[ok], ref_slip[ok])
    assert np.all(np.isnan(slip[ref_failed]))


def test_slip_search_literal_values(search_path):
    # F > 0 everywhere: S = 0.10000001 (F > 0) -> back to 0.09000001, fine 0.09100001
    # root 0.1234: coarse 0.13000001 -> back 0.12000001 -> 0.12100001 .. 0.12400001
    # root 0.12000002 (just above coarse 0.12000001): coarse 0.13000001 -> fine 0.12100001
    # root 0.5400001 > last coarse 0.54000001 -> next coarse 0.55000001 > 0.55 -> failure
    # root 0.53: coarse 0.53000001 > 0 -> back 0.52000001 -> fine .. 0.52900001, 0.53000001
    f = linear_net_force([-1.0, 0.1234, 0.12000002, 0.5400001, 0.53])
    slip, failed = traction.slip_search(lambda s: f(np.arange(5), s), 5)
    assert np.asarray(failed).tolist() == [False, False, False, True, False]
    s = np.asarray(slip)
    assert s[0] == pytest.approx(0.09100001, abs=1e-15)
    assert s[1] == pytest.approx(0.12400001, abs=1e-15)
    assert s[2] == pytest.approx(0.12100001, abs=1e-15)
    assert math.isnan(s[3])
    assert s[4] == pytest.approx(0.53000001, abs=1e-15)  # 0.52900001 < 0.53 < 0.53000001
    # the lowest result, built by the loop's own additions
    assert s[0] == 0.09000001 + 0.01 - 0.01 + 0.001


def test_slip_search_matches_vb_loop_linear(search_path):
    s = 0.09000001
    grid = []
    while s <= 0.55:  # coarse values and their fine neighbours, by repeated additions
        s += 0.01
        grid.append(s)
        t = s - 0.01
        for _ in range(10):
            t += 0.001
            grid.append(t)
    grid = np.array(grid)
    roots = np.concatenate(
        [
            np.linspace(0.0, 0.6, 1201),
            grid,  # F = 0 exactly at a grid point: not > 0
            np.nextafter(grid, 1.0),
            np.nextafter(grid, 0.0),
            [-5.0, 0.0900001, 0.09100001, 0.55, 0.56, 10.0],
        ]
    )
    assert_same_as_vb(linear_net_force(roots), roots.size)


def test_slip_search_matches_vb_loop_traction_like(search_path):
    rng = np.random.default_rng(20240611)
    n = 400
    c2 = rng.uniform(5, 60, n)
    c3 = rng.uniform(5, 60, n)
    lr1 = rng.uniform(0.3, 0.9, n)
    lr2 = rng.uniform(0.3, 0.9, n)
    n1 = rng.uniform(4000, 15000, n)
    n2 = rng.uniform(6000, 25000, n)
    drag = rng.uniform(0, 12000, n)
    f = traction_net_force((c2, c3, lr1, lr2, n1, n2, drag))
    ref_slip, ref_failed = reference(f, n)
    # the sample covers the lowest result, other slips and failures
    assert np.any(ref_slip == 0.09000001 + 0.01 - 0.01 + 0.001)
    assert np.any(ref_slip > 0.2)
    assert np.any(ref_failed)
    assert_same_as_vb(f, n)


def test_slip_search_step_functions(search_path):
    # F jumps from 0 (not positive) to 1 past a threshold
    thresholds = np.array([0.095, 0.1, 0.10000001, 0.333, 0.45, 0.549])

    def f(rows, s):
        t, s = _broadcast_rows(thresholds, rows, s)
        return np.where(s > t, 1.0, 0.0)

    assert_same_as_vb(f, thresholds.size)


# ---------------------------------------------------------------------------------------
# traction: speed (§3.3, §3.5)
# ---------------------------------------------------------------------------------------


def test_travel_speed():
    # V = wp/100*(1-S)*h1*33000/R
    # 80 % , S 0.12, 150 hp, R 5000: 0.8*0.88*150*33000/5000 = 696.96 ft/min
    assert float(traction.travel_speed(80, 0.12, 150, 5000)) == approx(696.96)


def test_travel_speed_array_and_nonpositive_resistance():
    # 100 %, S 0.091, h1 = 0.85*200 = 170, R 7000: 0.909*170*33000/7000 = 728.4985714
    # 100 %, S 0.3, 100 hp, R 4000: 0.7*100*33000/4000 = 577.5
    # R = 0 or R < 0 -> +inf
    out = traction.travel_speed(
        np.array([100.0, 100.0, 100.0, 100.0]),
        np.array([0.091, 0.3, 0.1, 0.1]),
        np.array([170.0, 100.0, 100.0, 100.0]),
        np.array([7000.0, 4000.0, 0.0, -250.0]),
    )
    np.testing.assert_allclose(out[:2], [728.4985714285714, 577.5], rtol=REL)
    assert np.isposinf(out[2]) and np.isposinf(out[3])


def test_capped_speed():
    # If V < 0 Or V > S3 Then V = S3; S3 = 18 mph*88 = 1584 ft/min
    out = traction.capped_speed(np.array([np.inf, -5.0, 500.0, 1584.0, 1600.0, 0.0]), 1584.0)
    np.testing.assert_allclose(out, [1584.0, 1584.0, 500.0, 1584.0, 1584.0, 0.0], rtol=REL)


# ---------------------------------------------------------------------------------------
# production (§4)
# ---------------------------------------------------------------------------------------


def test_segment_travel_time():
    # A2/V2 + A2/V3 = 300/250 + 300/400 = 1.2 + 0.75 = 1.95 min
    assert float(production.segment_travel_time(300, 250, 400)) == approx(1.95)
    out = production.segment_travel_time(
        np.array([300.0, 880.0]), np.array([250.0, 176.0]), np.array([400.0, 440.0])
    )
    # 880/176 + 880/440 = 5 + 2 = 7
    np.testing.assert_allclose(out, [1.95, 7.0], rtol=REL)


def test_turn_time():
    np.testing.assert_allclose(
        production.turn_time(np.array([7.0, 0.0]), np.array([13.0, 9.5])), [20.0, 9.5], rtol=REL
    )


def test_pounds_volume_cost():
    # LBSPERHOUR = 60*8000/20*(100-15)/100 = 24000*0.85 = 20400
    lbs = production.pounds_per_hour(8000, 20, 15)
    assert float(lbs) == approx(20400.0)
    # MBF/hr = 20400/6000 = 3.4 ; CCF/hr = 20400/5100 = 4
    assert float(production.volume_per_hour(20400, 6000)) == approx(3.4)
    assert float(production.volume_per_hour(20400, 5100)) == approx(4.0)
    # $/MBF = 120/20400*6000 = 35.2941176
    assert float(production.cost_per_unit(120, 20400, 6000)) == approx(35.294117647058826)


def test_production_arrays_and_zero_production():
    # no delay: 60*6000/15 = 24000 ; no turn weight: 0
    lbs = production.pounds_per_hour(
        np.array([8000.0, 6000.0, 0.0]), np.array([20.0, 15.0, 20.0]), np.array([15.0, 0.0, 0.0])
    )
    np.testing.assert_allclose(lbs, [20400.0, 24000.0, 0.0], rtol=REL)
    np.testing.assert_allclose(production.volume_per_hour(lbs, 6000.0), [3.4, 4.0, 0.0], rtol=REL)
    cost = production.cost_per_unit(120.0, lbs, 6000.0)
    # 120/24000*6000 = 30 ; zero production -> NaN (null)
    np.testing.assert_allclose(cost[:2], [35.294117647058826, 30.0], rtol=REL)
    assert math.isnan(cost[2])


# ---------------------------------------------------------------------------------------
# rut (§5)
# ---------------------------------------------------------------------------------------


def test_slash_factor():
    # 0 -> 1.08 ; 10 -> 1/(0.075 + 0.93) = 0.99502488 ; 4 -> 1/0.96 = 1.04166667
    # 18 -> 1/(0.135 + 0.93) = 0.93896714
    out = rut.slash_factor(np.array([0.0, 10.0, 4.0, 18.0]))
    np.testing.assert_allclose(
        out, [1.08, 0.9950248756218905, 1.0416666666666665, 0.9389671361502347], rtol=REL
    )


def test_wheel_ground_pressure_worked_example():
    # NGP = 7678.3/(28.1*64)*1.08 = 7678.3/1798.4*1.08 = 4.26951735*1.08 = 4.6110787
    ngp = float(rut.wheel_ground_pressure(7678.3, 28.1, 64, 1.08))
    assert ngp == pytest.approx(4.6111, abs=5e-5)
    assert ngp == approx(4.611078736654804)


def test_rut_per_pass_worked_example():
    # 4.61*64/(100/4.6110787)^2.6 = 295.04/21.6868993^2.6 = 295.04/2979.29427 = 0.09903016
    r = float(rut.rut_per_pass(100, 4.611078736654804, 64))
    assert r == pytest.approx(0.09903, abs=5e-6)
    assert r == approx(0.09903016403466057)


def test_rut_arrays():
    # 5000 lb on 23.1 x 61.5 at 4 t/ac slash: NGP = 5000/1420.65*1.04166667 = 3.6661622
    # rut = 4.61*61.5/(80/3.6661622)^2.6 = 0.0936467
    ngp = rut.wheel_ground_pressure(
        np.array([7678.3, 5000.0]),
        np.array([28.1, 23.1]),
        np.array([64.0, 61.5]),
        np.array([1.08, 1 / 0.96]),
    )
    np.testing.assert_allclose(ngp, [4.611078736654804, 3.666162202747568], rtol=REL)
    r = rut.rut_per_pass(np.array([100.0, 80.0]), ngp, np.array([64.0, 61.5]))
    np.testing.assert_allclose(r, [0.09903016403466057, 0.0936466900096678], rtol=REL)


def vb_cumulative_rut(ruts, limit, max_trips=500):
    """Literal pass-by-pass §5 steps 4-5 for one segment: (passes, exceeds, end depth)."""
    n = len(ruts)
    z = 0.0
    for k in range(max_trips * n):
        z = math.sqrt(z * z + ruts[k % n] ** 2)
        if z >= limit:
            return k // n, False, z
    return max_trips, True, z


def check_cumulative(ruts, limits, max_trips=None):
    ruts = np.asarray(ruts, dtype=float)
    limits = np.asarray(limits, dtype=float)
    if max_trips is None:
        out = rut.cumulative_rut(ruts, limits)
        max_trips = 500
    else:
        out = rut.cumulative_rut(ruts, limits, max_round_trips=max_trips)
    passes = np.asarray(out.passes)
    exceeds = np.asarray(out.exceeds_limit)
    end = np.asarray(out.end_depth)
    assert passes.shape == limits.shape
    for idx in np.ndindex(limits.shape):
        p, e, z = vb_cumulative_rut(list(ruts[idx]), float(limits[idx]), max_trips)
        assert int(passes[idx]) == p, idx
        assert bool(exceeds[idx]) is e, idx
        assert float(end[idx]) == pytest.approx(z, rel=REL), idx
    return passes, exceeds, end


def test_cumulative_rut_hand_cases():
    ruts = np.array(
        [
            [3.0, 4.0, 0.0, 0.0],  # limit 5: z = 3, 5 -> pass index 1 -> Int(1/4) = 0, z = 5
            [3.0, 4.0, 0.0, 0.0],  # limit 5.5: z^2 = 9, 25, 25, 25, 34 -> index 4 -> 1 trip
            [0.5, 0.1, 0.1, 0.1],  # limit 0.5 reached on the very first pass: 0, z = 0.5
            [0.5, 0.1, 0.1, 0.1],  # limit 0.4 (below the first pass): 0, z = 0.5
            [0.0, 0.0, 0.0, 0.0],  # no rut: never reached -> 500, True, 0
        ]
    )
    limits = np.array([5.0, 5.5, 0.5, 0.4, 1.0])
    passes, exceeds, end = check_cumulative(ruts, limits)
    assert passes.tolist() == [0, 1, 0, 0, 500]
    assert exceeds.tolist() == [False, False, False, False, True]
    np.testing.assert_allclose(end, [5.0, math.sqrt(34.0), 0.5, 0.5, 0.0], rtol=REL)


def test_cumulative_rut_trip_500_boundary():
    # Q = 0.01^2 + 0.02^2 + 0.015^2 + 0.005^2 = 7.5e-4; after 500 trips z^2 = 0.375
    # limit sqrt(0.3746): 499 trips give 0.37425, + 1e-4 (0.37435) + 4e-4 = 0.37475 >= 0.3746
    #   -> reached on pass 2 of trip 500 -> 499 trips, False, z = sqrt(0.37475) = 0.6121683
    # limit 0.62 > sqrt(0.375) = 0.6123724 -> 500, True, z = 0.6123724
    r = [0.01, 0.02, 0.015, 0.005]
    passes, exceeds, end = check_cumulative([r, r], [math.sqrt(0.3746), 0.62])
    assert passes.tolist() == [499, 500]
    assert exceeds.tolist() == [False, True]
    np.testing.assert_allclose(end, [math.sqrt(0.37475), math.sqrt(0.375)], rtol=1e-9)


def test_cumulative_rut_six_passes_and_batch_shape():
    # forwarder: 6 passes per trip; docstring case: [1, 1], limit 2 -> z^2 = 1,2,3,4 -> 1 trip
    rng = np.random.default_rng(7)
    ruts = rng.uniform(0.01, 0.3, size=(2, 3, 6))
    limits = rng.uniform(0.2, 8.0, size=(2, 3))
    limits[0, 0] = 0.005  # first pass
    limits[1, 2] = 50.0  # never
    passes, exceeds, _ = check_cumulative(ruts, limits)
    assert passes[0, 0] == 0 and not exceeds[0, 0]
    assert passes[1, 2] == 500 and exceeds[1, 2]
    p, e, z = check_cumulative([[1.0, 1.0]], [2.0])
    assert (p.tolist(), e.tolist()) == ([1], [False])
    assert z[0] == approx(2.0)


def test_cumulative_rut_random_vs_loop():
    rng = np.random.default_rng(12345)
    ruts = rng.uniform(0.0, 0.2, size=(60, 4))
    limits = rng.uniform(0.05, 5.0, size=60)
    check_cumulative(ruts, limits)


def test_cumulative_rut_max_round_trips():
    # 3 trips of [0.1, 0.1]: z^2 = 0.06 after 3 trips -> limit 0.3 not reached -> 3, True
    # limit 0.25 (0.0625): z^2 = 0.01 .. 0.06, 0.07 on the 7th pass -> not within 3 trips
    #   either: 3, True, z = sqrt(0.06)
    # limit 0.2 (0.04): reached on pass index 3 -> Int(3/2) = 1
    passes, exceeds, end = check_cumulative([[0.1, 0.1]] * 3, [0.3, 0.25, 0.2], max_trips=3)
    assert passes.tolist() == [3, 3, 1]
    assert exceeds.tolist() == [True, True, False]
    np.testing.assert_allclose(end, [math.sqrt(0.06), math.sqrt(0.06), 0.2], rtol=1e-9)


def test_rut_curve():
    # Q = 0.1^2 + 0.2^2 + 0.2^2 = 0.09 -> sqrt(0.09*m) = 0.3*sqrt(m)
    out = rut.rut_curve(np.array([0.1, 0.2, 0.2]), 4)
    np.testing.assert_allclose(out, [0.3, 0.3 * math.sqrt(2), 0.3 * math.sqrt(3), 0.6], rtol=REL)
    # and the literal loop's z after each trip
    z, trips = 0.0, []
    for _ in range(4):
        for r in (0.1, 0.2, 0.2):
            z = math.sqrt(z * z + r * r)
        trips.append(z)
    np.testing.assert_allclose(out, trips, rtol=REL)


# ---------------------------------------------------------------------------------------
# the array helper behind every selection of a case (np.select written out)
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(), (1,), (7,), (3, 5)])
def test_select_is_np_select(shape):
    from skidpc.models._arrays import select

    rng = np.random.default_rng(7)
    conditions = [rng.random(shape) < 0.3 for _ in range(3)]
    float_choices = [rng.normal(size=shape), np.nan, 0.0]
    int_choices = [1, 2, 3]
    for choices, default in ((float_choices, rng.normal(size=shape)), (int_choices, 0)):
        expected = np.select(conditions, choices, default)
        got = select(conditions, choices, default)
        assert got.dtype == expected.dtype and got.shape == expected.shape
        np.testing.assert_array_equal(got, expected)  # NaN where NaN, same bits otherwise


@pytest.mark.parametrize(
    "shapes",
    [[(), ()], [(), (3,)], [(3,), (3,), ()], [(2, 1), (1, 4), ()], [(2, 4), (4,), (2, 1)]],
    ids=str,
)
def test_flat_broadcast_is_broadcast_arrays_flattened(shapes):
    # the helper that flattens a run's inputs (np.broadcast_arrays written out)
    from skidpc.models._arrays import flat_broadcast

    rng = np.random.default_rng(3)
    values = [rng.normal(size=s) if s else float(rng.normal()) for s in shapes]
    values[0] = np.asarray(values[0]) * np.nan if np.ndim(values[0]) == 0 else values[0]
    expected = [np.ravel(v) for v in np.broadcast_arrays(*(np.asarray(v, float) for v in values))]
    got, shape = flat_broadcast(*values)
    assert shape == np.broadcast_shapes(*shapes)
    for g, e in zip(got, expected, strict=True):
        assert g.dtype == np.float64 and g.shape == e.shape
        np.testing.assert_array_equal(g, e)  # NaN where NaN, same bits otherwise

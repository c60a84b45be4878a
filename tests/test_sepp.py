"""The spectral system error prediction against closed forms and a time-domain strapdown run.

Tolerances: closed forms hold to second order in the motion, the spectral rates use sin(a) where
the closed form has 1 - cos a: a relative a^2/4 (a = 1e-3 here) plus rounding. The time-domain
runs are one whole period of a line realisation (lines at whole multiples of 1 Hz over 3 s), so
cross-frequency terms vanish over the window; what is left is of third order in the motion, and the
tolerance is measured from the run: four times the departure from quadratic scaling,
|d(A) - 4 d(A/2)| (a cubic remainder is twice that), plus the rounding of the quaternion chain (1e-15 rad over the run).
"""

import math

import numpy as np
import pytest

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import sepp
from tdfg import strapdown as sd
from tdfg.environment import EnvError, Spectrum, trapezoid_weights

T_SUB = 2e-4  # the rebalance loop's sample period: the computer's sub-interval


@pytest.fixture(scope="module")
def system():
    g = gyro_mod.load_gyro("sdg1")
    return sepp.default_system(g, loop_mod.loop_preset("25hz", g))


def test_transfers_equal_closed_loop_response(system):
    """The parts add to closed_loop_response times the increments' 1 / sinc^2(w T / 2) (Sy-3)."""
    mg = system.gyros[0]
    w = 2 * math.pi * np.array([0.5, 4.4, 25.0, 53.0, 180.0])
    parts = sepp.case_transfers(mg.gyro, mg.loop, w)
    t = mg.loop.sample_period_s
    for k, wk in enumerate(w):
        ref = loop_mod.closed_loop_response(mg.gyro, mg.loop, wk / (2 * math.pi))
        ref = ref / (math.sin(wk * t / 2) / (wk * t / 2)) ** 2
        total = sum(p[k][:, :2] for p in parts.values())
        assert np.abs(total - ref).max() < 1e-12


def _coning_line(axis_pair, w, half_angle):
    u = np.zeros(6, complex)
    i, j = axis_pair
    u[i], u[j] = 1j * w * math.sin(half_angle), w * math.sin(half_angle)
    return u


@pytest.mark.parametrize("f_hz", [5.0, 40.0])
def test_undetected_coning_single_frequency(system, f_hz):
    """Coning about vehicle x (y from gyro 1, z from gyro 2): -(1 - |G|^2) W (1 - cos a), G the rate
    response without the acceleration-sensitivity part: the closed loop G_cl = P (H_c J - I s) of
    tdfg.loop (the tuned preset, K = 0), over the increments' sinc^2(w T / 2), gives
    G = G_cl (H_c J - I s)^-1 H_c J."""
    w, a = 2 * math.pi * f_hz, 1e-3
    att, _ = sepp.system_level(system, Spectrum.of_lines(np.array([w]), _coning_line((1, 2), w, a)[None]))
    from tdfg import theory

    mg = system.gyros[0]
    assert theory.spring_rate_n_m_per_rad(mg.gyro, mg.gyro.motor.spin_rate_rad_s) == pytest.approx(0.0, abs=1e-12)
    hc_j = theory.scale_factor_n_m_s(mg.gyro) * loop_mod.J2
    i_s = theory.transverse_inertia_kg_m2(mg.gyro) * 1j * w * np.eye(2)
    g_cl = loop_mod.closed_loop_response(mg.gyro, mg.loop, f_hz)  # case axes; both gyros alike
    x = w * mg.loop.sample_period_s / 2
    g_cl = g_cl / (math.sin(x) / x) ** 2  # the increments the computer integrates (Sy-3)
    g = g_cl @ np.linalg.solve(hc_j - i_s, hc_j)
    assert abs(g[0, 0]) == pytest.approx(abs(g[1, 1]), rel=1e-12)  # y from gyro 1's case y, z from gyro 2's case x
    closed = -(1 - abs(g[1, 1]) ** 2) * w * (1 - math.cos(a))
    assert att["undetected_coning"][0] == pytest.approx(closed, rel=a * a / 4 + 1e-9)


def test_pseudo_coning_single_axis_sinusoid(system):
    """W sin(wt) about x: -(I/H_c) W^2 / 2 about the spin axis z, at a frequency where the loop passes
    the motion (tolerance: the loop's departure 1 - |G|^2 there plus (I w / H_c)^2)."""
    mg = system.gyros[0]
    w, amp = 2 * math.pi * 1.0, 0.05
    u = np.zeros(6, complex)
    u[0] = amp
    att, _ = sepp.system_level(system, Spectrum.of_lines(np.array([w]), u[None]))
    from tdfg import theory

    i_h = theory.transverse_inertia_kg_m2(mg.gyro) / theory.scale_factor_n_m_s(mg.gyro)
    g = sepp.vehicle_transfers(system, np.array([w]))["rate"][0]
    tol = abs(1 - abs(g[0, 0]) ** 2) + (i_h * w) ** 2
    assert att["angular_acceleration_sensitivity"][2] == pytest.approx(-i_h * amp**2 / 2, rel=tol)


# --------------------------------------------------------------------------- time domain


def _increments(phasors, w, rows, k, t):
    """Exact increments over k sub-intervals of sum_l Re(rows_l exp(i w_l t)) (rows (L, 3))."""
    tt = t * np.arange(k + 1)
    g = (np.exp(1j * w * t) - 1) / (1j * w)  # (L,)
    e = np.exp(1j * np.outer(tt[:-1], w))  # (k, L)
    return np.real(e @ (rows * g[:, None]))


def _time_domain(q_ind, lines_w, lines_u, samples=3):
    """(attitude drift rad/s, specific-force error m/s^2) of the computed frame over three whole 1-s periods,
    reference axes: strapdown on the indicated against strapdown on the true increments."""
    span = 3.0  # three whole periods of the 1 Hz line spacing: 15000 sub-intervals, 5000 updates
    k = int(round(span / T_SUB))
    ind = np.einsum("lij,lj->li", q_ind, lines_u[:, :3])
    d_true = _increments(None, lines_w, lines_u[:, :3], k, T_SUB)
    d_ind = _increments(None, lines_w, ind, k, T_SUB)
    dv = _increments(None, lines_w, lines_u[:, 3:], k, T_SUB)
    r_true, r_ind = sd.compute_strapdown(d_true, dv, T_SUB, samples), sd.compute_strapdown(d_ind, dv, T_SUB, samples)
    e = sd.rotation_vector_from_quat(sd.quat_multiply(r_ind.quaternions[-1], sd.quat_conjugate(r_true.quaternions[-1])))
    dv_err = r_ind.velocity_increments_m_s.sum(0) - r_true.velocity_increments_m_s.sum(0)
    return e / span, dv_err / span


def _realisation(seed=3):
    """A random multi-sine: three lines in each of five bands near the helicopter harmonics, each
    band coherent across the six channels (one complex direction per band, random amplitudes)."""
    rng = np.random.default_rng(seed)
    ws, us = [], []
    for f0 in (4.0, 13.0, 26.0, 40.0, 53.0):
        v = np.zeros(6, complex)
        v[:3] = (rng.normal(size=3) + 1j * rng.normal(size=3)) * 4e-4 * 2 * math.pi * f0  # angle ~ 0.4 mrad per line
        v[3:] = 0.3 * (rng.normal(size=3) + 1j * rng.normal(size=3))  # m/s^2
        for df in (-1.0, 0.0, 1.0):
            z = (rng.normal() + 1j * rng.normal()) / math.sqrt(2)
            ws.append(2 * math.pi * (f0 + df))
            us.append(z * v)
    return np.array(ws), np.array(us)


def _check(q_ind, q_pred_rows, system, coning_pred, scull_pred):
    w, u = _realisation()
    runs = [_time_domain(q_ind, w, s * u, system.computer.samples) for s in (1.0, 0.5, 0.25)]
    (att1, acc1), (att2, acc2), (att4, acc4) = runs
    # the non-quadratic part is at most 2 |d(A) - 4 d(A/2)| (a cubic term); twice that
    tol_att = 4 * np.abs(att1 - 4 * att2) + 1e-15
    tol_acc = 4 * np.abs(acc1 - 4 * acc2) + 1e-13
    # the estimate is itself checked: the non-quadratic part shrinks as A^3 (8 x per halving) or
    # faster, so that it is a remainder of the run and not a difference the prediction misses
    for big, mid, small in ((att1, att2, att4), (acc1, acc2, acc4)):
        nq1, nq2 = np.abs(big - 4 * mid), np.abs(mid - 4 * small)
        k = np.argmax(nq1)
        assert nq1[k] >= 6 * nq2[k], (nq1, nq2)
    spectra = sepp.line_spectra(u)
    c = coning_pred(spectra, w)
    s = scull_pred(spectra, w)
    assert np.all(np.abs(att1 - c) <= tol_att), (att1, c, tol_att)
    assert np.all(np.abs(acc1 - s) <= tol_acc), (acc1, s, tol_acc)
    assert np.max(np.abs(c)) > 10 * np.max(tol_att)  # the check resolves the effect
    return att1, c


def test_time_domain_undetected_and_pseudo_coning(system):
    """Gyro outputs through the full closed loop (rate response and acceleration sensitivity):
    the computed frame drifts by undetected + angular_acceleration_sensitivity rows."""
    w, _ = _realisation()
    tr = sepp.vehicle_transfers(system, w)
    q = (tr["rate"] + tr["angular_acceleration_sensitivity"])[:, :, :3]

    def coning(spectra, ww):
        att, _ = sepp.system_level(system, Spectrum(ww, spectra, weights=np.ones(len(ww))))
        return att["undetected_coning"] + att["angular_acceleration_sensitivity"] + att["algorithm"]

    def scull(spectra, ww):
        _, acc = sepp.system_level(system, Spectrum(ww, spectra, weights=np.ones(len(ww))))
        return acc["undetected_sculling"] + acc["angular_acceleration_sensitivity"] + acc["algorithm"]

    _check(q, None, system, coning, scull)


def test_time_domain_acceleration_sensitivity_alone(system):
    """Ideal rate response plus dw = (I/H_c) z_case x dw/dt: the sign and the 1/2 of pseudo-coning,
    and -(I/H_c) <w_x^2 + w_y^2> about z."""
    from tdfg import theory

    mg = system.gyros[0]
    k = theory.transverse_inertia_kg_m2(mg.gyro) / theory.scale_factor_n_m_s(mg.gyro)
    w, u = _realisation()
    q = np.zeros((len(w), 3, 6), complex)
    q[:, :, :3] = np.eye(3)
    # gyro 1 (case = vehicle): dx = -k s W_y, dy = +k s W_x; gyro 2: vehicle z = case x, case y = vehicle x
    q[:, 0, 1] = -k * 1j * w
    q[:, 1, 0] = k * 1j * w
    q[:, 2, 0] = -k * 1j * w
    truth = np.zeros_like(q)
    truth[:, :, :3] = np.eye(3)
    ones = np.ones(len(w))
    pred_c = lambda s, ww: sepp.coning_rate(q, s, ww, ones) - sepp.coning_rate(truth, s, ww, ones)  # noqa: E731
    pred_s = lambda s, ww: sepp.sculling_rate(q, s, ww, ones) - sepp.sculling_rate(truth, s, ww, ones)  # noqa: E731
    att, c = _check(q[:, :, :3], None, system, pred_c, pred_s)
    mean_sq = np.sum(0.5 * (np.abs(u[:, 0]) ** 2 + np.abs(u[:, 1]) ** 2))
    # the formula is the cross term; the prediction adds the self term (1/2)<dphi x dw>, bounded by
    # k^2 sum w |W_x| |W_y|
    self_bound = k * k * np.sum(w * np.abs(u[:, 0]) * np.abs(u[:, 1]))
    assert abs(c[2] - (-k * mean_sq)) <= self_bound


def _peaks_density(sig_hz, seed=1):
    """Gaussian peaks of standard deviation sig_hz at the helicopter harmonics, each (1/2) v v^H."""
    rng = np.random.default_rng(seed)
    peaks = 2 * math.pi * np.array([4.4, 13.2, 26.4, 39.6, 52.8])
    vs = np.array(
        [
            np.concatenate(
                [
                    0.01 * (rng.normal(size=3) + 1j * rng.normal(size=3)),
                    0.5 * (rng.normal(size=3) + 1j * rng.normal(size=3)),
                ]
            )
            for _ in peaks
        ]
    )
    sig = 2 * math.pi * sig_hz

    def density(w):
        z = (w - peaks) / sig
        gauss = np.exp(-0.5 * z * z) / (sig * math.sqrt(2 * math.pi))
        return np.einsum("p,pi,pj->ij", gauss, vs, vs.conj()) / 2

    grid = np.concatenate([wp + sig * np.linspace(-6, 6, 121) for wp in peaks])
    return density, grid, peaks, vs


def test_density_prediction_converges_to_its_lines(system):
    """A density of Gaussian peaks tends to the lines (1/2) v v^H at their centres as the width
    sigma shrinks, as sigma^2 (the transfers' curvature over the peak): the prediction's every row
    (sensor, system drift, specific force; the asymmetry, <|M|>, excepted) at sigma = 0.2 Hz lies
    within 1.5 x the Richardson estimate (4/3)|p(sigma) - p(sigma/2)| of the lines' prediction."""
    _, _, peaks, vs = _peaks_density(0.2)
    lines = sepp.predict_system_errors(system, Spectrum.of_lines(peaks, vs))
    preds = [
        sepp.predict_system_errors(system, Spectrum.tabulate(d, g))
        for d, g, _, _ in (_peaks_density(0.2), _peaks_density(0.1))
    ]
    for blk in ("sensor_drift_rad_s", "system_drift_rad_s", "system_accel_m_s2"):
        ref = getattr(lines, blk)
        wide, narrow = (getattr(p, blk) for p in preds)
        scale = max(np.max(np.abs(v)) for v in ref.values())
        for k in ref:
            if k == "torquer_asymmetry":
                continue
            err = np.abs(wide[k] - ref[k])
            richardson = (4 / 3) * np.abs(wide[k] - narrow[k])
            assert np.all(err <= 1.5 * richardson + 1e-9 * scale), (blk, k, err, richardson)
        # the check resolves the rows: the width's effect is far below them
        assert max(np.max(np.abs(wide[k] - ref[k])) for k in ref) < 1e-3 * scale


def test_refusals(system):
    mg = system.gyros[0]
    with pytest.raises(sepp.SeppError, match="supplied once"):
        sepp.System((mg,))
    with pytest.raises(sepp.SeppError, match="supplies"):
        sepp.MountedGyro(mg.gyro, mg.loop, sepp.IDENTITY, (2,))
    with pytest.raises(EnvError, match="grid_rad_s"):
        trapezoid_weights(np.array([1.0]))


# --------------------------------------------------------------------------- a cone about a gyro's spin axis


def _circular_cone(w_signed, half_angle):
    """Line (w, U) of motion.Coning about the case (= vehicle) z axis: the oscillating rate is
    circular on gyro 1's input axes x, y (turning with the spin for w > 0, against it for w < 0)."""
    from tdfg import motion as mo

    ((w, u),) = [(a, b) for a, b in mo.Coning(half_angle, w_signed).lines() if a > 0]
    return w, u


@pytest.mark.parametrize("f_hz", [7.0, 18.0])
def test_cone_about_the_spin_axis_both_directions(system, f_hz):
    """Undetected coning of a cone about gyro 1's spin axis: -(1 - |a -+ i b|^2) W sin^2(a)/2, with
    G = [[a, b], [-b, a]] the rate transfer and -i b with the spin, +i b against it (docs/system.md
    Sy-2). The two directions differ by the cross-axis part: the diagonal form misses it."""
    alpha = 1e-3
    mg = system.gyros[0]
    got = {}
    for sign in (1, -1):
        w, u = _circular_cone(sign * 2 * math.pi * f_hz, alpha)
        att, _ = sepp.system_level(system, Spectrum.of_lines(np.array([w]), u[None]))
        g = sepp.case_transfers(mg.gyro, mg.loop, np.array([w]))["rate"][0]
        a, b = g[0, 0], g[0, 1]
        assert g[1, 1] == pytest.approx(a, rel=1e-12) and g[1, 0] == pytest.approx(-b, rel=1e-12)
        true = sign * w * math.sin(alpha) ** 2 / 2
        closed = -(1 - abs(a - sign * 1j * b) ** 2) * true
        assert att["undetected_coning"][2] == pytest.approx(closed, rel=1e-9)
        got[sign] = att["undetected_coning"][2] / true
        diagonal = -(1 - abs(a) ** 2)
        # the diagonal form is off by more than 20 % in each direction (docs/system.md, cone table)
        assert abs(diagonal / got[sign] - 1) > 0.2
    assert got[1] < 1.5 * got[-1]  # with the spin more is undetected (both negative ratios)


def test_sculling_takes_the_real_part_of_the_direct_gain(system):
    """Angle a_e sin Wt about x with A sin Wt along y: the computed frame's sculling is
    Re(G_xx) a_e A / 2, so the undetected sculling about z is -(1 - Re G_xx) a_e A / 2 (not 1 - |G|)."""
    mg = system.gyros[0]
    w, a_e, amp = 2 * math.pi * 18.0, 1e-4, 0.5
    u = np.zeros(6, complex)
    u[0] = a_e * w  # rate a_e W cos Wt: the angle a_e sin Wt
    u[4] = -1j * amp  # A sin Wt
    _, acc = sepp.system_level(system, Spectrum.of_lines(np.array([w]), u[None]))
    g = sepp.case_transfers(mg.gyro, mg.loop, np.array([w]))["rate"][0]
    closed = -(1 - g[0, 0].real) * a_e * amp / 2
    assert acc["undetected_sculling"][2] == pytest.approx(closed, rel=1e-12)
    assert abs((1 - abs(g[0, 0])) / (1 - g[0, 0].real) - 1) > 0.2  # the modulus would be wrong here


CONE_SIM_TOL = 2e-4  # of the true coning: benchmarks/cone_direction.py table 2 measures <= 1.0e-4


@pytest.mark.parametrize("sign", [1, -1])
def test_cone_about_the_spin_axis_multibody(system, sign):
    """The multibody gyro under a cone about its spin axis (18.1 Hz, 25 Hz loop, 4 periods), both
    directions: the strapdown frame from its x, y increments (perfect z) drifts about z, beyond the
    sensor mean, by the spectral coning of its total response (undetected plus pseudo-coning rows)
    within CONE_SIM_TOL of the true coning (benchmarks/cone_direction.py does the same per table)."""
    from tdfg import motion as mo
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    mg, alpha = system.gyros[0], 2e-3
    f = 1 / (92 * 3 * T_SUB)  # 18.1 Hz: a period of 92 whole updates, so the window holds whole periods
    w, u = _circular_cone(sign * 2 * math.pi * f, alpha)
    tr = sepp.case_transfers(mg.gyro, mg.loop, np.array([w]))
    q = np.zeros((1, 3, 6), complex)
    q[:, :2, :] = sum(tr.values())
    q[:, 2, 2] = 1.0
    truth = np.zeros((1, 3, 6), complex)
    truth[:, :, :3] = np.eye(3)
    s, ones = sepp.line_spectra(u[None]), np.ones(1)
    c_true = sepp.coning_rate(truth, s, np.array([w]), ones)[2]
    predicted = sepp.coning_rate(q, s, np.array([w]), ones)[2] - c_true

    cl = ClosedLoop(mg.gyro, mg.loop, ModelOptions(platform="driven"), output_rate_hz=1 / T_SUB)
    res = cl.run(mo.Coning(alpha, sign * w), 4 / f, record=True, progress=False)
    assert not res.faults()
    a = res.arrays()
    n = 4 * 92 * 3
    tru = a["true_increment_rad"][-n:]
    ind = np.column_stack([a["indicated_increment_rad"][-n:], tru[:, 2]])
    dv = np.zeros_like(tru)
    e = sd.attitude_error_rad(
        sd.compute_strapdown(tru, dv, T_SUB, 3).quaternions[-1], sd.compute_strapdown(ind, dv, T_SUB, 3).quaternions[-1]
    )
    simulated = (e[2] - (ind - tru)[:, 2].sum()) / (n * T_SUB)
    assert abs(simulated - predicted) <= CONE_SIM_TOL * abs(c_true), (simulated, predicted, c_true)


@pytest.mark.parametrize("loop_name", ["25hz", "50hz"])
def test_increment_transfer_is_the_exact_sampled_loop(loop_name):
    """sepp.case_transfers (closed_loop_response / sinc^2(w T / 2)) against the exact sampled-data
    increment transfer (tdfg.loop.sampled_increment_response), 1 to 100 Hz: within 1e-5 of |G|
    (measured 2.5e-6 / 4.0e-6 at 100 Hz, growing as f^4 from the held torque's images: 1.9e-4 /
    3.9e-4 at 500 Hz), where leaving out the 1 / sinc^2 errs by (w T)^2 / 12 (1.3e-3 at 100 Hz)."""
    g = gyro_mod.load_gyro("sdg1")
    lp = loop_mod.loop_preset(loop_name, g)
    for f in (1.0, 5.0, 20.0, 33.0, 100.0):
        w = 2 * math.pi * f
        exact = loop_mod.sampled_increment_response(g, lp, f)
        pred = sum(sepp.case_transfers(g, lp, np.array([w])).values())[0][:, :2]
        assert np.abs(pred - exact).max() <= 1e-5 * np.abs(exact).max(), f


def test_table_keeps_wide_entries_apart():
    """An entry wider than its column (a mounted system's -19065.751 µg) widens the column and
    still stands apart from its neighbour: every row splits back into its three numbers."""
    from tdfg.sepp import Prediction

    g = 9.80665e-6  # one µg in m/s^2, written by hand
    p = Prediction(
        sensor_drift_rad_s={"anisoinertia": np.array([1e-6, -2e-6, 3e-6])},
        system_drift_rad_s={"undetected_coning": np.array([1e-3, -5e-4, -9e-4])},
        system_accel_m_s2={"undetected_sculling": np.array([2609.578, -8.717, -19065.751]) * g},
    )
    row = next(line for line in p.table().splitlines() if "Sculling" in line)
    assert [float(x) for x in row.split("Motion")[1].split()] == [2609.578, -8.717, -19065.751]

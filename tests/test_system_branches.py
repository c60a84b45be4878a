"""The system level on a system that leaves no branch of the preset's dark: both gyros mounted
reversed and off identity, gyro 1 with a centre-of-mass offset, a suspension compliance and a spin
1 % off its tuned speed, the two gyros on different loops (25 Hz, 50 Hz), a 2-sample computer and a
gravity with three nonzero components. It runs through system.simulate, system.predict_lines and
sepp.predict_system_errors, compared entry by entry.

Tolerances, per entry, from their sources:

* system level (the strapdown computation's rectification, exact to second order in the motion):
  a priori, from the motion and the prediction alone (_system_tolerance): the remainder's bound
  (_remainder_bound: the case angle's rms times the block's largest entry, the cubic term's
  order, plus the static bias turned by the case's mean angle: 5.2e-4 of the drift block, 2.6e-4
  of the specific force's) plus the increment transfer's accuracy
  (TRANSFER_ACCURACY, 5.6e-4 of each line) carried through the entry's mean products
  (_transfer_bound). The runs' own non-quadratic part |d(A) - 4 d(A/2)| and time-step change
  |d(dt) - d(dt/2)| are not in it: they are asserted within those bounds
  (test_dark_system_remainders_within_their_a_priori_bounds), so that an error in the runs fails
  instead of widening its own tolerance. Measured: every entry within 0.34 of its tolerance (0.51
  through the 1-sample computer); the prediction with both loops' gain 0.2 % high fails (the
  specific force in x, 1.12 of its tolerance), and increments with a cubic term fail the
  non-quadratic assertion;
* sensor level (the first-order closed-form error model against the multibody gyro): 5 % of the
  sum of the magnitudes of the motion-induced mechanism rows and 0.5 % of the static ones (gravity
  on the centre-of-mass offset and the compliance), the products of mechanisms the model leaves
  out, plus a floor of 1e-3 of the block's largest entry; the runs' non-quadratic part asserted
  within the first. Measured: the motion-induced parts agree to 3.5 / 1.1 / 0.2 % (x / y / z).

The system-level comparison takes out the truth channel's own drift through the computer (its
sub-interval coning: test_the_truth_channel_through_the_computer), a closed form. The prediction
carries the compliance under gravity (a rate error linear in the motion, E, that sepp folds into
the compliant gyro's indicated rate: test_compliance_under_gravity_against_a_vibrated_gyro holds
the product's E against a vibrated gyro, test_the_system_rows_carry_the_compliance_under_gravity
its coning and sculling in the system rows). What is left (measured: 2.1e-4 of the system drift
block in x, 1.7e-4 of the specific force's; at half the level 2.0e-4 and 2.0e-4 of their
quarter) is mostly quadratic in the level and not moved by the time step: the size of the
transfer's own accuracy, which the tolerance carries. Leaving out either term would stay
inside the entry tolerance (E's is 5.8e-4 of the drift block in z: without it the z residual is
5.9e-4 of the block, with it 6e-6): their own tests hold them.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tdfg import environment, errormodel, sepp, strapdown
from tdfg import loop as loop_mod
from tdfg import system as sy
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions

GRAVITY = (2.0, -3.0, -9.0)  # vehicle axes: every component nonzero and distinct
MOUNT_1 = ["-y", "x", "z"]  # case x on -y, case y on x: gyro 1 supplies x (+ case y) and y (- case x)
MOUNT_2 = ["-z", "-x", "y"]  # case x on -z: gyro 2 supplies z with its sign reversed


@pytest.fixture(scope="module")
def dark_gyro(sdg1):
    g = sdg1.replace(rotor={"com_offset_m": 2e-6, "compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    return g.replace(motor={"spin_rate_rad_s": 1.01 * sdg1.motor.spin_rate_rad_s})


@pytest.fixture(scope="module")
def dark_system(sdg1, dark_gyro):
    g1 = sepp.MountedGyro(
        dark_gyro,
        loop_mod.loop_preset("25hz", dark_gyro, scale_factor_asymmetry=50e-6),
        sy.mounting_matrix("gyro[0].mounting", MOUNT_1),
        (0, 1),
    )
    g2 = sepp.MountedGyro(
        sdg1,
        loop_mod.loop_preset("50hz", sdg1, scale_factor_asymmetry=50e-6),
        sy.mounting_matrix("gyro[1].mounting", MOUNT_2),
        (2,),
    )
    return sepp.System((g1, g2), sepp.Computer(2e-4, 2), GRAVITY)


def _one_sample(system):
    return dataclasses.replace(system, computer=sepp.Computer(system.computer.sub_interval_s, 1))


def _through_computer(run, computer):
    """The run's increments through another computer, as simulate_system processes them: the gyros'
    runs do not depend on the computer's samples per update (the same sub-interval), so this is
    the run simulate_system gives for that computer without running the gyros again."""
    inc, t_sub = run.increments, computer.sub_interval_s
    comp = strapdown.compute_strapdown(inc["indicated_rad"], inc["dv_m_s"], t_sub, computer.samples)
    truth = strapdown.compute_strapdown(inc["true_rad"], inc["dv_m_s"], t_sub, computer.samples)
    total = strapdown.attitude_error_rad(truth.quaternions[-1], comp.quaternions[-1]) / run.duration_s
    accel = (comp.velocity_increments_m_s - truth.velocity_increments_m_s).sum(axis=0) / run.duration_s
    return dataclasses.replace(run, system_drift_rad_s=total - run.sensor_drift_rad_s, system_accel_m_s2=accel)


def _scaled(real, k):
    return dataclasses.replace(real, phasors=k * real.phasors)


@pytest.fixture(scope="module")
def dark_runs(dark_system):
    """0.12 s of ch46c (seed 1): simulated at full level, half level and half the time step, the
    full level's increments also through a 1-sample computer; predicted (lines) at full level, at
    rest and with N = 1. (No run at rest: its system rows vanish, a case at rest has no coning or
    sculling, measured 2e-17 rad/s and 0 m/s^2; its sensor rows are the static ones, which the
    full level's comparison holds with the same tolerance.)"""
    env = environment.load_environment("ch46c")
    real = sy.realise(env, 0.12, 1, dark_system)
    dt = ModelOptions.timestep_s
    sim = {
        "A": sy.simulate_system(dark_system, real, progress=False),
        "half": sy.simulate_system(dark_system, _scaled(real, 0.5), progress=False),
        "fine": sy.simulate_system(dark_system, real, timestep_s=dt / 2, progress=False),
    }
    sim["N1"] = _through_computer(sim["A"], _one_sample(dark_system).computer)
    pred = {
        "A": sy.predict_lines(dark_system, real.motion()),
        "rest": sy.predict_lines(dark_system, _scaled(real, 0.0).motion()),
    }
    # the computer changes the system rows alone: the sensor rows of N = 2, the system level for N = 1
    lines = [(w, u) for w, u in real.motion().lines() if w > 0]
    w, u = np.array([w for w, _ in lines]), np.array([u for _, u in lines])
    att, acc = sepp.system_level(_one_sample(dark_system), environment.Spectrum.of_lines(w, u))
    pred["N1"] = sepp.Prediction(pred["A"].sensor_drift_rad_s, att, acc)
    return real, sim, pred


# the increment transfer's accuracy, 1 to 100 Hz at 2e-5 s, as a fraction of the transfer: 1.3e-4
# in gain and 0.019 deg (3.3e-4 rad) in phase (benchmarks/loop_transfer.py), 1e-4 across the axes
# (test_closed_loop's bound)
TRANSFER_ACCURACY = 1.3e-4 + 3.3e-4 + 1e-4


def _motion_lines(real):
    lines = [(w, u) for w, u in real.motion().lines() if w > 0]
    return np.array([w for w, _ in lines]), np.array([u for _, u in lines])


def _transfer_bound(system, real, block):
    """The transfer's own accuracy e carried through the block's mean products: a relative error e
    of each indicated line moves a mean product (1/2) X_i X_j^* by at most (e/2) (|X_i| |X_j| +
    |X_j| |X_i|), so a coning entry by e sum |X_i| |X_j| / w and a sculling entry by
    (e/2) sum (|X_i| |f_j| + |X_j| |f_i|) / w (sums over the lines). A priori: from the motion and
    the prediction's transfers; the time step's share of e bounds the change from dt to dt/2."""
    w, u = _motion_lines(real)
    x = np.abs(np.einsum("lij,lj->li", sum(sepp.vehicle_transfers(system, w).values()), u))
    other = x if block == "system_drift" else np.abs(u[:, 3:])
    scale = 1.0 if block == "system_drift" else 0.5
    pairs = [scale * np.sum((x[:, i] * other[:, j] + x[:, j] * other[:, i]) / w) for i, j, _ in sepp.CYCLIC]
    if block == "system_drift":
        pairs = [0.5 * p for p in pairs]  # x_i x_j counted twice above
    return TRANSFER_ACCURACY * np.array(pairs)


def _remainder_bound(run, pred, block):
    """An a-priori bound on what the second-order prediction leaves out of the block, from the
    motion and the prediction alone: the run's true increments (the platform's motion, which the
    gyros do not move) and the predicted rows; nothing the gyros' simulation gives.

    The system rows are the quadratic term of an expansion in the motion. The next term is cubic:
    each quadratic product with one more factor of the motion in angle form (the rotation
    vector's next term phi x (phi x w) / 12 in the computer's kinematics; the rates and gravity
    turned by the case angle in the gyro), of the order of the case angle's rms theta about its
    mean (the realised angle, the sum of the true increments from the record's start: 2.6e-4 rad
    here) times the block's largest entry. The drift block also carries a term first order in
    the motion: the static bias b (the prediction at rest: gravity on the centre-of-mass offset,
    the compliance) turned by the case's mean angle <theta> over the record (2.1e-4 rad):
    |<theta>| |b|, 2.6e-4 of the block (the cross product <theta> x b reads (-0.56, -0.38, -1.8) x
    1e-4 of it). Both
    are odd in the level: a remainder L A + c A^3 has the non-quadratic part d(A) - 4 d(A/2) =
    -L + c / 2, within the bound where |L| + |c| is. Measured (the assertions of
    test_dark_system_remainders_within_their_a_priori_bounds): the non-quadratic part 0.03 / 0.12 /
    0.54 of the bound (drift x / y / z), 0.10 / 0.02 / 0.36 (specific force); a run at -A (not
    kept) splits it: c = (-1.1, 0.55, 1.2) x 1e-4 of the drift block (0.45 theta at most), L =
    (-0.36, -0.34, -2.2) x 1e-4 (of the bias term's size and sign), |L| + |c| 0.27 / 0.17 / 0.66
    of the bound; specific force 0.31 / 0.33 / 0.66.
    """
    angle = np.cumsum(run.increments["true_rad"], axis=0)
    mean = angle.mean(axis=0)
    theta_rms = math.sqrt(float(np.mean(np.sum((angle - mean) ** 2, axis=1))))
    bound = theta_rms * np.max(np.abs(sy.totals(pred["A"])[block]))
    if block == "system_drift":
        bias = sy.totals(pred["rest"])["sensor_drift"]
        bound += float(np.linalg.norm(mean)) * float(np.linalg.norm(bias))
    return bound


def _system_tolerance(system, real, run, pred, block):
    """The system rows' tolerance, per entry, a priori: the remainder's bound (_remainder_bound)
    plus the transfer's accuracy (_transfer_bound). Nothing in it is measured from the runs it
    judges: the runs' own non-quadratic part and time-step change are asserted within those
    bounds (test_dark_system_remainders_within_their_a_priori_bounds), so that a simulation
    error fails instead of widening the tolerance."""
    return _remainder_bound(run, pred, block) + _transfer_bound(system, real, block)


def test_dark_system_runs_clean(dark_runs, dark_system):
    real, sim, pred = dark_runs
    assert all(not r.faults for r in sim.values())
    # one settle for both gyros, the longer of their loops' (so that the slower loop has settled):
    # here they differ, and the steps run are both gyros' settle + period at that settle
    dt = ModelOptions.timestep_s
    settles = [
        ClosedLoop(mg.gyro, mg.loop, ModelOptions(platform="driven")).default_settle_s for mg in dark_system.gyros
    ]
    assert max(settles) > 1.05 * min(settles), settles  # 0.108 and 0.097 s
    assert sim["A"].steps == 2 * int(round((max(settles) + real.period_s) / dt)), (sim["A"].steps, settles)
    # the system level resolves its rows: each block far above its tolerance
    for block in ("system_drift", "system_accel"):
        tol = _system_tolerance(dark_system, real, sim["A"], pred, block)
        assert np.max(np.abs(sim["A"].as_dict()[block])) > 300 * np.max(tol), (block, tol)


@pytest.mark.parametrize("block", ["system_drift", "system_accel"])
def test_dark_system_remainders_within_their_a_priori_bounds(dark_system, dark_runs, block):
    """The runs' own non-quadratic part |d(A) - 4 d(A/2)| (the rest run's entry taken out) within
    the remainder's bound, and their time-step change |d(dt) - d(dt/2)| within the transfer's
    accuracy (a first-order integrator's error at dt is twice its change to dt/2, and the transfer's
    accuracy at dt bounds the error): measured 0.01 / 0.08 / 0.06 of it (drift), 0.03 / 0.07 / 0.02
    (specific force; x / y / z). A simulation error that is not quadratic in the level, or that moves with the
    time step, fails here instead of widening the entry tolerance."""
    real, sim, pred = dark_runs
    a, h, f = (sim[k].as_dict()[block] for k in ("A", "half", "fine"))
    nonquad = np.abs(a - 4 * h)  # the rows at rest vanish
    bound = _remainder_bound(sim["A"], pred, block)
    assert np.all(nonquad <= bound), (block, nonquad / bound)
    step = _transfer_bound(dark_system, real, block)
    assert np.all(np.abs(a - f) <= step), (block, np.abs(a - f) / step)


def _case_lines(run, real):
    """(w, U): the case motion's lines as the run realised them, vehicle axes: the DFT of the true
    increments at the realisation's harmonics over the increment gain (1 - exp(-i w T)) / (i w),
    phases referred to the first sub-interval's end (a common phase leaves every mean unchanged)."""
    tau = real.period_s / len(run.increments["true_rad"])
    k = np.rint(real.frequency_hz * real.period_s).astype(int)
    w = 2 * math.pi * real.frequency_hz
    gain = (1 - np.exp(-1j * w * tau)) / (1j * w)
    f = np.fft.fft(run.increments["true_rad"], axis=0)[k]
    return w, 2 * f / (len(run.increments["true_rad"]) * gain[:, None])


def _truth_channel_error(system, w, u):
    """The truth channel's attitude drift through the N-sample computer, rad/s (docs/system.md,
    "The truth channel"): [r_N(w) + 1 - sinc(w T)] times the true coning of the lines u (3 rows)."""
    cp = system.computer
    ratio = (
        strapdown.coning_error_ratio(w, cp.sub_interval_s, cp.samples) + 1 - np.sinc(w * cp.sub_interval_s / math.pi)
    )
    q = np.zeros((len(w), 3, 6), complex)
    q[:, :, :3] = np.eye(3)
    spec = environment.Spectrum.of_lines(w, np.concatenate([u, np.zeros_like(u)], axis=1))
    return sepp.coning_rate(q, spec.values, w, spec.weights, ratio)


@pytest.mark.parametrize("level", ["A", "N1"])
def test_the_truth_channel_through_the_computer(dark_system, dark_runs, level):
    """simulate_system takes its truth through the same computer: the case's exact rotation vector
    per sub-interval, in place of the rate integral the coning terms assume, carries the
    sub-interval coning (1 - sinc(w T)) of the true coning on top of the algorithm's r_N. Against
    the exact chain of the same rotation vectors: that closed form, within the third-order
    remainder, sum |theta| of the lines (rad) times the term. For N = 1 the two cancel exactly."""
    real, sim, _ = dark_runs
    system = dark_system if level == "A" else _one_sample(dark_system)
    run, cp = sim[level], system.computer
    inc = run.increments["true_rad"]
    truth = strapdown.compute_strapdown(inc, None, cp.sub_interval_s, cp.samples)
    exact = strapdown.compose(strapdown.quat_from_rotation_vector(inc))
    got = strapdown.attitude_error_rad(exact[-1], truth.quaternions[-1]) / run.duration_s
    w, u = _case_lines(run, real)
    want = _truth_channel_error(system, w, u)
    if level == "N1":  # chaining the exact rotation vectors is exact: to the quaternions' rounding
        assert np.max(np.abs(got)) <= 1e-15 and np.max(np.abs(want)) <= 1e-12 * np.max(np.abs(run.system_drift_rad_s))
        return
    theta = np.max(np.sum(np.abs(u / (1j * w[:, None])), axis=0))  # 4.9e-4 rad: measured 3.0e-4 of the term
    tol = theta * np.max(np.abs(want))
    assert np.all(np.abs(got - want) <= tol), (got, want, tol)
    # resolved (far above the N = 1 chain's rounding, 1e-15), and 5.5e-5 / 9.1e-6 / 9.4e-5 of the
    # system drift block here (docs/system.md)
    assert np.max(np.abs(want)) > 1e4 * 1e-15
    frac = want / np.max(np.abs(run.system_drift_rad_s))
    np.testing.assert_allclose(frac, [-5.5e-5, 9.1e-6, 9.4e-5], rtol=0.02)


def _compliance_gravity_transfer(gyro, loop, w, gravity_case):
    """(n, 2, 6): the product's E, the part of the indicated case rate per unit case motion [W, f]
    that the compliance under gravity adds (sepp.case_transfers with gravity in case axes, less
    the same without)."""
    with_g = sepp.case_transfers(gyro, loop, w, tuple(gravity_case))["rate"]
    return with_g - sepp.case_transfers(gyro, loop, w)["rate"]


def test_compliance_under_gravity_against_a_vibrated_gyro(sdg1):
    """A balanced, compliant gyro vibrated along x at 20 Hz (10 m/s^2) under gravity along its spin
    axis: the indicated rate's line against the product's E (_compliance_gravity_transfer), which
    carries the sprung rotor's dynamic compliance (docs/error_model.md, E-C3): measured 1.1e-4 of
    the line (8.0e-4 with the quasi-static E, the suspension mode's (w / w_n)^2 = 7.9e-4 at 712
    Hz); tolerance the increment transfer's measured accuracy TRANSFER_ACCURACY, which the
    quasi-static E exceeds. (Without gravity the line vanishes: measured below 1e-6 of it.)"""
    from tdfg.motion import LinearSine

    g = sdg1.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    lp = loop_mod.loop_preset("25hz", g)
    t_s = lp.sample_period_s
    w = 2 * math.pi * 20.0
    amp = 10.0 / w**2
    n = 2 * round(1 / (20.0 * t_s))  # two periods
    want = _compliance_gravity_transfer(g, lp, np.array([w]), (0.0, 0.0, -9.81))[0][:, 3] * (1j * amp * w * w)
    cl = ClosedLoop(g, lp, ModelOptions(platform="driven", gravity_m_s2=(0.0, 0.0, -9.81)), output_rate_hz=1 / t_s)
    a = cl.run(LinearSine("x", amp, 20.0), n * t_s, settle_s=0.1, record=True, progress=False).arrays()
    t = a["time_s"][-n:] - t_s
    basis = np.column_stack([np.ones_like(t), np.cos(w * t), -np.sin(w * t)])
    c, *_ = np.linalg.lstsq(basis, a["indicated_increment_rad"][-n:], rcond=None)
    got = (c[1] + 1j * c[2]) / ((np.exp(1j * w * t_s) - 1) / (1j * w))  # the rate's phasor
    tol = TRANSFER_ACCURACY * np.max(np.abs(want))
    assert np.all(np.abs(got - want) <= tol), (got, want, tol)


def test_compliance_under_gravity_turned_by_an_angular_vibration(sdg1):
    """E's angular part: the same compliant gyro under gravity along its spin axis, rate 0.1 rad/s
    at 20 Hz about case y; the indicated rate's line with gravity less the same without (a rigid
    rotor's lines are equal to the last bit) against E's W column. Gravity turns in the rotor's
    axes, which follow the case with the loop's lag (40 deg here): with the case's angle instead
    the line is off by 0.59 of itself. With the sprung rotor's dynamic compliance (E-C3, E-C4)
    measured 4.1e-4 of the line (3.1e-3 with the quasi-static E, the axial mode's (w / w_n)^2 =
    3.9e-3); tolerance TRANSFER_ACCURACY, as above."""
    from tdfg.motion import AngularSine

    g = sdg1.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    lp = loop_mod.loop_preset("25hz", g)
    t_s, w, amp = lp.sample_period_s, 2 * math.pi * 20.0, 0.1
    n = 2 * round(1 / (20.0 * t_s))

    def line(gravity):
        cl = ClosedLoop(g, lp, ModelOptions(platform="driven", gravity_m_s2=gravity), output_rate_hz=1 / t_s)
        a = cl.run(AngularSine("y", amp, 20.0), n * t_s, settle_s=0.1, record=True, progress=False).arrays()
        t = a["time_s"][-n:] - t_s
        basis = np.column_stack([np.ones_like(t), np.cos(w * t), -np.sin(w * t)])
        c, *_ = np.linalg.lstsq(basis, a["indicated_increment_rad"][-n:], rcond=None)
        return (c[1] + 1j * c[2]) / ((np.exp(1j * w * t_s) - 1) / (1j * w))

    got = line((0.0, 0.0, -9.81)) - line((0.0, 0.0, 0.0))
    want = _compliance_gravity_transfer(g, lp, np.array([w]), (0.0, 0.0, -9.81))[0][:, 1] * (-1j * amp)
    tol = TRANSFER_ACCURACY * np.max(np.abs(want))
    assert np.all(np.abs(got - want) <= tol), (got, want, tol)


def _gravity_rows(system, w, u):
    """What the compliance under gravity adds to the system rows of the lines (w, u), from the case
    axes' E (held against the vibrated gyro above) turned into vehicle axes here: the coning and
    sculling of the indicated rate with E against without."""
    free = dataclasses.replace(system, gravity_m_s2=(0.0, 0.0, 0.0))  # E vanishes without gravity
    q = sum(sepp.vehicle_transfers(free, w).values())
    extra = np.zeros_like(q)
    g_v = np.asarray(system.gravity_m_s2, float)
    for mg in system.gyros:
        r = mg.matrix()
        e = _compliance_gravity_transfer(mg.gyro, mg.loop, w, r.T @ g_v)
        for a in mg.supplies:
            c, sign = mg.case_axis(a)
            extra[:, a, :] = sign * e[:, c, :] @ sepp.motion_rotation(r)
    spec = environment.Spectrum.of_lines(w, u)
    args = (spec.values, w, spec.weights)
    return {
        "system_drift": sepp.coning_rate(q + extra, *args) - sepp.coning_rate(q, *args),
        "system_accel": sepp.sculling_rate(q + extra, *args) - sepp.sculling_rate(q, *args),
    }


def test_the_system_rows_carry_the_compliance_under_gravity(dark_system):
    """sepp folds E into each compliant gyro's indicated-rate transfer (gravity turned into its
    case axes, the motion into them): the system rows' totals with gravity less those without are
    the coning and sculling of E with the whole indicated rate (_gravity_rows), to the algorithm
    row's share of E (r_N, below 1e-6 here) and rounding; resolved far above that."""
    real = sy.realise(environment.load_environment("ch46c"), 0.12, 1, dark_system)
    lines = [(w, u) for w, u in real.motion().lines() if w > 0]
    w, u = np.array([w for w, _ in lines]), np.array([u for _, u in lines])
    spec = environment.Spectrum.of_lines(w, u)
    free = dataclasses.replace(dark_system, gravity_m_s2=(0.0, 0.0, 0.0))
    want = _gravity_rows(dark_system, w, u)
    for k, (with_g, without) in enumerate(zip(sepp.system_level(dark_system, spec), sepp.system_level(free, spec))):
        block = ("system_drift", "system_accel")[k]
        got = sum(with_g.values()) - sum(without.values())
        tol = 1e-6 * np.max(np.abs(want[block]))
        assert np.all(np.abs(got - want[block]) <= tol), (block, got, want[block], tol)
        assert np.min(np.abs(want[block])) > 1e3 * tol  # resolved on every axis


@pytest.mark.parametrize("block", ["system_drift", "system_accel"])
def test_dark_system_level_entry_by_entry(dark_system, dark_runs, block):
    real, sim, pred = dark_runs
    got = sim["A"].as_dict()[block]
    want = sy.totals(pred["A"])[block]
    if block == "system_drift":  # the truth channel's own drift through the computer, taken out
        want = want - _truth_channel_error(dark_system, *_case_lines(sim["A"], real))
    tol = _system_tolerance(dark_system, real, sim["A"], pred, block)
    assert np.all(np.abs(got - want) <= tol), (block, got, want, tol)
    if block == "system_drift":  # E resolved in z: the residual 6e-6 of the block, E's entry 5.8e-4
        lines = [(w, u) for w, u in real.motion().lines() if w > 0]
        e = _gravity_rows(dark_system, np.array([w for w, _ in lines]), np.array([u for _, u in lines]))[block]
        assert abs(got[2] - want[2]) <= 0.05 * abs(e[2]), (got, want, e)


@pytest.mark.parametrize("block", ["system_drift", "system_accel"])
def test_dark_system_with_a_one_sample_computer(dark_system, dark_runs, block):
    """The same gyro runs through an uncompensated (N = 1) computer, within the tolerance of the
    2-sample runs (the gyros' part is the same; the truth channel carries nothing for N = 1). Its
    algorithm rows (r_1 = -7e-4 at 53 Hz) stay below that tolerance here;
    test_algorithm_rows_against_the_computer_run resolves them."""
    real, sim, pred = dark_runs
    got = sim["N1"].as_dict()[block]
    want = sy.totals(pred["N1"])[block]
    tol = _system_tolerance(dark_system, real, sim["A"], pred, block)
    assert np.all(np.abs(got - want) <= tol), (block, got, want, tol)


def test_dark_sensor_level_entry_by_entry(dark_runs):
    """The sensor rows against the error model, a priori: 5 % of the motion-induced rows' magnitudes
    and 0.5 % of the static ones, plus 1e-3 of the block's largest entry (measured 0.14 / 0.03 /
    0.006 of it, x / y / z). The products the model leaves out (5 % of the motion rows) bound the
    runs' non-quadratic part too, the static rows (the prediction at rest) and the torquer
    asymmetry (first order in the level, <|M|>) taken out: measured 0.03 / 0.01 / 0.001 of it."""
    _, sim, pred = dark_runs
    rows_a, rows_0 = pred["A"].sensor_drift_rad_s, pred["rest"].sensor_drift_rad_s
    motion = 0.05 * sum(np.abs(rows_a[k] - rows_0[k]) for k in rows_a)
    a, h = (sim[k].as_dict()["sensor_drift"] for k in ("A", "half"))
    tol = motion + 0.005 * sum(np.abs(v) for v in rows_0.values()) + 1e-3 * np.max(np.abs(a))
    want = sy.totals(pred["A"])["sensor_drift"]
    assert np.all(np.abs(a - want) <= tol), (a, want, tol)
    z, lin = sy.totals(pred["rest"])["sensor_drift"], rows_a["torquer_asymmetry"]
    nonquad = np.abs((a - z - lin) - 4 * (h - z - 0.5 * lin))
    assert np.all(nonquad <= motion), (nonquad, motion)
    # the static mass-unbalance bias (gravity in each case's axes) is resolved
    assert np.all(np.abs(rows_0["mass_unbalance"][:2]) > 5 * tol[:2])


def _as_density(real):
    """The realisation's lines as a density on a grid of their frequencies: S_k = (1/2) U U^H / w_k
    with w_k the trapezoid weight, so that the density's integrals are the lines' sums."""
    lines = [(w, u) for w, u in real.motion().lines() if w > 0]
    grid = np.array([w for w, _ in lines])
    return environment.Spectrum.of_lines(grid, np.array([u for _, u in lines]))


# the rows that are means of products (exact for lines and density alike); the torquer asymmetry
# is <|M|>: a Gaussian's for a density, the lines' own for lines
QUADRATIC = ("anisoinertia", "cross_coupling", "misalignment", "mass_unbalance", "compliance")


@pytest.mark.parametrize("computer", ["A", "N1"])
def test_density_path_equals_the_lines_path(dark_system, dark_runs, computer):
    """sepp.predict_system_errors takes the density into each case as T S T^T; predict_lines rotates the motion
    (system.RotatedMotion) and evaluates the lines. The same lines through both: equal (the
    2-sample computer, and the 1-sample one)."""
    real, _, pred = dark_runs
    spectrum = _as_density(real)
    system = dark_system if computer == "A" else _one_sample(dark_system)
    dens = sepp.predict_system_errors(system, spectrum)
    lines = pred[computer]
    for k in QUADRATIC:
        a, b = dens.sensor_drift_rad_s[k], lines.sensor_drift_rad_s[k]
        # the lines of one realisation also carry its mean attitude (-Re sum Phi, which tilts gravity)
        # in the mass-unbalance row (docs/error_model.md, "Mass unbalance in vibration"); a
        # stationary density has none: 6.5e-4 of the row here (-<phi x a> both paths carry)
        rel = 1e-3 if k == "mass_unbalance" else 1e-9
        assert np.max(np.abs(a - b)) <= rel * np.max(np.abs(b)) + 1e-18, (k, a, b)
    for blk in ("system_drift_rad_s", "system_accel_m_s2"):
        for k, b in getattr(lines, blk).items():
            a = getattr(dens, blk)[k]
            assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b)) + 1e-18, (blk, k)


def test_sensor_level_is_the_gyro_model_in_case_axes(dark_system, dark_runs):
    """Each vehicle entry is ± one case entry of errormodel.error_terms on the case motion, written out
    here: vehicle axis a = R[a, c] case axis c; the case density P S P^T with P = blockdiag(R^T, R^T)
    and gravity R^T g."""
    real, _, _ = dark_runs
    spectrum = _as_density(real)
    got = sepp.sensor_level(dark_system, spectrum)
    for mg in dark_system.gyros:
        r = mg.matrix()
        p = np.kron(np.eye(2), r.T)
        case = errormodel.error_terms(
            mg.gyro,
            mg.loop,
            spectrum=environment.Spectrum(
                spectrum.grid_rad_s, np.einsum("ij,njk,lk->nil", p, spectrum.values, p), weights=spectrum.weights
            ),
            gravity_m_s2=tuple(r.T @ np.asarray(GRAVITY)),
            only=tuple(sepp.SENSOR_NAMES),
        )
        for key, name in sepp.SENSOR_NAMES.items():
            for a in mg.supplies:
                c = int(np.flatnonzero(np.abs(r[a]) > 0.5)[0])
                assert got[name][a] == pytest.approx(r[a, c] * case[key].drift_rad_s[c], rel=1e-12, abs=1e-300)


def test_transfer_parts_of_the_detuned_gyro(dark_gyro):
    """The parts of the indicated-rate transfer add to the closed loop for a detuned gyro (the
    detuning part carries -I s), and the mass-unbalance part at zero frequency is the static drift
    of the error model under gravity (specific force -g at rest)."""
    lp = loop_mod.loop_preset("25hz", dark_gyro)
    f_hz = np.array([1.0, 13.2, 60.0])
    parts = sepp.case_transfers(dark_gyro, lp, 2 * math.pi * f_hz)
    assert np.max(np.abs(parts["detuning"])) > 1e-6  # the detuning is resolved
    for k, f in enumerate(f_hz):
        ref = loop_mod.closed_loop_response(dark_gyro, lp, float(f))
        ref = ref * float(sepp.increment_gain(lp, np.array([2 * math.pi * f]))[0])  # the computer's increments
        assert np.max(np.abs(sum(p[k][:, :2] for p in parts.values()) - ref)) < 1e-13
    grav = np.array([3.0, 2.0, -9.0])
    static = errormodel.error_terms(dark_gyro, lp, None, gravity_m_s2=tuple(grav), only=("mass_unbalance",))
    dc = np.real(sepp.case_transfers(dark_gyro, lp, np.array([1e-7]))["mass_unbalance"][0] @ np.r_[0, 0, 0, -grav])
    assert np.all(np.abs(static["mass_unbalance"].drift_rad_s) > 1e-6)
    np.testing.assert_allclose(dc, static["mass_unbalance"].drift_rad_s, rtol=1e-6)


# --------------------------------------------------------------------------- the computer's rows


def _increments(w, rows, k, t):
    """Exact increments over k sub-intervals of sum_l Re(rows_l exp(i w_l t)), rows (L, 3)."""
    g = (np.exp(1j * w * t) - 1) / (1j * w)
    e = np.exp(1j * np.outer(t * np.arange(k), w))
    return np.real(e @ (rows * g[:, None]))


def _lines(seed=4):
    """Lines at whole hertz (exact means over whole seconds) up to 200 Hz, where the algorithms differ."""
    rng = np.random.default_rng(seed)
    w = 2 * math.pi * np.array([7.0, 31.0, 97.0, 151.0, 199.0])
    u = np.zeros((len(w), 6), complex)
    u[:, :3] = 2e-3 * w[:, None] * (rng.normal(size=(len(w), 3)) + 1j * rng.normal(size=(len(w), 3)))
    u[:, 3:] = 2.0 * (rng.normal(size=(len(w), 3)) + 1j * rng.normal(size=(len(w), 3)))
    return w, u


def _algorithm_difference(q, w, u, samples, t_sub):
    """(attitude, specific force) of the N-sample computer minus the 3-sample one on the same
    indicated increments over 3 s (whole updates of both): the difference of their residuals."""
    k = int(round(3.0 / t_sub))
    d = _increments(w, np.einsum("lij,lj->li", q, u), k, t_sub)
    dv = _increments(w, u[:, 3:], k, t_sub)
    r_n, r_3 = strapdown.compute_strapdown(d, dv, t_sub, samples), strapdown.compute_strapdown(d, dv, t_sub, 3)
    att = strapdown.rotation_vector_from_quat(
        strapdown.quat_multiply(r_n.quaternions[-1], strapdown.quat_conjugate(r_3.quaternions[-1]))
    )
    dvel = r_n.velocity_increments_m_s.sum(0) - r_3.velocity_increments_m_s.sum(0)
    return att / 3.0, dvel / 3.0


@pytest.mark.parametrize("samples", [1, 2])
def test_algorithm_rows_against_the_computer_run(dark_system, samples):
    """The algorithm rows of an N-sample computer (1 ms sub-interval) minus those of a 3-sample one,
    against the two computers run on the same increments of the dark system's gyros; tolerance four
    times the measured non-quadratic part plus the quaternion chain's rounding."""
    t_sub = 1e-3
    w, u = _lines()
    systems = {n: dataclasses.replace(dark_system, computer=sepp.Computer(t_sub, n)) for n in (samples, 3)}
    tr = sepp.vehicle_transfers(systems[3], w)
    q = sum(tr.values())  # indicated rate per unit motion, (L, 3, 6)
    runs = [_algorithm_difference(q, w, s * u, samples, t_sub) for s in (1.0, 0.5)]
    preds = {n: sepp.system_level(s, environment.Spectrum.of_lines(w, u)) for n, s in systems.items()}
    for i, floor in ((0, 1e-15), (1, 1e-13)):
        got, half = runs[0][i], runs[1][i]
        want = preds[samples][i]["algorithm"] - preds[3][i]["algorithm"]
        tol = 4 * np.abs(got - 4 * half) + floor
        assert np.all(np.abs(got - want) <= tol), (i, got, want, tol)
        assert np.max(np.abs(want)) > 5 * np.max(tol)  # resolved

"""Closed-loop strapdown operation against closed forms (the report's Ch. 3; docs/relations.md B)."""

import math

import numpy as np
import pytest

from tdfg import errormodel, measure, theory
from tdfg import loop as loop_mod
from tdfg.closedloop import ClosedLoop
from tdfg.loop import LoopDesign, LoopError
from tdfg.model import ModelOptions
from tdfg.motion import AngularSine, ConstantRate, Motion, Sampled
from tdfg.sim import SimulationError


@pytest.fixture(scope="module")
def loop25(sdg1):
    return loop_mod.loop_preset("25hz", sdg1)


@pytest.fixture(scope="module")
def driven(sdg1, loop25):
    return ClosedLoop(sdg1, loop25, output_rate_hz=5000.0)


@pytest.mark.parametrize("rate", [(0.1, 0, 0), (0, 0.1, 0), (0.07, -0.05, 0), (-0.0707, -0.0707, 0)])
def test_constant_rate_scale_factor(driven, rate):
    """Omega_hat = (My, -Mx)/H_c (the report's 3.3-3) with H_c = (C_r + sum(A - B + C)/2) N (B):
    scale-factor error below 1e-5. The transient left after the default settling is e^-12 of the
    steady deflection, 1e-7 of the rate over 0.1 s. Rates stay near 0.1 rad/s: above them the
    second-order scale factor of the spin-motor load grows as W^2 (test_second_order_scale_factor)."""
    res = driven.run(ConstantRate(rate), duration_s=0.1)
    sf = res.stats.scale_factor_error
    for k in range(2):
        if rate[k] != 0:
            assert abs(sf[k]) < 1e-5, (rate, sf)
    # the truth is the simulated case, not the command: the heavy platform still lags a little
    assert np.allclose(res.stats.mean_true_rate_rad_s, rate, rtol=2e-3, atol=1e-6)


@pytest.mark.parametrize("loop_name", ["25hz", "50hz"])
def test_second_order_scale_factor(sdg1, loop_name):
    """Under a constant rate W the torque about case y has the part M_y th_x along the tilted spin
    axis; the proportional speed loop answers with dN = M_y th_x / kv and the output errs by dN/N,
    -|W|^2/(w_b w_s); the speed loop also damps the hinge's 2N rate ripple, whose rectified torque
    adds (1/8)(w_s/w_b)^2 of that, 2.0 % in the 25 Hz loop, 0.49 % in the 50 Hz loop
    (errormodel.spin_load, docs/error_model.md SL-1 ... SL-4): -2.53e-5 at 0.5 rad/s in the 25 Hz
    loop. The runs settle for twice the default (the slowest pole's tail then leaves ~1e-9). Over
    0.05 s at 2e-5 s the simulation exceeds the closed form by +7.0 ... +7.8e-10 at every rate in both
    loops (the time step's: +2.2e-10 at 1e-5 s) and, in the 25 Hz loop, by a part of higher order
    (~W^4, 2.0e-9 at 0.5 rad/s at either time step, 8e-5 of the term): each rate is held to 1e-9
    plus 1.5e-4 of the term. Without SL-3 the 25 Hz loop misses by 1.9e-8 at 0.1 rad/s, and SL-3 x 1.01
    by 4.9e-9 more at 0.5 rad/s: both fail. The W^2 coefficient within the two rates' allowances."""
    lp = loop_mod.loop_preset(loop_name, sdg1)
    cl = ClosedLoop(sdg1, lp, output_rate_hz=1000.0)
    # docs/error_model.md SL-4's last column: (sim - SL-2)/SL-2, SL-2 the term's approximation
    without_sl3 = {"25hz": (0.0190, 0.0196, 0.0196), "50hz": (0.0035, 0.0048, 0.0049)}[loop_name]
    sim, model, tol = {}, {}, {}
    for w_, quoted in zip((0.1, 0.3, 0.5), without_sl3):
        motion = ConstantRate((w_, 0.0, 0.0))
        sim[w_] = cl.run(motion, duration_s=0.05, settle_s=2 * cl.default_settle_s).stats.scale_factor_error[0]
        term = errormodel.error_terms(sdg1, lp, motion, only=("spin_load",))["spin_load"]
        model[w_], sl2 = term.drift_rad_s[0] / w_, term.approximation_rad_s[0] / w_
        tol[w_] = 1e-9 + 1.5e-4 * abs(model[w_])
        assert abs(sim[w_] - model[w_]) <= tol[w_], (w_, sim[w_], model[w_], sim[w_] - model[w_])
        assert abs((sim[w_] - sl2) / sl2 - quoted) <= 5e-5, (w_, (sim[w_] - sl2) / sl2)
        if loop_name == "25hz":  # the closed form without SL-3 fails here
            assert abs(sim[w_] - sl2) > 1e-9 + 1.5e-4 * abs(sl2)
    b_sim = (sim[0.5] - sim[0.3]) / (0.5**2 - 0.3**2)
    b_model = (model[0.5] - model[0.3]) / (0.5**2 - 0.3**2)
    assert abs(b_sim - b_model) <= (tol[0.5] + tol[0.3]) / (0.5**2 - 0.3**2)
    bw = 2 * math.pi * loop_mod.PRESET_BANDWIDTH_HZ[loop_name]
    ws = 2 * math.pi * sdg1.motor.speed_loop_bandwidth_hz
    # SL-2: (H_c/N)/C_spin = 0.9808 for the SDG-1; SL-3: (C_r/C_spin)(C_r N/H_c)/(8 (1 + (w_s/2N)^2)) = 0.1210
    assert b_model == pytest.approx(-(0.9808 + 0.1210 * (ws / bw) ** 2) / (bw * ws), rel=2e-4)


def test_second_order_scale_factor_fast_speed_loop(sdg1):
    """SL-3 off the preset: a 40 Hz speed loop (SL-3 30 % of SL-2, its 1/(1 + (w_s/2N)^2) 4 % of
    SL-3), the rate about y and negative, -0.5 rad/s in the 25 Hz loop, 0.05 s after twice the
    default settling. The y axis reads +2.45e-9 above the model (3.0e-4 of the term; about x +8.0e-10,
    either sign of the rate the same; with the 10 Hz speed loop y +3.9e-9, x +2.7e-9): held to 1e-9 plus
    3.5e-4 of the term. Without the 1/(1 + (w_s/2N)^2) the model misses by 7.8e-8."""
    g = sdg1.replace(motor={"speed_loop_bandwidth_hz": 40.0})
    lp = loop_mod.loop_preset("25hz", g)
    cl = ClosedLoop(g, lp, output_rate_hz=1000.0)
    motion = ConstantRate((0.0, -0.5, 0.0))
    sim = cl.run(motion, duration_s=0.05, settle_s=2 * cl.default_settle_s).stats.scale_factor_error[1]
    term = errormodel.error_terms(g, lp, motion, only=("spin_load",))["spin_load"]
    model, sl2 = term.drift_rad_s[1] / -0.5, term.approximation_rad_s[1] / -0.5
    assert abs(sim - model) <= 1e-9 + 3.5e-4 * abs(model), (sim, model, sim - model)
    assert (sim - sl2) / sl2 == pytest.approx(0.304, abs=1e-3)


def test_spin_axis_rate_gives_no_output(driven):
    res = driven.run(ConstantRate((0.0, 0.0, 0.1)), duration_s=0.1)
    assert np.all(np.abs(res.stats.mean_indicated_rate_rad_s) < 1e-9)
    assert res.stats.mean_true_rate_rad_s[2] == pytest.approx(0.1, rel=2e-3)


@pytest.mark.parametrize("freq", [5.0, 10.0, 20.0, 35.0, 50.0])
def test_frequency_response(sdg1, loop25, driven, freq):
    """Gain within 2e-3 and phase within 0.04 deg of the analytic sampled closed loop (the report's
    3.2-8 / 3.3-7 in matrix form, tdfg.loop.closed_loop_response), up to twice the bandwidth, the
    cross axis within 2e-3 of the direct gain: five times the remainders at 50 Hz (measured from 5
    to 50 Hz, growing with frequency: gain 4e-6 ... 3.9e-4, phase 1e-5 ... 7.4e-3 deg, cross axis
    1.5e-5 ... 5.1e-4), over at least 0.1 s and one period (the 5 Hz figures over two: the same)."""
    res = driven.run(AngularSine("x", 0.05, freq), duration_s=max(0.1, 1 / freq), record=True)
    a = res.arrays()
    t = a["time_s"] - 0.5 / 5000.0  # interval mid-points; both series are interval means
    keep = t > res.settle_s
    w = 2 * math.pi * freq
    true_x = measure.phasor(t[keep], a["true_rate_rad_s"][keep, 0], w)
    for k in range(2):
        g_sim = measure.phasor(t[keep], a["indicated_rate_rad_s"][keep, k], w) / true_x
        g_th = loop_mod.closed_loop_response(sdg1, loop25, freq)[k, 0]
        if k == 0:  # the direct axis: the gain and phase a user quotes
            assert abs(g_sim) == pytest.approx(abs(g_th), rel=2e-3)
            assert abs(math.degrees(np.angle(g_sim / g_th))) < 0.04
        else:  # cross axis, relative to the direct gain
            assert abs(g_sim - g_th) < 2e-3 * abs(loop_mod.closed_loop_response(sdg1, loop25, freq)[0, 0])


def test_angular_acceleration_sensitivity(sdg1):
    """A ramp of case rate about x (constant acceleration alpha) leaves, once the loop has settled,
    a constant cross-axis error (I / H_c) alpha on y (the report's 3.3-7, 4.1.4; docs/relations.md C) and the
    loop lag -(H / kd) alpha on x. Exact for a ramp: higher terms of the loop vanish on it. Heavy
    gimbals (A_g = B_g = C_g = 5e-6 kg m^2, retuned) put I/H_c 5 % away from the rotor's own
    A_r/(C_r N), which the SDG-1 (5e-4 apart) could not tell from it."""
    g = sdg1.replace(
        gimbal={"inner_axis_inertia_kg_m2": 5e-6, "outer_axis_inertia_kg_m2": 5e-6, "polar_inertia_kg_m2": 5e-6},
        flexure={
            "inner_stiffness_n_m_per_rad": 5e-6 * 628.0**2 / 2,
            "outer_stiffness_n_m_per_rad": 5e-6 * 628.0**2 / 2,
        },
    )
    expected = theory.transverse_inertia_kg_m2(g) / theory.scale_factor_n_m_s(g)
    rotor_only = g.rotor.transverse_inertia_kg_m2 / (g.rotor.polar_inertia_kg_m2 * g.motor.spin_rate_rad_s)
    assert abs(expected / rotor_only - 1) > 0.04
    alpha = 0.2  # rad/s^2; the rate reaches 0.04 rad/s, where nonlinear terms are below 1e-3
    ramp = Sampled(np.array([0.0, 1.0]), np.array([[0.0, 0, 0], [alpha, 0, 0]]), np.zeros((2, 3)))
    cl = ClosedLoop(g, loop_mod.loop_preset("25hz", g), output_rate_hz=5000.0)
    drift = cl.run(ramp, duration_s=0.1).stats.mean_drift_rad_s
    assert drift[1] / alpha == pytest.approx(expected, rel=5e-3)
    kd = cl.loop.fd_num[0]
    assert drift[0] / alpha == pytest.approx(-theory.angular_momentum_n_m_s(g) / kd, rel=2e-2)


def test_torquer_reactions_are_internal(sdg1, loop25):
    """Platform free to rotate, no gravity: platform + gyro angular momentum is conserved while
    the loop rebalances a real rate."""
    opts = ModelOptions(platform="free", gravity_m_s2=(0.0, 0.0, 0.0), platform_inertia_kg_m2=(0.05,) * 3)
    cl = ClosedLoop(sdg1, loop25, opts)
    rate = ConstantRate((0.3, -0.2, 0.1))
    cl._reset(rate, sdg1.motor.spin_rate_rad_s)
    l0 = cl.sim.angular_momentum_n_m_s()
    res = cl.run(rate, duration_s=0.1, settle_s=0.0)
    l1 = cl.sim.angular_momentum_n_m_s()
    assert np.linalg.norm(l1 - l0) / np.linalg.norm(l0) < 1e-8
    assert np.linalg.norm(res.stats.mean_indicated_rate_rad_s) > 0.1  # the torquer was working


def test_torquer_asymmetry_rectifies(sdg1):
    """Torque M (1 +- a/2) for M >< 0 under Omega_x = W sin(w t). The loop holds the mean actual
    torque at zero, so the mean command is -(a/2) <|M|> and the x output drifts by
    -(a/2)(2/pi) |G_xx(jw)| W (G: the closed loop). Differential: a = 50e-6 minus a = 0, over one
    period. Measured -2.7e-5 relative over one period and over two alike (not the window's): terms
    of relative order a are left out of the prediction, held to 2 a = 1e-4."""
    a, w_amp, freq = 50e-6, 0.5, 4.0
    drift = {}
    for asym in (0.0, a):
        cl = ClosedLoop(sdg1, loop_mod.loop_preset("25hz", sdg1, scale_factor_asymmetry=asym))
        drift[asym] = cl.run(AngularSine("x", w_amp, freq), duration_s=1 / freq).stats.mean_drift_rad_s
    g = loop_mod.closed_loop_response(sdg1, loop_mod.loop_preset("25hz", sdg1), freq)
    predicted = -(a / math.pi) * abs(g[0, 0]) * w_amp
    assert drift[a][0] - drift[0.0][0] == pytest.approx(predicted, rel=2 * a)


def test_unstable_and_underdamped_loops_are_refused(sdg1, loop25):
    kd = loop25.fd_num[0]
    pure_cross = LoopDesign("pure", (kd,), (1.0,), (0.0,), (1.0,))
    with pytest.raises(LoopError, match=r"unstable: closed-loop pole at s = .*Hz"):
        ClosedLoop(sdg1, pure_cross)
    with pytest.raises(LoopError, match="unstable"):
        ClosedLoop(sdg1, loop_mod.loop_preset("25hz", sdg1, delay_samples=5))
    with pytest.raises(LoopError, match="under-damped"):
        ClosedLoop(sdg1, loop_mod.loop_preset("25hz", sdg1, min_damping_ratio=0.6))
    with pytest.raises(LoopError, match="improper"):
        LoopDesign("d", (1.0, 0.0), (1.0,), (0.0,), (1.0,))
    with pytest.raises(LoopError, match="whole number of physics steps"):
        ClosedLoop(sdg1, loop_mod.loop_preset("25hz", sdg1, sample_rate_hz=3333.0))
    with pytest.raises(LoopError, match="unknown preset"):
        loop_mod.loop_preset("fast", sdg1)


def test_divergence_stops_with_time_and_state(sdg1, loop25):
    """A light free case is outside the loop's design model and goes unstable: the run stops."""
    cl = ClosedLoop(sdg1, loop25, ModelOptions(platform="free", gravity_m_s2=(0.0, 0.0, 0.0)))
    with pytest.raises(SimulationError, match=r"diverged at t = [0-9.]+ s: rotor tilt .* qpos"):
        cl.run(ConstantRate((0.3, -0.2, 0.1)), duration_s=0.3, settle_s=0.0)


def test_fixed_platform_refuses_motion(sdg1, loop25):
    cl = ClosedLoop(sdg1, loop25, ModelOptions(platform="fixed"))
    with pytest.raises(LoopError, match="driven"):
        cl.run(AngularSine("x", 0.1, 5.0), duration_s=0.01)
    assert cl.run(Motion(), duration_s=0.01, settle_s=0.0).stats.n > 0


def test_same_input_same_result_bit_for_bit(sdg1, loop25):
    runs = [ClosedLoop(sdg1, loop25).run(AngularSine("y", 0.05, 20.0), duration_s=0.02, settle_s=0.0) for _ in range(2)]
    assert runs[0].stats.indicated_rad.tobytes() == runs[1].stats.indicated_rad.tobytes()
    assert runs[0].stats.true_rad.tobytes() == runs[1].stats.true_rad.tobytes()


def _amp(t, y, w):
    return abs(measure.phasor(t, y, w))


@pytest.mark.parametrize("freq", [2.0, 50.0])
def test_spin_motor_follows_slow_and_decouples_from_fast_case_motion(sdg1, loop25, freq):
    """Speed loop of bandwidth w_b on the spin hinge (first order, the report's 4.1.1): under a case rate
    W sin(w t) about z the rotor's speed relative to the case deviates by |s/(s + w_b)| W:
    small well below w_b (0.2 W at 2 Hz: the rotor follows the case), ~W well above (it keeps its
    inertial speed). One period, at least 0.06 s. Measured: 1.0e-7 relative at 2 Hz (2.7e-8 at 1 Hz
    over its period), 7.4e-5 at 50 Hz (the same over 0.04 s: not the window's); held to 5e-4."""
    w_amp = 0.2
    cl = ClosedLoop(sdg1, loop25)
    res = cl.run(AngularSine("z", w_amp, freq), duration_s=max(0.06, 1.0 / freq), settle_s=0.1, record=True)
    a = res.arrays()
    w = 2 * math.pi * freq
    keep = a["time_s"] > res.settle_s
    dev = _amp(a["time_s"][keep], a["spin_rate_rad_s"][keep], w)
    wb = 2 * math.pi * sdg1.motor.speed_loop_bandwidth_hz
    expected = abs(1j * w / (1j * w + wb)) * w_amp
    assert dev == pytest.approx(expected, rel=5e-4)


def test_truth_specific_force_from_the_case_accelerometer(sdg1, loop25):
    """Linear vibration a sin(w t) along z plus gravity: the case accelerometer reads 9.81 m/s^2
    on z on average and a w^2 of oscillation (truth from the case, not the command)."""
    from tdfg.motion import LinearSine

    amp, freq = 1e-4, 20.0
    res = ClosedLoop(sdg1, loop25).run(LinearSine("z", amp, freq), duration_s=0.1, settle_s=0.05, record=True)
    a = res.arrays()
    keep = a["time_s"] > res.settle_s
    w = 2 * math.pi * freq
    assert res.stats.mean_specific_force_m_s2[2] == pytest.approx(9.81, rel=1e-3)
    assert _amp(a["time_s"][keep], a["specific_force_m_s2"][keep, 2], w) == pytest.approx(amp * w * w, rel=1e-2)
    # a balanced, rigid rotor has no error torque under spin-axis vibration (mass unbalance and
    # compliance are zero, no rate): the output stays at the truth, to the loop's resolution
    assert np.all(np.abs(res.stats.mean_drift_rad_s) < 1e-9), res.stats.mean_drift_rad_s
    assert np.all(np.abs(a["true_increment_rad"][keep]) < 1e-9)


def test_torquer_saturation_clips_the_applied_torque(sdg1):
    """With the torquer limited to H_c x 0.05 rad/s, a 0.3 rad/s case rate cannot be rebalanced: the
    applied torque stays at the limit and the rotor runs away at 0.25 rad/s, past the 0.05 rad
    divergence guard after 0.2 s; that is the saturation's doing, so the run ends flagged
    (saturated, beyond the linear range), not as a divergence. Saturated for all of the 0.3 s run
    but its first 0.4 ms (measured; 0.1 rad/s over 1.3 s: all but 4.6 ms), held to 10 ms."""
    hc = theory.scale_factor_n_m_s(sdg1)
    cl = ClosedLoop(sdg1, loop_mod.loop_preset("25hz", sdg1, saturation_n_m=0.05 * hc))
    res = cl.run(ConstantRate((0.3, 0.0, 0.0)), duration_s=0.3, settle_s=0.0)
    assert res.max_tilt_rad > 0.05 and res.saturated_s > 0.3 - 0.01, (res.max_tilt_rad, res.saturated_s)
    assert any("saturated" in f for f in res.faults()) and any("linear range" in f for f in res.faults())
    applied = cl.sim.data.ctrl[cl.sim.h.torquer_actuators]
    assert np.max(np.abs(applied)) <= 0.05 * hc * (1 + 1e-12)
    assert np.max(np.abs(applied)) == pytest.approx(0.05 * hc, rel=1e-9)  # pinned at the limit


def test_speed_loop_starts_in_its_steady_state(sdg1):
    """The shaft starts where a first-order speed loop has followed the motion forever: the inertial
    spin rate is N + Re(T_s U_z e^{iwt}), T_s = w_b/(s + w_b), from the first step. With a 1 Hz speed
    loop the start-up transient (0.038 rad/s here, time constant 0.16 s) would still be 0.011 rad/s
    at the end of the run; what the model leaves out (the spin load, second order in the tilt) is
    below 1e-5 rad/s."""
    from tdfg.closedloop import followed_spin_axis_rate_at_start
    from tdfg.motion import RateRamp

    g = sdg1.replace(motor={"speed_loop_bandwidth_hz": 1.0})
    wb, w, a = 2 * math.pi, 2 * math.pi * 5.0, 0.2
    ts = wb / (1j * w + wb)
    motion = AngularSine("z", a, 5.0)  # a sin(wt) = Re(-i a e^{iwt})
    assert followed_spin_axis_rate_at_start(motion, wb) == pytest.approx(np.real(ts * -1j * a))
    ramp = RateRamp((0.0, 0.0, 2.0), 0.5) + ConstantRate((0.0, 0.0, 0.3))  # W_z(0) = 0.3 - 1.0
    assert followed_spin_axis_rate_at_start(ramp, wb) == pytest.approx(-0.7 - 2.0 / wb)
    cl = ClosedLoop(g, loop_mod.loop_preset("25hz", g), ModelOptions(platform="driven"))
    res = cl.run(motion, 0.1)
    t_end = res.settle_s + 0.1
    spin_rel = float(cl.sim.data.qvel[cl.sim.h.spin_dof])  # the shaft's rate relative to the case
    expected = g.motor.spin_rate_rad_s + np.real(ts * -1j * a * np.exp(1j * w * t_end)) - a * math.sin(w * t_end)
    assert abs(spin_rel - expected) < 1e-3, (spin_rel, expected)


def test_driven_case_follows_the_commanded_motion(sdg1, loop25):
    """The platform driver feeds forward the gyro's coupling through the mass matrix: the case turns at
    the commanded rate. Without it a 0.1 rad/s rate about x ran 5.7e-5 rad/s slow (2 H_c/(wc I) of
    it) and a 10 Hz vibration put a 5e-5 rad/s line on the cross axis; now 1e-9 and 8e-7 rad/s
    (docs/mujoco.md). Bounds: a tenth of the old errors, far above what the time step leaves."""
    cl = ClosedLoop(sdg1, loop25, ModelOptions(platform="driven"))
    bv = int(cl.sim.model.jnt_dofadr[cl.sim.model.joint("platform_ball").id])
    motion = ConstantRate((0.1, 0.0, 0.0))
    cl.run(motion, 0.05)
    assert np.max(np.abs(cl.sim.data.qvel[bv : bv + 3] - [0.1, 0.0, 0.0])) < 5.7e-6
    vib = AngularSine("y", 0.3, 10.0) + AngularSine("z", 0.3, 10.0, 2.05)
    res = cl.run(vib, 0.2, record=True)
    a = res.arrays()
    keep = a["time_s"] > res.settle_s
    dt = float(np.median(np.diff(a["time_s"])))
    t = a["time_s"][keep] - dt / 2
    wx = a["true_increment_rad"][keep, 0] / dt
    assert abs(measure.phasor(t, wx, 2 * math.pi * 10.0)) < 5e-6


def _increment_transfer(gyro, loop, f_hz, timestep_s):
    """(a, b, f) of G = [[a, b], [-b, a]] from the multibody increments per loop sample: a sine of
    0.02 rad/s about x, whole periods (at least 0.05 s) after the default settle, both indicated
    axes solved against both true axes (phasors by least squares). The remainders are the time
    step's, not the window's: over 0.2 s (20 periods at 100 Hz, two at 5 Hz) they are the same to
    1.3e-7 in gain and 3e-6 deg."""
    t_sub = loop.sample_period_s
    n_per = round(1 / (f_hz * t_sub))
    f = 1 / (n_per * t_sub)
    periods = max(1, math.ceil(0.05 * f))
    cl = ClosedLoop(gyro, loop, ModelOptions(platform="driven", timestep_s=timestep_s), output_rate_hz=1 / t_sub)
    res = cl.run(AngularSine(0, 0.02, f), periods / f, record=True, progress=False)
    a = res.arrays()
    n = periods * n_per
    t = a["time_s"][-n:] - t_sub
    w = 2 * math.pi * f
    basis = np.column_stack([np.ones_like(t), np.cos(w * t), -np.sin(w * t)])

    def ph(x):
        c, *_ = np.linalg.lstsq(basis, x, rcond=None)
        return c[1] + 1j * c[2]

    pi, pt = ph(a["indicated_increment_rad"][-n:]), ph(a["true_increment_rad"][-n:])
    ab = np.linalg.solve(np.array([[pt[0], pt[1]], [pt[1], -pt[0]]]), pi)
    return ab[0], ab[1], f


@pytest.mark.parametrize(
    "loop_name, f_hz, timestep_s", [("25hz", 5.0, 2e-5), ("25hz", 100.0, 1e-5), ("50hz", 100.0, 1e-5)]
)
def test_system_path_follows_the_predicted_increment_transfer(sdg1, loop_name, f_hz, timestep_s):
    """The increments the strapdown computation consumes follow the transfer the spectral prediction
    uses (sepp.case_transfers: closed_loop_response / sinc^2(w T / 2)) within 1e-4 in gain and 0.02
    deg in phase on the direct axis, and the cross-axis term within 1e-4 of the direct gain
    (benchmarks/loop_transfer.py, 1 to 100 Hz; the remainder is the time step's, second order: at
    100 Hz on the 50 Hz loop 1.27e-4 and 0.0185 deg at 2e-5 s, 3.5e-5 and 0.0047 deg at 1e-5 s)."""
    from tdfg import sepp

    lp = loop_mod.loop_preset(loop_name, sdg1)
    a, b, f = _increment_transfer(sdg1, lp, f_hz, timestep_s)
    g = sum(sepp.case_transfers(sdg1, lp, np.array([2 * math.pi * f])).values())[0]  # all parts: G
    q = a / g[0, 0]
    assert abs(abs(q) - 1) <= 1e-4, abs(q) - 1
    assert abs(math.degrees(np.angle(q))) <= 0.02
    assert abs(b - g[0, 1]) <= 1e-4 * abs(g[0, 0])


@pytest.mark.parametrize("loop_name", ["25hz", "50hz"])
def test_steady_deflection_under_a_constant_rate(sdg1, loop_name):
    """Under a constant case rate W the rebalanced rotor sits at theta = (K + F(0))^-1 H_c J W
    (tdfg.loop.steady_deflection, docs/trade.md T-3): 6.4e-4 rad at 0.1 rad/s in the 25 Hz loop.
    The last 10 ms of a 50 ms run after the default settling, against the simulated case's rate:
    within 1e-6 of the deflection measured (25 and 50 Hz loops, x and y), held to 1e-5."""
    lp = loop_mod.loop_preset(loop_name, sdg1)
    cl = ClosedLoop(sdg1, lp, output_rate_hz=1000.0)
    for rate in ((0.1, 0.0, 0.0), (0.0, -0.05, 0.0)):
        a = cl.run(ConstantRate(rate), duration_s=0.05, record=True).arrays()
        tilt = a["tilt_rad"][-10:].mean(axis=0)
        predicted = loop_mod.steady_deflection(sdg1, lp) @ a["true_rate_rad_s"][-10:].mean(axis=0)[:2]
        assert np.max(np.abs(tilt - predicted)) < 1e-5 * np.max(np.abs(predicted)), (rate, tilt, predicted)

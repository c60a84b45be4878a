"""The closed-form error model against the multibody simulation, mechanism by mechanism.

Each check (tdfg.crosscheck) runs at half duration (four of them at a coarser step, its measured
effect added to the tolerance: COARSE_ALLOWANCE). Tolerance per check (Check.rel_tol, 1 % unless
a measured remainder is documented beside the check) of the analytic value plus three standard
errors of the simulated drift, the standard error from the spread of the residual of a
least-squares fit (constant, ramp, motion harmonics, spin sidebands) over five equal segments, of
the difference series itself for a pair or a baseline (rel_tol alone for a run that is one whole
period of a many-line random realisation, where the window mean is exact).
The measured scaling exponent over a decade must match to 0.05, and the checked mechanism must be
at least half of the analytic total on its axis, so that a wrong coefficient cannot hide.
"""

import dataclasses
import math

import numpy as np
import pytest

from tdfg import crosscheck as terms_mod
from tdfg import crossrun, environment, errormodel
from tdfg import loop as loop_mod
from tdfg.motion import AngularSine, ConstantRate, LinearSine


def _check_id(c) -> str:
    return f"{c.mechanism}-{c.excitation[:18]}"


# Checks run here at a coarser physics step than ModelOptions' 2e-5 s (5 steps per loop period, 83
# per fastest period of the unsprung gyro; the compliance checks' sprung rotor refuses it), and the
# allowance added to the check's rel_tol for it: twice the largest change of the simulated drift
# from 2e-5 to 4e-5 s at half duration, relative to the analytic total, measured at both levels
# (cross coupling at 10 Hz +1.5e-5, mass unbalance +3.9e-7, detuning +4.9e-5, torquer asymmetry
# +1.0e-6, the random cross coupling +2.08e-4 at both levels, its 3e-4 + 4.2e-4 still failing a
# closed form 1.5 % off). The others move by more (anisoinertia -0.2 %; benchmarks/README.md, "The
# coarsest converged time step") and keep 2e-5 s.
COARSE_STEP_S = 4e-5
COARSE_ALLOWANCE = {
    "cross_coupling-W_y, +-W_z: W rad/": 3e-5,
    "mass_unbalance-specific force 9.8": 1e-6,
    "detuning-W_x = 0.1 rad/s, s": 1e-4,
    "torquer_asymmetry-W_x = 0.5 rad/s si": 2e-6,
    "cross_coupling-random 2-40 Hz ban": 4.2e-4,
}


# The rows whose tolerance lets a closed form 1.5 % off pass: none (the pairs' and baselines' standard
# errors are the difference series' own, so that 3 SE is at most 0.2 % of the total at half duration;
# compliance along y, +0.44 % with the quasi-static K f, is -0.04 % with the sprung rotor's K_d(w)).
LOOSE: set[str] = set()


@pytest.fixture(scope="module")
def shared_runs():
    """The module's sessions of runs, by physics step (None: ModelOptions' default): checks of one
    excitation (the anisoinertia and the cross coupling under one constant rate) read the same four
    simulations, run once."""
    return {None: terms_mod.Runs(), COARSE_STEP_S: terms_mod.Runs(COARSE_STEP_S)}


def test_coarse_step_allowances_name_checks():
    assert set(COARSE_ALLOWANCE) | LOOSE <= {_check_id(c) for c in terms_mod.CHECKS}


@pytest.mark.parametrize("check", terms_mod.CHECKS, ids=_check_id)
def test_mechanism_cross_check(check, sdg1, shared_runs):
    allowance = COARSE_ALLOWANCE.get(_check_id(check))
    if allowance is not None:  # the coarser step, its measured effect in the tolerance
        check = dataclasses.replace(check, rel_tol=check.rel_tol + allowance)
    r = terms_mod.run_check(check, sdg1, quick=True, runs=shared_runs[None if allowance is None else COARSE_STEP_S])
    for sim, th, term in zip(r.simulated_rad_s, r.analytic_rad_s, r.mechanism_rad_s):
        assert sim * th > 0, "sign"  # the sign first
        assert abs(term) >= 0.5 * abs(th), ("share", check.mechanism, term, th)
    assert r.within_tolerance(), (check.mechanism, r.simulated_rad_s, r.analytic_rad_s, r.std_error_rad_s)
    assert r.exponent_simulated == pytest.approx(check.exponent, abs=0.05)
    if _check_id(check) not in LOOSE:  # the tolerance is tight: a closed form 1.5 % off either way fails
        for factor in (1.015, 1 / 1.015):
            broken = dataclasses.replace(r, analytic_rad_s=[a * factor for a in r.analytic_rad_s])
            assert not broken.within_tolerance(), ("a 1.5 % error passes", factor, r.std_error_rad_s)


def test_spectral_form_equals_deterministic_for_a_line_spectrum(sdg1):
    """A one-sided density S = (1/2) U U^H concentrated at w0 gives the deterministic mean
    (1/2) Re(a conj b): the random-motion integrals reduce to the sinusoid formulas."""
    loop = loop_mod.loop_preset("25hz", sdg1)
    motion = AngularSine("y", 0.1, 12.0) + AngularSine("z", 0.1, 12.0, 0.3) + LinearSine("y", 1e-3, 12.0)
    g = sdg1.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    det = errormodel.error_terms(g, loop, motion, gravity_m_s2=(0, 0, 0))
    comp = [c for c in errormodel.components(motion, (0, 0, 0)) if c.frequency_rad_s > 0][0]
    w0, width = comp.frequency_rad_s, 1e-3
    grid = np.linspace(w0 - width, w0 + width, 201)

    def density(w):  # a narrow triangle of unit area times (1/2) U U^H
        return max(0.0, 1 - abs(w - w0) / width) / width * 0.5 * np.outer(comp.phasor, np.conj(comp.phasor))

    spectrum = environment.Spectrum.tabulate(density, grid)
    spec = errormodel.error_terms(g, loop, None, spectrum=spectrum, gravity_m_s2=(0, 0, 0))
    for name in ("anisoinertia", "cross_coupling", "misalignment", "compliance"):
        np.testing.assert_allclose(spec[name].drift_rad_s, det[name].drift_rad_s, rtol=1e-4, atol=1e-15)


def test_report_approximations_are_the_low_frequency_limits(sdg1):
    """Table 4.4-1's forms agree with the full expressions where the report says they hold."""
    loop = loop_mod.loop_preset("25hz", sdg1)
    t = errormodel.error_terms(sdg1, loop, ConstantRate((0.0, 0.1, 0.1)))
    # anisoinertia: the report's C_r/2 vs H_c/N - I = C_r - A_r + sum (C_g - B_g)/2 of rotor + gimbals:
    # C_r = 2 A_r up to rounding, and the gimbals add 0.49 %
    np.testing.assert_allclose(
        t["anisoinertia"].approximation_rad_s, t["anisoinertia"].drift_rad_s, rtol=6e-3, atol=1e-12
    )
    assert not np.allclose(t["anisoinertia"].approximation_rad_s, t["anisoinertia"].drift_rad_s, rtol=3e-3)
    # cross coupling with theta = -(H/kd) W vs the sampled loop at DC (H vs H_c, 5e-4)
    np.testing.assert_allclose(
        t["cross_coupling"].approximation_rad_s, t["cross_coupling"].drift_rad_s, rtol=2e-3, atol=1e-12
    )


def test_components_of_a_sine_and_the_spin_average():
    comps = errormodel.components(AngularSine("x", 2.0, 5.0, 0.5), (0, 0, 0))
    c = [c for c in comps if c.frequency_rad_s > 0][0]
    t = 0.013
    assert np.real(c.phasor[0] * np.exp(1j * c.frequency_rad_s * t)) == pytest.approx(
        2.0 * math.sin(2 * math.pi * 5 * t + 0.5)
    )
    k = np.array([[1.0, 0.2, 0.1], [0.2, 3.0, 0.0], [0.1, 0.0, 5.0]])
    ks = errormodel.spin_averaged(k)
    np.testing.assert_allclose(ks, np.diag([2.0, 2.0, 5.0]), atol=1e-12)


def _bilinear_ramp_drift(g, loop_name: str, accel_rad_s2: float, wx: float = 0.1, dur: float = 0.2) -> float:
    """x drift (rad/s) of a direct integration of the bilinear rotor model under W = (wx, 0, a (t - c)):
    the rotor equations of docs/error_model.md ("Conventions") with the cross-coupling, spring-change,
    anisoinertia and misalignment torques taken instantaneously, the first-order speed loop and the
    preset loop's continuous networks, c the window's centre; the drift is the constant of a
    constant-and-ramp fit over the window, as in tdfg.crosscheck."""
    from scipy.integrate import solve_ivp

    from tdfg import theory
    from tdfg.closedloop import ClosedLoop

    n = g.motor.spin_rate_rad_s
    i, h, hc = (
        theory.transverse_inertia_kg_m2(g),
        theory.angular_momentum_n_m_s(g, n),
        theory.scale_factor_n_m_s(g, n),
    )
    k, j, cp = theory.spring_rate_n_m_per_rad(g, n), theory.tuning_inertia_kg_m2(g), hc / n
    wb = 2 * math.pi * g.motor.speed_loop_bandwidth_hz
    wl, wf = 2 * math.pi * loop_mod.PRESET_BANDWIDTH_HZ[loop_name], 2 * math.pi * 1000.0
    kd, c = hc * wl, 3 * i * wl  # tdfg.loop.loop_preset
    settle = ClosedLoop(g, loop_mod.loop_preset(loop_name, g)).default_settle_s
    centre = settle + dur / 2

    def rhs(t, y):
        tx, ty, vx, vy, px, py, d_om = y
        wz = accel_rad_s2 * (t - centre)
        om_dot = wb * (wz - d_om)
        ppx, ppy = wf * (tx - px), wf * (ty - py)
        mx, my = c * ppx + kd * py, c * ppy - kd * px
        b1 = 0.5 * (h / n) * om_dot - i * accel_rad_s2
        b2 = (h / n) * d_om - 2 * i * wz
        ex = h * wz * tx - 2 * j * n * d_om * tx + b1 * ty + b2 * vy
        ey = h * wz * ty - 2 * j * n * d_om * ty - (cp * wx * d_om - i * wx * wz) - (b1 * tx + b2 * vx)
        return [vx, vy, (-mx - ex - h * vy - k * tx) / i, (hc * wx - my - ey + h * vx - k * ty) / i, ppx, ppy, om_dot]

    ts = np.linspace(settle, settle + dur, 2001)
    y0 = [0.0] * 6 + [-accel_rad_s2 * centre - accel_rad_s2 / wb]
    # the step from rtol alone: a max_step of 2e-4 s cost 3x the evaluations and moved the drift by 8e-11
    sol = solve_ivp(rhs, (0, ts[-1]), y0, method="DOP853", rtol=1e-10, atol=1e-14, t_eval=ts)
    tx, ty, _, _, px, py, _ = sol.y
    out_x = (c * wf * (ty - py) - kd * px) / hc - wx
    basis = np.stack([np.ones_like(ts), ts - ts.mean()], axis=1)
    return float(np.linalg.lstsq(basis, out_x, rcond=None)[0][0])


@pytest.mark.parametrize("c_over_a", [0.8, 2.0])
def test_ramp_closed_form_solves_the_bilinear_model(sdg1, c_over_a):
    """Under a spin-axis rate ramp the closed form (misalignment C_r/2 - A_r at theta' = 0, the speed
    loop's ramp lag, the loop's lag of the ramping anisoinertia torque) is the exact window-centre
    drift of the bilinear model it is built from: a direct integration agrees within 1e-4 of the term
    (measured 1e-5). The multibody ramp row agrees within 0.1 % once its drift is read at the ramp's
    zero crossing (docs/error_model.md, "Remainders")."""
    g = terms_mod.rod_gyro(sdg1, c_over_a)
    from tdfg.closedloop import ClosedLoop
    from tdfg.motion import RateRamp

    loop = loop_mod.loop_preset("25hz", g)
    centre = ClosedLoop(g, loop).default_settle_s + 0.1
    pair = []
    for a in (2.0, -2.0):
        motion = ConstantRate((0.1, 0.0, 0.0)) + RateRamp((0.0, 0.0, a), centre)
        terms = errormodel.error_terms(g, loop, motion)
        pair.append(
            (_bilinear_ramp_drift(g, "25hz", a), sum(t.drift_rad_s[0] for n, t in terms.items() if n != "loop_lag"))
        )
    direct = (pair[0][0] - pair[1][0]) / 2
    closed = (pair[0][1] - pair[1][1]) / 2
    assert direct == pytest.approx(closed, rel=1e-4)


def test_ramp_drift_is_read_at_the_ramp_zero_crossing():
    """The closed form gives a ramp's drift at its zero crossing; the recorded window starts up to one
    output interval off it. An error growing with the ramp (and with its square) is read at the
    crossing, not at the window's mean time (which put +3.6 % on the misalignment ramp row)."""
    from tdfg.motion import RateRamp

    motion = ConstantRate((0.1, 0.0, 0.0)) + RateRamp((0.0, 0.0, 2.0), 0.2)
    assert motion.ramp_centre_s() == 0.2
    assert ConstantRate((0.1, 0.0, 0.0)).ramp_centre_s() is None
    t = np.arange(0.1004, 0.3, 1e-3)  # a window 0.4 ms off the centre
    err = 1e-6 + 1.6e-4 * (t - 0.2) + 3e-5 * (t - 0.2) ** 2
    drift, _ = crossrun._drift_and_error(t, err, [], motion.ramp_centre_s())
    assert drift == pytest.approx(1e-6, rel=1e-9)


def test_mean_abs_of_lines_is_exact_over_a_period():
    """<|d + A cos(w t)|> = (2/pi) (sqrt(A^2 - d^2) + d arcsin(d/A)) for |d| < A (the one-period FFT
    path, a zero line left out), and lines on a common fundamental against a fine direct sum."""
    from tdfg.means import mean_abs_lines

    d, amp, w = 0.3, 1.2, 2 * math.pi * 0.8
    closed = 2 / math.pi * (math.sqrt(amp * amp - d * d) + d * math.asin(d / amp))
    assert mean_abs_lines(d, [(w, amp), (3 * w, 0.0)]) == pytest.approx(closed, rel=1e-9)
    rng = np.random.default_rng(2)
    lines = [(k * w, complex(rng.normal(), rng.normal())) for k in (3, 7, 8, 40)]
    t = np.arange(2**20) * (2 * math.pi / w) / 2**20
    direct = np.mean(np.abs(0.1 + sum(np.real(p * np.exp(1j * f * t)) for f, p in lines)))
    assert mean_abs_lines(0.1, lines) == pytest.approx(direct, rel=1e-8)


def test_mean_abs_of_a_mixture_of_lines_and_a_gaussian():
    """E|dc + sum A_i cos(phi_i) + g| from the characteristic function: the folded Gaussian alone,
    (2/pi) A for one line, the closed form of a line with an offset, and a line with a Gaussian
    against the phase average of the folded Gaussian's mean, (1/2 pi) integral f(A cos phi) dphi."""
    from tdfg.means import mean_abs_mixture

    assert mean_abs_mixture(0.0, [], 0.7) == pytest.approx(0.7 * math.sqrt(2 / math.pi), rel=1e-12)
    assert mean_abs_mixture(0.0, [1.3], 0.0) == pytest.approx(2 / math.pi * 1.3, rel=1e-12)
    d, amp = 0.3, 1.2
    closed = 2 / math.pi * (math.sqrt(amp * amp - d * d) + d * math.asin(d / amp))
    # sigma = 0: |phi| falls only as u^-1/2, and the oscillating tail beyond u_max is dropped (2.4e-8)
    assert mean_abs_mixture(d, [amp], 0.0) == pytest.approx(closed, rel=1e-7)
    sigma = 0.5
    phi = np.linspace(0.0, 2 * math.pi, 20001)[:-1]
    lvl = d + amp * np.cos(phi)
    from scipy.special import erf

    folded = sigma * math.sqrt(2 / math.pi) * np.exp(-(lvl**2) / (2 * sigma**2)) + lvl * erf(
        lvl / (sigma * math.sqrt(2))
    )
    # with a Gaussian part the integrand is smooth and Simpson's rule exact to rounding (5e-16)
    assert mean_abs_mixture(d, [amp], sigma) == pytest.approx(float(np.mean(folded)), rel=1e-12)


def _line_band_env(line: bool, band: bool):
    from tdfg import environment as env_mod

    data: dict = {"name": "t"}
    rates = {"rate_rms_rad_s": [0.01, 0.0, 0.0], "force_rms_m_s2": [0.0, 0.0, 0.0]}
    if line:  # on a bin of a 1.2 s (and 0.3 s) period: one realisation line carries it whole
        data["peak"] = [{"frequency_hz": 16 / 1.2, "width_hz": 0.01, **rates}]
    if band:
        data["broadband"] = [{"band_hz": [5.0, 60.0], **rates}]
    return env_mod.from_dict(data)


def _asymmetry(gyro, lp, env, lines=True, motion=None):
    if motion is not None:
        return errormodel.error_terms(gyro, lp, motion, gravity_m_s2=(0, 0, 0), only=("torquer_asymmetry",))[
            "torquer_asymmetry"
        ].drift_rad_s
    spectrum = env.spectrum() if lines else env.spectrum().without_lines()
    return errormodel.error_terms(
        gyro,
        lp,
        spectrum=spectrum,
        gravity_m_s2=(0, 0, 0),
        only=("torquer_asymmetry",),
    )["torquer_asymmetry"].drift_rad_s


def test_asymmetry_of_peaks_as_lines(sdg1):
    """The spectral asymmetry row with an environment's peaks as lines against realisations, whose
    own one-period <|M|> is exact (benchmarks/asymmetry_lines.py: equal to the multibody's to 1e-5):
    a line within 1e-4 (the Gaussian form is 11.4 % low), a line with a band within 3 standard
    errors of the mean over 20 seeds plus 0.5 % (measured 0.1 % over 60; the Gaussian form 4.5 % low)."""
    lp = loop_mod.loop_preset("25hz", sdg1, scale_factor_asymmetry=2e-4)
    env = _line_band_env(True, False)
    real = env.realise(1.2, 5000.0, 0, max_frequency_hz=358.0)
    own = _asymmetry(sdg1, lp, env, motion=real.motion())
    assert np.allclose(_asymmetry(sdg1, lp, env), own, rtol=1e-4)
    assert np.all(np.abs(_asymmetry(sdg1, lp, env, lines=False) / own - 1) > 0.1)
    env = _line_band_env(True, True)
    vals = np.array(
        [
            _asymmetry(sdg1, lp, env, motion=env.realise(1.2, 5000.0, s, max_frequency_hz=358.0).motion())
            for s in range(1, 21)
        ]
    )
    mean, se = vals.mean(axis=0), vals.std(axis=0) / math.sqrt(len(vals))
    pred = _asymmetry(sdg1, lp, env)
    assert np.all(np.abs(pred - mean) <= 3 * se + 5e-3 * np.abs(mean)), (pred, mean, se)
    assert abs(_asymmetry(sdg1, lp, env, lines=False)[0] / mean[0] - 1) > 0.03


def test_asymmetry_of_a_line_multibody(sdg1):
    """A line (0.3 s period, one realisation line) through the multibody gyro: the half difference of
    the runs with asymmetry +a and -a within 0.5 % of the spectral prediction with the peak as a
    line (benchmarks/asymmetry_lines.py: 0.3 % on x at 1.2 s); the Gaussian form is 11 % low. At
    COARSE_STEP_S (measured on x: -3.3e-5 at 4e-5 s, -2.1e-6 at 2e-5 s, the step's effect 3.1e-5)."""
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    env = _line_band_env(True, False)
    period = 0.3
    real = env.realise(period, 5000.0, 0, max_frequency_hz=358.0)
    drifts = []
    for a in (2e-4, -2e-4):
        lp = loop_mod.loop_preset("25hz", sdg1, scale_factor_asymmetry=a)
        opts = ModelOptions(platform="driven", gravity_m_s2=(0.0, 0.0, 0.0), timestep_s=COARSE_STEP_S)
        cl = ClosedLoop(sdg1, lp, opts, output_rate_hz=5000.0)
        arr = cl.run(real.motion(), period, record=True, progress=False).arrays()
        n = int(round(period * 5000.0))
        drifts.append((arr["indicated_increment_rad"][-n:] - arr["true_increment_rad"][-n:, :2]).sum(axis=0) / period)
    sim = (drifts[0] - drifts[1]) / 2
    pred = _asymmetry(sdg1, loop_mod.loop_preset("25hz", sdg1, scale_factor_asymmetry=2e-4), env)
    assert abs(pred[0] / sim[0] - 1) <= 5e-3, (pred, sim)


def test_asymmetry_holds_the_mass_unbalance_torque_multibody(sdg1):
    """The torquer asymmetry acts on every torque the loop holds, the pendulous torque m dz f too
    (docs/error_model.md, "Torquer asymmetry on held torques"). A linear sine along case x, 20 m/s^2
    at 10 Hz, no gravity, dz = 6 um: the motion needs no torque (the motion-only term is zero) but
    the y torquer holds m dz f_x through F (A + F)^-1. The half difference of runs with a = +-2e-4
    over one period: x -1.985e-8 rad/s, 2.4e-5 from the closed form, y 7.5e-5 of x's size
    (benchmarks/asymmetry_static.py: 4e-6 at 5 Hz); allowed 2e-4 of x's, the first-order form's
    a-cubed residual and the window's transient far below it (m dz 1 % off fails)."""
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    g = sdg1.replace(rotor={"com_offset_m": 6e-6})
    hz = 10.0
    motion = LinearSine("x", 20.0 / (2 * math.pi * hz) ** 2, hz)
    period, n = 1 / hz, int(round(5000.0 / hz))
    drifts = []
    for a in (2e-4, -2e-4):
        lp = loop_mod.loop_preset("25hz", g, scale_factor_asymmetry=a)
        cl = ClosedLoop(g, lp, ModelOptions(platform="driven", gravity_m_s2=(0.0, 0.0, 0.0)), output_rate_hz=5000.0)
        arr = cl.run(motion, period, record=True, progress=False).arrays()
        drifts.append((arr["indicated_increment_rad"][-n:] - arr["true_increment_rad"][-n:, :2]).sum(axis=0) / period)
    sim = (drifts[0] - drifts[1]) / 2
    lp = loop_mod.loop_preset("25hz", g, scale_factor_asymmetry=2e-4)
    term = errormodel.error_terms(g, lp, motion, gravity_m_s2=(0.0, 0.0, 0.0), only=("torquer_asymmetry",))
    pred = term["torquer_asymmetry"].drift_rad_s
    assert np.all(np.abs(sim - pred) <= 2e-4 * abs(pred[0])), (sim, pred)
    assert abs(sim[0]) > 1e-8 and np.all(term["torquer_asymmetry"].approximation_rad_s == 0.0)


def test_mass_unbalance_in_vibration_at_two_offsets(sdg1):
    """A rotor centre-of-mass offset dz in ch46c (0.3 s, seed 0; spin vertical): the change of the
    multibody drift from dz = 0 is the mass-unbalance row, which now takes the mean specific force
    in the case's axes (gravity tilted by the case's mean attitude, -<phi x a>) and the rotor's
    tilt, -m dz <f_z theta>: within 3 % of the row's larger entry at 3 and 6 um on both axes, so
    linear in dz (benchmarks/unbalance_vibration.py, 0.6 s: 1.2 % and 0.0 % of each entry); the former
    row, m dz <f> of the motion's own mean, was zero here. At COARSE_STEP_S: measured 0.43 % and
    0.25 % (x, y) at both offsets, and at 2e-5 s the same to 1.7e-5 of the row."""
    from tdfg import environment as env_mod
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    env = env_mod.load_environment("ch46c")
    period, grav = 0.3, (0.0, 0.0, -9.81)
    real = env.realise(period, 5000.0, 0, max_frequency_hz=358.0)
    n = int(round(period * 5000.0))

    def sim(g):
        opts = ModelOptions(platform="driven", gravity_m_s2=grav, timestep_s=COARSE_STEP_S)
        cl = ClosedLoop(g, loop_mod.loop_preset("25hz", g), opts, 5000.0)
        arr = cl.run(real.motion(), period, record=True, progress=False).arrays()
        return (arr["indicated_increment_rad"][-n:] - arr["true_increment_rad"][-n:, :2]).sum(axis=0) / period

    base = sim(sdg1)
    for dz in (3e-6, 6e-6):
        g = sdg1.replace(rotor={"com_offset_m": dz})
        row = errormodel.error_terms(g, loop_mod.loop_preset("25hz", g), real.motion(), gravity_m_s2=grav)[
            "mass_unbalance"
        ]
        change = sim(g) - base
        assert np.all(np.abs(change - row.drift_rad_s) <= 0.03 * np.max(np.abs(row.drift_rad_s))), (dz, change, row)
        assert np.all(np.abs(row.approximation_rad_s) < 1e-3 * np.abs(row.drift_rad_s))


def test_difference_of_readings_needs_one_time_base_and_is_stored_exactly(tmp_path):
    """A paired difference subtracts sample by sample: runs on other time bases are refused, and
    a run's Reading goes through the result store bit for bit (a resumed session reads it back)."""
    from tdfg import store

    t = np.arange(100) * 1e-3
    a = crossrun.Reading(t, np.sin(t), (10.0, 20.0), None)
    with pytest.raises(crossrun.CrossCheckError, match="time bases"):
        crossrun.difference(a, crossrun.Reading(t[:-1], np.sin(t[:-1]), (10.0,), None))
    with pytest.raises(crossrun.CrossCheckError, match="ramp centres"):
        crossrun.difference(a, dataclasses.replace(a, t_ref_s=0.05))
    d = crossrun.difference(a, dataclasses.replace(a, error_rad_s=np.cos(t), freqs_rad_s=(30.0,)), 0.5)
    assert d.freqs_rad_s == (10.0, 20.0, 30.0)
    np.testing.assert_array_equal(d.error_rad_s, 0.5 * (np.sin(t) - np.cos(t)))
    path = tmp_path / "r.npz"
    path.write_bytes(store.dumps(a))
    back = store.load(path)
    assert isinstance(back, crossrun.Reading) and back.freqs_rad_s == a.freqs_rad_s
    np.testing.assert_array_equal(back.time_s, a.time_s)
    np.testing.assert_array_equal(back.error_rad_s, a.error_rad_s)

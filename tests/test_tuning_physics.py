"""The tuning condition emerges from rotor + gimbal + flexure dynamics (docs/relations.md B).

Each test compares the multibody simulation with a closed form of tdfg.theory. Tolerances are the
acceptance figures of the design (0.05 % tuned speed, 1 % spring rate, 0.5 % nutation) and each
test also checks that its own measurement resolves far finer than that, so it can fail.
"""

import math

import mujoco
import numpy as np
import pytest
from conftest import spaced

from tdfg import measure, theory
from tdfg.model import ModelOptions
from tdfg.sim import Simulation
from tdfg.tuning import tune_sweep

TILT = 1e-4  # rad


def _tuned_speed_std_error(res) -> float:
    """Relative standard error of the simulated tuned speed, from the scatter of the sweep about
    its fitted line p N = c0 + c1 N^2 (the covariance of c0, c1 propagated to N_t = sqrt(-c0/c1))."""
    x = np.asarray(res.spin_rates_rad_s) ** 2
    y = np.asarray(res.precession_simulated_rad_s) * np.asarray(res.spin_rates_rad_s)
    (c1, c0), cov = np.polyfit(x, y, 1, cov="unscaled")
    resid = y - (c1 * x + c0)
    cov = cov * float(resid @ resid) / (len(x) - 2)
    n2 = -c0 / c1  # N_t^2; dN/N = d(N^2)/(2 N^2), grad of -c0/c1 wrt (c1, c0) = (c0/c1^2, -1/c1)
    grad = np.array([c0 / c1**2, -1.0 / c1])
    return float(math.sqrt(grad @ cov @ grad) / (2 * n2))


@pytest.fixture(scope="module")
def sweeps(sdg1):
    """Sweeps shared by the tuned-speed and spring-rate tests: n = 2, 3, 4, and A_g != B_g; 0.05 s
    per speed (the refined tuned speeds then differ from 0.1 s by 1e-8 at most, the sweep's standard
    error is 1.0e-6 ... 1.7e-6 against 0.8e-6 ... 1.6e-6, the off-tune spring rates 1e-4 off)."""
    unequal = sdg1.replace(gimbal={"inner_axis_inertia_kg_m2": 3.0e-7, "outer_axis_inertia_kg_m2": 2.6e-7})
    cases = {f"n{n}": sdg1.with_gimbal_count(n) for n in (2, 3, 4)}
    cases["n2_unequal"] = unequal.with_gimbal_count(2)
    cases["n3_unequal"] = unequal
    return {k: (g, tune_sweep(g, duration_s=0.05, tilt_rad=TILT, progress=False)) for k, g in cases.items()}


@pytest.mark.parametrize("case", ["n2", "n3", "n4", "n2_unequal", "n3_unequal"])
def test_simulated_tuned_speed_matches_analytic(sweeps, case):
    g, res = sweeps[case]
    assert res.tuned_speed_analytic_rad_s == pytest.approx(theory.tuned_speed_averaged_rad_s(g), rel=1e-9)
    se = _tuned_speed_std_error(res)
    assert se < 5e-6  # the +-10 % sweep brackets the root this finely; the refining pair then gives it
    # The refined tuned speed within 1e-6: three times its time-step error at 2e-5 s (-3.6e-7; -1.1e-7
    # at 1e-5 s, benchmarks/README.md), while the pair's own measurement error is about 1e-8 (1e-5 of
    # the 6e-4 rad/s precession 0.1 % off tune, times H/(2 J N^2)); halving the time per speed to the
    # 0.05 s here moves the refined figure by 1e-8 at most (measured: -4.54e-7, -3.64e-7, -3.37e-7 for
    # 2, 3, 4 gimbals against -4.44e-7, -3.57e-7, -3.30e-7 at 0.1 s).
    assert abs(res.tuned_speed_error) < 1e-6, (se, res.to_dict())


@pytest.mark.parametrize("case", ["n2", "n3", "n4", "n3_unequal"])
def test_spring_rate_off_tune(sweeps, case):
    """K(N) = -p H at +-10 % off tune within 1 % of k - J N^2 (the report's 2.2-6)."""
    g, res = sweeps[case]
    for n, p in zip(res.spin_rates_rad_s, res.precession_simulated_rad_s):
        if abs(n / res.tuned_speed_analytic_rad_s - 1) < 0.09:
            continue
        k_sim = -p * theory.angular_momentum_n_m_s(g, n)
        k_th = theory.spring_rate_n_m_per_rad(g, n)
        assert k_sim == pytest.approx(k_th, rel=1e-2)


def test_single_gimbal_follows_the_exact_second_order_condition(split_rotor):
    g = split_rotor.with_gimbal_count(1)
    exact = theory.tuned_speed_exact_rad_s(g)
    averaged = theory.tuned_speed_averaged_rad_s(g)
    assert theory.tuned_speed_single_gimbal_rad_s(g) == pytest.approx(exact, rel=1e-9)  # ab + h(a+b) = 0
    assert abs(averaged / exact - 1) > 1e-3  # the first-order formula is visibly off here
    res = tune_sweep(g, fractions=(0.95, 1.0, 1.05), duration_s=0.1, tilt_rad=TILT, progress=False)
    assert abs(res.tuned_speed_error) < 5e-4, res.to_dict()
    assert abs(res.tuned_speed_simulated_rad_s / averaged - 1) > 2 * abs(res.tuned_speed_error)


@pytest.mark.parametrize("n", [2, 3])
def test_nutation_frequency_is_h_over_i(sdg1, n):
    g = sdg1.with_gimbal_count(n)
    sim = Simulation(g)
    sim.reset(628.0, 0.0, 0.01)  # an impulse in tilt rate excites nutation
    t, th = sim.record_tilt(0.03, sample_every=1)
    w, se = measure.nutation_rate(t, th)
    expected = theory.angular_momentum_n_m_s(g) / theory.transverse_inertia_kg_m2(g)
    assert se < 1e-3 * 0.005 * expected
    assert w == pytest.approx(expected, rel=5e-3)
    assert w == pytest.approx(theory.nutation_rate_rad_s(g), rel=1e-5)  # and the exact root, tightly


def _wobble(g):
    """(simulated, predicted) complex amplitudes of the slow and the 2N case-frame components."""
    n = theory.tuned_speed_exact_rad_s(g)
    sim = Simulation(g)
    sim.reset(n, TILT)
    t, th = sim.record_tilt(0.1, sample_every=10)
    comps = theory.linear_response(theory.shaft_frame_model(g, n), TILT, 0.0)
    freqs = np.array([c.frequency_rad_s for c in comps])
    pred = np.array([c.amplitude_rad for c in comps])
    fit = measure.fit_components(t, th, freqs)
    resid = th - np.exp(1j * np.outer(t, freqs)) @ fit
    sigma = float(np.sqrt(np.mean(np.abs(resid) ** 2) / len(t)))  # amplitude std error of the fit
    i2, i0 = int(np.argmin(abs(freqs - 2 * n))), int(np.argmin(abs(freqs)))
    return abs(fit[i0]), abs(fit[i2]), abs(pred[i2]), sigma


def test_twice_spin_wobble(split_rotor):
    """Present for one gimbal at the predicted amplitude; >= 40 dB lower for 2 gimbals 90 deg apart
    and 3 gimbals 60 or 120 deg apart; present again (doubled) for 2 gimbals 180 deg apart."""
    s1, w1, p1, sig1 = _wobble(spaced(split_rotor, (0,)))
    tol = 10 * TILT + 5 * sig1 / p1  # O(theta) nonlinear terms + fit noise, relative
    assert w1 == pytest.approx(p1, rel=tol)
    assert p1 / s1 > 1e-3  # a real, measurable wobble (0.34 %)
    ratio1 = w1 / s1
    for degrees in [(0, 90), (0, 60, 120), (0, 120, 240)]:
        s, w, p, _ = _wobble(spaced(split_rotor, degrees))
        assert p < 1e-12 * s  # linear theory: cancelled
        assert 20 * math.log10((w / s) / ratio1) < -40.0, degrees
    s, w, p, sig = _wobble(spaced(split_rotor, (0, 180)))
    assert w == pytest.approx(p, rel=10 * TILT + 5 * sig / p)
    assert w / s == pytest.approx(2 * ratio1, rel=0.05)


@pytest.mark.parametrize("n", [1, 3])
def test_free_system_conserves_energy_and_momentum(sdg1, n):
    """Undamped, motor off, platform free, no gravity: 0.25 s of RK4 keeps energy and angular
    momentum to 1e-8; semi-implicit Euler, a one-step method, does at least 100x worse. Measured at
    2e-5 s (n = 1, 3): RK4 1e-14 ... 2.2e-13 in energy, 2.2e-10 in momentum, over 0.25 s and 1 s
    alike; Euler 2.5e-6 and 1.9e-6, growing with time (9.4e-6 and 7.4e-6 over 1 s)."""
    errors = {}
    for integrator in ("RK4", "Euler"):
        opts = ModelOptions(platform="free", gravity_m_s2=(0.0, 0.0, 0.0), integrator=integrator)
        sim = Simulation(sdg1.with_gimbal_count(n), opts)
        sim.reset(628.0, 1e-3 + 5e-4j, 0.05, motor=False)
        e0, l0 = sim.energy_j(), sim.angular_momentum_n_m_s()
        mujoco.mj_step(sim.model, sim.data, nstep=int(round(0.25 / opts.timestep_s)))
        de = abs(sim.energy_j() / e0 - 1)
        dl = np.linalg.norm(sim.angular_momentum_n_m_s() - l0) / np.linalg.norm(l0)
        errors[integrator] = (de, dl)
    assert errors["RK4"][0] < 1e-8 and errors["RK4"][1] < 1e-8, errors
    assert errors["Euler"][0] > 100 * errors["RK4"][0], errors

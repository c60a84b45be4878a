"""A multibody segment of the report's system in ch46c, mechanised, against the linear navigation model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tdfg import navigation, navsegment

G = 9.81


@pytest.fixture(scope="module")
def run():
    from tdfg import environment
    from tdfg import system as system_mod

    env = environment.load_environment("ch46c")
    sysd = system_mod.load_system("sdg1", loop_override="25hz")
    real = system_mod.realise(env.accepting_band_loss(), 0.15, 0, sysd)  # 0.15 s: about 3 s of CPU
    return sysd, system_mod.simulate_system(sysd, real, progress=False)


@pytest.mark.parametrize("heading_deg", [45.0, 200.0])
def test_segment_attitude_and_velocity_against_the_linear_model(run, heading_deg):
    """Attitude: at the run's end the mechanised psi is -C eps t (the run's measured drift; rotation
    of the vibrating body ~1e-3 rad, so to 1e-4 of it); in between it departs from the growth by the
    loop's following error. Velocity: the linear model with that following error's mean as its initial
    psi (an alignment error) and the measured specific-force error, at the run's end; tolerance the
    second-order terms 3 (g |psi|^2 t + |psi| |dV|). Measured: 1.5e-7 of 1.9e-4 m/s, the tilt part
    1.6e-4 m/s (a wrong sign of f x psi or of psi = -C delta is off by twice that)."""
    sysd, r = run
    fl = navigation.Flight(math.radians(40), math.radians(heading_deg))
    s = navsegment.segment_errors(sysd, r, fl)
    c = fl.vehicle_to_ned()
    t = s.times_s[-1]
    growth = -c @ s.drift_vehicle_rad_s * t
    np.testing.assert_allclose(s.psi_rad[-1], growth, rtol=0, atol=1e-4 * np.max(np.abs(growth)))
    psi_max = np.max(np.abs(s.psi_rad))
    v_max = np.max(np.abs(s.velocity_m_s))
    tol = 3 * (G * psi_max**2 * t + psi_max * v_max)
    tilt = G * np.max(np.abs(s.offset_psi_rad[:2])) * t
    assert tilt > 100 * tol  # the tilt coupling is what is checked
    np.testing.assert_allclose(s.velocity_m_s[-1], s.linear_velocity_m_s[-1], rtol=0, atol=tol)
    # the following error, bounded: its excursion is that of a 25 Hz loop on ~1 deg/s of vibration
    assert psi_max < 1e-3


def test_segment_refuses_a_run_without_increments(run):
    sysd, _ = run
    with pytest.raises(navigation.NavigationError, match="run"):
        navsegment.segment_errors(sysd, object(), navigation.Flight(0.5))

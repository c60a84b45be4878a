"""A closed-loop run's recorded arrays, bit for bit: short runs through every branch of the control
period (driven and free platform, noise, delay, scale-factor asymmetry, saturation, sprung and
quasi-static compliance), hashed. The hashes were computed from the code as it stood before
ClosedLoop.run was split into its steps; a change to the arithmetic of the step loop (an operation
reordered, a sum taken in another order) changes them."""

import hashlib

import numpy as np
import pytest

from tdfg import loop as loop_mod
from tdfg import theory
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions
from tdfg.motion import AngularSine, ConstantRate, LinearSine


def _digest(result) -> str:
    h = hashlib.sha256()
    for key, value in sorted(result.arrays().items()):
        h.update(key.encode())
        h.update(np.ascontiguousarray(value, dtype=float).tobytes())
    s = result.stats
    for v in (s.mean_drift_rad_s, s.mean_true_rate_rad_s, s.mean_indicated_rate_rad_s, s.mean_specific_force_m_s2):
        h.update(np.ascontiguousarray(v, dtype=float).tobytes())
    h.update(np.array([result.saturated_s, result.max_tilt_rad]).tobytes())
    return h.hexdigest()[:16]


def _driven_noisy(g):
    g = g.replace(
        noise={
            "pickoff_psd_rad2_per_hz": 1e-14,
            "torquer_psd_n2_m2_per_hz": 1e-14,
            "rotor_torque_psd_n2_m2_per_hz": 1e-14,
            "seed": 7,
        }
    )
    lp = loop_mod.loop_preset("25hz", g, delay_samples=1, scale_factor_asymmetry=0.01)
    cl = ClosedLoop(g, lp, output_rate_hz=1000.0)
    return cl.run(AngularSine("x", 0.05, 20.0), duration_s=0.01, settle_s=0.004, record=True)


def _quasi_static(g):
    g = g.replace(rotor={"compliance_m_per_n": (2e-7, 3e-7, 1e-6)})
    cl = ClosedLoop(
        g, loop_mod.loop_preset("50hz", g), ModelOptions(platform="driven", compliance_model="quasi_static")
    )
    return cl.run(LinearSine("y", 1e-4, 30.0), duration_s=0.01, settle_s=0.002, record=True)


def _sprung(g):
    g = g.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    cl = ClosedLoop(g, loop_mod.loop_preset("25hz", g), ModelOptions(platform="driven", compliance_model="sprung"))
    return cl.run(ConstantRate((0.05, -0.02, 0.01)), duration_s=0.01, settle_s=0.0, record=True)


def _saturated_free(g):
    hc = theory.scale_factor_n_m_s(g)
    lp = loop_mod.loop_preset("25hz", g, saturation_n_m=0.005 * hc)
    cl = ClosedLoop(g, lp, ModelOptions(platform="free"), output_rate_hz=5000.0)
    return cl.run(ConstantRate((0.1, 0.0, 0.0)), duration_s=0.006, settle_s=0.0, record=True)


RUNS = {
    "driven_noisy": (_driven_noisy, "0170c5336055f467"),
    "quasi_static": (_quasi_static, "d6bc3f8444e02bc0"),
    "sprung": (_sprung, "aad84b3b71568c9c"),
    "saturated_free": (_saturated_free, "d589ed6dae01d010"),
}


@pytest.mark.parametrize("name", sorted(RUNS))
def test_recorded_arrays_unchanged_bit_for_bit(sdg1, name):
    make, expected = RUNS[name]
    result = make(sdg1)
    assert _digest(result) == expected, (name, _digest(result))

"""The sprung rotor's dynamic compliance (tdfg.compliancedyn, docs/error_model.md E-C1 ... E-C4)
against closed forms written out by hand: the axisymmetric limit, the rectified compliance drift
under a two-axis vibration, the compliance under gravity's torque, and the refusals."""

import math

import numpy as np
import pytest

from tdfg import compliancedyn, compliancerate, errormodel
from tdfg import loop as loop_mod
from tdfg.errors import TdfgValueError
from tdfg.motion import LinearSine

K_AXI = (2e-7, 2e-7, 1e-6)  # m/N, the compliance cross check's rotor


def test_axisymmetric_dynamic_compliance_is_the_sprung_mass_response(sdg1):
    """E-C2: for K = diag(K_r, K_r, K_a) the rotating-frame sum of E-C1 is K_i / (1 - m w^2 K_i) per
    case axis, whatever the spin; at w = 0 the spin average."""
    m = 0.25  # kg, the SDG-1's rotor
    assert sdg1.rotor.mass_kg == m
    k = np.diag(K_AXI)
    for spin in (628.0, 300.0):
        for f_hz in (0.0, 20.0, 300.0):
            w = 2 * math.pi * f_hz
            want = np.diag(
                [2e-7 / (1 - m * w * w * 2e-7), 2e-7 / (1 - m * w * w * 2e-7), 1e-6 / (1 - m * w * w * 1e-6)]
            )
            got = compliancedyn.dynamic_compliance(k, m, spin, w)
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-22)


def test_rectified_compliance_drift_carries_the_dynamic_factor(sdg1):
    """Vibration along y and z in phase at 20 Hz: the sprung rotor's drift_y (+e_x / H_c) is the
    quasi-static one (the report's 4.2-9 for this diagonal K) times (K_a/(1 - r_a^2) - K_r/(1 - r_r^2))
    / (K_a - K_r), r^2 = m w^2 K: 1.004757 by hand."""
    g = sdg1.replace(rotor={"compliance_m_per_n": K_AXI})
    loop = loop_mod.loop_preset("25hz", g)
    motion = LinearSine("y", 1e-4, 20.0) + LinearSine("z", 1e-4, 20.0)
    kw = {"gravity_m_s2": (0.0, 0.0, 0.0), "only": ("compliance",)}
    qs = errormodel.error_terms(g, loop, motion, compliance_model="quasi_static", **kw)["compliance"]
    sprung = errormodel.error_terms(g, loop, motion, **kw)["compliance"]
    assert qs.drift_rad_s[1] > 1e-7  # 0.145 deg/hr
    assert qs.drift_rad_s[1] == pytest.approx(qs.approximation_rad_s[1], rel=1e-12, abs=0)
    w2 = (2 * math.pi * 20.0) ** 2
    factor = (1e-6 / (1 - 0.25 * w2 * 1e-6) - 2e-7 / (1 - 0.25 * w2 * 2e-7)) / 8e-7
    assert factor == pytest.approx(1.004757, abs=1e-6)
    assert sprung.drift_rad_s[1] == pytest.approx(factor * qs.drift_rad_s[1], rel=1e-9, abs=0)
    assert abs(sprung.drift_rad_s[0]) < 1e-12 * sprung.drift_rad_s[1]
    assert sprung.approximation_rad_s[1] == qs.approximation_rad_s[1]  # the report's form stays


def test_gravity_torque_of_the_sprung_rotor(sdg1):
    """E-C3: gravity along the spin axis, df along x at w: the torque about y per m^2 f0 df_x is
    (K_r - K_a) / (1 - m w^2 K_r), the suspension's force on the mass included."""
    g = sdg1.replace(rotor={"compliance_m_per_n": K_AXI})
    w = np.array([2 * math.pi * 20.0, 2 * math.pi * 150.0])
    m = compliancerate.gravity_torque_matrix(g, (0.0, 0.0, -9.81), w)
    want = 0.25**2 * 9.81 * (2e-7 - 1e-6) / (1 - 0.25 * w * w * 2e-7)
    np.testing.assert_allclose(m[:, 1, 0], want, rtol=1e-12)
    static = compliancerate.gravity_torque_matrix(g, (0.0, 0.0, -9.81))
    assert static[1, 0] == pytest.approx(0.25**2 * 9.81 * (2e-7 - 1e-6), rel=1e-12)
    # E-C4: a rate W_y turns gravity, df_x = -f0 W_y / (i w), and accelerates the sag m K_a f0 along z,
    # df_x = -m K_a f0 (i w) W_y: together -(f0 / (i w)) (1 - m w^2 K_a); unit torque response T
    e = compliancerate.compliance_gravity_transfer(g, np.broadcast_to(np.eye(2), (2, 2, 2)), w, (0.0, 0.0, -9.81))
    df_x = -(9.81 / (1j * w)) * (1 - 0.25 * w * w * 1e-6)
    np.testing.assert_allclose(e[:, 1, 1], want * df_x, rtol=1e-12)
    np.testing.assert_allclose(e[:, 1, 3], want, rtol=1e-12)  # df = a along x


def test_refusals(sdg1):
    g = sdg1.replace(rotor={"compliance_m_per_n": K_AXI})
    loop = loop_mod.loop_preset("25hz", g)
    with pytest.raises(TdfgValueError, match="compliance_model"):
        errormodel.error_terms(g, loop, None, compliance_model="soft")
    f_mode = 1 / math.sqrt(0.25 * 1e-6) / (2 * math.pi)  # the axial mode, 318 Hz
    motion = LinearSine("z", 1e-6, f_mode) + LinearSine("x", 1e-6, f_mode)
    with pytest.raises(TdfgValueError, match="mode of the sprung rotor"):
        errormodel.error_terms(g, loop, motion, only=("compliance",))
    near = LinearSine("z", 1e-6, f_mode * (1 + 1e-8)) + LinearSine("x", 1e-6, f_mode * (1 + 1e-8))
    with pytest.raises(TdfgValueError, match="mode of the sprung rotor"):
        errormodel.error_terms(g, loop, near, only=("compliance",))
    off = LinearSine("z", 1e-6, f_mode * 1.01) + LinearSine("x", 1e-6, f_mode * 1.01)  # 1 % off: answered
    assert np.all(np.isfinite(errormodel.error_terms(g, loop, off, only=("compliance",))["compliance"].drift_rad_s))
    # the quasi-static model has no mode
    errormodel.error_terms(g, loop, motion, only=("compliance",), compliance_model="quasi_static")

"""Compensated loop family members (docs/trade.md, T-7): integral and lead-lag on the precession path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import loopfamily as lf


@pytest.fixture(scope="module")
def sdg1():
    return gyro_mod.load_gyro("sdg1")


def test_without_compensation_it_is_the_family_member(sdg1):
    a, b = lf.compensated(50.0, sdg1, 3.0), lf.loop_family_member(50.0, sdg1, 3.0)
    assert a.fd_num == b.fd_num and a.fd_den == b.fd_den and a.fc_num == b.fc_num


def test_integral_network_raises_the_dc_gain_and_holds_the_low_frequency_rate(sdg1):
    """Fd(0) = 100 kd (the leaky integrator), Fd at high frequency unchanged, and the input-axis
    rate error 1 - G_xx at 1 Hz smaller than the proportional loop's."""
    p = lf.compensated(25.0, sdg1, 3.0)
    c = lf.compensated(25.0, sdg1, 3.0, integral_hz=5.0)
    kd = p.fd_num[0]
    assert c.fd(np.array([0.0]))[0] == pytest.approx(lf.INTEGRAL_LEAK * kd, rel=1e-12)
    s = 2j * math.pi * 500.0
    assert abs(c.fd(np.array([s]))[0] / p.fd(np.array([s]))[0]) == pytest.approx(1.0, abs=0.02)
    e_p = abs(1 - loop_mod.closed_loop_response(sdg1, p, 1.0)[0, 0])
    e_c = abs(1 - loop_mod.closed_loop_response(sdg1, c, 1.0)[0, 0])
    assert e_c < 0.5 * e_p


def test_measured_bandwidths_and_refusals(sdg1):
    """The figures of docs/trade.md T-7."""
    assert lf.closed_loop_bandwidth_hz(sdg1, lf.loop_family_member(50.0, sdg1, 1.0)) == pytest.approx(54.0, abs=0.05)
    c5 = lf.compensated(25.0, sdg1, 3.0, integral_hz=5.0)
    assert lf.closed_loop_bandwidth_hz(sdg1, c5) == pytest.approx(23.6, abs=0.05)
    assert lf.least_damping_ratio(sdg1, c5) == pytest.approx(0.464, abs=5e-4)
    with pytest.raises(lf.LoopFamilyError, match="bw50_g3_pi20.*under-damped"):
        lf.compensated(50.0, sdg1, 3.0, integral_hz=20.0)
    with pytest.raises(lf.LoopFamilyError, match="lead_zero_hz, lead_pole_hz"):
        lf.compensated(50.0, sdg1, 3.0, lead_zero_hz=30.0)
    with pytest.raises(lf.LoopFamilyError, match="integral_hz"):
        lf.compensated(25.0, sdg1, 3.0, integral_hz=30.0)
    lead = lf.compensated(50.0, sdg1, 3.0, lead_zero_hz=30.0, lead_pole_hz=120.0)
    assert lf.closed_loop_bandwidth_hz(sdg1, lead) > 300  # |G_xx| peaks: no "50 Hz" loop

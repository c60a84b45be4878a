"""The gyros' reaction on the mount's block (docs/mount.md, Mo-8): a gyro riding on the multibody
block against T(w) with that gyro's reaction, measured by phasors at the block's rocking modes."""

import dataclasses
import math

import numpy as np
import pytest

from tdfg import environment as env_mod
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import mount as mt
from tdfg import mountmodel as mm
from tdfg import mountreaction as mr
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions
from tdfg.system import RotatedMotion

PERIOD_S, RATE_HZ = 0.1, 5000.0
# structure lines (harmonic, axis): 110 Hz along x by the 108 Hz rocking mode, 120 and 170 Hz along y
LINES = ((11, 0), (12, 1), (17, 1))
GYRO2 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])  # system sdg1's gyro 2: spin on y


def mount_():
    return mt.four_point_mount(
        mass_kg=2.0,
        inertia_kg_m2=(0.010, 0.012, 0.015),
        half_span_m=(0.08, 0.06),
        frequency_hz=150.0,
        damping_ratio=0.3,
        offset_m=(0.0, 0.0, 0.03),
    )


@pytest.fixture(scope="module", params=[np.eye(3), GYRO2], ids=["spin on z", "spin on y"])
def riding(request):
    """One SDG-1 (25 Hz loop) riding on the block, the structure driven by three lines of 1 m/s^2:
    per line, the case's rate phasor and the driven structure's own (W, f) phasors at O."""
    r = request.param
    g = gyro_mod.load_gyro("sdg1")
    lp = loop_mod.load_loop("25hz", g)
    m = mount_()
    n = int(PERIOD_S * RATE_HZ)
    ks = np.array([k for k, _ in LINES])
    z = np.zeros((len(LINES), 6), complex)
    for j, (_, ax) in enumerate(LINES):
        z[j, 3 + ax] = 1.0
    real = env_mod.Realisation.from_phasors(n, RATE_HZ, ks, z)
    opts = dataclasses.replace(
        ModelOptions(platform="driven", gravity_m_s2=(0.0, 0.0, 0.0), driven_mass_kg=2000.0, driven_inertia_kg_m2=12.0),
        case_mount=mm.case_mount(m, r, g),
    )
    cl = ClosedLoop(g, lp, opts, output_rate_hz=RATE_HZ)
    motion = RotatedMotion(real.motion(), tuple(tuple(float(v) for v in row) for row in r.T))
    res = cl.run(motion, PERIOD_S, settle_s=max(cl.default_settle_s, mm.settle_time_s(m)), record=True, progress=False)
    rate, structure = mm.riding_phasors(cl.sim.model, res.arrays(), m, r, ks, PERIOD_S, RATE_HZ)
    return r, m, ks / PERIOD_S, rate, structure


def _miss(riding, sign):
    r, m, f, rate, structure = riding
    g = gyro_mod.load_gyro("sdg1")
    load = sign * (r @ mr.case_reaction(g, loop_mod.load_loop("25hz", g), f) @ r.T) if sign else None
    pred = np.einsum("kij,kj->ki", m.transmissibility(f, load)[:, :3, :], structure)
    return np.abs(rate - pred).max(axis=1) / np.abs(pred).max(axis=1)


#: the block's own step error, 0.25 (w dt)^2 at the highest line (170 Hz, dt 2e-5 s: 1.1e-4), as
#: tests/test_mount.py bounds the block alone; measured 1e-5 (the rigid T misses by 0.74-1.25 %)
TOLERANCE = 0.25 * (2 * math.pi * 170.0 * ModelOptions().timestep_s) ** 2


def test_the_riding_gyros_reaction_is_in_t(riding):
    """Mo-8: the block's case rate per the driven structure's measured motion is T with the gyro's
    reaction (the rotor's gyroscopic couple and inertia through its rebalance loop, its spin
    assembly's polar inertia through the speed loop) within the block's step error."""
    assert _miss(riding, 1.0).max() < TOLERANCE


@pytest.mark.parametrize("sign", [0.0, -1.0], ids=["reaction left out", "reaction's sign flipped"])
def test_without_the_reaction_t_misses_the_riding_block(riding, sign):
    assert _miss(riding, sign).max() > 5 * TOLERANCE


def test_the_reaction_limits():
    """Far below the loop's bandwidth the spinning assembly's couple is C_s N (s x W) (a case x rate
    puts +C_s N on y); far above it the rotor's transverse inertia leaves the block (G -> I s, beside
    the couple of the momentum the rotor's equation does not carry, C_s N - H_c); about the spin
    axis the assembly's polar inertia leaves it above the speed loop's bandwidth."""
    from tdfg import theory

    g = gyro_mod.load_gyro("sdg1")
    lp = loop_mod.load_loop("25hz", g)
    lo, hi = mr.case_reaction(g, lp, [0.01, 2000.0])
    c_s = 1.4076e-4 + 3 * 5.12e-7 + 2.0e-6  # rotor + gimbals + shaft, by hand from the sdg1 preset
    h_s = c_s * 628.0
    np.testing.assert_allclose(lo[:2, :2], [[0.0, -h_s], [h_s, 0.0]], atol=1e-3 * h_s)
    s = 2j * math.pi * 2000.0
    hc, i = theory.scale_factor_n_m_s(g), theory.transverse_inertia_kg_m2(g)
    rest = (h_s - hc) * np.array([[0.0, -1.0], [1.0, 0.0]])
    np.testing.assert_allclose(hi[:2, :2], i * s * np.eye(2) + rest, atol=0.1 * abs(i * s))
    assert hi[2, 2] == pytest.approx(c_s * s, rel=0.01)


def test_the_mounted_environment_carries_the_systems_reaction():
    """sepp --mount: the block carries all the system's gyros, T with the sum of their reactions in
    the spectrum, its band integral and its realisation alike (Mo-3, Mo-8)."""
    from tdfg.system import load_system

    system = load_system("sdg1")
    env = env_mod.load_environment("mil810h:UH-1:general")
    m = mount_()
    me = mt.mounted(env, m, lambda f: mr.system_load(system, f))
    f = np.array([27.7, 110.8])
    t = m.transmissibility(f, mr.system_load(system, f))
    np.testing.assert_allclose(me.csd_hz(f), t @ env.csd_hz(f) @ np.conj(np.swapaxes(t, 1, 2)), rtol=1e-12)
    load = mr.system_load(system, f)
    np.testing.assert_allclose(load, sum(mr.block_load(mg, f) for mg in system.gyros), rtol=1e-15)
    structure = env.realise(0.1, 5000.0, seed=1)
    real = me.realise(0.1, 5000.0, seed=1)
    rigid = mt.mounted_realisation(structure, m)
    assert np.abs(real.phasors - rigid.phasors).max() > 1e-3 * np.abs(rigid.phasors).max()  # it matters
    tk = m.transmissibility(structure.frequency_hz, mr.system_load(system, structure.frequency_hz))
    np.testing.assert_allclose(real.phasors, np.einsum("kij,kj->ki", tk, structure.phasors), rtol=1e-12, atol=1e-15)


#: the driven structure's own shortfall of its commanded amplitude near 110 Hz, 9.3e-4 (the force
#: held over the control period; benchmarks/mount_reaction.py): the totals, quadratic, twice that
SYSTEM_TOLERANCE = 3 * 9.3e-4


def test_the_mounted_multibody_system_is_its_prediction_entry_by_entry():
    """Mo-7 and Mo-8: the two-gyro system, each gyro on its own block over the driven structure
    (lines of 3 m/s^2 at 100 Hz along x and 116.7 Hz along y, by the rocking modes), against
    predict_on_blocks for the same realisation, every block of totals within twice the structure's
    shortfall (measured 0.19 / 0.21 / 0.07 %); the rigid block's prediction misses by 1.0 / 1.5 %."""
    from tdfg import system as sy

    system = sy.load_system("sdg1")
    m = mount_()
    z = np.zeros((2, 6), complex)
    z[0, 3], z[1, 4] = 3.0, 3.0j
    structure = env_mod.Realisation.from_phasors(300, 5000.0, np.array([6, 7]), z)  # 0.06 s
    run = sy.simulate_system(system, structure, progress=False, mount=m)
    assert run.faults == ()
    sim = run.as_dict()
    rigid = sy.totals(sy.predict_lines(system, mt.mounted_realisation(structure, m).motion()))
    pred = sy.totals(mr.predict_on_blocks(system, structure, m))
    for key in ("sensor_drift", "system_drift", "system_accel"):
        scale = np.abs(pred[key]).max()
        assert np.abs(sim[key] - pred[key]).max() < SYSTEM_TOLERANCE * scale, key
        if key != "system_accel":  # the sculling block sits 0.25 % off: too near to tell apart
            assert np.abs(sim[key] - rigid[key]).max() > 3 * SYSTEM_TOLERANCE * scale, key

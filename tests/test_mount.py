"""The isolator mount (docs/mount.md): its transmissibility against closed forms, the multibody
block against the transmissibility, the mounted environment and its realisation."""

import math

import mujoco
import numpy as np
import pytest

from tdfg import environment as env_mod
from tdfg import mount as mt
from tdfg import mountmodel as mm

MASS, J = 2.0, (0.010, 0.012, 0.015)
A, B = 0.08, 0.06
F_N, ZETA = 60.0, 0.1


def block(offset=(0.0, 0.0, 0.0), f_hz=F_N, zeta=ZETA):
    return mt.four_point_mount(
        mass_kg=MASS, inertia_kg_m2=J, half_span_m=(A, B), frequency_hz=f_hz, damping_ratio=zeta, offset_m=offset
    )


def test_centre_of_mass_at_the_elastic_centre_decouples_the_modes():
    m = block()
    k = MASS * (2 * math.pi * F_N) ** 2 / 4  # one isolator, each axis
    fn = np.sort(m.modes()[0])
    # translations sqrt(4 k / m); rotations sqrt(sum k (y^2 + z^2) / Jx) and alike
    rot = [math.sqrt(4 * k * B**2 / J[0]), math.sqrt(4 * k * A**2 / J[1]), math.sqrt(4 * k * (A**2 + B**2) / J[2])]
    want = np.sort([2 * math.pi * F_N] * 3 + rot) / (2 * math.pi)
    np.testing.assert_allclose(fn, want, rtol=1e-12)
    # a linear input gives the one-degree-of-freedom transmissibility and no rotation
    f = np.array([5.0, 60.0, 200.0])
    w = 2 * math.pi * f
    t = m.transmissibility(f)
    c = 2 * ZETA * math.sqrt(k * MASS / 4)
    sdof = (4 * k + 1j * w * 4 * c) / (4 * k - w**2 * MASS + 1j * w * 4 * c)
    for ax in range(3):
        np.testing.assert_allclose(t[:, 3 + ax, 3 + ax], sdof, rtol=1e-12)
        assert np.abs(t[:, :3, 3 + ax]).max() < 1e-12 * np.abs(sdof).max()
    assert abs(t[1, 3, 3]) == pytest.approx(math.sqrt(1 + (2 * ZETA) ** 2) / (2 * ZETA), rel=1e-12)


@pytest.mark.parametrize("h", [0.03, -0.02])
def test_an_offset_centre_of_mass_rocks_under_a_linear_input(h):
    m = block(offset=(0.0, 0.0, h))
    k = MASS * (2 * math.pi * F_N) ** 2 / 4
    # quasi-static (w << modes): the inertial force -m a at height h about the elastic centre tilts
    # the block by theta_y = -m h a / (4 k a^2) (docs/mount.md, Mo-4), so W_y / f_x = i w theta_y / a
    f = 0.05
    t = m.transmissibility([f])[0]
    want = -MASS * h / (4 * k * A**2)
    assert (t[1, 3] / (2j * math.pi * f)).real == pytest.approx(want, rel=1e-5)
    assert abs(t[0, 3]) < 1e-15 and abs(t[2, 3]) < 1e-15  # no roll or yaw from x
    fn = m.modes()[0]
    assert not np.any(np.isclose(fn[:, None], block().modes()[0][None, :], rtol=1e-6).all(axis=1))


def test_static_limit_follows_the_structure_rigidly():
    c = np.array([0.01, -0.02, 0.03])
    m = block(offset=tuple(c))
    f = 1e-3
    t = m.transmissibility([f])[0]
    rigid = np.eye(6, dtype=complex)  # the rigid lever O -> c (E-4): f_c = f + i w W x c
    rigid[3:, :3] = -2j * math.pi * f * np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    # to O(w): the quasi-static rocking i w m h / k_theta (Mo-4) is 4e-7 here, the lever 1.9e-4
    np.testing.assert_allclose(t, rigid, atol=1e-6)
    s = np.array([0.05, 0.02, -0.04])  # a case point off the centre of mass: the lever O -> s
    moved = mt.Mount(m.isolators, m.mass_kg, m.inertia_kg_m2, m.centre_of_mass_m, tuple(s), "moved")
    rigid[3:, :3] = -2j * math.pi * f * np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
    np.testing.assert_allclose(moved.transmissibility([f])[0], rigid, atol=1e-6)


def test_multibody_modes_match_the_closed_form():
    m = block(offset=(0.01, -0.005, 0.03))
    model = mm.build_mount_spec(m).compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    mass = np.zeros((6, 6))
    mujoco.mj_fullM(model, data, mass)
    kj = np.diag(model.jnt_stiffness)  # dofs: slides x, y, z then hinges at the elastic centre
    lam = np.sort(np.real(np.linalg.eigvals(np.linalg.solve(mass, kj))))
    np.testing.assert_allclose(np.sqrt(lam) / (2 * math.pi), np.sort(m.modes()[0]), rtol=1e-9)


@pytest.mark.parametrize("f_hz", [20.0, 50.0, 150.0])
def test_multibody_transmissibility_matches_t(f_hz):
    m = block(offset=(0.01, 0.0, 0.03))
    dt = 1e-4
    n = int(round(1 / (f_hz * dt)))
    f = 1 / (n * dt)  # the frequency a whole number of steps carries
    got = mm.measured_transmissibility(m, f_hz, 0, timestep_s=dt)
    want = m.transmissibility([f])[0][:, 3]
    # the drive held at each step's midpoint and RK4: second order, (w dt)^2 / 4 bounds it (measured
    # 0.08, 0.05, 0.15 x (w dt)^2 at 20, 50, 150 Hz, falling 4x when dt halves)
    tol = 0.25 * (2 * math.pi * f * dt) ** 2
    assert np.abs(got - want).max() / np.abs(want).max() < tol


def test_multibody_error_is_second_order_in_the_step():
    m = block(offset=(0.0, 0.0, 0.03))
    errs = []
    for dt in (2e-4, 1e-4):
        n = int(round(1 / (100.0 * dt)))
        want = m.transmissibility([1 / (n * dt)])[0][:, 3]
        got = mm.measured_transmissibility(m, 100.0, 0, timestep_s=dt)
        errs.append(np.abs(got - want).max() / np.abs(want).max())
    assert 3.0 < errs[0] / errs[1] < 5.0, errs


def test_mounted_realisation_is_the_simulated_block():
    env = env_mod.load_environment("mil810h:UH-1:general")
    m = block(offset=(0.0, 0.0, 0.03))
    full = env.realise(0.2, 2000.0, seed=3, max_frequency_hz=400.0)
    k = np.rint(full.frequency_hz * full.period_s).astype(int)
    errs = []
    for level in (1e-2, 1.0):  # the standard's level rocks the block by milliradians: second order seen
        real = env_mod.Realisation.from_phasors(len(full.time_s), 2000.0, k, level * full.phasors)
        case = mt.mounted_realisation(real, m)
        rate, force = mm.simulate_block(m, real, timestep_s=1e-4)
        scale_w, scale_f = np.abs(case.rate_rad_s).max(), np.abs(case.specific_force_m_s2).max()
        errs.append(
            (np.abs(rate - case.rate_rad_s).max() / scale_w, np.abs(force - case.specific_force_m_s2).max() / scale_f)
        )
    # linear at 1e-2 of the level: the step's (w dt)^2 / 4 at the strongest high tone (6T, 166 Hz)
    # is 2.7e-4 (measured 1.0e-4 rate, 2.6e-4 force); 4e-4 allowed
    assert max(errs[0]) < 4e-4, errs
    # at the level itself the hinges' kinematics add the product of angle and rate (yaw from roll
    # and pitch), second order: the error grows with the level (measured 1.0e-2 and 7.4e-3, 100x)
    assert 30 < errs[1][0] / errs[0][0] < 300 and max(errs[1]) < 0.02, errs


def test_mounted_environment_carries_t_s_th():
    env = env_mod.load_environment("mil810h:UH-1:general")
    m = block(offset=(0.0, 0.0, 0.03))
    me = mt.mounted(env, m)
    f = np.array([10.8, 80.0])
    t = m.transmissibility(f)
    np.testing.assert_allclose(me.csd_hz(f), t @ env.csd_hz(f) @ np.conj(np.swapaxes(t, 1, 2)), rtol=1e-12)
    # the band integral against the spectrum on its grid: the peaks exact, the rest trapezoid
    sp = me.spectrum()
    np.testing.assert_allclose(np.diag(sp.covariance()), np.diag(me.covariance()), rtol=2e-3)
    real = me.realise(1.2, 4000.0, seed=1)  # realised variance of a line spectrum = its exact mean
    var = np.sum(np.abs(real.phasors) ** 2, axis=0) / 2
    frac = env_mod.realised_fraction(me, real)
    np.testing.assert_allclose(var[3:], np.diag(me.covariance())[3:] * frac[3:], rtol=0.05)
    assert me.rms()["W_y"] > 0 and mt.mounted(env, block()).rms()["W_y"] < 1e-12


@pytest.mark.parametrize(
    "body, msg",
    [
        ("mass_kg = 1.0\ninertia_kg_m2 = [1, 1, 1]\n", "isolator: required"),
        (
            "mass_kg = -1.0\ninertia_kg_m2 = [1, 1, 1]\n" + "[[isolator]]\nposition_m = [0, 0, 0]\n"
            "stiffness_n_m = [1, 1, 1]\ndamping_n_s_m = [1, 1, 1]\n",
            "mass_kg",
        ),
        (
            "mass_kg = 1.0\ninertia_kg_m2 = [1, 1, 1]\n" + "[[isolator]]\nposition_m = [0, 0, 0]\n"
            "stiffness_n_m = [1, 1, 1]\ndamping_n_s_m = [1, 1, 1]\n",
            "six degrees of freedom",
        ),
        (
            "mass_kg = 1.0\ninertia_kg_m2 = [1, 1, 3]\n" + "[[isolator]]\nposition_m = [0, 0, 0]\n"
            "stiffness_n_m = [1, 1, 1]\ndamping_n_s_m = [1, 1, 1]\n",
            "rigid body",
        ),
        (
            "mass_kg = 1.0\ninertia_kg_m2 = [1, 1, 1]\n" + "[[isolator]]\nposition_m = [0, 0, 0]\n"
            "stiffness_n_m = [1, -1, 1]\ndamping_n_s_m = [1, 1, 1]\n",
            "negative",
        ),
        ("mass_kg = 1.0\ninertia_kg_m2 = [1, 1, 1]\nspring = 3\n", "unknown key"),
    ],
)
def test_bad_mounts_are_refused(tmp_path, body, msg):
    p = tmp_path / "m.toml"
    p.write_text(body)
    with pytest.raises(mt.MountError, match=msg):
        mt.load_mount(p)


def test_settle_time_is_the_slowest_modes_decay():
    # docs/mount.md, Mo-7: 0.28 s for the 150 Hz mount, its slowest mode decaying at zeta w = 49 /s
    m = block(offset=(0.0, 0.0, 0.03), f_hz=150.0)
    assert mm.settle_time_s(m) == pytest.approx(0.2804, abs=5e-4)
    assert mm.settle_time_s(block(offset=(0.0, 0.0, 0.03), f_hz=150.0, zeta=0.3)) < mm.settle_time_s(m) / 2.5


def test_multibody_refuses_what_six_joints_cannot_hold():
    iso = [mt.Isolator((0.1 * sx, 0.1 * sy, 0.0), (1e4, 2e4, 3e4), (1.0, 1.0, 1.0)) for sx in (1, -1) for sy in (1, -1)]
    iso[0] = mt.Isolator((0.1, 0.1, 0.05), (1e4, 2e4, 3e4), (1.0, 1.0, 1.0))  # one raised: no diagonal K anywhere
    m = mt.Mount(tuple(iso), 1.0, ((0.01, 0, 0), (0, 0.01, 0), (0, 0, 0.015)))
    with pytest.raises(mt.MountError, match="elastic centre|not diagonal"):
        mm.build_mount_spec(m)
    with pytest.raises(mt.MountError, match="translating"):
        mm.simulate_block(block(), env_mod.load_environment("harmonic").realise(0.1, 1000.0, seed=0))


def test_the_docs_mount_file_is_the_four_point_mount():
    from pathlib import Path

    m = mt.load_mount(Path(__file__).resolve().parents[1] / "docs" / "mount_offset.toml")
    np.testing.assert_allclose(m.modes()[0], block(offset=(0.0, 0.0, 0.03)).modes()[0], rtol=1e-7)


def test_cli_sepp_with_a_mount_prints_the_table(tmp_path, capsys):
    from pathlib import Path

    from tdfg.cli import main

    prof = tmp_path / "tone.toml"  # one 55.4 Hz tone on three axes: a small grid, a quick prediction
    prof.write_text('name = "tone"\nunits = "g"\n[[tone]]\nfrequency_hz = 55.4\namplitude = 0.5\n')
    docs = Path(__file__).resolve().parents[1] / "docs" / "mount_offset.toml"
    assert main(["sepp", "--env", str(prof), "--mount", str(docs), "--allow-saturation"]) == 0
    out = capsys.readouterr().out
    assert "Rebalance Loop Asymmetry" in out and "on 60 Hz mount, CM 3 cm above the elastic centre" in out
    assert main(["sepp", "--env", str(prof), "--mount", str(tmp_path / "none.toml")]) == 2
    trade = ["trade", "--env", str(prof), "--mount", str(docs), "--sweep", "bandwidth_hz=25,50"]
    assert main(trade) == 0 and "on 60 Hz mount" in capsys.readouterr().out
    from tdfg import tradesim  # the multibody points rebuild the mounted environment in the workers

    me = tradesim.task_environment(str(prof), str(docs))
    assert isinstance(me, mt.MountedEnvironment) and me.name.endswith(
        "on 60 Hz mount, CM 3 cm above the elastic centre"
    )
    assert tradesim.MultibodyTask(None, (), str(prof), mount=str(docs)).mount == str(docs)


def test_the_case_mount_reaches_the_gyro_model_and_keeps_the_block_whole():
    """Mo-7: the gyro's case on the mount's joints, its internals riding on it: the compiled model
    carries the joints' constants, and case plus internals are the mount's block (mass, centre of
    mass, inertia), in the gyro's case axes."""
    from tdfg import gyro as gyro_mod
    from tdfg.model import ModelOptions, build_model

    g = gyro_mod.load_gyro("sdg1")
    m = block(offset=(0.0, 0.0, 0.03))
    r = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])  # case (x, y, z) = vehicle (z, x, y)
    cm = mm.case_mount(m, r, g)
    model = build_model(g, ModelOptions(platform="driven", case_mount=cm, gravity_m_s2=(0.0, 0.0, 0.0)))
    e, k, c = mm.joint_constants(m)
    names = ["mount_theta_x", "mount_theta_y", "mount_theta_z", "mount_x", "mount_y", "mount_z"]
    got_k = [model.jnt_stiffness[model.joint(n).id] for n in names]
    perm = [2, 0, 1]  # case axis i is vehicle axis perm[i]
    np.testing.assert_allclose(got_k, [k[p] for p in perm] + [k[3 + p] for p in perm], rtol=1e-12)
    np.testing.assert_allclose(model.jnt_pos[model.joint("mount_theta_x").id], [-0.03, 0.0, 0.0], atol=1e-15)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    case = model.body("case").id
    assert model.body_subtreemass[case] == pytest.approx(MASS, rel=1e-12)
    np.testing.assert_allclose(data.subtree_com[case] - data.xpos[case], [0.0, 0.0, 0.0], atol=1e-12)
    j = np.zeros((3, 3))  # the composite inertia about the centre of mass: the mount's, permuted
    for b in range(case, model.nbody):
        rot, d = data.ximat[b].reshape(3, 3), data.xipos[b] - data.subtree_com[case]
        j += rot @ np.diag(model.body_inertia[b]) @ rot.T + model.body_mass[b] * (d @ d * np.eye(3) - np.outer(d, d))
    np.testing.assert_allclose(j, r.T @ np.asarray(m.inertia_kg_m2) @ r, atol=1e-12)
    with pytest.raises(mt.MountError, match="gyro's own"):
        mm.case_mount(
            mt.four_point_mount(mass_kg=0.2, inertia_kg_m2=J, half_span_m=(A, B), frequency_hz=60.0, damping_ratio=0.1),
            None,
            g,
        )


def test_the_documented_mil810h_mount_command(capsys):
    """docs/mount.md's command: UH-1 general on the damped mount prints the table and exits 0; the
    same mount at damping 0.1 prints it, then refuses it (the rotor's 3-sigma deflection passes the
    linear range), exit 1."""
    from pathlib import Path

    from tdfg.cli import main

    docs = Path(__file__).resolve().parents[1] / "docs"
    assert main(["sepp", "--env", "mil810h:UH-1:general", "--mount", str(docs / "mount_damped.toml")]) == 0
    out = capsys.readouterr().out
    assert "Undetected Sculling Motion" in out and "damping 0.3, CM 3 cm above the elastic centre" in out
    assert main(["sepp", "--env", "mil810h:UH-1:general", "--mount", str(docs / "mount_offset.toml")]) == 1
    captured = capsys.readouterr()
    assert "Undetected Sculling Motion" in captured.out and "0.0107 rad exceeds the linear range" in captured.err

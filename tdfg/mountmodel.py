"""The isolator mount as a multibody: the IMU block on spring-damper joints over the vehicle
structure, in MuJoCo (docs/mount.md, Mo-6).

The block body hangs from the structure body by six joints at the mounts' elastic centre e (three
slides, three hinges, along the mount axes), each with the stiffness and damping of the mount's
K and C about e: about its elastic centre a mount of axis-aligned isolators is diagonal, so six
scalar springs hold exactly its six-by-six stiffness, and the coupling of an offset centre of mass
comes from the block's inertia sitting at c - e, as MuJoCo's own mass matrix: an independent
route to the modes of tdfg.mount (Mo-4). A mount whose K or C about e is not diagonal (isolators
turned, a layout without an elastic centre) is refused.

The structure translates with acceleration a_b(t): simulated in the structure's frame, where the
block feels the inertial force -m a_b at its centre of mass, which is MuJoCo's gravity set to
-a_b each step (held at the step's midpoint value). The block's gyro gives the case's angular
rate; its velocimeter, differentiated over the periodic steady state, plus a_b its acceleration:
the case's channels (W, f).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from tdfg import environment as env_mod
from tdfg.mount import Mount, MountError, cross_matrix
from tdfg.mount import mounted_realisation as mounted_realisation


def elastic_centre(mount: Mount) -> np.ndarray:
    """The point e (3,) about which the mount's stiffness has no translation-rotation coupling:
    [e]x sum k_i = sum [p_i]x k_i (Mo-6), refused where no such point exists.

    Parameters
    ----------
    mount : Mount
        the mount.

    Returns
    -------
    (3,) ndarray of float
        m, mount axes.

    Raises
    ------
    MountError
        for a mount without an elastic centre.
    """
    kxx = np.sum([np.diag(np.asarray(i.stiffness_n_m, float)) for i in mount.isolators], axis=0)
    p = np.sum(
        [cross_matrix(i.position_m) @ np.diag(np.asarray(i.stiffness_n_m, float)) for i in mount.isolators], axis=0
    )
    # [e]x kxx is linear in e: solve the nine equations in the least-squares sense, then check them
    basis = np.stack([(cross_matrix(u) @ kxx).ravel() for u in np.eye(3)], axis=1)
    e = np.linalg.lstsq(basis, p.ravel(), rcond=None)[0]
    if np.abs(cross_matrix(e) @ kxx - p).max() > 1e-9 * np.abs(kxx).max() * max(1.0, np.abs(e).max()):
        raise MountError(
            "isolator: the mount has no elastic centre (its layout couples translation and rotation everywhere)"
        )
    return e


def _about(mount: Mount, e: np.ndarray, which: int) -> np.ndarray:
    """K (which 0) or C (1) of the block held at e: sum B_i(e)^T k_i B_i(e), (theta, x_e)."""
    out = np.zeros((6, 6))
    for iso in mount.isolators:
        b = np.hstack([-cross_matrix(np.asarray(iso.position_m, float) - e), np.eye(3)])
        out += b.T @ np.diag(np.asarray((iso.stiffness_n_m, iso.damping_n_s_m)[which], float)) @ b
    return out


def joint_constants(mount: Mount) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The elastic centre e, and the six joints' stiffnesses and dampings (hinges x, y, z in N m/rad
    and N m s/rad, then slides x, y, z in N/m and N s/m), from K and C about e.

    Parameters
    ----------
    mount : Mount
        the mount.

    Returns
    -------
    (3,), (6,), (6,) ndarray of float

    Raises
    ------
    MountError
        for a mount whose K or C about its elastic centre is not diagonal in the mount axes.
    """
    e = elastic_centre(mount)
    out = []
    for which, what in ((0, "stiffness"), (1, "damping")):
        m = _about(mount, e, which)
        off = np.abs(m - np.diag(np.diag(m)))
        scale = np.sqrt(np.outer(np.abs(np.diag(m)), np.abs(np.diag(m))))
        if np.any(off > 1e-9 * np.maximum(scale, 1e-300)):
            raise MountError(
                f"isolator: the mount's {what} about its elastic centre is not diagonal in the mount axes: "
                "the six joints of the multibody cannot hold it (the spectral path takes any mount)"
            )
        out.append(np.diag(m).copy())
    return e, out[0], out[1]


def check_translating(real: env_mod.Realisation) -> None:
    """Refuse (MountError) a structure realisation with angular rate: the multibody mount is driven by
    the structure's translation (a rotating structure is the spectral path's)."""
    if np.any(np.abs(real.phasors[:, :3]) > 0):
        raise MountError("realisation: the multibody mount takes a translating structure (no angular rate)")


def build_mount_spec(mount: Mount, timestep_s: float = 5e-5) -> mujoco.MjSpec:
    """The block on its six spring-damper joints over the structure, as an MjSpec (module docstring).

    Parameters
    ----------
    mount : Mount
        the mount.
    timestep_s : float, optional
        the physics step, s (RK4).

    Returns
    -------
    mujoco.MjSpec
        bodies "structure" and "block", joints "theta_x/y/z" and "x/y/z", site "case" with the
        sensors "case_gyro" and "case_velocity".

    Raises
    ------
    MountError
        for a mount the six joints cannot hold (joint_constants) or a time step out of range.
    """
    if not (math.isfinite(timestep_s) and 0 < timestep_s <= 1e-2):
        raise MountError(f"timestep_s: must be in (0, 0.01] s, got {timestep_s!r}")
    e, k, c = joint_constants(mount)
    spec = mujoco.MjSpec()
    spec.modelname = f"tdfg_mount_{mount.name}"
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.option.timestep = timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    structure = spec.worldbody.add_body(name="structure")
    block = structure.add_body(name="block", pos=e.tolist())
    for j, axis in enumerate(np.eye(3)):  # slides first, the hinges ride on them (all at e)
        block.add_joint(
            name="xyz"[j], type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis.tolist(), stiffness=[k[3 + j]], damping=c[3 + j]
        )
    for j, axis in enumerate(np.eye(3)):
        block.add_joint(
            name=f"theta_{'xyz'[j]}",
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=axis.tolist(),
            stiffness=[k[j]],
            damping=c[j],
        )
    block.mass = mount.mass_kg
    block.ipos = (np.asarray(mount.centre_of_mass_m, float) - e).tolist()
    block.fullinertia = [*np.diag(mount.inertia_kg_m2)] + [
        mount.inertia_kg_m2[0][1],
        mount.inertia_kg_m2[0][2],
        mount.inertia_kg_m2[1][2],
    ]
    block.explicitinertial = True
    block.add_site(name="case", pos=(mount.case_m - e).tolist())
    spec.add_sensor(
        name="case_gyro", type=mujoco.mjtSensor.mjSENS_GYRO, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="case"
    )
    spec.add_sensor(
        name="case_velocity", type=mujoco.mjtSensor.mjSENS_VELOCIMETER, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="case"
    )
    return spec


def _run(model: mujoco.MjModel, accel_mid: np.ndarray, record_from: int) -> np.ndarray:
    """Step with gravity -a_b (the structure's acceleration at each step's midpoint, (n, 3)); the
    sensors (gyro, velocimeter) of every step from `record_from` on, (n - record_from, 6): mj_step
    computes them from the state at the step's start, so row r is the state at r steps."""
    data = mujoco.MjData(model)
    out = np.empty((len(accel_mid) - record_from, 6))
    for i, a in enumerate(accel_mid):
        model.opt.gravity[:] = -a
        mujoco.mj_step(model, data)
        if i >= record_from:
            out[i - record_from] = data.sensordata[:6]
    return out


def simulate_block(
    mount: Mount, real: env_mod.Realisation, *, timestep_s: float = 5e-5, settle_periods: int | None = None
):
    """The block's case motion, simulated, under one structure realisation (a translation): the
    periodic steady state over one period, at the realisation's samples.

    Parameters
    ----------
    mount : Mount
        the mount.
    real : Realisation
        the structure's motion at the mount's point O; no angular rate (the standards' vibration).
    timestep_s : float, optional
        the physics step, s: the samples must be whole steps apart.
    settle_periods : int or None, optional
        periods run before the recorded one (default: enough for the slowest mode's transient to
        fall below 1e-6: settle_time_s).

    Returns
    -------
    (n, 3) ndarray, (n, 3) ndarray
        the case's angular rate (rad/s, the block's gyro) and specific force about the mean
        (m/s^2: a_b plus the time derivative of the block's velocimeter over the periodic
        record, spectrally), block axes, at the realisation's sample times (modulo the period).

    Raises
    ------
    MountError
        for a rotating structure, a time step that does not divide the samples, or a mount the
        joints cannot hold.
    """
    check_translating(real)
    sub = real.period_s / len(real.time_s) / timestep_s
    if abs(sub - round(sub)) > 1e-9 * sub or round(sub) < 1:
        raise MountError(f"timestep_s: {timestep_s:g} s does not divide the realisation's sample interval")
    sub = int(round(sub))
    model = build_mount_spec(mount, timestep_s).compile()
    if settle_periods is None:
        settle_periods = max(1, math.ceil(settle_time_s(mount) / real.period_s))
    n_fine = len(real.time_s) * sub
    k = np.rint(real.frequency_hz * real.period_s).astype(int)
    w = 2 * math.pi * real.frequency_hz
    # midpoint values of a_b: the phasors advanced by half a step (the trigonometric sum, exact)
    spec = np.zeros((3, n_fine // 2 + 1), complex)
    spec[:, k] = 0.5 * n_fine * (real.phasors[:, 3:] * np.exp(1j * w * timestep_s / 2)[:, None]).T
    a_mid = np.fft.irfft(spec, n=n_fine, axis=1).T
    total = (settle_periods + 1) * n_fine
    out = _run(model, np.tile(a_mid, (settle_periods + 1, 1)), total - n_fine)
    vel = np.fft.rfft(out[:, 3:], axis=0)
    w_fine = 2 * math.pi * np.arange(n_fine // 2 + 1) / real.period_s
    a_rel = np.fft.irfft(1j * w_fine[:, None] * vel, n=n_fine, axis=0)
    idx = np.arange(len(real.time_s)) * sub
    return out[idx, :3], a_rel[idx] + real.specific_force_m_s2


def settle_time_s(mount: Mount, fraction: float = 1e-6) -> float:
    """Time for the slowest-decaying mode's transient to fall to `fraction`: ln(1/fraction) / min(zeta_j w_j)
    over the damped modes (the eigenvalues of the block's state matrix).

    Parameters
    ----------
    mount : Mount
        the mount.
    fraction : float, optional
        the transient left, of its start.

    Returns
    -------
    float
        s.

    Raises
    ------
    MountError
        for an undamped mode (no steady state to reach).
    """
    k, c, _, _ = mount.stiffness_matrices()
    m = mount.mass_matrix()
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-mi @ k, -mi @ c]])
    decay = -np.linalg.eigvals(a).real.max()
    if decay <= 0:
        raise MountError(
            "isolator: a mode of the mount is undamped: the block never settles (give every isolator damping)"
        )
    return math.log(1 / fraction) / decay


def measured_transmissibility(
    mount: Mount, f_hz: float, axis: int, *, amplitude_m_s2: float = 0.1, timestep_s: float = 5e-5
) -> np.ndarray:
    """One column of T(f), simulated: a sine structure acceleration on `axis` (0, 1, 2 for x, y, z)
    and the case's steady-state (W, f) phasors per its amplitude (Mo-6).

    Parameters
    ----------
    mount : Mount
        the mount.
    f_hz : float
        the frequency, Hz.
    axis : int
        the structure axis driven.
    amplitude_m_s2 : float, optional
        the drive's amplitude (small: the joints' geometry is linear to first order).
    timestep_s : float, optional
        the physics step, s.

    Returns
    -------
    (6,) ndarray of complex
        T[:, 3 + axis] as measured.

    Raises
    ------
    MountError
        as simulate_block.
    """
    n = max(8, int(round(1.0 / (f_hz * timestep_s))))  # one period in whole steps: f adjusted to fit
    period = n * timestep_s
    z = np.zeros((1, 6), complex)
    z[0, 3 + axis] = amplitude_m_s2
    real = env_mod.Realisation.from_phasors(n, 1.0 / timestep_s, np.array([1]), z)
    rate, force = simulate_block(mount, real, timestep_s=timestep_s)
    t = np.arange(n) * timestep_s
    e = np.exp(-2j * math.pi * t / period)
    x = np.concatenate([rate, force], axis=1)
    return 2 * (e @ x) / n / amplitude_m_s2


def gyro_mass_properties(gyro) -> tuple[float, np.ndarray, np.ndarray]:
    """The mass (kg), centre of mass (3,) and inertia about it (3, 3) of a gyro's internal bodies
    (shaft, gimbals, rotor: the case's subtree without the case), case axes from the case origin,
    at rest, from its compiled MuJoCo model.

    Parameters
    ----------
    gyro : tdfg.gyro.Gyro
        the gyro.

    Returns
    -------
    float, (3,) ndarray, (3, 3) ndarray

    Raises
    ------
    ModelError
        for a gyro the model cannot build.
    """
    from tdfg.model import ModelOptions, build_model

    model = build_model(gyro, ModelOptions(platform="fixed", gravity_m_s2=(0.0, 0.0, 0.0)))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    case = model.body("case").id
    origin = data.xpos[case]
    inside = [b for b in range(model.nbody) if b != case and _descends(model, b, case)]
    mass = float(sum(model.body_mass[b] for b in inside))
    com = sum(model.body_mass[b] * (data.xipos[b] - origin) for b in inside) / mass
    j = np.zeros((3, 3))
    for b in inside:
        rot = data.ximat[b].reshape(3, 3)
        d = data.xipos[b] - origin - com
        j += rot @ np.diag(model.body_inertia[b]) @ rot.T + model.body_mass[b] * (d @ d * np.eye(3) - np.outer(d, d))
    r_case = data.xmat[case].reshape(3, 3)  # world to case axes (the identity at rest)
    return mass, r_case.T @ com, r_case.T @ j @ r_case


def _descends(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(model.body_parentid[body])
    return False


def case_mount(mount: Mount, case_to_vehicle=None, gyro=None):
    """The mount as the case's joints of one gyro's model (tdfg.model.CaseMount): the elastic
    centre, the block's centre of mass and inertia, and the joints' constants, in that gyro's case
    axes (R^T v, R^T J R, R^T K R) from the case point (Mo-7).

    Parameters
    ----------
    mount : Mount
        the mount, mount (vehicle) axes.
    case_to_vehicle : (3, 3) array_like or None, optional
        the gyro's mounting R (tdfg.sepp.MountedGyro.matrix()); None: the identity.
    gyro : tdfg.gyro.Gyro or None, optional
        the gyro whose model carries the block: its internal bodies (gyro_mass_properties) ride
        on the case, so the case body carries the mount's mass, centre of mass and inertia less
        theirs, and the block as a whole is the mount's (None: nothing subtracted).

    Returns
    -------
    tdfg.model.CaseMount

    Raises
    ------
    MountError
        for a mount the joints cannot hold, or a mounting that turns its diagonal stiffness into a
        coupled one (not a signed permutation of the axes).
    """
    from tdfg.model import CaseMount

    r = np.eye(3) if case_to_vehicle is None else np.asarray(case_to_vehicle, float)
    e, k, c = joint_constants(mount)
    s = mount.case_m
    rt = r.T
    ks: list[np.ndarray] = []
    cs: list[np.ndarray] = []
    for v in (k, c):
        rot, lin = rt @ np.diag(v[:3]) @ r, rt @ np.diag(v[3:]) @ r
        if (
            np.abs(rot - np.diag(np.diag(rot))).max() > 1e-12 * np.abs(rot).max()
            or np.abs(lin - np.diag(np.diag(lin))).max() > 1e-12 * np.abs(lin).max()
        ):
            raise MountError(
                "mounting: a gyro's case axes must be the mount's axes permuted (a diagonal mount stays diagonal)"
            )
        (ks if v is k else cs).append(np.concatenate([np.diag(rot), np.diag(lin)]))
    mass, com = mount.mass_kg, rt @ (np.asarray(mount.centre_of_mass_m, float) - s)
    j = rt @ np.asarray(mount.inertia_kg_m2, float) @ r
    if gyro is not None:  # the block less the gyro's internals (parallel axes about each centre)
        mg, cg, jg = gyro_mass_properties(gyro)
        mb = mass - mg
        if mb <= 0:
            raise MountError(f"mass_kg: {mass:g} kg is less than the gyro's own {mg:g} kg")
        cb = (mass * com - mg * cg) / mb

        def shift(m_, d):
            return m_ * (d @ d * np.eye(3) - np.outer(d, d))

        j = j - jg - shift(mg, cg - com) - shift(mb, cb - com)
        lam = np.linalg.eigvalsh(j)
        if lam[0] <= 0 or lam[0] + lam[1] < lam[2] * (1 - 1e-9):
            raise MountError("inertia_kg_m2: less the gyro's internals the block is not a rigid body: too small")
        mass, com = mb, cb
    return CaseMount(
        anchor_m=tuple((rt @ (e - s)).tolist()),
        stiffness=tuple(ks[0].tolist()),
        damping=tuple(cs[0].tolist()),
        mass_kg=mass,
        inertia_kg_m2=(j[0, 0], j[1, 1], j[2, 2], j[0, 1], j[0, 2], j[1, 2]),
        centre_of_mass_m=(float(com[0]), float(com[1]), float(com[2])),
    )


def riding_phasors(
    model: mujoco.MjModel,
    arrays: dict,
    mount: Mount,
    case_to_vehicle,
    harmonics,
    period_s: float,
    output_rate_hz: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The phasors, at harmonics k / period_s, of a gyro's case riding on the block and of the driven
    structure under it, from the last period of a recorded closed-loop run (ClosedLoop.run(...,
    record=True).arrays() on a model with a case_mount); vehicle axes.

    Parameters
    ----------
    model : mujoco.MjModel
        the run's model (its platform slides and ball joint carry the structure).
    arrays : dict
        the recorded arrays (time_s, true_rate_rad_s, qpos) at output_rate_hz.
    mount : Mount
        the mount (its case point case_m).
    case_to_vehicle : (3, 3) array_like of float
        the case's rotation into vehicle axes.
    harmonics : (k,) array_like of int
        the harmonics of 1 / period_s.
    period_s : float
        the period, s: the last period_s of the record is read.
    output_rate_hz : float
        the record's rate, Hz.

    Returns
    -------
    rate : (k, 3) ndarray of complex
        the case's rate phasors, rad/s (each output interval's mean corrected to its instant).
    structure : (k, 6) ndarray of complex
        the structure's (W, f) phasors at the block's origin O, rad/s and m/s^2.
    """
    r, ks = np.asarray(case_to_vehicle, float), np.asarray(harmonics)
    n = int(round(period_s * output_rate_hz))
    t = arrays["time_s"][-n:]
    w = 2 * math.pi * ks / period_s

    def ph(x):
        return np.array([2 * (np.exp(-1j * wk * t) @ x) / n for wk in w])

    half = w / (2 * output_rate_hz)  # the recorded rate is each output interval's mean, stamped at its end
    rate = ph(arrays["true_rate_rad_s"][-n:] @ r.T) * (np.exp(1j * half) * half / np.sin(half))[:, None]
    qp = arrays["qpos"][-n:]
    slides = [int(model.jnt_qposadr[model.joint(f"platform_{c}").id]) for c in "xyz"]
    ball = int(model.jnt_qposadr[model.joint("platform_ball").id])
    wb = 1j * w[:, None] * ph(2 * qp[:, ball + 1 : ball + 4] @ r.T)
    fb = -(w**2)[:, None] * ph(qp[:, slides] @ r.T) - 1j * w[:, None] * np.cross(wb, mount.case_m)  # at O
    return rate, np.concatenate([wb, fb], axis=1)

"""The gyros' reaction on the IMU block: what a rigid block leaves out (docs/mount.md, Mo-8).

The rigid-block transmissibility (tdfg.mount, Mo-1 ... Mo-3) carries every body inside the block
as if it turned with the block. A tuned gyro's spinning assembly does not: its rotor is held to
the case only through the rebalance loop (and its spin through the speed loop), so the torque it
puts on the case is -dh/dt of its own angular momentum, which is the rigid one only far below the
loops' bandwidths. From the averaged case-frame rotor model (docs/relations.md B, docs/theory.md
T-4), theta the rotor's tilt from the case and W the case rate (case x, y), the rotor's angular
momentum changes at

    dh/dt = I (theta'' + W') + H R theta' - H_c J W,  theta = (A + F)^-1 (H_c J - I s) W

(A the rotor's averaged dynamics, F the sampled loop: tdfg.loop); the rest of the spinning
assembly's momentum, C_s N - H_c (the shaft's, and the gimbals' share the rotor's equation does not
carry; C_s the polar inertia of rotor, gimbals and shaft), turns with the case through the bearings,
and about the spin axis the assembly follows the case's rate through the speed loop, w_b / (s + w_b).
The torque on the case beyond the rigid -I W' and -C_s W_z' is, per unit case rate,

    G_xy = C_s N J - (I s^2 + H s R) (A + F)^-1 (H_c J - I s),   G_zz = C_s s^2 / (s + w_b)   (Mo-8)

which enters the block's rotational equation in mount axes as R_c G R_c^T (R_c the gyro's case
to vehicle rotation): the gyroscopic couple C_s N (s x W) below the rebalance loop's bandwidth,
the rotor's inertia falling out of the block above it.
"""

from __future__ import annotations

import numpy as np

from tdfg import loop as loop_mod
from tdfg import sepp
from tdfg.environment import Realisation
from tdfg.gyro import Gyro
from tdfg.loop import LoopDesign
from tdfg.mount import Mount, mounted_realisation


def spinning_polar_inertia_kg_m2(gyro: Gyro) -> float:
    """C_s: the polar inertia of everything the spin motor turns (rotor, gimbals, shaft), kg m^2.

    Parameters
    ----------
    gyro : Gyro
        the gyro.

    Returns
    -------
    float
        kg m^2.
    """
    return (
        gyro.rotor.polar_inertia_kg_m2
        + gyro.gimbal.count * gyro.gimbal.polar_inertia_kg_m2
        + gyro.motor.shaft_polar_inertia_kg_m2
    )


def case_reaction(gyro: Gyro, loop: LoopDesign, f_hz, spin_rate_rad_s: float | None = None) -> np.ndarray:
    """G(f) (k, 3, 3): the torque (N m) the gyro's spinning assembly puts on its case per unit case
    rate (rad/s), case axes, beyond that of the same bodies turning rigidly with the case (Mo-8).

    Parameters
    ----------
    gyro : Gyro
        the gyro.
    loop : LoopDesign
        its rebalance loop.
    f_hz : (k,) array_like of float
        frequencies, Hz, positive.
    spin_rate_rad_s : float or None, optional
        the running spin rate (None: the gyro's nominal).

    Returns
    -------
    (k, 3, 3) ndarray of complex
        N m per rad/s.

    Raises
    ------
    TheoryError
        for a spin rate that is not finite.
    """
    f = np.atleast_1d(np.asarray(f_hz, float))
    n = gyro.spin_rate(spin_rate_rad_s)
    i, h, hc, k, d, lam = loop_mod._plant_matrices(gyro, n)
    s = 2j * np.pi * f
    eye, r2, j2 = np.eye(2), loop_mod.R2, loop_mod.J2
    a = (i * s * s + d * s + k)[:, None, None] * eye + (h * s + lam)[:, None, None] * r2
    theta = np.linalg.solve(a + loop_mod.loop_transfer_grid(loop, s), hc * j2 - (i * s)[:, None, None] * eye)
    out = np.zeros((len(f), 3, 3), complex)
    c_s = spinning_polar_inertia_kg_m2(gyro)  # the spinning assembly's momentum C_s N, the rotor's H_c of it
    out[:, :2, :2] = c_s * n * j2 - ((i * s * s)[:, None, None] * eye + (h * s)[:, None, None] * r2) @ theta
    wb = 2 * np.pi * gyro.motor.speed_loop_bandwidth_hz
    out[:, 2, 2] = c_s * s * s / (s + wb)
    return out


def block_load(mg: sepp.MountedGyro, f_hz) -> np.ndarray:
    """R_c G R_c^T (k, 3, 3): one mounted gyro's reaction in mount (vehicle) axes (Mo-8).

    Parameters
    ----------
    mg : MountedGyro
        the gyro, its loop and its mounting.
    f_hz : (k,) array_like of float
        frequencies, Hz.

    Returns
    -------
    (k, 3, 3) ndarray of complex
        torque on the block per unit block rate, N m per rad/s.
    """
    r = mg.matrix()
    return r @ case_reaction(mg.gyro, mg.loop, f_hz) @ r.T


def system_load(system: sepp.System, f_hz) -> np.ndarray:
    """The sum of block_load over the system's gyros: one block carrying them all (Mo-8).

    Parameters
    ----------
    system : System
        the gyros and their mountings.
    f_hz : (k,) array_like of float
        frequencies, Hz.

    Returns
    -------
    (k, 3, 3) ndarray of complex
        N m per rad/s, mount axes.
    """
    return sum((block_load(mg, f_hz) for mg in system.gyros), start=np.zeros((len(np.atleast_1d(f_hz)), 3, 3)))


def gyro_block_realisation(structure: Realisation, mount: Mount, mg: sepp.MountedGyro) -> Realisation:
    """The steady state of a block carrying one gyro (Mo-8): each of the structure's lines through
    the mount's transmissibility with that gyro's reaction (tdfg.mount.mounted_realisation).

    Parameters
    ----------
    structure : Realisation
        the structure's realisation at the mount's point.
    mount : Mount
        the mount.
    mg : MountedGyro
        the gyro on the block.

    Returns
    -------
    Realisation
        the case motion, vehicle axes.
    """
    return mounted_realisation(structure, mount, load=lambda f: block_load(mg, f))


def predict_on_blocks(system: sepp.System, structure: Realisation, mount: Mount, title: str = "") -> sepp.Prediction:
    """The SEPP rows of the multibody system whose gyros each ride on a block of their own
    (tdfg.system.simulate_system with a mount, Mo-7), for one structure realisation (Mo-8): each
    gyro's sensor rows over its own block's motion (gyro_block_realisation), the system rows with
    each axis's true and indicated rate from the block of the gyro that supplies it, and the
    specific force of the rigid block (tdfg.mount.mounted_realisation), which the simulation's
    accelerometers take.

    Parameters
    ----------
    system : System
        the gyros, their mountings and the computer.
    structure : Realisation
        the structure's realisation at the mount's point (a translation).
    mount : Mount
        the mount.
    title : str, optional
        the table's title.

    Returns
    -------
    Prediction

    Raises
    ------
    ErrorModelError
        as tdfg.system.predict_lines.
    """
    from tdfg import environment as env_mod
    from tdfg import errormodel
    from tdfg.system import in_case_axes

    g_v = np.asarray(system.gravity_m_s2, float)
    sensor: dict[str, np.ndarray] = {}
    for mg in system.gyros:
        motion = in_case_axes(gyro_block_realisation(structure, mount, mg).motion(), mg)
        res = errormodel.error_terms(mg.gyro, mg.loop, motion, gravity_m_s2=tuple(mg.matrix().T @ g_v))
        for key, name in sepp.SENSOR_NAMES.items():
            row = sensor.setdefault(name, np.zeros(3))
            for a in mg.supplies:
                c, sign = mg.case_axis(a)
                row[a] = sign * res[key].drift_rad_s[c]
    rigid = mounted_realisation(structure, mount)
    lines = [(w, u) for w, u in rigid.motion().lines() if w > 0]
    w = np.array([w for w, _ in lines])
    u = np.array([u for _, u in lines]).reshape(len(lines), 6)

    def block(mg):  # T_i T^-1: gyro i's block per unit rigid-block motion
        def of(w_rad_s):
            f = np.asarray(w_rad_s, float) / (2 * np.pi)
            t = mount.transmissibility(f)
            ti = mount.transmissibility(f, block_load(mg, f))
            return np.swapaxes(np.linalg.solve(np.swapaxes(t, 1, 2), np.swapaxes(ti, 1, 2)), 1, 2)

        return of

    att, acc = sepp.system_level(system, env_mod.Spectrum.of_lines(w, u), blocks=[block(mg) for mg in system.gyros])
    return sepp.Prediction(sensor, att, acc, title)

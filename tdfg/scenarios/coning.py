"""Coning: the gyro's indicated coning against the true coning rate.

Classical coning of half-angle alpha at rate W about the spin axis z (docs/relations.md C): the true
rectified coning rate is W (1 - cos alpha). A strapdown attitude integrated from the gyro's x, y
angle increments (and a perfect z increment) sees only the part its transfer function passes:
|G_c(jW)|^2 W (1 - cos alpha), with G_c the circular closed-loop gain; the rest drifts the computed
attitude about z: undetected coning (1 - |G_c|^2) W (1 - cos alpha) (docs/relations.md C). Simulated:
attitude integrated per output interval (5 kHz, exact rotation per increment), drift fitted over
whole periods; the true coning is that of the simulated case, (1/2)<theta x omega>_z.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import report
from tdfg.model import ModelOptions
from tdfg.motion import Coning
from tdfg.scenarios import _common
from tdfg.sim import Simulation
from tdfg.units import DEG_HR_PER_RAD_S

HALF_ANGLE_RAD = 2e-3


def integrate(increments: np.ndarray) -> np.ndarray:
    """Attitude quaternions (k + 1, 4) after body-frame rotation increments (k, 3) applied in turn."""
    q = np.array([1.0, 0.0, 0.0, 0.0])
    out = [q.copy()]
    dq = np.zeros(4)
    for inc in increments:
        mujoco.mju_axisAngle2Quat(dq, inc / max(np.linalg.norm(inc), 1e-300), np.linalg.norm(inc))
        mujoco.mju_mulQuat(q, q.copy(), dq)
        out.append(q.copy())
    return np.array(out)


def drift_rate_z(true_inc: np.ndarray, ind_inc: np.ndarray, dt: float, per_period: int) -> float:
    """Slope of the z rotation between the two computed attitudes, sampled once a period (same
    phase each time). The x, y attitude error oscillates with the motion and reaches second order
    in the z component of their difference; sampling at one phase makes that a constant offset."""
    qt, qi = integrate(true_inc), integrate(ind_inc)
    k = np.arange(0, len(qt), per_period)
    z = np.array([rotation_z(qt[i], qi[i]) for i in k])
    return float(np.polyfit(k * dt, z, 1)[0])


def rotation_z(q_from: np.ndarray, q_to: np.ndarray) -> float:
    conj, rel, v = np.zeros(4), np.zeros(4), np.zeros(3)
    mujoco.mju_negQuat(conj, q_from)
    mujoco.mju_mulQuat(rel, conj, q_to)
    mujoco.mju_quat2Vel(v, rel, 1.0)
    return float(v[2])


def rectified_coning(increments: np.ndarray, dt: float) -> float:
    """(1/2) <theta x omega>_z from x, y rotation increments (docs/relations.md C), rad/s."""
    theta = np.cumsum(increments[:, :2], axis=0)
    theta -= theta.mean(axis=0)
    omega = increments[:, :2] / dt
    return float(0.5 * np.mean(theta[:, 0] * omega[:, 1] - theta[:, 1] * omega[:, 0]))


def circular_gain_sq(g, loop, freq_hz: float) -> float:
    """|G_c|^2 = Im(conj(cx) cy)_out / Im(conj(cx) cy)_in for the coning input c = W [i, 1]."""
    c_in = np.array([1j, 1.0])
    c_out = loop_mod.closed_loop_response(g, loop, freq_hz) @ c_in
    return float(np.imag(np.conj(c_out[0]) * c_out[1]) / np.imag(np.conj(c_in[0]) * c_in[1]))


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    from tdfg import closedloop
    from tdfg import runner as runner_mod

    g = gyro_mod.load_gyro(gyro_spec)
    loop = loop_mod.loop_preset("25hz", g)
    freqs = (10.0,) if quick else (2.0, 5.0, 10.0, 25.0, 40.0)
    motions = [Coning(HALF_ANGLE_RAD, 2 * math.pi * f) for f in freqs]
    tasks = [
        closedloop.task(
            g,
            loop,
            motion,
            max(2, math.ceil((0.05 if quick else 0.4) * f)) / f,
            output_rate_hz=5000.0,
            settle_s=0.02 if quick else None,
            record=True,
        )
        for f, motion in zip(freqs, motions)
    ]
    results = runner_mod.run(tasks, runner or runner_mod.Runner(jobs=1, progress=progress), "coning")
    rows, detail, keep = [], {}, None
    for f, motion, res in zip(freqs, motions, results):
        a = res.arrays()
        sel = a["time_s"] > res.settle_s + 1e-12
        dt = 1 / 5000.0
        tru = a["true_rate_rad_s"][sel] * dt
        ind = np.column_stack([a["indicated_rate_rad_s"][sel] * dt, tru[:, 2]])
        drift_z = drift_rate_z(tru, ind, dt, int(round(5000.0 / f)))
        c_cmd = motion.true_coning_rate_rad_s()
        c_true = rectified_coning(tru, dt)  # of the motion the platform really made
        gain_sq = circular_gain_sq(g, loop, f)
        rows.append([f, c_cmd, c_true, c_true + drift_z, gain_sq * c_true, -drift_z, (1 - gain_sq) * c_true])
        detail[f"{f:g} Hz"] = res.to_dict()
        if keep is None or f == 10.0:
            keep = (Simulation(g, ModelOptions(platform="driven")), a)
    header = [
        "frequency_hz",
        "commanded_coning_rad_s",
        "true_coning_rad_s",
        "indicated_coning_sim_rad_s",
        "indicated_coning_analytic_rad_s",
        "undetected_sim_rad_s",
        "undetected_analytic_rad_s",
    ]
    result = {"scenario": "coning", "gyro": g.name, "half_angle_rad": HALF_ANGLE_RAD, "loop": loop.name, "runs": detail}
    _common.write_outputs(out, "coning", result, header, rows, rrd, keep, quick=quick)
    deg = DEG_HR_PER_RAD_S
    result["table"] = report.table(
        ["Hz", "commanded", "true", "indicated sim", "indicated th", "undetected sim", "undetected th"],
        [[r[0]] + [x * deg for x in r[1:]] for r in rows],
        [".1f"] + [".4f"] * 6,
    ) + (
        f"\n(deg/hr; coning half-angle {HALF_ANGLE_RAD} rad about the spin axis, 25 Hz loop; true: the"
        " rectified coning of the simulated case motion)"
    )
    return result

"""Gimbal count and spacing: the twice-spin-frequency wobble, open loop and in the output.

Open loop: the rotor released with a 0.1 mrad tilt at the tuned speed; the 2N band of the case-
frame tilt (what is left after averaging over pi/N) relative to the slow precession, simulated
and from the exact linear model (docs/theory.md T-5). One gimbal, or two 180 deg apart, leave the
2N terms in; n >= 2 spaced by pi/n cancel them (sum exp(2i psi) = 0). Closed loop (25 Hz): mean
drift and the rms of the indicated-rate ripple under 0.1 rad/s about x.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import measure, report, theory
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions
from tdfg.motion import ConstantRate
from tdfg.scenarios import _common
from tdfg.sim import Simulation
from tdfg.units import DEG_HR_PER_RAD_S

VARIANTS = {
    "1 gimbal": (0.0,),
    "2 at 90 deg": (0.0, 90.0),
    "2 at 180 deg": (0.0, 180.0),
    "3 at 60 deg": (0.0, 60.0, 120.0),
    "3 at 120 deg": (0.0, 120.0, 240.0),
    "4 at 45 deg": (0.0, 45.0, 90.0, 135.0),
}
TILT_RAD = 1e-4


def band_ratio(t: np.ndarray, theta: np.ndarray, spin_rate_rad_s: float) -> float:
    """rms of the 2N band (tilt minus its pi/N boxcar average) over the mean slow amplitude."""
    dt = t[1] - t[0]
    w = max(1, int(round(math.pi / spin_rate_rad_s / dt)))
    slow = measure.boxcar(theta, w)
    fast = theta[w // 2 : w // 2 + len(slow)] - slow
    return float(np.sqrt(np.mean(np.abs(fast) ** 2)) / np.mean(np.abs(slow)))


def band_ratio_linear(model: theory.ShaftFrameModel, t: np.ndarray) -> float:
    comps = theory.linear_response(model, TILT_RAD, 0.0)
    th = np.sum([c.amplitude_rad * np.exp((c.decay_rate_per_s + 1j * c.frequency_rad_s) * t) for c in comps], axis=0)
    return band_ratio(t, th, model.spin_rate_rad_s)


def variant(base, degrees: tuple[float, ...], quick: bool, record: bool) -> dict:
    """One gimbal arrangement (a runner task): its table row (from the gimbal count on), its
    closed-loop result and, when `record`, the recorded arrays for the replay."""
    g = base.with_gimbal_count(len(degrees)).replace(
        gimbal={"hinge_angles_rad": tuple(math.radians(x) for x in degrees)}
    )
    n_t = theory.tuned_speed_averaged_rad_s(g)
    sim = Simulation(g)
    sim.reset(n_t, TILT_RAD)
    t, th = sim.record_tilt(0.02 if quick else 0.1, sample_every=5)
    wob_sim = band_ratio(t, th, n_t)
    wob_lin = band_ratio_linear(theory.shaft_frame_model(g, n_t), t)
    cl = ClosedLoop(g, loop_mod.loop_preset("25hz", g))
    res = cl.run(
        ConstantRate((0.1, 0.0, 0.0)),
        duration_s=0.01 if quick else 0.1,
        settle_s=0.02 if quick else None,
        record=True,
    )
    rec = res.arrays()
    keep = rec["time_s"] > res.settle_s
    ripple = np.sqrt(np.mean((rec["indicated_rate_rad_s"][keep] - rec["indicated_rate_rad_s"][keep].mean(0)) ** 2, 0))
    drift = res.stats.mean_drift_rad_s * DEG_HR_PER_RAD_S
    row = [
        len(degrees),
        wob_sim,
        wob_lin,
        20 * math.log10(max(wob_sim, 1e-300)),
        drift[0],
        drift[1],
        ripple[0],
        ripple[1],
    ]
    return {"row": row, "detail": res.to_dict(), "recording": rec if record else None}


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    from tdfg import runner as runner_mod

    base = gyro_mod.load_gyro(gyro_spec)
    tasks = [
        runner_mod.task(variant, cost=len(degrees), base=base, degrees=degrees, quick=quick, record=True)
        for label, degrees in VARIANTS.items()
    ]
    results = runner_mod.run(tasks, runner, "gimbal variants", progress=progress)
    rows, detail = [], {}
    replays = []
    for (label, degrees), res in zip(VARIANTS.items(), results):
        rows.append([label, *res["row"]])
        detail[label] = res["detail"]
        g1 = base.with_gimbal_count(len(degrees)).replace(
            gimbal={"hinge_angles_rad": tuple(math.radians(x) for x in degrees)}
        )
        replays.append((label, Simulation(g1, ModelOptions(platform="driven")), res["recording"]))
    header = [
        "variant",
        "gimbals",
        "wobble_2N_sim",
        "wobble_2N_linear",
        "wobble_2N_sim_dB",
        "drift_x_deg_hr",
        "drift_y_deg_hr",
        "ripple_x_rad_s",
        "ripple_y_rad_s",
    ]
    result = {"scenario": "gimbal_count", "gyro": base.name, "tilt_rad": TILT_RAD, "closed_loop_runs": detail}
    _common.write_outputs(out, "gimbal_count", result, header, rows, rrd, replays, quick=quick)
    result["table"] = report.table(
        ["variant", "n", "2N sim", "2N linear", "dB", "drift x", "drift y", "ripple x", "ripple y"],
        rows,
        ["", "d", ".3e", ".3e", ".1f", ".4f", ".4f", ".2e", ".2e"],
    ) + (
        "\n(2N: wobble band / slow tilt, open loop at tune; drift deg/hr and output ripple rad/s rms under "
        "0.1 rad/s about x, 25 Hz loop)"
    )
    return result

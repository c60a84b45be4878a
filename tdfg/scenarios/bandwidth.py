"""Rebalance-loop bandwidth: the report's 25 Hz and 50 Hz loops under the same angular vibration.

The vibration: rate 0.05 rad/s at 12 Hz about x, 0.05 rad/s at 30 Hz about y, 0.05 rad/s at 12 Hz
about z in phase with x. For each loop: the measured gain and phase at 12 Hz (x) and 30 Hz (y)
against the analytic sampled closed loop (tdfg.loop.closed_loop_response, the report's 3.2-8), the rms
rate-tracking error, and the mean drift (the x-z product rectifies through anisoinertia,
the report's 4.1-3). The wider loop tracks more of the motion (the report's Sec. 5.2).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import measure, report
from tdfg.model import ModelOptions
from tdfg.motion import AngularSine
from tdfg.scenarios import _common
from tdfg.sim import Simulation
from tdfg.units import DEG_HR_PER_RAD_S


def vibration():
    return AngularSine("x", 0.05, 12.0) + AngularSine("y", 0.05, 30.0) + AngularSine("z", 0.05, 12.0)


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    from tdfg import closedloop
    from tdfg import runner as runner_mod

    g = gyro_mod.load_gyro(gyro_spec)
    names = ("25hz", "50hz")
    tasks = [
        closedloop.task(
            g,
            loop_mod.loop_preset(name, g),
            vibration(),
            1 / 12 if quick else 0.5,
            output_rate_hz=5000.0,
            settle_s=0.02 if quick else None,
            record=True,
        )
        for name in names
    ]
    results = runner_mod.run(tasks, runner or runner_mod.Runner(jobs=1, progress=progress), "bandwidth")
    rows, detail, replays = [], {}, []
    for name, res in zip(names, results):
        loop = loop_mod.loop_preset(name, g)
        a = res.arrays()
        t = a["time_s"] - 0.5 / 5000.0
        sel = t > res.settle_s
        t, ind, tru = t[sel], a["indicated_rate_rad_s"][sel], a["true_rate_rad_s"][sel]
        row: list = [name]
        for k, f in ((0, 12.0), (1, 30.0)):
            w = 2 * math.pi * f
            g_sim = measure.phasor(t, ind[:, k], w) / measure.phasor(t, tru[:, k], w)
            g_th = loop_mod.closed_loop_response(g, loop, f)[k, k]
            row += [abs(g_sim), abs(g_th), math.degrees(np.angle(g_sim)), math.degrees(np.angle(g_th))]
        rms = np.sqrt(np.mean((ind - tru[:, :2]) ** 2, axis=0))
        drift = res.stats.mean_drift_rad_s * DEG_HR_PER_RAD_S
        row += [rms[0], rms[1], drift[0], drift[1]]
        rows.append(row)
        detail[name] = res.to_dict()
        replays.append((f"{name} loop", Simulation(g, ModelOptions(platform="driven")), a))
    header = [
        "loop",
        "gain_x12_sim",
        "gain_x12_analytic",
        "phase_x12_sim_deg",
        "phase_x12_analytic_deg",
        "gain_y30_sim",
        "gain_y30_analytic",
        "phase_y30_sim_deg",
        "phase_y30_analytic_deg",
        "rms_error_x_rad_s",
        "rms_error_y_rad_s",
        "drift_x_deg_hr",
        "drift_y_deg_hr",
    ]
    result = {"scenario": "bandwidth", "gyro": g.name, "motion": vibration().describe(), "runs": detail}
    _common.write_outputs(out, "bandwidth", result, header, rows, rrd, replays, quick=quick)
    result["table"] = report.table(
        [
            "loop",
            "|G| x 12Hz",
            "th",
            "phase",
            "th",
            "|G| y 30Hz",
            "th",
            "phase",
            "th",
            "rms x",
            "rms y",
            "drift x",
            "drift y",
        ],
        rows,
        ["", ".4f", ".4f", ".2f", ".2f", ".4f", ".4f", ".2f", ".2f", ".2e", ".2e", ".4f", ".4f"],
    ) + ("\n(gain and phase of indicated vs true rate, sim and theory; rms tracking error rad/s; drift deg/hr)")
    return result

"""Tuning sweep: spin speed around the tuned speed, open loop and closed loop.

Open loop: the free rotor's precession rate -K/H (K = k - J N^2, the report's 2.2-6) crosses zero at the
tuned speed. Closed loop (25 Hz): under a constant case rate W about x, the detuning spring K
(the report's 4.3-1) makes a cross-axis drift on y, -r (K/kd) W / (1 + (K/kd)^2), with kd the loop's DC
gain and r = H_c(N)/H_c(N_t) the scale-factor change of the off-speed rotor; it vanishes at tune.
"""

from __future__ import annotations

from pathlib import Path

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import report, theory
from tdfg.model import ModelOptions
from tdfg.motion import ConstantRate
from tdfg.scenarios import _common
from tdfg.sim import Simulation
from tdfg.units import DEG_HR_PER_RAD_S

RATE_RAD_S = 0.1


def detuning_drift_rad_s(g, loop, spin_rate_rad_s: float, rate_rad_s: float) -> tuple[float, float]:
    """Closed-form steady drift (x, y) under a constant rate about x (docstring above)."""
    k = theory.spring_rate_n_m_per_rad(g, spin_rate_rad_s)
    kd = float(loop.fd(0.0))
    r = theory.scale_factor_n_m_s(g, spin_rate_rad_s) / theory.scale_factor_n_m_s(g)
    q = k / kd
    return (r / (1 + q * q) - 1) * rate_rad_s, -r * q / (1 + q * q) * rate_rad_s


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    from tdfg import closedloop, tuning
    from tdfg import runner as runner_mod

    g = gyro_mod.load_gyro(gyro_spec)
    fractions = (0.9, 1.0, 1.1) if quick else (0.9, 0.95, 0.98, 1.0, 1.02, 1.05, 1.1)
    options = ModelOptions()
    open_tasks = tuning.sweep_tasks(g, options, fractions, duration_s=0.02 if quick else 0.2)
    spins = [dict(t.inputs)["spin_rate_rad_s"] for t in open_tasks]
    loop = loop_mod.loop_preset("25hz", g)
    motion = ConstantRate((RATE_RAD_S, 0.0, 0.0))
    duration = 0.01 if quick else 0.1
    closed_tasks = [
        closedloop.task(g, loop, motion, duration, settle_s=0.02 if quick else None, spin_rate_rad_s=n) for n in spins
    ]
    # the replay: the most detuned closed-loop run, recorded
    replay_task = closedloop.task(g, loop, motion, duration, settle_s=0.0, spin_rate_rad_s=spins[0], record=True)
    tasks = open_tasks + closed_tasks + [replay_task]
    results = runner_mod.run(tasks, runner, "tuning sweep", progress=progress)
    k = len(fractions)
    open_loop = tuning.sweep_result(g, options, spins, results[:k])
    closed, worst = results[k : 2 * k], results[-1]
    rows, runs = [], []
    for n, p_sim, p_th, res in zip(
        open_loop.spin_rates_rad_s, open_loop.precession_simulated_rad_s, open_loop.precession_analytic_rad_s, closed
    ):
        drift = res.stats.mean_drift_rad_s
        dx, dy = detuning_drift_rad_s(g, loop, n, RATE_RAD_S)
        rows.append(
            [
                n,
                p_sim,
                p_th,
                drift[0] * DEG_HR_PER_RAD_S,
                dx * DEG_HR_PER_RAD_S,
                drift[1] * DEG_HR_PER_RAD_S,
                dy * DEG_HR_PER_RAD_S,
            ]
        )
        runs.append(res.to_dict())
    header = [
        "spin_rad_s",
        "precession_sim_rad_s",
        "precession_analytic_rad_s",
        "drift_x_sim_deg_hr",
        "drift_x_analytic_deg_hr",
        "drift_y_sim_deg_hr",
        "drift_y_analytic_deg_hr",
    ]
    result = {
        "scenario": "tuning_sweep",
        "gyro": g.name,
        "case_rate_rad_s": [RATE_RAD_S, 0.0, 0.0],
        "tuned_speed_analytic_rad_s": open_loop.tuned_speed_analytic_rad_s,
        "tuned_speed_simulated_rad_s": open_loop.tuned_speed_simulated_rad_s,
        "closed_loop_runs": runs,
    }
    _common.write_outputs(
        out,
        "tuning_sweep",
        result,
        header,
        rows,
        rrd,
        (Simulation(g, ModelOptions(platform="driven")), worst.arrays()),
        quick=quick,
    )
    result["table"] = (
        report.table(
            ["spin rad/s", "precess sim", "precess th", "drift x sim", "x th", "drift y sim", "y th"],
            rows,
            [".2f", ".4e", ".4e", ".4f", ".4f", ".4f", ".4f"],
        )
        + f"\n(drift in deg/hr under {RATE_RAD_S} rad/s about x; tuned speed: simulated "
        f"{open_loop.tuned_speed_simulated_rad_s:.3f}, analytic "
        f"{open_loop.tuned_speed_analytic_rad_s:.3f} rad/s)"
    )
    return result

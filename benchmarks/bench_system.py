"""The multibody strapdown system against its spectral prediction, and its cost.

For each loop (25 Hz, 50 Hz): one 1.2 s period of the ch46c environment (seed 0) drives the
two-gyro system (tdfg.system.simulate_system); the simulated sensor drift, system drift and processed
specific-force error (totals per block and axis) are compared with the spectral prediction for the
same realisation's lines (tdfg.system.predict_lines) and with the ensemble prediction
(tdfg.sepp.predict_environment, the peaks as lines, as tdfg sepp) within the spread of the line
prediction over seeds (system level: 3 sd of
the system rows over SEEDS realisations). Wall time per simulated second of the two-gyro system is
given as a ratio to raw ``mujoco.mj_step(m, d, nstep=N)`` of the same two models, and the work
around the multibody runs (spectral and line predictions, the realisation, model building and the
strapdown computation) as a share of them. First, the sensor-level error a partial last computer
update left (system.check_whole_updates now refuses such periods).

Run: PYTHONPATH=. python benchmarks/bench_system.py [--period S] [--seeds N]
"""

from __future__ import annotations

import argparse
import math
import time

import mujoco
import numpy as np

from tdfg import environment, sepp, units
from tdfg import system as sy
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions


def raw_step_s_per_sim_s(system: sepp.System, seconds: float = 0.2) -> float:
    total = 0.0
    for mg in system.gyros:
        cl = ClosedLoop(mg.gyro, mg.loop, ModelOptions(platform="driven"))
        m, d = cl.sim.model, cl.sim.data
        cl.sim.reset(mg.gyro.spin_rate())
        n = int(round(seconds / m.opt.timestep))
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, nstep=n)
        total += (time.perf_counter() - t0) / seconds
    return total


def partial_update_error(env, system: sepp.System, period_s: float = 1.0, seed: int = 0) -> np.ndarray:
    """Sensor-level mean rate error (vehicle axes, rad/s) that dropping the sub-intervals of a
    partial last update leaves, for the linear rate response of the gyros to one period of env:
    the oscillating error (G - 1) W summed over the whole updates only (the former simulate), minus
    its sum over the whole period (zero but for the realisation's lines at 0 Hz)."""
    cp = system.computer
    t = cp.sub_interval_s
    n = int(round(period_s / t))
    n_use = n - n % cp.samples
    real = env.realise(
        n * t, 1.0 / t, seed, max_frequency_hz=0.45 * system.gyros[0].loop.sample_rate_hz / (2 * math.pi)
    )
    w = 2 * math.pi * real.frequency_hz
    keep = w > 0
    w, u = w[keep], real.phasors[keep]
    tr = sepp.vehicle_transfers(system, w)
    q = sum(tr.values()).copy()
    q[:, :, :3] -= np.eye(3)
    err = np.einsum("lij,lj->li", q, u)  # (L, 3) error-rate phasors
    g = (np.exp(1j * w * t) - 1) / (1j * w)
    tt = t * np.arange(n)
    inc = np.real(np.exp(1j * np.outer(tt, w)) @ (err * g[:, None]))  # (n, 3) per sub-interval
    return inc[n - n_use :].sum(axis=0) / (n_use * t) - inc.sum(axis=0) / (n * t)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--period", type=float, default=1.2)
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    env = environment.load_environment("ch46c")
    print("partial last update (the former simulate on 1 s: 4998 of 5000 sub-intervals), linear response:")
    print("sensor-level mean rate error it leaves (deg/hr), x y z")
    for loop in ("25hz", "50hz"):
        e = partial_update_error(env, sy.load_system("sdg1", loop_override=loop)) * units.DEG_HR_PER_RAD_S
        print(f"  {loop}: {e[0]:8.4f} {e[1]:8.4f} {e[2]:8.4f}")
    for loop in ("25hz", "50hz"):
        t0 = time.monotonic()
        system = sy.load_system("sdg1", loop_override=loop)
        ens = sy.totals(sepp.predict_environment(system, env))  # as tdfg sepp: the peaks as lines
        t_ens = time.monotonic() - t0
        t0 = time.monotonic()
        real = sy.realise(env, args.period, args.seed, system)
        t_real = time.monotonic() - t0
        t0 = time.monotonic()
        lines = sy.totals(sy.predict_lines(system, real.motion()))
        t_lines = time.monotonic() - t0
        spread = []
        for s in range(100, 100 + args.seeds):
            r = sy.realise(env, args.period, s, system)
            w = 2 * np.pi * r.frequency_hz
            att, acc = sepp.system_level(system, environment.Spectrum.of_lines(w, r.phasors))
            spread.append(np.concatenate([sum(att.values()), sum(acc.values())]))
        sd = np.std(spread, axis=0)
        run = sy.simulate_system(system, real, progress=False)
        raw = raw_step_s_per_sim_s(system)
        dt = ModelOptions.timestep_s  # the step sy.simulate_system ran at (its default)
        per_s = run.wall_s / (run.steps * dt / len(system.gyros))
        print(f"\n{loop}: one {run.duration_s:g} s period, seed {args.seed}; faults: {list(run.faults) or 'none'}")
        print(
            f"wall {run.wall_s:.1f} s for {run.steps} physics steps ({run.steps * dt:.2f} gyro-seconds at {dt:g} s): "
            f"{per_s:.1f} s per simulated system second; raw mj_step of the two models {raw:.2f} s per "
            f"simulated second: ratio {per_s / raw:.2f}; line prediction {t_lines:.1f} s"
        )
        around = t_ens + t_real + t_lines + run.wall_s - run.multibody_s
        print(
            f"work around the multibody runs (the path of sepp --simulate): ensemble prediction {t_ens:.2f} s, "
            f"realisation {t_real:.2f} s, line prediction {t_lines:.2f} s, simulate outside its runs "
            f"{run.wall_s - run.multibody_s:.2f} s; {around:.2f} s against {run.multibody_s:.1f} s of runs: "
            f"{100 * around / run.multibody_s:.1f} %"
        )
        print(f"{'block':14}{'axis':>5}{'simulated':>11}{'lines':>11}{'sim/lines':>10}{'ensemble':>11}{'3 sd':>9}")
        for bi, (b, _unit, f) in enumerate(
            (
                ("sensor_drift", "deg/hr", units.DEG_HR_PER_RAD_S),
                ("system_drift", "deg/hr", units.DEG_HR_PER_RAD_S),
                ("system_accel", "ug", units.UG_PER_M_S2),
            )
        ):
            for k in range(3):
                s_, l_, e_ = run.as_dict()[b][k] * f, lines[b][k] * f, ens[b][k] * f
                band = f"{3 * sd[(bi - 1) * 3 + k] * f:9.4f}" if bi else f"{'':>9}"
                print(f"{b if k == 0 else '':14}{'xyz'[k]:>5}{s_:11.4f}{l_:11.4f}{s_ / l_:10.4f}{e_:11.4f}{band}")


if __name__ == "__main__":
    main()

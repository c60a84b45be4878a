"""An environment estimated from a recording, and the multibody system driven by that recording.

A synthetic recording: one period (--period s, 5 kHz) of a Gaussian realisation of the ch46c preset
without its lever arm (seed --seed). `tdfg.estimate` turns it into a CSD (Welch, --segment samples,
Hann, half overlap; lines kept as lines); the SEPP totals per block and axis from the estimate,
with their propagated standard deviation (tdfg.estimate.functional_sd, asymmetry by the delta
method, rows taken as independent), are set beside the truth's SEPP totals and beside the
multibody system (tdfg.system.simulate_system) driven by the recording itself (tdfg.estimate.realisation_of:
the recording as one period of a periodic motion). The system is sdg1, 25 Hz loop.

Run: PYTHONPATH=. nice python benchmarks/bench_recording.py [--period 6] [--segment 4096]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time

import numpy as np

from tdfg import calibrate as cal
from tdfg import environment
from tdfg import estimate as est_mod
from tdfg import system as sy
from tdfg.units import DEG_HR_PER_RAD_S, UG_PER_M_S2

BLOCKS = (
    ("sensor", "sensor_drift", DEG_HR_PER_RAD_S, "deg/hr"),
    ("system", "system_drift", DEG_HR_PER_RAD_S, "deg/hr"),
    ("accel", "system_accel", UG_PER_M_S2, "ug"),
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--period", type=float, default=6.0)
    ap.add_argument("--segment", type=int, default=4096)
    ap.add_argument("--seed", type=int, default=2)
    args = ap.parse_args()
    truth = dataclasses.replace(environment.load_environment("ch46c"), lever_arm_m=(0.0, 0.0, 0.0))
    system = sy.load_system("sdg1", loop_override="25hz")
    f_max = 0.9 * 0.5 * system.gyros[0].loop.sample_rate_hz / (2 * math.pi)
    real = truth.realise(args.period, 5000.0, args.seed, gaussian=True, max_frequency_hz=f_max)
    rec = est_mod.recording_from_realisation(real)
    est = est_mod.estimate(rec, segment=args.segment, max_frequency_hz=f_max)
    print(
        f"recording {args.period:g} s at 5 kHz (seed {args.seed}); Welch {args.segment} samples, "
        f"{est.dof:.1f} degrees of freedom, df {est.df_hz:.3f} Hz; lines at "
        + ", ".join(f"{f:.2f}" for f, _ in est.lines)
        + " Hz (line dof "
        + ", ".join(f"{d:.1f}" for d in est.line_dof)
        + ")"
    )
    x, s, is_line = est.nodes()
    nm = cal.node_map(system, cal.Support(x, np.ones(len(x), bool), is_line))
    got = cal.evaluate(nm, s)
    grid = truth.grid_rad_s()
    tr = cal.apply_map(cal.grid_map(system, grid), truth.csd_hz(grid / (2 * math.pi)) / (2 * math.pi))

    def total(vals, block, ax):
        out = 0.0
        for (b, m, a), v in vals.items():
            if b == block and a == ax:
                sign = 1.0
                if m == cal.ASYMMETRY:  # the project's sign: drift_x = -(a/2)<|M_y|>/H_c (case axes)
                    mg = next(g for g in system.gyros if ax in g.supplies)
                    c, sg = mg.case_axis(ax)
                    sign = -sg if c == 0 else sg
                out += sign * v
        return out

    def total_sd(block, ax):
        coef = sum(c for (b, _, a), c in nm.coef.items() if b == block and a == ax)
        var = est_mod.functional_sd(est, coef) ** 2
        if block == "sensor":
            c = nm.variance[ax]
            v = float(np.real(np.sum(c * s)))
            var += (nm.asymmetry_gain[ax] * est_mod.functional_sd(est, c) / (2 * math.sqrt(v))) ** 2
        return math.sqrt(var)

    t0 = time.monotonic()
    run = sy.simulate_system(system, est_mod.realisation_of(rec, f_max), progress=False)
    wall = time.monotonic() - t0
    sim = run.as_dict()
    print(f"multibody: {run.duration_s:g} s of the recording, {wall:.0f} s wall, faults: {list(run.faults) or 'none'}")
    print(f"{'block':<14}{'axis':>5}{'simulated':>12}{'estimate':>12}{'+- sd':>9}{'truth':>10}{'(sim-est)/sd':>14}")
    for block, key, unit, name in BLOCKS:
        for ax in range(3):
            e_, sd_, t_ = total(got, block, ax) * unit, total_sd(block, ax) * unit, total(tr, block, ax) * unit
            m_ = sim[key][ax] * unit
            print(
                f"{block + ' ' + name:<14}{'xyz'[ax]:>5}{m_:12.4f}{e_:12.4f}{sd_:9.4f}{t_:10.4f}{(m_ - e_) / sd_:14.2f}"
            )


if __name__ == "__main__":
    main()

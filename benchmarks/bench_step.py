"""Cost of the open-loop tuning run vs raw stepping, per simulated second, n = 1 and 3 gimbals.

Prints wall seconds per simulated second for raw ``mujoco.mj_step(m, d, nstep=N)`` on the same
model (the speed limit on this CPU) and for Simulation.record_tilt (stepping plus tilt sampling
every 10 steps), and their ratio. Best of `--repeat` runs.
"""

from __future__ import annotations

import argparse
import platform
import time

import mujoco

from tdfg import gyro as gyro_mod
from tdfg.model import ModelOptions
from tdfg.sim import Simulation


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--duration", type=float, default=0.5, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    opts = ModelOptions()
    print(
        f"# mujoco {mujoco.__version__}, {platform.processor() or platform.machine()}, "
        f"dt = {opts.timestep_s:g} s, {opts.integrator}, {a.duration:g} s simulated, best of {a.repeat}"
    )
    print(f"{'gimbals':>7} {'raw s/s':>9} {'us/step':>8} {'record_tilt s/s':>16} {'ratio':>6}")
    for n in (1, 3):
        sim = Simulation(gyro_mod.load_gyro("sdg1").with_gimbal_count(n), opts)
        nstep = int(round(a.duration / opts.timestep_s))

        def raw():
            sim.reset(628.0, 1e-4)
            mujoco.mj_step(sim.model, sim.data, nstep=nstep)

        def recorded():
            sim.reset(628.0, 1e-4)
            sim.record_tilt(a.duration)

        t_raw, t_rec = best(raw, a.repeat), best(recorded, a.repeat)
        print(
            f"{n:7d} {t_raw / a.duration:9.3f} {1e6 * t_raw / nstep:8.2f} {t_rec / a.duration:16.3f} "
            f"{t_rec / t_raw:6.3f}"
        )


if __name__ == "__main__":
    main()

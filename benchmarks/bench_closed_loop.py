"""Closed-loop cost per simulated second vs raw stepping of the same model.

The closed loop includes the pickoff, the discrete controller, the torquer (asymmetry, saturation,
reaction on the case), the platform driver following a motion, and the truth and drift
statistics. Raw: ``mujoco.mj_step(m, d, nstep=N)`` on the same compiled model (driven platform),
continued open loop from the state the closed-loop run ended in, so that both step a moving
platform (a platform at rest steps about 20 % cheaper).

``--clock cpu`` times with the process's CPU time instead of the wall clock: on a shared machine
the CPU time of this single-threaded process is what its cost is, and other processes' load does
not enter it (the ratio is then CPU seconds of the closed loop over CPU seconds of raw stepping).
"""

from __future__ import annotations

import argparse
import time

import mujoco

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg.closedloop import ClosedLoop
from tdfg.motion import AngularSine, ConstantRate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall", help="wall clock or process CPU time")
    a = ap.parse_args()
    clock = time.perf_counter if a.clock == "wall" else time.process_time
    g = gyro_mod.load_gyro("sdg1")
    print(
        f"# mujoco {mujoco.__version__}, SDG-1 3 gimbals, {a.duration:g} s simulated, "
        f"best of {a.repeat}, {a.clock} clock"
    )
    print(f"{'loop':>5} {'motion':>24} {'raw s/s':>8} {'closed s/s':>10} {'ratio':>6}")
    for name in ("25hz", "50hz"):
        cl = ClosedLoop(g, loop_mod.loop_preset(name, g))
        m, d = cl.sim.model, cl.sim.data
        nstep = int(round(a.duration / m.opt.timestep))
        for label, motion in (
            ("constant 0.1 rad/s x", ConstantRate((0.1, 0.0, 0.0))),
            ("sine 0.05 rad/s 20 Hz y", AngularSine("y", 0.05, 20.0)),
        ):
            raw, closed = [], []
            for _ in range(a.repeat):
                t0 = clock()
                cl.run(motion, duration_s=a.duration, settle_s=0.0)
                closed.append(clock() - t0)
                d.xfrc_applied[:] = 0.0
                d.qfrc_applied[:] = 0.0
                t0 = clock()
                mujoco.mj_step(m, d, nstep=nstep)
                raw.append(clock() - t0)
            r, c = min(raw), min(closed)
            print(f"{name:>5} {label:>24} {r / a.duration:8.3f} {c / a.duration:10.3f} {c / r:6.3f}")


if __name__ == "__main__":
    main()

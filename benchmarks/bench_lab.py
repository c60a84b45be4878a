"""The lab's cost per test against raw stepping of the same model.

Each test's runs go through the runner (``--jobs``, default 2, no store); its wall time is set
beside the simulated seconds of its runs (settle + window) and the wall time that raw
``mujoco.mj_step(m, d, nstep=N)`` takes for as many physics steps on the same compiled model (the
gyro on the station's driven platform, measured here once per second simulated). Ratio: the
test's wall time x jobs / raw time, the overhead of the loop, the analysis and the processes.

`--resume` then kills nothing but reruns the whole lab on the store written by a first pass
and reports the time of the second pass (every run stored: the analysis alone).
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time

import mujoco

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import runner as runner_mod
from tdfg.closedloop import ClosedLoop
from tdfg.lab import station as st
from tdfg.lab import suite


def _simulated_s(tasks) -> float:
    return sum(t.cost for t in tasks)


def raw_seconds_per_simulated_second(gyro, loop, station) -> float:
    cl = ClosedLoop(gyro, loop, station.options())
    cl.run(st.held(station, st.position("up", x="E", z="U")), 0.01, settle_s=0.0)
    m, d = cl.sim.model, cl.sim.data
    nstep = int(round(1.0 / m.opt.timestep))
    best = float("inf")
    for _ in range(2):
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, nstep=nstep)
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--gyro", default="sdg1")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    g = gyro_mod.load_gyro(a.gyro)
    loop = loop_mod.loop_preset("25hz", g)
    station = st.Station(window_s=0.05 if a.quick else 0.1)
    raw = raw_seconds_per_simulated_second(g, loop, station)
    print(f"# mujoco {mujoco.__version__}, {g.name} {g.gimbal.count} gimbals, 25 Hz loop, --jobs {a.jobs}")
    print(f"# raw mj_step: {raw:.3f} s wall per simulated second (driven platform)")
    print(f"{'test':>14} {'runs':>5} {'sim s':>7} {'wall s':>7} {'raw s':>7} {'ratio':>6}")
    store = tempfile.mkdtemp(prefix="tdfg_bench_lab_")
    total = 0.0
    try:
        with runner_mod.Runner(jobs=a.jobs, cache=store, progress=False) as r:
            for name in suite.names():
                tasks = suite.TESTS[name].tasks(g, loop, station, a.quick)
                sim_s = _simulated_s(tasks)
                if not tasks:
                    print(f"{name:>14} {0:5d}  (no runs for this gyro)")
                    continue
                t0 = time.perf_counter()
                suite.run(g, loop, station, [name], quick=a.quick, runner=r)
                wall = time.perf_counter() - t0
                total += wall
                print(
                    f"{name:>14} {len(tasks):5d} {sim_s:7.2f} {wall:7.1f} {raw * sim_s:7.1f} "
                    f"{wall * a.jobs / (raw * sim_s):6.2f}"
                )
            t0 = time.perf_counter()
            suite.run(g, loop, station, quick=a.quick, runner=r)
            again = time.perf_counter() - t0
        print(f"{'all':>14} {'':>5} {'':>7} {total:7.1f}")
        print(f"# the whole lab again from its store (resumed, nothing computed): {again:.1f} s")
    finally:
        shutil.rmtree(store, ignore_errors=True)


if __name__ == "__main__":
    main()

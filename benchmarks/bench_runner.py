"""The runner: speed-up of `tdfg terms` and of a scenario on 2 processes against 1, the runner's
overhead per task, Ray against local processes, and simulated seconds per wall second of the
3-gimbal gyro at two time steps. All in one run, so that the ratios share the machine's state.

python benchmarks/bench_runner.py [--full] [--no-ray] [--scenario NAME] [--skip-terms]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from tdfg import closedloop, runner, scenarios
from tdfg import crosscheck as cc
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg.model import ModelOptions
from tdfg.motion import ConstantRate


def timed(fn) -> tuple[float, object]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def terms(r: runner.Runner, quick: bool):
    return [(x.simulated_rad_s, x.analytic_rad_s) for x in cc.cross_check(quick=quick, runner=r)]


SCENARIO = "tuning_sweep"


def scenario(r: runner.Runner, quick: bool):
    with tempfile.TemporaryDirectory() as d:
        return scenarios.load(SCENARIO).run(Path(d), rrd=None, quick=quick, runner=r)["rows"]


def ref_wall_bound(task_s: list[float], wall: float) -> float:
    """Speed-up on 2 workers of the serial run's tasks, longest first onto the less loaded worker
    (what the runner does), from their serial wall times: the bound the task list allows."""
    loads = [0.0, 0.0]
    for t in sorted(task_s, reverse=True):
        loads[loads.index(min(loads))] += t
    return wall / (max(loads) + wall - sum(task_s))


def overhead(make, n: int = 200) -> tuple[float, float]:
    """(start-up s, s per no-op task) of a runner: a first map of one task per worker (starts
    them), then n tasks."""
    tasks = [runner.task(runner.echo, value=i) for i in range(n)]
    with make() as r:
        start, _ = timed(lambda: r.map([runner.task(runner.echo, value=-1, seconds=0.2 * i) for i in range(r.jobs)]))
        start -= 0.2 * (r.jobs - 1)
        wall, out = timed(lambda: r.map(tasks))
    assert out == list(range(n))
    return start, wall / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--full", action="store_true", help="full-length runs (default: --quick ones)")
    ap.add_argument("--no-ray", action="store_true")
    ap.add_argument("--scenario", default=SCENARIO, help=f"the scenario timed (default {SCENARIO})")
    ap.add_argument("--skip-terms", action="store_true")
    a = ap.parse_args()
    globals()["SCENARIO"] = a.scenario
    quick = not a.full
    print(f"# {'full' if a.full else 'quick'} runs; wall seconds including worker start-up; one run each")
    print(f"{'work':28} {'backend':14} {'wall s':>8} {'speed-up':>9}")
    backends: list[tuple[str, object]] = [
        ("1 process", lambda: runner.Runner(jobs=1)),
        ("2 processes", lambda: runner.Runner(jobs=2)),
    ]
    if not a.no_ray:
        backends.append(("ray, 2 cpus", lambda: runner.Runner(jobs=2, cluster="ray")))
    print(f"# load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    works = [("tdfg terms", terms)] * (not a.skip_terms) + [(f"scenario {a.scenario}", scenario)]
    for label, work in works:
        ref_wall = ref = None
        for name, make in backends:
            with make() as r:
                wall, out = timed(lambda: work(r, quick))
                bound = ref_wall_bound(r.total.task_s, wall) if ref is None else None
            if ref is None:
                ref_wall, ref = wall, out
            assert out == ref, f"{name}: results differ from the serial run"
            print(f"{label:28} {name:14} {wall:8.1f} {ref_wall / wall:9.2f}", flush=True)
            if bound is not None:
                print(f"{label:28} {'(2, bound)':14} {'':8} {bound:9.2f}", flush=True)
    print("\n# runner overhead: start-up (first map) and per no-op task (200 tasks)")
    print(f"{'backend':14} {'start-up s':>10} {'ms per task':>12}")
    for name, make in backends:
        start, per = overhead(make)
        print(f"{name:14} {start:10.2f} {1e3 * per:12.3f}", flush=True)
    print(f"# load average after: {os.getloadavg()[0]:.2f}")
    print("\n# simulated s per wall s, SDG-1 3 gimbals, closed loop 25 Hz, 0.1 rad/s about x, 0.5 s")
    g = gyro_mod.load_gyro("sdg1")
    loop = loop_mod.loop_preset("25hz", g)
    for dt in (1e-5, 2e-5):
        cl = closedloop.ClosedLoop(g, loop, ModelOptions(platform="driven", timestep_s=dt))
        best = min(timed(lambda: cl.run(ConstantRate((0.1, 0, 0)), 0.5, settle_s=0.0))[0] for _ in range(2))
        print(f"dt {dt:.0e} s: {0.5 / best:6.3f} simulated s per wall s", flush=True)


if __name__ == "__main__":
    main()

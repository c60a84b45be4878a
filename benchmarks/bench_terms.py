"""What `tdfg terms --jobs N` spends its time on, with the result store off.

Serial pass (Runner(jobs=1)): each distinct run's wall time and its submission cost (the task
order a parallel runner uses, largest first), the time outside the runs (planning the runs,
assembling the checks). From those: the makespan of the submission order on 2 workers (greedy,
each task to the first free worker) against the bound max(sum / 2, largest task), i.e. the
speed-up the task list allows. Parallel pass (Runner(jobs=2)): the measured wall and speed-up,
start-up of the spawned workers included. On a machine shared with other work the parallel figure
is only as good as the two cores are free (the load average is printed).

Run: PYTHONPATH=. nice -n 10 python benchmarks/bench_terms.py [--quick] [--jobs 2]
"""

from __future__ import annotations

import argparse
import heapq
import os
import time

from tdfg import crosscheck
from tdfg import gyro as gyro_mod
from tdfg import runner as runner_mod


def makespan(times: list[float], workers: int) -> float:
    """Greedy list schedule in the given order: each task to the worker free first."""
    free = [0.0] * workers
    for t in times:
        heapq.heapreplace(free, free[0] + t)
    return max(free)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--serial-only", action="store_true")
    ap.add_argument("--timeline-only", type=float, metavar="SERIAL_S", help="only the timed pool, against SERIAL_S")
    args = ap.parse_args()
    if args.timeline_only:
        timeline([], args.jobs, args.timeline_only)
        return
    g = gyro_mod.load_gyro("sdg1")
    print(f"# load average before: {os.getloadavg()[0]:.2f}")
    t0 = time.monotonic()
    with runner_mod.Runner(jobs=1) as r:
        orig_map = r.map
        stats: list = []

        def recording_map(tasks, label="runs"):
            out = orig_map(tasks, label)
            order = sorted(range(len(tasks)), key=lambda i: -tasks[i].cost)
            stats.append([(tasks[i].cost, r.last.task_s[k], tasks[i].name) for k, i in enumerate(order)])
            return out

        r.map = recording_map  # type: ignore[method-assign]
        crosscheck.cross_check(g, quick=args.quick, runner=r)
    serial = time.monotonic() - t0
    tasks = [t for s in stats for t in s]
    times = [t for _, t, _ in tasks]
    run_s = sum(times)
    print(
        f"serial: {serial:.1f} s wall, {len(tasks)} runs taking {run_s:.1f} s, outside the runs {serial - run_s:.1f} s"
    )
    print(f"{'cost (submission key)':>22}{'run s':>8}")
    for c, t, _ in tasks:
        print(f"{c:22.3g}{t:8.2f}")
    w = args.jobs
    sub = makespan(times, w) + (serial - run_s)
    best = max(run_s / w, max(times)) + (serial - run_s)
    lpt = makespan(sorted(times, reverse=True), w) + (serial - run_s)
    print(
        f"{w} workers, from the serial times: submission order {sub:.1f} s (x{serial / sub:.2f}), "
        f"longest first by time {lpt:.1f} s (x{serial / lpt:.2f}), bound {best:.1f} s (x{serial / best:.2f})"
    )
    if args.serial_only:
        return
    print(f"# load average before the parallel pass: {os.getloadavg()[0]:.2f}")
    t0 = time.monotonic()
    with runner_mod.Runner(jobs=w) as r:
        crosscheck.cross_check(g, quick=args.quick, runner=r)
    par = time.monotonic() - t0
    print(f"jobs {w} (tdfg.runner): {par:.1f} s wall, speed-up x{serial / par:.2f}")
    timeline(stats, w, serial)


def timed_call(t: runner_mod.Task) -> tuple[int, float, float]:
    """Run t in a worker: (pid, start, end) on the shared monotonic clock."""
    start = time.monotonic()
    t()
    return os.getpid(), start, time.monotonic()


def timeline(stats: list, workers: int, serial: float) -> None:
    """The same tasks through a spawned pool of the runner's kind, timed in the workers: the
    start-up before each worker's first task, its busy time, and the idle tail at the end."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    g = gyro_mod.load_gyro("sdg1")
    needed = crosscheck._KeysNeeded()
    for c in crosscheck.CHECKS:
        crosscheck.run_check(c, g, False, needed)
    runs = crosscheck.Runs()
    keys = list(dict.fromkeys(needed.keys))
    tasks = sorted((runs.task(k) for k in keys), key=lambda t: -t.cost)
    t0 = time.monotonic()
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context(runner_mod.START_METHOD)) as pool:
        out = [f.result() for f in [pool.submit(timed_call, t) for t in tasks]]
    wall = time.monotonic() - t0
    per: dict[int, list] = {}
    for pid, a, b in out:
        per.setdefault(pid, []).append((a - t0, b - t0))
    print(f"timeline ({len(tasks)} tasks, {workers} spawned workers): {wall:.1f} s wall, x{serial / wall:.2f}")
    print(f"{'worker':>8}{'first start s':>15}{'tasks':>7}{'busy s':>9}{'last end s':>12}")
    for pid, spans in per.items():
        busy = sum(b - a for a, b in spans)
        print(f"{pid:8d}{min(a for a, _ in spans):15.2f}{len(spans):7d}{busy:9.1f}{max(b for _, b in spans):12.1f}")


if __name__ == "__main__":
    main()

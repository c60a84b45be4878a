"""The runner: results in submission order and bit for bit the serial ones, on local processes and
on a real local Ray cluster; a result store that resumes a killed sweep and reruns only what an
input change touches."""

import dataclasses
import math
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tdfg import closedloop, runner
from tdfg import loop as loop_mod
from tdfg.motion import AngularSine
from tdfg.runner import Runner, task

ROOT = Path(__file__).resolve().parents[1]


def _echo_tasks(n, seconds=0.0):
    # later tasks sleep less, so that they finish first on parallel workers
    return [task(runner.echo, value=(i, float(i) / 3), seconds=seconds * (n - i)) for i in range(n)]


def test_parallel_results_come_back_in_submission_order():
    tasks = _echo_tasks(6, seconds=0.05)
    with Runner(jobs=2) as r:
        assert r.map(tasks) == [(i, float(i) / 3) for i in range(6)]
        assert r.last.computed == 6 and r.last.cached == 0


def test_a_closed_loop_run_on_workers_is_bit_for_bit_the_serial_one(sdg1):
    t, fit = _small_run(sdg1), _fit_task()
    with Runner(jobs=2) as r:
        par = r.map([t, t, fit])  # equal tasks run once
        assert r.last.computed == 2
    assert _bits(par[0]) == _bits(t()) and par[0] is par[1]
    assert par[2][0].tobytes() == fit()[0].tobytes()


def _small_run(g, amp=0.05):
    return closedloop.task(g, loop_mod.loop_preset("25hz", g), AngularSine("y", amp, 20.0), 0.005, settle_s=0.0)


def _bits(res):
    s = res.stats
    return s.indicated_rad.tobytes() + s.true_rad.tobytes() + s.mean_drift_rad_s.tobytes()


def test_keys_are_canonical_and_exact(sdg1):
    a = task(runner.echo, value={"x": 0.1, "g": sdg1, "v": np.arange(3.0)})
    b = task(runner.echo, value={"v": np.arange(3.0), "g": dataclasses.replace(sdg1), "x": 0.1})
    assert a.key == b.key  # equal inputs, built differently
    c = task(runner.echo, value={"x": np.nextafter(0.1, 1.0), "g": sdg1, "v": np.arange(3.0)})
    assert c.key != a.key  # one ulp apart
    assert task(runner.echo, value=1).key != task(runner.echo, value=1.0).key
    assert task(runner.echo, value=1).key != task(runner.task, value=1).key  # the function is an input
    with pytest.raises(runner.RunnerError, match="module-level"):
        task(lambda: 1)


def test_store_reruns_only_what_changed(tmp_path, monkeypatch):
    tasks = _echo_tasks(4)
    with Runner(jobs=1, cache=tmp_path) as r:
        first = r.map(tasks)
        assert (r.last.cached, r.last.computed) == (0, 4) and len(runner.Cache(tmp_path)) == 4
        assert r.map(tasks) == first and (r.last.cached, r.last.computed) == (4, 0)
        changed = tasks[:2] + [task(runner.echo, value="new")] + tasks[3:]
        assert r.map(changed)[2] == "new" and (r.last.cached, r.last.computed) == (3, 1)
        # stored results are exact
        stored = runner.Cache(tmp_path).load(tasks[1].key)[1]
        assert stored == (1, 1 / 3)
        # a new code version changes every key (code_version() itself, on an edited copy of the
        # package: tests/test_user_numbers.py)
        monkeypatch.setattr(runner, "_CODE_VERSION", "edited")
        r.map(tasks)
        assert (r.last.cached, r.last.computed) == (0, 4)


def _terms_command(cache, out, jobs):
    return [
        sys.executable,
        "-m",
        "tdfg.cli",
        "terms",
        "--quick",
        "--only",
        "mass_unbalance",
        "--jobs",
        str(jobs),
        "--cache",
        str(cache),
        "--out",
        str(out),
    ]


def test_killed_sweep_resumes_to_the_same_result(tmp_path):
    """kill -9 after some runs are stored, the same command again: the stored runs are skipped and
    the result is byte for byte that of an uninterrupted (and serial) run."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    cache = tmp_path / "cache"
    cmd = _terms_command(cache, tmp_path / "resumed", jobs=2)
    proc = subprocess.Popen(cmd, env=env, cwd=tmp_path, start_new_session=True, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while len(runner.Cache(cache)) < 1 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its workers
    proc.wait()
    stored = len(runner.Cache(cache))
    assert proc.returncode == -signal.SIGKILL and 1 <= stored < 4, (proc.returncode, stored)
    assert not list(cache.glob(".*.tmp"))  # no torn file left behind
    # resumed serially: a worker's results are the serial ones bit for bit
    # (test_a_closed_loop_run_on_workers_is_bit_for_bit_the_serial_one)
    resume = _terms_command(cache, tmp_path / "resumed", jobs=1)
    done = subprocess.run(resume, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"4 runs, {stored} stored, {4 - stored} computed" in done.stderr
    plain = tmp_path / "plain"
    ref = subprocess.run(
        _terms_command(tmp_path / "other", plain, jobs=1) + ["--no-cache"],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert ref.returncode == 0, ref.stderr
    for name in ("terms.json", "terms.csv"):
        assert (tmp_path / "resumed" / name).read_bytes() == (plain / name).read_bytes()


# ------------------------------------------------------------------------------------------ Ray


@pytest.fixture(scope="session")
def ray_cluster():
    ray = pytest.importorskip("ray")
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"py_modules": [str(runner.PACKAGE_DIR)]},
    )
    yield ray
    ray.shutdown()


def _fit_task():
    """A least-squares fit big enough for a multithreaded BLAS to sum in another order."""
    rng = np.random.default_rng(1)
    return task(np.linalg.lstsq, a=rng.standard_normal((2000, 200)), b=rng.standard_normal(2000), rcond=None)


def test_ray_cluster_gives_the_serial_results_in_order(ray_cluster, sdg1, tmp_path):
    tasks = _echo_tasks(4, seconds=0.05) + [_small_run(sdg1), _small_run(sdg1, 0.02), _fit_task()]
    with Runner(jobs=2, cluster="ray", cache=tmp_path) as r:
        out = r.map(tasks)
        assert r.last.computed == 7
    assert out[:4] == [(i, float(i) / 3) for i in range(4)]
    assert _bits(out[4]) == _bits(tasks[4]()) and _bits(out[5]) == _bits(tasks[5]())
    assert out[6][0].tobytes() == tasks[6]()[0].tobytes()  # Ray's workers run one BLAS thread, as all tasks do
    assert len(runner.Cache(tmp_path)) == 7


def test_runner_refuses_bad_settings():
    with pytest.raises(runner.RunnerError, match="jobs"):
        Runner(jobs=0)
    with pytest.raises(runner.RunnerError, match="cluster"):
        Runner(cluster="dask")


def test_commands_take_the_runner_options(tmp_path, capsys):
    from tdfg import cli

    assert cli.main(["terms", "--only", "no_such", "--no-cache"]) == 2
    assert "known: anisoinertia" in capsys.readouterr().err
    out = tmp_path / "coning"
    assert cli.main(["scenario", "coning", "--quick", "--jobs", "1", "--out", str(out), "--no-progress"]) == 0
    assert "coning: 1 runs, 0 stored, 1 computed (serial" in capsys.readouterr().err
    assert len(runner.Cache(out / ".cache")) == 1


@dataclasses.dataclass
class _Plain:
    x: int = 1


class _Planted:
    """A pickle whose loading touches a file: what a planted pickle could do."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def test_the_store_is_arrays_and_json_and_refuses_a_planted_pickle(tmp_path):
    """Results are stored as .npz (allow_pickle=False) plus JSON, exact; a pickle, under the old
    name or under a result's own name, is refused with a message and never loaded."""
    from tdfg import store
    from tdfg.errors import TdfgError

    value = {
        "f": (0.1, -0.0, math.inf, math.nan, 1e-310),
        3: [1, True, None, "s", 2 + 3j, b"\x00\x01"],
        (1, 2): {"a": np.arange(5, dtype=np.int16), "c": np.array([1 + 2j]), "s": np.float32(1.5)},
        "set": frozenset({1, 2}),
        "dc": runner.MapStats(3, 1, 2, 0.25, 0.125),
    }
    tasks = [task(runner.echo, value=value)]
    with Runner(jobs=1, cache=tmp_path) as r:
        r.map(tasks)
    path = runner.Cache(tmp_path).path(tasks[0].key)
    assert path.suffix == ".npz" and len(runner.Cache(tmp_path)) == 1
    with np.load(path, allow_pickle=False) as z:  # readable with pickle refused
        assert '"format": "tdfg-result-1"' in str(z["meta"])
    with Runner(jobs=1, cache=tmp_path) as r:
        (got,) = r.map(tasks)
        assert r.last.cached == 1
    assert pickle.dumps(got) == pickle.dumps(value)  # bit for bit, types included (nan, -0.0, int16, ...)
    assert math.isnan(got["f"][3]) and math.copysign(1, got["f"][1]) == -1 and got[(1, 2)]["a"].dtype == np.int16
    # a value outside the format (an object array, a class that is not tdfg's) is not stored
    with Runner(jobs=1, cache=tmp_path / "other") as r:
        r.map([task(runner.echo, value=np.array([object()]))])
        assert len(runner.Cache(tmp_path / "other")) == 0
    with pytest.raises(store.StoreError, match="cannot store an instance of .*_Plain, not a tdfg class"):
        store.dumps(_Plain())
    # a planted pickle under the result's own name: refused, and its code never runs
    marker = tmp_path / "ran"
    path.write_bytes(pickle.dumps(_Planted(marker)))
    with Runner(jobs=1, cache=tmp_path) as r, pytest.raises(TdfgError, match="holds a pickle.*could run code"):
        r.map(tasks)
    np.savez(path, meta=np.array([_Planted(marker)], dtype=object))  # pickled arrays inside an .npz
    with Runner(jobs=1, cache=tmp_path) as r, pytest.raises(TdfgError, match="pickled arrays"):
        r.map(tasks)
    # and a folder that holds pickle files (an old store, or planted) is refused before any work
    path.unlink()
    (tmp_path / f"{tasks[0].key}.pkl").write_bytes(pickle.dumps(_Planted(marker)))
    with pytest.raises(TdfgError, match=r"holds 1 pickle file.*delete them"):
        Runner(jobs=1, cache=tmp_path)
    assert not marker.exists()


def test_interrupts_end_with_one_line(tmp_path):
    """Ctrl-C while the command's modules are still importing, and SIGTERM in the middle of a
    parallel sweep: one line "tdfg: interrupted", exit 130 / 143, no traceback, no leaked
    semaphore (the worker pool unwinds as for Ctrl-C: tdfg._interrupts)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    order = (
        "import sys\n"
        "seen = []\n"
        "class Spy:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        seen.append(name)\n"
        "sys.meta_path.insert(0, Spy())\n"
        "import tdfg.cli\n"
        "heavy = [seen.index(m) for m in ('numpy', 'mujoco') if m in seen]\n"
        "print(seen.index('tdfg._interrupts') < min(heavy, default=len(seen)))\n"
    )
    done = subprocess.run([sys.executable, "-c", order], env=env, capture_output=True, text=True, timeout=60)
    assert done.stdout.strip() == "True", done.stderr  # installed before the heavy imports
    during = "import os, signal, tdfg._interrupts\nos.kill(os.getpid(), signal.SIGINT)\nimport tdfg.cli\n"
    done = subprocess.run(
        [sys.executable, "-c", during],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        # a shell's background job starts with SIGINT ignored, which Python (and tdfg) respect: the
        # child is given Ctrl-C's default so that the test means the same wherever the suite runs
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert done.returncode == 130 and done.stderr == "tdfg: interrupted; no partial output was written\n", done.stderr
    cache = tmp_path / "cache"
    proc = subprocess.Popen(
        _terms_command(cache, tmp_path / "out", jobs=2), env=env, cwd=tmp_path, stderr=subprocess.PIPE, text=True
    )
    children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline and not children.read_text().strip():
        time.sleep(0.01)  # until its worker pool is up
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)  # the command alone: its workers end with it
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, (proc.returncode, err)
    assert err.strip().splitlines()[-1] == "tdfg: interrupted; no partial output was written", err
    assert "Traceback" not in err and "leaked" not in err, err


def test_ray_client_asks_for_the_right_extra():
    """--cluster ray://... goes through Ray Client: the ray extra brings ray[client], and a Ray
    without it (or a cluster that does not answer) is one line saying what to install (or why)."""
    text = (ROOT / "pyproject.toml").read_text()
    assert '"ray[client]>=' in text.split("\nray = [", 1)[1].split("\n]\n", 1)[0]
    exc = RuntimeError("Ray Client requires pip package `ray[client]`. If you installed the minimal Ray ...")
    msg = runner._ray_client_message("ray://h:10001", exc)
    assert msg == "--cluster ray://h:10001 needs Ray Client: pip install 'tdfg[ray]' (it brings 'ray[client]')"
    msg = runner._ray_client_message("ray://h:10001", ConnectionError("Failed to connect\nmore"))
    assert msg == "--cluster ray://h:10001: cannot connect to the Ray cluster (Failed to connect)"

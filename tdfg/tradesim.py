"""Multibody points of a design trade (tdfg.trade): the sweep's points simulated.

One gyro (gyro 1, case = vehicle) in one periodic realisation of the environment that its loop can
follow (tdfg.environment.realise_followable), simulated in closed loop (tdfg.closedloop) over
exactly one period after settling, against the closed-form drift of the same realisation's lines
(tdfg.errormodel.error_terms on VibrationMotion.lines). Each task is a frozen, picklable dataclass and
``run_multibody`` a module-level function, so tasks can be fanned out to worker processes.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel, sepp
from tdfg.gyro import Gyro
from tdfg.model import ModelOptions
from tdfg.trade import SENSOR_ROWS, TradeError, TradeResult, build
from tdfg.units import DEG_HR_PER_RAD_S


@dataclass(frozen=True)
class MultibodyTask:
    """One multibody point: gyro 1 of the system at `values`, in one periodic realisation of the
    environment (seed, about period_s long, cut to whole rotor periods and loop samples), loaded by
    name where it runs and told to accept a loss of variance where the sweep's spectrum did
    (TradeResult.accept_band_loss)."""

    gyro: Gyro
    values: tuple[tuple[str, float], ...]
    environment: str
    seed: int = 1
    period_s: float = 1.0
    timestep_s: float = ModelOptions.timestep_s
    accept_band_loss: bool = False
    mount: str | None = None  # an isolator mount's file: `environment` is the structure's (docs/mount.md)

    def __post_init__(self) -> None:
        check_period(self.period_s)


def task_environment(environment: str, mount: str | None = None) -> env_mod.Environment:
    """The environment at the case: by name, through the mount's rigid-block T where a mount file is
    given (as the trade's spectral points take it, tdfg.mount.mounted).

    Parameters
    ----------
    environment : str
        the environment's name or file (the structure's, with a mount).
    mount : str or None, optional
        the mount's TOML file.

    Returns
    -------
    Environment

    Raises
    ------
    EnvError, MountError
        for an environment or a mount that cannot be loaded.
    """
    env = env_mod.load_environment(environment)
    if mount is None:
        return env
    from tdfg import mount as mount_mod

    return mount_mod.mounted(env, mount_mod.load_mount(mount))


def check_period(period_s: float) -> None:
    """Refuse (TradeError naming period_s) a multibody period outside [0.05, 20] s."""
    p = period_s
    if isinstance(p, bool) or not isinstance(p, (int, float)) or not (math.isfinite(p) and 0.05 <= p <= 20):
        raise TradeError(f"period_s: must lie in [0.05, 20] s, got {p!r}")


def realisation_period_s(environment: env_mod.Environment, period_s: float, sample_rate_hz: float) -> float:
    """period_s rounded to whole rotor periods (if the environment has a rotor) and to whole samples."""
    p = period_s
    if environment.rotor_frequency_hz:
        p = max(1, round(period_s * environment.rotor_frequency_hz)) / environment.rotor_frequency_hz
    return max(8, round(p * sample_rate_hz)) / sample_rate_hz


def multibody_fraction(
    environment: env_mod.Environment, gyro: Gyro, values: dict[str, float], period_s: float
) -> np.ndarray:
    """Fraction (6,) of each channel's variance the realisation of run_multibody carries (its lines
    k / T up to the loop sampling's limit: tdfg.environment.realised_fraction), without synthesising it."""
    _, loop = build(gyro, values)
    period = realisation_period_s(environment, period_s, loop.sample_rate_hz / 2)
    return env_mod.followable(environment, period, [loop.sample_rate_hz]).fraction


def run_multibody(task: MultibodyTask) -> dict[str, Any]:
    """Simulate one task (picklable in, plain data out): sensor-level drift of gyro 1 (x, y) from the
    multibody run against the closed form for the realisation's lines, deg/hr."""
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    t0 = time.monotonic()
    values = dict(task.values)
    g, loop = build(task.gyro, values)
    environment = task_environment(task.environment, task.mount).accepting_band_loss(task.accept_band_loss)
    period = realisation_period_s(environment, task.period_s, loop.sample_rate_hz / 2)
    real = env_mod.realise_followable(environment, period, task.seed, [loop.sample_rate_hz])
    motion = real.motion()
    options = ModelOptions(platform="driven", timestep_s=task.timestep_s)
    cl = ClosedLoop(g, loop, options, output_rate_hz=loop.sample_rate_hz)
    settle = math.ceil(cl.default_settle_s / loop.sample_period_s) * loop.sample_period_s
    res = cl.run(motion, period, settle_s=settle)
    sim = res.stats.mean_drift_rad_s * DEG_HR_PER_RAD_S
    terms = errormodel.error_terms(g, loop, motion, gravity_m_s2=options.gravity_m_s2)
    per = {k: (t.drift_rad_s * DEG_HR_PER_RAD_S).tolist() for k, t in terms.items() if k != "loop_lag"}
    pred = np.sum([t.drift_rad_s for k, t in terms.items() if k != "loop_lag"], axis=0) * DEG_HR_PER_RAD_S
    scale = max(float(np.max(np.abs(pred))), 1e-12)
    return {
        "values": values,
        "environment": environment.name,
        "seed": task.seed,
        "period_s": period,
        "settle_s": settle,
        "simulated_deg_hr": sim.tolist(),
        "predicted_deg_hr": pred.tolist(),
        "predicted_by_mechanism_deg_hr": per,
        "relative_difference": (np.abs(sim - pred) / scale).tolist(),
        "realised_fraction": env_mod.realised_fraction(environment, real).tolist(),
        "faults": res.faults(),
        "wall_time_s": time.monotonic() - t0,
    }


def ensemble_sensor_gyro1(environment: env_mod.Environment, gyro: Gyro, values: dict[str, float]) -> list[float]:
    """The spectral (ensemble) sensor-level drift of gyro 1, x and y, deg/hr, summed over mechanisms
    (the peaks as lines, as trade.sweep)."""
    g, loop = build(gyro, values)
    system = sepp.default_system(g, loop)
    sensor = sepp.sensor_level(system, environment.spectrum(), gravity_m_s2=(0.0, 0.0, 0.0))
    tot = sum((sensor[k] for k in SENSOR_ROWS), start=np.zeros(3))
    return (tot[:2] * DEG_HR_PER_RAD_S).tolist()


def multibody_tasks(
    result: TradeResult,
    gyro: Gyro,
    environment: str,
    which: Sequence[int],
    seed: int = 1,
    period_s: float = 1.0,
    mount: str | None = None,
) -> list[MultibodyTask]:
    """Tasks for the points of `result` at indices `which` (fixed values included), on `mount` (a
    file) where one is given."""
    out = []
    for i in which:
        values = {**result.fixed, **result.points[i]["values"]}
        out.append(
            MultibodyTask(
                gyro,
                tuple(sorted(values.items())),
                environment,
                seed,
                period_s,
                accept_band_loss=result.accept_band_loss,
                mount=mount,
            )
        )
    return out


def default_multibody_points(result: TradeResult) -> list[int]:
    """The first point, the optimum, the worst point and the last, without repeats; a TradeError
    when no point of the sweep is feasible (nothing to verify)."""
    o = result.optimum
    if o["values"] is None:
        raise TradeError(
            "multibody: no point of the sweep is feasible (the rotor's deflection exceeds the linear range "
            "everywhere; manoeuvre_rate_rad_s): nothing to verify"
        )
    vals = [p["values"] for p in result.points]
    picks = [0, vals.index(o["values"]), vals.index(o["worst_values"]), len(vals) - 1]
    return sorted(set(picks))


def verify(
    result: TradeResult,
    gyro: Gyro,
    environment: str,
    which: Sequence[int] | None = None,
    seed: int = 1,
    period_s: float = 1.0,
    runner=None,
    mount: str | None = None,
) -> list[dict[str, Any]]:
    """Run the multibody points (default: default_multibody_points) as tasks of `runner`
    (tdfg.runner.Runner; None: serially here), and attach them to `result`, each with the point's
    total and the ensemble sensor-level drift of gyro 1; with a `mount` file, gyro 1's case moves
    as the mounted environment's realisation (task_environment, docs/mount.md Mo-5)."""
    from tdfg import runner as runner_mod

    idx = default_multibody_points(result) if which is None else list(which)
    tasks = [
        runner_mod.task(run_multibody, cost=t.period_s, task=t)
        for t in multibody_tasks(result, gyro, environment, idx, seed, period_s, mount)
    ]
    t0 = time.monotonic()
    outs = runner_mod.run(tasks, runner, "trade multibody", progress=False)
    env = task_environment(environment, mount)
    for i, out in zip(idx, outs):
        out["point"] = i
        out["total_deg_hr"] = result.points[i]["total_deg_hr"]
        out["ensemble_deg_hr"] = ensemble_sensor_gyro1(env, gyro, out["values"])
    result.multibody = outs
    result.wall_time_s += time.monotonic() - t0
    return outs

"""The strapdown system: its description (TOML), the spectral prediction for one realisation, and
the multibody simulation of the same system (docs/system.md, Sy-5).

A system description (``tdfg/presets/system_NAME.toml`` or a file) lists the gyros, each with its
gyro (preset or TOML file), rebalance loop (preset or file), mounting (the vehicle axes of the
case x, y and z, e.g. ``["z", "x", "y"]``; a leading ``-`` reverses one) and the vehicle axes it
supplies; the accelerometers (``perfect``: three, on the vehicle axes); the computer's
sub-interval and number of samples per update; gravity in vehicle axes.

The multibody run: each gyro is its MuJoCo model on a driven case; the case follows the
realisation's motion taken into the gyro's case axes (angular rate, linear acceleration, gravity);
the indicated increments of all gyros, per computer sub-interval, give the vehicle-axis increments
(each vehicle axis from the gyro that supplies it), the true increments of the same cases give the
truth, and both go through the same strapdown computation (tdfg.strapdown) with the same exact
specific force (perfect accelerometers: the mean over each sub-interval of the realisation's linear
specific force). One whole period of the realisation is measured, so its means are exact.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel, registry, sepp, strapdown, tomlfile
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg.errors import TdfgValueError
from tdfg.model import ModelOptions

PRESETS = registry.SYSTEM_PRESETS
#: The report's torquer scale-factor asymmetry for its asymmetry row (Table 5.2-1): 50 ppm.
REPORT_ASYMMETRY = 50e-6


SystemDescriptionError = (
    TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises
)


# --------------------------------------------------------------------------- the description


@dataclass(frozen=True)
class _GyroEntry:
    gyro: str = "sdg1"
    loop: str = "25hz"
    scale_factor_asymmetry: float = REPORT_ASYMMETRY
    label: str = ""


@dataclass(frozen=True)
class _Accelerometers:
    kind: str = "perfect"


def _axis(key: str, value: Any) -> tuple[int, float]:
    if not isinstance(value, str) or value.lstrip("+-") not in ("x", "y", "z") or len(value) > 2:
        raise SystemDescriptionError(f"{key}: expected a vehicle axis x, y or z (optionally -x ...), got {value!r}")
    return "xyz".index(value[-1]), -1.0 if value.startswith("-") else 1.0


def mounting_matrix(key: str, value: Any) -> tuple[tuple[float, ...], ...]:
    """case_to_vehicle (rows: vehicle axes, columns: case axes) from the vehicle axes of case x, y, z."""
    if not isinstance(value, list) or len(value) != 3:
        raise SystemDescriptionError(f"{key}: expected the vehicle axes of case x, y, z, e.g. ['z', 'x', 'y']")
    r = np.zeros((3, 3))
    for c, v in enumerate(value):
        a, s = _axis(f"{key}[{c}]", v)
        r[a, c] = s
    if not np.allclose(r @ r.T, np.eye(3)) or np.linalg.det(r) < 0:
        raise SystemDescriptionError(f"{key}: {value!r} is not a right-handed frame (a proper rotation)")
    return tuple(tuple(float(x) for x in row) for row in r)


def _resolve(spec: str, presets: tuple[str, ...], base: Path | None) -> str:
    if spec in presets or base is None or Path(spec).is_absolute():
        return spec
    candidate = base / spec
    return str(candidate) if candidate.exists() else spec


def load_system(
    name_or_path: str | Path, loop_override: str | None = None, asymmetry: float | None = None
) -> sepp.System:
    """The system of a preset or a TOML description (module docstring).

    Parameters
    ----------
    name_or_path : str or Path
        a preset (PRESETS: ``tdfg/presets/system_NAME.toml``) or the path of a TOML file; gyro and
        loop files it names are relative to it.
    loop_override : str or None, optional
        a loop preset or file that replaces every gyro's loop.
    asymmetry : float or None, optional
        a torquer scale-factor asymmetry (a fraction) that replaces every gyro's.

    Returns
    -------
    System
        the gyros with their loops and mountings, the computer, gravity in vehicle axes (m/s^2).

    Raises
    ------
    SystemDescriptionError
        naming the key, for anything invalid in the description.
    GyroError, LoopError
        for an invalid gyro or loop it names.

    Examples
    --------
    >>> import tdfg
    >>> system = tdfg.load_system("sdg1", loop_override="50hz")
    >>> [g.loop.name for g in system.gyros], system.computer.samples
    (['50hz', '50hz'], 3)
    """
    err = SystemDescriptionError
    data, source = tomlfile.read(name_or_path, PRESETS, "system", err, prefix="system_")
    base = None if source.startswith("preset:") else Path(source).parent
    data = dict(data)
    tomlfile.check_keys("", data, ("accelerometers", "computer", "description", "gravity_m_s2", "gyro", "name"), err)
    entries = data.get("gyro")
    if not isinstance(entries, list) or not entries:
        raise err("gyro: at least one [[gyro]] table is needed")
    gyros = []
    for i, t in enumerate(entries):
        key = f"gyro[{i}]"
        if not isinstance(t, dict):
            raise err(f"{key}: expected a table")
        t = dict(t)
        if "mounting" not in t or "supplies" not in t:
            raise err(f"{key}.{'mounting' if 'mounting' not in t else 'supplies'}: required key is missing")
        r = mounting_matrix(f"{key}.mounting", t.pop("mounting"))
        sup = t.pop("supplies")
        if not isinstance(sup, list) or not sup:
            raise err(f"{key}.supplies: expected a list of vehicle axes, e.g. ['x', 'y']")
        supplies = []
        for j, v in enumerate(sup):
            a, s = _axis(f"{key}.supplies[{j}]", v)
            if s < 0:
                raise err(f"{key}.supplies[{j}]: name the vehicle axis without a sign, got {v!r}")
            supplies.append(a)
        e = tomlfile.section(key, _GyroEntry, t, err)
        g = gyro_mod.load_gyro(_resolve(e.gyro, gyro_mod.PRESETS, base))
        lp_spec = loop_override if loop_override is not None else _resolve(e.loop, loop_mod.PRESETS, base)
        a_sf = e.scale_factor_asymmetry if asymmetry is None else asymmetry
        lp = loop_mod.load_loop(lp_spec, g, scale_factor_asymmetry=a_sf)
        try:
            gyros.append(sepp.MountedGyro(g, lp, r, tuple(supplies)))
        except sepp.SeppError as exc:
            raise err(f"{key}: {exc}") from None
    acc = tomlfile.section("accelerometers", _Accelerometers, data.get("accelerometers", {}), err)
    if acc.kind != "perfect":
        raise err(f"accelerometers.kind: only 'perfect' accelerometers are modelled, got {acc.kind!r}")
    comp_table = data.get("computer", {})
    if isinstance(comp_table, dict) and "sub_interval_s" not in comp_table:
        comp_table = {**comp_table, "sub_interval_s": gyros[0].loop.sample_period_s}
    try:
        computer = tomlfile.section("computer", sepp.Computer, comp_table, err)
    except sepp.SeppError as exc:
        raise err(f"computer.{exc}") from None
    grav = data.get("gravity_m_s2", [0.0, 0.0, -9.81])
    if not isinstance(grav, list) or len(grav) != 3:
        raise err(f"gravity_m_s2: expected three numbers, got {grav!r}")
    gravity = tuple(tomlfile.number(f"gravity_m_s2[{i}]", v, err) for i, v in enumerate(grav))
    try:
        return sepp.System(tuple(gyros), computer, (gravity[0], gravity[1], gravity[2]))
    except sepp.SeppError as exc:
        raise err(str(exc)) from None


def describe(system: sepp.System) -> str:
    parts = []
    for i, mg in enumerate(system.gyros):
        sup = "".join("xyz"[a] for a in mg.supplies)
        parts.append(f"gyro {i + 1} {mg.gyro.name}/{mg.loop.name} -> {sup}")
    cp = system.computer
    return "; ".join(parts) + f"; computer {cp.samples}-sample, T = {cp.sub_interval_s * 1e3:g} ms"


# --------------------------------------------------------------------------- motion in case axes


@dataclass(frozen=True)
class RotatedMotion(mo.Motion):
    """A vehicle-axis motion seen in a case's axes: W_case = P W, a_case = P a, P = R^T (R the
    case-to-vehicle rotation); its lines rotated alike."""

    base: mo.Motion = dataclasses.field(default_factory=mo.Motion)
    vehicle_to_case: tuple[tuple[float, ...], ...] = sepp.IDENTITY

    def _p(self) -> np.ndarray:
        return np.asarray(self.vehicle_to_case, float)

    def angular_rate(self, t):
        return self.base.angular_rate(t) @ self._p().T

    def angular_accel(self, t):
        return self.base.angular_accel(t) @ self._p().T

    def linear_accel(self, t):
        return self.base.linear_accel(t) @ self._p().T

    def linear_velocity(self, t):
        return self.base.linear_velocity(t) @ self._p().T

    def max_frequency_rad_s(self):
        return self.base.max_frequency_rad_s()

    def lines(self):
        p6 = sepp.motion_rotation(self._p().T)
        return [(w, p6 @ u) for w, u in self.base.lines()]

    def describe(self):
        return f"{self.base.describe()} in case axes"


def in_case_axes(motion: mo.Motion, mg: sepp.MountedGyro) -> mo.Motion:
    p = mg.matrix().T
    if np.allclose(p, np.eye(3)):
        return motion
    return RotatedMotion(motion, tuple(tuple(float(x) for x in row) for row in p))


# --------------------------------------------------------------------------- prediction for lines


def predict_lines(system: sepp.System, motion: mo.Motion, title: str = "") -> sepp.Prediction:
    """The SEPP rows for a deterministic motion with lines (a realisation): each gyro's
    errormodel.error_terms over the motion in its case axes (with gravity), and the system-level means of
    the line spectra (1/2) U U^H."""
    sensor: dict[str, np.ndarray] = {}
    g_v = np.asarray(system.gravity_m_s2, float)
    for mg in system.gyros:
        r = mg.matrix()
        res = errormodel.error_terms(mg.gyro, mg.loop, in_case_axes(motion, mg), gravity_m_s2=tuple(r.T @ g_v))
        for key, name in sepp.SENSOR_NAMES.items():
            row = sensor.setdefault(name, np.zeros(3))
            for a in mg.supplies:
                c, sign = mg.case_axis(a)
                row[a] = sign * res[key].drift_rad_s[c]
    lines = [(w, u) for w, u in motion.lines() if w > 0]
    w = np.array([w for w, _ in lines])
    u = np.array([u for _, u in lines]).reshape(len(lines), 6)
    att, acc = sepp.system_level(system, env_mod.Spectrum.of_lines(w, u))
    return sepp.Prediction(sensor, att, acc, title)


def totals(pred: sepp.Prediction, include: tuple[str, ...] | None = None) -> dict[str, np.ndarray]:
    """Sum of the rows of each block (rad/s, m/s^2): what a simulation measures as a whole."""

    def s(rows):
        return sum((v for k, v in rows.items() if include is None or k in include), start=np.zeros(3))

    return {
        "sensor_drift": s(pred.sensor_drift_rad_s),
        "system_drift": s(pred.system_drift_rad_s),
        "system_accel": s(pred.system_accel_m_s2),
    }


# --------------------------------------------------------------------------- multibody


@dataclass(frozen=True)
class SystemRun:
    """What tdfg.simulate_system measured over one period, vehicle axes.

    Parameters
    ----------
    sensor_drift_rad_s, system_drift_rad_s, system_accel_m_s2 : (3,) ndarray of float
        the sensor-level mean rate error and the computed frame's drift beyond it, rad/s; the
        processed specific-force error, m/s^2.
    duration_s, wall_s, multibody_s : float
        the simulated period; wall seconds of the run, and of it inside the gyros' runs.
    steps : int
        physics steps, all gyros together.
    faults : tuple of str
        saturation or linear-range faults seen (empty: none).
    replay : tuple or None, optional
        (Simulation, arrays) of gyro 1 for tdfg.write_rrd.
    increments : dict of str to ndarray, optional
        per computer sub-interval, vehicle axes: the indicated and true angle increments (rad) and
        the velocity increments (m/s), for tdfg.navsegment.
    """

    sensor_drift_rad_s: np.ndarray
    system_drift_rad_s: np.ndarray
    system_accel_m_s2: np.ndarray
    duration_s: float
    wall_s: float
    steps: int
    faults: tuple[str, ...]
    replay: tuple[Any, dict[str, np.ndarray]] | None = None  # (Simulation, arrays) of gyro 1
    multibody_s: float = 0.0  # wall seconds inside the gyros' closed-loop runs (of wall_s)
    increments: dict[str, np.ndarray] | None = None

    def as_dict(self) -> dict[str, np.ndarray]:
        """The three rows by block name.

        Returns
        -------
        dict of str to (3,) ndarray of float
            ``sensor_drift``, ``system_drift`` (rad/s), ``system_accel`` (m/s^2).
        """
        return {
            "sensor_drift": self.sensor_drift_rad_s,
            "system_drift": self.system_drift_rad_s,
            "system_accel": self.system_accel_m_s2,
        }


#: The driven structure's mass and inertia under a mount, times the block's: at the default 20 kg the
#: block's reaction moved the driven platform by 2.7 % of the commanded motion at 200 Hz (docs/mount.md, Mo-8).
DRIVEN_STRUCTURE_SCALE = 1000.0


def simulate_system(
    system: sepp.System,
    realisation,
    settle_s: float | None = None,
    timestep_s: float = ModelOptions.timestep_s,
    progress: bool | None = None,
    max_steps: float | None = None,
    mount=None,
) -> SystemRun:
    """Simulate every gyro of `system` on its driven case under one period of `realisation` and
    run the strapdown computation on the simulated increments and on the true ones (module docstring).
    With a `mount` the realisation is the structure's, and each gyro's case is the IMU block on the
    mount's spring-damper joints (docs/mount.md, Mo-7).

    Parameters
    ----------
    system : System
        the gyros, their mountings and the computer; simulable (check_simulable).
    realisation : Realisation
        one period of a vibration, vehicle axes (realise); its period a whole number of updates.
    settle_s : float or None, optional
        the settling time before the measured period, s (default the slowest gyro's; with a
        mount at least the block's, tdfg.mountmodel.settle_time_s).
    timestep_s : float, optional
        the physics time step, s.
    progress : bool or None, optional
        a progress bar (None: when the output is a terminal).
    max_steps : float or None, optional
        the most physics steps one gyro's run may take (default tdfg.sim.MAX_STEPS).
    mount : tdfg.mount.Mount or None, optional
        an isolator mount between the structure (the realisation, a translation) and the cases;
        the accelerometers ride on the block (tdfg.mount.mounted_realisation).

    Returns
    -------
    SystemRun
        the measured sensor drift (rad/s), the computed frame's drift beyond it (rad/s) and the
        processed specific-force error (m/s^2), vehicle axes, with the run's faults and cost.

    Raises
    ------
    SystemDescriptionError
        for a system whose computer cannot read its gyros or a period that is not a whole number of
        updates.
    SimulationError
        for a run longer than max_steps or a simulation that fails.
    """
    import time

    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions
    from tdfg.sim import MAX_STEPS

    cp = system.computer
    t_sub = cp.sub_interval_s
    period = float(realisation.period_s)
    n_use = check_simulable(system, period)  # whole updates over the whole period: every mean exact
    motion = realisation.motion()
    g_v = np.asarray(system.gravity_m_s2, float)
    ind_v = np.zeros((n_use, 3))
    true_v = np.zeros((n_use, 3))
    t_end = None
    faults: list[str] = []
    replay = None
    steps = 0
    multibody = 0.0
    t0 = time.monotonic()
    loops = []
    if mount is not None:  # the block on its isolators, in each gyro's model (tdfg.mountmodel)
        from tdfg import mountmodel

        mountmodel.check_translating(realisation)
    for mg in system.gyros:
        gc = mg.matrix().T @ g_v
        opts = ModelOptions(platform="driven", timestep_s=timestep_s, gravity_m_s2=(gc[0], gc[1], gc[2]))
        if mount is not None:  # a structure heavy beside the block: the block's reaction does not move it
            heavy = DRIVEN_STRUCTURE_SCALE * mount.mass_kg, DRIVEN_STRUCTURE_SCALE * np.abs(mount.inertia_kg_m2).max()
            opts = dataclasses.replace(
                opts,
                case_mount=mountmodel.case_mount(mount, mg.matrix(), mg.gyro),
                driven_mass_kg=heavy[0],
                driven_inertia_kg_m2=heavy[1],
            )
        loops.append(ClosedLoop(mg.gyro, mg.loop, opts, output_rate_hz=1.0 / t_sub))
    # one settle for all gyros, so that their measured windows are the same interval of the motion
    # (the cross-axis products of the strapdown computation pair samples of different gyros)
    settle = max(cl.default_settle_s for cl in loops) if settle_s is None else settle_s
    if mount is not None and settle_s is None:  # and the block's start-up transient to 1e-6 (Mo-7)
        settle = max(settle, mountmodel.settle_time_s(mount))
    for i, (mg, cl) in enumerate(zip(system.gyros, loops)):
        r = mg.matrix()
        t_run = time.monotonic()
        res = cl.run(
            in_case_axes(motion, mg),
            period,
            settle_s=settle,
            record=True,
            progress=progress,
            max_steps=MAX_STEPS if max_steps is None else max_steps,
        )
        multibody += time.monotonic() - t_run
        steps += int(round((res.settle_s + period) / timestep_s))
        faults += [f"gyro {i + 1}: {f}" for f in res.faults()]
        a = res.arrays()
        ind = a["indicated_increment_rad"][-n_use:]
        tru = a["true_increment_rad"][-n_use:] @ r.T  # case rotation in vehicle axes
        for ax in mg.supplies:
            c, sign = mg.case_axis(ax)
            ind_v[:, ax] = sign * ind[:, c]
            true_v[:, ax] = tru[:, ax]
        if t_end is None:
            t_end = a["time_s"][-n_use:]
        if replay is None:
            replay = (cl.sim, a)
    assert t_end is not None
    accel_real = realisation if mount is None else mountmodel.mounted_realisation(realisation, mount)
    dv = accel_real.interval_means(t_end, t_sub)[:, 3:] * t_sub
    duration = n_use * t_sub
    comp = strapdown.compute_strapdown(ind_v, dv, t_sub, cp.samples)
    truth = strapdown.compute_strapdown(true_v, dv, t_sub, cp.samples)
    total = strapdown.attitude_error_rad(truth.quaternions[-1], comp.quaternions[-1]) / duration
    sensor = (ind_v - true_v).sum(axis=0) / duration
    accel = (comp.velocity_increments_m_s - truth.velocity_increments_m_s).sum(axis=0) / duration
    wall = time.monotonic() - t0
    inc = {"indicated_rad": ind_v, "true_rad": true_v, "dv_m_s": dv}
    return SystemRun(sensor, total - sensor, accel, duration, wall, steps, tuple(faults), replay, multibody, inc)


def check_whole_updates(period_s: float, system: sepp.System, name: str = "period_s (--period)") -> int:
    """The number of computer sub-intervals in period_s; raises SystemDescriptionError, naming the
    nearest valid periods, unless the period is a whole number of N-sample updates. A partial last
    update would leave the sums of the indicated and true increments short of a whole period of the
    motion: its oscillation no longer averages out (up to 0.75 deg/hr of sensor drift, several
    times the mechanisms' totals, for 1 s of ch46c at 0.2 ms x 3: benchmarks/bench_system.py), and
    the strapdown computation cannot use it."""
    cp = system.computer
    t_sub, h = cp.sub_interval_s, cp.sub_interval_s * cp.samples
    n_sub = int(round(period_s / t_sub))
    if abs(n_sub * t_sub - period_s) > 1e-9 * period_s or n_sub % cp.samples or n_sub == 0:
        lo, hi = math.floor(period_s / h + 1e-9), math.ceil(period_s / h - 1e-9)
        near = ", ".join(f"{k * h:.10g} s" for k in sorted({max(lo, 1), max(hi, 1)}))
        raise SystemDescriptionError(
            f"{name}: {period_s:g} s is not a whole number of the computer's {cp.samples}-sample "
            f"updates of {h * 1e3:g} ms (sub-interval {t_sub * 1e3:g} ms); nearest valid periods: {near}"
        )
    return n_sub


def check_simulable(system: sepp.System, period_s: float, name: str = "period_s (--period)") -> int:
    """Refuse, before any work, a system whose computer cannot read its gyros' samples (the
    sub-interval a whole number of every loop's sample periods) or a period that is not a whole
    number of the computer's updates (check_whole_updates); returns its number of sub-intervals."""
    t_sub = system.computer.sub_interval_s
    for i, mg in enumerate(system.gyros):
        ratio = t_sub / mg.loop.sample_period_s
        if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise SystemDescriptionError(
                f"computer.sub_interval_s: {t_sub:g} s is not a whole number of gyro {i + 1}'s loop "
                f"samples ({mg.loop.sample_period_s:g} s): the multibody system cannot be simulated"
            )
    return check_whole_updates(period_s, system, name)


def realise(env: env_mod.Environment, period_s: float, seed: int, system: sepp.System) -> env_mod.Realisation:
    """One period of `env` (vehicle axes) at the computer's rate, band-limited below what every loop of
    `system` resolves (environment.realise_followable; ClosedLoop refuses faster motion). period_s
    must be a whole number of computer updates (SystemDescriptionError); a material loss of
    variance is refused (EnvError) unless `env` accepts it (Environment.accepting_band_loss)."""
    rate = 1.0 / system.computer.sub_interval_s
    n = check_whole_updates(period_s, system)
    rates = [mg.loop.sample_rate_hz for mg in system.gyros]
    return env_mod.realise_followable(env, n / rate, seed, rates, sample_rate_hz=rate, key="period_s (--period)")


def check_period(period_s: float, key: str = "period_s") -> float:
    """`period_s`, s, refused (SystemDescriptionError naming `key`) unless it is a positive finite
    number."""
    p = period_s
    if isinstance(p, bool) or not isinstance(p, numbers.Real) or not (math.isfinite(p) and p > 0):
        raise SystemDescriptionError(f"{key}: must be a positive finite number of seconds, got {p!r}")
    return float(p)


def plan_simulation(
    system: sepp.System,
    env: env_mod.Environment,
    period_s: float,
    *,
    max_steps: float | None = None,
    key: str = "period_s",
) -> env_mod.Followable:
    """What simulate_system would take, checked before any of it (or a prediction) starts: the physics
    steps of every gyro (tdfg.sim.check_run_length), the realisation's memory and band
    (tdfg.environment.followable at the computer's rate); whether the system and the period are
    simulable is check_simulable's (simulate_system calls it too).

    Parameters
    ----------
    system : System
        the system to simulate.
    env : Environment
        its vibration environment.
    period_s : float
        the measured period, s.
    max_steps : float or None, optional
        the most physics steps a run may take (default tdfg.sim.MAX_STEPS).
    key : str, optional
        the name of the period in messages (an option).

    Returns
    -------
    Followable
        the realisation realise would make: its period, rates, band and the variance it carries.

    Raises
    ------
    SystemDescriptionError
        for a period that is not a positive finite number of seconds, is shorter than the
        computer's sub-interval, or realises no line the loops resolve.
    SimulationError
        for a run above max_steps.
    EnvError
        for a period that is not positive or too short for 8 samples.
    """
    from tdfg import sim

    check_period(period_s, key)
    sim.check_run_length(
        system.gyros[0].gyro,
        ModelOptions.timestep_s,
        len(system.gyros) * period_s,
        sim.MAX_STEPS if max_steps is None else max_steps,
    )
    t_sub = system.computer.sub_interval_s
    if round(period_s / t_sub) < 1:
        raise SystemDescriptionError(
            f"{key}: {period_s:g} s is shorter than the computer's sub-interval {t_sub:g} s (computer.sub_interval_s)"
        )
    rates = [mg.loop.sample_rate_hz for mg in system.gyros]
    plan = env_mod.followable(env, round(period_s / t_sub) * t_sub, rates, sample_rate_hz=1.0 / t_sub, key=key)
    if not any(plan.fraction > 0):
        raise SystemDescriptionError(f"{key}: {period_s:g} s realises no line the loops resolve (too short)")
    return plan

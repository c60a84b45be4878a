"""Design trades: total system drift against loop bandwidth, detuning, gimbal count, torquer asymmetry.

A sweep sets one or two parameters (PARAMETERS) of the report's two-gyro system (tdfg.sepp), makes
the spectral prediction of every point in one environment, and sums it into the total system drift
(docs/trade.md, T-2):

* each mechanism's drift of the computed frame, per vehicle axis: the motion-induced sensor-level
  drift (the prediction minus the same system at rest, so static gravity biases stay out) and the
  system-level rows (undetected coning, pseudo-coning per linear mechanism, the algorithm);
* per axis, the deterministic mechanisms add with their signs; the torquer asymmetry, whose sign is
  that of the instrument's scale-factor asymmetry (a random coefficient in the report), adds with
  the worst sign: e_a = |sum of the others| + |asymmetry|;
* total = sqrt(e_x^2 + e_y^2 + e_z^2): the magnitude of the frame's drift-rate vector.

Every row is tdfg.sepp's (sensor_level, system_level) on the environment's Spectrum, tabulated
once per sweep; the sweep adds only the total and the linear-range check.

The sweep's multibody points are tdfg.tradesim's.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel, files, loopfamily, means, report, sepp, theory
from tdfg import loop as loop_mod
from tdfg.errors import TdfgError, TdfgValueError
from tdfg.gyro import MAX_GIMBALS, Gyro
from tdfg.loop import LINEAR_TILT_RAD
from tdfg.units import DEG_HR_PER_RAD_S

#: Most values one swept parameter may take (tdfg.cli bounds the whole grid by --max-points).
MAX_POINTS = 10_000_000


TradeError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


@dataclass(frozen=True)
class Parameter:
    key: str
    label: str
    default: float
    lo: float
    hi: float
    log: bool = False


PARAMETERS: dict[str, Parameter] = {
    p.key: p
    for p in (
        Parameter("bandwidth_hz", "design loop bandwidth (Hz)", 25.0, *loopfamily.BANDWIDTH_RANGE_HZ, log=True),
        Parameter("spin_ratio", "spin speed / tuned speed", 1.0, 0.9, 1.1),
        Parameter("gimbals", "gimbal count", 3, 1, MAX_GIMBALS),
        Parameter("asymmetry", "torquer scale-factor asymmetry", 50e-6, 0.0, 0.01),
        Parameter("damping_gain", "nutation damping gain c / (I w_b)", 3.0, *loopfamily.DAMPING_GAIN_RANGE),
    )
}
#: The mechanisms of the total, in table order (system drift of the computed frame, per vehicle axis).
SENSOR_ROWS = tuple(sepp.SENSOR_NAMES.values())
SYSTEM_ROWS = ("undetected_coning", *(f"pseudo_coning_{k}" for k in sepp.LINEAR_MECHANISMS), "algorithm")
ASYMMETRY = "torquer_asymmetry"


# --------------------------------------------------------------------------- one point


def build(base: Gyro, values: dict[str, float]) -> tuple[Gyro, loop_mod.LoopDesign]:
    """The running gyro and its loop for parameter values (defaults for the rest): the loop is the
    family's member for the tuned instrument (its scale factor and inertia at the tuned speed);
    the gyro then runs at spin_ratio x its tuned speed sqrt(k/J) and is read out with the scale
    factor at that speed."""
    v = {k: p.default for k, p in PARAMETERS.items()}
    unknown = set(values) - set(v)
    if unknown:
        raise TradeError(f"parameter {sorted(unknown)[0]!r}: unknown (known: {', '.join(PARAMETERS)})")
    v.update(values)
    for k, x in v.items():
        p = PARAMETERS[k]
        if not (isinstance(x, (int, float)) and math.isfinite(x) and p.lo <= x <= p.hi):
            raise TradeError(f"{k}: must lie in [{p.lo:g}, {p.hi:g}], got {x!r}")
    n = v["gimbals"]
    if n != int(n):
        raise TradeError(f"gimbals: must be a whole number, got {n!r}")
    g = base if int(n) == base.gimbal.count else base.with_gimbal_count(int(n))
    tuned = g.replace(motor={"spin_rate_rad_s": theory.tuned_speed_averaged_rad_s(g)})
    loop = loopfamily.loop_family_member(
        v["bandwidth_hz"], tuned, v["damping_gain"], scale_factor_asymmetry=v["asymmetry"], check=False
    )
    running = tuned
    if v["spin_ratio"] != 1.0:
        running = tuned.replace(motor={"spin_rate_rad_s": v["spin_ratio"] * tuned.motor.spin_rate_rad_s})
    try:
        loop_mod.check_stability(running, loop)
    except loop_mod.LoopError as exc:
        raise loopfamily.LoopFamilyError(f"{_describe(values)}: not a stable, nutation-damped point: {exc}") from None
    return running, loop


def _describe(values: dict[str, float]) -> str:
    return ", ".join(f"{k} = {x:g}" for k, x in values.items()) or "defaults"


def _sigma(mg: sepp.MountedGyro, spectrum: env_mod.Spectrum, h: np.ndarray) -> float:
    """The larger over the two sensed axes of sqrt(<h h>): the 1-sigma of a response h (n, 2, 6)
    on the spectrum's grid to the case motion of gyro mg (the spectrum turned into its case axes)."""
    case = spectrum.transformed(sepp.motion_rotation(mg.matrix()))
    rows = [lambda _, hj=h[:, j]: hj for j in (0, 1)]  # the response on the grid, axis by axis
    return max(math.sqrt(max(means.mean_product_spectral(r, r, case), 0.0)) for r in rows)


def mechanisms(system: sepp.System, spectrum: env_mod.Spectrum) -> dict[str, np.ndarray]:
    """Each mechanism's motion-induced drift of the computed frame, rad/s per vehicle axis (T-2):
    tdfg.sepp's sensor level without gravity and its attitude rows."""
    out = dict(sepp.sensor_level(system, spectrum, gravity_m_s2=(0.0, 0.0, 0.0)))
    if holds_static_torque(system):  # the asymmetry's <|M|> is not linear in the held gravity torque
        out[ASYMMETRY] = sepp.sensor_level(system, spectrum)[ASYMMETRY] - asymmetry_at_rest(system, spectrum)
    att, _ = sepp.system_level(system, spectrum, accel=False)
    for k, v in att.items():
        out[k if k in ("undetected_coning", "algorithm") else f"pseudo_coning_{k}"] = v
    return {k: out.get(k, np.zeros(3)) for k in (*SENSOR_ROWS, *SYSTEM_ROWS)}


def holds_static_torque(system: sepp.System) -> bool:
    """Whether an asymmetric torquer of the system holds a static torque in the system's gravity.

    A rotor mass unbalance or compliance under gravity: its asymmetry row is then the prediction in
    gravity minus the same at rest, (a/2) (<|M|> - |M_rest|) / H_c, not the gravity-free row
    (docs/trade.md, T-2).

    Parameters
    ----------
    system : sepp.System
        The gyros, their loops and the system's gravity.

    Returns
    -------
    bool
        True where some gyro with a torquer asymmetry has a centre-of-mass offset or a compliance
        and the system's gravity is not zero.

    Raises
    ------
    AttributeError
        Never for a sepp.System.
    """
    return bool(np.any(system.gravity_m_s2)) and any(
        mg.loop.scale_factor_asymmetry != 0 and (mg.gyro.rotor.com_offset_m != 0 or mg.gyro.rotor.compliance_m_per_n)
        for mg in system.gyros
    )


def asymmetry_at_rest(system: sepp.System, spectrum: env_mod.Spectrum) -> np.ndarray:
    """The torquer-asymmetry row of the system at rest in its gravity.

    Parameters
    ----------
    system : sepp.System
        The gyros, their loops and the system's gravity.
    spectrum : Spectrum
        Any spectrum on the prediction's grid (its motion is set to zero).

    Returns
    -------
    (3,) ndarray of float
        The static held torque's (a/2) |M_rest| / H_c per vehicle axis, rad/s: what a calibration
        at rest takes into the bias.

    Raises
    ------
    ErrorModelError
        For a spectrum that is not a valid Spectrum (tdfg.sepp.sensor_level).
    """
    return sepp.sensor_level(system, spectrum.transformed(np.zeros((6, 6))))[ASYMMETRY]


#: The largest sustained vehicle rate the loop must hold within the linear range (assumed: about
#: 30 deg/s, a helicopter's brisk turn); the environment itself holds vibration only.
MANOEUVRE_RATE_RAD_S = 0.5


def deflection_rad(
    system: sepp.System, spectrum: env_mod.Spectrum, manoeuvre_rate_rad_s: float = MANOEUVRE_RATE_RAD_S
) -> float:
    """The largest rotor deflection of either gyro: the steady deflection under a constant rate of
    manoeuvre_rate_rad_s about an input axis plus 3 sigma of the vibration's (T-3). The linear error
    model and the loop design assume it below tdfg.loop.LINEAR_TILT_RAD."""
    worst = 0.0
    for mg in system.gyros:
        g, loop = mg.gyro, mg.loop
        sigma = _sigma(mg, spectrum, errormodel.Signals(g, loop).theta(spectrum.grid_rad_s))
        th0 = loop_mod.steady_deflection(g, loop)  # rad per rad/s (T-3)
        steady = float(np.max(np.linalg.norm(th0, axis=0))) * manoeuvre_rate_rad_s
        worst = max(worst, steady + 3 * sigma)
    return worst


def linear_range_faults(system: sepp.System, spectrum: env_mod.Spectrum) -> list[str]:
    """Where a linear prediction does not hold in this environment (as a run's faults, tdfg.closedloop):
    a gyro whose torquer's 3-sigma demand H_c x (indicated rate, Sy-3) exceeds its saturation, or a
    rotor whose 3-sigma deflection (deflection_rad at rest, T-3) exceeds LINEAR_TILT_RAD."""
    out = []
    for i, mg in enumerate(system.gyros):
        g, loop = mg.gyro, mg.loop
        sigma = _sigma(mg, spectrum, sepp.case_transfers(g, loop, spectrum.grid_rad_s)["rate"])
        torque = 3 * theory.scale_factor_n_m_s(g) * sigma
        if torque > loop.saturation_n_m:
            out.append(
                f"gyro {i + 1}: the torquer's 3-sigma demand {torque:.3g} N m exceeds its saturation "
                f"{loop.saturation_n_m:.3g} N m"
            )
    theta = deflection_rad(system, spectrum, 0.0)
    if theta > LINEAR_TILT_RAD:
        out.append(f"the rotor's 3-sigma deflection {theta:.3g} rad exceeds the linear range {LINEAR_TILT_RAD:g} rad")
    return out


def total(rows: dict[str, np.ndarray]) -> tuple[float, np.ndarray]:
    """(total, per-axis e_a) of T-2: e_a = |sum of the deterministic rows| + |asymmetry row|."""
    det = sum((v for k, v in rows.items() if k != ASYMMETRY), start=np.zeros(3))
    axes = np.abs(det) + np.abs(rows.get(ASYMMETRY, np.zeros(3)))
    return float(np.sqrt(np.sum(axes**2))), axes


# --------------------------------------------------------------------------- the sweep


@dataclass
class TradeResult:
    """A design trade's points and optimum: what tdfg.trade_sweep returns.

    Parameters
    ----------
    environment, gyro : str
        their names.
    parameters : tuple of str
        the swept parameters (one or two).
    fixed : dict of str to float
        the parameters held.
    points : list of dict
        per point: its values, the total drift (deg/hr, T-2) and whether it is feasible.
    optimum : dict
        the feasible point of least total (``values`` None: none feasible).
    multibody : list of dict, optional
        the multibody verifications.
    wall_time_s, spectral_time_s : float, optional
        seconds of the whole sweep and of its spectral part.
    accept_band_loss : bool, optional
        the spectrum's acceptance of a loss of variance (Spectrum.accept_band_loss), which the
        multibody points' realisations inherit (tdfg.tradesim).
    """

    environment: str
    gyro: str
    parameters: tuple[str, ...]
    fixed: dict[str, float]
    points: list[dict[str, Any]]
    optimum: dict[str, Any]
    multibody: list[dict[str, Any]] = field(default_factory=list)
    wall_time_s: float = 0.0
    spectral_time_s: float = 0.0
    accept_band_loss: bool = False

    def to_dict(self) -> dict[str, Any]:
        """The result as plain data (``tdfg trade --json``).

        Returns
        -------
        dict
        """
        return {
            "environment": self.environment,
            "gyro": self.gyro,
            "parameters": list(self.parameters),
            "fixed": self.fixed,
            "total_definition": (
                "sqrt(sum over vehicle axes of (|sum of the deterministic mechanisms| + |torquer asymmetry|)^2), "
                "deg/hr; motion-induced only (docs/trade.md, T-2)"
            ),
            "points": self.points,
            "optimum": self.optimum,
            "multibody": self.multibody,
            "spectral_time_s": self.spectral_time_s,
            "wall_time_s": self.wall_time_s,
        }


def check_sweep(axes: Mapping[str, Sequence[float]], fixed: dict[str, float], manoeuvre_rate_rad_s: float) -> None:
    """Refuse (TradeError naming the key) what sweep cannot take: not one or two parameters, an
    unknown one, one both swept and fixed, no values, a manoeuvre rate not finite and >= 0."""
    if not 1 <= len(axes) <= 2:
        raise TradeError(f"sweep: one or two parameters, got {len(axes)}")
    for k in (*axes, *fixed):
        if k not in PARAMETERS:
            raise TradeError(f"parameter {k!r}: unknown (known: {', '.join(PARAMETERS)})")
    both = set(axes) & set(fixed)
    if both:
        raise TradeError(f"parameter {sorted(both)[0]!r}: both swept and fixed")
    for k, vals in axes.items():
        if len(vals) < 1:
            raise TradeError(f"{k}: no values to sweep")
    m = manoeuvre_rate_rad_s
    if isinstance(m, bool) or not isinstance(m, (int, float)) or not (math.isfinite(m) and m >= 0):
        raise TradeError(f"manoeuvre_rate_rad_s: must be a finite rate >= 0, got {m!r}")


def trade_sweep(
    environment: env_mod.Environment,
    gyro: Gyro,
    axes: Mapping[str, Sequence[float]],
    fixed: dict[str, float] | None = None,
    manoeuvre_rate_rad_s: float = MANOEUVRE_RATE_RAD_S,
    *,
    lines: bool = True,
    spectrum: env_mod.Spectrum | None = None,
) -> TradeResult:
    """The spectral prediction at every point of the grid of `axes`, summed into the total (T-2).

    Parameters
    ----------
    environment : Environment
        the vibration environment (its Spectrum is tabulated once).
    gyro : Gyro
        the base instrument (build sets the parameters on it).
    axes : mapping of str to sequence of float
        one or two PARAMETERS keys, each with the values to sweep (their units in PARAMETERS).
    fixed : dict of str to float or None, optional
        other parameters held at a value.
    manoeuvre_rate_rad_s : float, optional
        the steady vehicle rate, rad/s, >= 0, added to the vibration's deflection (deflection_rad):
        a point is feasible when the deflection stays within LINEAR_TILT_RAD.
    lines : bool, optional
        the environment's peaks as lines in the sensor level (tdfg.sepp.predict_system_errors; the default, as
        ``tdfg sepp``); False: all of the spectrum Gaussian.
    spectrum : Spectrum or None, optional
        environment.spectrum(), where the caller has made it already.

    Returns
    -------
    TradeResult

    Raises
    ------
    TradeError
        naming the parameter: unknown, swept and fixed, no values, out of range, a manoeuvre rate
        that is not finite and >= 0, a material loss of variance on the grid (unless the spectrum
        accepts it: Spectrum.accepting_band_loss), or a `spectrum`
        that is not a valid Spectrum (Spectrum.check) or is named for another environment.
    LoopFamilyError
        for a point that is not a stable, nutation-damped design.
    """
    fixed = dict(fixed or {})
    check_sweep(axes, fixed, manoeuvre_rate_rad_s)
    t0 = time.monotonic()
    if spectrum is None:
        spectrum = environment.spectrum()
    elif isinstance(spectrum, env_mod.Spectrum) and spectrum.name and spectrum.name != environment.name:
        raise TradeError(f"spectrum: it is of {spectrum.name!r}, not of the environment {environment.name!r}")
    env_mod.checked_spectrum(spectrum, "spectrum", TradeError)  # once: the points' analyses then need not
    spectrum = spectrum if lines else spectrum.without_lines()
    env_mod.refuse_loss(spectrum.grid_fraction, "the spectral prediction's grid", spectrum.accept_band_loss, TradeError)
    points = []
    keys = tuple(axes)
    for combo in itertools.product(*(axes[k] for k in keys)):
        values = {**fixed, **dict(zip(keys, (float(x) for x in combo)))}
        g, loop = build(gyro, values)
        system = sepp.default_system(g, loop)
        rows = mechanisms(system, spectrum)
        tot, per_axis = total(rows)
        theta = deflection_rad(system, spectrum, manoeuvre_rate_rad_s)
        points.append(
            {
                "values": {k: values[k] for k in keys},
                "deflection_rad": theta,
                "feasible": theta <= LINEAR_TILT_RAD,
                "system_drift_deg_hr": {k: (v * DEG_HR_PER_RAD_S).tolist() for k, v in rows.items()},
                "axis_deg_hr": (per_axis * DEG_HR_PER_RAD_S).tolist(),
                "total_deg_hr": tot * DEG_HR_PER_RAD_S,
            }
        )
    dt = time.monotonic() - t0
    return TradeResult(
        environment.name,
        gyro.name,
        keys,
        fixed,
        points,
        optimum(points, keys),
        wall_time_s=dt,
        spectral_time_s=dt,
        accept_band_loss=spectrum.accept_band_loss,
    )


def optimum(points: list[dict[str, Any]], keys: Sequence[str]) -> dict[str, Any]:
    """The point of least total, with its margin: the worst point's total over it, the next-best
    point's, and (one parameter) the interval of the swept values within 10 % of it."""
    raw = np.array([p["total_deg_hr"] for p in points])
    ok = np.array([p.get("feasible", True) for p in points])
    tot = np.where(ok, raw, np.inf) if np.any(ok) else raw
    best = int(np.argmin(tot))
    worst = int(np.argmax(np.where(ok, raw, -np.inf))) if np.any(ok) else int(np.argmax(raw))
    free = int(np.argmin(raw))
    out: dict[str, Any] = {
        "feasible_points": int(np.sum(ok)),
        "unconstrained_values": points[free]["values"],
        "unconstrained_total_deg_hr": float(raw[free]),
        "values": points[best]["values"],
        "total_deg_hr": float(tot[best]),
        "worst_values": points[worst]["values"],
        "worst_total_deg_hr": float(raw[worst]),
        "worst_over_optimum": float(raw[worst] / tot[best]) if tot[best] > 0 else math.inf,
        "interior": False,
    }
    if not np.any(ok):  # nothing holds the linear range: no optimum to name
        out.update(values=None, total_deg_hr=None, worst_over_optimum=None)
        return out
    if len(keys) == 1:
        x = np.array([p["values"][keys[0]] for p in points])
        near = tot <= 1.1 * tot[best]
        # the contiguous run of points within 10 % around the optimum
        lo = hi = best
        while lo > 0 and near[lo - 1]:
            lo -= 1
        while hi < len(x) - 1 and near[hi + 1]:
            hi += 1
        out["within_10_percent"] = [float(x[lo]), float(x[hi])]
        first_ok = int(np.argmax(ok)) if np.any(ok) else 0
        last_ok = len(x) - 1 - int(np.argmax(ok[::-1])) if np.any(ok) else len(x) - 1
        out["interior"] = first_ok < best < last_ok
        out["limited_by_deflection"] = bool(np.any(~ok)) and best in (first_ok, last_ok) and free != best
        if len(x) > 1:
            nb = [j for j in (best - 1, best + 1) if 0 <= j < len(x)]
            out["neighbour_over_optimum"] = float(min(tot[j] for j in nb) / tot[best]) if tot[best] > 0 else math.inf
    return out


# --------------------------------------------------------------------------- output


def table(result: TradeResult, principal: float = 0.002) -> str:
    """Text table: parameter values, the total, and every mechanism above `principal` deg/hr at some point."""
    keys = result.parameters
    names = [
        k
        for k in (*SENSOR_ROWS, *SYSTEM_ROWS)
        if any(np.linalg.norm(p["system_drift_deg_hr"][k]) >= principal for p in result.points)
    ]
    short = {k: k.replace("pseudo_coning_", "pc_").replace("angular_acceleration_sensitivity", "aas") for k in names}
    rows = [
        [
            *(p["values"][k] for k in keys),
            p["total_deg_hr"],
            *(np.linalg.norm(p["system_drift_deg_hr"][k]) for k in names),
        ]
        for p in result.points
    ]
    lines = [
        f"system drift (deg/hr, |vector| over vehicle axes per mechanism) in {result.environment}, gyro {result.gyro}",
        report.table(
            [*keys, "total", *(short[k][:16] for k in names)],
            rows,
            [".6g"] * len(keys) + [".4f"] * (1 + len(names)),
            widths=[14] * len(keys) + [10] + [18] * len(names),
            sep="",
        ),
    ]
    o = result.optimum
    if o["values"] is None:
        lines.append(
            f"no feasible point: at every point the rotor's deflection exceeds the linear range "
            f"{LINEAR_TILT_RAD:g} rad (--manoeuvre-rate, or other parameter values); no optimum"
        )
        return "\n".join(lines)
    lines.append(
        "optimum: "
        + _describe(o["values"])
        + f": total {o['total_deg_hr']:.4f} deg/hr; worst ({_describe(o['worst_values'])}) "
        f"{o['worst_total_deg_hr']:.4f} deg/hr = {o['worst_over_optimum']:.2f} x"
        + (
            f"; within 10 % for {keys[0]} in [{o['within_10_percent'][0]:g}, {o['within_10_percent'][1]:g}]"
            if "within_10_percent" in o
            else ""
        )
        + ("" if o["interior"] else " (at the edge of the sweep)")
    )
    for m in result.multibody:
        lines.append(
            f"multibody {_describe({k: m['values'][k] for k in keys})}: simulated "
            f"{m['simulated_deg_hr'][0]:+.4f} {m['simulated_deg_hr'][1]:+.4f}, closed form for the realisation "
            f"{m['predicted_deg_hr'][0]:+.4f} {m['predicted_deg_hr'][1]:+.4f} deg/hr (x, y of gyro 1), "
            f"difference {100 * max(m['relative_difference']):.1f} %"
        )
    return "\n".join(lines)


def plot(result: TradeResult, path: str | Path, title: str = "") -> Path:
    """Total system drift and each principal mechanism (|vector|) against the first parameter."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise TdfgError("plot: matplotlib is not installed (pip install matplotlib, or the 'docs' extra)") from None
    key = result.parameters[0]
    par = PARAMETERS[key]
    fig, ax = plt.subplots(figsize=(8, 5))
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for p in result.points:
        rest = tuple((k, p["values"][k]) for k in result.parameters[1:])
        groups.setdefault(rest, []).append(p)
    for rest, pts in groups.items():
        x = [p["values"][key] for p in pts]
        label = "total" + (f" ({_describe(dict(rest))})" if rest else "")
        ax.plot(x, [p["total_deg_hr"] for p in pts], "k-" if not rest else "-", lw=2.5, label=label)
        if rest:
            continue
        for k in (*SENSOR_ROWS, *SYSTEM_ROWS):
            y = [float(np.linalg.norm(p["system_drift_deg_hr"][k])) for p in pts]
            if max(y) >= 0.01 * max(p["total_deg_hr"] for p in pts):
                ax.plot(x, y, "--", lw=1.2, label=k.replace("_", " "))
    o = result.optimum
    if o["values"] is not None:
        ax.plot([o["values"][key]], [o["total_deg_hr"]], "o", ms=9, mfc="none", mec="r", label="optimum")
    if result.multibody:
        ax.plot(
            [m["values"][key] for m in result.multibody],
            [m["total_deg_hr"] for m in result.multibody if "total_deg_hr" in m],
            "s",
            ms=7,
            mfc="none",
            mec="b",
            label="multibody points (on the curve; sensor check in the table)",
        )
    if par.log:
        ax.set_xscale("log")
    ax.set_xlabel(par.label)
    ax.set_ylabel("system drift (deg/hr)")
    ax.set_ylim(bottom=0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(title or f"{result.environment}: system drift against {key}")
    fig.tight_layout()
    try:
        out = files.save_figure(fig, path)
    finally:
        plt.close(fig)
    return out


def values_from_spec(spec: str) -> list[float]:
    """'LO:HI:N' (log-spaced for log parameters' sweeps if LO > 0 and 'log' appended: LO:HI:N:log)
    or a comma list 'A,B,C'."""
    try:
        if ":" in spec:
            parts = spec.split(":")
            lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
            scale = parts[3].strip().lower() if len(parts) > 3 else "lin"
            if scale not in ("lin", "log"):
                raise TradeError(f"values {spec!r}: the fourth field must be log or lin, got {parts[3]!r}")
            log = scale == "log"
            if n < 1 or not (math.isfinite(lo) and math.isfinite(hi)) or len(parts) > 4:
                raise ValueError
            if n > MAX_POINTS:
                raise TradeError(f"values {spec!r}: {n} values, above the limit of {MAX_POINTS} per parameter")
            if log and not (lo > 0 and hi > 0):
                raise ValueError
            return (np.geomspace(lo, hi, n) if log else np.linspace(lo, hi, n)).tolist()
        out = [float(x) for x in spec.split(",") if x.strip()]
        if len(out) > MAX_POINTS:
            raise TradeError(f"values: {len(out)} values, above the limit of {MAX_POINTS} per parameter")
        return out
    except TradeError:
        raise
    except ValueError:
        raise TradeError(f"values {spec!r}: expected LO:HI:N[:log] or a comma list of numbers") from None

"""The test station: a local-level frame at a latitude, the Earth's rate and gravity on the case,
a dividing head that holds the case in orientations, a rate table and (tdfg.lab.vibration) a shaker.

Frames: the MuJoCo world is the station's local-level frame, x East, y North, z Up (ENU). Gravity
acts along -z with the stated magnitude; the Earth's rate is (0, W_E cos(lat), W_E sin(lat)) in it.
The world is taken as inertial over a test: over a window of T seconds the local vertical turns by
W_E T (7e-6 rad over 0.1 s), which moves a g-sensitive drift by that fraction at most.

A position is the case attitude in the local-level frame, a rotation matrix whose columns are the
case axes (x, y input axes; z the spin axis) in ENU. On the dividing head the case turns with the
Earth: in case axes a constant rate R^T W_E, and gravity R^T g.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from tdfg import motion as mo
from tdfg.errors import TdfgValueError
from tdfg.lab import catalogue
from tdfg.model import ModelOptions
from tdfg.units import STANDARD_GRAVITY_M_S2

#: Earth's sidereal rotation rate, rad/s (WGS 84).
EARTH_RATE_RAD_S = 7.292115e-5
#: Standard gravity, m/s^2 (the station's default; a test states the value it used).

_DIRECTIONS = {
    "E": (1.0, 0.0, 0.0),
    "W": (-1.0, 0.0, 0.0),
    "N": (0.0, 1.0, 0.0),
    "S": (0.0, -1.0, 0.0),
    "U": (0.0, 0.0, 1.0),
    "D": (0.0, 0.0, -1.0),
}


class LabError(TdfgValueError):
    """A station, position or test setting that cannot give a correct measurement."""


#: The coarsest physics time step a station takes, s: the response's, step's and tuned speed's
#: time-step terms (tdfg.lab.response, tdfg.lab.step) are bounds measured at 2e-5 s, and the
#: response's grows faster than the step there (docs/lab.md, "Frequency response").
MAX_TIMESTEP_S = 2e-5


@dataclass(frozen=True)
class Station:
    """Where the tests run. Settle times come from the loop's slowest closed-loop pole
    (tdfg.closedloop.ClosedLoop.default_settle_s).

    Parameters
    ----------
    latitude_rad : float
        the station's latitude, rad, in [-pi/2, pi/2]
    gravity_m_s2 : float
        the magnitude of gravity, m/s^2, in [0, 100] (down, -z of the local-level frame)
    earth_rate_rad_s : float
        the Earth's rotation rate, rad/s (default WGS 84's sidereal rate), below 1e-2
    timestep_s : float
        the physics time step, s (tdfg.model.ModelOptions checks it)
    compliance_model : str
        how a rotor compliance enters: ``quasi_static`` or ``sprung`` (tdfg.model.ModelOptions)
    window_s : float
        the measured window per run, s, positive
    gravity_turns : bool
        gravity fixed in the local-level frame, which turns in the (inertial) world at the Earth's
        rate (tdfg.lab.frame); False holds it fixed in the world, for comparison only: a held case
        then sees a false horizontal specific force growing as g W_E cos(lat) t

    Raises
    ------
    LabError
        a latitude, gravity, Earth rate or window out of range, or a time step coarser than
        MAX_TIMESTEP_S
    ModelError
        a time step or compliance model the model builder refuses
    """

    latitude_rad: float = math.radians(catalogue.STATION_LATITUDE_DEG)
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2
    earth_rate_rad_s: float = EARTH_RATE_RAD_S
    timestep_s: float = catalogue.STATION_TIMESTEP_S
    compliance_model: str = "quasi_static"
    window_s: float = 0.1
    gravity_turns: bool = True

    def __post_init__(self) -> None:
        if not (math.isfinite(self.latitude_rad) and abs(self.latitude_rad) <= math.pi / 2):
            raise LabError(f"latitude_rad: must lie in [-pi/2, pi/2], got {self.latitude_rad!r}")
        if not (math.isfinite(self.gravity_m_s2) and 0.0 <= self.gravity_m_s2 <= 100.0):
            raise LabError(f"gravity_m_s2: must lie in [0, 100] m/s^2, got {self.gravity_m_s2!r}")
        if not (math.isfinite(self.earth_rate_rad_s) and abs(self.earth_rate_rad_s) < 1e-2):
            raise LabError(f"earth_rate_rad_s: must be finite and below 1e-2 rad/s, got {self.earth_rate_rad_s!r}")
        if not (math.isfinite(self.window_s) and self.window_s > 0):
            raise LabError(f"window_s: must be a positive number of seconds, got {self.window_s!r}")
        ModelOptions(timestep_s=self.timestep_s, compliance_model=self.compliance_model)  # validates both
        if self.timestep_s > MAX_TIMESTEP_S:
            raise LabError(
                f"timestep_s: {self.timestep_s!r} s is coarser than {MAX_TIMESTEP_S} s, the largest step at which "
                "the sheet's time-step tolerances were measured (docs/lab.md): its verdicts would fail good gyros"
            )

    def earth_rate_local(self) -> np.ndarray:
        """The Earth's rate (3,) in the local-level frame (East, North, Up), rad/s."""
        lat = self.latitude_rad
        return self.earth_rate_rad_s * np.array([0.0, math.cos(lat), math.sin(lat)])

    def gravity_local(self) -> np.ndarray:
        """Gravity (3,) in the local-level frame (East, North, Up), m/s^2."""
        return np.array([0.0, 0.0, -self.gravity_m_s2])

    def options(self) -> ModelOptions:
        """The model options of a run at this station: the driven platform in its gravity.

        Returns
        -------
        ModelOptions
        """
        return ModelOptions(
            platform="driven",
            timestep_s=self.timestep_s,
            gravity_m_s2=tuple(self.gravity_local()),
            compliance_model=self.compliance_model,
        )

    def closed_loop(self, gyro, loop, output_rate_hz: float = 1000.0):
        """The gyro under its loop at this station, output at output_rate_hz: a lab.frame.StationLoop
        (gravity turning with the local-level frame), or a plain ClosedLoop where gravity_turns is False."""
        from tdfg.closedloop import ClosedLoop
        from tdfg.lab.frame import StationLoop

        if not self.gravity_turns:
            return ClosedLoop(gyro, loop, self.options(), output_rate_hz=output_rate_hz)
        return StationLoop(gyro, loop, self.options(), output_rate_hz, self.earth_rate_local())

    def conditions(self) -> dict:
        """The test conditions, for a report's header.

        Returns
        -------
        dict
            latitude (deg), gravity, Earth rate, frame, time step, compliance model, window.
        """
        return {
            "latitude_deg": math.degrees(self.latitude_rad),
            "gravity_m_s2": self.gravity_m_s2,
            "earth_rate_rad_s": self.earth_rate_rad_s,
            "frame": "local level, x East, y North, z Up",
            "timestep_s": self.timestep_s,
            "compliance_model": self.compliance_model,
            "window_s": self.window_s,
            "gravity": "fixed in the local-level frame, turning with the Earth"
            if self.gravity_turns
            else "fixed in the world (not turning with the Earth)",
        }


@dataclass(frozen=True)
class Position:
    """A case attitude on the dividing head: `matrix` (3, 3), columns the case x, y, z axes in ENU."""

    name: str
    matrix: tuple[tuple[float, ...], ...] = field(repr=False)

    @property
    def rotation(self) -> np.ndarray:
        return np.asarray(self.matrix, float)

    def quat(self) -> np.ndarray:
        """(4,) MuJoCo (w, x, y, z) of the case attitude."""
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, self.rotation.flatten())
        return q

    def specific_force_case(self, station: Station) -> np.ndarray:
        """(3,) specific force on the held case, case axes, m/s^2 (f = -g: up, +g)."""
        return self.rotation.T @ -station.gravity_local()

    def earth_rate_case(self, station: Station) -> np.ndarray:
        """(3,) the Earth's rate in case axes, rad/s."""
        return self.rotation.T @ station.earth_rate_local()


def position(name: str, x: str | np.ndarray, z: str | np.ndarray) -> Position:
    """The position with case x along `x` and the spin axis z along `z` (ENU vectors or letters
    E, N, U, W, S, D); y = z cross x. The two must be orthogonal."""
    xv = np.asarray(_DIRECTIONS[x] if isinstance(x, str) else x, float)
    zv = np.asarray(_DIRECTIONS[z] if isinstance(z, str) else z, float)
    xv, zv = xv / np.linalg.norm(xv), zv / np.linalg.norm(zv)
    if abs(xv @ zv) > 1e-12:
        raise LabError(f"position {name!r}: case x and spin axis z must be orthogonal, got x.z = {xv @ zv:.3g}")
    yv = np.cross(zv, xv)
    r = np.column_stack([xv, yv, zv])
    return Position(name, tuple(tuple(float(v) for v in row) for row in r))


def tilted(name: str, base: Position, case_axis: int, angle_rad: float) -> Position:
    """`base` turned by angle_rad about its own case axis `case_axis` (0, 1, 2)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    i, j = [(1, 2), (2, 0), (0, 1)][case_axis]
    rot = np.eye(3)
    rot[i, i], rot[i, j], rot[j, i], rot[j, j] = c, -s, s, c
    r = base.rotation @ rot
    return Position(name, tuple(tuple(float(v) for v in row) for row in r))


@dataclass(frozen=True)
class Held(mo.ConstantRate):
    """The case held in a position, turning with the Earth: a constant rate in case axes from the
    position's attitude (``initial_quat``)."""

    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    label: str = ""

    def initial_quat(self):
        return np.asarray(self.quat, float)

    def describe(self):
        return f"held {self.label} (Earth rate [{self.rate_rad_s[0]:.4g}, {self.rate_rad_s[1]:.4g}, " + (
            f"{self.rate_rad_s[2]:.4g}] rad/s)"
        )


def held(station: Station, pos: Position) -> Held:
    """The motion of the case in `pos` on the dividing head."""
    return Held(tuple(pos.earth_rate_case(station)), tuple(pos.quat()), pos.name)


@dataclass(frozen=True)
class TableRate(mo.Motion):
    """The case on a rate table whose axis is the local vertical, turning at `rate_rad_s` (about
    Up, right-handed), in `pos` at t = 0 with its case axis `table_axis` vertical, and with the
    Earth. In case axes the rate is w e_a + R_a(-w t) u + (W_E . e_a) e_a, u the Earth rate's part
    across the table axis at t = 0 (it turns backwards at the table rate): constant plus a line
    at w, Re(U exp(i w t)) with U = u + i (e_a x u)."""

    rate_rad_s: float = 0.0
    table_axis: int = 0
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    earth_case_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    label: str = ""

    def _parts(self):
        e = np.zeros(3)
        e[self.table_axis] = 1.0
        w_e = np.asarray(self.earth_case_rad_s, float)
        along = (w_e @ e) * e
        u = w_e - along
        return e, along, u, np.cross(e, u)

    def angular_rate(self, t):
        e, along, u, b = self._parts()
        t = np.atleast_1d(np.asarray(t, float))
        w = self.rate_rad_s
        return (w * e + along)[None, :] + np.cos(w * t)[:, None] * u - np.sin(w * t)[:, None] * b

    def angular_accel(self, t):
        _, _, u, b = self._parts()
        t = np.atleast_1d(np.asarray(t, float))
        w = self.rate_rad_s
        return -w * np.sin(w * t)[:, None] * u - w * np.cos(w * t)[:, None] * b

    def initial_quat(self):
        return np.asarray(self.quat, float)

    def max_frequency_rad_s(self):
        return abs(self.rate_rad_s)

    def lines(self):
        e, along, u, b = self._parts()
        u0 = np.zeros(6, complex)
        u0[:3] = self.rate_rad_s * e + along
        out = [(0.0, u0)]
        if self.rate_rad_s != 0.0 and np.any(u):
            u1 = np.zeros(6, complex)
            u1[:3] = u + 1j * b
            out.append((abs(self.rate_rad_s), u1 if self.rate_rad_s > 0 else np.conj(u1)))
        return out

    def constant_rate_rad_s(self):
        return None

    def mean_rate_rad_s(self, t0_s: float, t1_s: float) -> np.ndarray:
        """(3,) the exact mean case rate over [t0, t1], rad/s: the known input of a window."""
        e, along, u, b = self._parts()
        w = self.rate_rad_s
        if w == 0.0:
            return along + u
        span = t1_s - t0_s
        ci = (math.sin(w * t1_s) - math.sin(w * t0_s)) / (w * span)
        si = (math.cos(w * t0_s) - math.cos(w * t1_s)) / (w * span)
        return w * e + along + ci * u - si * b

    def describe(self):
        return f"rate table {self.rate_rad_s:.6g} rad/s about case {'xyz'[self.table_axis]} ({self.label})"


def table_rate(station: Station, pos: Position, rate_rad_s: float) -> TableRate:
    """The case in `pos` on the rate table turning at rate_rad_s; `pos` must hold one case axis
    vertical (it becomes the table axis)."""
    up = pos.rotation.T @ np.array([0.0, 0.0, 1.0])
    axis = int(np.argmax(np.abs(up)))
    if abs(abs(up[axis]) - 1.0) > 1e-9:
        raise LabError(f"position {pos.name!r}: the rate table needs a case axis vertical")
    # the table turns about Up; in case axes that is sign(up_a) e_a
    return TableRate(
        float(rate_rad_s * np.sign(up[axis])), axis, tuple(pos.quat()), tuple(pos.earth_rate_case(station)), pos.name
    )


# --------------------------------------------------------------------------- one reading

#: Batches over which a window's standard error is taken (batch means: the output is correlated
#: over the loop's time constants, shorter than a batch of a window of 0.05 s or more).
BATCHES = 5


@dataclass(frozen=True)
class Reading:
    """What one run of the gyro at the station gave over its measured window [t0, t1].

    indicated_rate_rad_s (2,): mean indicated rate, case x and y (the loop's torque / H_c);
    std_error_rad_s (2,): its standard error, from the batch means of the drift; true_rate_rad_s (3,): the mean
    case rate read from the simulated case; specific_force_m_s2 (3,): the case accelerometer's mean."""

    motion: str
    t0_s: float
    t1_s: float
    indicated_rate_rad_s: np.ndarray
    std_error_rad_s: np.ndarray
    true_rate_rad_s: np.ndarray
    specific_force_m_s2: np.ndarray
    faults: tuple[str, ...] = ()
    # (2,) indicated - true, the constant of a least-squares fit with the motion's line and its
    # second harmonic (a window that is no whole number of periods of a line, such as the spin
    # frequency's on the loop's sample grid, leaves part of the linear response in a plain mean)
    drift_fit_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def to_dict(self) -> dict:
        return {
            "motion": self.motion,
            "window_s": [self.t0_s, self.t1_s],
            "indicated_rate_rad_s": self.indicated_rate_rad_s.tolist(),
            "std_error_rad_s": self.std_error_rad_s.tolist(),
            "true_rate_rad_s": self.true_rate_rad_s.tolist(),
            "specific_force_m_s2": self.specific_force_m_s2.tolist(),
            "faults": list(self.faults),
            "drift_fit_rad_s": self.drift_fit_rad_s.tolist(),
        }


def read(
    gyro,
    loop,
    station: Station,
    motion: mo.Motion,
    window_s: float | None = None,
    settle_s: float | None = None,
    output_rate_hz: float = 1000.0,
) -> Reading:
    """Run the gyro under its loop at the station under `motion`, settle, then read one window.

    A runner task (see :func:`read_task`). The standard error is that of the window's mean drift
    (indicated - true per output interval) from BATCHES batch means; under a motion with a line,
    the line and its second harmonic are fitted out first (drift_fit_rad_s).

    Parameters
    ----------
    gyro : Gyro
        the gyro
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station (gravity, time step, compliance model, default window)
    motion : tdfg.motion.Motion
        the case motion, case axes (such as :func:`held`, :func:`table_rate`)
    window_s : float, optional
        the measured window, s (default the station's)
    settle_s : float, optional
        the settling before it, s (default 12 time constants of the slowest closed-loop pole)
    output_rate_hz : float
        the output rate of the recorded increments, Hz

    Returns
    -------
    Reading
        the window's mean indicated, true and specific-force readings, the drift's standard
        error and fitted constant, and the run's faults

    Raises
    ------
    TdfgError
        the closed loop's refusal of the gyro, loop or motion (tdfg.closedloop.ClosedLoop.run)
    """
    cl = station.closed_loop(gyro, loop, output_rate_hz)
    window = station.window_s if window_s is None else window_s
    res = cl.run(motion, window, settle_s=settle_s, record=True, progress=False)
    dt = 1.0 / output_rate_hz
    # the standard error of the window's mean indicated rate is that of its drift (indicated - true
    # per output interval): the input itself is deterministic and known
    t_end, inc = drift_series(res, output_rate_hz)  # (k,), (k, 2)
    drift_fit, se = window_drift(t_end - 0.5 * dt, inc, motion.max_frequency_rad_s())
    s = res.stats
    return Reading(
        motion.describe(),
        float(res.settle_s),
        float(res.settle_s + window),
        s.mean_indicated_rate_rad_s.copy(),
        se,
        s.mean_true_rate_rad_s.copy(),
        s.mean_specific_force_m_s2.copy(),
        tuple(res.faults()),
        np.asarray(drift_fit, float),
    )


def window_drift(t_s: np.ndarray, drift_rad_s: np.ndarray, line_rad_s: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A window's mean drift and its standard error from a (k, 2) drift series at times t_s (the
    output intervals' middles): under a motion with a line (line_rad_s > 0) the constant of a
    least-squares fit with the line and its second harmonic (a window that is no whole number of
    periods, such as the spin frequency's on the loop's sample grid, leaves part of the linear
    response in a plain mean), else the plain mean; the standard error from BATCHES batch means of
    what the fit leaves (the output is correlated over the loop's time constants)."""
    inc = np.asarray(drift_rad_s, float)
    if line_rad_s > 0:
        # the tracking error of a vibration is deterministic: its lines (and their second harmonics)
        # are fitted out before the batches, which would otherwise hold parts of periods
        basis = [np.ones_like(t_s)]
        for w in (line_rad_s, 2 * line_rad_s):
            basis += [np.cos(w * t_s), np.sin(w * t_s)]
        b = np.column_stack(basis)
        coef, *_ = np.linalg.lstsq(b, inc, rcond=None)
        inc = inc - b[:, 1:] @ coef[1:]
        drift_fit = coef[0]
    else:
        drift_fit = inc.mean(axis=0)
    k = (len(inc) // BATCHES) * BATCHES
    batches = inc[:k].reshape(BATCHES, -1, 2).mean(axis=1)
    return np.asarray(drift_fit, float), batches.std(axis=0, ddof=1) / math.sqrt(BATCHES)


def drift_series(res, output_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(end times (k,) s, drift (k, 2) rad/s): indicated - true rate over each output interval of a
    recorded closed-loop run (tdfg.closedloop.RunResult) after its settling."""
    a = res.arrays()
    dt = 1.0 / output_rate_hz
    sel = a["time_s"] > res.settle_s + 0.5 * dt
    return a["time_s"][sel], (a["indicated_increment_rad"][sel] - a["true_increment_rad"][sel, :2]) / dt


def settle_time_s(gyro, loop, time_constants: float = 12.0) -> float:
    """`time_constants` of the slowest closed-loop pole (tdfg.loop.closed_loop_poles), s: 12 is
    the closed loop's default (a transient left at e^-12 of itself)."""
    from tdfg import loop as loop_mod

    return time_constants / float(np.min(np.abs(loop_mod.closed_loop_poles(gyro, loop).real)))


def read_task(
    gyro, loop, station: Station, motion: mo.Motion, window_s: float | None = None, settle_s: float | None = None
):
    """The runner task of :func:`read` (tdfg.runner), its cost the simulated seconds."""
    from tdfg import runner

    return runner.task(
        read,
        cost=(station.window_s if window_s is None else window_s) + (settle_s or 0.1),
        gyro=gyro,
        loop=loop,
        station=station,
        motion=motion,
        window_s=window_s,
        settle_s=settle_s,
    )


@dataclass(frozen=True)
class DividingHead(mo.Motion):
    """The dividing head turning the case through a sequence of positions: from `start` (a
    position's quaternion) it holds for hold_s, then turns by each of `turns_rad` about the case
    axis `axis` (the axis stays put while the case turns about it), the rate a raised cosine
    (Delta/T)(1 - cos(2 pi tau/T)) over turn_s, holding hold_s after each. The Earth's rate is left
    out: this motion is for replays of the sequence, not for measuring."""

    start: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    axis: int = 1
    turns_rad: tuple[float, ...] = ()
    hold_s: float = 0.2
    turn_s: float = 1.0

    def _segment(self, t: np.ndarray):
        period = self.hold_s + self.turn_s
        k = np.floor((t - self.hold_s) / period).astype(int)
        tau = t - self.hold_s - k * period
        turning = (k >= 0) & (k < len(self.turns_rad)) & (tau < self.turn_s)
        delta = np.array(self.turns_rad + (0.0,))[np.clip(k, 0, len(self.turns_rad))]
        return turning, tau, delta

    def angular_rate(self, t):
        t = np.atleast_1d(np.asarray(t, float))
        turning, tau, delta = self._segment(t)
        w = np.where(turning, delta / self.turn_s * (1 - np.cos(2 * math.pi * tau / self.turn_s)), 0.0)
        out = np.zeros((len(t), 3))
        out[:, self.axis] = w
        return out

    def angular_accel(self, t):
        t = np.atleast_1d(np.asarray(t, float))
        turning, tau, delta = self._segment(t)
        a = np.where(
            turning, delta / self.turn_s * (2 * math.pi / self.turn_s) * np.sin(2 * math.pi * tau / self.turn_s), 0.0
        )
        out = np.zeros((len(t), 3))
        out[:, self.axis] = a
        return out

    def initial_quat(self):
        return np.asarray(self.start, float)

    def max_frequency_rad_s(self):
        return 2 * math.pi / self.turn_s

    def duration_s(self) -> float:
        return self.hold_s + len(self.turns_rad) * (self.turn_s + self.hold_s)

    def peak_rate_rad_s(self) -> float:
        return 2 * max((abs(d) for d in self.turns_rad), default=0.0) / self.turn_s

    def describe(self):
        turns = ", ".join(f"{math.degrees(d):g}" for d in self.turns_rad)
        return f"dividing head: turns of [{turns}] deg about case {'xyz'[self.axis]}, {self.turn_s:g} s each"

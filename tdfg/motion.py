"""Case motion: what the platform is commanded to do, in case axes and SI units.

A motion gives, at any time, the commanded case angular rate and angular acceleration (case axes,
rad/s and rad/s^2) and the commanded linear acceleration and velocity of the case origin
(world axes, m/s^2 and m/s), plus the initial attitude. Motions add (``a + b``). The platform
driver (tdfg.closedloop) follows them through real joints; the *truth* a gyro is judged against
is read back from the simulated case, never taken from here.

Every quantity is vectorised over time: arrays of shape (k,) in, (k, 3) out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tdfg.errors import TdfgValueError


class MotionError(TdfgValueError):
    """Invalid motion; the message names the parameter and the reason.

    Raised by the motions' constructors (a bad axis, amplitude, frequency or history), and by
    ``Motion.lines`` for a motion with no closed-form lines; also a ``ValueError``.
    """


def _vec3(name: str, v) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise MotionError(f"{name}: expected three finite numbers, got {v!r}")
    return a


def _check_sine(m, amplitude_key: str) -> None:
    """Shared validation of the one-axis sinusoids; normalises the axis to 0, 1, 2."""
    object.__setattr__(m, "axis", _axis("axis", m.axis))
    if not (math.isfinite(m.frequency_hz) and m.frequency_hz > 0):
        raise MotionError(f"frequency_hz: must be positive, got {m.frequency_hz!r}")
    if not math.isfinite(getattr(m, amplitude_key)):
        raise MotionError(f"{amplitude_key}: must be finite, got {getattr(m, amplitude_key)!r}")
    if not math.isfinite(m.phase_rad):
        raise MotionError(f"phase_rad: must be finite, got {m.phase_rad!r}")


def _on_axis(axis: int, t, values: np.ndarray) -> np.ndarray:
    out = np.zeros((np.size(t), 3))
    out[:, axis] = values
    return out


def _axis(name: str, axis) -> int:
    if isinstance(axis, str):
        if axis not in "xyz" or len(axis) != 1:
            raise MotionError(f"{name}: axis must be x, y or z, got {axis!r}")
        return "xyz".index(axis)
    if axis not in (0, 1, 2):
        raise MotionError(f"{name}: axis must be 0, 1 or 2, got {axis!r}")
    return int(axis)


@dataclass(frozen=True)
class Component:
    """One frequency line of a motion: the signals are Re(phasor exp(i w t))."""

    frequency_rad_s: float
    phasor: np.ndarray  # (6,) complex: W_x, W_y, W_z (rad/s), f_x, f_y, f_z (m/s^2), case axes


@dataclass(frozen=True)
class Motion:
    """A commanded case motion; this base class is rest. Subclasses override what they contribute.

    A new motion type is one subclass: the time functions below drive the platform, and
    ``lines`` (its frequency content) and ``mean_angular_accel_rad_s2`` let the closed-form error
    model (tdfg.errormodel) treat it. Motions add: ``a + b``.

    Raises
    ------
    MotionError
        From ``lines`` for a motion without closed-form frequency lines (the error model then
        needs a spectrum), and from the subclasses' constructors for bad parameters.
    """

    def angular_rate(self, t: np.ndarray) -> np.ndarray:
        """The commanded case angular rate, case axes.

        Parameters
        ----------
        t : (k,) ndarray of float
            Times, s.

        Returns
        -------
        (k, 3) ndarray of float
            rad/s, one row per time.
        """
        return np.zeros((np.size(t), 3))

    def angular_accel(self, t: np.ndarray) -> np.ndarray:
        """The commanded case angular acceleration, case axes.

        Parameters
        ----------
        t : (k,) ndarray of float
            Times, s.

        Returns
        -------
        (k, 3) ndarray of float
            rad/s^2, one row per time.
        """
        return np.zeros((np.size(t), 3))

    def linear_accel(self, t: np.ndarray) -> np.ndarray:
        """The commanded linear acceleration of the case origin, world axes (gravity not included).

        Parameters
        ----------
        t : (k,) ndarray of float
            Times, s.

        Returns
        -------
        (k, 3) ndarray of float
            m/s^2, one row per time.
        """
        return np.zeros((np.size(t), 3))

    def linear_velocity(self, t: np.ndarray) -> np.ndarray:
        """The commanded linear velocity of the case origin, world axes.

        Parameters
        ----------
        t : (k,) ndarray of float
            Times, s.

        Returns
        -------
        (k, 3) ndarray of float
            m/s, one row per time.
        """
        return np.zeros((np.size(t), 3))

    def initial_quat(self) -> np.ndarray:
        """The initial case attitude.

        Returns
        -------
        (4,) ndarray of float
            Unit quaternion, MuJoCo order (w, x, y, z).
        """
        return np.array([1.0, 0.0, 0.0, 0.0])

    def max_frequency_rad_s(self) -> float:
        """The highest angular frequency the motion carries (what the loop's sampling must resolve).

        Returns
        -------
        float
            rad/s (0 for a motion without oscillation).
        """
        return 0.0

    def lines(self) -> list[tuple[float, np.ndarray]]:
        """The motion's frequency lines: W and the case's linear acceleration a are Re(U exp(i w t)).

        The specific force's gravity part is added by ``components``. A subclass that has lines
        overrides this; one that has none raises MotionError, so that the error model never takes
        an unknown motion for rest.

        Returns
        -------
        list of (float, (6,) ndarray of complex)
            (w rad/s >= 0, U): W_x, W_y, W_z (rad/s, case axes), a_x, a_y, a_z (m/s^2).

        Raises
        ------
        MotionError
            For a motion without closed-form lines.
        """
        if type(self) is Motion:
            return []
        raise MotionError(f"{self.describe()}: no closed-form frequency lines; give a spectrum instead")

    def mean_angular_accel_rad_s2(self) -> np.ndarray:
        """The mean case angular acceleration: non-zero only for rate ramps, whose growing rate
        has no spectrum.

        Returns
        -------
        (3,) ndarray of float
            rad/s^2, case axes.
        """
        return np.zeros(3)

    def ramp_centre_s(self) -> float | None:
        """The zero crossing of the motion's rate ramp.

        Returns
        -------
        float or None
            s; None for a motion without a ramp.
        """
        return None

    def constant_rate_rad_s(self) -> np.ndarray | None:
        """The case rate of a constant-rate motion without translation (rest included: a free
        platform can be released at it).

        Returns
        -------
        (3,) ndarray of float or None
            rad/s, case axes; None for any other motion.
        """
        return np.zeros(3) if type(self) is Motion else None

    def components(self, gravity_m_s2=(0.0, 0.0, -9.81)) -> list[Component]:
        """The motion as frequency components sorted by frequency, lines at one frequency summed.

        The specific force of a non-rotating case is a - g; the rotation of g by the angular motion
        is second order and left out. A rate ramp is taken over a window centred on its zero
        crossing: zero mean rate (its acceleration is in ``mean_angular_accel_rad_s2``).

        Parameters
        ----------
        gravity_m_s2 : (3,) sequence of float
            Gravity, m/s^2, world axes.

        Returns
        -------
        list of Component
            (w rad/s, (6,) complex phasor of W rad/s and f m/s^2), the DC one first.

        Raises
        ------
        MotionError
            For a motion without closed-form lines.
        """
        parts: dict[float, np.ndarray] = {0.0: np.zeros(6, complex)}
        parts[0.0][3:] = -np.asarray(gravity_m_s2, float)
        for w, u in self.lines():
            parts[w] = parts.get(w, np.zeros(6, complex)) + u
        return [Component(w, u) for w, u in sorted(parts.items())]

    def __add__(self, other: Motion) -> Motion:
        return Combined((self, other))

    def describe(self) -> str:
        """The motion in words, for tables and results.

        Returns
        -------
        str
            E.g. "constant rate [0.1, 0, 0] rad/s".
        """
        return "at rest"


def _line(w: float, index: int, value: complex) -> list[tuple[float, np.ndarray]]:
    u = np.zeros(6, complex)
    u[index] = value
    return [(w, u)]


@dataclass(frozen=True)
class Combined(Motion):
    parts: tuple[Motion, ...] = ()

    def __post_init__(self) -> None:
        quats = [p.initial_quat() for p in self.parts if not np.allclose(p.initial_quat(), [1, 0, 0, 0])]
        if len(quats) > 1:
            raise MotionError("motion: at most one part may set the initial attitude (coning)")

    def angular_rate(self, t):
        return sum((p.angular_rate(t) for p in self.parts), start=np.zeros((np.size(t), 3)))

    def angular_accel(self, t):
        return sum((p.angular_accel(t) for p in self.parts), start=np.zeros((np.size(t), 3)))

    def linear_accel(self, t):
        return sum((p.linear_accel(t) for p in self.parts), start=np.zeros((np.size(t), 3)))

    def linear_velocity(self, t):
        return sum((p.linear_velocity(t) for p in self.parts), start=np.zeros((np.size(t), 3)))

    def initial_quat(self):
        for p in self.parts:
            q = p.initial_quat()
            if not np.allclose(q, [1, 0, 0, 0]):
                return q
        return np.array([1.0, 0.0, 0.0, 0.0])

    def max_frequency_rad_s(self):
        return max((p.max_frequency_rad_s() for p in self.parts), default=0.0)

    def lines(self):
        return [line for p in self.parts for line in p.lines()]

    def constant_rate_rad_s(self):
        rates = [p.constant_rate_rad_s() for p in self.parts]
        return None if any(r is None for r in rates) else sum(rates, start=np.zeros(3))

    def mean_angular_accel_rad_s2(self):
        return sum((p.mean_angular_accel_rad_s2() for p in self.parts), start=np.zeros(3))

    def ramp_centre_s(self):
        return next((c for p in self.parts if (c := p.ramp_centre_s()) is not None), None)

    def __add__(self, other):
        return Combined(self.parts + (other,))

    def describe(self):
        return " + ".join(p.describe() for p in self.parts)


@dataclass(frozen=True)
class ConstantRate(Motion):
    """A constant case angular rate.

    Parameters
    ----------
    rate_rad_s : (3,) sequence of float
        The rate, rad/s, case axes.

    Raises
    ------
    MotionError
        For anything but three finite numbers.
    """

    rate_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "rate_rad_s", tuple(_vec3("rate_rad_s", self.rate_rad_s)))

    def angular_rate(self, t):
        return np.tile(np.asarray(self.rate_rad_s), (np.size(t), 1))

    def lines(self):
        u = np.zeros(6, complex)
        u[:3] = self.rate_rad_s
        return [(0.0, u)]

    def constant_rate_rad_s(self):
        return np.asarray(self.rate_rad_s, float)

    def describe(self):
        return "constant rate [{:g}, {:g}, {:g}] rad/s".format(*self.rate_rad_s)


@dataclass(frozen=True)
class AngularSine(Motion):
    """A sinusoidal case rate about one case axis: amplitude sin(2 pi f t + phase).

    Parameters
    ----------
    axis : {"x", "y", "z", 0, 1, 2}
        The case axis.
    amplitude_rad_s : float
        Rate amplitude, rad/s.
    frequency_hz : float
        Frequency, Hz (> 0).
    phase_rad : float
        Phase, rad.

    Raises
    ------
    MotionError
        For an unknown axis, a frequency that is not positive, or a non-finite amplitude or phase.
    """

    axis: int | str = 0
    amplitude_rad_s: float = 0.0
    frequency_hz: float = 1.0
    phase_rad: float = 0.0

    def __post_init__(self):
        _check_sine(self, "amplitude_rad_s")

    def _w(self):
        return 2 * math.pi * self.frequency_hz

    def angular_rate(self, t):
        return _on_axis(self.axis, t, self.amplitude_rad_s * np.sin(self._w() * np.asarray(t) + self.phase_rad))

    def angular_accel(self, t):
        w = self._w()
        return _on_axis(self.axis, t, self.amplitude_rad_s * w * np.cos(w * np.asarray(t) + self.phase_rad))

    def max_frequency_rad_s(self):
        return self._w()

    def lines(self):  # A sin(wt + p) = Re(-i A e^{ip} e^{iwt})
        return _line(self._w(), self.axis, -1j * self.amplitude_rad_s * np.exp(1j * self.phase_rad))

    def describe(self):
        return (
            f"rate {self.amplitude_rad_s:g} rad/s sin(2pi {self.frequency_hz:g} Hz t + "
            f"{self.phase_rad:g}) about {'xyz'[self.axis]}"
        )


@dataclass(frozen=True)
class LinearSine(Motion):
    """A sinusoidal case translation along one world axis: displacement amplitude sin(2 pi f t + phase).

    The case starts at its mean position with the matching velocity.

    Parameters
    ----------
    axis : {"x", "y", "z", 0, 1, 2}
        The world axis.
    amplitude_m : float
        Displacement amplitude, m.
    frequency_hz : float
        Frequency, Hz (> 0).
    phase_rad : float
        Phase, rad.

    Raises
    ------
    MotionError
        For an unknown axis, a frequency that is not positive, or a non-finite amplitude or phase.
    """

    axis: int | str = 0
    amplitude_m: float = 0.0
    frequency_hz: float = 1.0
    phase_rad: float = 0.0

    def __post_init__(self):
        _check_sine(self, "amplitude_m")

    def _w(self):
        return 2 * math.pi * self.frequency_hz

    def linear_velocity(self, t):
        w = self._w()
        return _on_axis(self.axis, t, self.amplitude_m * w * np.cos(w * np.asarray(t) + self.phase_rad))

    def linear_accel(self, t):
        w = self._w()
        return _on_axis(self.axis, t, -self.amplitude_m * w * w * np.sin(w * np.asarray(t) + self.phase_rad))

    def max_frequency_rad_s(self):
        return self._w()

    def lines(self):  # a = -A w^2 sin(wt + p)
        w = self._w()
        return _line(w, 3 + self.axis, 1j * self.amplitude_m * w * w * np.exp(1j * self.phase_rad))

    def describe(self):
        return f"displacement {self.amplitude_m:g} m sin(2pi {self.frequency_hz:g} Hz t) along {'xyz'[self.axis]}"


@dataclass(frozen=True)
class Coning(Motion):
    """Classical coning of half-angle alpha at rate Omega about the case z (spin) axis, so that the
    oscillating rates fall on the gyro's input axes x, y (docs/relations.md C, axes relabelled x->z,
    y->x, z->y): q(t) = [cos(a/2), sin(a/2) cos Wt, sin(a/2) sin Wt, 0], body rate
    w = [-W sin a sin Wt, W sin a cos Wt, -2 W sin^2(a/2)].

    Parameters
    ----------
    half_angle_rad : float
        Cone half-angle alpha, rad, in [0, pi/2).
    rate_rad_s : float
        Coning rate Omega, rad/s (its sign the sense of the cone).

    Raises
    ------
    MotionError
        For a half-angle outside [0, pi/2) or a non-finite rate.
    """

    half_angle_rad: float = 0.0
    rate_rad_s: float = 0.0

    def __post_init__(self):
        if not (0.0 <= self.half_angle_rad < math.pi / 2):
            raise MotionError(f"half_angle_rad: must lie in [0, pi/2), got {self.half_angle_rad!r}")
        if not math.isfinite(self.rate_rad_s):
            raise MotionError(f"rate_rad_s: must be finite, got {self.rate_rad_s!r}")

    def angular_rate(self, t):
        a, w = self.half_angle_rad, self.rate_rad_s
        t = np.asarray(t)
        out = np.empty((np.size(t), 3))
        out[:, 0] = -w * math.sin(a) * np.sin(w * t)
        out[:, 1] = w * math.sin(a) * np.cos(w * t)
        out[:, 2] = -2 * w * math.sin(a / 2) ** 2
        return out

    def angular_accel(self, t):
        a, w = self.half_angle_rad, self.rate_rad_s
        t = np.asarray(t)
        out = np.zeros((np.size(t), 3))
        out[:, 0] = -w * w * math.sin(a) * np.cos(w * t)
        out[:, 1] = -w * w * math.sin(a) * np.sin(w * t)
        return out

    def attitude(self, t: np.ndarray) -> np.ndarray:
        """q(t), (k, 4), MuJoCo order."""
        a, w = self.half_angle_rad, self.rate_rad_s
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.stack(
            [
                np.full_like(t, math.cos(a / 2)),
                math.sin(a / 2) * np.cos(w * t),
                math.sin(a / 2) * np.sin(w * t),
                np.zeros_like(t),
            ],
            axis=1,
        )

    def initial_quat(self):
        return self.attitude(np.array([0.0]))[0]

    def true_coning_rate_rad_s(self) -> float:
        """Rectified coning rate about the cone axis, W (1 - cos a) = 2 W sin^2(a/2) (docs/relations.md C)."""
        return self.rate_rad_s * (1 - math.cos(self.half_angle_rad))

    def max_frequency_rad_s(self):
        return abs(self.rate_rad_s)

    def lines(self):
        a, w = self.half_angle_rad, self.rate_rad_s
        u = np.zeros(6, complex)
        u[0], u[1] = 1j * w * math.sin(a), w * math.sin(a)
        return [(abs(w), u if w >= 0 else np.conj(u))] + _line(0.0, 2, -2 * w * math.sin(a / 2) ** 2)

    def describe(self):
        return f"coning half-angle {self.half_angle_rad:g} rad at {self.rate_rad_s:g} rad/s about z"


@dataclass(frozen=True)
class RateRamp(Motion):
    """A constant case angular acceleration: rate = alpha (t - centre_s), case axes.

    A window centred on centre_s sees a zero mean rate.

    Parameters
    ----------
    accel_rad_s2 : (3,) sequence of float
        alpha, rad/s^2, case axes.
    centre_s : float
        The time of zero rate, s.

    Raises
    ------
    MotionError
        For anything but three finite numbers as accel_rad_s2.
    """

    accel_rad_s2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    centre_s: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "accel_rad_s2", tuple(_vec3("accel_rad_s2", self.accel_rad_s2)))

    def angular_rate(self, t):
        return np.outer(np.atleast_1d(t) - self.centre_s, self.accel_rad_s2)

    def angular_accel(self, t):
        return np.tile(np.asarray(self.accel_rad_s2), (np.size(t), 1))

    def mean_angular_accel_rad_s2(self):
        return np.asarray(self.accel_rad_s2, float)

    def ramp_centre_s(self):
        return self.centre_s

    def lines(self):  # the growing rate has no spectrum: it enters through its mean acceleration
        return []

    def describe(self):
        return "rate ramp [{:g}, {:g}, {:g}] rad/s^2".format(*self.accel_rad_s2)


def sculling(
    angle_amplitude_rad: float,
    displacement_amplitude_m: float,
    frequency_hz: float,
    rotation_axis: str = "x",
    translation_axis: str = "y",
) -> Motion:
    """Sculling: an angular oscillation about one axis with a translation in phase along another.

    Angle a_e sin(wt) about `rotation_axis` and displacement a_p sin(wt) along `translation_axis`,
    in the sculling phase (docs/relations.md C).

    Parameters
    ----------
    angle_amplitude_rad : float
        a_e, rad.
    displacement_amplitude_m : float
        a_p, m.
    frequency_hz : float
        Frequency, Hz (> 0).
    rotation_axis : {"x", "y", "z"}
        Case axis of the angular oscillation.
    translation_axis : {"x", "y", "z"}
        World axis of the translation.

    Returns
    -------
    Motion
        The sum of an AngularSine and a LinearSine.

    Raises
    ------
    MotionError
        For an unknown axis, a frequency that is not positive, or non-finite amplitudes.
    """
    w = 2 * math.pi * frequency_hz
    return AngularSine(rotation_axis, angle_amplitude_rad * w, frequency_hz, math.pi / 2) + LinearSine(
        translation_axis, displacement_amplitude_m, frequency_hz, 0.0
    )


@dataclass(frozen=True)
class Sampled(Motion):
    """Any 6-DOF history: case angular rate and linear acceleration at sample times.

    Linearly interpolated between the samples and held at the ends; the linear velocity is the
    acceleration's integral (trapezoidal), starting from `initial_velocity_m_s`.

    Parameters
    ----------
    time_s : (k,) ndarray of float
        Sample times, s, strictly increasing, k >= 2.
    rate_rad_s : (k, 3) ndarray of float
        Case angular rate, rad/s, case axes.
    accel_m_s2 : (k, 3) ndarray of float
        Linear acceleration of the case origin, m/s^2, world axes (gravity not included).
    initial_velocity_m_s : (3,) sequence of float
        Linear velocity at time_s[0], m/s, world axes.

    Raises
    ------
    MotionError
        For fewer than two or non-increasing times, or rates or accelerations of the wrong
        shape or not finite.
    """

    time_s: np.ndarray = field(default_factory=lambda: np.zeros(2))
    rate_rad_s: np.ndarray = field(default_factory=lambda: np.zeros((2, 3)))
    accel_m_s2: np.ndarray = field(default_factory=lambda: np.zeros((2, 3)))
    initial_velocity_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        t = np.asarray(self.time_s, dtype=float)
        w = np.asarray(self.rate_rad_s, dtype=float)
        a = np.asarray(self.accel_m_s2, dtype=float)
        if t.ndim != 1 or len(t) < 2 or not np.all(np.diff(t) > 0):
            raise MotionError("time_s: need at least two strictly increasing sample times")
        for name, x in (("rate_rad_s", w), ("accel_m_s2", a)):
            if x.shape != (len(t), 3) or not np.all(np.isfinite(x)):
                raise MotionError(f"{name}: expected shape ({len(t)}, 3) of finite numbers, got {x.shape}")
        vel = np.concatenate([[np.zeros(3)], np.cumsum(0.5 * (a[1:] + a[:-1]) * np.diff(t)[:, None], axis=0)])
        object.__setattr__(self, "time_s", t)
        object.__setattr__(self, "rate_rad_s", w)
        object.__setattr__(self, "accel_m_s2", a)
        object.__setattr__(self, "_vel", vel + np.asarray(self.initial_velocity_m_s))

    def _interp(self, t, y):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.stack([np.interp(t, self.time_s, y[:, k]) for k in range(3)], axis=1)

    def angular_rate(self, t):
        return self._interp(t, self.rate_rad_s)

    def angular_accel(self, t):
        slope = np.diff(self.rate_rad_s, axis=0) / np.diff(self.time_s)[:, None]
        idx = np.clip(np.searchsorted(self.time_s, np.atleast_1d(t), side="right") - 1, 0, len(slope) - 1)
        inside = (np.atleast_1d(t) >= self.time_s[0]) & (np.atleast_1d(t) < self.time_s[-1])
        return slope[idx] * inside[:, None]

    def linear_accel(self, t):
        return self._interp(t, self.accel_m_s2)

    def linear_velocity(self, t):
        return self._interp(t, self._vel)

    def max_frequency_rad_s(self):
        return math.pi / float(np.min(np.diff(self.time_s)))

    def describe(self):
        return f"sampled history, {len(self.time_s)} samples over {self.time_s[-1] - self.time_s[0]:g} s"


def parse_sine(text: str, kind: str) -> Motion:
    """CLI syntax AXIS:AMPLITUDE:FREQ_HZ[:PHASE_RAD] (rad/s for angular, m for linear)."""
    parts = text.split(":")
    if len(parts) not in (3, 4):
        raise MotionError(f"--{kind} {text!r}: expected AXIS:AMPLITUDE:FREQ_HZ[:PHASE_RAD]")
    try:
        amp, freq = float(parts[1]), float(parts[2])
        phase = float(parts[3]) if len(parts) == 4 else 0.0
    except ValueError:
        raise MotionError(f"--{kind} {text!r}: amplitude, frequency and phase must be numbers") from None
    cls = AngularSine if kind == "sine" else LinearSine
    return cls(parts[0], amp, freq, phase)


def parse_coning(text: str) -> Motion:
    """CLI syntax HALF_ANGLE_RAD:RATE_RAD_S."""
    parts = text.split(":")
    try:
        a, w = (float(p) for p in parts)
    except ValueError:
        raise MotionError(f"--coning {text!r}: expected HALF_ANGLE_RAD:RATE_RAD_S") from None
    return Coning(a, w)

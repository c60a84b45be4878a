"""Realisations of an environment (E-5) and the vibrating platform's motion they give (E-6).

A realisation is synthesised on the frequency grid k/T of its own duration T: one period of a
periodic, band-limited signal, each bin carrying the bin-integrated spectrum, factorised through
eigen-decompositions (robust to semidefinite matrices), with deterministic eigen-amplitudes and
random phases. realise_followable makes the one a given loop can follow (its lines below
tdfg.loop.max_motion_frequency_hz), refusing one that loses a material part of the variance.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from tdfg import limits
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg.environment.shapes import Part, Table
from tdfg.environment.spectrum import PSD_TOLERANCE, EnvError, refuse_loss


class Environment(Protocol):
    """What a realisation reads of tdfg.environment.Environment (defined above this module's users)."""

    @property
    def name(self) -> str: ...

    @property
    def parts(self) -> tuple[Part, ...]: ...

    @property
    def table(self) -> Table | None: ...

    @property
    def lever_arm_m(self) -> tuple[float, float, float]: ...

    @property
    def accept_band_loss(self) -> bool: ...

    def variance_fraction(self, lo_hz: float, hi_hz: float) -> np.ndarray: ...

    def realise(
        self,
        duration_s: float,
        sample_rate_hz: float,
        seed: int,
        *,
        max_frequency_hz: float | None = None,
        gaussian: bool = False,
    ) -> Realisation: ...


def realise(
    env: Environment,
    duration_s: float,
    sample_rate_hz: float,
    seed: int,
    *,
    max_frequency_hz: float | None = None,
    gaussian: bool = False,
) -> Realisation:
    """One period T = duration_s of a periodic band-limited realisation (E-5).

    Lines at f_k = k / T, k = 1 .. N/2 - 1 (N = T x rate samples; no DC, no Nyquist line), up to
    max_frequency_hz; bin k carries the centre CSD integrated over [f_k - 1/2T, f_k + 1/2T].
    Each parametric part p is an independent process, S_k = sum_p w_pk C_p: C_p = V diag(lambda) V^H
    is factorised once (eigenvalues below 1e-9 of the largest dropped: semidefinite parts are
    fine; bins below 1e-16 of the part's largest skipped) and its phasor is
    sqrt(2 w_pk) V sqrt(lambda) u; a table's bin CSD is eigen-decomposed
    per bin. |u_j| = 1 with random phases (gaussian=True: u complex normal, unit variance), so
    E[Z Z^H] = 2 S_k. The same seed gives bit-identical output (numpy's default Generator)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise EnvError(f"seed: must be a whole number >= 0, got {seed!r}")
    if not (math.isfinite(duration_s) and math.isfinite(sample_rate_hz)):
        raise EnvError(f"realisation: {duration_s!r} s at {sample_rate_hz!r} Hz is not finite")
    limits.check_memory(realisation_bytes(duration_s * sample_rate_hz), f"a realisation of {duration_s:g} s")
    n = int(round(duration_s * sample_rate_hz))
    if not (duration_s > 0 and sample_rate_hz > 0) or n < 8 or abs(n - duration_s * sample_rate_hz) > 1e-6 * n:
        raise EnvError(
            f"realise: duration_s x sample_rate_hz must be a whole number of samples >= 8 "
            f"(got {duration_s!r} s x {sample_rate_hz!r} Hz)"
        )
    period = n / sample_rate_hz
    df = 1.0 / period
    k = np.arange(1, (n + 1) // 2) if n % 2 else np.arange(1, n // 2)
    f = k * df
    if max_frequency_hz is not None:
        keep = f <= max_frequency_hz
        k, f = k[keep], f[keep]
    lo, hi = f - 0.5 * df, f + 0.5 * df
    rng = np.random.default_rng(seed)

    def unit(shape):
        if gaussian:
            return (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)) / math.sqrt(2)
        return np.exp(2j * np.pi * rng.random(shape))

    z = np.zeros((len(f), 6), complex)  # centre phasors
    for p in env.parts:  # S_k = sum_p w_pk C_p: each part factorised once, C_p = L_p L_p^H
        w = np.maximum(p.shape.cumulative(hi) - p.shape.cumulative(lo), 0.0)
        lam, vec = np.linalg.eigh(p.matrix)
        keep = lam > PSD_TOLERANCE * max(lam[-1], 0.0)
        factor = vec[:, keep] * np.sqrt(lam[keep])
        if not _realises(factor, p.matrix):  # a quiet channel lost to the others' units
            factor = _unit_free_factor(p.matrix)
        live = np.nonzero(w > 1e-16 * w.max())[0] if w.size and w.max() > 0 else np.zeros(0, int)
        z[live] += (np.sqrt(2 * w[live])[:, None] * unit((len(live), factor.shape[1]))) @ factor.T
    if env.table is not None:  # a tabulated CSD: one eigen-decomposition per bin that has power
        s = env.table.cumulative(hi) - env.table.cumulative(lo)
        live = np.nonzero(np.abs(s).reshape(len(f), -1).max(axis=1) > 0)[0]
        lam, vec = np.linalg.eigh(s[live])
        lam = np.maximum(lam, 0.0)
        u = unit((len(live), 6))
        zt = np.einsum("kij,kj->ki", vec, np.sqrt(2 * lam) * u)
        for j in np.nonzero(~_realises(vec * np.sqrt(lam)[:, None, :], s[live]))[0]:  # badly scaled bins
            zt[j] = _unit_free_factor(s[live][j]) @ (math.sqrt(2.0) * u[j])
        z[live] += zt
    return Realisation._build(env, n, sample_rate_hz, k, z, seed)


def _realises(factor: np.ndarray, m: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    """Whether factor factor^H reproduces m (stacks too) to `tol` of each entry's scale
    sqrt(m_aa m_bb): unit-free, so a channel far quieter than the others is not lost."""
    d = np.sqrt(np.maximum(np.real(np.einsum("...ii->...i", m)), 0.0))
    scale = d[..., :, None] * d[..., None, :]
    err = np.abs(factor @ np.conj(np.swapaxes(factor, -1, -2)) - m)
    return np.all((err <= tol * scale) | (scale == 0), axis=(-1, -2))  # a silent channel: nothing to realise


def _unit_free_factor(m: np.ndarray) -> np.ndarray:
    """L with L L^H = m, factorised on the coherence-normalised matrix D^-1 m D^-1 (D = sqrt diag)."""
    d = np.sqrt(np.maximum(np.real(np.diag(m)), 0.0))
    inv = np.where(d > 0, 1.0 / np.where(d > 0, d, 1.0), 0.0)
    lam, vec = np.linalg.eigh(inv[:, None] * m * inv[None, :])
    return d[:, None] * vec * np.sqrt(np.maximum(lam, 0.0))[None, :]


def realisation_bytes(samples: float, oversample: int = 4) -> float:
    """Memory a realisation of `samples` samples and its motion table take, bytes (an estimate:
    the time series, the transforms' temporaries and the oversampled motion table)."""
    return float(samples) * 8.0 * (40 + 2 * 12 * oversample)


def realised_fraction(env: Environment, real: Realisation) -> np.ndarray:
    """Fraction of each IMU channel's variance (linear part) a realisation carries: its lines
    k / T, k = 1 .. K, carry the band [1 / 2T, (K + 1/2) / T] (E-5); content below or above it
    is not realised. A channel without variance counts as whole."""
    if len(real.frequency_hz) == 0:
        return np.zeros(6)
    half = 0.5 * (1.0 / real.period_s)
    return env.variance_fraction(half, float(real.frequency_hz[-1]) + half)


def realisable_fraction(
    env: Environment, duration_s: float, sample_rate_hz: float, max_frequency_hz: float | None = None
) -> np.ndarray:
    """realised_fraction of the realisation realise(duration_s, sample_rate_hz, max_frequency_hz=...)
    would give, found without synthesising it: its lines k / T, k = 1 .. K (K below N/2 and at
    most max_frequency_hz x T) carry [1 / 2T, (K + 1/2) / T]. Zeros where it has no line."""
    n = int(round(duration_s * sample_rate_hz))
    if n < 1:
        return np.zeros(6)
    period = n / sample_rate_hz
    df = 1.0 / period
    k = np.arange(1, (n + 1) // 2) if n % 2 else np.arange(1, n // 2)  # the lines, as realise keeps them
    if max_frequency_hz is not None:
        k = k[k * df <= max_frequency_hz]
    if len(k) == 0:
        return np.zeros(6)
    return env.variance_fraction(0.5 * df, float(k[-1] / period) + 0.5 * df)


def _lines_to_time(n: int, k: np.ndarray, z: np.ndarray) -> np.ndarray:
    """x[j] = sum_k Re(z_k exp(2 pi i k j / n)), (n, c) from phasors z (K, c)."""
    spec = np.zeros((z.shape[1], n // 2 + 1), complex)
    spec[:, k] = 0.5 * n * z.T
    return np.fft.irfft(spec, n=n, axis=1).T


@dataclass(frozen=True)
class Realisation:
    """One period of a synthesised environment, sampled at sample_rate_hz (E-5).

    rate_rad_s, angular_accel_rad_s2, specific_force_m_s2: (N, 3), vehicle axes, at the IMU;
    the specific force includes the quadratic lever-arm term W x (W x r) exactly.
    frequency_hz (K,) and phasors (K, 6): the line spectrum of the linear part (W, f_centre + W' x r),
    x(t) = sum_k Re(phasor_k exp(2 pi i f_k t)). Made by Environment.realise, not by hand.

    Parameters
    ----------
    time_s : (N,) ndarray of float
        the sample times, s.
    rate_rad_s, angular_accel_rad_s2, specific_force_m_s2 : (N, 3) ndarray of float
        the motion at the IMU.
    specific_force_centre_m_s2 : (N, 3) ndarray of float
        the specific force at the environment's reference point.
    frequency_hz : (K,) ndarray of float
        the lines' frequencies, Hz.
    phasors : (K, 6) ndarray of complex
        the lines' phasors (W, f_centre + W' x r).
    lever_arm_m : tuple of 3 float
        the IMU's offset from the reference point, m.
    period_s, sample_rate_hz : float
        the period, s, and the sample rate, Hz.
    seed : int
        the seed of the phases.
    name : str, optional
        the environment's name.
    """

    time_s: np.ndarray
    rate_rad_s: np.ndarray
    angular_accel_rad_s2: np.ndarray
    specific_force_m_s2: np.ndarray
    specific_force_centre_m_s2: np.ndarray
    frequency_hz: np.ndarray
    phasors: np.ndarray
    lever_arm_m: tuple[float, float, float]
    period_s: float
    sample_rate_hz: float
    seed: int
    name: str = ""

    @classmethod
    def _build(cls, env: Environment, n: int, rate_hz: float, k: np.ndarray, z: np.ndarray, seed: int):
        return cls.from_phasors(n, rate_hz, k, z, env.lever_arm_m, seed, env.name)

    @classmethod
    def from_phasors(
        cls,
        n: int,
        rate_hz: float,
        k: np.ndarray,
        z: np.ndarray,
        lever_arm_m=(0.0, 0.0, 0.0),
        seed: int = 0,
        name: str = "",
    ) -> Realisation:
        """The realisation whose lines carry given phasors at the vibration centre; the lever arm
        applied exactly (E-4, E-5).

        Parameters
        ----------
        n : int
            samples in the period.
        rate_hz : float
            the sample rate, Hz (the period T = n / rate_hz).
        k : (K,) ndarray of int
            the lines' harmonic numbers: frequencies k / T.
        z : (K, 6) ndarray of complex
            the phasors of W (rad/s) and f (m/s^2) at the vibration centre.
        lever_arm_m : sequence of 3 float, optional
            the IMU's offset, m.
        seed : int, optional
            recorded with the realisation.
        name : str, optional
            the environment's name.

        Returns
        -------
        Realisation
        """
        period = n / rate_hz
        w = 2 * np.pi * k / period
        r = np.asarray(lever_arm_m, float)
        zw, zf = z[:, :3], z[:, 3:]
        zdw = 1j * w[:, None] * zw
        zimu = zf + np.cross(zdw, r)  # linear part: f + W' x r (E-4)
        x = _lines_to_time(n, k, np.concatenate([zw, zdw, zf], axis=1))
        rate, accel, fc = x[:, :3], x[:, 3:6], x[:, 6:]
        force = fc + np.cross(accel, r) + np.cross(rate, np.cross(rate, r))
        return cls(
            time_s=np.arange(n) / rate_hz,
            rate_rad_s=rate,
            angular_accel_rad_s2=accel,
            specific_force_m_s2=force,
            specific_force_centre_m_s2=fc,
            frequency_hz=k / period,
            phasors=np.concatenate([zw, zimu], axis=1),
            lever_arm_m=tuple(r.tolist()),
            period_s=period,
            sample_rate_hz=rate_hz,
            seed=seed,
            name=name,
        )

    def components(self):
        """The linear part as tdfg.errormodel components (exact means over one period).

        Returns
        -------
        list of tdfg.motion.Component
        """
        return [mo.Component(2 * math.pi * f, p) for f, p in zip(self.frequency_hz, self.phasors)]

    def interval_means(self, t_end_s: np.ndarray, width_s: float) -> np.ndarray:
        """Exact mean of the linear-part channels over [t - width, t] for each t:
        sum Re(Z e^{iwt} (1 - e^{-iw width}) / (i w width)).

        Parameters
        ----------
        t_end_s : (k,) ndarray of float
            the intervals' ends, s.
        width_s : float
            the intervals' width, s.

        Returns
        -------
        (k, 6) ndarray of float
        """
        w = 2 * np.pi * self.frequency_hz
        gain = (1 - np.exp(-1j * w * width_s)) / (1j * w * width_s)
        e = np.exp(1j * np.outer(np.asarray(t_end_s, float), w))
        return np.real(e @ (self.phasors * gain[:, None]))

    def motion(self, oversample: int = 4) -> VibrationMotion:
        """A tdfg.motion.Motion that vibrates the case with this realisation (E-6).

        Parameters
        ----------
        oversample : int, optional
            samples of the interpolating table per realisation sample.

        Returns
        -------
        tdfg.motion.Motion
        """
        return VibrationMotion.of(self, oversample)


@dataclass(frozen=True)
class VibrationMotion(mo.Motion):
    """Case motion from a realisation: the angular rate W (case axes) and, as the case origin's
    linear acceleration in world axes, the linear part of the IMU's specific force
    a = f_centre + W' x r (E-6). Periodic with the realisation's period; values on a grid
    `oversample` times finer than the realisation's samples are exact (trigonometric
    interpolation), linear interpolation between them."""

    period_s: float = 1.0
    step_s: float = 1.0
    table: np.ndarray = field(default_factory=lambda: np.zeros((2, 12)))  # W, W', a, v
    max_rad_s: float = 0.0
    label: str = ""
    line_w_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (K,)
    line_phasors: np.ndarray = field(default_factory=lambda: np.zeros((0, 6), complex))  # (K, 6): W, a

    @classmethod
    def of(cls, r: Realisation, oversample: int = 4) -> VibrationMotion:
        if not (isinstance(oversample, int) and oversample >= 1):
            raise EnvError(f"oversample: must be a whole number >= 1, got {oversample!r}")
        n = len(r.time_s) * oversample
        k = np.rint(r.frequency_hz * r.period_s).astype(int)
        w = 2 * np.pi * r.frequency_hz
        zw, za = r.phasors[:, :3], r.phasors[:, 3:]
        z = np.concatenate([zw, 1j * w[:, None] * zw, za, za / (1j * w[:, None])], axis=1)
        x = _lines_to_time(n, k, z)
        live = np.any(np.abs(r.phasors) > 0, axis=1)
        return cls(
            period_s=r.period_s,
            step_s=r.period_s / n,
            table=np.vstack([x, x[:1]]),
            max_rad_s=float(w[live].max()) if np.any(live) else 0.0,
            label=f"vibration {r.name or 'environment'} (seed {r.seed}, {r.period_s:g} s period)",
            line_w_rad_s=w,
            line_phasors=r.phasors,
        )

    def _at(self, t, cols: slice) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        u = np.mod(t, self.period_s) / self.step_s
        i = np.minimum(np.floor(u).astype(int), len(self.table) - 2)
        a = (u - i)[:, None]
        y = self.table[:, cols]
        return (1 - a) * y[i] + a * y[i + 1]

    def angular_rate(self, t):
        return self._at(t, slice(0, 3))

    def angular_accel(self, t):
        return self._at(t, slice(3, 6))

    def linear_accel(self, t):
        return self._at(t, slice(6, 9))

    def linear_velocity(self, t):
        return self._at(t, slice(9, 12))

    def max_frequency_rad_s(self):
        return self.max_rad_s

    def lines(self):
        """The realisation's lines: W and the linear part of the specific force, exact over one period."""
        return [(float(w), u) for w, u in zip(self.line_w_rad_s, self.line_phasors)]

    def describe(self):
        return self.label


# --------------------------------------------------------------------------- the realisation a loop can follow


@dataclass(frozen=True)
class Followable:
    """What realise_followable makes, found without synthesising it.

    Parameters
    ----------
    period_s : float
        the realisation's period, s (a whole number of samples).
    sample_rate_hz : float
        its samples per second.
    max_frequency_hz : float
        its highest line, Hz: what every loop's sampling follows (tdfg.loop.max_motion_frequency_hz).
    fraction : (6,) ndarray of float
        the fraction of each channel's variance its lines carry (realisable_fraction).
    """

    period_s: float
    sample_rate_hz: float
    max_frequency_hz: float
    fraction: np.ndarray

    def describe(self, name: str) -> str:
        """'the T s realisation of NAME up to F Hz' (for messages)."""
        return f"the {self.period_s:g} s realisation of {name} up to {self.max_frequency_hz:g} Hz"


def _positive_number(x) -> bool:
    """Whether `x` is a positive finite real number (not a bool, a string or None)."""
    return isinstance(x, numbers.Real) and not isinstance(x, bool) and math.isfinite(x) and float(x) > 0


def followable(
    env: Environment,
    period_s: float,
    loop_sample_rates_hz: Sequence[float],
    *,
    sample_rate_hz: float | None = None,
    key: str = "period_s",
) -> Followable:
    """The realisation every loop sampled at `loop_sample_rates_hz` can follow: lines up to the
    slowest loop's tdfg.loop.max_motion_frequency_hz (ClosedLoop refuses faster motion), sampled at
    `sample_rate_hz` (default half the slowest loop's rate: Nyquist well above that limit), its
    period `period_s` rounded to whole samples.

    Parameters
    ----------
    env : Environment
        the environment.
    period_s : float
        the period wanted, s.
    loop_sample_rates_hz : sequence of float
        the sample rate (Hz) of every loop that must follow it.
    sample_rate_hz : float or None, optional
        the realisation's samples per second.
    key : str, optional
        the name of the period in messages (an option, a key).

    Returns
    -------
    Followable

    Raises
    ------
    EnvError
        for a period that is not positive and finite or shorter than 8 samples, or rates that
        are not positive finite numbers (none given among them).
    TdfgValueError
        (tdfg.limits) for a realisation too large for memory.
    """
    rates = list(loop_sample_rates_hz)
    if not rates or not all(_positive_number(r) for r in rates):
        raise EnvError(f"loop_sample_rates_hz: expected positive finite rates, Hz, one per loop, got {rates!r}")
    if sample_rate_hz is not None and not _positive_number(sample_rate_hz):
        raise EnvError(f"sample_rate_hz: must be a positive finite number of Hz, got {sample_rate_hz!r}")
    f_max = min(loop_mod.max_motion_frequency_hz(r) for r in rates)
    rate = min(rates) / 2 if sample_rate_hz is None else sample_rate_hz
    if not _positive_number(period_s):
        raise EnvError(f"{key}: must be a positive finite number of seconds, got {period_s!r}")
    if not period_s * rate >= 8:
        raise EnvError(
            f"{key}: {period_s:g} s is shorter than the realisation's 8 samples at {rate:g} Hz "
            f"(at least {8 / rate:g} s)"
        )
    limits.check_memory(realisation_bytes(period_s * rate), f"{key} {period_s:g} s (the realisation)")
    n = round(period_s * rate)
    return Followable(n / rate, rate, f_max, realisable_fraction(env, n / rate, rate, f_max))


def realise_followable(
    env: Environment,
    period_s: float,
    seed: int,
    loop_sample_rates_hz: Sequence[float],
    *,
    sample_rate_hz: float | None = None,
    key: str = "period_s",
) -> Realisation:
    """One period of `env` that every loop sampled at `loop_sample_rates_hz` (Hz) can follow
    (followable): period_s rounded to whole samples at sample_rate_hz (default half the slowest
    loop's rate); `key` names the period in messages. Used by ``tdfg run --env``, system.realise and
    the trade's multibody points. Raises EnvError for a period out of range or a material loss of
    variance, unless the environment accepts it (Environment.accepting_band_loss)."""
    plan = followable(env, period_s, loop_sample_rates_hz, sample_rate_hz=sample_rate_hz, key=key)
    refuse_loss(plan.fraction, plan.describe(env.name), env.accept_band_loss)
    return env.realise(plan.period_s, plan.sample_rate_hz, seed, max_frequency_hz=plan.max_frequency_hz)

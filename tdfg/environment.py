"""Vibration environment: a stationary random 6-DOF motion given by its cross-spectral density.

Six channels in vehicle axes: the angular rate W_x, W_y, W_z (rad/s) and the specific force
f_x, f_y, f_z (m/s^2, vibration about the mean; gravity is added by whoever uses it). The
environment is a one-sided cross-spectral density S(f), a 6 x 6 Hermitian positive semidefinite
matrix per Hz at every frequency, S_ab = E[X_a X_b^*] so that the covariance is
<x_a x_b> = integral of Re S_ab df (docs/environment.md, E-1).

It is read from TOML (validated like the gyro description: one error class, messages naming the
key and the reason) as a sum of parametric parts at the vibration centre, each a shape g(f) of
unit area times a constant matrix C = diag(rms) Gamma diag(rms) (E-2):

* ``[[broadband]]``: flat between band edges, power-law roll-off outside (dB per octave);
* ``[[peak]]``: a Gaussian line at a frequency or a harmonic of ``rotor_frequency_hz``;

plus, optionally, a tabulated CSD from a CSV file (E-3). A rigid lever arm r carries the motion
from the vibration centre to the IMU: f_imu = f + W' x r + W x (W x r). The linear part enters the
CSD exactly, S_imu = T S T^H with T = [[1, 0], [-i w [r]x, 1]] (E-4); the quadratic part is second
order in the motion and left out of the CSD, but applied exactly, in the time domain, to a
realisation.

A realisation (E-5) is synthesised on the frequency grid k/T of its own duration T: one period
of a periodic, band-limited signal, each bin carrying the bin-integrated spectrum, factorised
through eigen-decompositions (robust to semidefinite matrices), with deterministic
eigen-amplitudes and random phases.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from scipy.special import ndtr

from tdfg import files, limits, tomlfile
from tdfg import motion as mo
from tdfg.errors import TdfgError, TdfgValueError
from tdfg.units import STANDARD_GRAVITY_M_S2

CHANNELS = ("W_x", "W_y", "W_z", "f_x", "f_y", "f_z")
PRESETS = ("ch46c", "broadband", "harmonic", "ch46c_table")
DB_PER_OCTAVE = 10.0 * math.log10(2.0)  # a PSD slope of f^1 in dB per octave
PSD_TOLERANCE = 1e-9  # eigenvalues down to -tol x the largest count as zero (of the coherence matrix)
# Plausibility limits of a description (far beyond any vehicle, well inside floating point)
MAX_FREQUENCY_HZ = 1e6
MIN_FREQUENCY_HZ = 1e-6  # a nonzero frequency below this is refused
MAX_RATE_RMS_RAD_S = 100.0
MAX_FORCE_RMS_M_S2 = 1e4  # about 1000 g
MAX_LEVER_ARM_M = 100.0
MAX_ROLLOFF_DB_PER_OCTAVE = 100.0  # steeper: write inf (a sharp edge); keeps hi^b finite up to 1e6 Hz
MAX_PARTS = 200  # [[broadband]] and [[peak]] tables together (the grid grows with each)
MAX_TABLE_ROWS = 20000
#: A run or a prediction that loses more than this fraction of a channel's variance is refused.
MATERIAL_LOSS = 0.01


class EnvError(TdfgValueError):
    """An invalid vibration environment; the message names the key (and frequency) and why."""


# --------------------------------------------------------------------------- shapes


def _gauss_pdf(z):
    return np.exp(-0.5 * z * z) / math.sqrt(2 * math.pi)


@dataclass(frozen=True)
class Band:
    """Flat between band_hz, PSD falling as (f/lo)^a below and (f/hi)^-b above, with
    a, b = roll-off / (10 log10 2) (E-2). An infinite roll-off is a sharp edge."""

    lo_hz: float
    hi_hz: float
    rolloff_lo_db_per_octave: float = math.inf
    rolloff_hi_db_per_octave: float = math.inf

    @property
    def _ab(self) -> tuple[float, float]:
        return self.rolloff_lo_db_per_octave / DB_PER_OCTAVE, self.rolloff_hi_db_per_octave / DB_PER_OCTAVE

    def _raw_cumulative(self, f: np.ndarray, k: int) -> np.ndarray:
        """integral_0^f x^k h(x) dx of the unnormalised shape h (1 in the band)."""
        f = np.asarray(f, dtype=float)
        a, b = self._ab
        lo, hi = self.lo_hz, self.hi_hz
        out = np.zeros_like(f)
        if math.isfinite(a) and lo > 0:
            x = np.minimum(f, lo)
            out += lo ** (-a) * x ** (a + k + 1) / (a + k + 1)
        x1, x2 = np.clip(f, lo, hi), lo
        out += (x1 ** (k + 1) - x2 ** (k + 1)) / (k + 1)
        if math.isfinite(b):
            x = np.maximum(f, hi)  # b > 3 is enforced, so k - b + 1 < 0 for k <= 2
            out += hi**b * (x ** (k - b + 1) - hi ** (k - b + 1)) / (k - b + 1)
        return out

    @property
    def _area(self) -> float:
        return float(self._raw_cumulative(np.array([math.inf]), 0)[0])

    def cumulative(self, f: np.ndarray, k: int = 0) -> np.ndarray:
        """integral_0^f x^k g(x) dx of the unit-area shape g (Hz^k)."""
        return self._raw_cumulative(f, k) / self._area

    def value(self, f: np.ndarray) -> np.ndarray:
        f = np.asarray(f, dtype=float)
        a, b = self._ab
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            below = np.where(f > 0, (f / self.lo_hz) ** a, 0.0) if self.lo_hz > 0 and math.isfinite(a) else 0.0
            above = (f / self.hi_hz) ** (-b) if math.isfinite(b) else 0.0
        h = np.where(f < self.lo_hz, below, np.where(f > self.hi_hz, above, 1.0))
        return np.where(f > 0, h, 0.0) / self._area

    def grid_hz(self) -> np.ndarray:
        a, b = self._ab
        # below / above the band down to 60 dB under the plateau
        lo = self.lo_hz * (2.0 ** (-60.0 / self.rolloff_lo_db_per_octave) if math.isfinite(a) else 1.0)
        hi = self.hi_hz * (2.0 ** (60.0 / self.rolloff_hi_db_per_octave) if math.isfinite(b) else 1.0)
        lo = max(lo, 1e-3 * self.hi_hz)
        edges = [self.lo_hz * (1 - 1e-9), self.lo_hz, self.hi_hz, self.hi_hz * (1 + 1e-9)]
        return np.concatenate([np.geomspace(lo, hi, 600), [e for e in edges if e > 0]])

    def describe(self) -> str:
        return f"broadband {self.lo_hz:g}-{self.hi_hz:g} Hz"


@dataclass(frozen=True)
class Peak:
    """A Gaussian line of centre frequency_hz and standard deviation width_hz, cut at 0 Hz and
    renormalised to unit area (E-2)."""

    frequency_hz: float
    width_hz: float

    def cumulative(self, f: np.ndarray, k: int = 0) -> np.ndarray:
        mu, s = self.frequency_hz, self.width_hz
        f = np.maximum(np.asarray(f, dtype=float), 0.0)
        z1 = np.where(np.isinf(f), np.inf, (f - mu) / s)
        z0 = -mu / s
        d_cdf = ndtr(z1) - ndtr(z0)
        d_pdf = _gauss_pdf(z1) - _gauss_pdf(z0)
        z1p = np.where(np.isinf(z1), 0.0, z1 * _gauss_pdf(np.where(np.isinf(z1), 0.0, z1)))
        d_zpdf = z1p - z0 * _gauss_pdf(z0)
        if k == 0:
            out = d_cdf
        elif k == 1:
            out = mu * d_cdf - s * d_pdf
        else:  # integral (mu + s z)^2 phi dz, with integral z^2 phi = Phi - z phi
            out = mu * mu * d_cdf - 2 * mu * s * d_pdf + s * s * (d_cdf - d_zpdf)
        return out / float(ndtr(mu / s))

    def value(self, f: np.ndarray) -> np.ndarray:
        f = np.asarray(f, dtype=float)
        g = _gauss_pdf((f - self.frequency_hz) / self.width_hz) / self.width_hz
        return np.where(f > 0, g, 0.0) / float(ndtr(self.frequency_hz / self.width_hz))

    def grid_hz(self) -> np.ndarray:
        g = self.frequency_hz + self.width_hz * np.linspace(-8.0, 8.0, 161)
        return g[g > 0]

    def describe(self) -> str:
        return f"peak {self.frequency_hz:g} Hz (width {self.width_hz:g} Hz)"


@dataclass(frozen=True)
class Part:
    """One parametric part of the spectrum: S(f) = shape.value(f) * matrix."""

    label: str
    shape: Band | Peak
    matrix: np.ndarray  # (6, 6) complex Hermitian PSD: diag(rms) Gamma diag(rms), SI^2


@dataclass(frozen=True)
class Table:
    """A tabulated CSD, linear in frequency between the rows and zero outside them (E-3)."""

    frequency_hz: np.ndarray  # (n,)
    csd: np.ndarray  # (n, 6, 6) complex, per Hz
    source: str = ""

    def value(self, f: np.ndarray) -> np.ndarray:
        f = np.asarray(f, dtype=float)
        x = self.frequency_hz
        out = np.zeros((len(f), 6, 6), complex)
        inside = (f >= x[0]) & (f <= x[-1])
        if np.any(inside):
            i = np.clip(np.searchsorted(x, f[inside], side="right") - 1, 0, len(x) - 2)
            w = ((f[inside] - x[i]) / (x[i + 1] - x[i]))[:, None, None]
            out[inside] = (1 - w) * self.csd[i] + w * self.csd[i + 1]
        return out

    def cumulative(self, f: np.ndarray, k: int = 0) -> np.ndarray:
        """integral_0^f x^k S(x) dx, (len(f), 6, 6), exact for the piecewise-linear S."""
        x, s = self.frequency_hz, self.csd
        slope = (s[1:] - s[:-1]) / np.diff(x)[:, None, None]
        base = s[:-1] - slope * x[:-1, None, None]

        def seg(i, a, b):  # integral over [a, b] inside segment i
            p1 = (b ** (k + 1) - a ** (k + 1)) / (k + 1)
            p2 = (b ** (k + 2) - a ** (k + 2)) / (k + 2)
            return base[i] * p1[:, None, None] + slope[i] * p2[:, None, None]

        full = seg(np.arange(len(x) - 1), x[:-1], x[1:])
        cum = np.concatenate([np.zeros((1, 6, 6), complex), np.cumsum(full, axis=0)])
        f = np.clip(np.asarray(f, dtype=float), x[0], x[-1])
        i = np.clip(np.searchsorted(x, f, side="right") - 1, 0, len(x) - 2)
        return cum[i] + seg(i, x[i], f)


#: Points per decade of frequency on a table's segments: the transfer functions the spectrum is
#: integrated against, not the table, set the spacing (docs/environment.md E-3, measured there).
TABLE_POINTS_PER_DECADE = 200


def table_grid_hz(frequency_hz: np.ndarray, per_decade: float = TABLE_POINTS_PER_DECADE) -> np.ndarray:
    """Quadrature points (Hz) for a table with rows frequency_hz: the rows (its kinks) and, in each
    segment [a, b], ceil(per_decade log10(b / a)) equal steps, at least two (the midpoint); a
    segment from 0 counts as three decades. The table is linear per entry between rows, so every
    point's S is a convex combination of two PSD rows and stays PSD."""
    x = np.asarray(frequency_hz, float)
    pts = [x]
    for a, b in zip(x[:-1], x[1:]):
        m = max(2, math.ceil(per_decade * math.log10(b / max(a, 1e-3 * b))))
        pts.append(np.linspace(a, b, m + 1)[1:-1])
    g = np.unique(np.concatenate(pts))
    return g[g > 0]


# --------------------------------------------------------------------------- the environment


def _cross_matrix(r: np.ndarray) -> np.ndarray:
    """[r]x with [r]x v = r x v."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True)
class Environment:
    """A validated vibration environment (build it with load_environment or from_dict)."""

    name: str
    parts: tuple[Part, ...] = ()
    table: Table | None = None
    lever_arm_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotor_frequency_hz: float | None = None
    description: str = ""
    source: str = field(default="", compare=False)

    def __post_init__(self):
        object.__setattr__(self, "_cache", {})

    # ------------------------------------------------------------------ the spectrum
    @property
    def _lever(self) -> np.ndarray:
        """L (6, 6) real: T(w) = 1 + i w L moves the centre's motion to the IMU (E-4)."""
        out = np.zeros((6, 6))
        out[3:, :3] = -_cross_matrix(np.asarray(self.lever_arm_m, float))
        return out

    def csd_centre_hz(self, f_hz: np.ndarray) -> np.ndarray:
        """CSD at the vibration centre, (k, 6, 6) complex per Hz."""
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        out = np.zeros((len(f), 6, 6), complex)
        for p in self.parts:
            out += p.shape.value(f)[:, None, None] * p.matrix
        if self.table is not None:
            out += self.table.value(f)
        return out

    def csd_hz(self, f_hz: np.ndarray) -> np.ndarray:
        """One-sided CSD at the IMU, (k, 6, 6) complex per Hz: T S T^H (E-4)."""
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        s = self.csd_centre_hz(f)
        if not any(self.lever_arm_m):
            return s
        t = np.eye(6) + (2j * np.pi * f)[:, None, None] * self._lever
        return t @ s @ np.conj(np.swapaxes(t, 1, 2))

    def line_csd_hz(self, f_hz: np.ndarray) -> list[np.ndarray]:
        """Per [[peak]] part, its CSD at the IMU, (k, 6, 6) per Hz (E-4 applied): the parts that
        are lines, a rotor harmonic's constant amplitude with its frequency wandering over the
        peak's width (docs/error_model.md, "Lines and a Gaussian part"). Bands and a table are the
        Gaussian rest."""
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        t = np.eye(6) + (2j * np.pi * f)[:, None, None] * self._lever
        out = []
        for p in self.parts:
            if isinstance(p.shape, Peak):
                s = p.shape.value(f)[:, None, None] * p.matrix
                out.append(t @ s @ np.conj(np.swapaxes(t, 1, 2)) if any(self.lever_arm_m) else s)
        return out

    def density_rad_s(self, w: float) -> np.ndarray:
        """One-sided CSD per rad/s at w rad/s, (6, 6): csd_hz(w / 2 pi) / 2 pi. The `density`
        convention of tdfg.errormodel.terms (<a b> = integral Re(h_a S h_b^H) dw)."""
        c: dict[float, np.ndarray] = self.__dict__["_cache"]
        if w not in c:
            if len(c) > 20000:
                c.clear()
            c[w] = self.csd_hz(np.array([w / (2 * math.pi)]))[0] / (2 * math.pi)
        return c[w]

    @property
    def peaks_hz(self) -> tuple[float, ...]:
        return tuple(p.shape.frequency_hz for p in self.parts if isinstance(p.shape, Peak))

    def grid_hz(self) -> np.ndarray:
        """Frequencies (Hz) that resolve every part: 10 points per peak width over +-8 widths,
        600 log-spaced points per band and its roll-offs, and a table's rows with each segment
        subdivided at TABLE_POINTS_PER_DECADE (table_grid_hz)."""
        pts = [p.shape.grid_hz() for p in self.parts]
        if self.table is not None:
            pts.append(table_grid_hz(self.table.frequency_hz))
        g = np.unique(np.concatenate(pts)) if pts else np.array([1.0])
        return g[g > 0]

    def grid_rad_s(self) -> np.ndarray:
        """grid_hz() in rad/s: a grid for tdfg.errormodel.terms(density=..., grid_rad_s=...)."""
        return 2 * math.pi * self.grid_hz()

    def _centre_integral(self, lo_hz, hi_hz, k: int) -> np.ndarray:
        """integral_lo^hi f^k S_centre(f) df, (m, 6, 6) for arrays of bin edges."""
        lo, hi = np.atleast_1d(lo_hz).astype(float), np.atleast_1d(hi_hz).astype(float)
        out = np.zeros((len(lo), 6, 6), complex)
        for p in self.parts:
            w = p.shape.cumulative(hi, k) - p.shape.cumulative(lo, k)
            out += w[:, None, None] * p.matrix
        if self.table is not None:
            out += self.table.cumulative(hi, k) - self.table.cumulative(lo, k)
        return out

    def band_csd_hz(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        """integral_lo^hi S_imu df (6, 6) complex, exact: S0 + i (L S1 - S1 L^T) + L S2 L^T with
        Sk = integral (2 pi f)^k S_centre df (E-4)."""
        s = [self._centre_integral(lo_hz, hi_hz, k)[0] * (2 * math.pi) ** k for k in range(3)]
        lv = self._lever
        return s[0] + 1j * (lv @ s[1] - s[1] @ lv.T) + lv @ s[2] @ lv.T

    def covariance(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        """Covariance (6, 6) of the IMU channels (linear part) over [lo, hi] Hz: Re band_csd_hz."""
        return np.real(self.band_csd_hz(lo_hz, hi_hz))

    def angular_accel_covariance(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        """Covariance (3, 3) of the angular acceleration: Re integral w^2 S_WW df."""
        return np.real(self._centre_integral(lo_hz, hi_hz, 2)[0][:3, :3]) * (2 * math.pi) ** 2

    def rms(self) -> dict[str, float]:
        """rms of each IMU channel (SI), linear part, all frequencies."""
        return dict(zip(CHANNELS, np.sqrt(np.maximum(np.diag(self.covariance()), 0.0)).tolist()))

    def variance_fraction(self, lo_hz: float, hi_hz: float) -> np.ndarray:
        """Fraction (6,) of each IMU channel's variance (linear part) within [lo, hi] Hz; 1 for
        a channel without variance."""
        total = np.diag(self.covariance())
        part = np.diag(self.covariance(lo_hz, hi_hz))
        frac = np.where(total > 0, part / np.where(total > 0, total, 1.0), 1.0)
        return np.clip(frac, 0.0, 1.0)

    def grid_fraction(self, grid_hz: np.ndarray) -> np.ndarray:
        """Fraction (6,) of each IMU channel's variance that the trapezoid rule over `grid_hz`
        (a spectral prediction's grid) integrates; 1 for a channel without variance."""
        g = np.asarray(grid_hz, float)
        auto = np.real(np.einsum("kii->ki", self.csd_hz(g)))
        got = np.trapezoid(auto, g, axis=0)
        total = np.diag(self.covariance())
        frac = np.where(total > 0, got / np.where(total > 0, total, 1.0), 1.0)
        return np.clip(frac, 0.0, 1.0)

    # ------------------------------------------------------------------ synthesis
    def realise(
        self,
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
        for p in self.parts:  # S_k = sum_p w_pk C_p: each part factorised once, C_p = L_p L_p^H
            w = np.maximum(p.shape.cumulative(hi) - p.shape.cumulative(lo), 0.0)
            lam, vec = np.linalg.eigh(p.matrix)
            keep = lam > PSD_TOLERANCE * max(lam[-1], 0.0)
            factor = vec[:, keep] * np.sqrt(lam[keep])
            if not _realises(factor, p.matrix):  # a quiet channel lost to the others' units
                factor = _unit_free_factor(p.matrix)
            live = np.nonzero(w > 1e-16 * w.max())[0] if w.size and w.max() > 0 else np.zeros(0, int)
            z[live] += (np.sqrt(2 * w[live])[:, None] * unit((len(live), factor.shape[1]))) @ factor.T
        if self.table is not None:  # a tabulated CSD: one eigen-decomposition per bin that has power
            s = self.table.cumulative(hi) - self.table.cumulative(lo)
            live = np.nonzero(np.abs(s).reshape(len(f), -1).max(axis=1) > 0)[0]
            lam, vec = np.linalg.eigh(s[live])
            lam = np.maximum(lam, 0.0)
            u = unit((len(live), 6))
            zt = np.einsum("kij,kj->ki", vec, np.sqrt(2 * lam) * u)
            for j in np.nonzero(~_realises(vec * np.sqrt(lam)[:, None, :], s[live]))[0]:  # badly scaled bins
                zt[j] = _unit_free_factor(s[live][j]) @ (math.sqrt(2.0) * u[j])
            z[live] += zt
        return Realisation._build(self, n, sample_rate_hz, k, z, seed)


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


def band_loss(fraction: np.ndarray, what: str) -> str | None:
    """None when every channel keeps all but MATERIAL_LOSS of its variance; else a sentence
    giving each channel's realised percentage."""
    fraction = np.asarray(fraction, float)
    if np.all(fraction >= 1.0 - MATERIAL_LOSS):
        return None
    worst = int(np.argmin(fraction))
    share = f"{100 * fraction[worst]:.1f} % of {CHANNELS[worst]}'s variance"
    return f"{what} carries only {share} ({format_fraction(fraction)})"


def format_fraction(fraction: np.ndarray) -> str:
    return ", ".join(f"{c} {100 * x:.1f} %" for c, x in zip(CHANNELS, np.asarray(fraction, float)))


# --------------------------------------------------------------------------- realisation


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
    x(t) = sum_k Re(phasor_k exp(2 pi i f_k t))."""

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
        period = n / rate_hz
        w = 2 * np.pi * k / period
        r = np.asarray(env.lever_arm_m, float)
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
            name=env.name,
        )

    def components(self):
        """The linear part as tdfg.errormodel components (exact means over one period)."""
        from tdfg.errormodel import Component

        return [Component(2 * math.pi * f, p) for f, p in zip(self.frequency_hz, self.phasors)]

    def interval_means(self, t_end_s: np.ndarray, width_s: float) -> np.ndarray:
        """Exact mean of the linear-part channels (6) over [t - width, t] for each t, (k, 6):
        sum Re(Z e^{iwt} (1 - e^{-iw width}) / (i w width))."""
        w = 2 * np.pi * self.frequency_hz
        gain = (1 - np.exp(-1j * w * width_s)) / (1j * w * width_s)
        e = np.exp(1j * np.outer(np.asarray(t_end_s, float), w))
        return np.real(e @ (self.phasors * gain[:, None]))

    def motion(self, oversample: int = 4) -> VibrationMotion:
        """A tdfg.motion.Motion that vibrates the case with this realisation (E-6)."""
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


# --------------------------------------------------------------------------- reading

_TOP = {"name", "description", "lever_arm_m", "rotor_frequency_hz", "table", "broadband", "peak"}
_BAND = {"label", "band_hz", "rolloff_db_per_octave", "rate_rms_rad_s", "force_rms_m_s2", "coherence"}
_PEAK = {"label", "frequency_hz", "harmonic", "width_hz", "rate_rms_rad_s", "force_rms_m_s2", "coherence"}
_COH = {"pair", "magnitude", "phase_rad"}


def _number(key: str, value: Any, positive: bool = False, allow_inf: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise EnvError(f"{key}: expected a number, got {type(value).__name__} {value!r}")
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not allow_inf):
        raise EnvError(f"{key}: must be finite, got {value!r}")
    if positive and not v > 0:
        raise EnvError(f"{key}: must be positive, got {value!r}")
    return v


def _vector(key: str, value: Any, nonnegative: bool = False, largest: float = math.inf) -> np.ndarray:
    if not isinstance(value, list) or len(value) != 3:
        raise EnvError(f"{key}: expected three numbers (x, y, z), got {value!r}")
    v = np.array([_number(f"{key}[{i}]", x) for i, x in enumerate(value)])
    if nonnegative and np.any(v < 0):
        raise EnvError(f"{key}: an rms must not be negative, got {value!r}")
    if np.any(np.abs(v) > largest):
        raise EnvError(f"{key}: {value!r} is outside the plausible range (at most {largest:g} in magnitude)")
    return v


def _keys(key: str, table: Any, allowed: set[str]) -> None:
    tomlfile.check_keys(key, table, sorted(allowed), EnvError)


def _check_psd(key: str, m: np.ndarray, where: str = "") -> None:
    """Refuse a non-Hermitian or indefinite 6x6 matrix, naming the worst pair (check_spectra)."""
    check_spectra(key, np.asarray(m)[None], [where])


def check_spectra(key: str, s: np.ndarray, where: list[str] | None = None) -> None:
    """Refuse a stack (k, 6, 6) of cross-spectral matrices unless each is Hermitian and positive
    semidefinite. Definiteness is checked unit-free, on the coherence-normalised matrix
    D^-1 S D^-1 (D = sqrt of the auto-spectra): rates in (rad/s)^2 and specific forces in
    (m/s^2)^2 do not mix, and a coherence above 1 between a quiet and a loud channel is seen.
    `where[r]` names matrix r in the message (default: its index)."""
    s = np.asarray(s)
    if s.ndim != 3 or s.shape[1:] != (6, 6):
        raise EnvError(f"{key}: expected (k, 6, 6) cross-spectral matrices, got shape {s.shape}")
    if not np.all(np.isfinite(s)):
        r = int(np.nonzero(~np.all(np.isfinite(s), axis=(1, 2)))[0][0])
        raise EnvError(f"{key}{_where(where, r)}: NaN or infinite entries")

    def fail(bad: np.ndarray, text: str) -> None:
        if np.any(bad):
            raise EnvError(f"{key}{_where(where, int(np.nonzero(bad)[0][0]))}: {text}")

    sh = np.conj(np.swapaxes(s, 1, 2))
    fail(~np.all(np.isclose(s, sh, rtol=1e-9, atol=1e-300), axis=(1, 2)), "not Hermitian (S_ab must equal conj(S_ba))")
    d = np.real(np.einsum("kii->ki", s))
    fail(np.any(d < 0, axis=1), "an auto-spectrum is negative")
    silent = d <= 0
    cross = np.abs(s) * ~np.eye(6, dtype=bool)
    fail(np.any(silent[:, :, None] & (cross > 0), axis=(1, 2)), "a cross-spectrum with a channel that is silent there")
    inv = np.where(silent, 0.0, 1.0 / np.sqrt(np.where(silent, 1.0, d)))
    n = inv[:, :, None] * s * inv[:, None, :]
    lam = np.linalg.eigvalsh(n)
    bad = lam[:, 0] < -PSD_TOLERANCE
    if np.any(bad):
        r = int(np.nonzero(bad)[0][0])
        c = np.abs(n[r]) * ~np.eye(6, dtype=bool)
        a, b = np.unravel_index(int(np.argmax(c)), c.shape)
        pair = f"|coherence| {CHANNELS[a]}-{CHANNELS[b]} = {c[a, b]:.6g}"
        why = f"{pair} exceeds 1" if c[a, b] > 1 + 1e-9 else f"the coherences cannot hold together ({pair})"
        raise EnvError(
            f"{key}{_where(where, r)}: indefinite (not positive semidefinite): most negative eigenvalue "
            f"{lam[r, 0]:.6g} of the coherence-normalised matrix; {why}"
        )


def _where(where: list[str] | None, r: int) -> str:
    return where[r] if where is not None and r < len(where) else f" (matrix {r})"


def _frequency(key: str, value: Any, zero: bool = False) -> float:
    """A frequency within the plausibility limits: (0 or) [MIN_FREQUENCY_HZ, MAX_FREQUENCY_HZ]."""
    f = _number(key, value)
    if zero and f == 0:
        return f
    if not MIN_FREQUENCY_HZ <= f <= MAX_FREQUENCY_HZ:
        low = "0 or " if zero else ""
        raise EnvError(f"{key}: {value!r} Hz is outside {low}[{MIN_FREQUENCY_HZ:g}, {MAX_FREQUENCY_HZ:g}] Hz")
    return f


def _check_levels(env: Environment) -> Environment:
    """Refuse an environment whose total levels are not finite or exceed the plausibility limits
    (MAX_RATE_RMS_RAD_S, MAX_FORCE_RMS_M_S2), naming the channel."""
    with np.errstate(all="ignore"):
        cov = np.diag(env.covariance())
        acc = np.diag(env.angular_accel_covariance())
    for c, v, top in zip(CHANNELS, cov, (MAX_RATE_RMS_RAD_S,) * 3 + (MAX_FORCE_RMS_M_S2,) * 3):
        unit = "rad/s" if c.startswith("W") else "m/s^2"
        if not (math.isfinite(v) and math.sqrt(max(v, 0.0)) <= top):
            raise EnvError(
                f"{env.source or env.name}: {c} rms {math.sqrt(max(v, 0.0)) if math.isfinite(v) else v:.3g} {unit} "
                f"is outside the plausible range (at most {top:g} {unit})"
            )
    if not np.all(np.isfinite(acc)):
        raise EnvError(f"{env.source or env.name}: the angular acceleration's variance is not finite")
    return env


def _part_matrix(key: str, t: dict) -> np.ndarray:
    for k in ("rate_rms_rad_s", "force_rms_m_s2"):
        if k not in t:
            raise EnvError(f"{key}.{k}: required key is missing (three rms values, zero for a quiet channel)")
    rms = np.concatenate(
        [
            _vector(f"{key}.rate_rms_rad_s", t["rate_rms_rad_s"], True, MAX_RATE_RMS_RAD_S),
            _vector(f"{key}.force_rms_m_s2", t["force_rms_m_s2"], True, MAX_FORCE_RMS_M_S2),
        ]
    )
    gamma = np.eye(6, dtype=complex)
    coh = t.get("coherence", [])
    if not isinstance(coh, list):
        raise EnvError(f"{key}.coherence: expected a list of {{pair, magnitude, phase_rad}} tables")
    for j, c in enumerate(coh):
        ck = f"{key}.coherence[{j}]"
        _keys(ck, c, _COH)
        pair = c.get("pair")
        if not (isinstance(pair, list) and len(pair) == 2 and all(p in CHANNELS for p in pair)) or pair[0] == pair[1]:
            raise EnvError(f"{ck}.pair: expected two different channels of {', '.join(CHANNELS)}, got {pair!r}")
        if "magnitude" not in c:
            raise EnvError(f"{ck}.magnitude: required key is missing")
        mag = _number(f"{ck}.magnitude", c["magnitude"])
        if not 0.0 <= mag <= 1.0:
            raise EnvError(f"{ck}.magnitude: a coherence magnitude lies in [0, 1], got {mag!r}")
        ph = _number(f"{ck}.phase_rad", c.get("phase_rad", 0.0))
        a, b = CHANNELS.index(pair[0]), CHANNELS.index(pair[1])
        if gamma[a, b] != 0:
            raise EnvError(f"{ck}.pair: {pair[0]}-{pair[1]} is given twice")
        gamma[a, b] = mag * np.exp(1j * ph)
        gamma[b, a] = np.conj(gamma[a, b])
    lam = np.linalg.eigvalsh(gamma)
    if lam[0] < -PSD_TOLERANCE:
        raise EnvError(
            f"{key}.coherence: the coherence matrix is indefinite (most negative eigenvalue "
            f"{lam[0]:.6g}): these pair coherences cannot hold together"
        )
    return rms[:, None] * gamma * rms[None, :]


def _band(key: str, t: dict) -> Part:
    _keys(key, t, _BAND)
    band = t.get("band_hz")
    if not (isinstance(band, list) and len(band) == 2):
        raise EnvError(f"{key}.band_hz: expected [low, high] in Hz, got {band!r}")
    lo, hi = _number(f"{key}.band_hz[0]", band[0]), _number(f"{key}.band_hz[1]", band[1])
    if not 0.0 <= lo < hi:
        raise EnvError(f"{key}.band_hz: need 0 <= low < high, got {band!r}")
    lo, hi = _frequency(f"{key}.band_hz[0]", lo, zero=True), _frequency(f"{key}.band_hz[1]", hi)
    if hi - lo < 1e-6 * hi:
        raise EnvError(f"{key}.band_hz: {band!r} is narrower than 1e-6 of its upper edge (use a [[peak]])")
    ro = t.get("rolloff_db_per_octave", math.inf)
    ro = ro if isinstance(ro, list) else [ro, ro]
    if len(ro) != 2:
        raise EnvError(f"{key}.rolloff_db_per_octave: one number or [below, above], got {ro!r}")
    rlo = _number(f"{key}.rolloff_db_per_octave[0]", ro[0], positive=True, allow_inf=True)
    rhi = _number(f"{key}.rolloff_db_per_octave[1]", ro[1], positive=True, allow_inf=True)
    for j, r in enumerate((rlo, rhi)):
        if math.isfinite(r) and not 0.1 <= r <= MAX_ROLLOFF_DB_PER_OCTAVE:
            raise EnvError(
                f"{key}.rolloff_db_per_octave[{j}]: {r!r} is outside [0.1, {MAX_ROLLOFF_DB_PER_OCTAVE:g}] "
                "dB/octave (inf: a sharp edge)"
            )
    if rhi <= 3 * DB_PER_OCTAVE:
        raise EnvError(
            f"{key}.rolloff_db_per_octave: above the band it must exceed {3 * DB_PER_OCTAVE:.2f} "
            f"dB/octave (finite angular-acceleration power), got {rhi!r}"
        )
    return Part(str(t.get("label", key)), Band(lo, hi, rlo, rhi), _part_matrix(key, t))


def _peak(key: str, t: dict, rotor_hz: float | None) -> Part:
    _keys(key, t, _PEAK)
    if ("frequency_hz" in t) == ("harmonic" in t):
        raise EnvError(f"{key}: give exactly one of frequency_hz and harmonic")
    if "harmonic" in t:
        h = t["harmonic"]
        if isinstance(h, bool) or not isinstance(h, int) or h < 1:
            raise EnvError(f"{key}.harmonic: expected a whole number >= 1, got {h!r}")
        if rotor_hz is None:
            raise EnvError(f"{key}.harmonic: needs rotor_frequency_hz at the top level")
        f0 = _frequency(f"{key}.harmonic", h * rotor_hz)
        label = t.get("label", f"{h}P")
    else:
        f0 = _frequency(f"{key}.frequency_hz", t["frequency_hz"])
        label = t.get("label", f"{f0:g} Hz")
    if "width_hz" not in t:
        raise EnvError(f"{key}.width_hz: required key is missing")
    width = _number(f"{key}.width_hz", t["width_hz"], positive=True)
    if width < 1e-6 * f0:
        raise EnvError(f"{key}.width_hz: {width!r} Hz is below 1e-6 of the peak frequency {f0:g} Hz")
    if width > f0 / 4:
        raise EnvError(f"{key}.width_hz: {width!r} Hz exceeds a quarter of the peak frequency {f0:g} Hz")
    return Part(str(label), Peak(f0, width), _part_matrix(key, t))


def read_csd_csv(path: Path, key: str = "table") -> Table:
    """A tabulated CSD (E-3): a header row, then one row per frequency. Columns: frequency_hz;
    auto:A for each of the six channels; co:A:B and quad:A:B (S_AB = co + i quad, S_AB = E[X_A X_B*],
    quad > 0 when A leads B) or S:A:B with complex entries (1e-6+2e-7j). Missing pairs are zero."""
    files.check_input(path, key, EnvError)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise EnvError(f"{key}: cannot read {str(path)!r}: {exc.strerror}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise EnvError(f"{key}: {path}: not a UTF-8 text file (byte {exc.start})") from None
    try:
        rows = [r for r in csv.reader(io.StringIO(text, newline="")) if r and not r[0].lstrip().startswith("#")]
    except csv.Error as exc:
        raise EnvError(f"{key}: {path}: malformed CSV: {exc}") from None
    if len(rows) < 3:
        raise EnvError(f"{key}: {path}: need a header and at least two frequency rows")
    if len(rows) - 1 > MAX_TABLE_ROWS:
        raise EnvError(f"{key}: {path}: {len(rows) - 1} frequency rows, above the limit of {MAX_TABLE_ROWS}")
    header = [h.strip() for h in rows[0]]
    if header[0] != "frequency_hz":
        raise EnvError(f"{key}: {path}: the first column must be frequency_hz, got {header[0]!r}")
    n = len(rows) - 1
    f = np.empty(n)
    s = np.zeros((n, 6, 6), complex)
    parsed: list = []
    seen: set = set()
    for j, name in enumerate(header[1:], start=1):
        parts = name.split(":")
        kind = parts[0]
        ok = (kind == "auto" and len(parts) == 2) or (kind in ("co", "quad", "S") and len(parts) == 3)
        if not ok or not all(p in CHANNELS for p in parts[1:]):
            raise EnvError(
                f"{key}: {path}: column {name!r}: unknown (expected auto:A, co:A:B, quad:A:B or "
                f"S:A:B with A, B in {', '.join(CHANNELS)})"
            )
        a = CHANNELS.index(parts[1])
        b = a if kind == "auto" else CHANNELS.index(parts[2])
        if kind in ("co", "quad") and a == b:
            raise EnvError(f"{key}: {path}: column {name!r}: use auto:{parts[1]} for an auto-spectrum")
        tags = {(k, a, b) for k in (("co", "quad") if kind == "S" else ("co",) if kind == "auto" else (kind,))}
        if tags & seen:
            raise EnvError(f"{key}: {path}: column {name!r}: that spectrum is given twice")
        seen |= tags
        parsed.append((j, name, kind, a, b))
    missing = [c for i, c in enumerate(CHANNELS) if ("co", i, i) not in seen]
    if missing:
        raise EnvError(
            f"{key}: {path}: missing channel(s) {', '.join(missing)}: every auto-spectrum (auto:A or S:A:A) is required"
        )
    for r, row in enumerate(rows[1:]):
        if len(row) != len(header):
            raise EnvError(f"{key}: {path}: row {r + 2} has {len(row)} cells, the header {len(header)}")
        try:
            f[r] = float(row[0])
        except ValueError:
            raise EnvError(f"{key}: {path}: row {r + 2}: frequency_hz {row[0]!r} is not a number") from None
        if not math.isfinite(f[r]):
            raise EnvError(f"{key}: {path}: row {r + 2}: frequency_hz is {row[0]!r}")
        if f[r] != 0 and not MIN_FREQUENCY_HZ <= abs(f[r]) <= MAX_FREQUENCY_HZ:
            raise EnvError(
                f"{key}: {path}: row {r + 2}: frequency_hz {row[0]!r} is outside 0 or "
                f"[{MIN_FREQUENCY_HZ:g}, {MAX_FREQUENCY_HZ:g}] Hz"
            )
        co = np.full((6, 6), np.nan)
        qu = np.full((6, 6), np.nan)
        for j, name, kind, a, b in parsed:
            cell = row[j].strip()
            try:
                v = complex(cell.replace(" ", "")) if kind == "S" else complex(float(cell))
            except ValueError:
                raise EnvError(f"{key}: {path}: {name} at f = {f[r]:g} Hz: {cell!r} is not a number") from None
            if not (math.isfinite(v.real) and math.isfinite(v.imag)):
                raise EnvError(f"{key}: {path}: {name} at f = {f[r]:g} Hz is {cell} (NaN or infinite)")
            where = f"{key}: {path}: {name} at f = {f[r]:g} Hz"
            if a == b:
                if v.imag != 0:
                    raise EnvError(f"{where}: not Hermitian: an auto-spectrum is real, got {cell}")
                if v.real < 0:
                    raise EnvError(f"{where}: an auto-spectrum cannot be negative, got {cell}")
            if kind in ("auto", "co", "S"):
                co[a, b] = v.real
            if kind in ("quad", "S") or a == b:
                qu[a, b] = v.imag if kind != "quad" else v.real
        for a in range(6):
            for b in range(6):
                if a == b:
                    s[r, a, a] = co[a, a]
                    continue
                c1, c2, q1, q2 = co[a, b], co[b, a], qu[a, b], qu[b, a]
                where = f"{key}: {path}: {CHANNELS[a]}-{CHANNELS[b]} at f = {f[r]:g} Hz (row {r + 2})"
                if not (np.isnan(c1) or np.isnan(c2) or math.isclose(c1, c2, rel_tol=1e-9, abs_tol=1e-300)):
                    raise EnvError(f"{where}: not Hermitian: co-spectrum {c1:g} but {c2:g} for the reversed pair")
                if not (np.isnan(q1) or np.isnan(q2) or math.isclose(q1, -q2, rel_tol=1e-9, abs_tol=1e-300)):
                    raise EnvError(
                        f"{where}: not Hermitian: quad-spectrum {q1:g} but {q2:g} for the reversed "
                        "pair (must be its negative)"
                    )
                re_ = c1 if not np.isnan(c1) else (c2 if not np.isnan(c2) else 0.0)
                im_ = q1 if not np.isnan(q1) else (-q2 if not np.isnan(q2) else 0.0)
                s[r, a, b] = complex(re_, im_)
    if f[0] < 0:
        raise EnvError(f"{key}: {path}: frequency_hz must not be negative, got {f[0]:g} Hz (row 2)")
    bad = np.nonzero(np.diff(f) <= 1e-9 * np.abs(f[1:]))[0]
    if len(bad):
        r = int(bad[0])
        raise EnvError(
            f"{key}: {path}: frequency_hz must increase: {f[r + 1]:g} Hz (row {r + 3}) after {f[r]:g} Hz "
            "(by 1e-9 of itself at least)"
        )
    check_spectra(f"{key}: {path}", s, [f" at f = {f[r]:g} Hz (row {r + 2})" for r in range(n)])
    return Table(f, s, str(path))


def from_dict(data: dict[str, Any], source: str = "", base: Path | None = None) -> Environment:
    """Build and validate an environment from a parsed TOML document; a table path is relative to base."""
    _keys("", data, _TOP)
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise EnvError("name: required, a non-empty string")
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise EnvError("description: expected a string")
    lever = _vector("lever_arm_m", data.get("lever_arm_m", [0.0, 0.0, 0.0]), largest=MAX_LEVER_ARM_M)
    rotor = data.get("rotor_frequency_hz")
    rotor = None if rotor is None else _frequency("rotor_frequency_hz", rotor)
    parts: list[Part] = []
    for sect, builder in (("broadband", lambda k, t: _band(k, t)), ("peak", lambda k, t: _peak(k, t, rotor))):
        items = data.get(sect, [])
        if not isinstance(items, list):
            raise EnvError(f"{sect}: expected an array of tables ([[{sect}]])")
        if len(parts) + len(items) > MAX_PARTS:
            raise EnvError(f"{sect}: {len(parts) + len(items)} parts, above the limit of {MAX_PARTS} (use a table)")
        parts += [builder(f"{sect}[{i}]", t) for i, t in enumerate(items)]
    table = None
    if "table" in data:
        if not isinstance(data["table"], str):
            raise EnvError("table: expected the path of a CSV file (relative to this file)")
        p = Path(data["table"])
        table = read_csd_csv(p if p.is_absolute() or base is None else base / p, key="table")
    if not parts and table is None:
        raise EnvError("environment: no [[broadband]], [[peak]] or table: nothing vibrates")
    return _check_levels(
        Environment(
            name=name,
            parts=tuple(parts),
            table=table,
            lever_arm_m=tuple(lever.tolist()),
            rotor_frequency_hz=rotor,
            description=desc,
            source=source,
        )
    )


def from_csd(frequency_hz, csd, name: str = "tabulated", lever_arm_m=(0.0, 0.0, 0.0)) -> Environment:
    """An environment from arrays: frequencies (n,) Hz and the centre CSD (n, 6, 6) per Hz."""
    f = np.asarray(frequency_hz, float)
    s = np.asarray(csd, complex)
    if f.ndim != 1 or len(f) < 2 or s.shape != (len(f), 6, 6):
        raise EnvError(f"csd: expected frequencies (n >= 2,) and a CSD (n, 6, 6), got {f.shape} and {s.shape}")
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(s))):
        raise EnvError("csd: NaN or infinite entries")
    if f[0] < 0 or np.any(np.diff(f) <= 0):
        raise EnvError("csd: frequencies must be non-negative and increasing")
    check_spectra("csd", s, [f" at f = {f[r]:g} Hz" for r in range(len(f))])
    lever = _vector("lever_arm_m", list(lever_arm_m), largest=MAX_LEVER_ARM_M)
    return _check_levels(Environment(name=name, table=Table(f, s, "arrays"), lever_arm_m=tuple(lever.tolist())))


def load_environment(spec: str | Path) -> Environment:
    """An environment from a preset name (ch46c, broadband, harmonic), a TOML file or a CSV table."""
    path = Path(spec)
    if not (isinstance(spec, str) and spec in PRESETS) and path.suffix.lower() == ".csv" and path.is_file():
        return _check_levels(
            Environment(name=path.stem, table=read_csd_csv(path, key=str(path.name)), source=str(path))
        )
    data, source = tomlfile.read(spec, PRESETS, "environment", EnvError, prefix="env_")
    base = Path(str(resources.files("tdfg.presets"))) if source.startswith("preset:") else path.parent
    return from_dict(data, source=source, base=base)


# --------------------------------------------------------------------------- inspection


def _coherences(env: Environment, count: int = 6) -> list[dict]:
    """The strongest band-integrated coherences |sum S_ab| / sqrt(sum S_aa sum S_bb) (E-7)."""
    f = env.grid_hz()
    s = env.csd_hz(f)
    tot = np.trapezoid(s, f, axis=0)
    d = np.sqrt(np.maximum(np.real(np.diag(tot)), 1e-300))
    out = []
    for a in range(6):
        for b in range(a + 1, 6):
            g = tot[a, b] / (d[a] * d[b])
            # the largest single-frequency coherence too (where both channels carry power)
            num = np.abs(s[:, a, b]) ** 2
            den = np.real(s[:, a, a]) * np.real(s[:, b, b])
            ok = den > 1e-12 * den.max() if den.max() > 0 else den > 0
            peak = float(np.sqrt(np.max(num[ok] / den[ok]))) if np.any(ok) else 0.0
            out.append(
                {
                    "pair": [CHANNELS[a], CHANNELS[b]],
                    "magnitude": float(abs(g)),
                    "phase_rad": float(np.angle(g)),
                    "max_coherence": min(peak, 1.0),
                }
            )
    out.sort(key=lambda c: -float(c["magnitude"]))  # type: ignore[arg-type]
    return out[:count]


def summary(env: Environment) -> dict:
    """rms per channel (SI), angular-acceleration rms, peaks, lever arm, strongest coherences."""
    acc = np.sqrt(np.maximum(np.diag(env.angular_accel_covariance()), 0.0))
    return {
        "name": env.name,
        "source": env.source,
        "rms": env.rms(),
        "angular_accel_rms_rad_s2": dict(zip(("W_x", "W_y", "W_z"), acc.tolist())),
        "peaks_hz": list(env.peaks_hz),
        "lever_arm_m": list(env.lever_arm_m),
        "parts": [f"{p.label}: {p.shape.describe()}" for p in env.parts]
        + ([f"table {env.table.source}"] if env.table is not None else []),
        "coherences": _coherences(env),
    }


def format_summary(env: Environment) -> str:
    """The summary in the report's units: deg/s, rad/s^2 and g."""
    s = summary(env)
    lines = [f"environment {env.name} ({env.source or 'built in code'})"]
    if env.description:
        lines.append(f"  {env.description}")
    lines.append("  lever arm (m): [{:g}, {:g}, {:g}]".format(*env.lever_arm_m))
    lines.append(f"  {'axis':>4} {'rate rms deg/s':>15} {'ang. accel rms rad/s^2':>23} {'specific force rms g':>21}")
    for ax in "xyz":
        lines.append(
            f"  {ax:>4} {math.degrees(s['rms'][f'W_{ax}']):15.4f} "
            f"{s['angular_accel_rms_rad_s2'][f'W_{ax}']:23.4f} {s['rms'][f'f_{ax}'] / STANDARD_GRAVITY_M_S2:21.4f}"
        )
    lines.append("  parts: " + "; ".join(s["parts"]))
    if s["peaks_hz"]:
        lines.append("  peaks (Hz): " + ", ".join(f"{f:.2f}" for f in s["peaks_hz"]))
    lines.append("  strongest coherences (over all frequencies, magnitude / phase deg / largest at one frequency):")
    for c in s["coherences"]:
        lines.append(
            f"    {c['pair'][0]}-{c['pair'][1]}: {c['magnitude']:.3f} / "
            f"{math.degrees(c['phase_rad']):+7.1f} / {c['max_coherence']:.3f}"
        )
    return "\n".join(lines)


def plot(env: Environment, path: str | Path) -> Path:
    """Auto-spectra (SI per Hz, log-log) and coherence / phase of the strongest pairs to a PNG."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise TdfgError(
            "plot: matplotlib is not installed (pip install matplotlib, or the project's 'docs' extra)"
        ) from None
    f = env.grid_hz()
    f = f[(f > 0)]
    s = env.csd_hz(f)
    auto = np.real(np.einsum("kii->ki", s))
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for i, c in enumerate(CHANNELS):
        (ax[0] if i < 3 else ax[1]).loglog(f, np.maximum(auto[:, i], 1e-300), label=c)
    ax[0].set_ylabel("rate PSD (rad/s)$^2$/Hz")
    ax[1].set_ylabel("specific force PSD (m/s$^2$)$^2$/Hz")
    for a in ax[:2]:
        top = a.get_lines()
        ymax = max(np.max(line.get_ydata()) for line in top)
        a.set_ylim(ymax * 1e-8, ymax * 3)
        a.legend(ncol=3, fontsize=8)
        a.grid(True, which="both", alpha=0.3)
    ph = ax[2].twinx()
    for coh in _coherences(env, 3):
        a, b = CHANNELS.index(coh["pair"][0]), CHANNELS.index(coh["pair"][1])
        den = np.sqrt(auto[:, a] * auto[:, b])
        ok = den > 1e-10 * den.max()
        g = np.where(ok, s[:, a, b] / np.where(ok, den, 1.0), np.nan)
        (line,) = ax[2].semilogx(f, np.abs(g), label=f"|coh| {coh['pair'][0]}-{coh['pair'][1]}")
        ph.semilogx(f, np.degrees(np.angle(g)), ":", color=line.get_color())
    ax[2].set_ylim(0, 1.05)
    ax[2].set_ylabel("coherence magnitude")
    ph.set_ylabel("phase, deg (dotted)")
    ph.set_ylim(-180, 180)
    ax[2].set_xlabel("frequency (Hz)")
    ax[2].legend(fontsize=8, loc="lower left")
    ax[2].grid(True, which="both", alpha=0.3)
    fig.suptitle(f"vibration environment {env.name}: CSD at the IMU")
    fig.tight_layout()
    try:
        return files.save_figure(fig, path)
    finally:
        plt.close(fig)

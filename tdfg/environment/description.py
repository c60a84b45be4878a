"""The vibration environment: its parts at the vibration centre, the lever arm to the IMU, and the
CSD, covariances and Spectrum they give (docs/environment.md, E-1 ... E-4)."""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from tdfg.environment.levels import MAX_FORCE_RMS_M_S2, MAX_RATE_RMS_RAD_S  # the Spectrum's own limits
from tdfg.environment.realisation import realise
from tdfg.environment.shapes import Part, Peak, Table, table_grid_hz
from tdfg.environment.spectrum import CHANNELS, EnvError, Spectrum, fraction_of

if TYPE_CHECKING:
    from tdfg.environment.realisation import Realisation


def _cross_matrix(r: np.ndarray) -> np.ndarray:
    """[r]x with [r]x v = r x v."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True)
class Environment:
    """A validated vibration environment (build it with load_environment, from_dict or from_csd).

    A stationary random 6-DOF motion: the sum of `parts` (each a unit-area shape times a constant
    6 x 6 matrix, E-2) and an optional `table` (E-3) at the vibration centre, carried to the IMU
    by the rigid lever arm (E-4). Channels CHANNELS, vehicle axes, S_ab = E[X_a X_b^*].

    Parameters
    ----------
    name : str
        the environment's name.
    parts : tuple of Part, optional
        the [[broadband]] and [[peak]] parts, each a Band or Peak shape (Hz) and a (6, 6) complex
        Hermitian positive semidefinite matrix, SI^2.
    table : Table or None, optional
        a tabulated CSD per Hz, linear between its rows, zero outside them.
    lever_arm_m : (3,) tuple of float, optional
        the IMU's position from the vibration centre, m, vehicle axes.
    rotor_frequency_hz : float or None, optional
        the rotor's frequency (Hz) that harmonic peaks refer to.
    description : str, optional
        a line describing the vehicle.
    source : str, optional
        where it was read from (a preset, a file), for messages.
    accept_band_loss : bool, optional
        accept a material loss of variance (refuse_loss) in what is made of it: its spectrum's
        analyses (Spectrum.accept_band_loss) and its realisations (realise_followable). The one
        place the choice is made (accepting_band_loss; ``--allow-band-loss``).

    Raises
    ------
    EnvError
        for total levels that are not finite or exceed the plausibility limits (MAX_RATE_RMS_RAD_S,
        MAX_FORCE_RMS_M_S2), naming the channel; load_environment, from_dict and from_csd validate
        the rest.
    """

    name: str
    parts: tuple[Part, ...] = ()
    table: Table | None = None
    lever_arm_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotor_frequency_hz: float | None = None
    description: str = ""
    source: str = field(default="", compare=False)
    accept_band_loss: bool = field(default=False, compare=False)

    def __post_init__(self) -> None:
        with np.errstate(all="ignore"):
            cov = np.diag(self.covariance())
            acc = np.diag(self.angular_accel_covariance())
        for c, v, top in zip(CHANNELS, cov, (MAX_RATE_RMS_RAD_S,) * 3 + (MAX_FORCE_RMS_M_S2,) * 3):
            unit = "rad/s" if c.startswith("W") else "m/s^2"
            if not (math.isfinite(v) and math.sqrt(max(v, 0.0)) <= top):
                raise EnvError(
                    f"{self.source or self.name}: {c} rms {math.sqrt(max(v, 0.0)) if math.isfinite(v) else v:.3g} "
                    f"{unit} is outside the plausible range (at most {top:g} {unit})"
                )
        if not np.all(np.isfinite(acc)):
            raise EnvError(f"{self.source or self.name}: the angular acceleration's variance is not finite")

    # ------------------------------------------------------------------ the spectrum
    @property
    def _lever(self) -> np.ndarray:
        """L (6, 6) real: T(w) = 1 + i w L moves the centre's motion to the IMU (E-4)."""
        out = np.zeros((6, 6))
        out[3:, :3] = -_cross_matrix(np.asarray(self.lever_arm_m, float))
        return out

    def csd_centre_hz(self, f_hz: np.ndarray) -> np.ndarray:
        """CSD at the vibration centre.

        Parameters
        ----------
        f_hz : (k,) array_like of float
            frequencies, Hz.

        Returns
        -------
        (k, 6, 6) ndarray of complex
            one-sided CSD per Hz.

        Raises
        ------
        ValueError
            for frequencies that are not numbers (numpy).
        """
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        out = np.zeros((len(f), 6, 6), complex)
        for p in self.parts:
            out += p.shape.value(f)[:, None, None] * p.matrix
        if self.table is not None:
            out += self.table.value(f)
        return out

    def csd_hz(self, f_hz: np.ndarray) -> np.ndarray:
        """One-sided CSD at the IMU, T S T^H (E-4).

        Parameters
        ----------
        f_hz : (k,) array_like of float
            frequencies, Hz.

        Returns
        -------
        (k, 6, 6) ndarray of complex
            per Hz, channel order CHANNELS.

        Raises
        ------
        ValueError
            for frequencies that are not numbers (numpy).
        """
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        s = self.csd_centre_hz(f)
        if not any(self.lever_arm_m):
            return s
        t = np.eye(6) + (2j * np.pi * f)[:, None, None] * self._lever
        return t @ s @ np.conj(np.swapaxes(t, 1, 2))

    def csd_rad_s(self, w_rad_s: np.ndarray) -> np.ndarray:
        """One-sided CSD at the IMU per rad/s: csd_hz(w / 2 pi) / 2 pi.

        Parameters
        ----------
        w_rad_s : (k,) array_like of float
            angular frequencies, rad/s.

        Returns
        -------
        (k, 6, 6) ndarray of complex
            per rad/s (<a b> = integral Re(h_a S h_b^H) dw).

        Raises
        ------
        ValueError
            for frequencies that are not numbers (numpy).
        """
        return self.csd_hz(np.atleast_1d(np.asarray(w_rad_s, float)) / (2 * math.pi)) / (2 * math.pi)

    def line_csd_hz(self, f_hz: np.ndarray) -> list[np.ndarray]:
        """Per [[peak]] part, its CSD at the IMU (E-4 applied): the parts that are lines, a rotor
        harmonic's constant amplitude with its frequency wandering over the peak's width
        (docs/error_model.md, "Lines and a Gaussian part"). Bands and a table are the Gaussian rest.

        Parameters
        ----------
        f_hz : (k,) array_like of float
            frequencies, Hz.

        Returns
        -------
        list of (k, 6, 6) ndarray of complex
            one per peak, per Hz.

        Raises
        ------
        ValueError
            for frequencies that are not numbers (numpy).
        """
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        t = np.eye(6) + (2j * np.pi * f)[:, None, None] * self._lever
        out = []
        for p in self.parts:
            if isinstance(p.shape, Peak):
                s = p.shape.value(f)[:, None, None] * p.matrix
                out.append(t @ s @ np.conj(np.swapaxes(t, 1, 2)) if any(self.lever_arm_m) else s)
        return out

    def density_rad_s(self, w: float) -> np.ndarray:
        """One-sided CSD per rad/s at one frequency: csd_rad_s([w])[0].

        Parameters
        ----------
        w : float
            angular frequency, rad/s.

        Returns
        -------
        (6, 6) ndarray of complex
            per rad/s.

        Raises
        ------
        ValueError
            for a frequency that is not a number (numpy).
        """
        return self.csd_rad_s(np.array([w]))[0]

    def spectrum(self) -> Spectrum:
        """The environment at the IMU as the Spectrum every analysis takes: csd_rad_s on its own
        grid (grid_rad_s), the peaks as its line parts, its exact band integrals for the
        bookkeeping of what the grid or a band leaves out.

        Returns
        -------
        Spectrum

        Examples
        --------
        >>> import tdfg
        >>> s = tdfg.load_environment("harmonic").spectrum()
        >>> s.values.shape[1:], len(s.lines)  # 6 x 6 per grid point; one line part
        ((6, 6), 1)
        """
        grid = self.grid_rad_s()
        values = self.csd_rad_s(grid)
        lines = tuple(x / (2 * math.pi) for x in self.line_csd_hz(grid / (2 * math.pi)))
        return Spectrum(
            grid,
            values,
            lines,
            band_variance=self._band_variance_rad_s,
            name=self.name,
            accept_band_loss=self.accept_band_loss,
        )

    def accepting_band_loss(self, accept: bool = True) -> Environment:
        """This environment, with a material loss of variance accepted (or, False, refused) in its
        spectrum's analyses and its realisations (accept_band_loss).

        Parameters
        ----------
        accept : bool, optional
            accept the loss (default) or refuse it.

        Returns
        -------
        Environment
            of the same class, every other field shared.

        Examples
        --------
        >>> import tdfg
        >>> tdfg.load_environment("ch46c").accepting_band_loss().spectrum().accept_band_loss
        True
        """
        out = copy.copy(self)
        object.__setattr__(out, "accept_band_loss", bool(accept))
        return out

    def _band_variance_rad_s(self, lo_rad_s: float, hi_rad_s: float) -> np.ndarray:
        return np.diag(self.covariance(lo_rad_s / (2 * math.pi), hi_rad_s / (2 * math.pi)))

    @property
    def peaks_hz(self) -> tuple[float, ...]:
        """The centre frequencies (Hz) of the [[peak]] parts."""
        return tuple(p.shape.frequency_hz for p in self.parts if isinstance(p.shape, Peak))

    def grid_hz(self) -> np.ndarray:
        """Frequencies that resolve every part: 10 points per peak width over +-8 widths, 600
        log-spaced points per band and its roll-offs, and a table's rows with each segment
        subdivided at TABLE_POINTS_PER_DECADE (table_grid_hz).

        Returns
        -------
        (k,) ndarray of float
            increasing, positive, Hz.
        """
        pts = [p.shape.grid_hz() for p in self.parts]
        if self.table is not None:
            pts.append(table_grid_hz(self.table.frequency_hz))
        g = np.unique(np.concatenate(pts)) if pts else np.array([1.0])
        return g[g > 0]

    def grid_rad_s(self) -> np.ndarray:
        """grid_hz() in rad/s: the grid of spectrum().

        Returns
        -------
        (k,) ndarray of float
            increasing, positive, rad/s.
        """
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
        """integral_lo^hi S_imu df, exact: S0 + i (L S1 - S1 L^T) + L S2 L^T with
        Sk = integral (2 pi f)^k S_centre df (E-4).

        Parameters
        ----------
        lo_hz : float
            the band's lower edge, Hz.
        hi_hz : float
            its upper edge, Hz.

        Returns
        -------
        (6, 6) ndarray of complex
            SI^2.

        Raises
        ------
        ValueError
            for band edges that are not numbers (numpy).
        """
        s = [self._centre_integral(lo_hz, hi_hz, k)[0] * (2 * math.pi) ** k for k in range(3)]
        lv = self._lever
        return s[0] + 1j * (lv @ s[1] - s[1] @ lv.T) + lv @ s[2] @ lv.T

    def covariance(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        """Covariance of the IMU channels (linear part) over [lo, hi] Hz: Re band_csd_hz.

        Parameters
        ----------
        lo_hz : float
            the band's lower edge, Hz.
        hi_hz : float
            its upper edge, Hz.

        Returns
        -------
        (6, 6) ndarray of float
            SI^2.

        Raises
        ------
        ValueError
            for band edges that are not numbers (numpy).
        """
        return np.real(self.band_csd_hz(lo_hz, hi_hz))

    def angular_accel_covariance(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        """Covariance of the angular acceleration over [lo, hi] Hz: Re integral w^2 S_WW df.

        Parameters
        ----------
        lo_hz : float
            the band's lower edge, Hz.
        hi_hz : float
            its upper edge, Hz.

        Returns
        -------
        (3, 3) ndarray of float
            (rad/s^2)^2.

        Raises
        ------
        ValueError
            for band edges that are not numbers (numpy).
        """
        return np.real(self._centre_integral(lo_hz, hi_hz, 2)[0][:3, :3]) * (2 * math.pi) ** 2

    def rms(self) -> dict[str, float]:
        """rms of each IMU channel (linear part, all frequencies).

        Returns
        -------
        dict of str to float
            CHANNELS to rms, rad/s or m/s^2.

        Examples
        --------
        >>> import tdfg
        >>> rms = tdfg.load_environment("harmonic").rms()
        >>> round(rms["W_x"], 4), round(rms["f_z"], 2)
        (0.01, 5.0)
        """
        return dict(zip(CHANNELS, np.sqrt(np.maximum(np.diag(self.covariance()), 0.0)).tolist()))

    def variance_fraction(self, lo_hz: float, hi_hz: float) -> np.ndarray:
        """Fraction of each IMU channel's variance (linear part) within [lo, hi] Hz.

        Parameters
        ----------
        lo_hz : float
            the band's lower edge, Hz.
        hi_hz : float
            its upper edge, Hz.

        Returns
        -------
        (6,) ndarray of float
            in [0, 1]; 1 for a channel without variance.

        Raises
        ------
        ValueError
            for band edges that are not numbers (numpy).
        """
        total = np.diag(self.covariance())
        part = np.diag(self.covariance(lo_hz, hi_hz))
        return fraction_of(part, total)

    def realise(
        self,
        duration_s: float,
        sample_rate_hz: float,
        seed: int,
        *,
        max_frequency_hz: float | None = None,
        gaussian: bool = False,
    ) -> Realisation:
        """One period of a periodic band-limited realisation (E-5; tdfg.environment.realisation.realise).

        Parameters
        ----------
        duration_s : float
            the period T, s; T x sample_rate_hz a whole number of samples >= 8.
        sample_rate_hz : float
            samples per second.
        seed : int
            the random phases' seed, >= 0 (the same seed, the same realisation, bit for bit).
        max_frequency_hz : float or None, optional
            the highest line kept, Hz.
        gaussian : bool, optional
            complex normal amplitudes instead of unit ones with random phases.

        Returns
        -------
        Realisation

        Raises
        ------
        EnvError
            for a seed, duration or sample rate out of range.
        """
        return realise(self, duration_s, sample_rate_hz, seed, max_frequency_hz=max_frequency_hz, gaussian=gaussian)

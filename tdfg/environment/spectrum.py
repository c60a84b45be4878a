"""The spectrum an analysis takes: a one-sided 6 x 6 cross-spectral density per rad/s on a grid.

Channels, in this order (CHANNELS): the angular rate W_x, W_y, W_z (rad/s) and the specific force
f_x, f_y, f_z (m/s^2), vehicle (or case) axes. S_ab(w) = E[X_a X_b^*] per rad/s, one-sided, so
that the covariance is <x_a x_b> = integral Re S_ab dw and a mean product of two signals with
transfer rows h_a, h_b is <a b> = integral Re(h_a S h_b^H) dw (docs/environment.md, E-1).

Conjugation: ``scipy.signal.csd(x_a, x_b)`` estimates E[conj(X_a) X_b], the conjugate of S_ab
(tested in tests/test_spectrum.py on a realisation).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from tdfg.environment.levels import check_levels
from tdfg.errors import TdfgValueError

CHANNELS = ("W_x", "W_y", "W_z", "f_x", "f_y", "f_z")
PSD_TOLERANCE = 1e-9  # eigenvalues down to -tol x the largest count as zero (of the coherence matrix)
#: A run or a prediction that loses more than this fraction of a channel's variance is refused.
MATERIAL_LOSS = 0.01


EnvError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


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


def _check_line_parts(key: str, values: np.ndarray, lines: tuple[np.ndarray, ...], where: list[str]) -> None:
    """Refuse line parts that are not Hermitian positive semidefinite, or whose sum exceeds the
    values (the Gaussian rest values - sum(lines) indefinite). Unit-free on each channel's scale
    over the whole grid, sqrt(max_k S_aa(w_k)): a line part's far tail, where its entries
    underflow, is judged against the whole spectrum, not against its own rounding."""
    scale = np.sqrt(np.max(np.real(np.einsum("kii->ki", values)), axis=0))
    silent = scale <= 0
    inv = np.where(silent, 0.0, 1.0 / np.where(silent, 1.0, scale))
    parts = [(f"{key} line part {n}", x) for n, x in enumerate(lines)]
    parts.append((f"{key} lines", values - sum(lines)))  # the Gaussian rest
    for name, x in parts:
        if np.any(np.abs(x[:, silent, :]) > 0) or np.any(np.abs(x[:, :, silent]) > 0):
            raise EnvError(f"{name}: content in a channel the values leave silent (the lines are a part of the values)")
        n = inv[None, :, None] * x * inv[None, None, :]
        asym = np.max(np.abs(n - np.conj(np.swapaxes(n, 1, 2))), axis=(1, 2))
        lam = np.linalg.eigvalsh(n)[:, 0]
        bad = (asym > PSD_TOLERANCE) | (lam < -PSD_TOLERANCE)
        if np.any(bad):
            r = int(np.nonzero(bad)[0][0])
            why = "not Hermitian" if asym[r] > PSD_TOLERANCE else f"indefinite (eigenvalue {lam[r]:.3g})"
            if name.endswith(" lines"):
                why += ": the line parts exceed the values (the lines are a part of the values)"
            raise EnvError(f"{name}{where[r]}: {why}, on each channel's scale over the grid")


def _where(where: list[str] | None, r: int) -> str:
    return where[r] if where is not None and r < len(where) else f" (matrix {r})"


# --------------------------------------------------------------------------- the integration rule


def trapezoid_weights(grid: np.ndarray) -> np.ndarray:
    """The trapezoid rule's weights on a grid: integral f dx = sum weights_k f(x_k) for f linear
    between the points.

    Parameters
    ----------
    grid : (k,) ndarray of float
        the points, increasing, at least two (any unit: the weights carry it).

    Returns
    -------
    (k,) ndarray of float
        (x_{k+1} - x_{k-1}) / 2 inside, half the end intervals at the ends.

    Raises
    ------
    EnvError
        for a grid that is not 1-D, increasing and of at least two points.
    """
    g = np.asarray(grid, float)
    if g.ndim != 1 or len(g) < 2 or np.any(np.diff(g) <= 0):
        raise EnvError("grid_rad_s: expected an increasing 1-D grid of at least two points")
    wt = np.zeros_like(g)
    dg = np.diff(g)
    wt[:-1] += dg / 2
    wt[1:] += dg / 2
    return wt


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
    """'W_x 100.0 %, W_y ...': a fraction (6,) per channel in percent."""
    return ", ".join(f"{c} {100 * x:.1f} %" for c, x in zip(CHANNELS, np.asarray(fraction, float)))


def fraction_of(part: np.ndarray, total: np.ndarray) -> np.ndarray:
    """part / total per channel, clipped to [0, 1]; 1 for a channel without variance (total 0)."""
    frac = np.where(total > 0, part / np.where(total > 0, total, 1.0), 1.0)
    return np.clip(frac, 0.0, 1.0)


def refuse_loss(
    fraction: np.ndarray,
    what: str,
    allow: bool,
    error: type[TdfgValueError] = EnvError,
    option: str = "accepting_band_loss()",
) -> str | None:
    """Refuse (`error`) a material loss of variance (band_loss) unless `allow` (the message names
    `option`, what accepts it); returns the loss sentence (None: nothing material lost) for the
    caller to report."""
    loss = band_loss(fraction, what)
    if loss is not None and not allow:
        raise error(f"{loss}: the rest lies outside its band ({option} to accept it)")
    return loss


# --------------------------------------------------------------------------- the spectrum


def _numbers(key: str, a, dtype: type) -> np.ndarray:
    """`a` as an array of `dtype`, or a refusal naming `key` (a string, None or another object)."""
    try:
        return np.asarray(a, dtype)
    except (TypeError, ValueError) as exc:
        raise EnvError(f"{key}: expected numbers, got {type(a).__name__} ({exc})") from None


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class Spectrum:
    """A one-sided cross-spectral density per rad/s tabulated on a grid, with its integration rule.

    Every spectral analysis (tdfg.sepp.predict_system_errors, tdfg.errormodel.error_terms, tdfg.trade.trade_sweep) takes
    one. Integrals are sums over the grid: integral g(w) S(w) dw = sum_k weights_k g(w_k) S_k,
    the trapezoid rule (trapezoid_weights) unless `weights` is given (lines: weight 1 and
    values (1/2) U U^H, of_lines). Per-Hz views (values_hz) are for the edges only.

    Conjugation: S_ab = E[X_a X_b^*]; ``scipy.signal.csd(x_a, x_b)`` returns conj(S_ab).

    Parameters
    ----------
    grid_rad_s : (k,) ndarray of float
        angular frequencies, rad/s; increasing for the trapezoid rule.
    values : (k, 6, 6) ndarray of complex
        S(w_k), per rad/s, channel order CHANNELS: (rad/s)^2 per rad/s, (m/s^2)^2 per rad/s and
        their products.
    lines : tuple of (k, 6, 6) ndarray of complex, optional
        the parts of `values` that are lines (a rotor harmonic's constant amplitude, its frequency
        wandering over the part); the rest is Gaussian. Only the mean of abs(x) tells them apart
        (docs/error_model.md, "Lines and a Gaussian part"); an analysis uses them where asked.
    weights : (k,) ndarray of float, optional
        the integration weights, rad/s; default the trapezoid rule on the grid.
    band_variance : callable, optional
        ``band_variance(lo_rad_s, hi_rad_s) -> (6,)`` the exact variance of each channel of what
        the grid samples, within [lo, hi] rad/s (an environment's closed-form integrals); None:
        the grid's own sum (nothing lies outside it).
    name : str, optional
        what the spectrum is of, for messages.
    accept_band_loss : bool, optional
        the one place a loss of variance is accepted: an analysis of this spectrum (sepp, trade)
        refuses a grid or band that keeps less than 1 - MATERIAL_LOSS of a channel's variance
        unless it is True (accepting_band_loss; Environment.spectrum carries the environment's).

    Attributes
    ----------
    grid_fraction : (6,) ndarray of float
        the fraction of each channel's exact variance the grid integrates (1 for a silent channel).

    Raises
    ------
    EnvError
        for shapes that do not match, a grid that is not increasing (trapezoid rule), NaN or
        infinite entries.
    """

    grid_rad_s: np.ndarray
    values: np.ndarray
    lines: tuple[np.ndarray, ...] = ()
    weights: np.ndarray = None  # type: ignore[assignment]  # None: the trapezoid rule, set here
    band_variance: Callable[[float, float], np.ndarray] | None = field(default=None, repr=False)
    name: str = ""
    accept_band_loss: bool = False

    def __post_init__(self) -> None:
        g = _numbers("grid_rad_s", self.grid_rad_s, float)
        s = _numbers("values", self.values, complex)
        if g.ndim != 1 or s.shape != (len(g), 6, 6):
            raise EnvError(f"spectrum: expected a grid (k,) and values (k, 6, 6), got {g.shape} and {s.shape}")
        if not (np.all(np.isfinite(g)) and np.all(np.isfinite(s))):
            raise EnvError("spectrum: NaN or infinite entries on the grid")
        if np.any(g < 0):
            raise EnvError(f"grid_rad_s: a one-sided spectrum has no negative frequency, got {g.min():g} rad/s")
        if self.band_variance is not None and not callable(self.band_variance):
            raise EnvError(
                f"band_variance: expected a function (lo_rad_s, hi_rad_s) -> (6,), got {self.band_variance!r}"
            )
        object.__setattr__(self, "_rule_trapezoid", self.weights is None)
        if self.weights is None:
            wt = trapezoid_weights(g)
        else:
            wt = _numbers("weights", self.weights, float)
            if wt.shape != g.shape or not np.all(np.isfinite(wt)):
                raise EnvError(f"spectrum: weights must be finite, one per grid point ({len(g)}), got {wt.shape}")
            if np.any(wt < 0):
                raise EnvError(f"weights: an integration weight is negative ({wt.min():g} rad/s)")
            if len(wt) and not np.any(wt > 0):
                raise EnvError("weights: all zero (the spectrum would integrate to nothing)")
        if isinstance(self.lines, np.ndarray):
            raise EnvError("lines: expected a tuple of (k, 6, 6) line parts, got one array")
        lines = tuple(_numbers("lines", x, complex) for x in self.lines)
        if any(x.shape != s.shape for x in lines):
            raise EnvError(f"spectrum: each line part must be (k, 6, 6) on the grid of {len(g)}")
        if not all(np.all(np.isfinite(x)) for x in lines):
            raise EnvError("lines: NaN or infinite entries in a line part")
        for name, value in (("grid_rad_s", g), ("values", s), ("weights", wt)):
            object.__setattr__(self, name, _frozen(value))
        object.__setattr__(self, "lines", tuple(_frozen(x) for x in lines))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def tabulate(cls, density: Callable[[float], np.ndarray], grid_rad_s: np.ndarray, name: str = "") -> Spectrum:
        """A density ``density(w) -> (6, 6)`` per rad/s tabulated on `grid_rad_s` (k,) rad/s.

        Parameters
        ----------
        density : callable
            ``density(w)`` the (6, 6) one-sided CSD per rad/s at w rad/s.
        grid_rad_s : (k,) ndarray of float
            angular frequencies, rad/s, increasing.
        name : str, optional
            what it is of.

        Returns
        -------
        Spectrum

        Raises
        ------
        EnvError
            for a density that is not (6, 6) and finite at every grid point.
        """
        grid = np.asarray(grid_rad_s, float)
        s = np.array([np.asarray(density(float(w)), complex) for w in grid])
        if s.shape != (len(grid), 6, 6):
            raise EnvError(f"density: expected a (6, 6) matrix per frequency, got {s.shape[1:]}")
        if not np.all(np.isfinite(s)):
            raise EnvError("density: must be finite on the grid")
        return cls(grid, s, name=name)

    @classmethod
    def of_lines(cls, w_rad_s: np.ndarray, phasors: np.ndarray, name: str = "lines") -> Spectrum:
        """Deterministic lines Re(U_k exp(i w_k t)) as a spectrum: values (1/2) U U^H, weights 1.

        Parameters
        ----------
        w_rad_s : (n,) ndarray of float
            the lines' angular frequencies, rad/s.
        phasors : (n, 6) ndarray of complex
            their complex amplitudes U_k over CHANNELS, SI.
        name : str, optional
            what they are of.

        Returns
        -------
        Spectrum

        Raises
        ------
        EnvError
            for shapes that do not match, or a frequency that is not positive.
        """
        w = _numbers("w_rad_s", w_rad_s, float).reshape(-1)
        u = _numbers("phasors", phasors, complex)
        if u.size != 6 * len(w):
            raise EnvError(f"phasors: expected (n, 6) for the {len(w)} lines, got shape {u.shape}")
        if np.any(~(w > 0)):
            raise EnvError(
                f"w_rad_s: a line's frequency must be positive (a constant is a motion component), got {w!r}"
            )
        return cls(w, line_spectra(u.reshape(len(w), 6)), weights=np.ones(len(w)), name=name)

    # ------------------------------------------------------------------ views and transforms
    @property
    def frequency_hz(self) -> np.ndarray:
        """The grid in Hz, (k,)."""
        return self.grid_rad_s / (2 * math.pi)

    def values_hz(self) -> np.ndarray:
        """The values per Hz (for CSV files and plots): S_hz(f) = 2 pi S(2 pi f).

        Returns
        -------
        (k, 6, 6) ndarray of complex
            per Hz, at frequency_hz.
        """
        return self.values * (2 * math.pi)

    def _with(self, values: np.ndarray, lines: tuple[np.ndarray, ...], band_variance) -> Spectrum:
        """The same grid and rule (trapezoid stays trapezoid) with other values."""
        weights = None if self.__dict__["_rule_trapezoid"] else self.weights
        out = Spectrum(self.grid_rad_s, values, lines, weights, band_variance, self.name, self.accept_band_loss)  # type: ignore[arg-type]
        return out._checked_if(self)

    def accepting_band_loss(self, accept: bool = True) -> Spectrum:
        """This spectrum, its analyses told to accept (or, False, to refuse) a material loss of
        variance (refuse_loss): the arrays, the checks already made and their caches are shared.

        Parameters
        ----------
        accept : bool, optional
            accept the loss (default) or refuse it.

        Returns
        -------
        Spectrum
        """
        out = copy.copy(self)
        object.__setattr__(out, "accept_band_loss", bool(accept))
        return out

    def _checked_if(self, source: Spectrum) -> Spectrum:
        """Mark this spectrum checked where `source` was: T S T^H, a subset of the points or the
        values without their lines are Hermitian positive semidefinite when S is (each line part
        and the Gaussian rest alike), so check() need not decompose them again."""
        if source.__dict__.get("_checked"):
            object.__setattr__(self, "_checked", True)
        return self

    def transformed(self, t: np.ndarray) -> Spectrum:
        """The spectrum of the channels T x (e.g. vehicle axes into case axes): T S T^H.

        Parameters
        ----------
        t : (6, 6) ndarray of float
            the transform, real.

        Returns
        -------
        Spectrum
            on the same grid and rule, its lines transformed alike; band_variance is dropped
            (the exact integrals are of the untransformed channels).

        Raises
        ------
        EnvError
            for a transform that is not a real, finite (6, 6) matrix.
        """
        t = _numbers("t", t, complex)
        if t.shape != (6, 6) or not np.all(np.isfinite(t)) or np.any(t.imag != 0):
            raise EnvError(f"t: expected a real, finite (6, 6) transform of the channels, got shape {t.shape}")
        t = t.real
        return self._with(t @ self.values @ t.T, tuple(t @ x @ t.T for x in self.lines), None)

    def without_lines(self) -> Spectrum:
        """The same spectrum, all of it taken as Gaussian (no line parts).

        Returns
        -------
        Spectrum
        """
        return self._with(self.values, (), self.band_variance) if self.lines else self

    def positive(self) -> Spectrum:
        """The points of positive frequency (w > 0), each with its weight on the whole grid.

        Returns
        -------
        Spectrum
        """
        keep = self.grid_rad_s > 0
        if np.all(keep):
            return self
        return Spectrum(
            self.grid_rad_s[keep],
            self.values[keep],
            tuple(x[keep] for x in self.lines),
            self.weights[keep],
            self.band_variance,
            self.name,
            self.accept_band_loss,
        )._checked_if(self)

    # ------------------------------------------------------------------ integrals and bookkeeping
    def integrate(self, y: np.ndarray) -> np.ndarray:
        """integral y(w) dw by the spectrum's rule.

        Parameters
        ----------
        y : (k, ...) ndarray
            values on the grid (e.g. Re(h_a S h_b^H) per rad/s).

        Returns
        -------
        (...) ndarray
            the integral, y's unit times rad/s.

        Raises
        ------
        EnvError
            for values whose first axis is not the grid's.
        """
        y = np.asarray(y)
        if y.ndim == 0 or len(y) != len(self.grid_rad_s):
            raise EnvError(f"y: expected values on the grid of {len(self.grid_rad_s)} points, got shape {y.shape}")
        if self.__dict__["_rule_trapezoid"]:
            return np.trapezoid(y, self.grid_rad_s, axis=0)
        return np.tensordot(self.weights, y, axes=(0, 0))

    def covariance(self) -> np.ndarray:
        """The covariance of the channels as the grid integrates it: integral Re S dw.

        Returns
        -------
        (6, 6) ndarray of float
            SI^2.
        """
        return np.real(self.integrate(self.values))

    def variance_fraction(self, lo_rad_s: float = 0.0, hi_rad_s: float = math.inf) -> np.ndarray:
        """The fraction of each channel's variance within [lo, hi] rad/s: exact where the source
        gives its integrals (band_variance), else the grid's own.

        Parameters
        ----------
        lo_rad_s : float, optional
            the band's lower edge, rad/s.
        hi_rad_s : float, optional
            its upper edge, rad/s.

        Returns
        -------
        (6,) ndarray of float
            in [0, 1]; 1 for a silent channel.

        Raises
        ------
        EnvError
            for band edges that are not numbers, a lower edge above the upper, or a band_variance
            that does not give 6 finite variances >= 0.
        """
        for key, edge in (("lo_rad_s", lo_rad_s), ("hi_rad_s", hi_rad_s)):
            if isinstance(edge, bool) or not isinstance(edge, (int, float)) or math.isnan(edge):
                raise EnvError(f"{key}: a band edge must be a number of rad/s, got {edge!r}")
        if lo_rad_s > hi_rad_s:
            raise EnvError(f"lo_rad_s: the band [{lo_rad_s:g}, {hi_rad_s:g}] rad/s has its lower edge above its upper")
        if self.band_variance is not None:
            total = self._exact(0.0, math.inf)
            part = self._exact(lo_rad_s, hi_rad_s)
        else:
            auto = np.real(np.einsum("kii->ki", self.values))
            inside = (self.grid_rad_s >= lo_rad_s) & (self.grid_rad_s <= hi_rad_s)
            total = self.weights @ auto
            part = self.weights @ (auto * inside[:, None])
        return fraction_of(part, total)

    def _exact(self, lo_rad_s: float, hi_rad_s: float) -> np.ndarray:
        """band_variance(lo, hi), refused unless 6 finite variances >= 0."""
        assert self.band_variance is not None
        v = _numbers("band_variance", self.band_variance(lo_rad_s, hi_rad_s), float)
        if v.shape != (6,) or not np.all(np.isfinite(v)) or np.any(v < 0):
            raise EnvError(f"band_variance: expected 6 finite variances >= 0 per channel, got {v!r}")
        return v

    @property
    def grid_fraction(self) -> np.ndarray:
        """Fraction (6,) of each channel's exact variance (band_variance) that the grid integrates
        by its rule; 1 for a silent channel or a spectrum without exact integrals."""
        cached = self.__dict__.get("_grid_fraction")
        if cached is None:
            if self.band_variance is None:
                cached = np.ones(6)
            else:
                got = np.real(self.integrate(np.einsum("kii->ki", self.values)))
                total = self._exact(0.0, math.inf)
                cached = fraction_of(got, total)
            object.__setattr__(self, "_grid_fraction", _frozen(cached))
        return cached

    def check(self, key: str = "spectra", error: type[TdfgValueError] = EnvError) -> Spectrum:
        """Refuse values that are not Hermitian positive semidefinite at every point (check_spectra,
        unit-free: on the coherence-normalised matrices).

        Parameters
        ----------
        key : str, optional
            the name in messages.
        error : type, optional
            the TdfgValueError subclass to raise.

        Returns
        -------
        Spectrum
            itself.

        Raises
        ------
        EnvError
            (or `error`) naming the frequency and the worst pair; for a line part that is not
            Hermitian positive semidefinite, or whose auto-spectra exceed the values' (the lines
            are parts of the values); for total levels beyond MAX_RATE_RMS_RAD_S or
            MAX_FORCE_RMS_M_S2 (the readers' plausibility limits), naming the channel.
        """
        if self.__dict__.get("_checked"):  # checked before, or made from a checked one (_checked_if)
            return self
        where = [f" at {w:g} rad/s" for w in self.grid_rad_s]
        try:
            check_spectra(key, self.values, where)
            if self.lines:
                _check_line_parts(key, self.values, self.lines, where)
            check_levels(key, self.covariance(), EnvError)
        except EnvError as exc:
            if error is EnvError:
                raise
            raise error(str(exc)) from None
        object.__setattr__(self, "_checked", True)
        return self


def checked_spectrum(spectrum: Spectrum, key: str = "spectrum", error: type[TdfgValueError] = EnvError) -> Spectrum:
    """`spectrum` itself, refused (`error`, naming `key`) unless it is a Spectrum whose values and
    line parts are Hermitian positive semidefinite (Spectrum.check); an Environment is refused with
    a pointer to env.spectrum()."""
    if not isinstance(spectrum, Spectrum):
        hint = " (give env.spectrum())" if hasattr(spectrum, "spectrum") else ""
        raise error(f"{key}: expected a tdfg.Spectrum{hint}, got {type(spectrum).__name__}")
    return spectrum.check(key, error)


def line_spectra(phasors: np.ndarray) -> np.ndarray:
    """(n, 6, 6) values (1/2) U U^H of deterministic lines U (n, 6): their mean products with weight 1."""
    u = np.asarray(phasors, complex)
    return 0.5 * u[:, :, None] * np.conj(u[:, None, :])

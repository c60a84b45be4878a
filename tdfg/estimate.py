"""Environments estimated from recordings: a 6-channel time history to a cross-spectral density.

A recording is a CSV of time_s and the six channels of tdfg.environment (W_x, W_y, W_z rad/s,
f_x, f_y, f_z m/s^2, vehicle axes at the IMU), uniformly sampled. Its CSD is Welch's estimate
through scipy.signal.csd (docs/environment.md, E-9 ... E-12):

* convention: scipy's csd(x, y) averages conj(X) Y, i.e. E[X_x^* X_y]; tdfg's S_ab = E[X_a X_b^*]
  is therefore csd(x_b, x_a) = conj(csd(x_a, x_b)) (E-9; tested with a channel that leads);
* degrees of freedom: nu = 2 K_eff, K_eff = K / (1 + 2 sum_j (1 - j/K) rho_j^2) for K segments,
  rho_j the window's overlap correlation at a shift of j hops (Welch 1967); an auto-spectrum's
  confidence interval is nu S^ / chi2_nu(1 -+ alpha/2), a cross-spectrum's real and imaginary parts
  have the complex-Wishart variances (S_aa S_bb +- Re S_ab^2) / nu (E-10);
* lines: a bin whose auto-spectrum on any channel exceeds `line_factor` times the running median
  of that channel is a line; the bins of its window lobe are merged, the broadband floor under them
  interpolated from the neighbouring bins, and the excess kept as a line: its band CSD (PSD by
  projection) on a triangle narrower than a bin at the power-weighted frequency (E-11).

The result is an environment in the project's CSV table format (loadable everywhere), and the
propagated uncertainty of any linear functional of it, such as a SEPP row (E-12).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy import signal, stats

from tdfg import environment as env_mod
from tdfg import limits
from tdfg.environment import writing as env_writing
from tdfg.hermitian import channel_scale, psd_projection
from tdfg.recording import (  # the recording, its reading and its motion: tdfg.recording
    EstimateError,
    Recording,
    read_recording,
    realisation_of,
    recording_from_realisation,
    write_recording,
)

#: the names a user calls; the Welch helpers and the command line (add_options, cmd_estimate) are
#: importable too
__all__ = [
    "Estimate",
    "EstimateError",
    "Recording",
    "estimate",
    "functional_sd",
    "read_recording",
    "realisation_of",
    "recording_from_realisation",
    "write_recording",
]


def equivalent_segments(window: np.ndarray, hop: int, segments: int) -> float:
    """K_eff = K / (1 + 2 sum_{j>=1} (1 - j/K) rho_j^2), rho_j = sum w_n w_{n+jD} / sum w^2 (E-10)."""
    w2 = float(np.sum(window**2))
    acc = 0.0
    for j in range(1, segments):
        if j * hop >= len(window):
            break
        rho = float(np.sum(window[: len(window) - j * hop] * window[j * hop :])) / w2
        acc += (1 - j / segments) * rho * rho
    return segments / (1 + 2 * acc)


def bin_correlation(window: np.ndarray, lag: int) -> float:
    """|rho|^2 of two DFT bins `lag` apart for a white input: |sum w^2 e^{-2 pi i lag n / N}|^2 / (sum w^2)^2."""
    n = np.arange(len(window))
    w2 = window**2
    return float(abs(np.sum(w2 * np.exp(-2j * np.pi * lag * n / len(window)))) ** 2 / np.sum(w2) ** 2)


@dataclass(frozen=True)
class Estimate:
    """Welch's estimate of a recording's CSD, with its degrees of freedom, confidence bounds and lines.

    Made by `estimate`. The CSD is one-sided, per Hz, in tdfg's convention S_ab = E[X_a X_b^*]
    (E-9), on the channels W_x, W_y, W_z (rad/s) and f_x, f_y, f_z (m/s^2), DC left out.

    Parameters
    ----------
    frequency_hz : (K,) ndarray of float
        the bins' frequencies, Hz, in steps of df_hz
    csd_hz : (K, 6, 6) ndarray of complex
        the estimated CSD per Hz, Hermitian
    floor_hz : (K, 6, 6) ndarray of complex
        the broadband floor per Hz: the CSD with each line's bins interpolated from its
        neighbours (positive semidefinite)
    line_bins : (K,) ndarray of bool
        the bins inside a line's lobe
    lines : tuple of (float, (6, 6) ndarray of complex)
        per detected line: its power-weighted frequency, Hz, and its band CSD over the floor
        (integrated over the band, not per Hz; positive semidefinite) (E-11)
    line_dof : tuple of float
        per line, its degrees of freedom 2 K_line, from the segments' own line powers (E-10)
    dof : float
        nu = 2 K_eff, the broadband bins' degrees of freedom (E-10)
    confidence : float
        the two-sided confidence of auto_low and auto_high, in (0, 1)
    auto_low : (K, 6) ndarray of float
        the lower confidence bound of each channel's auto-spectrum, per Hz
    auto_high : (K, 6) ndarray of float
        the upper confidence bound of each channel's auto-spectrum, per Hz
    segment : int
        samples per Welch segment
    overlap : int
        samples shared by consecutive segments
    window : str
        the window's scipy.signal.get_window name
    bin_rho2 : tuple of float
        ``|rho|^2`` of two bins 1, 2 and 3 apart for a white input (the window's bin correlations)
    sample_rate_hz : float
        the recording's sampling rate, Hz
    """

    frequency_hz: np.ndarray
    csd_hz: np.ndarray
    floor_hz: np.ndarray
    line_bins: np.ndarray  # bool (K,): bins inside a line's lobe
    lines: tuple[tuple[float, np.ndarray], ...]
    line_dof: tuple[float, ...]  # per line: 2 K_line, from the segments' own line powers (E-10)
    dof: float
    confidence: float
    auto_low: np.ndarray  # (K, 6)
    auto_high: np.ndarray
    segment: int
    overlap: int
    window: str
    bin_rho2: tuple[float, ...]  # |rho|^2 of bins 1, 2, 3 apart
    sample_rate_hz: float

    @property
    def df_hz(self) -> float:
        """The bin width, Hz (sample_rate_hz / segment)."""
        return float(self.frequency_hz[1] - self.frequency_hz[0])

    def cross_sd(self) -> tuple[np.ndarray, np.ndarray]:
        """The standard deviations of the real and imaginary parts of every CSD entry (complex Wishart, E-10).

        Returns
        -------
        tuple of ((K, 6, 6) ndarray of float, (K, 6, 6) ndarray of float)
            the standard deviations of Re S_ab and Im S_ab, per Hz: sqrt((S_aa S_bb +- Re S_ab^2) / nu)
        """
        s = self.csd_hz
        d = np.real(np.einsum("kii->ki", s))
        prod = d[:, :, None] * d[:, None, :]
        re2 = np.real(s * s)
        return np.sqrt(np.maximum(prod + re2, 0) / self.dof), np.sqrt(np.maximum(prod - re2, 0) / self.dof)

    def nodes(self, line_halfwidth_bins: float = 0.25) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The estimate as nodes of a piecewise-linear CSD: the floor on the bins and each line a triangle (E-11).

        Each line is a triangle of half-width ``line_halfwidth_bins * df_hz`` at its frequency, on
        the floor interpolated there, whose area is its band CSD; the bins inside a triangle are
        dropped.

        Parameters
        ----------
        line_halfwidth_bins : float
            a line's half-width, bins (positive; narrower than a bin by default)

        Returns
        -------
        nodes_hz : (m,) ndarray of float
            the nodes, Hz, increasing
        csd_hz : (m, 6, 6) ndarray of complex
            the CSD at each node, per Hz
        is_line : (m,) ndarray of bool
            the lines' peak nodes
        """
        f, floor = self.frequency_hz, self.floor_hz
        nodes = {float(x): floor[i] for i, x in enumerate(f)}
        is_line = {float(x): False for x in f}
        dh = line_halfwidth_bins * self.df_hz
        for f0, band in self.lines:
            for x in list(nodes):
                if abs(x - f0) <= dh * 1.001:
                    del nodes[x], is_line[x]
            for x in (f0 - dh, f0 + dh):
                nodes[x] = _interp(f, floor, x)
                is_line[x] = False
            nodes[f0] = _interp(f, floor, f0) + band / dh
            is_line[f0] = True
        xs = sorted(nodes)
        return np.array(xs), np.array([nodes[v] for v in xs]), np.array([is_line[v] for v in xs])

    def environment(self, name: str = "estimated") -> env_mod.Environment:
        """The estimate as an environment: the CSD table (m, 6, 6) per Hz on `nodes` (default line
        half-width), no lever arm. Raises EnvError where from_csd refuses it."""
        x, s, _ = self.nodes()
        return env_mod.from_csd(x, s, name=name)

    def line_parts(self) -> list[tuple[float, np.ndarray, float]]:
        """The lines as [[peak]] parts: (frequency, Hz; band CSD (6, 6), integrated, not per Hz; width, a
        quarter bin (writing.line_width_hz), Hz)."""
        return [(f0, band, env_writing.line_width_hz(f0, self.df_hz)) for f0, band in self.lines]

    def environment_with_lines(self, name: str = "estimated") -> env_mod.Environment:
        """The estimate as an environment that keeps its lines: the floor tabulated on the bins
        and each line a [[peak]] part (what `write` puts in a .toml), so sepp reads them as lines.

        Parameters
        ----------
        name : str
            the environment's name

        Returns
        -------
        tdfg.environment.Environment
            the floor (K, 6, 6) per Hz on the bins (K,), Hz, and one Peak part per line

        Raises
        ------
        EnvError
            the floor is beyond the environment's limits (from_csd validates it)
        """
        floor = env_mod.from_csd(self.frequency_hz, self.floor_hz, name=name)
        parts = tuple(
            env_mod.Part(f"line {f0:.6g} Hz", env_mod.Peak(f0, w), 0.5 * (band + np.conj(band.T)))
            for f0, band, w in self.line_parts()
        )
        return dataclasses.replace(floor, parts=parts)

    def write(self, path, name: str = "estimated", comment: str = "") -> list:
        """Write the estimate as the suffix of `path` names, checked by the environment reader first
        (nothing is written if it refuses): ``.toml``, the floor as NAME.floor.csv beside a TOML with one
        [[peak]] per line (lines kept as lines); ``.csv``, the CSD table of `nodes` (lines as narrow
        triangles, read as Gaussian). `comment` heads each file. Returns the paths written; raises
        EnvError (another suffix, a refused environment) or OutputError (tdfg.files)."""
        x, s, _ = self.nodes()
        return env_writing.write_environment_file(
            path, self.frequency_hz, self.floor_hz, self.line_parts(), name=name, comment=comment, table_csd_hz=(x, s)
        )


def _interp(f: np.ndarray, s: np.ndarray, x: float) -> np.ndarray:
    i = int(np.clip(np.searchsorted(f, x) - 1, 0, len(f) - 2))
    t = (x - f[i]) / (f[i + 1] - f[i])
    return (1 - t) * s[i] + t * s[i + 1]


def estimate(
    rec: Recording,
    *,
    segment: int = 16384,
    overlap: float = 0.5,
    window: str = "hann",
    max_frequency_hz: float | None = None,
    confidence: float = 0.95,
    line_factor: float = 30.0,
    median_bins: int = 31,
    lobe_bins: int = 3,
) -> Estimate:
    """Welch's CSD of a recording in tdfg's convention, with its degrees of freedom, confidence bounds and lines.

    S_ab = E[X_a X_b^*] = conj(scipy.signal.csd(x_a, x_b)), one-sided, per Hz (E-9); nu = 2 K_eff
    degrees of freedom for K overlapping segments (E-10); a bin far above the running median of any
    channel is a line, kept as its band CSD over the broadband floor interpolated under it (E-11).

    Parameters
    ----------
    rec : Recording
        the six channels (n, 6): rates rad/s and specific forces m/s^2, vehicle axes, uniformly
        sampled at rec.sample_rate_hz, Hz
    segment : int
        samples per Welch segment, in [16, n]; the bin width is sample_rate_hz / segment, Hz
    overlap : float
        the segments' overlap as a fraction of `segment`, in [0, 1)
    window : str
        the window, a scipy.signal.get_window name
    max_frequency_hz : float or None
        the highest frequency kept, Hz (default: every bin below Nyquist)
    confidence : float
        the two-sided confidence of the auto-spectra's bounds, in (0, 1)
    line_factor : float
        a bin is a line where an auto-spectrum exceeds this many times its running median (> 1)
    median_bins : int
        the running median's width, bins
    lobe_bins : int
        bins on either side of a line's peak merged into it (the window's lobe)

    Returns
    -------
    Estimate
        frequency_hz (K,), Hz, and csd_hz (K, 6, 6) per Hz (DC left out), the floor under the lines,
        the lines (frequency Hz, band CSD (6, 6)) with their degrees of freedom, nu and the
        auto-spectra's confidence bounds (K, 6)

    Raises
    ------
    EstimateError
        `segment` not a whole number of samples in [16, n], `overlap`, `confidence` or
        `line_factor` out of range, or an unknown window
    """
    n = len(rec.time_s)
    win = _check_options(n, segment, overlap, window, confidence, line_factor)
    nover = int(round(overlap * segment))
    if max_frequency_hz is not None and not (
        isinstance(max_frequency_hz, (int, float)) and math.isfinite(max_frequency_hz) and max_frequency_hz > 0
    ):
        raise EstimateError(f"max_frequency_hz: a positive frequency in Hz, got {max_frequency_hz!r}")
    if bins_kept(segment, rec.sample_rate_hz, max_frequency_hz) < 2:
        raise EstimateError(
            f"max_frequency_hz: {max_frequency_hz!r} Hz keeps fewer than two bins of "
            f"{rec.sample_rate_hz / segment:.6g} Hz (raise it or the segment)"
        )
    limits.check_memory(estimate_bytes(n, segment, overlap), "env estimate (the recording's length, --segment)")
    f, s = _welch(rec, win, nover, max_frequency_hz)
    hop = segment - nover
    k_seg = (n - nover) // hop
    nu = 2 * equivalent_segments(win, hop, k_seg)
    auto = np.real(np.einsum("kii->ki", s))
    a = 1 - confidence
    lo = nu * auto / stats.chi2.ppf(1 - a / 2, nu)
    hi = nu * auto / stats.chi2.ppf(a / 2, nu)
    spans = _line_spans(auto, line_factor, median_bins, lobe_bins)
    floor, lobe, lines = _lines(f, s, spans, nu / 2)
    line_dof = tuple(_line_dof(rec.channels, win, hop, k_seg, i, j, auto, nu, f, rec.sample_rate_hz) for i, j in spans)
    return Estimate(
        frequency_hz=f,
        csd_hz=s,
        floor_hz=floor,
        line_bins=lobe,
        lines=tuple(lines),
        line_dof=line_dof,
        dof=nu,
        confidence=confidence,
        auto_low=lo,
        auto_high=hi,
        segment=segment,
        overlap=nover,
        window=window,
        bin_rho2=tuple(bin_correlation(win, j) for j in (1, 2, 3)),
        sample_rate_hz=rec.sample_rate_hz,
    )


def bins_kept(segment: int, sample_rate_hz: float, max_frequency_hz: float | None = None) -> int:
    """The count of bins an estimate keeps (the floor table's rows): k fs / segment for k >= 1, below
    Nyquist, at most max_frequency_hz (None: every bin below Nyquist)."""
    top = (segment - 1) // 2  # below Nyquist (the Nyquist bin of an even segment is left out)
    if max_frequency_hz is not None:
        top = min(top, int(math.floor(max_frequency_hz * segment / sample_rate_hz * (1 + 1e-12))))
    return max(top, 0)


def estimate_bytes(n: int, segment: int, overlap: float = 0.5) -> float:
    """Bytes an estimate of `n` samples takes, an upper estimate: scipy's broadcast CSD of the 6 x 6
    channel pairs holds two complex (36, K, segment / 2 + 1) spectra and the (36, n) broadcast
    inputs, K = n / hop (hop = segment (1 - overlap))."""
    hop = max(segment - int(round(overlap * segment)), 1)
    k = max((n - segment) // hop + 1, 1)
    return 36.0 * (2 * 16 * k * (segment // 2 + 1) + 2 * 8 * n) + 56.0 * n


def _check_options(
    n: int, segment: int, overlap: float, window: str, confidence: float, line_factor: float
) -> np.ndarray:
    """Refuse an option out of range, naming it; the window's samples (segment,)."""
    if not (isinstance(segment, int) and 16 <= segment <= n):
        raise EstimateError(
            f"segment: a whole number of samples in [16, {n}] (the recording's length), got {segment!r}"
        )
    if not (0 <= overlap < 1):
        raise EstimateError(f"overlap: a fraction in [0, 1), got {overlap!r}")
    if not (0 < confidence < 1):
        raise EstimateError(f"confidence: a fraction in (0, 1), got {confidence!r}")
    if not line_factor > 1:
        raise EstimateError(f"line_factor: must exceed 1, got {line_factor!r}")
    try:
        return signal.get_window(window, segment)
    except ValueError as exc:
        raise EstimateError(f"window: {window!r}: {exc}") from None


def _welch(
    rec: Recording, win: np.ndarray, nover: int, max_frequency_hz: float | None
) -> tuple[np.ndarray, np.ndarray]:
    """(f (K,) Hz, S (K, 6, 6) per Hz, exactly Hermitian): Welch's CSD in tdfg's convention, DC,
    bins above max_frequency_hz and the Nyquist bin (not doubled) left out (E-9)."""
    x = rec.channels.T
    # scipy: Pxy = <conj(X) Y>; with x (1, 6, n) and y (6, 1, n), P[i, j] = <conj(X_j) X_i> = S_ij (E-9)
    f, p = signal.csd(
        x[None, :, :], x[:, None, :], fs=rec.sample_rate_hz, window=win, noverlap=nover, detrend="constant"
    )
    s = np.moveaxis(p, -1, 0)  # (K, 6, 6)
    keep = f > 0
    if max_frequency_hz is not None:
        keep &= f <= max_frequency_hz
    if len(win) % 2 == 0:
        keep &= f < rec.sample_rate_hz / 2  # the Nyquist bin is not doubled
    f, s = f[keep], s[keep]
    return f, 0.5 * (s + np.conj(np.swapaxes(s, 1, 2)))


def _line_spans(auto: np.ndarray, line_factor: float, median_bins: int, lobe_bins: int) -> list[tuple[int, int]]:
    """The bins (first, last) of each line: a bin far above the running median of any channel's
    auto-spectrum (K, 6); clusters of peak bins (gaps of one bin merged), each with lobe_bins on
    either side, split half-way where two lobes would meet (E-11)."""
    from scipy.ndimage import median_filter

    med = median_filter(auto, size=(median_bins, 1), mode="nearest")
    peak = np.any(auto > line_factor * np.maximum(med, 1e-300), axis=1)
    clusters: list[list[int]] = []
    for ii in np.nonzero(peak)[0].tolist():
        if clusters and ii - clusters[-1][1] <= 2:
            clusters[-1][1] = ii
        else:
            clusters.append([ii, ii])
    spans: list[tuple[int, int]] = []
    for c, (a_, b_) in enumerate(clusters):
        lo_i = max(a_ - lobe_bins, 0)
        hi_i = min(b_ + lobe_bins, len(auto) - 1)
        if c > 0:
            lo_i = max(lo_i, (clusters[c - 1][1] + a_) // 2 + 1)
        if c + 1 < len(clusters):
            hi_i = min(hi_i, (b_ + clusters[c + 1][0]) // 2)
        spans.append((lo_i, hi_i))
    return spans


def _lines(
    f: np.ndarray, s: np.ndarray, spans: list[tuple[int, int]], k_eff: float
) -> tuple[np.ndarray, np.ndarray, list[tuple[float, np.ndarray]]]:
    """(floor (K, 6, 6) PSD, lobe mask (K,), lines): under each span the floor interpolated from its
    neighbouring bins, and the excess over it kept as a line, its band CSD (PSD by projection) at
    the power-weighted frequency (E-11)."""
    lobe = np.zeros(len(f), bool)
    floor = s.copy()
    lines = []
    df = float(f[1] - f[0])
    for i, j in spans:
        lobe[i : j + 1] = True
        a_i, b_i = max(i - 1, 0), min(j + 1, len(f) - 1)
        for k in range(i, j + 1):
            t = (f[k] - f[a_i]) / (f[b_i] - f[a_i]) if b_i > a_i else 0.0
            floor[k] = (1 - t) * s[a_i] + t * s[b_i]
        excess = (s[i : j + 1] - floor[i : j + 1]) * df
        # unit-free: projected on the span's coherence-normalised band CSD (floor and line), so a
        # force channel's floor noise in (m/s^2)^2 cannot move a rate line in (rad/s)^2
        total = np.sum(excess, axis=0)
        # a channel whose excess is within the noise of its interpolated floor (3 sd, F_a / sqrt(K_eff))
        # carries none of the line: its row and column are noise, dropped (E-11)
        f_band = np.real(np.einsum("kii->i", floor[i : j + 1])) * df
        on = np.real(np.diag(total)) > 3 * f_band / math.sqrt(k_eff)
        total = total * np.outer(on, on)
        band = psd_projection(total, channel_scale(np.sum(s[i : j + 1], axis=0) * df))
        lines.append((_line_frequency(f[i : j + 1], excess, floor[i : j + 1] * df), band))
    # each bin's floor projected on its own coherence-normalised matrix (unit-free)
    return psd_projection(floor, channel_scale(floor)), lobe, lines


def _line_frequency(f: np.ndarray, excess: np.ndarray, floor: np.ndarray) -> float:
    """The line's frequency, Hz: the centroid of its excess over the bins f (k,), each channel's
    excess (k, 6) weighted by its line-to-floor power ratio over the span L_a / F_a, on the
    channel's own scale (w_k = sum_a excess_k,aa L_a / F_a^2: unit-free), so that the channels
    the line is on set it and the others' floor noise does not (E-11)."""
    ex = np.real(np.einsum("kii->ki", excess))
    big_l = np.maximum(np.sum(ex, axis=0), 0.0)
    big_f = np.maximum(np.real(np.einsum("kii->i", floor)), 1e-300)
    w = np.maximum(ex @ (big_l / big_f**2), 0.0)
    return float(np.sum(w * f) / np.sum(w)) if np.sum(w) > 0 else float(f[len(f) // 2])


def _line_dof(x, win, hop, k_seg, i, j, auto, nu, f, fs) -> float:
    """2 K_line for the line on bins i..j: a line narrower than 1 / segment stays coherent over
    several segments, so its band power has fewer independent segments than the broadband's. K_line
    = K / (1 + 2 sum rho_j) over the sample autocorrelation of the segments' line powers (summed to
    its first non-positive value), at most K_eff (E-10)."""
    seg = len(win)
    scale = 1.0 / np.maximum(np.mean(auto[i : j + 1], axis=0), 1e-300)  # weight channels equally
    p = np.empty(k_seg)
    for k in range(k_seg):
        chunk = x[k * hop : k * hop + seg]
        chunk = (chunk - chunk.mean(axis=0)) * win[:, None]
        spec = np.fft.rfft(chunk, axis=0)[i + 1 : j + 2]  # bins of f (DC dropped)
        p[k] = float(np.sum(np.abs(spec) ** 2 * scale))
    p = p - p.mean()
    if k_seg < 4 or not np.any(p):
        return float(nu)
    ac = np.correlate(p, p, "full")[k_seg - 1 :] / np.dot(p, p)
    tau = 1.0
    for r in ac[1 : k_seg // 2]:
        if r <= 0:
            break
        tau += 2 * r
    return float(min(nu, 2 * k_seg / tau))


# --------------------------------------------------------------------------- propagated uncertainty


def _herm(c: np.ndarray) -> np.ndarray:
    """H with tr(H S) = Re sum C_ab S_ab for Hermitian S."""
    return 0.5 * (np.swapaxes(c, -1, -2) + np.conj(c))


def functional_sd(est: Estimate, coef: np.ndarray, line_halfwidth_bins: float = 0.25) -> float:
    """The standard deviation of a linear functional of the estimated CSD, such as a SEPP row (E-12).

    L = Re sum_n sum_ab C_n,ab X_n,ab over the node CSDs X_n of ``est.nodes(line_halfwidth_bins)``:
    var L = sum tr(H S H S) / K_eff over the floor's bins, with the window's bin correlations to
    three bins apart, plus each line's band CSD as one Wishart of its own degrees of freedom.

    Parameters
    ----------
    est : Estimate
        the estimate, with its degrees of freedom and lines
    coef : (m, 6, 6) ndarray of complex
        C, the functional's coefficients on the m nodes of ``est.nodes(line_halfwidth_bins)``, in
        L's unit per unit of the CSD (per Hz), as tdfg.calibrate.node_map gives for a support on
        those nodes
    line_halfwidth_bins : float
        the lines' half-width, bins, as given to Estimate.nodes

    Returns
    -------
    float
        the standard deviation of L, in L's unit

    Raises
    ------
    ValueError or IndexError
        `coef` does not have the shape (m, 6, 6) of the nodes (numpy)
    """
    x, s, is_line = est.nodes(line_halfwidth_bins)
    k_eff = est.dof / 2
    h = _herm(coef)
    dh = line_halfwidth_bins * est.df_hz
    var = 0.0
    floor_idx = np.nonzero(~is_line)[0]
    hs = np.einsum("nab,nbc->nac", h[floor_idx], s[floor_idx])  # H_n S_n
    var += float(np.real(np.einsum("nab,nba->", hs, hs)))
    for lag, r2 in enumerate(est.bin_rho2, start=1):
        if len(hs) > lag:
            var += 2 * r2 * float(np.real(np.einsum("nab,nba->", hs[:-lag], hs[lag:])))
    var /= k_eff
    for q, n in enumerate(np.nonzero(is_line)[0]):
        band = (s[n] - 0.5 * (s[n - 1] + s[n + 1])) * dh if 0 < n < len(s) - 1 else s[n] * dh
        hl = h[n] / dh @ band
        var += float(np.real(np.trace(hl @ hl))) / (est.line_dof[q] / 2)
    return math.sqrt(max(var, 0.0))

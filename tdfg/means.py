"""Means of signals linear in the motion: mean products <a b> and mean absolute values <|x|>.

A signal is a transfer row h(w) (6,) from the motion's channels (tdfg.environment.CHANNELS); the
motion is deterministic components Re(U_k exp(i w_k t)) (tdfg.motion.Component) and a stationary
random part, a tdfg.environment.Spectrum. <a b> = sum_k c_k Re(a_k conj(b_k)) (c = 1 at w = 0, 1/2
otherwise) plus the integral of Re(h_a S h_b^H) by the spectrum's rule. <|x|> (the torquer
asymmetry's (a/2) <|M|>, tdfg.errormodel.torquer_asymmetry) tells a Gaussian from lines of the
same variance (docs/error_model.md, "Lines and a Gaussian part").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from tdfg import motion as mo
from tdfg.environment.spectrum import Spectrum

Row = Callable[[Any], np.ndarray]  # w: a frequency (rad/s) or an array of them


def mean_product(a: Row, b: Row, comps: list[mo.Component]) -> float:
    """<a b> for deterministic components: the 0 Hz ones one by one, the lines on one array of
    their frequencies (rows take arrays, as on a spectral grid)."""
    total = 0.0
    for c in comps:
        if c.frequency_rad_s == 0:
            total += float(np.real((a(0.0) @ c.phasor) * np.conj(b(0.0) @ c.phasor)))
    osc = [c for c in comps if c.frequency_rad_s != 0]
    if len(osc) == 1:
        c = osc[0]
        pa, pb = a(c.frequency_rad_s) @ c.phasor, b(c.frequency_rad_s) @ c.phasor
        total += 0.5 * float(np.real(pa * np.conj(pb)))
    elif osc:
        w = np.array([c.frequency_rad_s for c in osc])
        u = np.array([c.phasor for c in osc])
        pa = np.sum(np.broadcast_to(a(w), u.shape) * u, axis=-1)
        pb = np.sum(np.broadcast_to(b(w), u.shape) * u, axis=-1)
        total += 0.5 * float(np.sum(np.real(pa * np.conj(pb))))
    return total


def mean_product_spectral(a: Row, b: Row, spectrum: Spectrum, values: np.ndarray | None = None) -> float:
    """<a b> = integral Re(h_a S h_b^H) dw over a one-sided cross-spectral density, by the
    spectrum's rule; `values` (k, 6, 6), where given, replace spectrum.values (a line part)."""
    grid = spectrum.grid_rad_s
    ha = np.broadcast_to(a(grid), (len(grid), 6))  # rows take the whole grid at once (Signals)
    hb = np.broadcast_to(b(grid), (len(grid), 6))
    s = spectrum.values if values is None else values
    vals = np.real(np.einsum("ni,nij,nj->n", ha, s, np.conj(hb)))
    return float(spectrum.integrate(vals))


def folded_gaussian(dc: float, variance: float) -> float:
    """E|x| of a Gaussian x of mean dc and the given variance (the folded normal):
    sigma sqrt(2/pi) exp(-dc^2 / 2 sigma^2) + dc erf(dc / sigma sqrt 2); |dc| for no variance."""
    sd = math.sqrt(variance)
    if sd == 0:
        return abs(dc)
    return sd * math.sqrt(2 / math.pi) * math.exp(-dc * dc / (2 * variance)) + dc * math.erf(dc / (sd * math.sqrt(2)))


def mean_abs_mixture(dc: float, amplitudes: list[float], sigma: float, points: int = 8001) -> float:
    """E|x| of x = dc + sum_i A_i cos(phi_i) + g: sinusoids of amplitudes A_i with independent
    uniform phases and a Gaussian g of standard deviation sigma, from the characteristic function
    phi(u) = e^{i u dc} e^{-sigma^2 u^2 / 2} prod J0(A_i u) (docs/error_model.md, "Lines and a
    Gaussian part"):  E|x| = (2/pi) integral_0^inf (1 - Re phi(u)) / u^2 du.
    One line alone gives (2/pi) A, no line sqrt(2/pi) sigma (with the dc: the folded Gaussian)."""
    from scipy.integrate import simpson
    from scipy.special import j0

    amps = [a for a in amplitudes if a > 0]
    if not amps:
        return folded_gaussian(dc, sigma * sigma)
    if len(amps) == 1 and sigma == 0 and dc == 0:
        return 2 / math.pi * amps[0]
    scale = math.sqrt(sigma * sigma + sum(a * a for a in amps) / 2 + dc * dc)
    # u in units of 1/scale: the integrand tends to var / 2 at 0 (its value there) and falls as
    # 1/u^2; beyond u_max the oscillating part is bounded by |phi| / u^2 and dropped, the 1/u^2
    # part exact. Simpson's rule on 8001 points: the integrand is smooth (J0 and the Gaussian), and
    # 4001 points already agree with a 2e6-point trapezoid rule to 3e-12 (its own error).
    u_max = 400.0 / scale
    u = np.linspace(0.0, u_max, points)
    phi = np.cos(u * dc) * np.exp(-0.5 * (sigma * u) ** 2)
    for a in amps:
        phi = phi * j0(a * u)
    var = sigma * sigma + sum(a * a for a in amps) / 2 + dc * dc
    f = np.empty_like(u)
    f[0] = var / 2
    f[1:] = (1 - phi[1:]) / (u[1:] * u[1:])
    return 2 / math.pi * (float(simpson(f, x=u)) + 1 / u_max)


def _fundamental(w: np.ndarray) -> float | None:
    """A common fundamental w0 of the frequencies w (every w a whole multiple of w0 to 1e-9), tried
    as the smallest frequency or spacing divided by 1 to 16; None if none is found below 2^18 w0."""
    u = np.unique(w)
    base = float(np.min(np.concatenate([u, np.diff(u)])))
    for j in range(1, 17):
        w0 = base / j
        k = u / w0
        if k.max() < 2**18 and np.all(np.abs(k - np.rint(k)) < 1e-9 * np.maximum(k, 1.0)):
            return w0
    return None


def mean_abs_lines(dc: float, lines: list[tuple[float, complex]]) -> float:
    """<|x|> of x(t) = dc + sum Re(p e^{i w t}) over lines (w > 0, p), rad/s and the signal's unit.

    Lines on a common fundamental w0 (a realisation's bins): x is periodic in 2 pi / w0 and its mean
    |x| is taken over one period on at least 32 samples per period of the highest line and 2^16 in
    all (the mean of samples of a periodic function with kinks at its zero crossings: 1.3e-9
    relative for 200 lines against 2^22 samples, where the former 400001 samples over 200 periods
    of the lowest line gave 1.4e-4), from one inverse real FFT. Otherwise over 200 periods of the
    lowest line on 400001 samples. Lines with p = 0 are left out."""
    osc = [(w, p) for w, p in lines if p != 0]
    if not osc:
        return abs(dc)
    if len(osc) == 1 and abs(dc) <= 1e-12 * abs(osc[0][1]):
        return 2 / math.pi * abs(osc[0][1])
    w = np.array([w for w, _ in osc])
    p = np.array([p for _, p in osc], complex)
    w0 = _fundamental(w)
    if w0 is not None:
        k = np.rint(w / w0).astype(int)
        n = max(2**16, 1 << int(math.ceil(math.log2(32 * int(k.max()) + 2))))
        spec = np.zeros(n // 2 + 1, complex)
        np.add.at(spec, k, p * (n / 2))  # irfft: x_m = (2/n) Re(X_k e^{2 pi i k m / n})
        sig = dc + np.fft.irfft(spec, n)
        return float(np.mean(np.abs(sig)))
    t = np.linspace(0.0, 400 * math.pi / float(w.min()), 400001)
    sig = dc + sum(np.real(pk * np.exp(1j * wk * t)) for wk, pk in zip(w, p))
    return float(np.mean(np.abs(sig)))


def mean_abs(row: Row, comps: list[mo.Component], spectrum: Spectrum | None, offset: float = 0.0) -> float:
    """<|x|> of a signal x = offset + the row's response to the motion: exact over a long window
    for deterministic components (mean_abs_lines); with a random part, that of a Gaussian with the
    deterministic mean, the spectrum's line parts as lines (mean_abs_mixture). `offset` is a
    constant the signal carries beside the motion (a held torque)."""
    dc = offset + float(sum(np.real(row(0.0) @ c.phasor) for c in comps if c.frequency_rad_s == 0))
    lines = [c for c in comps if c.frequency_rad_s != 0]
    osc: list[tuple[float, complex]] = []
    if lines:  # the rows take an array of frequencies (as on a spectral grid)
        w = np.array([c.frequency_rad_s for c in lines])
        u = np.array([c.phasor for c in lines])
        p = np.sum(np.broadcast_to(row(w), u.shape) * u, axis=-1)
        osc = [(float(wk), complex(pk)) for wk, pk in zip(w, p)]
    if spectrum is None:
        return mean_abs_lines(dc, osc)
    spectral = mean_product_spectral(row, row, spectrum)
    if spectrum.lines:
        var_lines = [mean_product_spectral(row, row, spectrum, s) for s in spectrum.lines]
        gauss_var = max(spectral - sum(var_lines), 0.0)
        amps = [math.sqrt(2 * v) for v in var_lines] + [abs(p) for _, p in osc]
        return mean_abs_mixture(dc, amps, math.sqrt(gauss_var))
    return folded_gaussian(dc, spectral + sum(0.5 * abs(p) ** 2 for _, p in osc))

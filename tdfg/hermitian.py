"""Hermitian matrices: the positive semidefinite part of a matrix that should be a covariance or a CSD.

A cross-spectral density or covariance estimated, fitted or differenced in floating point is
Hermitian positive semidefinite only to round-off. `psd_projection` takes its Hermitian part and
sets the eigenvalues below zero to zero: the nearest positive semidefinite matrix in the Frobenius
norm (Higham 1988), used by tdfg.calibrate (a solver's node CSDs) and tdfg.estimate (a line's
band CSD, the broadband floor).

The Frobenius norm adds entries of different units when the channels mix units (rates in
(rad/s)^2, specific forces in (m/s^2)^2): the nearest matrix in those units moves the small-unit
channels to fix the large-unit ones. With ``scale`` the projection is made unit-free, on
D^-1 X D^-1 with D = diag(scale) (the coherence-normalised matrix when scale is the square root of
the auto-spectra), and scaled back: D P(D^-1 X D^-1) D is positive semidefinite as P is.
"""

from __future__ import annotations

import numpy as np


def channel_scale(x: np.ndarray, floor: float = 1e-300) -> np.ndarray:
    """Each channel's scale (..., n), sqrt(|Re x_aa|) of the stack of square matrices x (..., n, n),
    at least `floor`, in the channels' units."""
    d = np.abs(np.real(np.einsum("...ii->...i", x)))
    return np.maximum(np.sqrt(d), floor)


def psd_projection(x: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """The Hermitian part of `x` with its eigenvalues below zero set to zero, exactly Hermitian.

    Parameters
    ----------
    x : (..., n, n) ndarray of complex
        square matrices (a stack of them along the leading axes)
    scale : (..., n) ndarray of float or None
        each channel's scale, positive, in the channels' units: the projection is made on
        D^-1 x D^-1, D = diag(scale), and scaled back (unit-free where the channels mix units;
        `channel_scale` gives the coherence normalisation). None: on `x` itself

    Returns
    -------
    (..., n, n) ndarray of complex
        V max(L, 0) V^H of each Hermitian part (x + x^H) / 2 = V L V^H (of the scaled matrix,
        scaled back), symmetrised again so that it is Hermitian to the last bit
    """
    h = 0.5 * (x + np.conj(np.swapaxes(x, -1, -2)))
    if scale is not None:
        d = np.asarray(scale, float)
        h = h / (d[..., :, None] * d[..., None, :])
    lam, v = np.linalg.eigh(h)
    lam = np.maximum(lam, 0.0)
    out = np.einsum("...ij,...j,...kj->...ik", v, lam, np.conj(v))
    if scale is not None:
        out = out * (d[..., :, None] * d[..., None, :])
    return 0.5 * (out + np.conj(np.swapaxes(out, -1, -2)))  # exactly Hermitian

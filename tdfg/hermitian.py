"""Hermitian matrices: the positive semidefinite part of a matrix that should be a covariance or a CSD.

A cross-spectral density or covariance estimated, fitted or differenced in floating point is
Hermitian positive semidefinite only to round-off. `psd_projection` takes its Hermitian part and
sets the eigenvalues below zero to zero: the nearest positive semidefinite matrix in the Frobenius
norm (Higham 1988), used by tdfg.calibrate (a solver's node CSDs) and tdfg.estimate (a line's
band CSD, the broadband floor).
"""

from __future__ import annotations

import numpy as np


def psd_projection(x: np.ndarray) -> np.ndarray:
    """The Hermitian part of `x` with its eigenvalues below zero set to zero, exactly Hermitian.

    Parameters
    ----------
    x : (..., n, n) ndarray of complex
        square matrices (a stack of them along the leading axes)

    Returns
    -------
    (..., n, n) ndarray of complex
        V max(L, 0) V^H of each Hermitian part (x + x^H) / 2 = V L V^H, symmetrised again so that
        it is Hermitian to the last bit
    """
    h = 0.5 * (x + np.conj(np.swapaxes(x, -1, -2)))
    lam, v = np.linalg.eigh(h)
    lam = np.maximum(lam, 0.0)
    out = np.einsum("...ij,...j,...kj->...ik", v, lam, np.conj(v))
    return 0.5 * (out + np.conj(np.swapaxes(out, -1, -2)))  # exactly Hermitian

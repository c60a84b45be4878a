"""tdfg.hermitian.psd_projection: the nearest positive semidefinite matrix to a Hermitian part."""

from __future__ import annotations

import numpy as np

from tdfg.hermitian import psd_projection


def _hermitian_with(eigenvalues: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    q, _ = np.linalg.qr(rng.standard_normal((6, 6)) + 1j * rng.standard_normal((6, 6)))
    return (q * eigenvalues) @ np.conj(q.T)


def test_negative_eigenvalues_are_set_to_zero_and_the_rest_kept():
    rng = np.random.default_rng(0)
    lam = np.array([-2.0, -0.5, 0.0, 0.3, 1.0, 4.0])
    m = _hermitian_with(lam, rng)
    p = psd_projection(m)
    assert np.array_equal(p, np.conj(p.T))  # Hermitian to the last bit
    assert np.allclose(np.linalg.eigvalsh(p), np.maximum(lam, 0.0), atol=1e-13)
    # the Frobenius distance is that of the negative eigenvalues, and no PSD matrix nearby is closer
    d = np.linalg.norm(m - p)
    assert abs(d - np.sqrt(4.0 + 0.25)) < 1e-13
    for _ in range(200):
        a = rng.standard_normal((6, 2)) + 1j * rng.standard_normal((6, 2))
        other = p + 0.01 * a @ np.conj(a.T)
        assert np.linalg.norm(m - other) >= d - 1e-13


def test_a_stack_is_projected_matrix_by_matrix_and_a_psd_matrix_is_kept():
    rng = np.random.default_rng(1)
    stack = np.array([_hermitian_with(rng.standard_normal(6), rng) for _ in range(5)])
    out = psd_projection(stack)
    for k in range(5):
        assert np.allclose(out[k], psd_projection(stack[k]), rtol=0, atol=1e-14)
    psd = _hermitian_with(np.abs(rng.standard_normal(6)), rng)
    assert np.allclose(psd_projection(psd), psd, rtol=0, atol=1e-13)
    # only the Hermitian part counts: an anti-Hermitian addition is dropped
    skew = 1j * (psd + psd.T)
    skew = 0.5 * (skew - np.conj(skew.T))
    assert np.allclose(psd_projection(psd + skew), psd, rtol=0, atol=1e-13)

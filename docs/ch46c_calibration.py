"""Calibrate the angular levels of tdfg/presets/env_ch46c.toml against the report's Table 5.2-2.

The preset fixes the shape of the environment (rotor harmonics, relative levels, coherences,
lever arm); this script finds the one overall angular-rate scale per vehicle axis that makes the
closed-form torquer-asymmetry drift (tdfg.errormodel, SDG-1 preset, 25 Hz loop, scale-factor
asymmetry 50e-6; the peaks as lines of constant amplitude, the floor Gaussian, as tdfg sepp reads
them) equal Table 5.2-2's 0.065 / 0.061 / 0.035 deg/hr on x / y / z (docs/environment.md, E-8).
The preset was made by: the scales, then the rate-rate coherences on the scaled preset, then the
scales again. Gyro 1 has case axes = vehicle axes (it instruments x and y);
gyro 2 instruments z with case (x, y, z) = vehicle (z, x, y).

Run: PYTHONPATH=. python docs/ch46c_calibration.py  (prints the scales and the drifts)
"""

from __future__ import annotations

import math

import numpy as np

from tdfg import environment as envmod
from tdfg import errormodel
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod

DEG_HR = 180 / math.pi * 3600
TARGET_DEG_HR = np.array([0.065, 0.061, 0.035])  # Table 5.2-2, rebalance loop asymmetry, x y z
GYRO2 = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])  # case = GYRO2 @ vehicle


def in_case_axes(env: envmod.Environment, p: np.ndarray):
    """The density callable of env seen in case axes c = p v (both blocks)."""
    b = np.zeros((6, 6))
    b[:3, :3] = b[3:, 3:] = p
    return lambda w: b @ env.density_rad_s(w) @ b.T


def drifts_deg_hr(env: envmod.Environment, mechanism: str = "torquer_asymmetry", lines: bool = True) -> np.ndarray:
    """The mechanism's drift on vehicle x, y (gyro 1) and z (gyro 2, its case x); lines=True takes
    the peaks as lines of constant amplitude (docs/error_model.md, "Lines and a Gaussian part"),
    the form the preset is calibrated in; lines=False reads the whole spectrum as Gaussian."""
    g = gyro_mod.load_gyro("sdg1")
    lp = loop_mod.loop_preset("25hz", g, scale_factor_asymmetry=50e-6)
    spectrum = env.spectrum() if lines else env.spectrum().without_lines()
    b = np.zeros((6, 6))
    b[:3, :3] = b[3:, 3:] = GYRO2
    out = []
    for t6 in (np.eye(6), b):
        res = errormodel.error_terms(g, lp, spectrum=spectrum.transformed(t6))
        out.append(res[mechanism].drift_rad_s)
    return np.array([out[0][0], out[0][1], out[1][0]]) * DEG_HR


def scaled(env: envmod.Environment, scale: np.ndarray) -> envmod.Environment:
    """Every part's angular-rate rows and columns multiplied by scale (x, y, z)."""
    d = np.concatenate([scale, np.ones(3)])
    parts = tuple(envmod.Part(p.label, p.shape, d[:, None] * p.matrix * d[None, :]) for p in env.parts)
    return envmod.Environment(
        env.name, parts, env.table, env.lever_arm_m, env.rotor_frequency_hz, env.description, env.source
    )


def calibrate(env: envmod.Environment, rounds: int = 4, lines: bool = True) -> np.ndarray:
    """Scale per axis: the drift goes as the rms of the passed rate, so each round multiplies by
    target / drift; the cross-axis terms make a few rounds necessary."""
    scale = np.ones(3)
    for _ in range(rounds):
        scale = scale * TARGET_DEG_HR / np.abs(drifts_deg_hr(scaled(env, scale), lines=lines))
    return scale


def main_scales() -> None:
    env = envmod.load_environment("ch46c")
    for lines in (True, False):
        label = "peaks as lines (the preset's form)" if lines else "all Gaussian"
        print(f"{label}: drift now (deg/hr):", drifts_deg_hr(env, lines=lines))
        s = calibrate(env, lines=lines)
        print(f"{label}: scale per axis:", s)
        print(f"{label}: calibrated drift (deg/hr):", drifts_deg_hr(scaled(env, s), lines=lines))


# --------------------------------------------------------------------------- rate-rate coherences
#
# The second inference (docs/environment.md, E-8): the rate-rate coherences at the rotor harmonics.
# Anisoinertia and cross coupling are linear in the cross-spectra of the angular rates (in-phase
# and quadrature parts), so Table 5.2-2's two rows (25 Hz loop only) fix one complex coherence per
# pair, the same at every harmonic peak (not the broadband floor): gyro 1 x, y and gyro 2 (its
# input axis on vehicle z, its spin on vehicle y) give six entries for three complex unknowns.

RATE_PAIRS = (("W_x", "W_z"), ("W_y", "W_z"), ("W_x", "W_y"))
TARGET_ANISOINERTIA = np.array([-0.001, 0.009, -0.003])  # Table 5.2-2, deg/hr, x y z
TARGET_CROSS_COUPLING = np.array([-0.011, 0.091, 0.081])
MAX_COHERENCE = 0.9
MIN_EIGENVALUE = 0.02


def with_rate_coherences(env: envmod.Environment, gamma: dict[tuple[str, str], complex]) -> envmod.Environment:
    """env with the rate-rate coherences gamma (pair -> complex) added at every harmonic peak."""
    parts = []
    for p in env.parts:
        m = np.array(p.matrix, complex)
        if isinstance(p.shape, envmod.Peak):
            for (a, b), c in gamma.items():
                i, j = envmod.CHANNELS.index(a), envmod.CHANNELS.index(b)
                rms_i, rms_j = np.sqrt(m[i, i].real), np.sqrt(m[j, j].real)
                m[i, j] = c * rms_i * rms_j
                m[j, i] = np.conj(m[i, j])
        parts.append(envmod.Part(p.label, p.shape, m))
    return envmod.Environment(
        env.name, tuple(parts), env.table, env.lever_arm_m, env.rotor_frequency_hz, env.description, env.source
    )


def rate_rows_deg_hr(env: envmod.Environment) -> np.ndarray:
    """[anisoinertia x y z, cross coupling x y z] of the report's system, 25 Hz loop."""
    from tdfg import sepp

    g = gyro_mod.load_gyro("sdg1")
    system = sepp.default_system(g, loop_mod.loop_preset("25hz", g))
    rows = sepp.sensor_level(system, env.spectrum().without_lines())
    return np.concatenate([rows["anisoinertia"], rows["cross_coupling"]]) * DEG_HR


def infer_rate_coherences(env: envmod.Environment) -> dict[tuple[str, str], complex]:
    """The least-squares (minimum-norm) solution of the six linear equations in the real and
    quadrature parts of the three pair coherences: a part no row depends on stays zero."""
    base = rate_rows_deg_hr(env)
    probe = 0.1
    cols = []
    for pair in RATE_PAIRS:
        for unit in (1.0, 1.0j):
            cols.append((rate_rows_deg_hr(with_rate_coherences(env, {pair: probe * unit})) - base) / probe)
    jac = np.array(cols).T
    print("d(rows)/d(Re, Im of each pair's coherence), deg/hr per unit:")
    print(np.round(jac, 4))
    target = np.concatenate([TARGET_ANISOINERTIA, TARGET_CROSS_COUPLING]) - base
    x = np.linalg.lstsq(jac, target, rcond=1e-6)[0]
    # the exact solution needs a coherence above 1 (W_x-W_z): fit instead within |gamma| <= 0.9 and
    # a coherence matrix (with the preset's rate-force coherences) that stays positive definite,
    # residuals weighted by the report's printing (+-0.0005 deg/hr) plus 5 % of the entry
    from scipy.optimize import minimize

    peak = next(p for p in env.parts if isinstance(p.shape, envmod.Peak))
    d = np.sqrt(np.real(np.diag(peak.matrix)))
    fixed = np.array(peak.matrix, complex) / np.outer(d, d)
    idx = [(envmod.CHANNELS.index(a), envmod.CHANNELS.index(b)) for a, b in RATE_PAIRS]

    def gamma_of(v):
        g = fixed.copy()
        for k, (i, j) in enumerate(idx):
            g[i, j] = complex(v[2 * k], v[2 * k + 1])
            g[j, i] = np.conj(g[i, j])
        return g

    sigma = 0.0005 + 0.05 * np.abs(np.concatenate([TARGET_ANISOINERTIA, TARGET_CROSS_COUPLING]))
    cons = [
        {"type": "ineq", "fun": lambda v, k=k: MAX_COHERENCE**2 - v[2 * k] ** 2 - v[2 * k + 1] ** 2} for k in range(3)
    ]
    cons.append({"type": "ineq", "fun": lambda v: float(np.linalg.eigvalsh(gamma_of(v))[0]) - MIN_EIGENVALUE})
    x = minimize(lambda v: float(np.sum(((jac @ v - target) / sigma) ** 2)), 0.1 * x, constraints=cons).x
    return {pair: complex(x[2 * k], x[2 * k + 1]) for k, pair in enumerate(RATE_PAIRS)}


def main_rate_coherences() -> None:
    env = envmod.load_environment("ch46c")
    print("anisoinertia, cross coupling now (deg/hr):", np.round(rate_rows_deg_hr(env), 4))
    zero = with_rate_coherences(env, dict.fromkeys(RATE_PAIRS, 0j))
    gamma = infer_rate_coherences(zero)
    for pair, c in gamma.items():
        print(f"{pair[0]}-{pair[1]}: magnitude {abs(c):.4f}, phase {np.angle(c):+.4f} rad")
    print("with them (deg/hr):", np.round(rate_rows_deg_hr(with_rate_coherences(zero, gamma)), 4))


if __name__ == "__main__":
    main_scales()
    main_rate_coherences()

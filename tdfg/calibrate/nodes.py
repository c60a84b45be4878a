"""The frequency support of a calibrated environment and the SEPP rows as functionals of its nodes.

The support is a set of frequency nodes of a piecewise-linear CSD (the project's CSV table,
tdfg.environment.read_csd_csv): the prediction from a table is the trapezoid rule on the table's
rows with each segment subdivided (Environment.grid_hz), so the map onto the nodes, the grid map
(tdfg.calibrate.functionals) projected onto the nodes' hat functions, is exact for the environment
file written (docs/system.md, C-3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tdfg import environment as env_mod
from tdfg import sepp
from tdfg.calibrate.functionals import grid_map, row_values
from tdfg.calibrate.table import CalibrateError
from tdfg.units import STANDARD_GRAVITY_M_S2


@dataclass(frozen=True)
class Support:
    """Nodes (Hz, increasing, positive) of the piecewise-linear CSD; `free` marks the nodes whose
    6 x 6 matrix is a variable (the others are zero: the feet of a line); `harmonic` the line nodes."""

    nodes_hz: np.ndarray
    free: np.ndarray
    harmonic: np.ndarray

    def widths_hz(self) -> np.ndarray:
        """integral of each node's hat function (Hz): the trapezoid rule's weights."""
        return env_mod.trapezoid_weights(self.nodes_hz)

    def describe(self) -> str:
        h = self.nodes_hz[self.harmonic]
        nb = int(np.sum(self.free & ~self.harmonic))
        lines = f"{len(h)} lines at {', '.join(f'{f:g}' for f in h)} Hz" if len(h) else "no lines"
        span = f"{self.nodes_hz[0]:g}-{self.nodes_hz[-1]:g} Hz"
        return f"{lines}; {nb} broadband nodes; {span}"


def support(
    harmonics_hz: tuple[float, ...] = (),
    broadband_hz: tuple[float, float, int] | None = None,
    line_width: float = 0.005,
) -> Support:
    """Lines at harmonics_hz (triangles of half-width line_width x f, zero at their feet) and
    broadband nodes geomspace(lo, hi, n) (a broadband node inside a line's triangle is dropped)."""
    if not (0 < line_width < 0.2):
        raise CalibrateError(f"line_width: a fraction in (0, 0.2), got {line_width!r}")
    h = sorted(float(f) for f in harmonics_hz)
    if any(not (math.isfinite(f) and f > 0) for f in h) or len(set(h)) != len(h):
        raise CalibrateError(f"harmonics_hz: positive, distinct frequencies, got {harmonics_hz!r}")
    nodes: dict[float, tuple[bool, bool]] = {}
    for f in h:
        nodes[f * (1 - line_width)] = (False, False)
        nodes[f] = (True, True)
        nodes[f * (1 + line_width)] = (False, False)
    if broadband_hz is not None:
        lo, hi, n = broadband_hz
        if not (0 < lo < hi and math.isfinite(hi)) or isinstance(n, bool) or not isinstance(n, int) or n < 2:
            raise CalibrateError(f"broadband_hz: (lo, hi, n) with 0 < lo < hi and n >= 2, got {broadband_hz!r}")
        for f in np.geomspace(lo, hi, n):
            if not any(abs(f - g) <= line_width * g * 1.0001 for g in h):
                nodes[float(f)] = (True, False)
        # with broadband nodes the feet of the lines are free too: the broadband passes under the line
        for f, (_, hm) in list(nodes.items()):
            if lo <= f <= hi:
                nodes[f] = (True, hm)
    if not nodes:
        raise CalibrateError("support: give harmonics_hz or broadband_hz")
    x = np.array(sorted(nodes))
    for a, b in zip(x[:-1], x[1:]):
        if b - a <= 1e-9 * b:
            raise CalibrateError(f"support: nodes {a:g} and {b:g} Hz coincide; lines overlap (reduce line_width)")
    return Support(x, np.array([nodes[f][0] for f in x]), np.array([nodes[f][1] for f in x]))


def environment_grid_hz(nodes_hz: np.ndarray) -> np.ndarray:
    """The grid an environment tabulated on these nodes is predicted on (Environment.grid_hz: the
    rows and each segment subdivided, environment.table_grid_hz), so that the map is exact for it."""
    return env_mod.table_grid_hz(np.asarray(nodes_hz, float))


@dataclass(frozen=True)
class NodeMap:
    """The rows as affine functionals of the node CSDs X_n (per Hz): value = const + sum_n Re
    sum_ab C[n, a, b] X_n,ab (C-3)."""

    support: Support
    const: dict[tuple[str, str, int], float]
    coef: dict[tuple[str, str, int], np.ndarray]
    variance: dict[int, np.ndarray]
    asymmetry_gain: dict[int, float]


def node_map(system: sepp.System, sup: Support) -> NodeMap:
    """grid_map on the environment grid of the nodes, projected onto the nodes' hat functions."""
    g_hz = environment_grid_hz(sup.nodes_hz)
    gm = grid_map(system, 2 * math.pi * g_hz)
    # interpolation P (grid x nodes): S_hz(g) = sum_n P[g, n] X_n; S_rad = S_hz / 2 pi
    p = np.zeros((len(g_hz), len(sup.nodes_hz)))
    x = sup.nodes_hz
    i = np.clip(np.searchsorted(x, g_hz, side="right") - 1, 0, len(x) - 2)
    t = (g_hz - x[i]) / (x[i + 1] - x[i])
    p[np.arange(len(g_hz)), i] = 1 - t
    p[np.arange(len(g_hz)), i + 1] += t

    def project(m: np.ndarray) -> np.ndarray:
        return np.einsum("gn,gab->nab", p, m) / (2 * math.pi)

    coef = {k: project(lin.m) for k, lin in gm.rows.items()}
    const = {k: lin.const for k, lin in gm.rows.items()}
    var = {ax: project(lin.m) for ax, lin in gm.variance.items()}
    return NodeMap(sup, const, coef, var, gm.asymmetry_gain)


def evaluate(nm: NodeMap, x_nodes: np.ndarray) -> dict[tuple[str, str, int], float]:
    """Every row (SI) for node CSDs x_nodes (n, 6, 6) per Hz; asymmetry as magnitudes."""
    return row_values(nm.const, nm.coef, nm.variance, nm.asymmetry_gain, x_nodes)


def levels(nodes_hz: np.ndarray, x: np.ndarray, harmonic: np.ndarray | None = None) -> dict:
    """rms per channel (rate rad/s and deg/s, angular acceleration rad/s^2, specific force g) of
    node CSDs with hat widths, and the share of the rate variance on the line nodes."""
    env = env_mod.from_csd(nodes_hz, x)
    cov = env.covariance()
    acc = env.angular_accel_covariance()
    rate = np.sqrt(np.maximum(np.diag(cov)[:3], 0))
    out = {
        "rate_rms_rad_s": rate.tolist(),
        "rate_rms_deg_s": np.degrees(rate).tolist(),
        "angular_accel_rms_rad_s2": np.sqrt(np.maximum(np.diag(acc), 0)).tolist(),
        "force_rms_g": (np.sqrt(np.maximum(np.diag(cov)[3:], 0)) / STANDARD_GRAVITY_M_S2).tolist(),
    }
    if harmonic is not None and np.any(harmonic):
        w = Support(np.asarray(nodes_hz), np.ones(len(nodes_hz), bool), harmonic).widths_hz()
        tr = np.real(np.einsum("nii->n", x[:, :3, :3])) * w
        out["rate_variance_share_on_lines"] = float(np.sum(tr[harmonic]) / max(np.sum(tr), 1e-300))
    return out

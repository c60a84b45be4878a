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

#: the most nodes a support may have: the program holds a 12 x 12 semidefinite variable per node and
#: the rows' map (about 60 rows x the environment grid's (m, 6, 6) coefficients) in memory
MAX_NODES = 2000


@dataclass(frozen=True)
class Support:
    """The frequency nodes of a piecewise-linear CSD that calibrate fits (make one with `support`).

    Parameters
    ----------
    nodes_hz : (n,) ndarray of float
        the nodes, Hz, positive and increasing
    free : (n,) ndarray of bool
        the nodes whose 6 x 6 CSD is a variable of the program; the others are zero (the feet of
        a line)
    harmonic : (n,) ndarray of bool
        the nodes at the centre of a line (a harmonic)
    """

    nodes_hz: np.ndarray
    free: np.ndarray
    harmonic: np.ndarray

    def widths_hz(self) -> np.ndarray:
        """The integral of each node's hat function (n,), Hz: the trapezoid rule's weights."""
        return env_mod.trapezoid_weights(self.nodes_hz)

    def describe(self) -> str:
        """A one-line description: the lines' frequencies, the broadband node count and the span.

        Returns
        -------
        str
            such as ``2 lines at 20, 40 Hz; 30 broadband nodes; 1-200 Hz`` (Result.support)
        """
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
    """The frequency support of a calibrated environment: lines at harmonics and broadband nodes.

    Each line is a triangle of half-width ``line_width * f`` at its harmonic f, zero at its feet;
    the broadband nodes are ``geomspace(lo, hi, n)``, less those inside a line's triangle, and
    with them the feet of the lines inside [lo, hi] are free too (docs/system.md, C-3).

    Parameters
    ----------
    harmonics_hz : tuple of float
        the lines' frequencies, Hz, positive and distinct
    broadband_hz : tuple of (float, float, int) or None
        (lo, hi, n): n >= 2 geometrically spaced broadband nodes from lo to hi, Hz, 0 < lo < hi;
        None for lines only
    line_width : float
        a line's half-width as a fraction of its frequency, in (0, 0.2)

    Returns
    -------
    Support
        the nodes (n,), Hz, increasing, with their free and harmonic masks (n,)

    Raises
    ------
    CalibrateError
        `line_width` out of (0, 0.2), harmonics that are not positive and distinct, a broadband
        range that is not (lo, hi, n) with 0 < lo < hi and n >= 2, more than MAX_NODES nodes,
        neither lines nor broadband, or two nodes that coincide (overlapping lines)
    """
    if not (0 < line_width < 0.2):
        raise CalibrateError(f"line_width: a fraction in (0, 0.2), got {line_width!r}")
    if len(harmonics_hz) * 3 > MAX_NODES:
        raise CalibrateError(f"harmonics_hz: {len(harmonics_hz)} lines, above {MAX_NODES // 3} ({MAX_NODES} nodes)")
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
        if n + 3 * len(h) > MAX_NODES:
            raise CalibrateError(
                f"broadband_hz: {n} nodes and {len(h)} lines make more than {MAX_NODES} nodes (each a 12 x 12 "
                "semidefinite variable, and the rows' map on them held in memory): use fewer"
            )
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
    """The SEPP rows as affine functionals of the node CSDs of a support (C-3); make one with `node_map`.

    A row's value, SI, is ``const[key] + Re sum_n sum_ab coef[key][n, a, b] X[n, a, b]`` for node
    CSDs X (n, 6, 6) per Hz (vehicle axes: rates rad/s, specific forces m/s^2); rows keyed
    (block, mechanism, axis) as ErrorTable entries. `evaluate` computes them all.

    Parameters
    ----------
    support : Support
        the nodes (n,), Hz
    const : dict of (str, str, int) to float
        each row's constant (its value with no vibration), SI: rad/s (sensor, system), m/s^2
        (accel)
    coef : dict of (str, str, int) to (n, 6, 6) ndarray of complex
        each row's coefficients on the node CSDs, row unit per unit of the CSD (per Hz)
    variance : dict of int to (n, 6, 6) ndarray of complex
        per vehicle axis, the coefficients of the torque variance behind its asymmetry entry,
        N^2 m^2 per unit of the CSD
    asymmetry_gain : dict of int to float
        per vehicle axis, +-(a/2) sqrt(2/pi) / H_c, rad/s per N m, signed as sepp gives the
        axis's row: the asymmetry drift is gain x sqrt(variance)
    """

    support: Support
    const: dict[tuple[str, str, int], float]
    coef: dict[tuple[str, str, int], np.ndarray]
    variance: dict[int, np.ndarray]
    asymmetry_gain: dict[int, float]


def node_map(system: sepp.System, sup: Support) -> NodeMap:
    """The SEPP rows of `system` as affine functionals of the node CSDs of `sup` (C-3).

    The rows' map on the grid an environment tabulated on the nodes is predicted on, projected
    onto the nodes' hat functions, so that it is exact for the environment file written.

    Parameters
    ----------
    system : tdfg.sepp.System
        the gyros, loops, mounting and strapdown computer whose rows are mapped
    sup : Support
        the frequency nodes (n,), Hz

    Returns
    -------
    NodeMap
        every row's constant (SI) and coefficients (n, 6, 6) on the node CSDs (per Hz), the torque
        variances and asymmetry gains per vehicle axis

    Raises
    ------
    CalibrateError
        a gyro of `system` has a constant torque at rest (mass unbalance under gravity): its
        asymmetry row is then no function of the torque variance alone; or a node of `sup` is at
        or below 0 Hz (the coning integrals divide by the frequency)
    """
    g_hz = environment_grid_hz(sup.nodes_hz)
    gm = grid_map(system, 2 * math.pi * g_hz)
    from scipy import sparse

    # interpolation P (grid x nodes): S_hz(g) = sum_n P[g, n] X_n; S_rad = S_hz / 2 pi. P has two
    # entries a row (the grid point's two nodes): stored sparse, transposed (a dense P made the
    # projection cost grid x nodes x 36 products, 6 s for an estimate's 400 nodes)
    x = sup.nodes_hz
    n_g, n_n = len(g_hz), len(x)
    i = np.clip(np.searchsorted(x, g_hz, side="right") - 1, 0, n_n - 2)
    t = (g_hz - x[i]) / (x[i + 1] - x[i])
    g_idx = np.arange(n_g)
    pt = sparse.csr_matrix(
        (np.concatenate([1 - t, t]), (np.concatenate([i, i + 1]), np.concatenate([g_idx, g_idx]))), shape=(n_n, n_g)
    )

    def project(m: np.ndarray) -> np.ndarray:
        return (pt @ m.reshape(n_g, -1)).reshape(n_n, *m.shape[1:]) / (2 * math.pi)

    coef = {k: project(lin.m) for k, lin in gm.rows.items()}
    const = {k: lin.const for k, lin in gm.rows.items()}
    var = {ax: project(lin.m) for ax, lin in gm.variance.items()}
    return NodeMap(sup, const, coef, var, gm.asymmetry_gain)


def evaluate(nm: NodeMap, x_nodes: np.ndarray) -> dict[tuple[str, str, int], float]:
    """Every SEPP row of a node map for given node CSDs: the model's table, SI.

    Parameters
    ----------
    nm : NodeMap
        the rows as functionals of the node CSDs (node_map)
    x_nodes : (n, 6, 6) ndarray of complex
        the CSD at each of the map's n nodes, per Hz, vehicle axes (rates rad/s, specific forces
        m/s^2), Hermitian positive semidefinite (Result.csd_hz)

    Returns
    -------
    dict of (str, str, int) to float
        each row, keyed (block, mechanism, axis): drifts rad/s (sensor, system), specific force
        errors m/s^2 (accel); the asymmetry rows signed as sepp gives them (the asymmetry factor k = 1)

    Raises
    ------
    ValueError
        `x_nodes` does not broadcast against the map's (n, 6, 6) coefficients (numpy)
    """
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


def _rms_bounds(max_rms: tuple[float, float] | None) -> tuple[float, float]:
    """calibrate's rms bounds (rate rad/s, force m/s^2): the reader's limits, or the user's within them."""
    limits = (env_mod.MAX_RATE_RMS_RAD_S, env_mod.MAX_FORCE_RMS_M_S2)
    if max_rms is None:
        return limits
    ok = isinstance(max_rms, tuple) and len(max_rms) == 2
    if not ok or not all(isinstance(v, (int, float)) and 0 < v <= lim for v, lim in zip(max_rms, limits)):
        raise CalibrateError(
            f"max_rms: (rate rad/s, specific force m/s^2), each positive and within the environment reader's "
            f"limits {limits[0]:g} rad/s, {limits[1]:g} m/s^2, got {max_rms!r}"
        )
    return float(max_rms[0]), float(max_rms[1])

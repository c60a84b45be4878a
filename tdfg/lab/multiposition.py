"""Multi-position drift test: the case held on the dividing head in a set of orientations, the
drift coefficients of each input axis fitted by least squares.

Procedure (docs/lab.md): in each position the gyro settles under its loop and its mean indicated
rate is read over a window. The Earth's rate in that position (known from the attitude and the
latitude) is subtracted; what is left is the drift, which the model equation writes, per input
axis i = x, y and with the specific force f = -g in units of g along the case axes,

    D_i = D_i(F) + D_i(x) f_x + D_i(y) f_y + D_i(z) f_z
        + D_i(xz) f_x f_z + D_i(yz) f_y f_z + D_i(xy) f_x f_y + D_i(xx) f_x^2 + D_i(yy) f_y^2.

At 1 g the three squares sum to one, so f_z^2 cannot be told from the bias: D_i(F) carries D_i(zz)
and D_i(xx), D_i(yy) are their differences from it. The estimates come with standard errors
(residual and per-position, the larger) and the design matrix's condition number.

Closed forms (tdfg.errormodel, the report's 4.2-3 and 4.2-5 ... 4.2-9): the same fit applied to the
error model's drift in each position; for a rotor centre of mass dz above the support
D_x(x) = D_y(y) = -m dz g / H_c, and for a spin-averaged compliance diag(K_r, K_r, K_a)
D_x(xz) = D_y(yz) = m^2 (K_a - K_r) g^2 / H_c.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tdfg import errormodel, theory
from tdfg import runner as runner_mod
from tdfg.gyro import Gyro
from tdfg.lab import analysis
from tdfg.lab import station as st
from tdfg.lab.analysis import check_count, least_squares, tolerance
from tdfg.lab.sheet import Coefficient
from tdfg.loop import LoopDesign
from tdfg.units import STANDARD_GRAVITY_M_S2

TEST = "multi-position"
#: Regressors of the model equation, f in g: (symbol suffix, kind, function of f (3,)).
TERMS = (
    ("F", "drift", lambda f: 1.0),
    ("x", "g", lambda f: f[0]),
    ("y", "g", lambda f: f[1]),
    ("z", "g", lambda f: f[2]),
    ("xz", "g2", lambda f: f[0] * f[2]),
    ("yz", "g2", lambda f: f[1] * f[2]),
    ("xy", "g2", lambda f: f[0] * f[1]),
    ("xx", "g2", lambda f: f[0] * f[0]),
    ("yy", "g2", lambda f: f[1] * f[1]),
)
_QUANTITY = {
    "F": "g-insensitive drift (bias, with the f_z^2 term)",
    "x": "g-sensitive drift, f along x",
    "y": "g-sensitive drift, f along y",
    "z": "g-sensitive drift, f along the spin axis",
    "xz": "g^2-sensitive (anisoelastic) drift, f_x f_z",
    "yz": "g^2-sensitive (anisoelastic) drift, f_y f_z",
    "xy": "g^2-sensitive drift, f_x f_y",
    "xx": "g^2-sensitive drift, f_x^2 - f_z^2",
    "yy": "g^2-sensitive drift, f_y^2 - f_z^2",
}


def _up_position(name: str, up_case: np.ndarray, heading_rad: float) -> st.Position:
    """The position whose case-axes vector `up_case` points up, turned by heading_rad about the
    vertical: rows of R are East, North, Up in case axes."""
    u = np.asarray(up_case, float)
    u = u / np.linalg.norm(u)
    ref = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e0 = ref - (ref @ u) * u
    e0 /= np.linalg.norm(e0)
    n0 = np.cross(u, e0)
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    e, n = c * e0 + s * n0, -s * e0 + c * n0
    r = np.vstack([e, n, u])  # rows: E, N, U in case axes; columns: case axes in ENU
    return st.Position(name, tuple(tuple(float(v) for v in row) for row in r))


def positions(kind: str = "full") -> list[st.Position]:
    """The dividing-head positions: "full" (28: spin axis up and down at four headings, each input
    axis up and down at two, and the 45 degree positions for the g^2 terms, four for each product)
    or "short" (12: one heading each; enough for the nine unknowns)."""
    s2 = 1 / math.sqrt(2)
    axes = {"+z": (0, 0, 1), "-z": (0, 0, -1), "+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0)}
    diag = [
        (f"{a}{b}", np.array(v) * s2)
        for a, b, v in (
            ("+x", "+z", (1, 0, 1)),
            ("-x", "+z", (-1, 0, 1)),
            ("+x", "-z", (1, 0, -1)),
            ("-x", "-z", (-1, 0, -1)),
            ("+y", "+z", (0, 1, 1)),
            ("-y", "+z", (0, -1, 1)),
            ("+y", "-z", (0, 1, -1)),
            ("-y", "-z", (0, -1, -1)),
            ("+x", "+y", (1, 1, 0)),
            ("-x", "+y", (-1, 1, 0)),
            ("+x", "-y", (1, -1, 0)),
            ("-x", "-y", (-1, -1, 0)),
        )
    ]
    out = []
    if kind == "full":
        for name, v in axes.items():
            heads = (0, 90, 180, 270) if "z" in name else (0, 180)
            out += [_up_position(f"{name} up, heading {h}", np.array(v, float), math.radians(h)) for h in heads]
        out += [_up_position(f"{name} up", v, 0.0) for name, v in diag]
    elif kind == "short":
        out += [_up_position(f"{name} up", np.array(v, float), 0.0) for name, v in axes.items()]
        short = ("+x+z", "-x+z", "+y+z", "-y+z", "+x+y", "-x+y")
        out += [_up_position(f"{name} up", v, 0.0) for name, v in diag if name in short]
    else:
        raise st.LabError(f"positions: {kind!r} unknown (known: full, short)")
    return out


def design_matrix(station: st.Station, pos: list[st.Position]) -> np.ndarray:
    """(n, 9): the model equation's regressors in each position, f in units of standard gravity
    (9.80665 m/s^2), whatever the station's: the coefficients are per g as the sheet labels them
    (at a station gravity g_s the specific force is g_s / g of a g)."""
    rows = []
    for p in pos:
        f = p.specific_force_case(station) / STANDARD_GRAVITY_M_S2
        rows.append([fn(f) for _, _, fn in TERMS])
    return np.asarray(rows, float)


@dataclass(frozen=True)
class Fit:
    """Least-squares estimates (9,) per axis, SI per g^k; std errors; condition number."""

    coefficients: np.ndarray  # (2, 9)
    std_errors: np.ndarray  # (2, 9)
    condition_number: float
    residual_rms_rad_s: np.ndarray  # (2,)


def fit(a: np.ndarray, drift: np.ndarray, std_error: np.ndarray | None = None) -> Fit:
    """Fit drift (n, 2) rad/s with design a (n, p); std_error (n, 2) the readings' own."""
    p = a.shape[1]
    rank = np.linalg.matrix_rank(a)
    if rank < p:
        raise st.LabError(f"positions: the design matrix has rank {rank} < {p} unknowns; add positions")
    coef, se, resid = least_squares(a, drift, std_error)
    return Fit(coef.T, se.T, float(np.linalg.cond(a)), np.sqrt((resid**2).mean(axis=0)))


@dataclass
class MultiPositionResult:
    coefficients: list[Coefficient]
    fit: Fit
    predicted: Fit
    positions: list[st.Position]
    readings: list[st.Reading]
    earth_check_rad_s: float  # largest |mean true case rate - known Earth rate| over positions
    conditions: dict = field(default_factory=dict)


def predicted_drift(gyro: Gyro, loop: LoopDesign, station: st.Station, pos: st.Position) -> np.ndarray:
    """(2,) the error model's total drift in `pos` (every mechanism but the loop's lag), rad/s."""
    grav = tuple(-pos.specific_force_case(station))
    return analysis.predicted_drift(gyro, loop, st.held(station, pos), grav, station.compliance_model)


def explicit(gyro: Gyro, station: st.Station) -> dict[str, float]:
    """The leading closed forms (SI per g^k, g the standard 9.80665 m/s^2): mass unbalance
    -m dz g/H_c on D_x(x), D_y(y), and the anisoelastic m^2 (K_a - K_r) g^2 / H_c on D_x(xz),
    D_y(yz) (spin-averaged compliance); `station` is not used (the coefficients are per g)."""
    r, g = gyro.rotor, STANDARD_GRAVITY_M_S2
    hc = theory.scale_factor_n_m_s(gyro)
    k = r.compliance_matrix()
    dk = 0.0
    if k is not None:
        kc = errormodel.spin_averaged(k)
        dk = kc[2, 2] - kc[0, 0]
    return {
        "mass_unbalance_rad_s_per_g": -r.mass_kg * r.com_offset_m * g / hc,
        "anisoelastic_rad_s_per_g2": r.mass_kg**2 * dk * g * g / hc,
    }


def tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, pos: list[st.Position]) -> list:
    return [st.read_task(gyro, loop, station, st.held(station, p)) for p in pos]


def analyse(
    gyro: Gyro, loop: LoopDesign, station: st.Station, pos: list[st.Position], readings: list[st.Reading]
) -> MultiPositionResult:
    """The multi-position coefficients from the readings, against the closed form (module docstring).

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station the readings were taken at (its gravity sets the regressors' g)
    pos : list of Position
        the dividing-head positions, one per reading (:func:`positions`)
    readings : list of Reading
        one per run of :func:`tasks` with the same positions, in their order

    Returns
    -------
    MultiPositionResult
        per input axis x, y the nine coefficients of the model equation (rad/s per g^k) with
        standard errors, the fit to the error model's drift in the same positions and the
        tolerances; the design's condition number and the Earth-rate check

    Raises
    ------
    LabError
        the readings are not one per position, or the positions cannot identify the nine unknowns
    """
    check_count(TEST, len(pos), readings)
    a = design_matrix(station, pos)
    known = np.array([p.earth_rate_case(station) for p in pos])
    ind = np.array([r.indicated_rate_rad_s for r in readings])
    se = np.array([r.std_error_rad_s for r in readings])
    drift = ind - known[:, :2]
    earth_check = float(np.max(np.abs(np.array([r.true_rate_rad_s for r in readings]) - known)))
    measured = fit(a, drift, se)
    pred_drift = np.array([predicted_drift(gyro, loop, station, p) for p in pos])
    predicted = fit(a, pred_drift)
    coefs = []
    for i, axis in enumerate("xy"):
        for j, (suffix, kind, _) in enumerate(TERMS):
            value, err, pred = measured.coefficients[i, j], measured.std_errors[i, j], predicted.coefficients[i, j]
            coefs.append(
                Coefficient(
                    TEST,
                    f"{_QUANTITY[suffix]}, {axis} axis",
                    f"D_{axis}({suffix})",
                    kind,
                    float(value),
                    float(err),
                    float(pred),
                    tolerance(float(err), float(pred), RELATIVE_TOLERANCE, FLOOR_RAD_S),
                )
            )
    return MultiPositionResult(
        coefs, measured, predicted, pos, readings, earth_check, {**station.conditions(), "positions": len(pos)}
    )


#: Relative agreement asked of a coefficient beyond three standard errors: the time step's share,
#: measured (docs/lab.md: at 2e-5 s the mass-unbalance and anisoelastic coefficients agree within
#: 2e-6 of the closed form, at 1e-5 s within the same; 2.5e-6 on docs/lab_gyros/lab_a.toml): 1e-4,
#: so that a coefficient 0.1 % off is refused (it was 1e-3).
RELATIVE_TOLERANCE = 1e-4
#: Drift resolution of a reading below which a prediction counts as zero (rad/s): the settled
#: loop's floor at rest is about 1e-11 rad/s (docs/lab.md).
FLOOR_RAD_S = 1e-10


def run(
    gyro: Gyro,
    loop: LoopDesign,
    station: st.Station | None = None,
    kind: str = "full",
    runner: runner_mod.Runner | None = None,
    progress: bool | None = None,
) -> MultiPositionResult:
    """The multi-position test: the runs of :func:`tasks` (``kind`` ``full``, 28 positions, or
    ``short``, 12: :func:`positions`) on `runner` (default local processes), then :func:`analyse`.
    `station` defaults to Station(); `progress` to a bar on a terminal. Raises LabError for an
    unknown `kind` or positions that cannot identify the unknowns."""
    station = station or st.Station()
    pos = positions(kind)
    readings = runner_mod.run(tasks(gyro, loop, station, pos), runner, "multi-position", progress)
    return analyse(gyro, loop, station, pos, readings)

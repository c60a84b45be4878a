"""Rate-table test: scale factor, its asymmetry and linearity, and the cross-axis sensitivities.

Procedure (docs/lab.md): the case is mounted with one case axis (x, y, then the spin axis z) on the
table's vertical axis and turned at constant rates of both signs, magnitudes up to a fraction of
the linear range (the rotor deflection of a type-0 loop is about W H/kd; the rate at which it
reaches tdfg.closedloop.LINEAR_TILT_RAD, or the torquer's limit H_c W = saturation, whichever is
lower). The known input of each window is the table rate plus the Earth's rate in case axes
(exact over the window: its part across the table axis turns backwards at the table rate).

Estimators, per input axis a with input W (the known mean rate about a) and output y_a:

    y_a = b + S W + q |W| + c W^3       (least squares over the rates)

scale-factor error S - 1 (ppm), asymmetry (S+ - S-)/S = 2 q / S (ppm), cubic nonlinearity
c W_max^2 (ppm of full scale); and for the other output axis, its slope against W (rad, shown in
arcsec): the cross-axis sensitivity (an input-axis misalignment or a detuning spring). The closed
form applies the same fit to tdfg.errormodel's total drift at each rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tdfg import closedloop, errormodel, theory
from tdfg import motion as mo
from tdfg import runner as runner_mod
from tdfg.gyro import Gyro
from tdfg.lab import station as st
from tdfg.lab.analysis import check_count, least_squares, predicted_drift, tolerance
from tdfg.lab.sheet import Coefficient
from tdfg.loop import LoopDesign

TEST = "rate table"
#: Fractions of the largest rate, each turned both ways.
FRACTIONS = (0.05, 0.2, 0.5, 1.0)
#: The largest rate as a fraction of the linear-range rate.
FULL_SCALE_SHARE = 0.5


def full_scale_rad_s(gyro: Gyro, loop: LoopDesign) -> float:
    """The largest table rate: FULL_SCALE_SHARE of the lower of the linear-range rate
    LINEAR_TILT_RAD kd/H (tdfg.errormodel: theta = -(H/kd) W, the report's 4.1-13) and the
    torquer's limit saturation/H_c."""
    sg = errormodel.Signals(gyro, loop)
    kd = -float(np.real(sg.torque_dc_gain()[1, 0]))
    w_lin = closedloop.LINEAR_TILT_RAD * kd / sg.h
    w_sat = loop.saturation_n_m / theory.scale_factor_n_m_s(gyro)
    return FULL_SCALE_SHARE * min(w_lin, w_sat)


def mounts(station: st.Station) -> list[tuple[st.Position, st.Position]]:
    """Case x, y and the spin axis z on the table's (vertical) axis, each from two starting
    headings 180 degrees apart: the Earth rate's part across the table axis is opposite in the
    two, and the mean of the pair cancels what is linear in it (the loop's lag of it and its
    cross coupling with the table rate, which a window short of a whole turn does not average)."""
    return [
        (st.position("x on table", x="U", z="N"), st.position("x on table, turned", x="U", z="S")),
        (st.position("y on table", x="E", z="S"), st.position("y on table, turned", x="W", z="N")),
        (st.position("z on table", x="E", z="U"), st.position("z on table, turned", x="W", z="U")),
    ]


def rates(gyro: Gyro, loop: LoopDesign, fractions=FRACTIONS) -> np.ndarray:
    full = full_scale_rad_s(gyro, loop)
    return np.array([s * f * full for f in fractions for s in (1.0, -1.0)])


def _runs(gyro, loop, station, fractions) -> list[tuple[st.Position, st.TableRate]]:
    """(position, motion) per run: mount, rate, then the pair of headings (innermost)."""
    out = []
    for pair in mounts(station):
        for w in rates(gyro, loop, fractions):
            for pos in pair:
                out.append((pos, st.table_rate(station, pos, float(w))))
    return out


@dataclass
class RateTableResult:
    coefficients: list[Coefficient]
    full_scale_rad_s: float
    readings: list[st.Reading]
    conditions: dict = field(default_factory=dict)


def tracking_error(gyro: Gyro, loop: LoopDesign, motion: st.TableRate, t0_s: float, t1_s: float) -> np.ndarray:
    """(2,) the mean over [t0, t1] of the loop's linear tracking error (G(w) - 1) U of the Earth
    rate's part across the table axis, which turns at the table rate (the report's 3.2-8 through
    tdfg.loop.closed_loop_response): a lag of about H/kd, odd in the table rate, that a short
    window would otherwise read as a cross-axis sensitivity."""
    from tdfg import loop as loop_mod

    out = np.zeros(2)
    for w, u in motion.lines():
        if w == 0.0:
            continue
        g = loop_mod.closed_loop_response(gyro, loop, w / (2 * math.pi))
        err = (g - np.eye(2)) @ u[:2]
        mean_phase = (np.exp(1j * w * t1_s) - np.exp(1j * w * t0_s)) / (1j * w * (t1_s - t0_s))
        out += np.real(err * mean_phase)
    return out


def _drift(gyro: Gyro, loop: LoopDesign, station: st.Station, rate: np.ndarray, pos: st.Position) -> np.ndarray:
    """(2,) the error model's total drift at the window's mean case rate, taken as constant: the
    Earth rate's part across the table axis turns by |w| T over a window T (0.08 rad at full
    scale over 0.1 s), so that its products with the table rate (the cross coupling H W_z theta)
    take their value at the window's middle, not the zero mean of a whole turn."""
    gravity = tuple(pos.rotation.T @ station.gravity_local())
    return predicted_drift(gyro, loop, mo.ConstantRate(tuple(rate)), gravity, station.compliance_model)


def _fit(design: np.ndarray, y: np.ndarray, se: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """(coefficients, standard errors) of y against the design's columns (tdfg.lab.analysis.least_squares)."""
    c, e, _ = least_squares(design, y[:, None], None if se is None else se[:, None])
    return c[:, 0], e[:, 0]


def _axis_design(w: np.ndarray) -> np.ndarray:
    """Input-axis output y = b + S W + q |W| + c W^3."""
    return np.column_stack([np.ones_like(w), w, np.abs(w), w**3])


def _cross_design(w: np.ndarray) -> np.ndarray:
    """Cross-axis output y = b + M W + q W^2 + c W^3: the cubic keeps the spin load's spring change
    (K theta with dK ~ W^2) out of the slope M."""
    return np.column_stack([np.ones_like(w), w, w * w, w**3])


#: Beyond three standard errors, the relative agreement asked (the time step's share: the bias on
#: the table, the mass unbalance's, read 1 + 3e-5 of its closed form on docs/lab_gyros/lab_a.toml,
#: within its standard error of 2e-3; it was 1e-3).
RELATIVE_TOLERANCE = 1e-4
#: The cubic nonlinearity's closed form is the spin load's (tdfg.errormodel.spin_load), which
#: carries the speed loop's damping of the hinge's 2N rate ripple (docs/error_model.md SL-3, a share
#: growing as kv^2: 0.5 % of the cubic in the 50 Hz loop at the SDG-1's 10 Hz speed loop, 7.6 % at a
#: 40 Hz one). Beyond three standard errors, the relative agreement asked of it at any speed loop:
#: what the closed form leaves of single-rate runs, -0.8 ... -1.1e-4 of the term at 0.5 rad/s in
#: the 25 Hz loop with 5 to 40 Hz speed loops and growing as the squared deflection (SL-4), 2.7e-4 at
#: the table's full-scale deflection, about four times over. With SL-3 the rate table reads 0.9999
#: and 0.9989 of the cubic at 10 Hz (standard error 1.5 %), 1.0039 and 0.9955 at 40 Hz (6 %;
#: benchmarks/spin_load_ripple.py --rate-table); before SL-3 it read 1.0049 and 1.0038 at 10 Hz and
#: the row was checked there alone, within 2.2 %.
NONLINEARITY_REMAINDER = 1e-3
#: Beyond three standard errors, the cross-axis slope's allowance, rad. The tuned preset's slope
#: read -4.2e-7 rad (-0.086 arcsec) while the runs settled for the loop's time constants only; with
#: the speed loop settled too (settle_s) it reads +0.0018 +- 0.025 arcsec against zero at tune
#: (docs/lab.md): the allowance is the time step's share.
CROSS_AXIS_REMAINDER_RAD = 5e-8


def analyse(
    gyro: Gyro, loop: LoopDesign, station: st.Station, readings: list[st.Reading], fractions=FRACTIONS
) -> RateTableResult:
    """The rate-table coefficients from the readings, against the closed form (module docstring).

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station the readings were taken at
    readings : list of Reading
        one per run of :func:`tasks` with the same `fractions`, in its order
    fractions : tuple of float
        the rates as fractions of the full scale (:func:`full_scale_rad_s`), each turned both ways

    Returns
    -------
    RateTableResult
        per input axis x, y the scale-factor error, asymmetry, nonlinearity at full scale and bias;
        per pair of axes the cross-axis sensitivity (and, about x and y, its cubic), each with its
        standard error, closed form and tolerance

    Raises
    ------
    LabError
        the readings are not one per run of :func:`tasks` with these `fractions`
    """
    runs = _runs(gyro, loop, station, fractions)
    check_count(TEST, len(runs), readings)
    full = full_scale_rad_s(gyro, loop)
    known, ind, se, pred = _paired_inputs(gyro, loop, station, runs, readings)
    n = 2 * len(fractions)
    coefs: list[Coefficient] = []
    for a, axis in enumerate("xy"):
        sl = slice(a * n, (a + 1) * n)
        coefs += _axis_coefficients(axis, known[sl, a], ind[sl, a], se[sl, a], pred[sl, a], full)
    # cross-axis: output b against the rate about axis a (a = x, y, z)
    for a, axis in enumerate("xyz"):
        sl = slice(a * n, (a + 1) * n)
        for b, out in enumerate("xy"):
            if b != a:
                y_m, y_p = ind[sl, b] - known[sl, b], pred[sl, b] - known[sl, b]
                coefs += _cross_coefficients(axis, out, known[sl, a], y_m, se[sl, b], y_p, full)
    return RateTableResult(coefs, full, readings, {**station.conditions(), "rates_rad_s": rates(gyro, loop, fractions)})


def _paired_inputs(
    gyro: Gyro, loop: LoopDesign, station: st.Station, runs: list, readings: list[st.Reading]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(known input, indicated, standard error, closed form), each the mean over the pair of
    headings (standard errors in quadrature): the known input is the window's mean case rate with
    the loop's tracking error of the Earth rate's turning part."""
    known_3 = np.array([m.mean_rate_rad_s(r.t0_s, r.t1_s) for (_, m), r in zip(runs, readings)])
    track = np.array([tracking_error(gyro, loop, m, r.t0_s, r.t1_s) for (_, m), r in zip(runs, readings)])
    known = known_3.copy()
    known[:, :2] += track
    ind = np.array([r.indicated_rate_rad_s for r in readings])
    se = np.array([r.std_error_rad_s for r in readings])
    pred = np.array([known[k, :2] + _drift(gyro, loop, station, known_3[k], p) for k, (p, _) in enumerate(runs)])
    known, ind, pred = (pair_mean(x) for x in (known, ind, pred))
    return known, ind, pair_std_error(se), pred


def pair_mean(x: np.ndarray) -> np.ndarray:
    """The mean of consecutive rows (the two headings of a rate): (x[0] + x[1]) / 2, ..."""
    return 0.5 * (x[0::2] + x[1::2])


def pair_std_error(se: np.ndarray) -> np.ndarray:
    """The standard error of :func:`pair_mean` of two independent readings: sqrt(s0^2 + s1^2) / 2."""
    return 0.5 * np.sqrt(se[0::2] ** 2 + se[1::2] ** 2)


def _coef(quantity, symbol, kind, value, err, p, tol, note="") -> Coefficient:
    return Coefficient(TEST, quantity, symbol, kind, float(value), float(err), float(p), float(tol), note)


def _axis_coefficients(
    axis: str, w: np.ndarray, y: np.ndarray, se: np.ndarray, y_pred: np.ndarray, full: float
) -> list[Coefficient]:
    """Scale-factor error, asymmetry, nonlinearity at full scale and bias of one input axis."""
    c, e = _fit(_axis_design(w), y, se)
    cp, _ = _fit(_axis_design(w), y_pred, None)
    nonlinearity = Coefficient(
        TEST,
        f"scale-factor nonlinearity at full scale ({full:.3g} rad/s), {axis} axis",
        f"L_{axis}",
        "ppm",
        float(c[3] * full * full),
        float(e[3] * full * full),
        float(cp[3] * full * full),
        float(3 * e[3] * full * full + NONLINEARITY_REMAINDER * abs(cp[3]) * full * full + 1e-9),
        f"closed form: the spin load alone, its hinge ripple included (tolerance 3 sigma + {NONLINEARITY_REMAINDER:.1%}"
        " of it, docs/lab.md)",
    )
    return [
        _coef(
            f"scale-factor error, {axis} axis",
            f"SF_{axis} - 1",
            "ppm",
            c[1] - 1.0,
            e[1],
            cp[1] - 1.0,
            tolerance(e[1], cp[1] - 1.0, RELATIVE_TOLERANCE, 1e-9),
        ),
        _coef(
            f"scale-factor asymmetry, {axis} axis",
            f"A_{axis}",
            "ppm",
            2 * c[2] / c[1],
            2 * e[2],
            2 * cp[2] / cp[1],
            tolerance(2 * e[2], 2 * cp[2], RELATIVE_TOLERANCE, 1e-9),
        ),
        nonlinearity,
        _coef(
            f"bias on the table, {axis} axis",
            f"B_{axis}",
            "drift",
            c[0],
            e[0],
            cp[0],
            tolerance(e[0], cp[0], RELATIVE_TOLERANCE, 1e-10),
        ),
    ]


def _cross_coefficients(
    axis: str, out: str, w: np.ndarray, y: np.ndarray, se: np.ndarray, y_pred: np.ndarray, full: float
) -> list[Coefficient]:
    """The cross-axis sensitivity of output `out` to the rate w about `axis` (and, about x and y,
    its cubic at full scale, measured only)."""
    cm, em = _fit(_cross_design(w), y, se)
    cpr, _ = _fit(_cross_design(w), y_pred, None)
    slope, err, slope_p = cm[1], em[1], cpr[1]
    about_input = axis in "xy"
    coefs = [
        _coef(
            f"cross-axis sensitivity, {out} output to rate about {axis}",
            f"M_{out}{axis}",
            "arcsec",
            slope,
            err,
            slope_p,
            tolerance(err, slope_p, RELATIVE_TOLERANCE, CROSS_AXIS_REMAINDER_RAD),
            "beyond 3 standard errors, an allowance of 0.01 arcsec (docs/lab.md)" if about_input else "",
        )
    ]
    if about_input:
        cubic, cubic_err, cubic_p = cm[3] * full**2, em[3] * full**2, cpr[3] * full**2
        coefs.append(
            Coefficient(
                TEST,
                f"cross-axis nonlinearity at full scale, {out} output to rate about {axis}",
                f"M3_{out}{axis}",
                "arcsec",
                float(cubic),
                float(cubic_err),
                float(cubic_p),
                None,
                "measured; closed form (the spin load's spring change -2 J N dN) shown, not checked (docs/lab.md)",
            )
        )
    return coefs


#: Time constants 1/w_s of the spin motor's speed loop a run settles for at least: the spin load's
#: speed change dN settles at that rate, and the loop's 12 time constants (0.097 s in the 25 Hz loop)
#: are 6.1 of the SDG-1's 10 Hz speed loop (the cubic then read 0.15 % short) and 3.0 of a 5 Hz one
#: (3.9 % short; docs/lab.md). After 8 the shortfall is 3e-4 of it.
SPEED_LOOP_TIME_CONSTANTS = 8.0


def settle_s(gyro: Gyro, loop: LoopDesign) -> float:
    """The rate table's settling: the loop's default (12 time constants of its slowest pole) or
    SPEED_LOOP_TIME_CONSTANTS of the speed loop, whichever is longer, s."""
    speed_bw_rad_s = 2 * math.pi * gyro.motor.speed_loop_bandwidth_hz
    return max(st.settle_time_s(gyro, loop), SPEED_LOOP_TIME_CONSTANTS / speed_bw_rad_s)


def tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, fractions=FRACTIONS) -> list:
    settle = settle_s(gyro, loop)
    return [st.read_task(gyro, loop, station, m, settle_s=settle) for _, m in _runs(gyro, loop, station, fractions)]


def run(
    gyro: Gyro,
    loop: LoopDesign,
    station: st.Station | None = None,
    fractions=FRACTIONS,
    runner: runner_mod.Runner | None = None,
    progress: bool | None = None,
) -> RateTableResult:
    """The rate-table test: the runs of :func:`tasks` (three mounts, the rates of :func:`rates`:
    `fractions` of :func:`full_scale_rad_s`, each turned both ways) on `runner` (default local
    processes), then :func:`analyse`. `station` defaults to Station(); `progress` to a bar on a
    terminal. Raises LabError when the readings are not one per run."""
    station = station or st.Station()
    readings = runner_mod.run(tasks(gyro, loop, station, fractions), runner, "rate table", progress)
    return analyse(gyro, loop, station, readings, fractions)

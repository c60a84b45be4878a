"""The environment that reproduces a table of system errors, as a semidefinite program (docs/system.md, C-4).

The unknowns are the 6 x 6 node CSDs of a support (tdfg.calibrate.nodes), S_n = D Y_n D / width_n
with Y_n Hermitian positive semidefinite; every printed entry is an affine functional of them
(tdfg.calibrate.functionals), the asymmetry entries a square root of one. Stage 1 finds the least
misfit t (every entry within its tolerance plus t times its scale), stage 2 the most plausible
environment at that misfit. cvxpy and its conic solvers are an optional extra (``pip install
'tdfg[calibrate]'``), imported only when a program is solved.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tdfg import environment as env_mod
from tdfg import registry, sepp
from tdfg.calibrate.nodes import NodeMap, Support, _rms_bounds, evaluate, levels, node_map
from tdfg.calibrate.table import ASYMMETRY, BLOCK_SCALE, CalibrateError, Entry, ErrorTable
from tdfg.errors import TdfgError
from tdfg.hermitian import psd_projection

#: reference scales of the plausibility objective: power is sum of variance / scale^2 (C-4)
RATE_SCALE_RAD_S = 0.01
FORCE_SCALE_M_S2 = 1.0
OBJECTIVES = registry.CALIBRATE_OBJECTIVES
OFF_HARMONIC_PENALTY = 10.0
#: tried when the solver asked for fails (SCS ships with cvxpy)
FALLBACK_SOLVER = "SCS"


@dataclass(frozen=True)
class Problem:
    """One table with the system (loops, mounting) that printed it.

    Parameters
    ----------
    table : ErrorTable
        the printed entries to reproduce
    system : tdfg.sepp.System
        the system (gyros, loops, mounting, strapdown computer) whose SEPP rows the table prints
    """

    table: ErrorTable
    system: sepp.System


@dataclass
class Result:
    """What calibrate found: the verdict, its certificate, the fitted entries and the environment.

    Parameters
    ----------
    feasible : bool
        every entry within its tolerance (misfit 0, to 1e-6)
    misfit : float
        t*, the smallest achievable largest excess ``|model - printed| - tolerance``, relative
        to ``|printed|`` (to the dash bound for a dash), dimensionless; where asymmetry entries of
        the opposite sign were left out (`opposite_sign`), the larger of t* over the others and
        their own least excess ``(|printed| - tolerance) / |printed|`` (their row at best zero): a
        lower bound of the table's least misfit
    resisting : list of (str, float)
        the entries whose bounds bind at that optimum with their shares of the dual weight,
        largest first, summing to 1: the certificate that no environment on the support does
        better than `misfit` (empty when feasible)
    fitted : list of dict
        per fitted entry: ``entry`` (its label), ``printed`` (the printed value, None for a dash),
        ``tolerance``, ``model`` (the fitted environment's value, deg/hr or ug like the entry)
        and ``excess_relative`` (its excess over the tolerance relative to ``|printed|`` or the
        dash bound, dimensionless)
    structural : list of str
        the labels of the entries the model misses whatever the environment (a constant row),
        left out of the program unless asked for
    nodes_hz : (n,) ndarray of float
        the support's nodes, Hz, increasing
    csd_hz : (n, 6, 6) ndarray of complex
        the fitted environment: the CSD at each node, per Hz, vehicle axes (rates rad/s,
        specific forces m/s^2), Hermitian positive semidefinite, zero at the nodes not free
    asymmetry_factor : float
        k, the torquer-asymmetry factor used (or found, with a range), dimensionless
    objective : str
        stage 2's plausibility objective (OBJECTIVES)
    objective_value : float
        its value at the optimum, dimensionless (variances over the reference scales; t* for
        ``misfit``)
    solver : str
        the cvxpy solver used (FALLBACK_SOLVER where the one asked for failed)
    support : str
        the support's description (Support.describe)
    levels : dict
        the environment's rms levels: ``rate_rms_rad_s``, ``rate_rms_deg_s``,
        ``angular_accel_rms_rad_s2``, ``force_rms_g`` (lists of 3, vehicle x, y, z) and, where
        the support has lines, ``rate_variance_share_on_lines`` (a fraction)
    status : tuple of (str, str)
        the solver's status of stage 1 (misfit) and stage 2 (plausibility): ``optimal`` or
        ``optimal_inaccurate``
    hard_met : bool
        False where the entries asked to be held hard could not all be, and every entry was soft
    opposite_sign : list of str
        the asymmetry entries printed with the sign the system cannot give its axis (beyond their
        precision), whatever the environment: left out of the program, and the table not feasible
    """

    feasible: bool
    misfit: float
    resisting: list[tuple[str, float]]
    fitted: list[dict]
    structural: list[str]
    nodes_hz: np.ndarray
    csd_hz: np.ndarray
    asymmetry_factor: float
    objective: str
    objective_value: float
    solver: str
    support: str
    levels: dict = field(default_factory=dict)
    status: tuple[str, str] = ("optimal", "optimal")  # the solver's, stage 1 (misfit) and stage 2
    hard_met: bool = True  # False: the entries asked to be held hard could not be, all were soft
    opposite_sign: list[str] = field(default_factory=list)  # asymmetry entries of the sign the model cannot give

    def environment(self, name: str = "calibrated") -> env_mod.Environment:
        """The fitted environment: the CSD table (n, 6, 6) per Hz on the support's nodes, no lever arm.
        Raises EnvError where from_csd refuses it (beyond the environment's limits)."""
        return env_mod.from_csd(self.nodes_hz, self.csd_hz, name=name)

    def as_dict(self) -> dict:
        """The result as JSON-ready data (``tdfg calibrate --json``), without the CSD itself.

        Returns
        -------
        dict
            feasible, misfit, resisting (entry, weight), structurally_zero, asymmetry_factor,
            objective, objective_value, solver, status, hard_met, support, levels and the fitted
            entries (``entries``), each as the fields of the same name
        """
        return {
            "feasible": self.feasible,
            "misfit": self.misfit,
            "resisting": [{"entry": k, "weight": w} for k, w in self.resisting],
            "structurally_zero": self.structural,
            "asymmetry_factor": self.asymmetry_factor,
            "objective": self.objective,
            "objective_value": self.objective_value,
            "solver": self.solver,
            "status": list(self.status),
            "hard_met": self.hard_met,
            "opposite_sign": self.opposite_sign,
            "support": self.support,
            "levels": self.levels,
            "entries": self.fitted,
        }


def _cvxpy():
    try:
        import cvxpy as cp
    except ImportError:
        raise TdfgError(
            "calibrate: cvxpy is not installed (pip install 'tdfg[calibrate]': cvxpy with the Clarabel solver)"
        ) from None
    return cp


def calibrate(
    problems: list[Problem],
    sup: Support,
    *,
    objective: str = "power",
    asymmetry_factor: float | tuple[float, float] = 1.0,
    include_structural: bool = False,
    hard: tuple[Any, ...] = (ASYMMETRY,),
    solver: str = "CLARABEL",
    name: str = "calibrated",
    max_rms: tuple[float, float] | None = None,
) -> Result:
    """The environment on `sup` that reproduces every table of `problems`, as a semidefinite program.

    One environment for all tables, each table with its own system (docs/system.md, C-4).
    Stage 1 minimises t subject to ``|model_r - printed_r| <= tol_r + t s_r`` for every linear entry
    (``s_r = |printed_r|``, or the dash bound) and k sqrt(V_r) within the same band for each asymmetry
    entry (V_r its torque variance in drift units); S_n = D Y_n D / width_n, Y_n >= 0. t* = 0:
    feasible. Stage 2 minimises the plausibility objective at t <= t* (1 + 1e-4) + 1e-7.

    Parameters
    ----------
    problems : list of Problem
        the tables to reproduce, each with the system that printed it
    sup : Support
        the frequency nodes (Hz) of the piecewise-linear CSD, which of them are free and which are lines
    objective : str
        stage 2's plausibility objective: ``power`` sum tr Y_n (variances over RATE_SCALE_RAD_S^2
        and FORCE_SCALE_M_S2^2), ``harmonics`` the same with the power off the line nodes counted
        OFF_HARMONIC_PENALTY times, ``acceleration`` the rate block weighted by (f / 10 Hz)^2
        (angular acceleration) and the forces as in ``power``; ``k_low`` / ``k_high`` (with a range
        of `asymmetry_factor`) the least / largest k at the least misfit; ``misfit`` no stage 2
        (the least misfit and its certificate alone, in half the time: the environment is stage 1's
        point, not the most plausible one)
    asymmetry_factor : float or tuple of (float, float)
        k, the model's torquer-asymmetry drift over the project's (a/2) sqrt(2/pi) sigma_M / H_c
        (dimensionless, positive); a (lo, hi) pair, 0 < lo < hi, leaves k free in that range, the
        asymmetry entries then held within their tolerance
    include_structural : bool
        keep the entries the model gives a constant that misses them (structurally zero) in the
        program; by default they are listed in Result.structural and left out
    hard : tuple of str or (str, str)
        entries held within their tolerance: a label such as ``'sensor.cross_coupling.x'``, a
        mechanism, or a (block, mechanism) pair; default the asymmetry, the table's level anchor
        (without it a zero environment bounds t by 1). If they cannot all be held, every entry is
        left soft and Result.hard_met is False
    solver : str
        the cvxpy conic solver (default CLARABEL)
    name : str
        the environment's name (kept for the refit with every entry soft)
    max_rms : tuple of (float, float) or None
        (rate rad/s, specific force m/s^2): every channel's rms held at or below these, a
        plausibility bound of the user's (a vehicle's levels); an entry that needs more then
        resists and is named. Default (None) the environment reader's own limits,
        MAX_RATE_RMS_RAD_S and MAX_FORCE_RMS_M_S2, which a bound may not exceed

    Returns
    -------
    Result
        feasibility, the least misfit and its certificate (the resisting entries with their dual
        weights), the fitted entries, and the environment: node CSDs (n, 6, 6) per Hz on
        Result.nodes_hz (n,), Hz, with their rms levels

    Raises
    ------
    CalibrateError
        an unknown objective, an asymmetry factor that is not positive or not an increasing range,
        a max_rms that is not two positive numbers within the reader's limits,
        ``k_low`` / ``k_high`` without a range, a support with no free node, an entry with no row
        in the model
    TdfgError
        cvxpy is not installed, the solver failed or ended neither optimal nor infeasible, or no
        point at all exists with every entry soft
    """
    cp = _cvxpy()
    _check_options(objective, asymmetry_factor)
    top = _rms_bounds(max_rms)
    prog = _variables(cp, sup, asymmetry_factor)
    maps = [node_map(p.system, sup) for p in problems]  # each rebuilds the error model on the grid: once
    rows = _entry_rows(problems, maps, prog, set(hard), include_structural)
    cons, tagged = _constraints(cp, prog, rows, asymmetry_factor)
    cons += _plausible_levels(prog, sup, top)
    stage1 = cp.Problem(cp.Minimize(prog.t), cons)
    try:
        status, used = _solve(stage1, solver, _suspects(problems))
    except _Infeasible:
        if not hard:
            raise TdfgError("calibrate: the solver found no point at all (no entry is held hard)") from None
        # the entries held hard cannot be met together: the same program with every entry soft
        opts: dict[str, Any] = dict(objective=objective, asymmetry_factor=asymmetry_factor, hard=(), solver=solver)
        opts |= {"name": name, "max_rms": max_rms}
        res = calibrate(problems, sup, include_structural=include_structural, **opts)
        res.hard_met = False
        # the blame belongs to the held entries (the others were free to miss): their own least
        # misfit, every other entry left out, names those that resist
        held = [_held_only(p, set(hard)) for p in problems]
        if any(p.table.entries for p in held) and not res.feasible:
            sub = calibrate([p for p in held if p.table.entries], sup, include_structural=True, **opts)
            res.resisting = sub.resisting or res.resisting
        return res
    t_star = float(prog.t.value)
    resisting = _resisting(tagged)  # stage 1's duals, before stage 2 solves the same constraints
    status2, used2, value = status, used, t_star  # objective `misfit`: stage 1's point, no stage 2
    if objective != "misfit":  # stage 2: the plausible environment at that misfit
        slack = 1e-4 * t_star + 1e-7
        stage2 = cp.Problem(cp.Minimize(_plausibility(prog, sup, objective)), cons + [prog.t <= t_star + slack])
        status2, used2 = _solve(stage2, used, _suspects(problems))
        value = float(stage2.value)
    x = _node_csds(prog, sup)
    k_val = float(asymmetry_factor) if prog.u is None else 1 / math.sqrt(max(float(prog.u.value), 1e-300))  # type: ignore[arg-type]
    return Result(
        feasible=t_star <= 1e-6 and not rows.opposite,
        misfit=max([t_star, *rows.opposite_excess]),  # with entries left out, a lower bound
        resisting=resisting if t_star > 1e-6 else [],
        fitted=_fitted(problems, maps, rows.entry_of, x, k_val),
        structural=rows.structural,
        nodes_hz=sup.nodes_hz.copy(),
        csd_hz=x,
        asymmetry_factor=k_val,
        objective=objective,
        objective_value=value,
        solver=used if used == used2 else f"{used}, {used2}",
        support=sup.describe(),
        levels=levels(sup.nodes_hz, x, sup.harmonic),
        status=(status, status2),
        opposite_sign=rows.opposite,
    )


def _check_options(objective: str, asymmetry_factor: float | tuple[float, float]) -> None:
    """Refuse an unknown objective or an asymmetry factor that is neither positive nor a range."""
    if objective not in OBJECTIVES:
        raise CalibrateError(f"objective: one of {', '.join(OBJECTIVES)}, got {objective!r}")
    if isinstance(asymmetry_factor, tuple):
        k_lo, k_hi = asymmetry_factor
        if not (0 < k_lo < k_hi and math.isfinite(k_hi)):
            raise CalibrateError(f"asymmetry_factor: a range (lo, hi) with 0 < lo < hi, got {asymmetry_factor!r}")
    elif not (isinstance(asymmetry_factor, (int, float)) and math.isfinite(asymmetry_factor) and asymmetry_factor > 0):
        raise CalibrateError(f"asymmetry_factor: a positive number or a (lo, hi) range, got {asymmetry_factor!r}")
    elif objective in ("k_low", "k_high"):
        raise CalibrateError(f"objective {objective}: needs a range of asymmetry_factor")


@dataclass
class _Program:
    """The program's variables: one real PSD 12 x 12 Z_n per free node (Y_n = A + iB Hermitian >= 0
    iff some real Z_n = [[Z11, Z12], [Z21, Z22]] >= 0 has A = (Z11 + Z22)/2, B = (Z21 - Z12)/2,
    C-4), their stacked entries `vec`, the misfit t and, with a range of k, u = 1 / k^2."""

    free: np.ndarray  # indices of the free nodes
    scale_n: np.ndarray  # (free, 6, 6): X_n = scale_n * Y_n (elementwise)
    zs: list
    vec: Any
    t: Any
    u: Any | None

    def row(self, c_nodes: np.ndarray, unit: float) -> np.ndarray:
        """Coefficients on vec of Re sum C X (C per node, per Hz) in printed units."""
        c = c_nodes[self.free] * self.scale_n * unit
        g = np.zeros((len(self.free), 12, 12))
        g[:, :6, :6] = g[:, 6:, 6:] = 0.5 * c.real
        g[:, :6, 6:] = 0.5 * c.imag
        g[:, 6:, :6] = -0.5 * c.imag
        return np.concatenate([gi.flatten(order="F") for gi in g])


def _variables(cp, sup: Support, asymmetry_factor: float | tuple[float, float]) -> _Program:
    free = np.nonzero(sup.free)[0]
    if len(free) == 0:
        raise CalibrateError("support: no free node")
    widths = sup.widths_hz()
    d = np.array([RATE_SCALE_RAD_S] * 3 + [FORCE_SCALE_M_S2] * 3)
    scale_n = np.outer(d, d)[None] / widths[free][:, None, None]
    zs = [cp.Variable((12, 12), PSD=True) for _ in free]
    vec = cp.hstack([cp.vec(z, order="F") for z in zs])
    t = cp.Variable(nonneg=True)
    u = cp.Variable(nonneg=True) if isinstance(asymmetry_factor, tuple) else None
    return _Program(free, scale_n, zs, vec, t, u)


@dataclass
class _Rows:
    """The entries as rows of the program: linear ones (coefficients on vec, constant, target,
    tolerance, scale s_r, held hard, label), asymmetry ones (label, variance row, |printed|,
    tolerance, s_r, held hard), which entry each fitted row is, and the structurally zero labels."""

    lin: list[tuple[np.ndarray, float, float, float, float, bool, str]] = field(default_factory=list)
    asym: list[tuple[str, np.ndarray, float, float, float, bool]] = field(default_factory=list)
    entry_of: list[tuple[int, Entry, float, float]] = field(default_factory=list)
    structural: list[str] = field(default_factory=list)
    opposite: list[str] = field(default_factory=list)  # asymmetry entries of the sign the model cannot give
    opposite_excess: list[float] = field(default_factory=list)  # their least excess: the model row at best 0


def _entry_rows(
    problems: list[Problem], maps: list[NodeMap], prog: _Program, hard_set: set, include_structural: bool
) -> _Rows:
    rows = _Rows()
    for pi, (prob, nm) in enumerate(zip(problems, maps)):
        tag = "" if len(problems) == 1 else f"[{prob.table.name}] "
        for e in prob.table.entries:
            _add_entry(rows, pi, tag + e.label, e, nm, prog, hard_set, include_structural, prob.table.asymmetry_signed)
    return rows


def _add_entry(
    rows: _Rows,
    pi: int,
    label: str,
    e: Entry,
    nm: NodeMap,
    prog: _Program,
    hard_set: set,
    include_structural: bool,
    signed: bool = True,
) -> None:
    unit = BLOCK_SCALE[e.block]
    s_r = max(abs(e.value) if e.value is not None else e.tolerance, e.tolerance)
    target = 0.0 if e.value is None else e.value
    is_hard = e.label in hard_set or (e.block, e.mechanism) in hard_set or e.mechanism in hard_set
    if e.mechanism == ASYMMETRY:
        if e.block != "sensor" or e.axis not in nm.variance:
            raise CalibrateError(f"{label}: no asymmetry row on that axis")
        g = nm.asymmetry_gain[e.axis] * unit
        if g == 0:
            rows.structural.append(label)
            return
        # the model's row is sign(g) k sqrt(V): a signed entry is met by k sqrt(V) near sign(g) x printed
        mag = math.copysign(1.0, g) * target if signed else abs(target)
        rows.entry_of.append((pi, e, s_r, target))
        if mag < -e.tolerance:  # the opposite sign, beyond its precision: no environment gives it
            rows.opposite.append(label)
            rows.opposite_excess.append((abs(target) - e.tolerance) / s_r)
            return
        rows.asym.append((label, prog.row(nm.variance[e.axis], g * g), mag, e.tolerance, s_r, is_hard))
        return
    if e.key not in nm.coef:
        raise CalibrateError(f"{label}: the model has no such row")
    c_nodes, const = nm.coef[e.key], nm.const[e.key] * unit
    if not np.any(c_nodes[prog.free]) and abs(const - target) > e.tolerance:
        rows.structural.append(label)
        if not include_structural:
            return
    rows.lin.append((prog.row(c_nodes, unit), const, target, e.tolerance, s_r, is_hard, label))
    rows.entry_of.append((pi, e, s_r, target))


def _constraints(cp, prog: _Program, rows: _Rows, asymmetry_factor) -> tuple[list, list]:
    """The constraints of stage 1, and (labels, constraint, dual scale per element) for the certificate."""
    t = prog.t
    cons: list = []
    tagged: list[tuple[list[str], Any, np.ndarray]] = []
    if rows.lin:
        amat = np.array([r[0] for r in rows.lin])
        expr = amat @ prog.vec + np.array([r[1] for r in rows.lin])
        tgt, tol, sr = (np.array([r[i] for r in rows.lin]) for i in (2, 3, 4))
        soft = np.where([r[5] for r in rows.lin], 0.0, sr)
        labels = [r[6] for r in rows.lin]
        c_up = expr - tgt <= tol + t * soft
        c_dn = tgt - expr <= tol + t * soft
        cons += [c_up, c_dn]
        tagged += [(labels, c_up, soft), (labels, c_dn, soft)]
    for label, a_r, mag, tol_r, s_r, is_hard in rows.asym:
        c, tg = _asymmetry_constraints(cp, prog, a_r, mag, tol_r, 0.0 if is_hard else s_r, asymmetry_factor)
        cons += c
        tagged += [([label], con, scale) for con, scale in tg]
    if prog.u is not None:
        k_lo, k_hi = asymmetry_factor
        cons += [prog.u >= 1 / k_hi**2, prog.u <= 1 / k_lo**2]
    return cons, tagged


def _asymmetry_constraints(
    cp, prog: _Program, a_r: np.ndarray, mag: float, tol_r: float, sc: float, asymmetry_factor
) -> tuple[list, list]:
    """k sqrt(V) within [|printed| - tol, |printed| + tol] widened by t sc (sc 0 for an entry held
    hard): the constraints and the (constraint, dual scale) pairs of the soft ones."""
    t, u = prog.t, prog.u
    v_expr = a_r @ prog.vec  # V in (deg/hr)^2 at k = 1
    lo, hi = max(mag - tol_r, 0.0), mag + tol_r
    if u is not None:
        # k free: V within u [lo^2, hi^2]; a soft entry's misfit on the variance, linearised
        # at k = 1 (s_V = 2 |printed| s), which keeps the program convex
        sv = 2 * mag * sc
        c_lo, c_hi = v_expr >= lo * lo * u - t * sv, v_expr <= hi * hi * u + t * sv
        return [c_lo, c_hi], ([(c_lo, np.array([sv])), (c_hi, np.array([sv]))] if sv else [])
    k = float(asymmetry_factor)
    c_lo = cp.sqrt(v_expr) >= (lo - t * sc) / k
    c_hi = v_expr <= (hi * hi + 2 * hi * sc * t) / (k * k)  # tangent of (hi + s t)^2: conservative
    return [c_lo, c_hi], [(c_lo, np.array([sc / k])), (c_hi, np.array([2 * hi * sc / (k * k)]))]


def _plausible_levels(prog: _Program, sup: Support, top_rms: tuple[float, float]) -> list:
    """Each channel's variance within `top_rms` squared (by default the environment reader's own
    limits, so that what is fitted can be written and read): sum_n width_n X_n,aa."""
    widths = sup.widths_hz()
    top = [top_rms[0] ** 2] * 3 + [top_rms[1] ** 2] * 3
    out = []
    for a in range(6):
        c = np.zeros((len(widths), 6, 6), complex)
        c[:, a, a] = widths
        out.append(prog.row(c, 1.0) @ prog.vec <= top[a])
    return out


def _resisting(tagged: list[tuple[list[str], Any, np.ndarray]]) -> list[tuple[str, float]]:
    """The entries whose bounds bind, with their shares of the dual weight (largest first)."""
    resist: dict[str, float] = {}
    for labels, con, dual_scale in tagged:
        dv = con.dual_value
        if dv is None:
            continue
        lam = np.abs(np.atleast_1d(np.asarray(dv, float))) * np.broadcast_to(dual_scale, np.shape(np.atleast_1d(dv)))
        for lab, x_ in zip(labels, lam):
            if x_ > 1e-6:
                resist[lab] = resist.get(lab, 0.0) + float(x_)
    total = sum(resist.values()) or 1.0
    return sorted(((k_, w / total) for k_, w in resist.items()), key=lambda kw: -kw[1])


def _plausibility(prog: _Program, sup: Support, objective: str) -> Any:
    """Stage 2's objective: sum tr(W Y_n) with the objective's weights, or the extreme k."""
    if objective in ("k_low", "k_high"):
        u: Any = prog.u  # present: _check_options asks a range of k for these objectives
        return u if objective == "k_high" else -u  # the extreme k (u = 1 / k^2) at that misfit
    free = prog.free
    f_free = sup.nodes_hz[free]
    if objective == "power":
        wr = np.ones(len(free))
        wf = np.ones(len(free))
    elif objective == "harmonics":
        wr = np.where(sup.harmonic[free], 1.0, OFF_HARMONIC_PENALTY)
        wf = wr
    else:
        wr = (f_free / 10.0) ** 2
        wf = np.ones(len(free))
    tr = np.zeros((len(free), 6, 6))
    tr[:, [0, 1, 2], [0, 1, 2]] = wr[:, None]
    tr[:, [3, 4, 5], [3, 4, 5]] = wf[:, None]
    # the objective in Y: sum tr(W Y_n); row() takes C on X = scale Y, so divide the scale out
    full = np.zeros((len(sup.nodes_hz), 6, 6), complex)
    full[free] = tr / prog.scale_n
    return prog.row(full, 1.0) @ prog.vec


def _node_csds(prog: _Program, sup: Support) -> np.ndarray:
    """(n, 6, 6) the node CSDs X_n per Hz of the solution, zero at the nodes that are not free."""
    y_val = []
    for z in prog.zs:
        zv = np.asarray(z.value)
        y_val.append(0.5 * (zv[:6, :6] + zv[6:, 6:]) + 0.5j * (zv[6:, :6] - zv[:6, 6:]))
    # solver round-off: projected on Y, the unit-free matrix (rates over 0.01 rad/s, forces over
    # 1 m/s^2), and a channel at round-off level (1e-12 of the node's largest) made silent
    y = psd_projection(np.array(y_val))
    d = np.real(np.einsum("nii->ni", y))
    quiet = d <= 1e-12 * np.max(d, axis=1, keepdims=True)
    y = y * ~(quiet[:, :, None] | quiet[:, None, :])
    x = np.zeros((len(sup.nodes_hz), 6, 6), complex)
    x[prog.free] = y * prog.scale_n
    return x


def _fitted(
    problems: list[Problem], maps: list[NodeMap], entry_of: list[tuple[int, Entry, float, float]], x, k_val: float
) -> list[dict]:
    """Per fitted entry: its label, printed value, tolerance, the model's value and its excess."""
    fitted = []
    vals = [evaluate(nm, x) for nm in maps]
    for pi, e, s_r, target in entry_of:
        v = vals[pi][e.key] * BLOCK_SCALE[e.block] * (k_val if e.mechanism == ASYMMETRY else 1.0)
        ref = target
        if e.mechanism == ASYMMETRY and not problems[pi].table.asymmetry_signed:  # a table of magnitudes
            v, ref = abs(v), abs(target)
        fitted.append(
            {
                "entry": ("" if len(problems) == 1 else f"[{problems[pi].table.name}] ") + e.label,
                "printed": e.value,
                "tolerance": e.tolerance,
                "model": v,
                "excess_relative": max(abs(v - ref) - e.tolerance, 0.0) / s_r,
            }
        )
    return fitted


def _held_only(prob: Problem, hard_set: set) -> Problem:
    """The problem with only its entries held hard (a label, a mechanism or a (block, mechanism) pair)."""
    held = tuple(
        e
        for e in prob.table.entries
        if e.label in hard_set or (e.block, e.mechanism) in hard_set or e.mechanism in hard_set
    )
    return Problem(dataclasses.replace(prob.table, entries=held), prob.system)


def _suspects(problems: list[Problem]) -> list[str]:
    """The entries by printed value over tolerance, largest first: the likeliest to break a solver."""
    ent = [(abs(e.value or 0.0) / e.tolerance, e.label) for p in problems for e in p.table.entries]
    return [lab for _, lab in sorted(ent, reverse=True)]


class _Infeasible(Exception):
    """Stage 1 has no point: the entries held hard contradict each other."""


def _solve(prob, solver: str, labels: list[str]) -> tuple[str, str]:
    """Solve with `solver`, then FALLBACK_SOLVER if it fails; the status ('optimal', or
    'optimal_inaccurate': reported with the result) and the solver that gave it. Neither: a refusal naming `labels` (the
    entries likeliest to have broken the program)."""
    import warnings

    cp = _cvxpy()
    failed = []
    for name in dict.fromkeys((solver, FALLBACK_SOLVER)):  # the one asked for, then SCS (ships with cvxpy)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # an inaccurate solution is reported, not warned
                prob.solve(solver=name)
        except cp.error.SolverError as exc:
            failed.append(f"{name}: {str(exc).splitlines()[0]}")
            continue
        if prob.status in ("infeasible", "infeasible_inaccurate"):
            raise _Infeasible(prob.status)
        if prob.status in ("optimal", "optimal_inaccurate"):
            return str(prob.status), name
        failed.append(f"{name}: ended {prob.status}")
    raise CalibrateError(
        f"calibrate: no solver reached an answer ({'; '.join(failed)}). The program is badly scaled by the "
        f"entries {', '.join(labels[:3]) or '(none)'} (largest printed value over its tolerance): check them, or "
        "leave them out"
    )

"""Environments identified from a table of system errors: the inverse of tdfg.sepp as a convex program.

Every row of the SEPP table (tdfg.sepp) but the torquer asymmetry is linear in the one-sided 6 x 6
cross-spectral density S(w): a sensor-level rectification <a b> = integral Re(h_a S h_b^H) dw
(tdfg.errormodel), a coning or sculling integral of Im(Q S Q^H) / w (Sy-2, Sy-4). The asymmetry is
(a/2) <|M|> / H_c with <|M|> = sqrt(2/pi) sigma_M for a Gaussian torque, and the torque variance
sigma_M^2 is itself linear in S. So "which environment gives this table?" is a semidefinite
program over S at the frequencies of a support: S_n Hermitian positive semidefinite at each node,
every printed entry matched within its precision (docs/system.md, "Table 5.2-2 as an inverse
problem", C-1 ... C-4).

The linear map is built from the project's own transfers, not re-derived: the sensor rows run the
error model's mechanisms (tdfg.errormodel.MECHANISMS) with a Context whose mean product returns the
linear functional instead of a number (C-1); the system rows use tdfg.sepp's transfers
(vehicle_transfers, coning_error_ratio) with the coning and sculling integrals written as
functionals (C-2). `apply_map` on an environment's tabulated spectrum reproduces sepp.predict on
the same grid (tested to 1e-12 relative).

The support is a set of frequency nodes of a piecewise-linear CSD (the project's CSV table,
tdfg.environment.read_csd_csv): the prediction from a table is the trapezoid rule on the table's
rows with each segment subdivided (Environment.grid_hz), so the map onto the nodes is exact for the environment
file written (C-3). cvxpy and its conic solvers are an optional extra (``pip install
'tdfg[calibrate]'``), imported only by `calibrate`.
"""

from __future__ import annotations

import csv
import io
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel, files, sepp, strapdown
from tdfg.errors import TdfgError, TdfgValueError
from tdfg.units import DEG_HR_PER_RAD_S, STANDARD_GRAVITY_M_S2, UG_PER_M_S2


class CalibrateError(TdfgValueError):
    """An invalid error table, support or option; the message names the key."""


BLOCKS = ("sensor", "system", "accel")
BLOCK_UNITS = {"sensor": "deg/hr", "system": "deg/hr", "accel": "ug"}
BLOCK_SCALE = {"sensor": DEG_HR_PER_RAD_S, "system": DEG_HR_PER_RAD_S, "accel": UG_PER_M_S2}
ASYMMETRY = "torquer_asymmetry"
#: sensor mechanisms that are linear in S (spin_load needs a mean rate and is zero here)
SENSOR_LINEAR = (
    "anisoinertia",
    "cross_coupling",
    "misalignment",
    "acceleration_sensitivity",
    "mass_unbalance",
    "compliance",
    "detuning",
)
DASHES = ("-", "—", "–")


# --------------------------------------------------------------------------- linear functionals


class Lin:
    """const + sum_g Re(sum_ab M[g, a, b] S[g, a, b]): an affine functional of a tabulated CSD S
    (vehicle axes, per rad/s) on the grid; closed under + and scalar *, so that the error model's
    mechanisms can be run on it unchanged (C-1)."""

    __array_ufunc__ = None  # numpy scalars defer to the reflected operators below

    def __init__(self, const: float, m: np.ndarray):
        self.const, self.m = float(const), m

    def __add__(self, o):
        if isinstance(o, Lin):
            return Lin(self.const + o.const, self.m + o.m)
        return Lin(self.const + float(o), self.m)

    __radd__ = __add__

    def __neg__(self):
        return Lin(-self.const, -self.m)

    def __sub__(self, o):
        return self + (-o)

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, k):
        if isinstance(k, Lin):
            raise TypeError("Lin * Lin: the mechanism is not linear in S")
        k = float(k)
        return Lin(self.const * k, self.m * k)

    __rmul__ = __mul__

    def __truediv__(self, k):
        return self * (1.0 / float(k))

    def value(self, spectra: np.ndarray) -> float:
        return self.const + float(np.real(np.sum(self.m * spectra)))


def _outer(ha: np.ndarray, hb: np.ndarray, wt: np.ndarray) -> np.ndarray:
    """M with Re sum M S = sum_g wt_g Re(h_a S h_b^H): M_gab = wt_g h_a,a conj(h_b,b)."""
    return wt[:, None, None] * ha[:, :, None] * np.conj(hb)[:, None, :]


def _sensor_functionals(system: sepp.System, grid: np.ndarray, wt: np.ndarray) -> tuple[dict, dict]:
    """({mechanism: [Lin x 3]} vehicle axes, rad/s; {axis: Lin} the torque variance behind each
    vehicle axis's asymmetry row, N^2 m^2)."""
    rows: dict[str, list] = {m: [Lin(0.0, np.zeros((len(grid), 6, 6), complex))] * 3 for m in SENSOR_LINEAR}
    variance: dict[int, Lin] = {}
    g_v = np.asarray(system.gravity_m_s2, float)
    for mg in system.gyros:
        r = mg.matrix()
        t6 = sepp.motion_rotation(r)  # vehicle -> case motion: rows h_case T6 act on vehicle S
        ctx = errormodel.Context(mg.gyro, mg.loop, None, None, None, tuple(r.T @ g_v))

        def mean(a, b, ctx=ctx, t6=t6):
            const = errormodel.mean_product(a, b, ctx.comps)
            ha = np.broadcast_to(a(grid), (len(grid), 6)) @ t6
            hb = np.broadcast_to(b(grid), (len(grid), 6)) @ t6
            return Lin(const, _outer(ha, hb, wt))

        ctx.mean = mean  # type: ignore[method-assign]
        for name in SENSOR_LINEAR:
            term = errormodel.MECHANISMS[name](ctx)
            for ax in mg.supplies:
                c, sign = mg.case_axis(ax)
                d = term.drift_rad_s[c]
                rows[name] = list(rows[name])
                rows[name][ax] = (d if isinstance(d, Lin) else Lin(float(d), rows[name][ax].m * 0)) * sign
        sg = ctx.sg
        for ax in mg.supplies:
            c, _ = mg.case_axis(ax)
            k = 1 if c == 0 else 0  # drift_x = -(a/2)<|M_y|>/H_c, drift_y = (a/2)<|M_x|>/H_c
            row = lambda w, k=k, sg=sg: sg.torque(w)[..., k, :]
            dc = float(sum(np.real(row(0.0) @ cp.phasor) for cp in ctx.comps if cp.frequency_rad_s == 0))
            if abs(dc) > 0:
                raise CalibrateError(
                    f"system: gyro {mg.gyro.name} has a constant torque {dc:g} N m at rest (mass unbalance under "
                    "gravity): the asymmetry row is then not a function of the torque variance alone"
                )
            v = mean(row, row)
            variance[ax] = Lin(0.0, v.m)
    return rows, variance


def _coning_functionals(q: np.ndarray, w: np.ndarray, wt: np.ndarray, ratio=None) -> list[Lin]:
    """coning_rate as functionals: component k = sum_g f_g Im(Q S Q^H)_ij, Im z = Re(-i z) (Sy-2)."""
    f = wt / w if ratio is None else wt * ratio / w
    out = []
    for i, j, _ in sepp.CYCLIC:
        m = -1j * f[:, None, None] * q[:, i, :, None] * np.conj(q[:, j, None, :])
        out.append(Lin(0.0, m))
    return out


def _sculling_functionals(q: np.ndarray, w: np.ndarray, wt: np.ndarray, ratio=None) -> list[Lin]:
    """sculling_rate as functionals: <phi_i f_j> = sum_g f_g Im((Q S)_i,3+j) (Sy-4)."""
    f = wt / w if ratio is None else wt * ratio / w
    n = len(w)

    def pf(i, j):
        m = np.zeros((n, 6, 6), complex)
        m[:, :, 3 + j] = -1j * f[:, None] * q[:, i, :]
        return m

    return [Lin(0.0, pf(i, j) - pf(j, i)) for i, j, _ in sepp.CYCLIC]


def _sub(a: list[Lin], b: list[Lin]) -> list[Lin]:
    return [x - y for x, y in zip(a, b)]


def _system_functionals(system: sepp.System, grid: np.ndarray, wt: np.ndarray) -> tuple[dict, dict]:
    """As sepp.system_level, row for row, with the integrals as functionals (C-2)."""
    w = grid
    tr = sepp.vehicle_transfers(system, w)
    truth = np.zeros((len(w), 3, 6), complex)
    truth[:, :, :3] = np.eye(3)
    rate = tr["rate"]
    c_rate, s_rate = _coning_functionals(rate, w, wt), _sculling_functionals(rate, w, wt)
    att = {"undetected_coning": _sub(c_rate, _coning_functionals(truth, w, wt))}
    acc = {"undetected_sculling": _sub(s_rate, _sculling_functionals(truth, w, wt))}
    total = rate.copy()
    for key in sepp.LINEAR_MECHANISMS:
        if not np.any(tr[key]):
            continue
        q = rate + tr[key]
        att[key] = _sub(_coning_functionals(q, w, wt), c_rate)
        acc[key] = _sub(_sculling_functionals(q, w, wt), s_rate)
        total = total + tr[key]
    cp = system.computer
    r = strapdown.coning_error_ratio(w, cp.sub_interval_s, cp.samples)
    att["algorithm"] = _coning_functionals(total, w, wt, r)
    acc["algorithm"] = _sculling_functionals(total, w, wt, r)
    return att, acc


@dataclass(frozen=True)
class GridMap:
    """The SEPP rows as affine functionals of a CSD tabulated on grid_rad_s (per rad/s, vehicle
    axes), in SI: keys (block, mechanism, axis); `variance` the torque variance behind each vehicle
    axis's asymmetry entry, and `asymmetry_gain` (a/2) sqrt(2/pi) / H_c per axis, so that the
    project's asymmetry drift is gain x sqrt(variance) (rad/s)."""

    grid_rad_s: np.ndarray
    rows: dict[tuple[str, str, int], Lin]
    variance: dict[int, Lin]
    asymmetry_gain: dict[int, float]


def grid_map(system: sepp.System, grid_rad_s: np.ndarray) -> GridMap:
    """The linear map of every SEPP row on a grid with the trapezoid weights sepp.predict uses."""
    grid = np.asarray(grid_rad_s, float)
    if np.any(grid <= 0):
        raise CalibrateError("grid_rad_s: frequencies must be positive (the coning integrals divide by w)")
    wt = env_mod.trapezoid_weights(grid)
    sens, var = _sensor_functionals(system, grid, wt)
    att, acc = _system_functionals(system, grid, wt)
    rows: dict[tuple[str, str, int], Lin] = {}
    for block, table in (("sensor", sens), ("system", att), ("accel", acc)):
        for mech, lins in table.items():
            for ax in range(3):
                rows[(block, sepp.SENSOR_NAMES.get(mech, mech) if block == "sensor" else mech, ax)] = lins[ax]
    gain = {}
    for mg in system.gyros:
        hc = errormodel.Signals(mg.gyro, mg.loop).hc_nominal
        for ax in mg.supplies:
            gain[ax] = 0.5 * mg.loop.scale_factor_asymmetry * math.sqrt(2 / math.pi) / hc
    return GridMap(grid, rows, var, gain)


def apply_map(gm: GridMap, spectra: np.ndarray) -> dict[tuple[str, str, int], float]:
    """Every row's value (SI) for a CSD tabulated on the map's grid; the asymmetry rows as the
    project computes them (magnitude, the sign of tdfg.errormodel.torquer_asymmetry)."""
    s = np.asarray(spectra, complex)
    out = {k: lin.value(s) for k, lin in gm.rows.items()}
    for ax, lin in gm.variance.items():
        out[("sensor", ASYMMETRY, ax)] = gm.asymmetry_gain[ax] * math.sqrt(max(lin.value(s), 0.0))
    return out


# --------------------------------------------------------------------------- the table


@dataclass(frozen=True)
class Entry:
    """One printed entry: value None for a dash (|x| < tolerance), tolerance the half-width of the
    last printed digit (or a stated uncertainty), in the block's printed unit."""

    block: str
    mechanism: str
    axis: int
    value: float | None
    tolerance: float

    @property
    def key(self) -> tuple[str, str, int]:
        return (self.block, self.mechanism, self.axis)

    @property
    def label(self) -> str:
        return f"{self.block}.{self.mechanism}.{'xyz'[self.axis]}"


@dataclass(frozen=True)
class ErrorTable:
    name: str
    entries: tuple[Entry, ...]
    source: str = ""

    def get(self, block: str, mechanism: str, axis: int) -> Entry | None:
        for e in self.entries:
            if e.key == (block, mechanism, axis):
                return e
        return None

    def flipped(
        self, blocks: tuple[str, ...] = BLOCKS, axes: tuple[int, ...] = (0, 1, 2), name: str = ""
    ) -> ErrorTable:
        """The table with the signs of the entries in `blocks` on `axes` reversed (a sign convention);
        the asymmetry entries, magnitudes, are kept."""
        out = []
        for e in self.entries:
            flip = e.block in blocks and e.axis in axes and e.mechanism != ASYMMETRY and e.value is not None
            out.append(Entry(e.block, e.mechanism, e.axis, -e.value if flip else e.value, e.tolerance))  # type: ignore[operator]
        return ErrorTable(name or self.name, tuple(out), self.source)

    def tightened(self, factor: float) -> ErrorTable:
        """Every tolerance times factor (a fit that rounds to the printed digits: factor 0.5)."""
        es = (Entry(e.block, e.mechanism, e.axis, e.value, e.tolerance * factor) for e in self.entries)
        return ErrorTable(self.name, tuple(es), self.source)


_MECHS = {
    "sensor": tuple(sepp.SENSOR_NAMES.values()),
    "system": ("undetected_coning", "algorithm") + sepp.LINEAR_MECHANISMS,
    "accel": ("undetected_sculling", "algorithm") + sepp.LINEAR_MECHANISMS,
}


def _cell(key: str, v: Any, default_tol: float | None, dash: float) -> tuple[float | None, float]:
    """(value, tolerance) of a printed cell: a dash; a string with its printed digits (tolerance
    half a unit of the last digit); a number with the block's precision."""
    if isinstance(v, str):
        s = v.strip()
        if s in DASHES:
            return None, dash
        try:
            x = float(s)
        except ValueError:
            raise CalibrateError(f"{key}: {v!r} is neither a number nor a dash") from None
        if not math.isfinite(x):
            raise CalibrateError(f"{key}: must be finite, got {v!r}")
        mant = s.lower().split("e")[0]
        decimals = len(mant.split(".")[1]) if "." in mant else 0
        exp = int(s.lower().split("e")[1]) if "e" in s.lower() else 0
        tol = 0.5 * 10.0 ** (exp - decimals) if default_tol is None else default_tol
        return x, tol
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise CalibrateError(f"{key}: expected a number, a printed string such as '0.065', or '-', got {v!r}")
    if default_tol is None:
        raise CalibrateError(f"{key}: a bare number needs [precision] for its block (or write it as a string)")
    return float(v), default_tol


def _positive(key: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
        raise CalibrateError(f"{key}: expected a positive number, got {v!r}")
    return float(v)


DEFAULT_DASH = {"sensor": 0.0005, "system": 0.0005, "accel": 0.005}


def table_from_dict(data: dict[str, Any], source: str = "") -> ErrorTable:
    """A table from a parsed TOML document (docs/system.md, C-4): name, optional [precision] and
    [dash] per block, and [sensor], [system], [accel] tables of mechanism = [x, y, z]."""
    allowed = {"name", "description", "precision", "dash", *BLOCKS}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise CalibrateError(f"{unknown[0]}: unknown key (expected {', '.join(sorted(allowed))})")
    name = data.get("name", "table")
    if not isinstance(name, str) or not name:
        raise CalibrateError("name: expected a non-empty string")
    prec, dash = data.get("precision", {}), data.get("dash", {})
    for k, t in (("precision", prec), ("dash", dash)):
        if not isinstance(t, dict) or set(t) - set(BLOCKS):
            raise CalibrateError(f"{k}: expected a table with keys among {', '.join(BLOCKS)}")
    entries = []
    for block in BLOCKS:
        rows = data.get(block, {})
        if not isinstance(rows, dict):
            raise CalibrateError(f"{block}: expected a table of mechanism = [x, y, z]")
        tol = _positive(f"precision.{block}", prec[block]) if block in prec else None
        dsh = _positive(f"dash.{block}", dash[block]) if block in dash else DEFAULT_DASH[block]
        for mech, vals in rows.items():
            key = f"{block}.{mech}"
            if mech not in _MECHS[block]:
                raise CalibrateError(f"{key}: unknown mechanism (known: {', '.join(_MECHS[block])})")
            if not isinstance(vals, list) or len(vals) != 3:
                raise CalibrateError(f"{key}: expected [x, y, z], got {vals!r}")
            for ax, v in enumerate(vals):
                x, t = _cell(f"{key}[{ax}]", v, tol, dsh)
                entries.append(Entry(block, mech, ax, x, t))
    if not entries:
        raise CalibrateError("table: no entries in [sensor], [system] or [accel]")
    return ErrorTable(name, tuple(entries), source)


def read_table_csv(text: str, source: str = "") -> ErrorTable:
    """CSV: block, mechanism, axis (x, y, z), value (a printed number or a dash) and optionally
    precision (the half-width; default half a unit of the last printed digit, or the dash bound)."""
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    if not rows or [h.strip() for h in rows[0][:4]] != ["block", "mechanism", "axis", "value"]:
        raise CalibrateError(f"{source}: the header must be block,mechanism,axis,value[,precision]")
    has_p = len(rows[0]) > 4 and rows[0][4].strip() == "precision"
    entries = []
    for i, r in enumerate(rows[1:], start=2):
        if len(r) < 4:
            raise CalibrateError(f"{source}: row {i}: expected at least 4 cells")
        block, mech, axis = r[0].strip(), r[1].strip(), r[2].strip()
        key = f"{source}: row {i}: {block}.{mech}.{axis}"
        if block not in BLOCKS:
            raise CalibrateError(f"{key}: block must be one of {', '.join(BLOCKS)}")
        if mech not in _MECHS[block]:
            raise CalibrateError(f"{key}: unknown mechanism (known: {', '.join(_MECHS[block])})")
        if axis not in ("x", "y", "z"):
            raise CalibrateError(f"{key}: axis must be x, y or z")
        tol = None
        if has_p and len(r) > 4 and r[4].strip():
            try:
                tol = _positive(f"{key}: precision", float(r[4]))
            except ValueError:
                raise CalibrateError(f"{key}: precision {r[4]!r} is not a number") from None
        x, t = _cell(key, r[3], tol, tol or DEFAULT_DASH[block])
        entries.append(Entry(block, mech, "xyz".index(axis), x, t))
    if not entries:
        raise CalibrateError(f"{source}: no entries")
    return ErrorTable(Path(source).stem or "table", tuple(entries), source)


def load_table(spec: str | Path) -> ErrorTable:
    """An error table from a TOML or CSV file, or a preset name (report_5_2_2, report_5_2_3)."""
    p = Path(spec)
    if isinstance(spec, str) and spec in TABLE_PRESETS:
        return table_from_dict(tomllib.loads(TABLE_PRESETS[spec]), source=f"preset:{spec}")
    files.check_input(p, "table", CalibrateError)  # a FIFO would block the read
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CalibrateError(f"table: cannot read {str(p)!r}: {exc}") from None
    if p.suffix.lower() == ".csv":
        return read_table_csv(text, str(p))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CalibrateError(f"table: {p}: not valid TOML: {exc}") from None
    return table_from_dict(data, source=str(p))


#: The report's tables as printed (docs/system.md, "The report's tables"): strings keep the printed
#: digits, from which each entry's precision follows.
TABLE_PRESETS = {
    "report_5_2_2": """
name = "report_5_2_2"
description = "Table 5.2-2: SDG-1, 25 Hz rebalance loop, CH-46C, perfect accelerometers"
[sensor]
anisoinertia = ["-0.001", "0.009", "-0.003"]
cross_coupling = ["-0.011", "0.091", "0.081"]
angular_acceleration_sensitivity = ["-", "0.001", "0.001"]
torquer_asymmetry = ["0.065", "0.061", "0.035"]
[system]
angular_acceleration_sensitivity = ["0.075", "0.003", "0.201"]
undetected_coning = ["0.042", "-0.115", "0.310"]
[accel]
angular_acceleration_sensitivity = ["0.28", "0.40", "-0.11"]
undetected_sculling = ["-15.5", "2.8", "8.1"]
""",
    "report_5_2_3": """
name = "report_5_2_3"
description = "Table 5.2-3: SDG-1, rebalance loop of about 50 Hz, CH-46C, perfect accelerometers"
[sensor]
anisoinertia = ["-0.001", "0.009", "-0.003"]
cross_coupling = ["-0.001", "-", "-0.001"]
angular_acceleration_sensitivity = ["-", "-", "-"]
torquer_asymmetry = ["0.074", "0.069", "0.013"]
[system]
angular_acceleration_sensitivity = ["-0.067", "0.002", "0.168"]
undetected_coning = ["-", "-", "-"]
[accel]
angular_acceleration_sensitivity = ["0.33", "0.24", "-0.11"]
undetected_sculling = ["-2.3", "-3", "2.4"]
""",
}


def table_of(values: dict[tuple[str, str, int], float], template: ErrorTable, name: str = "generated") -> ErrorTable:
    """A table in `template`'s layout printed from values (SI, apply_map's): each entry rounded to
    its template precision, a dash below the dash bound: what a report would print."""
    out = []
    for e in template.entries:
        v = values[e.key] * BLOCK_SCALE[e.block]
        step = 2 * e.tolerance
        if e.value is None:
            step = 2 * DEFAULT_DASH[e.block]
        printed = round(v / step) * step
        if abs(v) < step / 2:
            out.append(Entry(e.block, e.mechanism, e.axis, None, step / 2))
        else:
            out.append(Entry(e.block, e.mechanism, e.axis, printed, step / 2))
    return ErrorTable(name, tuple(out), "generated")


# --------------------------------------------------------------------------- the support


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
    out = {k: nm.const[k] + float(np.real(np.sum(c * x_nodes))) for k, c in nm.coef.items()}
    for ax, c in nm.variance.items():
        out[("sensor", ASYMMETRY, ax)] = nm.asymmetry_gain[ax] * math.sqrt(max(float(np.real(np.sum(c * x_nodes))), 0))
    return out


# --------------------------------------------------------------------------- the convex program

#: reference scales of the plausibility objective: power is sum of variance / scale^2 (C-4)
RATE_SCALE_RAD_S = 0.01
FORCE_SCALE_M_S2 = 1.0
OBJECTIVES = ("power", "harmonics", "acceleration", "k_low", "k_high")
OFF_HARMONIC_PENALTY = 10.0


@dataclass(frozen=True)
class Problem:
    """One table with the system (loops, mounting) that printed it."""

    table: ErrorTable
    system: sepp.System


@dataclass
class Result:
    """What calibrate found. feasible: every entry within its tolerance (misfit 0); misfit: the
    smallest achievable largest excess |model - printed| - tolerance, relative to |printed| (to the
    dash bound for a dash); resisting: the entries whose constraints bind at that optimum with
    their dual weights (the certificate: they sum to 1, and no environment on the support does
    better than `misfit`); fitted: per entry (label, printed, model, excess relative)."""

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

    def environment(self, name: str = "calibrated") -> env_mod.Environment:
        return env_mod.from_csd(self.nodes_hz, self.csd_hz, name=name)

    def as_dict(self) -> dict:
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


def _psd_project(x: np.ndarray) -> np.ndarray:
    """Hermitian part with eigenvalues below zero set to zero (solver round-off)."""
    h = 0.5 * (x + np.conj(np.swapaxes(x, -1, -2)))
    lam, v = np.linalg.eigh(h)
    lam = np.maximum(lam, 0.0)
    out = np.einsum("...ij,...j,...kj->...ik", v, lam, np.conj(v))
    out = 0.5 * (out + np.conj(np.swapaxes(out, -1, -2)))  # exactly Hermitian
    return out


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


def calibrate(
    problems: list[Problem],
    sup: Support,
    *,
    objective: str = "power",
    asymmetry_factor: float | tuple[float, float] = 1.0,
    include_structural: bool = False,
    hard: tuple[str, ...] = (ASYMMETRY,),
    solver: str = "CLARABEL",
    name: str = "calibrated",
) -> Result:
    """The environment on `sup` that reproduces every table of `problems` (one environment, each
    table with its own system), as a semidefinite program (C-4).

    Stage 1 minimises t subject to |model_r - printed_r| <= tol_r + t s_r for every linear entry
    (s_r = |printed_r|, or the dash bound) and k sqrt(V_r) within the same band for each asymmetry
    entry (V_r its torque variance in drift units, k = asymmetry_factor: the model's asymmetry over
    the project's (a/2) sqrt(2/pi) sigma_M / H_c; a (lo, hi) pair leaves k free in it, the
    asymmetry entries then held within their tolerance); S_n = D Y_n D / width_n, Y_n >= 0.
    Entries named in `hard` (a label such as 'sensor.cross_coupling.x', a mechanism, or a
    (block, mechanism) pair; default the asymmetry, the table's level anchor: without it a zero
    environment bounds t by 1) are held within their tolerance.
    t* = 0: feasible. Stage 2 minimises the plausibility objective at t <= t* (1 + 1e-4) + 1e-7:
    `power` sum tr Y_n (variances over RATE_SCALE^2 and FORCE_SCALE^2), `harmonics` the same
    with the power off the line nodes counted OFF_HARMONIC_PENALTY times, `acceleration` the rate
    block weighted by (w / 2 pi 10 Hz)^2 (angular acceleration) and the forces as in `power`;
    `k_low` / `k_high` (with a range of asymmetry_factor) the least / largest k at that misfit."""
    cp = _cvxpy()
    if objective not in OBJECTIVES:
        raise CalibrateError(f"objective: one of {', '.join(OBJECTIVES)}, got {objective!r}")
    if isinstance(asymmetry_factor, tuple):
        k_lo, k_hi = asymmetry_factor
        if not (0 < k_lo < k_hi and math.isfinite(k_hi)):
            raise CalibrateError(f"asymmetry_factor: a range (lo, hi) with 0 < lo < hi, got {asymmetry_factor!r}")
    elif not (isinstance(asymmetry_factor, (int, float)) and math.isfinite(asymmetry_factor) and asymmetry_factor > 0):
        raise CalibrateError(f"asymmetry_factor: a positive number or a (lo, hi) range, got {asymmetry_factor!r}")
    free = np.nonzero(sup.free)[0]
    if len(free) == 0:
        raise CalibrateError("support: no free node")
    hard_set = set(hard)
    widths = sup.widths_hz()
    d = np.array([RATE_SCALE_RAD_S] * 3 + [FORCE_SCALE_M_S2] * 3)
    scale_n = np.outer(d, d)[None] / widths[free][:, None, None]  # X_n = scale_n * Y_n (elementwise)
    # Y_n = A + iB Hermitian >= 0 iff some real Z_n = [[Z11, Z12], [Z21, Z22]] >= 0 has
    # A = (Z11 + Z22)/2, B = (Z21 - Z12)/2 (C-4): one real PSD variable per node
    zs = [cp.Variable((12, 12), PSD=True) for _ in free]
    vec = cp.hstack([cp.vec(z, order="F") for z in zs])

    def row(c_nodes: np.ndarray, unit: float) -> np.ndarray:
        """Coefficients on vec of Re sum C X (C per node, per Hz) in printed units."""
        c = c_nodes[free] * scale_n * unit
        g = np.zeros((len(free), 12, 12))
        g[:, :6, :6] = g[:, 6:, 6:] = 0.5 * c.real
        g[:, :6, 6:] = 0.5 * c.imag
        g[:, 6:, :6] = -0.5 * c.imag
        return np.concatenate([gi.flatten(order="F") for gi in g])

    t = cp.Variable(nonneg=True)
    u = cp.Variable(nonneg=True) if isinstance(asymmetry_factor, tuple) else None  # 1 / k^2
    cons: list = []
    lin_rows, lin_const, lin_target, lin_tol, lin_s, lin_hard, lin_labels = [], [], [], [], [], [], []
    asym: list[tuple[str, np.ndarray, float, float, float, bool]] = []
    entry_of: list[tuple[int, Entry, float, float]] = []
    structural: list[str] = []
    maps = [node_map(p.system, sup) for p in problems]  # each rebuilds the error model on the grid: once
    for pi, (prob, nm) in enumerate(zip(problems, maps)):
        tag = "" if len(problems) == 1 else f"[{prob.table.name}] "
        for e in prob.table.entries:
            label = tag + e.label
            unit = BLOCK_SCALE[e.block]
            s_r = max(abs(e.value) if e.value is not None else e.tolerance, e.tolerance)
            target = 0.0 if e.value is None else e.value
            is_hard = e.label in hard_set or (e.block, e.mechanism) in hard_set or e.mechanism in hard_set
            if e.mechanism == ASYMMETRY:
                if e.block != "sensor" or e.axis not in nm.variance:
                    raise CalibrateError(f"{label}: no asymmetry row on that axis")
                g = nm.asymmetry_gain[e.axis] * unit
                if g == 0:
                    structural.append(label)
                    continue
                asym.append((label, row(nm.variance[e.axis], g * g), abs(target), e.tolerance, s_r, is_hard))
                entry_of.append((pi, e, s_r, target))
                continue
            if e.key not in nm.coef:
                raise CalibrateError(f"{label}: the model has no such row")
            c_nodes, const = nm.coef[e.key], nm.const[e.key] * unit
            if not np.any(c_nodes[free]) and abs(const - target) > e.tolerance:
                structural.append(label)
                if not include_structural:
                    continue
            lin_rows.append(row(c_nodes, unit))
            lin_const.append(const)
            lin_target.append(target)
            lin_tol.append(e.tolerance)
            lin_s.append(s_r)
            lin_hard.append(is_hard)
            lin_labels.append(label)
            entry_of.append((pi, e, s_r, target))
    tagged: list[tuple[list[str], Any, np.ndarray]] = []  # (labels, constraint, dual scale per element)
    if lin_rows:
        amat = np.array(lin_rows)
        expr = amat @ vec + np.array(lin_const)
        tgt, tol, sr = np.array(lin_target), np.array(lin_tol), np.array(lin_s)
        soft = np.where(lin_hard, 0.0, sr)
        c_up = expr - tgt <= tol + t * soft
        c_dn = tgt - expr <= tol + t * soft
        cons += [c_up, c_dn]
        tagged += [(lin_labels, c_up, soft), (lin_labels, c_dn, soft)]
    for label, a_r, mag, tol_r, s_r, is_hard in asym:
        v_expr = a_r @ vec  # V in (deg/hr)^2 at k = 1
        lo, hi = max(mag - tol_r, 0.0), mag + tol_r
        if u is not None:
            # k free: V within u [lo^2, hi^2]; a soft entry's misfit on the variance, linearised
            # at k = 1 (s_V = 2 |printed| s), which keeps the program convex
            sv = 0.0 if is_hard else 2 * mag * s_r
            c_lo, c_hi = v_expr >= lo * lo * u - t * sv, v_expr <= hi * hi * u + t * sv
            cons += [c_lo, c_hi]
            if sv:
                tagged += [([label], c_lo, np.array([sv])), ([label], c_hi, np.array([sv]))]
            continue
        k = float(asymmetry_factor)  # type: ignore[arg-type]
        sc = 0.0 if is_hard else s_r
        c_lo = cp.sqrt(v_expr) >= (lo - t * sc) / k
        c_hi = v_expr <= (hi * hi + 2 * hi * sc * t) / (k * k)  # tangent of (hi + s t)^2: conservative
        cons += [c_lo, c_hi]
        tagged += [([label], c_lo, np.array([sc / k])), ([label], c_hi, np.array([2 * hi * sc / (k * k)]))]
    if u is not None:
        k_lo, k_hi = asymmetry_factor  # type: ignore[misc]
        cons += [u >= 1 / k_hi**2, u <= 1 / k_lo**2]
    stage1 = cp.Problem(cp.Minimize(t), cons)
    try:
        status = _solve(stage1, solver)
    except _Infeasible:
        if not hard:
            raise TdfgError("calibrate: the solver found no point at all (no entry is held hard)") from None
        # the entries held hard cannot be met together: the same program with every entry soft
        res = calibrate(
            problems,
            sup,
            objective=objective,
            asymmetry_factor=asymmetry_factor,
            include_structural=include_structural,
            hard=(),
            solver=solver,
            name=name,
        )
        res.hard_met = False
        return res
    t_star = float(t.value)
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
    resisting = sorted(((k_, w / total) for k_, w in resist.items()), key=lambda kw: -kw[1])
    # stage 2: the plausible environment at that misfit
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
    full[free] = tr / scale_n
    obj = row(full, 1.0) @ vec
    if objective in ("k_low", "k_high"):
        if u is None:
            raise CalibrateError(f"objective {objective}: needs a range of asymmetry_factor")
        obj = u if objective == "k_high" else -u  # the extreme k (u = 1 / k^2) at that misfit
    slack = 1e-4 * t_star + 1e-7
    stage2 = cp.Problem(cp.Minimize(obj), cons + [t <= t_star + slack])
    status2 = _solve(stage2, solver)
    y_val = []
    for z in zs:
        zv = np.asarray(z.value)
        y_val.append(0.5 * (zv[:6, :6] + zv[6:, 6:]) + 0.5j * (zv[6:, :6] - zv[:6, 6:]))
    x = np.zeros((len(sup.nodes_hz), 6, 6), complex)
    x[free] = _psd_project(np.array(y_val) * scale_n)
    k_val = float(asymmetry_factor) if u is None else 1 / math.sqrt(max(float(u.value), 1e-300))  # type: ignore[arg-type]
    fitted = []
    vals = [evaluate(nm, x) for nm in maps]
    for pi, e, s_r, target in entry_of:
        v = vals[pi][e.key] * BLOCK_SCALE[e.block] * (k_val if e.mechanism == ASYMMETRY else 1.0)
        ref = abs(target) if e.mechanism == ASYMMETRY else target
        fitted.append(
            {
                "entry": ("" if len(problems) == 1 else f"[{problems[pi].table.name}] ") + e.label,
                "printed": e.value,
                "tolerance": e.tolerance,
                "model": v,
                "excess_relative": max(abs(v - ref) - e.tolerance, 0.0) / s_r,
            }
        )
    return Result(
        feasible=t_star <= 1e-6,
        misfit=t_star,
        resisting=resisting if t_star > 1e-6 else [],
        fitted=fitted,
        structural=structural,
        nodes_hz=sup.nodes_hz.copy(),
        csd_hz=x,
        asymmetry_factor=k_val,
        objective=objective,
        objective_value=float(stage2.value),
        solver=solver,
        support=sup.describe(),
        levels=levels(sup.nodes_hz, x, sup.harmonic),
        status=(status, status2),
    )


class _Infeasible(Exception):
    """Stage 1 has no point: the entries held hard contradict each other."""


def _solve(prob, solver: str) -> str:
    """Solve; the status ('optimal', or 'optimal_inaccurate': reported with the result)."""
    import warnings

    cp = _cvxpy()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # an inaccurate solution is reported, not warned
            prob.solve(solver=solver)
    except cp.error.SolverError as exc:
        raise TdfgError(f"calibrate: the solver {solver} failed: {exc}") from None
    if prob.status in ("infeasible", "infeasible_inaccurate"):
        raise _Infeasible(prob.status)
    if prob.status not in ("optimal", "optimal_inaccurate"):
        raise TdfgError(f"calibrate: the solver {solver} ended {prob.status}")
    return str(prob.status)


# --------------------------------------------------------------------------- output


CSV_PAIRS = env_mod.CSV_PAIRS
csd_csv_text = env_mod.csd_csv_text  # the project's CSD table, beside read_csd_csv


def write_environment(path: str | Path, result: Result, comment: str = "") -> Path:
    """The fitted environment as a CSD CSV table, written atomically (tdfg.files)."""
    return files.write_text(path, csd_csv_text(result.nodes_hz, result.csd_hz, comment))


# --------------------------------------------------------------------------- command line


def _harmonics(text: str, rotor_hz: float | None) -> tuple[float, ...]:
    """'1,3,6' or '1-22' (multiples of rotor_hz) or, without rotor_hz, frequencies in Hz."""
    out: list[float] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part[1:] and rotor_hz is not None:
                a, b = part.split("-")
                out += [float(k) for k in range(int(a), int(b) + 1)]
            else:
                out.append(float(part))
        except ValueError:
            raise CalibrateError(f"--harmonics: {part!r} is not a number or a range a-b") from None
    if rotor_hz is not None:
        out = [k * rotor_hz for k in out]
    return tuple(out)


def _range(text: str, option: str) -> tuple[float, float, int]:
    try:
        lo, hi, n = text.split(":")
        return float(lo), float(hi), int(n)
    except ValueError:
        raise CalibrateError(f"{option}: expected LO:HI:N (Hz, Hz, nodes), got {text!r}") from None


def add_parser(sub) -> None:
    """Register `tdfg calibrate` on the CLI's subparsers."""
    c = sub.add_parser(
        "calibrate",
        help="the environment that reproduces a table of sensor and system errors (a semidefinite program)",
        description="Find the vibration environment (a 6 x 6 CSD on a frequency support) that reproduces a "
        "table of sensor and system errors for a system and loop: feasibility within the printed precision, "
        "the most plausible environment when feasible, the least misfit and the entries that resist when not. "
        "Needs the 'calibrate' extra (cvxpy). Example: tdfg calibrate report_5_2_2 --rotor-hz 4.4 "
        "--harmonics 1-22 --broadband 0.2:100:30 -o env.csv (docs/system.md, C-1 ... C-6)",
    )
    c.add_argument("table", nargs="+", help="error table(s): TOML, CSV or report_5_2_2 / report_5_2_3")
    c.add_argument("--system", default="sdg1", help="system preset or TOML file (default sdg1)")
    c.add_argument(
        "--loop", action="append", default=[], help="loop of every gyro, once for all tables or once per table"
    )
    c.add_argument("--asymmetry", type=float, default=None, help="torquer scale-factor asymmetry (default: system's)")
    c.add_argument("--rotor-hz", type=float, default=None, help="rotor frequency: --harmonics are its multiples")
    c.add_argument("--harmonics", default="", help="line frequencies: 1,3,6 or 1-22 (x rotor-hz) or Hz")
    c.add_argument("--broadband", default=None, metavar="LO:HI:N", help="broadband nodes, geometric (Hz, Hz, count)")
    c.add_argument("--line-width", type=float, default=0.005, help="half-width of a line / its frequency")
    c.add_argument("--objective", default="power", choices=OBJECTIVES)
    c.add_argument(
        "--asymmetry-factor",
        default="1",
        help="model / project asymmetry convention factor k, or LO:HI to leave it free in that range",
    )
    c.add_argument("--soft-asymmetry", action="store_true", help="let the asymmetry entries miss like the others")
    c.add_argument("-o", "--output", default=None, help="write the environment here (CSV CSD table)")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=cmd_calibrate)


def cmd_calibrate(args) -> int:
    import json

    from tdfg import system as system_mod

    if args.output is not None:
        files.check_writable(args.output)
    tables = [load_table(t) for t in args.table]
    loops = args.loop or [None]
    if len(loops) not in (1, len(tables)):
        raise CalibrateError(f"--loop: give one loop, or one per table ({len(tables)}), got {len(loops)}")
    if len(loops) == 1:
        loops = loops * len(tables)
    probs = [
        Problem(t, system_mod.load_system(args.system, loop_override=lp, asymmetry=args.asymmetry))
        for t, lp in zip(tables, loops)
    ]
    if args.rotor_hz is not None and not (math.isfinite(args.rotor_hz) and args.rotor_hz > 0):
        raise CalibrateError(f"--rotor-hz: a positive frequency, got {args.rotor_hz!r}")
    harm = _harmonics(args.harmonics, args.rotor_hz) if args.harmonics else ()
    bb = _range(args.broadband, "--broadband") if args.broadband else None
    sup = support(harm, bb, args.line_width)
    if ":" in args.asymmetry_factor:
        try:
            lo, hi = (float(x) for x in args.asymmetry_factor.split(":"))
        except ValueError:
            raise CalibrateError(f"--asymmetry-factor: K or LO:HI, got {args.asymmetry_factor!r}") from None
        k: float | tuple[float, float] = (lo, hi)
    else:
        try:
            k = float(args.asymmetry_factor)
        except ValueError:
            raise CalibrateError(f"--asymmetry-factor: K or LO:HI, got {args.asymmetry_factor!r}") from None
    res = calibrate(
        probs, sup, objective=args.objective, asymmetry_factor=k, hard=() if args.soft_asymmetry else (ASYMMETRY,)
    )
    if args.output is not None:
        note = (
            f"tdfg calibrate {' '.join(args.table)}: {'feasible' if res.feasible else f'misfit {res.misfit:.4g}'}; "
            f"support {res.support}; objective {res.objective}; asymmetry factor {res.asymmetry_factor:.4g}"
        )
        write_environment(args.output, res, note)
    if args.json:
        print(json.dumps(res.as_dict(), indent=1))
        return 0
    print(format_result(res))
    if args.output is not None:
        print(args.output)
    return 0


def format_result(res: Result) -> str:
    lines = [
        (
            "FEASIBLE: every entry within its printed precision"
            if res.feasible
            else f"INFEASIBLE: least misfit "
            f"{res.misfit:.4f} (largest excess over the tolerance, relative to the printed value)"
        ),
        f"support: {res.support}; objective {res.objective}; asymmetry factor k = {res.asymmetry_factor:.4g}",
    ]
    if not res.hard_met:
        lines.append("the asymmetry entries cannot all be held within their precision: every entry was left free")
    if res.structural:
        lines.append("structurally zero in the model (left out): " + ", ".join(res.structural))
    if res.resisting:
        lines.append(
            "resisting entries (dual weight of the bound): " + ", ".join(f"{k} {w:.3f}" for k, w in res.resisting)
        )
    lines.append(f"{'entry':<46}{'printed':>10}{'model':>12}{'excess':>9}")
    for f in res.fitted:
        p = "—" if f["printed"] is None else f"{f['printed']:g}"
        lines.append(f"{f['entry']:<46}{p:>10}{f['model']:12.4f}{f['excess_relative']:9.3f}")
    lv = res.levels
    lines.append(
        "levels: rate rms deg/s "
        + " / ".join(f"{x:.3f}" for x in lv["rate_rms_deg_s"])
        + "; angular accel rms rad/s^2 "
        + " / ".join(f"{x:.2f}" for x in lv["angular_accel_rms_rad_s2"])
        + "; force rms g "
        + " / ".join(f"{x:.3g}" for x in lv["force_rms_g"])
    )
    return "\n".join(lines)

"""The table of system errors that tdfg.calibrate fits: its entries, their precision, and reading it.

A table holds printed entries per block (sensor, system: deg/hr; accel: ug), mechanism and vehicle
axis. A printed string keeps its digits, from which the entry's precision follows (half a unit of
the last digit); a dash is a bound, |x| below the block's dash bound (docs/system.md, C-4). Tables
are TOML or CSV files, or the report's tables shipped as presets (tdfg/presets/table_*.toml), all
read through tdfg.tomlfile.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tdfg import sepp, tomlfile
from tdfg.errors import TdfgValueError
from tdfg.units import DEG_HR_PER_RAD_S, UG_PER_M_S2


class CalibrateError(TdfgValueError):
    """An invalid error table, support or option; the message names the key."""


BLOCKS = ("sensor", "system", "accel")
BLOCK_UNITS = {"sensor": "deg/hr", "system": "deg/hr", "accel": "ug"}
BLOCK_SCALE = {"sensor": DEG_HR_PER_RAD_S, "system": DEG_HR_PER_RAD_S, "accel": UG_PER_M_S2}
ASYMMETRY = "torquer_asymmetry"
DASHES = ("-", "—", "–")
#: the most entries a table may have (three axes of every mechanism of every block is under 100)
MAX_TABLE_ENTRIES = 1000


@dataclass(frozen=True)
class Entry:
    """One printed entry of an error table, in its block's printed unit.

    Parameters
    ----------
    block : str
        ``sensor``, ``system`` (both deg/hr) or ``accel`` (ug): BLOCKS
    mechanism : str
        the row, a SEPP mechanism of that block such as ``cross_coupling`` or
        ``torquer_asymmetry`` (ASYMMETRY)
    axis : int
        the vehicle axis, 0, 1 or 2 (x, y, z)
    value : float or None
        the printed value, deg/hr (sensor, system) or ug (accel); None for a dash, a bound
        ``|x| < tolerance``
    tolerance : float
        the half-width of the last printed digit (or a stated uncertainty, or the dash bound), in
        the same unit, positive
    """

    block: str
    mechanism: str
    axis: int
    value: float | None
    tolerance: float

    @property
    def key(self) -> tuple[str, str, int]:
        """The entry's (block, mechanism, axis): the key of the rows of evaluate and apply_map."""
        return (self.block, self.mechanism, self.axis)

    @property
    def label(self) -> str:
        """The entry's name as results print it, ``block.mechanism.axis`` (axis x, y or z)."""
        return f"{self.block}.{self.mechanism}.{'xyz'[self.axis]}"


@dataclass(frozen=True)
class ErrorTable:
    """A table of printed system errors, the data `calibrate` fits.

    Parameters
    ----------
    name : str
        the table's name (a TOML table's ``name``, a CSV file's stem, a preset's name)
    entries : tuple of Entry
        the printed entries, each with its block, mechanism, vehicle axis, value (None for a dash)
        and tolerance in the block's printed unit (deg/hr or ug)
    source : str
        where it was read from: a path, ``preset:NAME`` or ``generated``
    asymmetry_signed : bool
        the torquer-asymmetry entries carry the sign the system gives each axis (as tdfg sepp
        prints them; default), or False: they are magnitudes (a TOML table's
        ``asymmetry_sign = "magnitude"``, the report's tables), fitted as ``|k sqrt(V)|``
    """

    name: str
    entries: tuple[Entry, ...]
    source: str = ""
    asymmetry_signed: bool = True

    def get(self, block: str, mechanism: str, axis: int) -> Entry | None:
        """The Entry of `block` (``sensor``, ``system`` or ``accel``), `mechanism` and vehicle `axis`
        (0, 1, 2), in the block's printed unit (deg/hr or µg); None where the table has none."""
        for e in self.entries:
            if e.key == (block, mechanism, axis):
                return e
        return None

    def flipped(
        self, blocks: tuple[str, ...] = BLOCKS, axes: tuple[int, ...] = (0, 1, 2), name: str = ""
    ) -> ErrorTable:
        """The table with the signs of the entries in `blocks` on vehicle `axes` (0, 1, 2) reversed (a sign
        convention), renamed `name` if given; asymmetry entries, dashes and tolerances are kept."""
        out = []
        for e in self.entries:
            flip = e.block in blocks and e.axis in axes and e.mechanism != ASYMMETRY and e.value is not None
            out.append(Entry(e.block, e.mechanism, e.axis, -e.value if flip else e.value, e.tolerance))  # type: ignore[operator]
        return ErrorTable(name or self.name, tuple(out), self.source, self.asymmetry_signed)

    def tightened(self, factor: float) -> ErrorTable:
        """The table with every tolerance times `factor` (0.5: a fit that rounds to the printed digits)."""
        es = (Entry(e.block, e.mechanism, e.axis, e.value, e.tolerance * factor) for e in self.entries)
        return ErrorTable(self.name, tuple(es), self.source, self.asymmetry_signed)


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
    """A positive finite number (tdfg.tomlfile.number, then the sign)."""
    x = tomlfile.number(key, v, CalibrateError)
    if not x > 0:
        raise CalibrateError(f"{key}: expected a positive number, got {v!r}")
    return x


DEFAULT_DASH = {"sensor": 0.0005, "system": 0.0005, "accel": 0.005}


#: The report's tables shipped as presets (tdfg/presets/table_NAME.toml; docs/system.md, "The
#: report's tables"): strings keep the printed digits, from which each entry's precision follows.
TABLE_PRESETS = ("report_5_2_2", "report_5_2_3")
_TOP_KEYS = ("name", "description", "precision", "dash", "asymmetry_sign", *BLOCKS)


def table_from_dict(data: dict[str, Any], source: str = "") -> ErrorTable:
    """An error table from a parsed TOML document (docs/system.md, C-4).

    Parameters
    ----------
    data : dict
        the document: ``name`` (str), optional ``[precision]`` and ``[dash]`` tables per block
        (positive numbers in the block's printed unit, deg/hr or ug), and ``[sensor]``,
        ``[system]``, ``[accel]`` tables of mechanism = [x, y, z]: each cell a printed string
        (``'0.065'``, whose digits give its precision), a dash ``'-'``, or a number (with
        ``[precision]`` for its block)
    source : str
        where it came from, kept as ErrorTable.source (a path or ``preset:NAME``)

    Returns
    -------
    ErrorTable
        the entries in the blocks' printed units (deg/hr, ug) with their tolerances

    Raises
    ------
    CalibrateError
        an unknown key or mechanism, a row that is not [x, y, z], a cell that is neither a finite
        number nor a dash, a bare number without its block's precision, a precision or dash bound
        that is not positive, or no entry at all (the message names the key)
    """
    tomlfile.check_keys("", data, _TOP_KEYS, CalibrateError)
    name = data.get("name", "table")
    if not isinstance(name, str) or not name:
        raise CalibrateError("name: expected a non-empty string")
    prec = tomlfile.check_keys("precision", data.get("precision", {}), BLOCKS, CalibrateError)
    dash = tomlfile.check_keys("dash", data.get("dash", {}), BLOCKS, CalibrateError)
    entries = []
    for block in BLOCKS:
        tol = _positive(f"precision.{block}", prec[block]) if block in prec else None
        dsh = _positive(f"dash.{block}", dash[block]) if block in dash else DEFAULT_DASH[block]
        entries += _block_entries(block, data.get(block, {}), tol, dsh)
    if not entries:
        raise CalibrateError("table: no entries in [sensor], [system] or [accel]")
    sign = data.get("asymmetry_sign", "signed")
    if sign not in ("signed", "magnitude"):
        raise CalibrateError(f"asymmetry_sign: 'signed' (as tdfg sepp prints the row) or 'magnitude', got {sign!r}")
    return ErrorTable(name, tuple(entries), source, sign == "signed")


def _block_entries(block: str, rows: Any, tol: float | None, dash: float) -> list[Entry]:
    """The entries of one block's table of mechanism = [x, y, z]."""
    if not isinstance(rows, dict):
        raise CalibrateError(f"{block}: expected a table of mechanism = [x, y, z]")
    entries = []
    for mech, vals in rows.items():
        key = f"{block}.{mech}"
        _check_mechanism(key, block, mech)
        if not isinstance(vals, list) or len(vals) != 3:
            raise CalibrateError(f"{key}: expected [x, y, z], got {vals!r}")
        for ax, v in enumerate(vals):
            x, t = _cell(f"{key}[{ax}]", v, tol, dash)
            entries.append(Entry(block, mech, ax, x, t))
    return entries


def _check_mechanism(key: str, block: str, mech: str) -> None:
    if mech not in _MECHS[block]:
        raise CalibrateError(f"{key}: unknown mechanism (known: {', '.join(_MECHS[block])})")


def read_table_csv(text: str, source: str = "") -> ErrorTable:
    """CSV: block, mechanism, axis (x, y, z), value (a printed number or a dash) and optionally
    precision (the half-width; default half a unit of the last printed digit, or the dash bound)."""
    if text.count("\n") > MAX_TABLE_ENTRIES + 200:  # before parsing: a table has a few dozen entries
        raise CalibrateError(f"{source}: more than {MAX_TABLE_ENTRIES} rows (a table has one per entry)")
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    if len(rows) - 1 > MAX_TABLE_ENTRIES:
        raise CalibrateError(f"{source}: {len(rows) - 1} entries, above the limit of {MAX_TABLE_ENTRIES}")
    if not rows or [h.strip() for h in rows[0][:4]] != ["block", "mechanism", "axis", "value"]:
        raise CalibrateError(f"{source}: the header must be block,mechanism,axis,value[,precision]")
    has_p = len(rows[0]) > 4 and rows[0][4].strip() == "precision"
    entries = [_csv_entry(r, f"{source}: row {i}", has_p) for i, r in enumerate(rows[1:], start=2)]
    seen: set = set()
    for i, e in enumerate(entries, start=2):
        if e.key in seen:
            raise CalibrateError(f"{source}: row {i}: {e.label} is given twice")
        seen.add(e.key)
    if not entries:
        raise CalibrateError(f"{source}: no entries")
    return ErrorTable(Path(source).stem or "table", tuple(entries), source)


def _csv_entry(r: list[str], where: str, has_p: bool) -> Entry:
    """One CSV row's entry; `where` (source and row) prefixes every message."""
    if len(r) < 4:
        raise CalibrateError(f"{where}: expected at least 4 cells")
    block, mech, axis = r[0].strip(), r[1].strip(), r[2].strip()
    key = f"{where}: {block}.{mech}.{axis}"
    if block not in BLOCKS:
        raise CalibrateError(f"{key}: block must be one of {', '.join(BLOCKS)}")
    _check_mechanism(key, block, mech)
    if axis not in ("x", "y", "z"):
        raise CalibrateError(f"{key}: axis must be x, y or z")
    tol = None
    if has_p and len(r) > 4 and r[4].strip():
        try:
            tol = _positive(f"{key}: precision", float(r[4]))
        except ValueError:
            raise CalibrateError(f"{key}: precision {r[4]!r} is not a number") from None
    x, t = _cell(key, r[3], tol, tol or DEFAULT_DASH[block])
    return Entry(block, mech, "xyz".index(axis), x, t)


def load_table(spec: str | Path) -> ErrorTable:
    """An error table from a TOML or CSV file, or a preset.

    Parameters
    ----------
    spec : str or pathlib.Path
        a preset name (``report_5_2_2``, ``report_5_2_3``: the report's Tables 5.2-2 and 5.2-3 as
        printed), or the path of a TOML table (docs/system.md, C-4) or of a CSV table (a path
        ending in ``.csv``: block, mechanism, axis, value[, precision])

    Returns
    -------
    ErrorTable
        the entries with their values in the blocks' printed units (deg/hr, ug) and tolerances
        from their printed digits, the block's [precision] or the dash bound

    Raises
    ------
    CalibrateError
        the file is missing, a folder, a FIFO, unreadable, not UTF-8 or malformed; a key,
        mechanism, axis or cell is unknown or of the wrong kind (the message names it)
    """
    if Path(spec).suffix.lower() == ".csv":
        return read_table_csv(tomlfile.read_text(spec, "table", CalibrateError), str(Path(spec)))
    data, source = tomlfile.read(spec, TABLE_PRESETS, "table", CalibrateError, prefix="table_")
    return table_from_dict(data, source=source)


def table_of(values: dict[tuple[str, str, int], float], template: ErrorTable, name: str = "generated") -> ErrorTable:
    """The table a report would print for computed rows, in `template`'s layout and precision.

    Each value is converted to its block's printed unit, rounded to the template entry's
    precision (twice its tolerance; the default dash bound's for a dash), and printed as a dash
    where it rounds to zero.

    Parameters
    ----------
    values : dict of (str, str, int) to float
        the rows in SI, keyed (block, mechanism, axis): drifts rad/s (sensor, system), specific
        force errors m/s^2 (accel), as evaluate or apply_map return them
    template : ErrorTable
        the entries to print and their precision
    name : str
        the new table's name

    Returns
    -------
    ErrorTable
        the printed entries, deg/hr and ug, source ``generated``

    Raises
    ------
    KeyError
        `values` has no row for an entry of `template` (evaluate and apply_map give every row)
    """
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


#: decimals a table written from a prediction prints per block (the report's: 0.001 deg/hr, 0.1 ug)
TABLE_DECIMALS = {"sensor": 3, "system": 3, "accel": 1}


def table_text(rows: dict[str, dict[str, Any]], name: str, decimals: dict[str, int] | None = None) -> str:
    """An error table as TOML that load_table reads: each entry a printed string of fixed decimals.

    Parameters
    ----------
    rows : dict of str to dict of str to sequence of float
        per block (``sensor``, ``system``, ``accel``), mechanism to its [x, y, z] values in the
        block's printed unit (deg/hr, ug), as Prediction.in_units gives them; mechanisms a table
        cannot hold are left out
    name : str
        the table's name
    decimals : dict of str to int or None
        decimals printed per block (default TABLE_DECIMALS); the precision is half a unit of the last

    Returns
    -------
    str
        the TOML text (``[sensor]``, ``[system]``, ``[accel]`` tables of mechanism = ["x", "y", "z"])
    """
    dec = TABLE_DECIMALS | (decimals or {})
    out = [f'name = "{name}"', f'description = "printed by tdfg sepp to {dec["sensor"]} / {dec["accel"]} decimals"']
    for block in BLOCKS:
        out.append(f"[{block}]")
        for mech, vals in rows.get(block, {}).items():
            if mech in _MECHS[block] and mech != "spin_load":  # spin load needs a mean rate: no row of a CSD
                cells = ", ".join(f'"{_printed(float(v), dec[block])}"' for v in vals)
                out.append(f"{mech} = [{cells}]")
    return "\n".join(out) + "\n"


def _printed(v: float, decimals: int) -> str:
    """v to `decimals` decimals, a rounded zero without its sign."""
    text = f"{v:.{decimals}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text

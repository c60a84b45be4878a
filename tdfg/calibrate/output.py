"""The fitted environment as a file (the project's CSD CSV table) and the result as text."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tdfg import environment as env_mod
from tdfg import report
from tdfg.calibrate.nodes import Support
from tdfg.calibrate.program import Result
from tdfg.environment import writing as env_writing
from tdfg.hermitian import channel_scale, psd_projection

CSV_PAIRS = env_mod.CSV_PAIRS
csd_csv_text = env_mod.csd_csv_text  # the project's CSD table, beside read_csd_csv


def write_environment(path: str | Path, result: Result, comment: str = "", sup: Support | None = None) -> Path:
    """Write the fitted environment in the form the suffix names, atomically (tdfg.files).

    ``.csv``: the project's CSD CSV table (frequency_hz and the 21 entries S:A:B, A <= B, per Hz,
    17 significant digits), every node a row (its lines read as Gaussian). ``.toml`` (with the
    support `sup`): each line node of the support a [[peak]] whose band CSD is the triangle's area
    above its feet, (X_peak - (X_left + X_right) / 2) x half-width, and the other nodes the floor
    table beside it (NAME.floor.csv), so that sepp reads the lines as lines. Both are read back by
    the environment reader before anything is written (tdfg.environment.writing).

    Parameters
    ----------
    path : str or pathlib.Path
        the file to write, ``.csv`` or ``.toml`` (replaced if it exists)
    result : Result
        the calibration whose csd_hz (n, 6, 6), per Hz, on nodes_hz (n,), Hz, is written
    comment : str
        lines written as comments (each after a ``#``) above the header (none when empty)
    sup : Support or None
        the support the result was fitted on (its line nodes); needed for ``.toml``

    Returns
    -------
    pathlib.Path
        the path written (for ``.toml``, its floor table NAME.floor.csv is written beside it)

    Raises
    ------
    EnvError
        another suffix, a ``.toml`` without the support, or an environment the reader refuses
    OutputError
        `path` is a folder, a link or another non-regular file, or its folder cannot be made or
        written (tdfg.files)
    """
    x, s = result.nodes_hz, result.csd_hz
    if Path(path).suffix.lower() != ".toml":
        env_writing.write_environment_file(path, x, s, [], name=Path(path).stem, comment=comment)
        return Path(path)
    if sup is None:
        raise env_mod.EnvError(f"{path}: a .toml output needs the support (its line nodes)")
    keep = ~sup.harmonic
    lines = []
    for n in np.nonzero(sup.harmonic)[0].tolist():
        lo, hi = max(int(n) - 1, 0), min(int(n) + 1, len(x) - 1)
        hw = 0.5 * (x[hi] - x[lo])
        band = psd_projection((s[n] - 0.5 * (s[lo] + s[hi])) * hw, channel_scale(s[n] * hw))
        lines.append((float(x[n]), band, env_writing.line_width_hz(float(x[n]), hw, 0.5)))
    env_writing.write_environment_file(path, x[keep], s[keep], lines, name=Path(path).stem, comment=comment)
    return Path(path)


def format_result(res: Result) -> str:
    """The result as `tdfg calibrate` prints it.

    The verdict, the support, the structurally zero and resisting entries, each entry printed
    against the model (deg/hr or ug) with its relative excess, and the environment's rms levels
    (rate deg/s, angular acceleration rad/s^2, specific force g).

    Parameters
    ----------
    res : Result
        the calibration to print

    Returns
    -------
    str
        the text, several lines, without a final newline

    Raises
    ------
    KeyError
        `res.levels` lacks a level (a Result made by calibrate always has them)
    """
    lines = [
        (
            "FEASIBLE: every entry within its printed precision"
            if res.feasible
            else f"INFEASIBLE: least misfit {'at least ' if res.opposite_sign else ''}"
            f"{res.misfit:.4f} (largest excess over the tolerance, relative to the printed value)"
            + ("; entries of the opposite sign below" if res.opposite_sign else "")
        ),
        f"support: {res.support}; objective {res.objective}; asymmetry factor k = {res.asymmetry_factor:.4g}",
    ]
    if not res.hard_met:
        lines.append("the asymmetry entries cannot all be held within their precision: every entry was left free")
    if res.opposite_sign:
        lines.append(
            "of the sign the system cannot give its axis, whatever the environment (not feasible): "
            + ", ".join(res.opposite_sign)
        )
    if res.structural:
        lines.append("structurally zero in the model (left out): " + ", ".join(res.structural))
    if res.resisting:
        lines.append(
            "resisting entries (dual weight of the bound): " + ", ".join(f"{k} {w:.3f}" for k, w in res.resisting)
        )
    lines.append(
        report.table(
            ["entry", "printed", "model", "excess"],
            [
                [f["entry"], "—" if f["printed"] is None else f"{f['printed']:g}", f["model"], f["excess_relative"]]
                for f in res.fitted
            ],
            ["", "", ".4f", ".3f"],
            widths=[46, 9, 11, 8],  # and one space before each: wide cells never run together
            align="<>>>",
            sep=" ",
        )
    )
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

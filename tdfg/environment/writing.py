"""Writing an environment that carries its lines: a TOML description, a tabulated floor beside it.

A CSD table (read_csd_csv) carries no lines: whoever reads it takes all of it as Gaussian. An
estimated or fitted environment whose lines are to stay lines (the torquer asymmetry's mean of
|M| tells them apart, docs/error_model.md) is written as a TOML description (E-2, E-3): ``table =
"NAME.floor.csv"`` for the broadband floor, and one ``[[peak]]`` per line, its 6 x 6 band CSD C
as rms values and pair coherences, C = diag(rms) Gamma diag(rms), Gamma_ab = C_ab / (rms_a rms_b)
(magnitude and phase_rad, S_ab = E[X_a X_b^*]). Both files are checked by the reader itself
(load_environment, every limit of tdfg.environment.reading) before either is written, and then
written atomically (tdfg.files). The output's suffix chooses the form: ``.toml`` or ``.csv``.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from tdfg import files
from tdfg.environment.reading import csd_csv_text, load_environment
from tdfg.environment.spectrum import CHANNELS, EnvError

#: the output forms, by suffix: the TOML with lines (and its floor table), the CSD CSV table
SUFFIXES = (".toml", ".csv")


def check_output(path: str | Path, option: str = "-o") -> str:
    """Refuse an output whose suffix names no form this module writes, or that cannot be written.

    Call it before computing what will be written.

    Parameters
    ----------
    path : str or pathlib.Path
        the output file: ``.toml`` (lines kept, the floor beside it) or ``.csv`` (a CSD table)
    option : str
        the option that gave it, named in the refusal

    Returns
    -------
    str
        the suffix, lower case: ``.toml`` or ``.csv``

    Raises
    ------
    EnvError
        another suffix (named with the two it takes)
    OutputError
        the file or its folder cannot be written (tdfg.files.check_writable)
    """
    suffix = Path(path).suffix.lower()
    if suffix not in SUFFIXES:
        raise EnvError(
            f"{option} {str(path)!r}: writes .toml (an environment with its lines as [[peak]] and its "
            f"floor tabulated beside it) or .csv (a CSD table: no lines), got suffix {suffix or 'none'!r}"
        )
    files.check_writable(path)
    if suffix == ".toml":
        files.check_writable(floor_path(path))
    return suffix


def floor_path(path: str | Path) -> Path:
    """The floor table written beside a TOML output: NAME.floor.csv for NAME.toml."""
    p = Path(path)
    return p.with_name(p.stem + ".floor.csv")


def _toml_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'


def _peak_text(f0_hz: float, band: np.ndarray, width_hz: float, label: str) -> str:
    """One [[peak]]: the band CSD (6, 6), integrated over the line, as rms values and coherences."""
    band = 0.5 * (band + np.conj(band.T))
    rms = np.sqrt(np.maximum(np.real(np.diag(band)), 0.0))
    out = [
        "[[peak]]",
        f"label = {_toml_string(label)}",
        f"frequency_hz = {f0_hz!r}",
        f"width_hz = {width_hz!r}",
        f"rate_rms_rad_s = [{', '.join(repr(float(v)) for v in rms[:3])}]",
        f"force_rms_m_s2 = [{', '.join(repr(float(v)) for v in rms[3:])}]",
    ]
    coh = []
    for a in range(6):
        for b in range(a + 1, 6):
            if rms[a] > 0 and rms[b] > 0:
                g = band[a, b] / (rms[a] * rms[b])
                mag = min(float(abs(g)), 1.0)
                if mag > 0:
                    coh.append(
                        f'  {{ pair = ["{CHANNELS[a]}", "{CHANNELS[b]}"], magnitude = {mag!r}, '
                        f"phase_rad = {float(np.angle(g))!r} }},"
                    )
    if coh:
        out += ["coherence = ["] + coh + ["]"]
    return "\n".join(out)


def environment_toml_text(
    name: str,
    floor_file: str,
    lines: list[tuple[float, np.ndarray, float]],
    comment: str = "",
) -> str:
    """The TOML text of a tabulated floor (`floor_file`, relative to the TOML) with `lines` beside it,
    which load_environment reads: per line its frequency, Hz, its band CSD (6, 6) (integrated over
    the line, not per Hz; Hermitian positive semidefinite) and its width (a Gaussian's standard
    deviation), Hz. `comment` is written as TOML comments at the top."""
    head = [f"# {c}" for c in comment.splitlines() if c] if comment else []
    head += [f"name = {_toml_string(name)}", f"table = {_toml_string(floor_file)}", ""]
    body = [_peak_text(f0, band, w, f"line {f0:.6g} Hz") for f0, band, w in lines]
    return "\n".join(head) + "\n" + "\n\n".join(body) + ("\n" if body else "")


def write_environment_file(
    path: str | Path,
    floor_hz: np.ndarray,
    floor_csd_hz: np.ndarray,
    lines: list[tuple[float, np.ndarray, float]],
    *,
    name: str,
    comment: str = "",
    table_csd_hz: tuple[np.ndarray, np.ndarray] | None = None,
) -> list[Path]:
    """Write an environment in the form its suffix names, checked by the reader before writing.

    ``.toml``: the floor (n rows) as NAME.floor.csv beside a TOML description with one [[peak]]
    per line; ``.csv``: the CSD table `table_csd_hz` (the lines as narrow triangles in it, read
    as Gaussian). Both are read back by load_environment from a temporary folder first, so an
    environment the reader refuses (a frequency or level outside its limits, too many rows) is
    refused here and nothing is written.

    Parameters
    ----------
    path : str or pathlib.Path
        the output: ``.toml`` or ``.csv`` (check_output)
    floor_hz : (n,) ndarray of float
        the floor's frequencies, Hz, increasing
    floor_csd_hz : (n, 6, 6) ndarray of complex
        the floor's CSD per Hz, Hermitian positive semidefinite
    lines : list of (float, (6, 6) ndarray of complex, float)
        per line: frequency, Hz, band CSD (integrated, not per Hz) and width, Hz
    name : str
        the environment's name
    comment : str
        written as comments at the top of each file
    table_csd_hz : tuple of ((m,) ndarray, (m, 6, 6) ndarray) or None
        for ``.csv``: the nodes, Hz, and CSD per Hz to tabulate (default: the floor alone)

    Returns
    -------
    list of pathlib.Path
        the files written (the TOML and its floor, or the CSV)

    Raises
    ------
    EnvError
        the suffix is neither .toml nor .csv, or the reader refuses the environment (its message)
    OutputError
        a file cannot be written (tdfg.files)
    """
    suffix = check_output(path)
    path = Path(path)
    if suffix == ".csv":
        x, s = table_csd_hz if table_csd_hz is not None else (floor_hz, floor_csd_hz)
        texts = {path: csd_csv_text(x, s, comment)}
    else:
        fp = floor_path(path)
        texts = {
            fp: csd_csv_text(floor_hz, floor_csd_hz, comment),
            path: environment_toml_text(name, fp.name, lines, comment),
        }
    with tempfile.TemporaryDirectory() as tmp:
        for p, text in texts.items():
            (Path(tmp) / p.name).write_text(text, encoding="utf-8")
        try:
            load_environment(str(Path(tmp) / path.name))
        except EnvError as exc:
            msg = str(exc).replace(str(Path(tmp)) + "/", "")
            raise EnvError(f"{path}: not written: the environment reader refuses it: {msg}") from None
    return [files.write_text(p, text) for p, text in texts.items()]


def line_width_hz(f0_hz: float, df_hz: float, bins: float = 0.25) -> float:
    """A written line's width (a Gaussian's standard deviation), Hz: `bins` of the bin width df_hz,
    within the reader's [1e-6, 1/4] of the line's frequency f0_hz."""
    return float(min(max(bins * df_hz, 2e-6 * f0_hz), f0_hz / 4.0)) if math.isfinite(f0_hz) else bins * df_hz

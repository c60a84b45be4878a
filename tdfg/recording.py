"""Recordings: a 6-channel time history of the IMU's rates and specific forces, as a CSV file.

A recording is a CSV of time_s and the six channels of tdfg.environment (W_x, W_y, W_z rad/s,
f_x, f_y, f_z m/s^2, vehicle axes at the IMU), uniformly sampled. It is read and written here
(validated: a header, uniform steps, finite values), made from a realisation of an environment,
and turned back into a periodic motion to drive the multibody system with; tdfg.estimate
estimates its cross-spectral density (docs/environment.md, E-9 ... E-12).
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tdfg import environment as env_mod
from tdfg import tomlfile
from tdfg.errors import TdfgValueError

__all__ = [
    "EstimateError",
    "HEADER",
    "Recording",
    "read_recording",
    "realisation_of",
    "recording_from_realisation",
    "write_recording",
]


class EstimateError(TdfgValueError):
    """An unusable recording or estimation option; the message names it."""


HEADER = ("time_s",) + env_mod.CHANNELS


@dataclass(frozen=True)
class Recording:
    """A recorded (or simulated) 6-channel time history at the IMU, uniformly sampled.

    Parameters
    ----------
    time_s : (n,) ndarray of float
        the sample times, s, increasing in uniform steps
    channels : (n, 6) ndarray of float
        the samples of W_x, W_y, W_z (angular rates, rad/s) and f_x, f_y, f_z (specific forces,
        m/s^2), vehicle axes
    sample_rate_hz : float
        the sampling rate, Hz (1 / the time step)
    source : str
        where it came from: a path or ``realisation``
    """

    time_s: np.ndarray  # (n,)
    channels: np.ndarray  # (n, 6)
    sample_rate_hz: float
    source: str = ""


def recording_from_realisation(r: env_mod.Realisation) -> Recording:
    """The sampled IMU channels of a realisation as a recording.

    Parameters
    ----------
    r : tdfg.environment.Realisation
        a realisation of an environment (Environment.realise): its rates (n, 3), rad/s, and
        specific forces at the IMU (n, 3), m/s^2, with their lever-arm terms

    Returns
    -------
    Recording
        the n samples (n, 6) at the realisation's times, s, and sample rate, Hz, source
        ``realisation``

    Raises
    ------
    EstimateError
        never: a realisation's samples are uniform and finite by construction
    """
    return Recording(r.time_s.copy(), np.hstack([r.rate_rad_s, r.specific_force_m_s2]), r.sample_rate_hz, "realisation")


def write_recording(path: str | Path, rec: Recording) -> Path:
    """Write a recording as a CSV file (read_recording's format), atomically (tdfg.files).

    Parameters
    ----------
    path : str or pathlib.Path
        the CSV file to write (replaced if it exists)
    rec : Recording
        the samples: header time_s,W_x,W_y,W_z,f_x,f_y,f_z, then one row per sample, s, rad/s and
        m/s^2, 17 significant digits (exact to the last bit)

    Returns
    -------
    pathlib.Path
        the path written

    Raises
    ------
    EstimateError
        for times that are not (n,) or channels not (n, 6), or a NaN or infinite sample
    OutputError
        `path` is a folder, a link or another non-regular file, or its folder cannot be made or
        written (tdfg.files)
    """
    from tdfg import files

    t, x = np.asarray(rec.time_s, float), np.asarray(rec.channels, float)
    if t.ndim != 1 or x.shape != (len(t), 6) or not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        raise EstimateError(
            f"rec: expected finite times (n,) and channels (n, 6), got {t.shape} and {x.shape} "
            "(read_recording could not read it back)"
        )
    data, row = np.column_stack([t, x]), ",".join(["%.17g"] * len(HEADER)) + "\n"
    parts = [",".join(HEADER) + "\n"]
    for k in range(0, len(data), 65536):  # one format per block of rows (a Python loop per row is 3 times slower)
        block = data[k : k + 65536]
        parts.append((row * len(block)) % tuple(block.ravel().tolist()))
    return files.write_text(path, "".join(parts))


def read_recording(path: str | Path) -> Recording:
    """A recording from a CSV file: header time_s,W_x,W_y,W_z,f_x,f_y,f_z, one row per sample.

    Parameters
    ----------
    path : str or pathlib.Path
        the CSV file: times s, rates rad/s, specific forces m/s^2 (vehicle axes at the IMU);
        lines starting with ``#`` are comments

    Returns
    -------
    Recording
        the samples (n, 6), n >= 64, their times (n,), s, and the sample rate, Hz

    Raises
    ------
    EstimateError
        the file is missing, a folder, a FIFO, too large, unreadable or not UTF-8; the header differs; a cell
        is not a number, NaN or infinite; fewer than 64 rows of 7 numbers; or the time steps are
        not uniform (to 1e-6 relative) and positive
    """
    p = Path(path)
    text = tomlfile.read_text(p, "recording", EstimateError)  # checked first: a FIFO would block the read
    data = _fast_rows(text)
    if data is None:  # not plain: the row-by-row reading below names what is wrong (or reads it)
        data = _rows(text, p)
    if data.ndim != 2 or data.shape[1] != 7 or len(data) < 64:
        raise EstimateError(f"recording: {p}: need at least 64 rows of 7 numbers")
    if not np.all(np.isfinite(data)):
        raise EstimateError(f"recording: {p}: NaN or infinite samples")
    t = data[:, 0]
    dt = np.diff(t)
    if np.any(dt <= 0) or np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean():
        raise EstimateError(f"recording: {p}: time_s must increase in uniform steps")
    return Recording(t, data[:, 1:], 1.0 / float(dt.mean()), str(p))


def _fast_rows(text: str) -> np.ndarray | None:
    """The data rows of a plain recording (the header, then rows of 7 plain numbers, comment lines
    starting with ``#``) by numpy's parser, or None where anything else is in it (read by _rows)."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines or tuple(h.strip() for h in lines[0].split(",")) != HEADER or '"' in text:
        return None
    try:
        data = np.loadtxt(lines[1:], delimiter=",", comments=None, ndmin=2, dtype=float)
    except ValueError:
        return None
    return data if data.shape[1:] == (len(HEADER),) else None


def _rows(text: str, p: Path) -> np.ndarray:
    """The data rows, read row by row, each cell by float(): a refusal names the row or cell."""
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    if not rows or tuple(h.strip() for h in rows[0]) != HEADER:
        raise EstimateError(f"recording: {p}: the header must be {','.join(HEADER)}")
    short = [k for k, r in enumerate(rows[1:]) if len(r) != len(HEADER)]
    if short:
        k = short[0]
        raise EstimateError(f"recording: {p}: data row {k + 1} has {len(rows[k + 1])} cells, not {len(HEADER)}")
    try:
        return np.array([[float(c) for c in r] for r in rows[1:]])
    except ValueError as exc:
        raise EstimateError(f"recording: {p}: a cell is not a number ({exc})") from None


# --------------------------------------------------------------------------- Welch


# --------------------------------------------------------------------------- the recording as motion


def realisation_of(rec: Recording, max_frequency_hz: float | None = None, name: str = "recording"):
    """The recording as one period of a periodic motion, to drive a simulation with (tdfg.system.simulate_system).

    Its DFT lines k / T without DC, up to max_frequency_hz: exact for a periodic record, such as
    one period of a realisation (a measured record has a step at its ends); the specific force is
    taken as measured at the IMU (no lever arm).

    Parameters
    ----------
    rec : Recording
        the n samples (n, 6): rates rad/s, specific forces m/s^2, at rec.sample_rate_hz, Hz
    max_frequency_hz : float or None
        the highest line kept, Hz (default: every line below Nyquist)
    name : str
        the realisation's name

    Returns
    -------
    tdfg.environment.Realisation
        n samples at the recording's rate over the period T = n / sample_rate_hz, s, with the
        lines' frequencies, Hz, and phasors

    Raises
    ------
    EstimateError
        for a max_frequency_hz that is not a positive number (it would keep no line)
    """
    if max_frequency_hz is not None and (
        isinstance(max_frequency_hz, bool) or not isinstance(max_frequency_hz, (int, float)) or not max_frequency_hz > 0
    ):
        raise EstimateError(f"max_frequency_hz: must be a positive number of Hz, got {max_frequency_hz!r}")
    n = len(rec.time_s)
    spec = np.fft.rfft(rec.channels, axis=0) * 2 / n  # phasors: x = sum Re(z e^{i w t})
    k = np.arange(1, (n + 1) // 2)
    if max_frequency_hz is not None:
        k = k[k * rec.sample_rate_hz / n <= max_frequency_hz]
    return env_mod.Realisation.from_phasors(n, rec.sample_rate_hz, k, spec[k], name=name)

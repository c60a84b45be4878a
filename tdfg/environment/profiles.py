"""The field's vibration profile formats, in and out (docs/profiles.md).

* A breakpoint profile: random vibration as PSD values (g^2/Hz) at breakpoint frequencies joined
  by straight lines on log-log axes, per axis, with sine tones (peak amplitude, g) beside: the
  form qualification standards print, with the overall grms beside each curve (P-1, P-2). Read
  and written as TOML (``units = "g"`` or ``"m/s^2"``).
* A PSD table: rows ``freq,x,y,z``, the single-sided specific-force PSD of each axis in
  (m/s^2)^2/Hz, linear between rows: the vibration input of IMU simulators (gnss-ins-sim).

Both become an ordinary Environment in specific force along the vehicle axes, the three axes
independent (zero coherence); a tone is a [[peak]] of variance A^2 / 2 (P-3). Units are converted
here, at the edge: 1 g = STANDARD_GRAVITY_M_S2.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tdfg import files, tomlfile
from tdfg.environment.description import Environment
from tdfg.environment.shapes import Band, Breakpoints, Part, Peak, Table
from tdfg.environment.spectrum import EnvError
from tdfg.units import STANDARD_GRAVITY_M_S2

AXES = ("x", "y", "z")
#: A tone's line width as a fraction of its frequency: a rotor governor's speed wander (the
#: ch46c preset's assumption, docs/environment.md E-8); narrower than any realisation's bins.
TONE_WIDTH_FRACTION = 0.005
UNITS = {"g": STANDARD_GRAVITY_M_S2, "m/s^2": 1.0}  # metres per second^2 per unit of amplitude
MAX_ROWS = 20000
_TOP = {"name", "description", "units", "random", "tone", "tone_width_fraction"}
_RANDOM = {"frequency_hz", "psd", "x", "y", "z"}
_TONE = {"frequency_hz", "amplitude", "label"}


@dataclass(frozen=True)
class Tone:
    """A sine tone: its frequency (Hz) and peak specific-force amplitude per axis (m/s^2)."""

    frequency_hz: float
    amplitude_m_s2: tuple[float, float, float]
    label: str = ""


@dataclass(frozen=True)
class Profile:
    """A sine-on-random vibration profile in specific force along the vehicle axes x, y, z (SI).

    Parameters
    ----------
    name : str
        its name.
    random : dict of str to Breakpoints
        per axis ("x", "y", "z"), the random part: a breakpoint profile whose values are
        (m/s^2)^2/Hz (log-log between the rows, P-1). An axis left out has none.
    tones : tuple of Tone, optional
        the sine tones.
    description : str, optional
        a line describing it.
    tone_width_fraction : float, optional
        the tones' line width over their frequency, in the Environment (P-3).
    """

    name: str
    random: dict[str, Breakpoints] = field(default_factory=dict)
    tones: tuple[Tone, ...] = ()
    description: str = ""
    tone_width_fraction: float = TONE_WIDTH_FRACTION

    def random_variance_m2_s4(self) -> np.ndarray:
        """(3,) the random part's variance per axis, (m/s^2)^2 (P-2)."""
        return np.array([self.random[a].area if a in self.random else 0.0 for a in AXES])

    def variance_m2_s4(self) -> np.ndarray:
        """(3,) the total specific-force variance per axis, random plus tones A^2/2, (m/s^2)^2 (P-2)."""
        tones = sum((np.asarray(t.amplitude_m_s2) ** 2 / 2 for t in self.tones), start=np.zeros(3))
        return self.random_variance_m2_s4() + tones

    def grms(self) -> np.ndarray:
        """(3,) overall rms per axis in g, random and tones (the figure printed beside a profile)."""
        return np.sqrt(self.variance_m2_s4()) / STANDARD_GRAVITY_M_S2

    def environment(self) -> Environment:
        """The profile as an Environment: specific force only, axes independent (P-3).

        Returns
        -------
        Environment
            one part per distinct random profile (the axes sharing it on the diagonal) and one
            [[peak]] per tone, width tone_width_fraction x its frequency.

        Raises
        ------
        EnvError
            for a profile with nothing in it, or levels beyond the Environment's limits.
        """
        parts: list[Part] = []
        groups: dict[tuple, list[int]] = {}
        for i, a in enumerate(AXES):
            if a in self.random:
                bp = self.random[a]
                groups.setdefault((bp.frequency_hz, bp.psd), []).append(i)
        for (f, s), axes in groups.items():
            bp = Breakpoints(f, s)
            m = np.zeros((6, 6), complex)
            for i in axes:
                m[3 + i, 3 + i] = bp.area
            shape: Band | Breakpoints = Band(f[0], f[-1]) if len(f) == 2 and s[0] == s[1] else bp
            parts.append(Part("random " + "".join(AXES[i] for i in axes), shape, m))
        for t in self.tones:
            m = np.zeros((6, 6), complex)
            m[3:, 3:] = np.diag(np.asarray(t.amplitude_m_s2, float) ** 2 / 2)
            peak = Peak(t.frequency_hz, self.tone_width_fraction * t.frequency_hz)
            parts.append(Part(t.label or f"tone {t.frequency_hz:g} Hz", peak, m))
        if not parts:
            raise EnvError(f"{self.name}: the profile has no random part and no tone: nothing vibrates")
        return Environment(name=self.name, parts=tuple(parts), description=self.description, source=self.name)


# --------------------------------------------------------------------------- breakpoint TOML


def _rows(key: str, value: Any, n: int | None = None, positive: bool = True) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) < (2 if n is None else n) or (n is not None and len(value) != n):
        want = "at least two numbers" if n is None else f"{n} numbers"
        raise EnvError(f"{key}: expected {want}, got {value!r}")
    if len(value) > MAX_ROWS:
        raise EnvError(f"{key}: {len(value)} rows, above the limit of {MAX_ROWS}")
    out = tuple(tomlfile.real(f"{key}[{i}]", v, EnvError, positive=positive) for i, v in enumerate(value))
    return out


def _breakpoints(key: str, f: tuple[float, ...], s: tuple[float, ...], scale: float) -> Breakpoints:
    if len(s) != len(f):
        raise EnvError(f"{key}: {len(s)} values for {len(f)} frequencies")
    if any(b <= a for a, b in zip(f[:-1], f[1:])):
        raise EnvError(f"{key.rsplit('.', 1)[0]}.frequency_hz: must increase, got {list(f)!r}")
    return Breakpoints(f, tuple(v * scale for v in s))


def profile_from_dict(data: dict[str, Any], source: str = "") -> Profile:
    """A Profile from a parsed breakpoint-profile TOML document (docs/profiles.md).

    Parameters
    ----------
    data : dict
        keys name, description, units ("g": PSD in g^2/Hz and tones in g peak; "m/s^2":
        (m/s^2)^2/Hz and m/s^2 peak), [random] (frequency_hz, and psd for every axis or x, y, z),
        [[tone]] (frequency_hz, amplitude: one peak value or three, label), tone_width_fraction.
    source : str, optional
        where it was read from, for messages.

    Returns
    -------
    Profile
        in SI.

    Raises
    ------
    EnvError
        naming the key and the reason.
    """
    tomlfile.check_keys("", data, sorted(_TOP), EnvError)
    name = data.get("name", Path(source).stem if source else "profile")
    if not isinstance(name, str) or not name:
        raise EnvError("name: expected a non-empty string")
    units = data.get("units")
    if units not in UNITS:
        raise EnvError(f"units: required, one of {', '.join(repr(u) for u in UNITS)}, got {units!r}")
    unit = UNITS[units]
    random: dict[str, Breakpoints] = {}
    if "random" in data:
        r = tomlfile.check_keys("random", data["random"], sorted(_RANDOM), EnvError)
        f = _rows("random.frequency_hz", r.get("frequency_hz"))
        if "psd" in r and any(a in r for a in AXES):
            raise EnvError("random: give psd (every axis) or x, y, z, not both")
        given = {a: r["psd"] for a in AXES} if "psd" in r else {a: r[a] for a in AXES if a in r}
        if not given:
            raise EnvError("random: no psd, x, y or z values")
        for a, v in given.items():
            key = f"random.{'psd' if 'psd' in r else a}"
            random[a] = _breakpoints(key, f, _rows(key, v, len(f)), unit * unit)
    tones = []
    items = data.get("tone", [])
    if not isinstance(items, list):
        raise EnvError("tone: expected an array of tables ([[tone]])")
    for i, t in enumerate(items):
        key = f"tone[{i}]"
        tomlfile.check_keys(key, t, sorted(_TONE), EnvError)
        f0 = tomlfile.real(f"{key}.frequency_hz", t.get("frequency_hz"), EnvError, positive=True)
        amp = t.get("amplitude")
        amps = [amp] * 3 if not isinstance(amp, list) else amp
        a3 = _rows(f"{key}.amplitude", amps, 3, positive=False)
        if min(a3) < 0:
            raise EnvError(f"{key}.amplitude: a peak amplitude cannot be negative, got {amp!r}")
        tones.append(Tone(f0, (a3[0] * unit, a3[1] * unit, a3[2] * unit), str(t.get("label", ""))))
    width = tomlfile.real("tone_width_fraction", data.get("tone_width_fraction", TONE_WIDTH_FRACTION), EnvError)
    if not 1e-6 <= width <= 0.25:
        raise EnvError(f"tone_width_fraction: {width!r} is outside [1e-6, 0.25]")
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise EnvError("description: expected a string")
    return Profile(name, random, tuple(tones), desc, width)


def is_profile(data: dict[str, Any]) -> bool:
    """Whether a parsed TOML document is a breakpoint profile (it has ``units``, [random] or [[tone]])."""
    return any(k in data for k in ("units", "random", "tone"))


def _numbers(values) -> str:
    return "[" + ", ".join(f"{v:.10g}" for v in values) + "]"


def profile_toml_text(profile: Profile, units: str = "g") -> str:
    """The breakpoint-profile TOML of `profile` (profile_from_dict reads it back).

    Parameters
    ----------
    profile : Profile
        the profile.
    units : str, optional
        "g" (g^2/Hz, g peak) or "m/s^2".

    Returns
    -------
    str
        the document, its grms per axis in a comment.

    Raises
    ------
    EnvError
        for unknown units, or random parts of the axes on different breakpoint frequencies.
    """
    if units not in UNITS:
        raise EnvError(f"units: one of {', '.join(UNITS)}, got {units!r}")
    u = UNITS[units]
    g = profile.grms()
    out = [
        f"# {profile.description}" if profile.description else "# vibration profile",
        f"# overall grms x / y / z: {g[0]:.4g} / {g[1]:.4g} / {g[2]:.4g} (random and tones)",
        f"name = {profile.name!r}".replace("'", '"'),
        f"units = {units!r}".replace("'", '"'),
        f"tone_width_fraction = {profile.tone_width_fraction:.10g}",
    ]
    if profile.random:
        freqs = {bp.frequency_hz for bp in profile.random.values()}
        if len(freqs) > 1:
            raise EnvError("random: the axes' profiles have different breakpoints; write one file per axis")
        out += ["", "[random]", f"frequency_hz = {_numbers(next(iter(freqs)))}"]
        for a in AXES:
            if a in profile.random:
                out.append(f"{a} = {_numbers(v / u**2 for v in profile.random[a].psd)}")
    for t in profile.tones:
        out += [
            "",
            "[[tone]]",
            f"frequency_hz = {t.frequency_hz:.10g}",
            f"amplitude = {_numbers(a / u for a in t.amplitude_m_s2)}",
        ]
        if t.label:
            out.append(f'label = "{t.label}"')
    return "\n".join(out) + "\n"


def read_profile(path: str | Path) -> Profile:
    """A breakpoint profile from its TOML file (profile_from_dict); EnvError naming the key for a
    file that cannot be read or a profile that is invalid."""
    data, source = tomlfile.read(path, (), "profile", EnvError)
    return profile_from_dict(data, source)


# --------------------------------------------------------------------------- freq,x,y,z PSD tables


def is_psd_table(path: Path) -> bool:
    """Whether a CSV file's first row (comments left out) is a ``freq,x,y,z`` header."""
    try:
        with open(path, encoding="utf-8") as fh:
            for line in fh:
                if line.strip() and not line.lstrip().startswith("#"):
                    return [c.strip().lower() for c in line.split(",")][:1] == ["freq"]
    except (OSError, UnicodeDecodeError):
        return False
    return False


def read_psd_table(path: str | Path, name: str | None = None) -> Environment:
    """An environment from a ``freq,x,y,z`` table: the single-sided PSD of the specific force on
    each vehicle axis, (m/s^2)^2/Hz, linear between rows, zero outside them; axes independent.

    Parameters
    ----------
    path : str or Path
        the CSV file: an optional header ``freq,x,y,z``, then rows of four numbers (Hz, then PSDs).
    name : str or None, optional
        the environment's name (default the file's stem).

    Returns
    -------
    Environment
        a table part (E-3).

    Raises
    ------
    EnvError
        naming the row and the reason: not four numbers, negative PSD, frequencies not increasing.
    """
    path = files.check_input(path, "psd table", EnvError)
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise EnvError(f"{path}: cannot read ({exc})") from None
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    if rows and rows[0][0].strip().lower() == "freq":
        rows = rows[1:]
    if not 2 <= len(rows) <= MAX_ROWS:
        raise EnvError(f"{path}: need between 2 and {MAX_ROWS} rows of freq,x,y,z, got {len(rows)}")
    table = np.empty((len(rows), 4))
    for r, row in enumerate(rows):
        if len(row) != 4:
            raise EnvError(f"{path}: row {r + 1}: expected 4 cells freq,x,y,z, got {len(row)}")
        try:
            table[r] = [float(c) for c in row]
        except ValueError:
            raise EnvError(f"{path}: row {r + 1}: {row!r} are not four numbers") from None
    if not np.all(np.isfinite(table)):
        raise EnvError(f"{path}: NaN or infinite entries")
    if np.any(table[:, 1:] < 0):
        r = int(np.nonzero(np.any(table[:, 1:] < 0, axis=1))[0][0])
        raise EnvError(f"{path}: row {r + 1}: a PSD cannot be negative")
    f = table[:, 0]
    if f[0] < 0 or np.any(np.diff(f) <= 0):
        raise EnvError(f"{path}: freq must be non-negative and increasing")
    csd = np.zeros((len(f), 6, 6), complex)
    for i in range(3):
        csd[:, 3 + i, 3 + i] = table[:, 1 + i]
    return Environment(name=name or Path(path).stem, table=Table(f, csd, str(path)), source=str(path))


def psd_table_text(env: Environment, frequency_hz: np.ndarray | None = None) -> str:
    """The ``freq,x,y,z`` table (17 significant digits) of an environment's specific-force
    auto-spectra, (m/s^2)^2/Hz, at frequency_hz (default the environment's own grid, which resolves
    its peaks); rates and cross-spectra are not written (the format has none). EnvError for rows
    that are not increasing and positive."""
    f = env.grid_hz() if frequency_hz is None else np.asarray(frequency_hz, float)
    if f.ndim != 1 or len(f) < 2 or np.any(np.diff(f) <= 0) or f[0] < 0:
        raise EnvError("frequency_hz: expected increasing, non-negative rows")
    s = np.real(np.einsum("kii->ki", env.csd_hz(f)))[:, 3:]
    lines = ["freq,x,y,z"] + [",".join(f"{v:.17g}" for v in (fk, *sk)) for fk, sk in zip(f, s)]
    return "\n".join(lines) + "\n"


def grms_of(profile: Breakpoints) -> float:
    """sqrt of a breakpoint profile's area: its grms when its values are g^2/Hz (P-2)."""
    return math.sqrt(profile.area)


def format_profile(profile: Profile) -> str:
    """A text summary of a profile in the field's units: its tones (Hz, g peak per axis), its
    random breakpoints (Hz, g^2/Hz per axis) and the overall grms per axis.

    Parameters
    ----------
    profile : Profile
        the profile.

    Returns
    -------
    str
        lines of text (tdfg.report.table).
    """
    from tdfg import report

    g, g2 = STANDARD_GRAVITY_M_S2, STANDARD_GRAVITY_M_S2**2
    out = [profile.name, profile.description] if profile.description else [profile.name]
    if profile.tones:
        rows = [[t.label, t.frequency_hz, *(a / g for a in t.amplitude_m_s2)] for t in profile.tones]
        out += [
            "",
            "sine tones (peak):",
            report.table(["tone", "Hz", "x g", "y g", "z g"], rows, ["", ".4g", ".4g", ".4g", ".4g"]),
        ]
    freqs = sorted({f for bp in profile.random.values() for f in bp.frequency_hz})
    if freqs:
        cols = [a for a in AXES if a in profile.random]
        rows = [[f, *(float(profile.random[a].raw_value(np.array([f]))[0]) / g2 for a in cols)] for f in freqs]
        out += [
            "",
            "random (log-log between rows):",
            report.table(["Hz", *(f"{a} g^2/Hz" for a in cols)], rows, [".4g"] + [".4g"] * len(cols)),
        ]
    r, tot = np.sqrt(profile.random_variance_m2_s4()) / g, profile.grms()
    out += ["", "grms x / y / z: random {:.4g} / {:.4g} / {:.4g}; total {:.4g} / {:.4g} / {:.4g}".format(*r, *tot)]
    return "\n".join(out)


def profile_summary(profile: Profile) -> dict:
    """A profile as plain data in the field's units: name, description, grms per axis, tones
    (Hz, g peak per axis) and random breakpoints (Hz, g^2/Hz per axis).

    Parameters
    ----------
    profile : Profile
        the profile.

    Returns
    -------
    dict
    """
    g, g2 = STANDARD_GRAVITY_M_S2, STANDARD_GRAVITY_M_S2**2
    return {
        "name": profile.name,
        "description": profile.description,
        "grms": dict(zip(AXES, profile.grms().tolist())),
        "tones": [
            {"label": t.label, "frequency_hz": t.frequency_hz, "peak_g": [a / g for a in t.amplitude_m_s2]}
            for t in profile.tones
        ],
        "random_g2_hz": {
            a: {"frequency_hz": list(bp.frequency_hz), "psd": [v / g2 for v in bp.psd]}
            for a, bp in profile.random.items()
        },
    }

"""One cross-check of the error model, from its run to its row: what a run simulates (Setup), what
a check is (Check), a run's drift and its standard error, a check's result and its columns.

Tolerance: Check.rel_tol of the analytic value (1 %, the first-order model's validity, unless a
measured remainder is documented with the check) plus three standard errors of the simulated
drift, the standard error taken from the spread, over five equal segments, of the
residual of a least-squares fit (constant, ramp, the motion's and the spin's frequencies and second
harmonics, the spin's sidebands m N +- k w; for a rate ramp also its square, and the constant
read at the ramp's zero crossing); for a run that is one whole period of a many-line realisation,
rel_tol alone. A check that takes the difference of two runs (a pair, or a run less its baseline)
fits the difference series, sample by sample on their shared time base (Reading, difference), as
one reading: what the runs share cancels in it, and its standard error is the difference's own.
The checks themselves, and the sessions that run them, are tdfg.crosscheck's.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel
from tdfg import motion as mo
from tdfg.closedloop import ClosedLoop
from tdfg.errors import TdfgValueError
from tdfg.gyro import Gyro
from tdfg.loop import LoopDesign
from tdfg.model import ModelOptions
from tdfg.units import DEG_HR_PER_RAD_S

SEGMENTS = 5


CrossCheckError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


@dataclass(frozen=True)
class Setup:
    """What one run of a check simulates. With `density` (a one-sided cross-spectral density per
    rad/s, 6 x 6, and its frequency grid) the analytic side is the spectral prediction, and the
    motion is one realisation of it."""

    gyro: Gyro
    loop: LoopDesign
    motion: mo.Motion
    options: ModelOptions = field(default_factory=lambda: ModelOptions(platform="driven"))
    spin_rate_rad_s: float | None = None
    density: Callable[[float], np.ndarray] | None = None
    grid_rad_s: np.ndarray | None = None
    harmonics: int = 2  # of the motion's frequencies, that the fit removes (a rectifying mechanism makes all)

    def __post_init__(self) -> None:
        if (self.density is None) != (self.grid_rad_s is None):
            raise CrossCheckError("Setup: density and grid_rad_s go together (the spectrum and its grid)")


@dataclass(frozen=True, kw_only=True)
class Check:
    """One mechanism's excitation, at two levels a decade apart.

    The drift used is (run(+1) - run(-1)) / 2 when `paired`, else run(+1) (less a run at level 0
    when `baseline`).

    Parameters
    ----------
    mechanism : str
        The error-model mechanism checked (a name of tdfg.errormodel.MECHANISMS).
    axis : int
        The output axis read: 0 (x) or 1 (y).
    excitation : str
        What the runs do, in words (the table's column).
    levels : tuple of (float, float)
        The excitation's two levels, a decade apart, in the unit `excitation` names (rad/s,
        rad/s^2, m, or dimensionless).
    exponent : float
        How the mechanism scales with the level (2: quadratic).
    setup : callable
        ``setup(base_gyro, level, sign, duration_s) -> Setup``: the run at one level and sign.
    duration_s : float, optional
        Measured seconds per run (default 0.2; half when quick).
    paired : bool, optional
        Use the half difference of the runs at sign +1 and -1 (default True).
    note : str, optional
        What the check shows, and any measured remainder.
    baseline : bool, optional
        Subtract a run at level 0 (e.g. torquer asymmetry a = 0).
    whole_period : bool, optional
        The run is one whole period of a realisation with many lines: the window mean is exact
        and the segment spread (dominated by intermodulation the fit cannot remove) is no error
        estimate, so `rel_tol` alone is the tolerance.
    rel_tol : float, optional
        The model's validity for this check, relative to the analytic total: what it leaves out
        (second-order products). Default 0.01.
    """

    mechanism: str
    axis: int
    excitation: str
    levels: tuple[float, float]
    exponent: float
    setup: Callable
    duration_s: float = 0.2
    paired: bool = True
    note: str = ""
    baseline: bool = False
    whole_period: bool = False
    rel_tol: float = 0.01


@dataclass
class CheckResult:
    """One check of the error model against the simulation: what tdfg.cross_check returns a list of.

    Parameters
    ----------
    check : Check
        the check (mechanism, motion, levels, tolerance).
    levels : list of float
        the motion levels run (two: the exponent is measured between them).
    simulated_rad_s, std_error_rad_s : list of float
        the simulated drift on the check's axis per level, rad/s, and its standard error.
    analytic_rad_s : list of float
        the error model's total of all mechanisms on that axis per level, rad/s.
    mechanism_rad_s : list of float
        the checked mechanism alone per level, rad/s.
    """

    check: Check
    levels: list = field(default_factory=list)
    simulated_rad_s: list = field(default_factory=list)
    std_error_rad_s: list = field(default_factory=list)
    analytic_rad_s: list = field(default_factory=list)  # total of all mechanisms, on the check's axis
    mechanism_rad_s: list = field(default_factory=list)  # the checked mechanism alone

    @property
    def ratio(self) -> float:
        return self.simulated_rad_s[-1] / self.analytic_rad_s[-1]

    @property
    def share(self) -> float:
        """The checked mechanism's share of the analytic axis total (at the higher level)."""
        return self.mechanism_rad_s[-1] / self.analytic_rad_s[-1]

    @property
    def exponent_simulated(self) -> float:
        s0, s1 = self.simulated_rad_s
        l0, l1 = self.levels
        return math.log(abs(s1 / s0)) / math.log(l1 / l0)

    def within_tolerance(self) -> bool:
        """Whether every level agrees: abs(simulated - analytic) <= rel_tol abs(analytic) + 3 standard
        errors (no standard-error allowance for a whole-period check, whose mean is exact).

        Returns
        -------
        bool
        """
        k = 0.0 if self.check.whole_period else 3.0
        return all(
            abs(s - a) <= self.check.rel_tol * abs(a) + k * e
            for s, a, e in zip(self.simulated_rad_s, self.analytic_rad_s, self.std_error_rad_s)
        )

    def row(self) -> list:
        """The values of HEADER's columns (the JSON and CSV files' row).

        Returns
        -------
        list
        """
        return [c.value(self) for c in COLUMNS if c.key is not None]


@dataclass(frozen=True)
class Column:
    """One column of a check's result: its key in the files (None: the table's alone), its title
    in the table (None: the files' alone), its value and its format in the table."""

    key: str | None
    title: str | None
    value: Callable[[CheckResult], object]
    format: str = ""


def _deg_hr(values: list) -> float:
    return values[-1] * DEG_HR_PER_RAD_S


COLUMNS = (
    Column(key="mechanism", title="term", value=lambda r: r.check.mechanism),
    Column(key="axis", title="axis", value=lambda r: "xy"[r.check.axis]),
    Column(key="excitation", title="excitation", value=lambda r: r.check.excitation),
    Column(key="level", title="level", value=lambda r: r.levels[-1], format=".3g"),
    Column(
        key="analytic_total_deg_hr", title="analytic deg/hr", value=lambda r: _deg_hr(r.analytic_rad_s), format=".4f"
    ),
    Column(key="analytic_term_deg_hr", title="(term alone)", value=lambda r: _deg_hr(r.mechanism_rad_s), format=".4f"),
    Column(key="share", title="share", value=lambda r: r.share, format=".3f"),
    Column(key="simulated_deg_hr", title="simulated deg/hr", value=lambda r: _deg_hr(r.simulated_rad_s), format=".4f"),
    Column(key="sim_std_error_deg_hr", title=None, value=lambda r: _deg_hr(r.std_error_rad_s)),
    Column(
        key="ratio_low_level",
        title="ratio (low)",
        value=lambda r: r.simulated_rad_s[0] / r.analytic_rad_s[0],
        format=".4f",
    ),
    Column(key="ratio", title="ratio", value=lambda r: r.ratio, format=".4f"),
    Column(key="exponent_expected", title=None, value=lambda r: r.check.exponent),
    Column(key="exponent_simulated", title=None, value=lambda r: r.exponent_simulated),
    Column(key=None, title="scaling", value=lambda r: f"{r.exponent_simulated:.3f} (exp. {r.check.exponent:g})"),
    Column(key="verdict", title="verdict", value=lambda r: "ok" if r.within_tolerance() else "FAIL"),
)
#: The columns of the JSON and CSV files (CheckResult.row).
HEADER = [c.key for c in COLUMNS if c.key is not None]


def simulate_run(
    setup: Callable, base: Gyro, level: float, sign: int, duration_s: float, timestep_s: float | None = None
):
    """One run of a check, from what keys it (a runner task): ``_simulate`` of ``setup(base, level,
    sign, duration_s)``, at `timestep_s` when given."""
    st = setup(base, level, sign, duration_s)
    if timestep_s is not None:
        st = dataclasses.replace(st, options=dataclasses.replace(st.options, timestep_s=timestep_s))
    return _simulate(st, duration_s)


def _simulate(st: Setup, duration_s: float):
    cl = ClosedLoop(st.gyro, st.loop, st.options)
    res = cl.run(st.motion, duration_s, spin_rate_rad_s=st.spin_rate_rad_s, record=True)
    a = res.arrays()
    keep = a["time_s"] > res.settle_s + 1e-12
    dt = float(np.median(np.diff(a["time_s"])))
    t = a["time_s"][keep] - dt / 2
    rate_err = (a["indicated_increment_rad"][keep] - a["true_increment_rad"][keep, :2]) / dt
    grav = st.options.gravity_m_s2
    motion = [c.frequency_rad_s for c in st.motion.components(grav) if c.frequency_rad_s > 0]
    freqs = [k * w for w in motion for k in range(1, st.harmonics + 1)]
    # and the spin frequency with its second harmonic (the 2N wobble), where the output resolves it
    spin = st.gyro.spin_rate(st.spin_rate_rad_s)
    if 2 * spin < math.pi / dt:
        freqs += [spin, 2 * spin]
        if st.density is None:  # and their sidebands m N +- k w, the spin's lines modulated by the motion
            sidebands = (m * spin + s * k * w for m in (1, 2) for w in motion for k in (1, 2) for s in (1, -1))
            freqs += [f for f in sidebands if 0 < f < math.pi / dt]
    t_ref = st.motion.ramp_centre_s()
    readings = [Reading(t, rate_err[:, k], tuple(freqs), t_ref) for k in (0, 1)]
    sim = [(*r.drift_and_error(), r) for r in readings]  # (drift, standard error, the reading) per axis
    if st.density is not None and st.grid_rad_s is not None:  # predict from the spectrum, not the realisation
        terms = errormodel.error_terms(
            st.gyro,
            st.loop,
            None,
            spectrum=env_mod.Spectrum.tabulate(st.density, st.grid_rad_s),
            spin_rate_rad_s=st.spin_rate_rad_s,
            gravity_m_s2=grav,
            compliance_model=st.options.compliance_model,
        )
    else:
        terms = errormodel.error_terms(
            st.gyro,
            st.loop,
            st.motion,
            spin_rate_rad_s=st.spin_rate_rad_s,
            gravity_m_s2=grav,
            compliance_model=st.options.compliance_model,  # the simulated rotor's, sprung or quasi-static
        )
    return sim, terms


@dataclass(frozen=True)
class Reading:
    """One run's output error on one axis and what its fit needs: the sample times (s), the rate
    error (rad/s), the frequencies the fit removes (rad/s, each harmonic listed) and the ramp's zero
    crossing (s; None: no ramp, the window's mean time)."""

    time_s: np.ndarray
    error_rad_s: np.ndarray
    freqs_rad_s: tuple
    t_ref_s: float | None = None

    def drift_and_error(self) -> tuple[float, float]:
        """(drift, standard error), rad/s: _drift_and_error of the reading."""
        return _drift_and_error(self.time_s, self.error_rad_s, list(self.freqs_rad_s), self.t_ref_s, harmonics=(1,))


def difference(a: Reading, b: Reading, scale: float = 1.0) -> Reading:
    """scale (a - b), sample by sample, as one reading: the fit removes both runs' frequencies. The
    runs must share their time base and ramp centre (a CrossCheckError otherwise: no difference of
    samples taken at different times)."""
    if a.time_s.shape != b.time_s.shape or not np.array_equal(a.time_s, b.time_s):
        raise CrossCheckError(
            f"difference: the runs' time bases differ ({a.time_s.size} and {b.time_s.size} samples"
            f" from {a.time_s[:1]} and {b.time_s[:1]} s); a sample-by-sample difference needs one"
        )
    if a.t_ref_s != b.t_ref_s:
        raise CrossCheckError(f"difference: the runs' ramp centres differ ({a.t_ref_s} and {b.t_ref_s} s)")
    freqs = tuple(dict.fromkeys(a.freqs_rad_s + b.freqs_rad_s))
    return Reading(a.time_s, scale * (a.error_rad_s - b.error_rad_s), freqs, a.t_ref_s)


def _drift_and_error(
    t: np.ndarray, err: np.ndarray, freqs: list[float], t_ref: float | None = None, harmonics: tuple = (1, 2)
) -> tuple[float, float]:
    """The drift as the constant of a least-squares fit err = c + d (t - t_ref) + cos and sin terms
    at `freqs` times each of `harmonics` (the mean for whole periods, and
    unbiased otherwise), and its standard error from the residual's spread over SEGMENTS segments.
    t_ref is the window's mean time, or for a rate ramp its zero crossing, where the closed form
    gives the drift: the recorded window starts at the first output sample after the settling, up
    to one output interval off the ramp's centre, and a ramping error read at the window's mean
    would carry its slope times that offset (0.013 deg/hr on the misalignment ramp row). A ramp
    also gets a quadratic term: the products of the growing rate with itself, which the pair of
    runs cancels but which would otherwise dominate each run's residual and its standard error."""
    t0 = t.mean() if t_ref is None else t_ref
    cols = [np.ones_like(t), t - t0]  # a linear term absorbs what a rate ramp makes ramp
    if t_ref is not None:  # and a quadratic one what it makes grow as its square (even in the ramp)
        cols.append((t - t0) ** 2)
    for w in freqs:
        for k in harmonics:
            cols += [np.cos(k * w * t), np.sin(k * w * t)]
    basis = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(basis, err, rcond=None)
    resid = err - basis @ coef
    seg = np.array([s.mean() for s in np.array_split(resid, SEGMENTS)])
    return float(coef[0]), float(seg.std(ddof=1) / math.sqrt(SEGMENTS))


def table(results: list[CheckResult]) -> str:
    """The terminal table of `results` (tdfg.report.table): the titled COLUMNS."""
    from tdfg import report

    shown = [c for c in COLUMNS if c.title is not None]
    return report.table(
        [c.title or "" for c in shown], [[c.value(r) for c in shown] for r in results], [c.format for c in shown]
    )

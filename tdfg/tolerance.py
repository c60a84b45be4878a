"""Build tolerances: a population of gyros around a design, each sample valid or refused with its reason.

A tolerance description (TOML, beside the gyro) gives each build parameter of PARAMETERS a
distribution of its deviation from the design, SI with the unit in every key (docs/yield.md):

    [com_offset_m]
    distribution = "normal"      # normal: mean_<unit>, sigma_<unit>
    sigma_m = 1.0e-6
    [stiffness_error_ratio]
    distribution = "uniform"     # uniform: mean_<unit>, half_width_<unit> (mean +- half_width)
    half_width_ratio = 1.0e-3
    [torquer_asymmetry_ratio]
    distribution = "bound"       # bound: mean_<unit>, bound_<unit>: every part at one of its limits

A bound is a limit with no distribution known: the population puts each part at mean - bound or
mean + bound with equal chance (the worst a part within the limit can be, for these closed forms
in which every mechanism grows with the deviation's size).

Sampling is seeded and reproducible (same seed, same population, bit for bit): pseudo-random
(numpy's PCG64) or scrambled Sobol points (scipy.stats.qmc), mapped through each distribution's
inverse CDF. ``screen`` builds every sample into a gyro and its loop (tdfg.gyro.validate,
tdfg.loop.check_stability) and counts those refused, with the reason, never dropping one.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy import special
from scipy.stats import qmc

from tdfg import loop as loop_mod
from tdfg import registry, tomlfile
from tdfg.errors import TdfgValueError
from tdfg.gyro import Gyro, GyroError


class ToleranceError(TdfgValueError):
    """An invalid tolerance description or sampling request; the message names the key."""


@dataclass(frozen=True)
class Parameter:
    """A build parameter: its name (the unit its last part), what it changes, and its plausible span."""

    name: str
    unit: str
    meaning: str
    span: float  # |mean| + 8 x width must stay within this (far beyond any build)


PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        Parameter("com_offset_m", "m", "rotor centre of mass along the spin axis, added to the design's", 0.01),
        Parameter("stiffness_error_ratio", "ratio", "every hinge's stiffness times (1 + x): the tuning error", 0.5),
        Parameter(
            "gimbal_inertia_mismatch_kg_m2",
            "kg_m2",
            "each gimbal's A_g - B_g: A_g + x/2, B_g - x/2 (tuning kept, H_c changed)",
            1e-3,
        ),
        Parameter("torquer_asymmetry_ratio", "ratio", "the torquer's (SF+ - SF-)/SF, added to the loop's", 0.1),
        Parameter("loop_gain_error_ratio", "ratio", "the rebalance loop's gain (Fd and Fc) times (1 + x)", 0.5),
        Parameter("radial_compliance_m_per_n", "m_per_n", "rotor suspension compliance across the spin axis", 1e-3),
        Parameter("axial_compliance_m_per_n", "m_per_n", "rotor suspension compliance along the spin axis", 1e-3),
        Parameter(
            "input_axis_misalignment_rad",
            "rad",
            "the input axes turned about the spin axis in the case (cross-axis sensitivity only)",
            0.1,
        ),
    )
}
#: Build parameters that are not offered, with the reason the loader gives (docs/yield.md, "What
#: the fast path does not hold").
NOT_OFFERED = {
    "hinge_angle_error_rad": (
        "not offered: the closed forms average over the spin, and a gimbal's hinge-angle error acts "
        "through the twice-spin (2N) torque its spacing no longer cancels; that torque rectifies only "
        "under case motion near 2N, for which no closed form is verified here; at rest it is second "
        "order (0.01 rad on one SDG-1 gimbal: the exact tuned speed 0.2 d^2 = 2e-5 relative, the "
        "dividing-head reading 1e-12 rad/s, 1e-8 of the g drift: benchmarks/hinge_angle.py)"
    ),
}
DISTRIBUTIONS = ("normal", "uniform", "bound")
_WIDTH = {"normal": "sigma", "uniform": "half_width", "bound": "bound"}


@dataclass(frozen=True)
class Tolerance:
    """One parameter's distribution: its mean and width (sigma, half width or bound), SI."""

    parameter: str
    distribution: str
    mean: float
    width: float

    @property
    def std(self) -> float:
        """The standard deviation, SI: sigma; half_width / sqrt(3); bound."""
        return {"normal": 1.0, "uniform": 1.0 / math.sqrt(3.0), "bound": 1.0}[self.distribution] * self.width

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The values at the quantiles u in (0, 1) (the inverse CDF; a bound: -width below 1/2)."""
        u = np.asarray(u, float)
        if self.distribution == "normal":
            return self.mean + self.width * special.ndtri(np.clip(u, 1e-15, 1 - 1e-15))
        if self.distribution == "uniform":
            return self.mean + self.width * (2.0 * u - 1.0)
        return self.mean + self.width * np.where(u < 0.5, -1.0, 1.0)

    def scaled(self, factor: float) -> Tolerance:
        """The same distribution with its width times `factor`."""
        return dataclasses.replace(self, width=self.width * factor)

    def describe(self) -> str:
        unit = PARAMETERS[self.parameter].unit
        return f"{self.distribution}, mean {self.mean:g} {unit}, {_WIDTH[self.distribution]} {self.width:g} {unit}"


@dataclass(frozen=True)
class ToleranceSet:
    """The tolerances of a build, in the order given (one column of a population each)."""

    tolerances: tuple[Tolerance, ...]
    source: str = ""

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(t.parameter for t in self.tolerances)

    def __getitem__(self, name: str) -> Tolerance:
        for t in self.tolerances:
            if t.parameter == name:
                return t
        raise KeyError(name)

    def scaled(self, factors) -> ToleranceSet:
        """Each width times its factor (a mapping name -> factor, or a sequence in order)."""
        if isinstance(factors, dict):
            return ToleranceSet(tuple(t.scaled(factors.get(t.parameter, 1.0)) for t in self.tolerances), self.source)
        return ToleranceSet(tuple(t.scaled(float(f)) for t, f in zip(self.tolerances, factors)), self.source)

    def at_mean(self, names) -> ToleranceSet:
        """The set with the tolerances `names` held at their mean (width 0)."""
        return ToleranceSet(tuple(t.scaled(0.0) if t.parameter in names else t for t in self.tolerances), self.source)


def tolerances_from_dict(data: dict[str, Any], source: str = "") -> ToleranceSet:
    """Validate a parsed tolerance description (module docstring) into a ToleranceSet.

    Parameters
    ----------
    data : dict
        One table per parameter of PARAMETERS.
    source : str, optional
        Where it was read from (messages).

    Returns
    -------
    ToleranceSet

    Raises
    ------
    ToleranceError
        For a parameter not offered (NOT_OFFERED, with its reason), an unknown parameter or key,
        a missing or unknown distribution, a width that is not
        a positive finite number (a bound or uniform of width 0 is a fixed value: give none), a
        mean and width beyond the parameter's plausible span, or no parameter at all.
    """
    for name in data:
        if name in NOT_OFFERED:
            raise ToleranceError(f"{name}: {NOT_OFFERED[name]}")
    tomlfile.check_keys("", data, tuple(PARAMETERS), ToleranceError)
    if not data:
        raise ToleranceError(f"{source or 'tolerances'}: no parameter given (known: {', '.join(PARAMETERS)})")
    out = []
    for name, table in data.items():
        p = PARAMETERS[name]
        if not isinstance(table, dict):
            raise ToleranceError(f"{name}: expected a table, got {type(table).__name__}")
        dist = table.get("distribution")
        if dist not in DISTRIBUTIONS:
            raise ToleranceError(f"{name}.distribution: expected one of {', '.join(DISTRIBUTIONS)}, got {dist!r}")
        width_key, mean_key = f"{_WIDTH[dist]}_{p.unit}", f"mean_{p.unit}"
        tomlfile.check_keys(name, table, ("distribution", mean_key, width_key), ToleranceError)
        if width_key not in table:
            raise ToleranceError(f"{name}.{width_key}: required for a {dist} distribution")
        width = tomlfile.real(f"{name}.{width_key}", table[width_key], ToleranceError, positive=True)
        mean = tomlfile.real(f"{name}.{mean_key}", table.get(mean_key, 0.0), ToleranceError)
        if abs(mean) + 8 * width > p.span:
            raise ToleranceError(
                f"{name}: mean {mean:g} and {_WIDTH[dist]} {width:g} {p.unit} reach beyond the plausible span "
                f"{p.span:g} {p.unit} of any build"
            )
        out.append(Tolerance(name, dist, mean, width))
    return ToleranceSet(tuple(out), source)


def load_tolerances(spec: str | Path) -> ToleranceSet:
    """A tolerance description from a TOML file (tolerances_from_dict).

    Parameters
    ----------
    spec : str or Path
        The file.

    Returns
    -------
    ToleranceSet

    Raises
    ------
    ToleranceError
        For a file that cannot be read or parsed, or a description tolerances_from_dict refuses.
    """
    data, source = tomlfile.read(spec, (), "tolerances", ToleranceError)
    return tolerances_from_dict(data, source)


# --------------------------------------------------------------------------- sampling

SAMPLINGS = registry.SAMPLINGS


def unit_samples(n: int, d: int, seed: int, sampling: str = "random") -> np.ndarray:
    """(n, d) points in (0, 1)^d: seeded PCG64 draws, or scrambled Sobol points (scipy.stats.qmc),
    seeded likewise; the same arguments give the same points bit for bit."""
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 10_000_000:
        raise ToleranceError(f"samples: a whole number from 1 to 10000000, got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
        raise ToleranceError(f"seed: a whole number >= 0, got {seed!r}")
    if sampling == "random":
        return np.random.Generator(np.random.PCG64(seed)).random((n, d))
    if sampling == "sobol":
        with warnings.catch_warnings():  # balance properties hold best at 2^m points; any n is valid
            warnings.simplefilter("ignore", UserWarning)
            return qmc.Sobol(d, scramble=True, seed=np.random.Generator(np.random.PCG64(seed))).random(n)
    raise ToleranceError(f"sampling: {sampling!r} unknown (known: {', '.join(SAMPLINGS)})")


@dataclass(frozen=True)
class Population:
    """Sampled deviations: values[name] (n,) SI per tolerance (the mean for a parameter not given)."""

    tolerances: ToleranceSet
    values: dict[str, np.ndarray]
    seed: int
    sampling: str

    @property
    def size(self) -> int:
        return len(next(iter(self.values.values())))

    def value(self, name: str) -> np.ndarray:
        """The deviations of parameter `name` (zeros where the set does not give it)."""
        return self.values.get(name, np.zeros(self.size))

    def row(self, i: int) -> dict[str, float]:
        return {k: float(v[i]) for k, v in self.values.items()}


def sample(tolerances: ToleranceSet, n: int, seed: int = 0, sampling: str = "random") -> Population:
    """`n` builds drawn from `tolerances` (unit_samples through each inverse CDF); `sampling` is one of
    SAMPLINGS; the same seed gives the same population. Raises ToleranceError for a count, seed or
    sampling that unit_samples refuses."""
    u = unit_samples(n, len(tolerances.tolerances), seed, sampling)
    return from_unit(tolerances, u, seed, sampling)


def from_unit(tolerances: ToleranceSet, u: np.ndarray, seed: int = 0, sampling: str = "given") -> Population:
    """The population at the unit points u (n, d), column j through tolerance j's inverse CDF."""
    vals = {t.parameter: t.ppf(u[:, j]) for j, t in enumerate(tolerances.tolerances)}
    return Population(tolerances, vals, seed, sampling)


# --------------------------------------------------------------------------- building the samples


def build(gyro: Gyro, loop: loop_mod.LoopDesign, deviations: dict[str, float]) -> tuple[Gyro, loop_mod.LoopDesign]:
    """The gyro and loop of one build: the design with `deviations` (PARAMETERS) applied; the loop
    is the design's electronics (made for the nominal gyro) with its gain and asymmetry errors.

    Raises GyroError (an invalid or untunable build) or LoopError (its loop refused)."""
    return built_gyro(gyro, deviations), built_loop(loop, deviations)


def built_gyro(gyro: Gyro, deviations: dict[str, float]) -> Gyro:
    """The design gyro with one build's deviations (PARAMETERS) applied (GyroError if invalid)."""
    d = {k: deviations.get(k, 0.0) for k in PARAMETERS}
    r, g, f = gyro.rotor, gyro.gimbal, gyro.flexure
    s = 1.0 + d["stiffness_error_ratio"]
    rotor: dict[str, Any] = {"com_offset_m": r.com_offset_m + d["com_offset_m"]}
    if "radial_compliance_m_per_n" in deviations or "axial_compliance_m_per_n" in deviations:
        base = np.diag(r.compliance_matrix()) if r.compliance_m_per_n else np.zeros(3)
        cr = base[0] + d["radial_compliance_m_per_n"]
        rotor["compliance_m_per_n"] = (
            cr,
            base[1] + d["radial_compliance_m_per_n"],
            base[2] + d["axial_compliance_m_per_n"],
        )
    built = gyro.replace(
        rotor=rotor,
        gimbal={
            "inner_axis_inertia_kg_m2": g.inner_axis_inertia_kg_m2 + d["gimbal_inertia_mismatch_kg_m2"] / 2,
            "outer_axis_inertia_kg_m2": g.outer_axis_inertia_kg_m2 - d["gimbal_inertia_mismatch_kg_m2"] / 2,
        },
        flexure={
            "inner_stiffness_n_m_per_rad": f.inner_stiffness_n_m_per_rad * s,
            "outer_stiffness_n_m_per_rad": f.outer_stiffness_n_m_per_rad * s,
        },
    )
    return built


def built_loop(loop: loop_mod.LoopDesign, deviations: dict[str, float]) -> loop_mod.LoopDesign:
    """The design's electronics (made for the nominal gyro) with one build's gain and asymmetry errors."""
    d = {k: deviations.get(k, 0.0) for k in PARAMETERS}
    gain = 1.0 + d["loop_gain_error_ratio"]
    lp = dataclasses.replace(
        loop,
        fd_num=tuple(c * gain for c in loop.fd_num),
        fc_num=tuple(c * gain for c in loop.fc_num),
        scale_factor_asymmetry=loop.scale_factor_asymmetry + d["torquer_asymmetry_ratio"],
    )
    return lp


def refusal_kind(exc: Exception, stage: str = "gyro") -> str:
    """The counted reason of a refusal at `stage` ('gyro': building the gyro, 'loop': its loop):
    'cannot tune', 'invalid build', 'loop unstable' or 'invalid loop'. (Every input refusal is one
    class, tdfg.errors.InputError, so the stage, not the class, tells a gyro's from a loop's.)"""
    text = str(exc)
    if stage == "loop":
        return "loop unstable" if ("unstable" in text or "under-damped" in text or "poles" in text) else "invalid loop"
    if "tune" in text or "stiffness" in text:
        return "cannot tune"
    return "invalid build"


@dataclass
class Screened:
    """Which samples are valid builds; refused ones with their reason (first message per reason)."""

    valid: np.ndarray  # (n,) bool
    reasons: list[str]  # (n,) '' for a valid sample
    examples: dict[str, str]

    def counts(self) -> dict[str, int]:
        return dict(Counter(r for r in self.reasons if r))


def screen(gyro: Gyro, loop: loop_mod.LoopDesign, population: Population) -> Screened:
    """Build every sample (build: tdfg.gyro.validate, LoopDesign's checks) and check its loop's
    closed-loop poles as tdfg.loop.check_stability does (batched: sampled_poles); count refusals.

    Parameters
    ----------
    gyro : Gyro
        The design.
    loop : LoopDesign
        The design's loop.
    population : Population
        The samples.

    Returns
    -------
    Screened
        The valid mask, each refused sample's reason and one message per reason.
    """
    n = population.size
    valid = np.ones(n, bool)
    reasons = [""] * n
    examples: dict[str, str] = {}
    plants = np.zeros((n, 5))
    for i in range(n):
        stage = "gyro"
        try:
            g = built_gyro(gyro, population.row(i))
            stage = "loop"
            built_loop(loop, population.row(i))
            pi, ph, _, pk, pd, plam = loop_mod._plant_matrices(g, g.motor.spin_rate_rad_s)
            plants[i] = (pi, ph, pk, pd, plam)
        except (GyroError, loop_mod.LoopError) as exc:
            valid[i] = False
            reasons[i] = refusal_kind(exc, stage)
            examples.setdefault(reasons[i], str(exc))
    idx = np.flatnonzero(valid)
    if len(idx):
        gain = 1.0 + population.value("loop_gain_error_ratio")[idx]
        poles = sampled_poles(loop, plants[idx], gain)
        for j, p in zip(idx, poles):
            why = _pole_fault(p, loop)
            if why:
                valid[j], reasons[j] = False, "loop unstable"
                examples.setdefault("loop unstable", f"loop {loop.name!r} of sample {j}: {why}")
    return Screened(valid, reasons, examples)


def _pole_fault(poles: np.ndarray, loop: loop_mod.LoopDesign) -> str:
    """check_stability's verdict on one set of poles ('' or the reason); NaN marks a pole at z = 0,
    which closed_loop_poles leaves out."""
    poles = poles[~np.isnan(poles)]
    if not np.all(np.isfinite(poles)):
        return "non-finite closed-loop poles"
    for p in poles:
        if p.real >= 0:
            return f"unstable: closed-loop pole at s = {p.real:.4g} {p.imag:+.4g}j rad/s"
    for p in poles:
        if abs(p) > 1e-9 and -p.real / abs(p) < loop.min_damping_ratio:
            return f"under-damped: pole {p.real:.4g} {p.imag:+.4g}j rad/s, damping ratio {-p.real / abs(p):.3f}"
    return ""


def sampled_poles(loop: loop_mod.LoopDesign, plants: np.ndarray, gain: np.ndarray) -> np.ndarray:
    """tdfg.loop.closed_loop_poles for many plants at once: plants (n, 5) = (I, H, K, D, lam) of
    tdfg.loop._plant_matrices, the design loop's controller with its output scaled by gain (n,)
    (scaling a transfer function's numerator scales its realisation's C and D, exactly so after a
    zero-order hold). Returns (n, m) continuous-equivalent poles ln(z) / T."""
    n = len(plants)
    i, h, k, d, lam = (plants[:, c][:, None, None] for c in range(5))
    r2, e2 = loop_mod.R2, np.eye(2)
    ac = np.zeros((n, 4, 4))
    ac[:, :2, 2:] = e2
    ac[:, 2:, :2] = -(k * e2 + lam * r2) / i
    ac[:, 2:, 2:] = -(d * e2 + h * r2) / i
    t = loop.sample_period_s
    aug = np.zeros((n, 6, 6))
    aug[:, :4, :4] = ac * t
    aug[:, 2:4, 4:] = e2 / i * t
    ex = _expm_batch(aug)
    ap, bp = ex[:, :4, :4], ex[:, :4, 4:]
    dl = loop_mod.discretise(loop)
    ns, dly = dl.nstate, loop.delay_samples
    a_c, b_c = dl.step[:ns, :ns], dl.step[:ns, ns:]
    c_c = gain[:, None, None] * dl.step[ns:, :ns]
    d_c = gain[:, None, None] * dl.step[ns:, ns:]
    nt = 4 + ns + 2 * dly
    big = np.zeros((n, nt, nt))
    m_row = np.zeros((n, 2, nt))
    m_row[:, :, :2] = d_c
    m_row[:, :, 4 : 4 + ns] = c_c
    u_row = m_row if dly == 0 else np.broadcast_to(np.eye(nt)[4 + ns + 2 * (dly - 1) : 4 + ns + 2 * dly], (n, 2, nt))
    big[:, :4, :4] = ap
    big[:, :4] -= bp @ u_row
    big[:, 4 : 4 + ns, :2] = b_c
    big[:, 4 : 4 + ns, 4 : 4 + ns] = a_c
    if dly > 0:
        big[:, 4 + ns : 4 + ns + 2] = m_row
        for j in range(1, dly):
            r = 4 + ns + 2 * j
            big[:, r : r + 2, r - 2 : r] = e2
    with np.errstate(all="ignore"):
        z = np.linalg.eigvals(big).astype(complex)
        return np.log(np.where(np.abs(z) > 1e-12, z, np.nan)) / t


def _expm_batch(m: np.ndarray) -> np.ndarray:
    """exp of each matrix of m (n, k, k): scaling and squaring with an order-18 Taylor series on
    the batch at once (its remainder below 1e-20 of the scaled norm 1/4); equal to
    scipy.linalg.expm to rounding (tests/test_yield.py through the poles)."""
    norm = float(np.max(np.abs(m).sum(axis=-2))) if m.size else 0.0
    sq = max(0, math.ceil(math.log2(norm / 0.25))) if norm > 0.25 else 0
    x = m / 2.0**sq
    term = np.broadcast_to(np.eye(m.shape[-1]), m.shape).copy()
    out = term.copy()
    for k in range(1, 19):
        term = term @ x / k
        out += term
    for _ in range(sq):
        out = out @ out
    return out

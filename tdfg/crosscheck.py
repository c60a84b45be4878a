"""Cross-checks of the closed-form error model (tdfg.errormodel), mechanism by mechanism.

Each check runs the multibody gyro under the motion that excites one mechanism, on the output axis
where that mechanism shows, at two excitation levels a decade apart. Runs are paired where a
symmetry separates the mechanism from what else the motion excites (the pair's half difference:
a term odd in the flipped quantity survives, scale-factor and other even terms cancel). The
simulated drift is compared with the analytic total on that axis (all mechanisms, so that what is
not isolated is still accounted for), and the measured scaling exponent with the expected one.
How a run's drift, its standard error and the tolerance are found: tdfg.crossrun.
"""

from __future__ import annotations

import math

import numpy as np

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg.closedloop import ClosedLoop
from tdfg.crossrun import COLUMNS, HEADER, Check, CheckResult, CrossCheckError, Setup, difference, simulate_run, table
from tdfg.environment.realisation import Realisation
from tdfg.gyro import Gyro
from tdfg.model import ModelOptions

__all__ = [
    "CHECKS",
    "COLUMNS",
    "HEADER",
    "Check",
    "CheckResult",
    "CrossCheckError",
    "Runs",
    "Setup",
    "band_density",
    "checks",
    "realisation",
    "rod_gyro",
    "cross_check",
    "run_check",
    "simulate_run",
    "table",
]


def _anisoinertia_low(base, level, sign, duration_s):
    g = base
    return Setup(g, loop_mod.loop_preset("25hz", g), mo.ConstantRate((0.0, level, sign * level)))


def _anisoinertia_high(base, level, sign, duration_s):
    g = base.replace(motor={"speed_loop_bandwidth_hz": 1.0})
    m = mo.AngularSine("y", level, 5.0) + mo.AngularSine("z", sign * level, 5.0)
    return Setup(g, loop_mod.loop_preset("50hz", g), m)


def _cross_coupling_dynamic(base, level, sign, duration_s):
    g = base
    m = mo.AngularSine("y", level, 10.0) + mo.AngularSine("z", sign * level, 10.0)
    return Setup(g, loop_mod.loop_preset("25hz", g), m)


def _compliance_full(base, level, sign, duration_s):
    k = (2e-7, 5e-8, 1e-7, 5e-8, 3e-7, 0.0, 1e-7, 0.0, 1e-6)  # rotor axes; spin-averages to diag(2.5, 2.5, 10)e-7
    g = base.replace(rotor={"compliance_m_per_n": k})
    m = mo.LinearSine("x", level, 20.0) + mo.LinearSine("z", level, 20.0, 0.0 if sign > 0 else math.pi)
    return Setup(g, loop_mod.loop_preset("25hz", g), m)


BAND_HZ = (2.0, 40.0)
DIRECTION = np.array([0.0, 1.0, 0.7 * np.exp(0.4j), 0.0, 0.0, 0.0])  # W_y, and W_z correlated with it


def band_density(rms_rad_s: float, sign: int, band_hz=BAND_HZ, direction=DIRECTION):
    """One-sided cross-spectral density (per rad/s) of a band-limited angular vibration: a Hann-shaped
    band on W_y, with W_z fully correlated (by default 0.7, +-0.4 rad ahead): rank one, S = s(w) v v^H."""
    lo, hi = (2 * math.pi * f for f in band_hz)
    v = direction * np.array([1, 1, sign, 1, 1, 1])
    scale = rms_rad_s**2 / ((hi - lo) / 2)  # the Hann shape integrates to (hi - lo)/2

    def density(w: float) -> np.ndarray:
        s_w = scale * math.sin(math.pi * (w - lo) / (hi - lo)) ** 2 if lo <= w <= hi else 0.0
        return s_w * np.outer(v, np.conj(v))

    return density, np.linspace(lo, hi, 4001)


def realisation(
    density, duration_s: float, rng_seed: int = 7, band_hz=BAND_HZ, sample_rate_hz: float = 5000.0
) -> mo.Motion:
    """A sample of the motion, one period of duration_s: lines k / duration_s in band_hz whose W
    phasors are U = sqrt(2 S dw) along the rank-one density's direction (its W_y column over
    sqrt(S_yy)), with random phases (fixed generator state), made by the environment's synthesis
    (tdfg.environment.Realisation.from_phasors) at sample_rate_hz and driven on a grid of half its
    sample period, so that a loop sampled at sample_rate_hz reads it at its grid points."""
    df = 1.0 / duration_s
    rng = np.random.default_rng(rng_seed)
    lines, phasors = [], []
    for k in range(math.ceil(band_hz[0] / df), math.floor(band_hz[1] / df) + 1):
        s_mat = density(2 * math.pi * (k * df))
        if s_mat[1, 1].real <= 0:
            continue
        u = (
            np.sqrt(2 * 2 * math.pi * df)
            * s_mat[:, 1]
            / math.sqrt(s_mat[1, 1].real)
            * np.exp(2j * math.pi * rng.random())
        )
        lines.append(k)
        phasors.append(np.concatenate([[0.0], u[1:3], np.zeros(3)]))  # W_y and W_z
    n = round(duration_s * sample_rate_hz)
    return Realisation.from_phasors(n, sample_rate_hz, np.array(lines), np.array(phasors)).motion(oversample=2)


def _random_band(base, level, sign, duration_s):
    g = base
    density, grid = band_density(level, sign)
    loop = loop_mod.loop_preset("25hz", g)
    m = realisation(density, duration_s, sample_rate_hz=loop.sample_rate_hz)
    return Setup(g, loop, m, density=density, grid_rad_s=grid)


# The anisoinertia row's band: low in the loop's bandwidth and W_z in phase with W_y, so that theta
# follows W quasi-statically and the cross coupling shows on x, not on the y axis read here.
BAND_ANISO_HZ = (2.0, 10.0)
DIRECTION_ANISO = np.array([0.0, 1.0, 0.7, 0.0, 0.0, 0.0])


def _random_band_aniso(base, level, sign, duration_s):
    g = base
    density, grid = band_density(level, sign, BAND_ANISO_HZ, DIRECTION_ANISO)
    loop = loop_mod.loop_preset("50hz", g)
    m = realisation(density, duration_s, band_hz=BAND_ANISO_HZ, sample_rate_hz=loop.sample_rate_hz)
    return Setup(g, loop, m, density=density, grid_rad_s=grid)


def rod_gyro(base: Gyro, c_over_a: float = 0.8) -> Gyro:
    """The misalignment checks' gyro: a rotor with C_r = c_over_a A_r (for the SDG-1's flat rotor,
    C = 2A, the ramp's C_r/2 - A_r vanishes) and a 200 Hz speed loop."""
    return base.replace(
        motor={"speed_loop_bandwidth_hz": 200.0},
        rotor={"polar_inertia_kg_m2": c_over_a * base.rotor.transverse_inertia_kg_m2},
    )


def _misalignment(base, level, sign, duration_s):
    g = rod_gyro(base)
    loop = loop_mod.loop_preset("25hz", g)
    centre = ClosedLoop(g, loop).default_settle_s + duration_s / 2
    m = mo.ConstantRate((0.1, 0.0, 0.0)) + mo.RateRamp((0.0, 0.0, sign * level), centre)
    return Setup(g, loop, m)


def _misalignment_vibration(base, level, sign, duration_s):
    # the rod-like rotor again, under stationary vibration: W_z 117.5 deg ahead of W_y at 10 Hz, where
    # the cross coupling and the anisoinertia nearly cancel on y and the misalignment is the total
    g = rod_gyro(base)
    m = mo.AngularSine("y", level, 10.0) + mo.AngularSine("z", sign * level, 10.0, 2.05)
    return Setup(g, loop_mod.loop_preset("25hz", g), m)


def _accel_sensitivity(base, level, sign, duration_s):
    g = base
    loop = loop_mod.loop_preset("25hz", g)
    centre = ClosedLoop(g, loop).default_settle_s + duration_s / 2
    return Setup(g, loop, mo.RateRamp((sign * level, 0.0, 0.0), centre))


def _mass_unbalance(base, level, sign, duration_s):
    g = base.replace(rotor={"com_offset_m": sign * level})
    opts = ModelOptions(platform="driven", gravity_m_s2=(9.81, 0, 0))
    return Setup(g, loop_mod.loop_preset("25hz", g), mo.Motion(), options=opts)


def _compliance(base, level, sign, duration_s):
    g = base.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    m = mo.LinearSine("y", level, 20.0) + mo.LinearSine("z", level, 20.0, 0.0 if sign > 0 else math.pi)
    return Setup(g, loop_mod.loop_preset("25hz", g), m)


def _detuning(base, level, sign, duration_s):
    g = base
    return Setup(
        g,
        loop_mod.loop_preset("25hz", g),
        mo.ConstantRate((0.1, 0.0, 0.0)),
        spin_rate_rad_s=g.motor.spin_rate_rad_s * (1 + sign * level),
    )


def _asymmetry(base, level, sign, duration_s):
    g = base
    # the asymmetry rectifies the torque: every even harmonic of 4 Hz, eight of them fitted out
    loop = loop_mod.loop_preset("25hz", g, scale_factor_asymmetry=level)
    return Setup(g, loop, mo.AngularSine("x", 0.5, 4.0), harmonics=8)


CHECKS = (
    Check(
        mechanism="anisoinertia",
        axis=1,
        excitation="constant W_y = +-W_z = W rad/s",
        levels=(0.02, 0.2),
        exponent=2.0,
        setup=_anisoinertia_low,
        note="low frequency: the rotor follows W_z; (C - A) W_y W_z",
    ),
    Check(
        mechanism="cross_coupling",
        axis=0,
        excitation="constant W_y = +-W_z = W rad/s",
        levels=(0.02, 0.2),
        exponent=2.0,
        setup=_anisoinertia_low,
        note="H W_z theta_y, theta from the loop",
    ),
    Check(
        mechanism="anisoinertia",
        axis=1,
        excitation="W_y, +-W_z: W rad/s at 5 Hz, speed loop 1 Hz, 50 Hz loop",
        levels=(0.02, 0.2),
        exponent=2.0,
        setup=_anisoinertia_high,
        duration_s=0.4,
        note="high frequency: the rotor keeps its spin, C drops out; sign reversed; the shaft starts in the"
        " speed loop's steady state (its 0.16 s transient was +2.9 %; docs/error_model.md, 'Remainders')",
    ),
    Check(
        mechanism="cross_coupling",
        axis=0,
        excitation="W_y, +-W_z: W rad/s at 10 Hz, 25 Hz loop",
        levels=(0.02, 0.2),
        exponent=2.0,
        setup=_cross_coupling_dynamic,
        duration_s=0.3,
        note="theta through the loop at 10 Hz (Q1, Q2 of 4.1-7, not their DC limit); misalignment in the total",
    ),
    Check(
        mechanism="cross_coupling",
        axis=0,
        excitation="random 2-40 Hz band, W_z correlated with W_y (spectrum), W rms",
        levels=(0.02, 0.2),
        exponent=2.0,
        setup=_random_band,
        duration_s=1.0,
        whole_period=True,
        note="analytic: the integral over the cross-spectral density; simulated: one realisation; misalignment"
        " (the speed-loop and tilt-rate terms) in the total",
        # measured remainder 7e-5 (half duration) and 1.4e-4 (full), the same at both levels: twice
        # the larger (the spring change -2 J N W_z theta alone is 5e-4 of the row)
        rel_tol=3e-4,
    ),
    Check(
        mechanism="anisoinertia",
        axis=1,
        excitation="random 2-10 Hz band, W_z = 0.7 W_y (spectrum), W rms, 50 Hz loop",
        levels=(0.02, 0.2),
        exponent=2.0,
        setup=_random_band_aniso,
        duration_s=1.0,
        whole_period=True,
        note="analytic: the integral over the cross-spectral density; simulated: one realisation; in phase and"
        " inside the loop's bandwidth, so that the cross coupling shows on x",
    ),
    Check(
        mechanism="misalignment",
        axis=0,
        excitation="W_x = 0.1 rad/s, W_z ramp +-a rad/s^2 centred, speed loop 200 Hz, C_r = 0.8 A_r",
        levels=(0.2, 2.0),
        exponent=1.0,
        setup=_misalignment,
        note="(C_r/2 - A_r) theta_x W_z' for a ramp (zero for a flat rotor) with the loop's lag of the ramping"
        " anisoinertia torque and the speed loop's ramp lag in the total; the drift read at the ramp's zero"
        " crossing (docs/error_model.md, 'Remainders')",
    ),
    Check(
        mechanism="misalignment",
        axis=1,
        excitation="W_y, +-W_z at 10 Hz, W_z 117.5 deg ahead, speed loop 200 Hz, C_r = 0.8 A_r",
        levels=(0.03, 0.3),
        exponent=2.0,
        setup=_misalignment_vibration,
        duration_s=0.3,
        note="stationary: the tilt-rate terms turn the ramp's C_r/2 - A_r into about I - H/2N (the report's C - A"
        " has the wrong sign here)",
    ),
    Check(
        mechanism="acceleration_sensitivity",
        axis=1,
        excitation="W_x ramp +-a rad/s^2, centred",
        levels=(0.02, 0.2),
        exponent=1.0,
        setup=_accel_sensitivity,
        duration_s=0.1,
        note="(I/H_c) W_x' on y",
        # measured remainder 5.5e-4 (half duration) and 5.0e-4 (full), the same at both levels: twice
        # the larger (A_r/H in place of I/H_c is 7e-3 off)
        rel_tol=1e-3,
    ),
    Check(
        mechanism="mass_unbalance",
        axis=0,
        excitation="specific force 9.81 m/s^2 along -x, rotor offset +-d m",
        levels=(1e-7, 1e-6),
        exponent=1.0,
        setup=_mass_unbalance,
        duration_s=0.1,
        note="m dz f on the cross axis (+1.3 % at MuJoCo's default solver tolerance, 1e-8: ModelOptions)",
    ),
    Check(
        mechanism="compliance",
        axis=1,
        excitation="vibration along y and z (+-phase), d m at 20 Hz",
        levels=(1e-4, 1e-3),
        exponent=2.0,
        setup=_compliance,
        duration_s=0.25,
        note="m^2 (K_zz - K_yy) f_y f_z, with the sprung rotor's K_d(w) (docs/error_model.md, E-C2)",
    ),
    Check(
        mechanism="compliance",
        axis=0,
        excitation="vibration along x and z (+-phase), d m at 20 Hz, full 3x3 K",
        levels=(1e-4, 1e-3),
        exponent=2.0,
        setup=_compliance_full,
        duration_s=0.25,
        note="rotor-axes K with off-diagonal terms: the spin averages them out",
    ),
    Check(
        mechanism="detuning",
        axis=1,
        excitation="W_x = 0.1 rad/s, spin (1 +- d) x tuned",
        levels=(0.005, 0.05),
        exponent=1.0,
        setup=_detuning,
        duration_s=0.1,
        note="K theta on the cross axis",
    ),
    Check(
        mechanism="torquer_asymmetry",
        axis=0,
        excitation="W_x = 0.5 rad/s sin 4 Hz, asymmetry a",
        levels=(5e-6, 50e-6),
        exponent=1.0,
        setup=_asymmetry,
        duration_s=0.5,
        paired=False,
        baseline=True,
    ),
)


class Runs:
    """The simulated runs of one cross-check session, shared between checks that use the same
    excitation (e.g. anisoinertia and cross coupling under one constant rate). Keyed by the check's
    setup function and the run's level, sign, duration and base gyro. `get` simulates a missing run
    at once; `prefetch` computes many through a tdfg.runner.Runner (in parallel, stored, resumable).
    `timestep_s` overrides every run's physics time step (None: each setup's own)."""

    def __init__(self, timestep_s: float | None = None) -> None:
        self._runs: dict = {}
        self.timestep_s = timestep_s

    @staticmethod
    def key(check: Check, base: Gyro, level: float, sign: int, duration_s: float) -> tuple:
        return (check.setup, base, level, sign, duration_s)

    def task(self, key: tuple):
        """The runner task that computes the run `key`."""
        from tdfg import runner

        setup, base, level, sign, duration_s = key
        return runner.task(
            simulate_run,
            cost=duration_s,
            setup=setup,
            base=base,
            level=level,
            sign=sign,
            duration_s=duration_s,
            timestep_s=self.timestep_s,
        )

    def prefetch(self, keys, runner=None, label: str = "terms") -> None:
        """Compute the runs `keys` (those not held yet, each once) through `runner`."""
        from tdfg import runner as runner_mod

        missing = list(dict.fromkeys(k for k in keys if k not in self._runs))
        for k, value in zip(missing, runner_mod.run([self.task(k) for k in missing], runner, label)):
            self._runs[k] = value

    def get(self, check: Check, base: Gyro, level: float, sign: int, duration_s: float):
        """(drift, standard error, analytic total, analytic term, tdfg.crossrun.Reading) on the
        check's axis."""
        key = self.key(check, base, level, sign, duration_s)
        if key not in self._runs:
            self._runs[key] = self.task(key)()
        sim, terms = self._runs[key]
        drift, err, reading = sim[check.axis]
        total = sum(tm.drift_rad_s for tm in terms.values())[check.axis]
        return drift, err, total, terms[check.mechanism].drift_rad_s[check.axis], reading


class _KeysNeeded(Runs):
    """Records the runs a check asks for, answering with placeholders (nothing is simulated)."""

    def __init__(self) -> None:
        super().__init__()
        self.keys: list = []

    def get(self, check: Check, base: Gyro, level: float, sign: int, duration_s: float):
        self.keys.append(self.key(check, base, level, sign, duration_s))
        return 1.0, 1.0, 1.0, 1.0, None


def _difference(a: tuple, b: tuple, scale: float) -> list:
    """[drift, standard error, analytic total, analytic term] of scale (run a - run b): the drift and
    its standard error from the difference series' own fit (tdfg.crossrun.difference), the analytic
    values by the same difference."""
    if a[4] is None or b[4] is None:  # placeholders (_KeysNeeded)
        return [1.0, 1.0, 1.0, 1.0]
    drift, err = difference(a[4], b[4], scale).drift_and_error()
    return [drift, err, scale * (a[2] - b[2]), scale * (a[3] - b[3])]


def run_check(check: Check, gyro: Gyro | None = None, quick: bool = False, runs: Runs | None = None) -> CheckResult:
    """Both levels of one check (half the duration when quick) on `gyro` (default: the SDG-1).
    `runs` shares simulations between checks of one session (a fresh one when None)."""
    g = gyro if gyro is not None else gyro_mod.load_gyro("sdg1")
    runs = runs if runs is not None else Runs()
    dur = check.duration_s / (2 if quick else 1)
    out = CheckResult(check)
    base = runs.get(check, g, 0.0, 1, dur) if check.baseline else None
    for level in check.levels:
        p = runs.get(check, g, level, 1, dur)
        if check.paired:
            vals = _difference(p, runs.get(check, g, level, -1, dur), 0.5)
        elif base is not None:
            vals = _difference(p, base, 1.0)
        else:
            vals = list(p[:4])
        out.levels.append(level)
        out.simulated_rad_s.append(vals[0])
        out.std_error_rad_s.append(vals[1])
        out.analytic_rad_s.append(vals[2])
        out.mechanism_rad_s.append(vals[3])
    return out


def checks(only: str | None = None) -> list[Check]:
    """The checks of mechanism `only` (every check when None), in CHECKS's order; a CrossCheckError
    listing the mechanisms for any other name."""
    known = list(dict.fromkeys(c.mechanism for c in CHECKS))
    if only is not None and only not in known:
        raise CrossCheckError(f"only: unknown mechanism {only!r}; known: {', '.join(known)}")
    return [c for c in CHECKS if only is None or c.mechanism == only]


def cross_check(
    gyro: Gyro | None = None,
    quick: bool = False,
    progress: bool | None = None,
    only: str | None = None,
    runner=None,
    timestep_s: float | None = None,
) -> list[CheckResult]:
    """Cross-check the closed-form error model against the multibody gyro, mechanism by mechanism.

    The distinct runs all checks need are computed first, as tasks of `runner`, then each check
    is assembled from them (runs are shared between checks with the same excitation).

    Parameters
    ----------
    gyro : tdfg.gyro.Gyro, optional
        The base gyro every check modifies (default: the SDG-1 preset).
    quick : bool, optional
        Half-length runs (default False).
    progress : bool, optional
        Show a progress bar on stderr when `runner` is None (None: when stderr is a terminal).
    only : str, optional
        Only the checks of this mechanism (a name of CHECKS; None: all).
    runner : tdfg.runner.Runner, optional
        Where the runs go (processes, Ray, a result store); None: serially in this process.
    timestep_s : float, optional
        Physics time step of every run, s (None: each check's own, ModelOptions' default).

    Returns
    -------
    list of CheckResult
        One result per check, in CHECKS's order; ``within_tolerance()`` gives its verdict.

    Raises
    ------
    CrossCheckError
        When `only` is no mechanism of CHECKS, or `timestep_s` is not a positive finite number.
    tdfg.sim.SimulationError
        When a run diverges.
    """
    from tdfg import runner as runner_mod

    selected = checks(only)
    if timestep_s is not None and not (math.isfinite(timestep_s) and timestep_s > 0):
        raise CrossCheckError(f"timestep_s: must be a positive finite number of seconds, got {timestep_s!r}")
    g = gyro if gyro is not None else gyro_mod.load_gyro("sdg1")
    needed = _KeysNeeded()
    for c in selected:
        run_check(c, g, quick, needed)
    runs = Runs(timestep_s)
    if runner is None:
        with runner_mod.Runner(jobs=1, progress=progress) as r:
            runs.prefetch(needed.keys, r)
    else:
        runs.prefetch(needed.keys, runner)
    return [run_check(c, g, quick, runs) for c in selected]

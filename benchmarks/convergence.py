"""Convergence studies that justify the ModelOptions defaults.

``python benchmarks/convergence.py`` (closures): tuned-speed and precession-rate errors of the
3-gimbal SDG-1 vs time step and weld settings (twist release, segment share, impedance).
Tuned-speed error: simulated (sweep at 0.9, 1.0, 1.1 x tune, 0.1 s each, refined by two runs 0.1 %
either side of its root; "sweep root": before the refinement) vs the analytic 628 rad/s.
Precession error: simulated precession rate at 1.1 x tune vs -K/H (relative).

``python benchmarks/convergence.py remainders [--jobs N]``: the measurement tables of the
tuned-speed residual and of the error-model remainders (docs/theory.md, docs/error_model.md).

``python benchmarks/convergence.py timestep [--jobs N]``: every accuracy figure the project claims
(tuned speed, nutation rate, energy and momentum over 1 s, closed-loop scale factor, frequency
response, the drift floor of a still case, every ``tdfg terms`` ratio) at each time step that
keeps the 5 kHz loop period a whole number of steps, against its tolerance and against the finest
step. A step is converged when every figure is within its tolerance and within a tenth of it of
the finest step's value. The study goes below the time-step guard (tdfg.sim.MIN_STEPS_PER_PERIOD)
to find where that happens; the override below also reaches spawned workers, which import this
file.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import math
import sys
import time

import mujoco
import numpy as np

from tdfg import closedloop, crossrun, measure, runner, sim, theory
from tdfg import crosscheck as cc
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg.errors import TdfgError
from tdfg.model import ModelOptions
from tdfg.motion import AngularSine, ConstantRate, Motion, RateRamp
from tdfg.tuning import REFINE_FRACTION, sweep_result, sweep_tasks, tune_sweep
from tdfg.units import DEG_HR_PER_RAD_S

STEPS = (5e-6, 1e-5, 2e-5, 2.5e-5, 4e-5, 5e-5)  # 40, 20, 10, 8, 5, 4 steps per 0.2 ms loop period
GUARD = sim.MIN_STEPS_PER_PERIOD
sim.MIN_STEPS_PER_PERIOD = 20  # the study looks below the guard (module docstring)
FREQS_HZ = (5.0, 20.0, 50.0)
SWEEP = (0.9, 0.95, 1.0, 1.05, 1.1)
NEAR = (1 - REFINE_FRACTION, 1 + REFINE_FRACTION)


def nutation_error(g, dt: float) -> float:
    """Simulated nutation rate after a tilt-rate impulse vs the exact linear root (relative)."""
    s = sim.Simulation(g, ModelOptions(timestep_s=dt))
    s.reset(628.0, 0.0, 0.01)
    t, th = s.record_tilt(0.03, sample_every=1)
    return measure.nutation_rate(t, th)[0] / theory.nutation_rate_rad_s(g) - 1


def conservation(g, dt: float) -> tuple[float, float]:
    """Relative energy and angular-momentum change over 1 s of the free, undamped system (RK4)."""
    s = sim.Simulation(g, ModelOptions(platform="free", gravity_m_s2=(0.0, 0.0, 0.0), timestep_s=dt))
    s.reset(628.0, 1e-3 + 5e-4j, 0.05, motor=False)
    e0, l0 = s.energy_j(), s.angular_momentum_n_m_s()
    mujoco.mj_step(s.model, s.data, nstep=int(round(1.0 / dt)))
    de = abs(s.energy_j() / e0 - 1)
    return de, float(np.linalg.norm(s.angular_momentum_n_m_s() - l0) / np.linalg.norm(l0))


def frequency_error(g, dt: float, freq: float) -> tuple[float, float]:
    """(gain error relative, phase error deg) of x under W_x = 0.05 sin at freq, vs the analytic loop."""
    loop = loop_mod.loop_preset("25hz", g)
    cl = closedloop.ClosedLoop(g, loop, ModelOptions(platform="driven", timestep_s=dt), output_rate_hz=5000.0)
    res = cl.run(AngularSine("x", 0.05, freq), duration_s=max(0.1, 2 / freq), record=True)
    a = res.arrays()
    t = a["time_s"] - 0.5 / 5000.0
    keep = t > res.settle_s
    w = 2 * math.pi * freq
    g_sim = measure.phasor(t[keep], a["indicated_rate_rad_s"][keep, 0], w) / measure.phasor(
        t[keep], a["true_rate_rad_s"][keep, 0], w
    )
    g_th = loop_mod.closed_loop_response(g, loop, freq)[0, 0]
    return abs(g_sim) / abs(g_th) - 1, math.degrees(float(np.angle(g_sim / g_th)))


def closed_loop(g, dt: float, rate, duration_s: float):
    """(drift x, drift y in deg/hr, scale-factor error x) of a closed-loop run under a constant rate."""
    cl = closedloop.ClosedLoop(g, loop_mod.loop_preset("25hz", g), ModelOptions(platform="driven", timestep_s=dt))
    st = cl.run(ConstantRate(rate) if any(rate) else Motion(), duration_s).stats
    d = st.mean_drift_rad_s * DEG_HR_PER_RAD_S
    return float(d[0]), float(d[1]), float(st.scale_factor_error[0])


def guarded(fn, kwargs: tuple):
    """fn(**kwargs), or the refusal's message (a task that may fail at a coarse step)."""
    try:
        return fn(**dict(kwargs))
    except TdfgError as exc:
        return f"{type(exc).__name__}: {exc}"


def gt(fn, cost: float, **kwargs) -> runner.Task:
    return runner.task(guarded, cost=cost, fn=fn, kwargs=tuple(sorted(kwargs.items())))


def timestep_study(jobs: int | None, cache: str | None) -> None:
    g = gyro_mod.load_gyro("sdg1")
    figures: dict[str, dict[float, float]] = {}  # name -> dt -> value
    tol: dict[str, float] = {}
    t0 = time.monotonic()
    with runner.Runner(jobs=jobs, cache=cache, progress=sys.stderr.isatty()) as r:
        tasks, slots = [], []
        for dt in STEPS:
            opts = ModelOptions(timestep_s=dt)
            for k, t in enumerate(sweep_tasks(g, opts, SWEEP + NEAR, 0.2)):
                tasks.append(t)
                slots.append(("tune", dt, k))
            extra = [
                ("nutation", gt(nutation_error, cost=0.03, g=g, dt=dt)),
                ("conservation", gt(conservation, cost=1.0, g=g, dt=dt)),
                ("sf", gt(closed_loop, cost=0.3, g=g, dt=dt, rate=(0.1, 0.0, 0.0), duration_s=0.1)),
                ("ref", gt(closed_loop, cost=1.2, g=g, dt=dt, rate=(0.1, 0.0, 0.05), duration_s=1.0)),
                ("still", gt(closed_loop, cost=1.2, g=g, dt=dt, rate=(0.0, 0.0, 0.0), duration_s=1.0)),
            ] + [(f"freq{f:g}", gt(frequency_error, cost=0.3, g=g, dt=dt, freq=f)) for f in FREQS_HZ]
            for name, t in extra:
                tasks.append(t)
                slots.append((name, dt, 0))
        values = r.map(tasks, "figures")
        tune_p: dict[float, list] = {dt: [] for dt in STEPS}
        for (name, dt, _k), v in zip(slots, values):
            if isinstance(v, str):
                print(f"# {dt:g} s: {name} failed: {v}")
                v = (
                    (math.nan,) * 3
                    if name in ("conservation", "sf", "ref", "still") or name.startswith("freq")
                    else math.nan
                )
            if name == "tune":
                tune_p[dt].append(v)
            elif name == "nutation":
                figures.setdefault("nutation rate vs exact root", {})[dt] = v
            elif name == "conservation":
                figures.setdefault("energy change over 1 s (free)", {})[dt] = v[0]
                figures.setdefault("momentum change over 1 s (free)", {})[dt] = v[1]
            elif name == "sf":
                figures.setdefault("scale-factor error, 0.1 rad/s x", {})[dt] = v[2]
            elif name == "ref":
                figures.setdefault("drift x deg/hr, (0.1, 0, 0.05) rad/s", {})[dt] = v[0]
                figures.setdefault("drift y deg/hr, (0.1, 0, 0.05) rad/s", {})[dt] = v[1]
            elif name == "still":
                figures.setdefault("drift floor x deg/hr, still case", {})[dt] = v[0]
                figures.setdefault("drift floor y deg/hr, still case", {})[dt] = v[1]
            else:
                figures.setdefault(f"gain error {name[4:]} Hz", {})[dt] = v[0]
                figures.setdefault(f"phase error deg {name[4:]} Hz", {})[dt] = v[1]
        for dt in STEPS:
            opts = ModelOptions(timestep_s=dt)
            rates = [dict(t.inputs)["spin_rate_rad_s"] for t in sweep_tasks(g, opts, SWEEP + NEAR, 0.2)]
            k = len(SWEEP)  # the refining pair sits about the analytic root (the sweep's is within 4e-6 of it)
            tr = sweep_result(g, opts, rates[:k], tune_p[dt][:k], rates[k:], tune_p[dt][k:])
            figures.setdefault("tuned speed error", {})[dt] = tr.tuned_speed_error
            figures.setdefault("tuned speed error, +-10 % sweep's root", {})[dt] = (
                tr.tuned_speed_sweep_rad_s / tr.tuned_speed_analytic_rad_s - 1
            )
        terms_tol: dict[str, float] = {}
        smallest = math.inf
        for dt in STEPS:
            try:
                results = cc.cross_check(g, runner=r, timestep_s=dt)
            except TdfgError as exc:
                print(f"# {dt:g} s: tdfg terms failed: {exc}", flush=True)
                continue
            for res in results:
                c = res.check
                name = f"terms ratio: {c.mechanism} ({c.excitation[:34]})"
                figures.setdefault(name, {})[dt] = res.ratio
                if dt == STEPS[0]:
                    k = 0.0 if c.whole_period else 3.0
                    a = abs(res.analytic_rad_s[-1])
                    terms_tol[name] = 0.05 + k * res.std_error_rad_s[-1] / a
                    smallest = min(smallest, a * DEG_HR_PER_RAD_S)
        stats = r.total
    tol.update(
        {
            "tuned speed error": 1e-6,
            "tuned speed error, +-10 % sweep's root": 1e-5,
            "nutation rate vs exact root": 1e-5,
            "energy change over 1 s (free)": 1e-8,
            "momentum change over 1 s (free)": 1e-8,
            "scale-factor error, 0.1 rad/s x": 1e-5,
            # the claimed drift: a change of a tenth of the terms tolerance (5 %) of it
            "drift x deg/hr, (0.1, 0, 0.05) rad/s": 0.05
            * abs(figures["drift x deg/hr, (0.1, 0, 0.05) rad/s"][STEPS[0]]),
            "drift y deg/hr, (0.1, 0, 0.05) rad/s": 0.05
            * abs(figures["drift y deg/hr, (0.1, 0, 0.05) rad/s"][STEPS[0]]),
            # the floor must stay below 1 % of the smallest cross-checked drift
            "drift floor x deg/hr, still case": 0.01 * smallest,
            "drift floor y deg/hr, still case": 0.01 * smallest,
        }
    )
    for f in FREQS_HZ:
        tol[f"gain error {f:g} Hz"] = 1e-2
        tol[f"phase error deg {f:g} Hz"] = 1.0
    tol.update(terms_tol)
    finest = STEPS[0]
    # what "within tolerance" means: an error must be small, a ratio near 1, a drift near the finest step's
    values = {n for n in figures if n.startswith("drift ") and "floor" not in n}
    print(f"# SDG-1, 3 gimbals, RK4; {stats.tasks} runs in {time.monotonic() - t0:.0f} s")
    print(
        "# *: outside tolerance (errors: |value|; terms: |ratio - 1|; drifts: |value - finest|) or more than"
        " a tenth of it from the finest step"
    )
    head = f"{'figure':58} {'tolerance':>9} " + " ".join(f"{dt:>11.1e}" for dt in STEPS)
    print(head)
    failing: dict[float, list[str]] = {dt: [] for dt in STEPS}
    for name, by_dt in figures.items():
        cells = []
        ref_v = by_dt.get(finest, math.nan)
        for dt in STEPS:
            v = by_dt.get(dt, math.nan)
            target = v - 1 if name.startswith("terms") else v - ref_v if name in values else v
            good = abs(target) <= tol[name] and abs(v - ref_v) <= tol[name] / 10
            if not good:
                failing[dt].append(name)
            cells.append(f"{v:+10.3e}{' ' if good else '*'}")
        print(f"{name:58} {tol[name]:9.2e} " + " ".join(cells))
    print(f"{'figures with *':58} {'':9} " + " ".join(f"{len(failing[dt]):>11d}" for dt in STEPS))
    steps = [int(round(2e-4 / dt)) for dt in STEPS]
    fastest = sim.fastest_rate_rad_s(g, g.motor.spin_rate_rad_s)
    per = [2 * math.pi / fastest / dt for dt in STEPS]
    print(f"{'steps per loop period':58} {'':9} " + " ".join(f"{n:>11d}" for n in steps))
    print(f"{'steps per fastest period (guard: ' + str(GUARD) + ')':58} {'':9} " + " ".join(f"{p:>11.0f}" for p in per))
    soft = g.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})  # the compliance checks' rotor
    per = [2 * math.pi / sim.fastest_rate_rad_s(soft, soft.motor.spin_rate_rad_s) / dt for dt in STEPS]
    print(f"{'  the same, compliance checks (sprung rotor)':58} {'':9} " + " ".join(f"{p:>11.0f}" for p in per))
    for dt in STEPS:
        print(f"# {dt:.1e} s: {', '.join(failing[dt]) or 'converged'}")


def scaled_gimbals(base, factor: float):
    """The gyro with gimbal inertias and flexure rates times `factor` (still tuned)."""
    gm, fx = base.gimbal, base.flexure
    return base.replace(
        gimbal={
            "inner_axis_inertia_kg_m2": factor * gm.inner_axis_inertia_kg_m2,
            "outer_axis_inertia_kg_m2": factor * gm.outer_axis_inertia_kg_m2,
            "polar_inertia_kg_m2": factor * gm.polar_inertia_kg_m2,
        },
        flexure={
            "inner_stiffness_n_m_per_rad": factor * fx.inner_stiffness_n_m_per_rad,
            "outer_stiffness_n_m_per_rad": factor * fx.outer_stiffness_n_m_per_rad,
        },
    )


class _ramp_with_rotor:
    """The misalignment ramp check's setup with the rotor's C_r / A_r set (picklable)."""

    def __init__(
        self, ratio: float, loop_name: str = "25hz", options: dict | None = None, sample_rate_hz: float = 5000.0
    ) -> None:
        self.ratio, self.loop_name, self.options = ratio, loop_name, dict(options or {})
        self.sample_rate_hz = sample_rate_hz

    def __call__(self, base, level, sign, duration_s):
        # the check's own set-up with another rotor (C_r / A_r), loop or closure settings, the ramp
        # centred on this gyro's window
        g = cc.rod_gyro(base, self.ratio)
        loop = loop_mod.loop_preset(self.loop_name, g, sample_rate_hz=self.sample_rate_hz)
        opts = ModelOptions(platform="driven", **self.options)
        centre = closedloop.ClosedLoop(g, loop, opts).default_settle_s + duration_s / 2
        m = ConstantRate((0.1, 0.0, 0.0)) + RateRamp((0.0, 0.0, sign * level), centre)
        return cc.Setup(g, loop, m, options=opts)


def remainders(jobs: int | None) -> None:
    """The measurement tables behind docs/theory.md ("The tuned-speed residual") and
    docs/error_model.md ("Gimbal terms", "Remainders"): tuned speed by the +-10 % sweep's root and
    refined, against gimbal count, time step and tilt; the anisoinertia and cross-coupling rows
    with gimbal inertias and flexure rates x10; the misalignment ramp row against gimbal count."""
    base = gyro_mod.load_gyro("sdg1")
    t0 = time.monotonic()
    with runner.Runner(jobs=jobs, progress=sys.stderr.isatty()) as r:
        print("# tuned speed error (relative), 0.1 s per speed, tilt 1e-4 rad unless stated")
        print(f"{'gimbals':>7} {'dt s':>8} {'tilt rad':>9} {'sweep root':>11} {'refined':>11}")
        for n, dt, tilt in [(n, dt, 1e-4) for dt in (2e-5, 1e-5) for n in (2, 3, 4)] + [
            (3, 2e-5, t) for t in (0.5e-4, 2e-4, 4e-4, 1e-3)
        ]:
            g = base.with_gimbal_count(n)
            res = tune_sweep(g, ModelOptions(timestep_s=dt), duration_s=0.1, tilt_rad=tilt, runner=r, progress=False)
            sweep_err = res.tuned_speed_sweep_rad_s / res.tuned_speed_analytic_rad_s - 1
            print(f"{n:7d} {dt:8.0e} {tilt:9.1e} {sweep_err:+11.2e} {res.tuned_speed_error:+11.2e}", flush=True)
        unequal = base.replace(gimbal={"inner_axis_inertia_kg_m2": 3.0e-7, "outer_axis_inertia_kg_m2": 2.6e-7})
        split = base.replace(rotor={"polar_inertia_kg_m2": 1.95 * base.rotor.transverse_inertia_kg_m2})
        cases = (
            ("2, A_g != B_g", unequal.with_gimbal_count(2), (0.9, 0.95, 1.0, 1.05, 1.1)),
            ("3, A_g != B_g", unequal, (0.9, 0.95, 1.0, 1.05, 1.1)),
            ("1, C_r = 1.95 A_r", split.with_gimbal_count(1), (0.95, 1.0, 1.05)),
        )
        for dt in (2e-5, 1e-5):
            for label, g, fractions in cases:
                res = tune_sweep(g, ModelOptions(timestep_s=dt), fractions, 0.1, runner=r, progress=False)
                sweep_err = res.tuned_speed_sweep_rad_s / res.tuned_speed_analytic_rad_s - 1
                print(f"{label:>17} {dt:8.0e} {sweep_err:+11.2e} {res.tuned_speed_error:+11.2e}", flush=True)
        x10 = scaled_gimbals(base, 10.0)
        print("# tdfg terms ratios (low level / high level), SDG-1 and gimbals x10 (still tuned)")
        for label, g in (("SDG-1", base), ("x10", x10)):
            for mech in ("anisoinertia", "cross_coupling"):
                for res in cc.cross_check(g, only=mech, runner=r):
                    lo = res.simulated_rad_s[0] / res.analytic_rad_s[0]
                    print(f"{label:>6} {mech:15} {res.check.excitation[:50]:50} {lo:.4f} {res.ratio:.4f}", flush=True)
        print("# misalignment rows against the gimbal inertias and flexure rates (x0.1, x1, x10; still tuned)")
        for label, factor in (("x0.1", 0.1), ("x1", 1.0), ("x10", 10.0)):
            g = scaled_gimbals(base, factor)
            for res in cc.cross_check(g, only="misalignment", runner=r):
                lo = res.simulated_rad_s[0] / res.analytic_rad_s[0]
                print(f"{label:>6} {res.check.excitation[:50]:50} {lo:.4f} {res.ratio:.4f}", flush=True)
        print("# misalignment identification: C_r = 0.8 A_r, 200 Hz speed loop, 25 Hz loop, W_y = 0.2 sin wt,")
        print(
            "# W_z = +-0.2 cos wt (pair half difference, y axis, deg/hr): simulated less every other term vs the term"
        )
        rod = cc.rod_gyro(base)
        loop = loop_mod.loop_preset("25hz", rod)
        for f in (1.0, 2.0, 5.0):
            runs = []
            for sign in (1, -1):
                m = AngularSine("y", 0.2, f) + AngularSine("z", sign * 0.2, f, math.pi / 2)
                runs.append(cc.Setup(rod, loop, m))
            out = r.map([runner.task(crossrun._simulate, cost=2 / f, st=st, duration_s=max(0.2, 2 / f)) for st in runs])
            (sp, tp), (sn, tn) = out
            sim = (sp[1][0] - sn[1][0]) / 2
            total = sum((tp[k].drift_rad_s[1] - tn[k].drift_rad_s[1]) / 2 for k in tp)
            term = (tp["misalignment"].drift_rad_s[1] - tn["misalignment"].drift_rad_s[1]) / 2
            need = sim - (total - term)
            print(
                f"{f:5.1f} Hz  needed {need * DEG_HR_PER_RAD_S:+.4f}  term {term * DEG_HR_PER_RAD_S:+.4f}"
                f"  ratio {need / term:.4f}",
                flush=True,
            )
        print("# misalignment ramp row against C_r / A_r (3 gimbals): simulated / analytic")
        ramp = next(c for c in cc.CHECKS if c.mechanism == "misalignment" and "ramp" in c.excitation)
        for ratio in (0.6, 0.8, 1.0, 1.2, 1.6, 2.0):
            res = cc.run_check(dataclasses.replace(ramp, setup=_ramp_with_rotor(ratio)), base)
            print(
                f"{ratio:5.2f}  simulated {res.simulated_rad_s[-1] * DEG_HR_PER_RAD_S:+.4f}"
                f"  analytic {res.analytic_rad_s[-1] * DEG_HR_PER_RAD_S:+.4f}  term"
                f" {res.mechanism_rad_s[-1] * DEG_HR_PER_RAD_S:+.4f}  ratio {res.ratio:.4f}",
                flush=True,
            )
        print("# misalignment ramp row: loop and closure settings (deg/hr: simulated, analytic, residual)")
        variants = (
            ("C_r = 2 A_r, 25 Hz loop", 2.0, "25hz", {}),
            ("C_r = 2 A_r, 50 Hz loop", 2.0, "50hz", {}),
            ("C_r = 0.8 A_r, segment share 0.05", 0.8, "25hz", {"closure_segment_share": 0.05}),
            ("C_r = 0.8 A_r, impedance 0.99", 0.8, "25hz", {"closure_impedance": 0.99}),
            ("C_r = 0.8 A_r, weld 4 steps", 0.8, "25hz", {"closure_timeconst_steps": 4.0}),
            ("C_r = 2 A_r, loop sampled at 2 kHz", 2.0, "25hz", {}, 2000.0),
            ("C_r = 2 A_r, loop sampled at 10 kHz", 2.0, "25hz", {}, 10000.0),
            ("C_r = 2 A_r, loop sampled at 25 kHz", 2.0, "25hz", {}, 25000.0),
            ("C_r = 0.8 A_r, loop sampled at 2 kHz", 0.8, "25hz", {}, 2000.0),
            ("C_r = 0.8 A_r, loop sampled at 10 kHz", 0.8, "25hz", {}, 10000.0),
            ("C_r = 0.8 A_r, loop sampled at 25 kHz", 0.8, "25hz", {}, 25000.0),
        )
        for label, ratio, loop_name, opts, *rate in variants:
            setup = _ramp_with_rotor(ratio, loop_name, opts, *rate)
            res = cc.run_check(dataclasses.replace(ramp, setup=setup), base)
            s_, a_ = res.simulated_rad_s[-1] * DEG_HR_PER_RAD_S, res.analytic_rad_s[-1] * DEG_HR_PER_RAD_S
            print(f"{label:36} {s_:+.4f} {a_:+.4f} {s_ - a_:+.4f}", flush=True)
        print("# misalignment ramp row (C_r = 0.8 A_r) against gimbal count: simulated / analytic")
        ramp = next(c for c in cc.CHECKS if c.mechanism == "misalignment" and "ramp" in c.excitation)
        for n in (2, 3, 4, 5, 6):
            res = cc.run_check(ramp, base.with_gimbal_count(n))
            print(f"{n:7d} gimbals {res.simulated_rad_s[0] / res.analytic_rad_s[0]:.4f} {res.ratio:.4f}", flush=True)
    print(f"# {time.monotonic() - t0:.0f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("study", nargs="?", default="closures", choices=("closures", "timestep", "remainders"))
    ap.add_argument("--gimbals", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=None, help="worker processes (timestep study)")
    ap.add_argument("--cache", default="out/convergence/.cache", help="stored runs (timestep study)")
    a = ap.parse_args()
    if a.study == "timestep":
        timestep_study(a.jobs, a.cache)
        return
    if a.study == "remainders":
        sim.MIN_STEPS_PER_PERIOD = GUARD
        remainders(a.jobs)
        return
    sim.MIN_STEPS_PER_PERIOD = GUARD
    g = gyro_mod.load_gyro("sdg1").with_gimbal_count(a.gimbals)
    print(f"# SDG-1, {a.gimbals} gimbals, RK4, weld solref time constant = 2 dt, damping ratio 1")
    print(
        f"{'twist':>5} {'dt s':>8} {'seg share':>9} {'impedance':>9} {'sweep root':>11} {'tuned err':>11}"
        f" {'precession err':>15}"
    )
    grid = itertools.product((False, True), (2e-5, 1e-5, 5e-6), (1.0 / a.gimbals, 1e-4), (0.9, 0.99))
    for twist, dt, share, d in grid:
        opts = ModelOptions(
            timestep_s=dt, closure_segment_share=share, closure_impedance=d, closure_twist_release=twist
        )
        r = tune_sweep(g, opts, fractions=(0.9, 1.0, 1.1), duration_s=0.1, progress=False)
        p_err = r.precession_simulated_rad_s[-1] / r.precession_analytic_rad_s[-1] - 1
        label = "1/n" if share == 1.0 / a.gimbals else f"{share:g}"
        print(
            f"{'yes' if twist else 'no':>5} {dt:8.0e} {label:>9} {d:9.2f} "
            f"{r.tuned_speed_sweep_rad_s / r.tuned_speed_analytic_rad_s - 1:+11.2e} {r.tuned_speed_error:+11.2e}"
            f" {p_err:+15.2e}",
            flush=True,
        )


if __name__ == "__main__":
    main()

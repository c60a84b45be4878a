"""Command line: ``tdfg SUBCOMMAND``. Subcommands compose the library; they compute nothing themselves."""

from __future__ import annotations

import argparse
import json
import math
import sys

from tdfg import gyro as gyro_mod
from tdfg.errors import TdfgError, TdfgValueError
from tdfg.gyro import GyroError
from tdfg.model import ModelOptions
from tdfg.sim import MAX_STEPS


class OptionError(TdfgValueError):
    """A command-line option that cannot be honoured; the message names the option."""


def _dumps(data) -> str:
    """Standard JSON only: non-finite numbers become null (tdfg.report.plain), never NaN."""
    from tdfg import report

    return json.dumps(report.plain(data), indent=2, allow_nan=False)


def _outputs(*paths) -> None:
    """Refuse unwritable output paths before any computation (tdfg.files.check_writable)."""
    from tdfg import files

    for p in paths:
        if p is not None:
            files.check_writable(p)


def _seed(text: str) -> int:
    """argparse type of --seed: a whole number >= 0 (numpy's generators take no negative seed)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 0, got {text!r}")
    return v


def _limit(text: str) -> float:
    """argparse type of a limit (--max-steps, --max-points): a positive finite number; nan or inf
    would switch the limit off."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text!r}")
    return v


def _band_check(fraction, what: str, allow: bool) -> None:
    """Refuse (or, with --allow-band-loss, warn on one line) when `what` loses a material part of a
    channel's variance (tdfg.environment.band_loss)."""
    from tdfg import environment

    loss = environment.band_loss(fraction, what)
    if loss is None:
        return
    if not allow:
        raise OptionError(f"{loss}: the rest lies outside its band (--allow-band-loss to accept it)")
    print(f"tdfg: warning: {loss}", file=sys.stderr)


#: The library's names of what the command line's options set (run, tune).
OPTION_KEYS = {
    "delay_samples": "--delay",
    "sample_rate_hz": "--sample-rate",
    "scale_factor_asymmetry": "--asymmetry",
    "output_rate_hz": "--output-rate",
    "duration_s": "--duration",
    "settle_s": "--settle",
    "timestep_s": "--timestep",
}


class _OptionNames:
    """Context: a refusal whose message starts with a library key the user set by an option is
    re-raised naming the option first (``--delay (delay_samples: ...)``), the same error type."""

    def __init__(self, *keys: str):
        self.keys = keys

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind, exc, tb) -> None:
        if exc is None or not isinstance(exc, TdfgError):
            return None
        text = str(exc)
        for key in self.keys:
            if text.startswith(f"{key}:") and key in OPTION_KEYS:
                try:
                    renamed = type(exc)(f"{OPTION_KEYS[key]} ({text})")
                except TypeError:  # an error type with another signature: leave it as it is
                    return None
                raise renamed from None
        return None


def runner_arguments(p: argparse.ArgumentParser, cache_default: str) -> None:
    from tdfg import runner

    runner.add_arguments(p, cache_default)


def _load_gyro(spec: str, gimbals: int | None) -> gyro_mod.Gyro:
    g = gyro_mod.load(spec)
    if gimbals is not None:
        if not 1 <= gimbals <= gyro_mod.MAX_GIMBALS:
            raise GyroError(f"--gimbals: must be from 1 to {gyro_mod.MAX_GIMBALS}, got {gimbals}")
        g = g.with_gimbal_count(gimbals)
    return g


def cmd_tune(args: argparse.Namespace) -> int:
    from tdfg import tuning
    from tdfg.tuning import tune_sweep

    g = _load_gyro(args.gyro, args.gimbals)
    with _OptionNames("duration_s", "timestep_s"):
        res = tune_sweep(g, ModelOptions(timestep_s=args.timestep), duration_s=args.duration, max_steps=args.max_steps)
    if args.json:
        print(_dumps(res.to_dict()))
        return 0
    print(
        f"{g.name}: {res.gimbals} gimbal(s), time step {res.timestep_s:g} s, "
        f"{args.duration:g} s of free precession per speed"
    )
    print(f"{'spin rad/s':>12} {'precession sim rad/s':>22} {'analytic rad/s':>16}")
    for n, ps, pa in zip(res.spin_rates_rad_s, res.precession_simulated_rad_s, res.precession_analytic_rad_s):
        print(f"{n:12.3f} {ps:22.6e} {pa:16.6e}")
    for n, ps in zip(res.refined_spin_rates_rad_s, res.refined_precession_rad_s):
        print(f"{n:12.3f} {ps:22.6e} {tuning.precession_analytic(g, n):16.6e}  (near the sweep's root)")
    print(f"tuned speed, analytic (exact linear): {res.tuned_speed_analytic_rad_s:.4f} rad/s")
    print(f"tuned speed, averaged sqrt(k/J):      {res.tuned_speed_averaged_rad_s:.4f} rad/s")
    print(
        f"tuned speed, simulated:               {res.tuned_speed_simulated_rad_s:.4f} rad/s "
        f"({res.tuned_speed_error:+.2e} relative)"
    )
    if res.warning:
        print(f"warning: {res.warning}")
    return 0


def _motion(args: argparse.Namespace):
    from tdfg import motion as mo

    parts: list[mo.Motion] = []
    if args.rate is not None:
        parts.append(mo.ConstantRate(tuple(args.rate)))
    parts += [mo.parse_sine(t, "sine") for t in args.sine]
    parts += [mo.parse_sine(t, "vibration") for t in args.vibration]
    if len(args.coning) > 1:
        raise OptionError(f"--coning: given {len(args.coning)} times; a motion has at most one coning")
    parts += [mo.parse_coning(t) for t in args.coning]
    if args.env is not None:
        parts.append(_environment_motion(args))
    if not parts:
        return mo.Motion()
    out = parts[0]
    for p in parts[1:]:
        out = out + p
    return out


def _environment_motion(args: argparse.Namespace):
    """One period of a seeded realisation of --env that the loop can follow
    (tdfg.environment.realise_followable)."""
    from tdfg import environment, sim
    from tdfg import loop as loop_mod

    env = environment.load_environment(args.env)
    option = "--duration" if args.period is None else "--period"
    period = args.duration if args.period is None else args.period
    g = _load_gyro(args.gyro, args.gimbals)
    sample_rate = loop_mod.load(args.loop, g).sample_rate_hz if args.sample_rate is None else args.sample_rate
    if math.isfinite(args.duration) and args.duration > 0 and math.isfinite(args.timestep) and args.timestep > 0:
        settle = args.settle if args.settle is not None and math.isfinite(args.settle) else 0.0
        sim.check_run_length(g, args.timestep, args.duration + max(settle, 0.0), args.max_steps)
    plan = environment.followable(env, period, [sample_rate], key=option)
    _band_check(plan.fraction, plan.describe(env.name), args.allow_band_loss)
    real = environment.realise_followable(env, period, args.seed, [sample_rate], allow_band_loss=True, key=option)
    args.realised_fraction = environment.realised_fraction(env, real)
    return real.motion()


def cmd_env(args: argparse.Namespace) -> int:
    from tdfg import environment, files

    if args.action == "estimate":
        from tdfg import estimate

        return estimate.cmd_estimate(args)
    if args.action == "plot":
        if args.output is None:
            raise OptionError("env plot: -o FILE.png is needed")
        files.check_image(args.output, "-o")
    env = environment.load_environment(args.environment)
    if args.action == "plot":
        environment.plot(env, args.output)
        print(args.output)
        return 0
    if args.json:
        print(_dumps(environment.summary(env)))
    else:
        print(environment.format_summary(env))
    return 0


def _recording_name(g, loop, res, args: argparse.Namespace) -> str:
    """What a replay's recording is called in the viewer: the command's gist."""
    motion = res.motion if len(res.motion) <= 60 else res.motion[:57] + "..."
    return f"tdfg run {g.name} {g.gimbal.count}g {loop.name}, {motion}, {res.duration_s:g} s"


def cmd_run(args: argparse.Namespace) -> int:
    import time

    from tdfg import loop as loop_mod
    from tdfg.closedloop import ClosedLoop

    g = _load_gyro(args.gyro, args.gimbals)
    overrides = {
        k: v
        for k, v in (
            ("scale_factor_asymmetry", args.asymmetry),
            ("sample_rate_hz", args.sample_rate),
            ("delay_samples", args.delay),
        )
        if v is not None
    }
    with _OptionNames(*overrides):
        loop = loop_mod.load(args.loop, g, **overrides)
    _outputs(args.rrd)
    motion = _motion(args)
    if (
        args.rrd is not None
        and args.exaggeration is not None
        and not (math.isfinite(args.exaggeration) and args.exaggeration > 0)
    ):
        raise OptionError(f"--exaggeration: must be a positive finite factor, got {args.exaggeration!r}")
    with _OptionNames("output_rate_hz", "timestep_s"):
        cl = ClosedLoop(
            g, loop, ModelOptions(platform="driven", timestep_s=args.timestep), output_rate_hz=args.output_rate
        )
    t0 = time.monotonic()
    with _OptionNames("duration_s", "settle_s"):
        res = cl.run(motion, args.duration, settle_s=args.settle, record=args.rrd is not None, max_steps=args.max_steps)
    wall = time.monotonic() - t0
    if args.rrd is not None:
        from tdfg import replay

        replay.write_rrd(
            args.rrd, cl.sim, res.arrays(), exaggeration=args.exaggeration, name=_recording_name(g, loop, res, args)
        )
    out = res.to_dict()
    out["wall_time_s"] = wall
    fraction = getattr(args, "realised_fraction", None)
    if fraction is not None:
        out["environment_realised_fraction"] = dict(zip(("W_x", "W_y", "W_z", "f_x", "f_y", "f_z"), fraction.tolist()))
    faults = res.faults()
    status = 1 if faults and not args.allow_saturation else 0
    if args.json:
        print(_dumps(out))
        _report_faults(faults, args.allow_saturation)
        return status
    print(f"{g.name}: {g.gimbal.count} gimbal(s), loop {loop.name} at {loop.sample_rate_hz:g} Hz, motion: {res.motion}")
    print(f"{res.duration_s:g} s measured after {res.settle_s:.3g} s settling ({wall:.1f} s wall)")
    print(f"{'axis':>4} {'true rate rad/s':>16} {'indicated rad/s':>16} {'drift deg/hr':>14} {'SF error':>11}")
    for k, ax in enumerate("xy"):
        sf = out["scale_factor_error"][k]
        print(
            f"{ax:>4} {out['mean_true_rate_rad_s'][k]:16.9f} {out['mean_indicated_rate_rad_s'][k]:16.9f} "
            f"{out['drift_deg_per_hr'][k]:14.6f} {'-' if sf is None else f'{sf:11.3e}':>11}"
        )
    print(f"   z {out['mean_true_rate_rad_s'][2]:16.9f}   (spin axis: no output)")
    if fraction is not None:
        from tdfg import environment

        print(f"environment variance realised: {environment.format_fraction(fraction)}")
    if args.rrd is not None:
        print(f"replay: {args.rrd} (rerun {args.rrd})")
    _report_faults(faults, args.allow_saturation)
    return status


def _report_faults(faults: list[str], allowed: bool, what: str = "measurement") -> None:
    if not faults:
        return
    said = "; ".join(faults)
    if allowed:
        print(f"tdfg: warning: {said}: the output above is outside the rebalanced, linear regime", file=sys.stderr)
    else:
        print(
            f"tdfg: error: {said}: the output is not a valid {what} (--allow-saturation to accept it)",
            file=sys.stderr,
        )


def cmd_scenario(args: argparse.Namespace) -> int:
    from tdfg import scenarios
    from tdfg.scenarios import _common

    if args.list or not args.name or args.name in ("-h", "--help"):
        for s in scenarios.ALL:
            print(f"{s.name:14} {s.summary}")
        return 0
    scenarios.load(args.name)  # refuses an unknown name before parsing the rest
    return _common.main(args.name, args.rest)


def _key_values(items: list[str], option: str) -> list[tuple[str, str]]:
    out = []
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key or not value:
            raise OptionError(f"{option}: expected KEY=VALUE, got {item!r}")
        out.append((key.strip(), value.strip()))
    return out


def cmd_trade(args: argparse.Namespace) -> int:
    from tdfg import files, trade, tradesim

    axes: dict[str, list[float]] = {}
    for k, v in _key_values(args.sweep or ["bandwidth_hz=3:200:100:log"], "--sweep"):
        if k in axes:
            raise OptionError(f"--sweep {k}: given twice")
        axes[k] = trade.values_from_spec(v)
    if not 1 <= len(axes) <= 2:
        raise OptionError(f"--sweep: one or two parameters, got {len(axes)}")
    fixed: dict[str, float] = {}
    for k, v in _key_values(args.set, "--set"):
        if k in fixed:
            raise OptionError(f"--set {k}: given twice")
        try:
            fixed[k] = float(v)
        except ValueError:
            raise OptionError(f"--set {k}: expected a number, got {v!r}") from None
    options = {"manoeuvre_rate_rad_s": "--manoeuvre-rate", "period_s": "--period"}
    try:  # the library's checks, its key named as the option
        trade.check_sweep(axes, fixed, args.manoeuvre_rate)
        if args.multibody:
            tradesim.check_period(args.period)
    except trade.TradeError as exc:
        key, sep, rest = str(exc).partition(":")
        if sep and key in options:
            raise OptionError(f"{options[key]}:{rest}") from None
        raise
    if args.plot is not None:
        files.check_image(args.plot, "--plot")
    if args.multibody and not args.no_cache and args.cache is not None:
        files.check_folder(args.cache, "--cache")
    g = _load_gyro(args.gyro, None)
    from tdfg import environment

    env = environment.load_environment(args.env)
    points = math.prod(len(v) for v in axes.values())
    if points > args.max_points:
        per_point = 4e-5 * len(env.grid_hz())  # measured: about 0.06 s on ch46c's 1400-point grid
        raise OptionError(
            f"--sweep: {points} points, about {points * per_point:.3g} s of spectral prediction; the limit is "
            f"{args.max_points:g} points (--max-points to raise it)"
        )
    spectrum = env.spectrum()
    _band_check(spectrum.grid_fraction, "the spectral prediction's grid", args.allow_band_loss)
    res = trade.sweep(
        env, g, axes, fixed, manoeuvre_rate_rad_s=args.manoeuvre_rate, allow_band_loss=True, spectrum=spectrum
    )
    if args.multibody:
        from tdfg import runner

        if res.optimum["values"] is None:
            raise OptionError(
                "--multibody: no point of the sweep is feasible (the rotor's deflection exceeds the linear "
                "range everywhere; --manoeuvre-rate): nothing to verify"
            )
        for i in tradesim.default_multibody_points(res):
            values = {**res.fixed, **res.points[i]["values"]}
            fraction = tradesim.multibody_fraction(env, g, values, args.period)
            _band_check(fraction, f"the multibody realisation at {trade._describe(values)}", args.allow_band_loss)

        with runner.from_arguments(args, "out/trade/.cache", None if not args.json else False) as r:
            tradesim.verify(res, g, args.env, seed=args.seed, period_s=args.period, runner=r, allow_band_loss=True)
            print(runner.report_line(r, "trade multibody"), file=sys.stderr)
    if args.plot is not None:
        trade.plot(res, args.plot)
    if args.json:
        print(_dumps(res.to_dict()))
    else:
        print(trade.table(res))
        print(
            f"(spectral sweep of {len(res.points)} points: {res.spectral_time_s:.2f} s; total {res.wall_time_s:.1f} s)"
        )
        if args.plot is not None:
            print(f"plot: {args.plot}")
    return 0


def cmd_terms(args: argparse.Namespace) -> int:
    import time

    from tdfg import crosscheck as terms
    from tdfg import report, runner

    g = _load_gyro(args.gyro, None)
    if args.out is not None:
        _outputs(f"{args.out}/terms.json", f"{args.out}/terms.csv")
    if args.only is not None and args.only not in {c.mechanism for c in terms.CHECKS}:
        known = ", ".join(dict.fromkeys(c.mechanism for c in terms.CHECKS))
        raise TdfgValueError(f"--only: unknown mechanism {args.only!r}; known: {known}")
    t0 = time.monotonic()
    with runner.from_arguments(args, f"{args.out or 'out/terms'}/.cache", None if not args.json else False) as r:
        results = terms.run_all(g, quick=args.quick, only=args.only, runner=r)
        print(runner.report_line(r, "terms"), file=sys.stderr)
    rows = [dict(zip(terms.HEADER, r.row())) for r in results]
    if args.out is not None:
        report.write_json(f"{args.out}/terms.json", rows)
        report.write_csv(f"{args.out}/terms.csv", terms.HEADER, [r.row() for r in results])
    if args.json:
        print(_dumps({"gyro": g.name, "terms": rows, "wall_time_s": time.monotonic() - t0}))
    else:
        print(
            f"{g.name}: simulated drift vs the closed-form error model (the report's Table 4.4-1), "
            f"{time.monotonic() - t0:.0f} s"
        )
        print(terms.table(results))
        print("(ratio: simulated / analytic total on that axis; scaling: exponent measured over the decade)")
    return 0 if all(r.within_tolerance() for r in results) else 1


def cmd_sepp(args: argparse.Namespace) -> int:
    import time

    from tdfg import environment, sepp, trade
    from tdfg import system as system_mod

    if args.period is not None and not (math.isfinite(args.period) and args.period > 0):
        raise OptionError(f"--period: must be a positive finite number of seconds, got {args.period!r}")
    if args.asymmetry is not None and not (math.isfinite(args.asymmetry) and abs(args.asymmetry) < 0.1):
        raise OptionError(f"--asymmetry: must be a finite fraction below 0.1, got {args.asymmetry!r}")
    t0 = time.monotonic()
    env = environment.load_environment(args.env)
    sysd = system_mod.load_system(args.system, loop_override=args.loop, asymmetry=args.asymmetry)
    spectrum = env.spectrum()
    for what, fraction in sepp.band_fractions(sysd, spectrum):
        _band_check(fraction, what, args.allow_band_loss)
    if args.simulate:  # the simulation's work, estimated before any of it (or the prediction) starts
        period = 1.2 if args.period is None else args.period
        plan = system_mod.plan_simulation(sysd, env, period, max_steps=args.max_steps, key="--period")
        _band_check(plan.fraction, f"the {plan.period_s:g} s realisation of {env.name}", args.allow_band_loss)
        system_mod.check_simulable(sysd, period, "--period")  # whole updates, before the prediction
    pred = sepp.predict(sysd, spectrum, title=system_mod.describe(sysd), allow_band_loss=True)
    spectral_s = time.monotonic() - t0
    faults = trade.linear_range_faults(sysd, spectrum)
    u = pred.in_units()
    out: dict = {
        "environment": env.name,
        "system": system_mod.describe(sysd),
        "sensor_drift_deg_hr": {k: v.tolist() for k, v in u["sensor_deg_hr"].items()},
        "system_drift_deg_hr": {k: v.tolist() for k, v in u["system_deg_hr"].items()},
        "system_accel_error_ug": {k: v.tolist() for k, v in u["system_accel_ug"].items()},
        "spectral_wall_s": spectral_s,
        "grid_variance_fraction": dict(zip(environment.CHANNELS, spectrum.grid_fraction.tolist())),
        "faults": faults,
    }
    text = [pred.table(vehicle=env.description or env.name, gyro=sysd.gyros[0].gyro.name)]
    text.append(f"(spectral prediction: {spectral_s:.2f} s)")
    if faults:
        text.append("linear range: " + "; ".join(faults) + ": the prediction above assumes the linear regime")
    status = 0
    if args.simulate:
        real = system_mod.realise(env, period, args.seed, sysd, allow_band_loss=True)
        fraction = environment.realised_fraction(env, real)
        lines = system_mod.predict_lines(sysd, real.motion())
        run = system_mod.simulate(sysd, real, progress=None if not args.json else False, max_steps=args.max_steps)
        comparison = system_mod.comparison(pred, lines, run)
        out["simulated"] = comparison["simulated"]
        out["predicted_for_realisation"] = comparison["predicted_for_realisation"]
        out["simulation"] = {
            "period_s": run.duration_s,
            "seed": args.seed,
            "wall_s": run.wall_s,
            "physics_steps": run.steps,
            "faults": list(run.faults),
            "realised_fraction": dict(zip(environment.CHANNELS, fraction.tolist())),
        }
        text.append("")
        text.append(
            f"Multibody system, one {run.duration_s:g} s period of {env.name} (seed {args.seed}), "
            f"{run.wall_s:.0f} s wall: totals per block"
        )
        text.append(comparison["table"])
        text.append(f"environment variance realised: {environment.format_fraction(fraction)}")
        if run.faults:
            text.append("faults: " + "; ".join(run.faults))
            status = 1
    if args.json:
        print(_dumps(out))
    else:
        print("\n".join(text))
    if faults:
        _report_faults(faults, args.allow_saturation, "prediction")
        status = status if args.allow_saturation else 1
    return status


def cmd_mjcf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tdfg.model import write_mjcf

    g = gyro_mod.load(args.gyro)
    directory = Path(args.directory)
    if directory.exists() and not directory.is_dir():
        raise OptionError(f"{directory}: exists and is not a folder")
    _outputs(*(directory / f"{g.name}_{n}gimbal.xml" for n in (1, 3)), directory / "scene.xml")
    for path in write_mjcf(directory, g):
        print(path)
    return 0


BAND_LOSS_HELP = (
    "run even if more than 1 %% of a channel's variance lies outside what the run realises or the "
    "prediction's grid holds (a warning gives each channel's fraction)"
)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), like every other refusal."""

    def error(self, message: str):
        self.exit(2, f"tdfg: error: {self.prog}: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="tdfg", description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    t = sub.add_parser("tune", help="spin-speed sweep: simulated vs analytic tuned speed")
    t.add_argument(
        "gyro", nargs="?", default="sdg1", help=f"preset ({', '.join(gyro_mod.PRESETS)}) or TOML file (default sdg1)"
    )
    t.add_argument("--gimbals", type=int, default=None, help="override the gimbal count")
    t.add_argument("--duration", type=float, default=0.2, help="seconds simulated per speed (default 0.2)")
    t.add_argument(
        "--timestep",
        type=float,
        default=ModelOptions.timestep_s,
        help=f"physics time step in s (default {ModelOptions.timestep_s:g})",
    )
    t.add_argument("--json", action="store_true", help="print one JSON object")
    t.add_argument(
        "--max-steps",
        type=_limit,
        default=MAX_STEPS,
        help=f"refuse sweeps of more physics steps (default {MAX_STEPS:.0e})",
    )
    t.set_defaults(func=cmd_tune)
    r = sub.add_parser(
        "run",
        help="closed-loop strapdown run on a moving case: drift and scale factor",
        description="Run the rebalanced gyro on a driven platform. Motions add up: "
        "--rate WX WY WZ (rad/s, case axes); --sine AXIS:AMP_RAD_S:FREQ_HZ[:PHASE_RAD] (angular rate "
        "sinusoid, repeatable); --vibration AXIS:AMP_M:FREQ_HZ[:PHASE_RAD] (linear displacement, "
        "world axes, repeatable); --coning HALF_ANGLE_RAD:RATE_RAD_S. Example: "
        "tdfg run --rate 0 0 0.1 --sine x:0.05:20 --duration 1",
    )
    r.add_argument("--gyro", default="sdg1", help="preset or TOML file (default sdg1)")
    r.add_argument("--gimbals", type=int, default=None)
    r.add_argument("--loop", default="25hz", help="25hz, 50hz or a loop TOML file (default 25hz)")
    r.add_argument("--rate", type=float, nargs=3, metavar=("WX", "WY", "WZ"), default=None)
    r.add_argument("--sine", action="append", default=[], metavar="AXIS:AMP:FREQ[:PHASE]")
    r.add_argument("--vibration", action="append", default=[], metavar="AXIS:AMP_M:FREQ[:PHASE]")
    r.add_argument("--coning", action="append", default=[], metavar="HALF_ANGLE:RATE")
    r.add_argument("--duration", type=float, default=1.0, help="measured seconds (default 1)")
    r.add_argument(
        "--settle", type=float, default=None, help="seconds before measuring (default: 12 slowest loop time constants)"
    )
    r.add_argument("--asymmetry", type=float, default=None, help="torquer scale-factor asymmetry")
    r.add_argument("--sample-rate", type=float, default=None, help="loop sample rate, Hz")
    r.add_argument("--delay", type=int, default=None, help="loop delay, whole samples")
    r.add_argument("--output-rate", type=float, default=1000.0, help="output rate, Hz (default 1000)")
    r.add_argument("--timestep", type=float, default=ModelOptions.timestep_s)
    r.add_argument("--rrd", default=None, help="write a Rerun replay here (open with `rerun PATH`)")
    r.add_argument(
        "--exaggeration",
        type=float,
        default=None,
        help="deflection factor in the replay (default: the largest deflection drawn at about 0.1 rad)",
    )
    r.add_argument(
        "--env",
        default=None,
        metavar="NAME|FILE",
        help="vibrate the case with a realisation of this environment (ch46c, broadband, or a TOML/CSV file)",
    )
    r.add_argument("--seed", type=_seed, default=0, help="seed of the environment realisation (default 0)")
    r.add_argument(
        "--period",
        type=float,
        default=None,
        help="period of the environment realisation, s (default: --duration, so window means are exact)",
    )
    r.add_argument("--json", action="store_true")
    r.add_argument(
        "--max-steps",
        type=_limit,
        default=MAX_STEPS,
        help=f"refuse runs of more physics steps (default {MAX_STEPS:.0e}, about ten minutes)",
    )
    r.add_argument(
        "--allow-saturation",
        action="store_true",
        help="exit 0 even if the torquer saturated or the rotor left the linear range (a warning is printed)",
    )
    r.add_argument("--allow-band-loss", action="store_true", help=BAND_LOSS_HELP)
    r.set_defaults(func=cmd_run)
    sc = sub.add_parser(
        "scenario",
        help="run a scenario script (--list shows them)",
        description="Run a registered scenario: tdfg scenario NAME [--quick] [--out DIR] [--rrd PATH] "
        "(tdfg scenario NAME --help for its options; --list for the names).",
    )
    sc.add_argument("name", nargs="?", default=None, help="scenario name (see --list)")
    sc.add_argument("--list", action="store_true")
    sc.add_argument("rest", nargs=argparse.REMAINDER)
    sc.set_defaults(func=cmd_scenario)
    te = sub.add_parser("terms", help="error-model cross-check: each mechanism, analytic vs simulated")
    te.add_argument("--gyro", default="sdg1", help="preset or TOML file (default sdg1)")
    te.add_argument("--quick", action="store_true", help="half-length runs")
    te.add_argument("--out", default=None, help="also write terms.json and terms.csv here")
    te.add_argument("--only", default=None, metavar="MECHANISM", help="only the checks of this mechanism")
    te.add_argument("--json", action="store_true")
    runner_arguments(te, "OUT/.cache, or out/terms/.cache without --out")
    te.set_defaults(func=cmd_terms)
    e = sub.add_parser("env", help="inspect a vibration environment: show its rms and peaks, or plot its spectra")
    e.add_argument("action", choices=("show", "plot", "estimate"))
    e.add_argument("environment", help="preset (ch46c, broadband) or a TOML / CSV file; estimate: a recording CSV")
    e.add_argument(
        "-o",
        "--output",
        default=None,
        help="plot: the PNG to write (needs matplotlib: pip install 'tdfg[docs]'); estimate: the CSV",
    )
    e.add_argument("--json", action="store_true", help="show: one JSON object (rms per channel in SI, peaks_hz, ...)")
    from tdfg import estimate as estimate_mod

    estimate_mod.add_options(e)
    e.set_defaults(func=cmd_env)
    sp = sub.add_parser(
        "sepp",
        help="system error prediction: the report's Table 5.2-2 / 5.2-3 for a strapdown system",
        description="Spectral prediction of the strapdown system's errors per mechanism (sensor drift, "
        "system drift, processed specific-force error); --simulate also runs the multibody system on one "
        "realisation and compares. Example: tdfg sepp --env ch46c --loop 50hz",
    )
    sp.add_argument("--env", default="ch46c", help="ch46c, broadband, harmonic or a TOML / CSV file (default ch46c)")
    sp.add_argument("--system", default="sdg1", help="system preset or TOML file (default sdg1)")
    sp.add_argument("--loop", default=None, help="replace every gyro's loop (25hz, 50hz or a file)")
    sp.add_argument(
        "--asymmetry",
        type=float,
        default=None,
        help="torquer scale-factor asymmetry of every gyro (default: the system's, the report's 50e-6)",
    )
    sp.add_argument("--simulate", action="store_true", help="also simulate the multibody system on one realisation")
    sp.add_argument("--seed", type=_seed, default=0, help="seed of the realisation (default 0)")
    sp.add_argument("--period", type=float, default=None, help="period of the realisation, s (default 1.2)")
    sp.add_argument("--json", action="store_true")
    sp.add_argument(
        "--max-steps",
        type=_limit,
        default=MAX_STEPS,
        help=f"--simulate: refuse runs of more physics steps, all gyros together (default {MAX_STEPS:.0e})",
    )
    sp.add_argument(
        "--allow-saturation",
        action="store_true",
        help="exit 0 even if the environment's 3-sigma demand saturates a torquer or leaves the linear range",
    )
    sp.add_argument("--allow-band-loss", action="store_true", help=BAND_LOSS_HELP)
    sp.set_defaults(func=cmd_sepp)
    tr = sub.add_parser(
        "trade",
        help="design trade: total system drift against loop bandwidth, detuning, gimbals, asymmetry",
        description="Sweep one or two parameters (bandwidth_hz, spin_ratio, gimbals, asymmetry, damping_gain) "
        "of the report's two-gyro system in an environment; spectral prediction at every point, multibody "
        "verification at selected points (--multibody). Values: LO:HI:N[:log] or A,B,C. Example: "
        "tdfg trade --env broadband --sweep bandwidth_hz=3:200:100:log --plot trade.png (docs/trade.md)",
    )
    tr.add_argument("--env", default="ch46c", help="ch46c, broadband, harmonic, or a TOML / CSV file (default ch46c)")
    tr.add_argument("--gyro", default="sdg1", help="preset or TOML file (default sdg1)")
    tr.add_argument("--sweep", action="append", default=[], metavar="KEY=VALUES", help="a swept parameter (1 or 2)")
    tr.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a fixed parameter")
    tr.add_argument(
        "--manoeuvre-rate",
        type=float,
        default=0.5,
        help="sustained vehicle rate the loop must hold within the linear range, rad/s (default 0.5)",
    )
    tr.add_argument("--multibody", action="store_true", help="verify the first, optimum, worst and last points")
    tr.add_argument("--seed", type=_seed, default=1, help="seed of the multibody realisation (default 1)")
    tr.add_argument(
        "--max-points", type=_limit, default=5000, help="refuse sweeps of more points (default 5000, about 3 minutes)"
    )
    tr.add_argument("--allow-band-loss", action="store_true", help=BAND_LOSS_HELP)
    tr.add_argument("--period", type=float, default=1.0, help="multibody realisation length, s (default 1)")
    tr.add_argument("--plot", default=None, metavar="PNG", help="write the plot here (needs matplotlib)")
    tr.add_argument("--json", action="store_true", help="print one JSON object: points, optimum, multibody")
    runner_arguments(tr, "out/trade/.cache")
    tr.set_defaults(func=cmd_trade)
    from tdfg import calibrate as calibrate_mod  # its handler lives there; cvxpy is imported on use

    calibrate_mod.add_parser(sub)
    from tdfg.lab import cli as lab_cli

    lab_cli.add_parser(sub)
    x = sub.add_parser("mjcf", help="write the MJCF models (1 and 3 gimbals) and a viewer scene")
    x.add_argument("directory", nargs="?", default="mjcf")
    x.add_argument("--gyro", default="sdg1")
    x.set_defaults(func=cmd_mjcf)
    return p


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Python and NumPy warnings as one line on stderr, like every other report."""
    text = " ".join(str(message).split())
    print(f"tdfg: warning: {category.__name__}: {text}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns the exit status: 0 done, 1 a result outside its tolerance or a
    faulty run, 2 a refusal (one line naming the input), 130 interrupted."""
    import warnings

    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            return args.func(args)
    except TdfgError as exc:
        print(f"tdfg: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tdfg: interrupted; no partial output was written", file=sys.stderr)
        return 130
    except BrokenPipeError:
        sys.stderr.close()  # the reader went away (e.g. `| head`): nothing more to say
        return 1
    except Exception as exc:
        if args.debug:
            raise
        print(
            f"tdfg: internal error: {type(exc).__name__}: {exc} (rerun with --debug for the traceback)", file=sys.stderr
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())

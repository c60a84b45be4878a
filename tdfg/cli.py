"""Command line: ``tdfg SUBCOMMAND``. Subcommands compose the library; they compute nothing themselves.

The options are declared in tdfg.cli_parser; every check of an input is the library's, and a
refusal (tdfg.TdfgError) becomes one line and exit status 2 (:func:`main`).
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import operator
import os
import sys
from collections.abc import Callable
from typing import Any

from tdfg import _interrupts, cli_parser  # _interrupts first: Ctrl-C / SIGTERM while importing: one line
from tdfg import gyro as gyro_mod
from tdfg.errors import TdfgError, TdfgValueError

OptionError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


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


def _band_check(fraction, what: str, allow: bool) -> None:
    """Refuse (or, with --allow-band-loss, warn on one line) when `what` loses a material part of a
    channel's variance (tdfg.environment.refuse_loss): before any work, naming the option. `allow` is
    the environment's accept_band_loss, which the flag sets once and the API then reads."""
    from tdfg import environment

    loss = environment.refuse_loss(fraction, what, allow, OptionError, "--allow-band-loss")
    if loss is not None:
        print(f"tdfg: warning: {loss}", file=sys.stderr)


def _load_gyro(spec: str, gimbals: int | None) -> gyro_mod.Gyro:
    """The gyro `spec`, with `gimbals` gimbals when given (the gyro's validation refuses a bad count)."""
    g = gyro_mod.load_gyro(spec)
    return g if gimbals is None else g.with_gimbal_count(gimbals)


def cmd_tune(args: argparse.Namespace) -> int:
    from tdfg import report, tuning
    from tdfg.model import ModelOptions

    g = _load_gyro(args.gyro, args.gimbals)
    res = tuning.tune_sweep(
        g, ModelOptions(timestep_s=args.timestep), duration_s=args.duration, max_steps=args.max_steps
    )
    if args.json:
        print(_dumps(res.to_dict()))
        return 0
    print(
        f"{g.name}: {res.gimbals} gimbal(s), time step {res.timestep_s:g} s, "
        f"{args.duration:g} s of free precession per speed"
    )
    rows = [list(r) for r in zip(res.spin_rates_rad_s, res.precession_simulated_rad_s, res.precession_analytic_rad_s)]
    rows += [
        [n, p, tuning.precession_analytic(g, n)]
        for n, p in zip(res.refined_spin_rates_rad_s, res.refined_precession_rad_s)
    ]
    notes = [""] * len(res.spin_rates_rad_s) + ["  (near the sweep's root)"] * len(res.refined_spin_rates_rad_s)
    header = ["spin rad/s", "precession sim rad/s", "analytic rad/s"]
    print(report.table(header, rows, [".3f", ".6e", ".6e"], widths=[12, 22, 16], sep=" ", notes=notes))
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
    """The case motion the options describe (their parts added up: the motion refuses a second
    coning), and the realised variance fraction of --env (None without it)."""
    from tdfg import motion as mo

    parts: list[mo.Motion] = [mo.ConstantRate(tuple(args.rate))] if args.rate is not None else []
    parts += [mo.parse_sine(t, "sine") for t in args.sine]
    parts += [mo.parse_sine(t, "vibration") for t in args.vibration]
    parts += [mo.parse_coning(t) for t in args.coning]
    out = functools.reduce(operator.add, parts) if parts else None  # refused here, before any synthesis
    if args.env is None:
        return (out if out is not None else mo.Motion()), None
    environment_motion, fraction = _environment_motion(args)
    return (environment_motion if out is None else out + environment_motion), fraction


def _environment_motion(args: argparse.Namespace):
    """One period of a seeded realisation of --env that the loop can follow
    (tdfg.environment.realise_followable)."""
    from tdfg import environment, sim
    from tdfg import loop as loop_mod

    env = environment.load_environment(args.env).accepting_band_loss(args.allow_band_loss)
    option = "--duration" if args.period is None else "--period"
    period = args.duration if args.period is None else args.period
    g = _load_gyro(args.gyro, args.gimbals)
    sample_rate = loop_mod.load_loop(args.loop, g).sample_rate_hz if args.sample_rate is None else args.sample_rate
    if math.isfinite(args.duration) and args.duration > 0 and math.isfinite(args.timestep) and args.timestep > 0:
        settle = args.settle if args.settle is not None and math.isfinite(args.settle) else 0.0
        sim.check_run_length(g, args.timestep, args.duration + max(settle, 0.0), args.max_steps)
    plan = environment.followable(env, period, [sample_rate], key=option)
    _band_check(plan.fraction, plan.describe(env.name), env.accept_band_loss)
    real = environment.realise_followable(env, period, args.seed, [sample_rate], key=option)
    return real.motion(), environment.realised_fraction(env, real)


def cmd_env(args: argparse.Namespace) -> int:
    from tdfg import environment, files

    if args.environment is None and args.action != "mil810h":
        raise OptionError(f"env {args.action}: the environment (or recording) is needed")
    if args.action == "estimate":
        from tdfg import estimate_cli

        return estimate_cli.cmd_estimate(args)
    if args.action == "mil810h":
        from tdfg.environment import profiles, standards

        prof = standards.mil810h_profile(args.aircraft, args.location, level=args.level, axes=args.axes)
        if args.output is not None:
            csv = str(args.output).lower().endswith(".csv")
            text = profiles.psd_table_text(prof.environment()) if csv else profiles.profile_toml_text(prof)
            files.write_text(args.output, text)
        print(_dumps(profiles.profile_summary(prof)) if args.json else profiles.format_profile(prof))
        return 0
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


def _recording_name(g, loop, res) -> str:
    """What a replay's recording is called in the viewer: the command's gist."""
    motion = res.motion if len(res.motion) <= 60 else res.motion[:57] + "..."
    return f"tdfg run {g.name} {g.gimbal.count}g {loop.name}, {motion}, {res.duration_s:g} s"


def _run_table(out: dict) -> str:
    """cmd_run's table: mean rates, drift and scale-factor error per output axis, and the spin axis's rate."""
    from tdfg import report

    sf = ["-" if v is None else v for v in out["scale_factor_error"]]
    rows: list[list[Any]] = [
        [ax, out["mean_true_rate_rad_s"][k], out["mean_indicated_rate_rad_s"][k], out["drift_deg_per_hr"][k], sf[k]]
        for k, ax in enumerate("xy")
    ]
    rows.append(["z", out["mean_true_rate_rad_s"][2]])
    return report.table(
        ["axis", "true rate rad/s", "indicated rad/s", "drift deg/hr", "SF error"],
        rows,
        ["", ".9f", ".9f", ".6f", ".3e"],
        widths=[4, 16, 16, 14, 11],
        sep=" ",
        notes=["", "", "   (spin axis: no output)"],
    )


def cmd_run(args: argparse.Namespace) -> int:
    import time

    from tdfg import environment
    from tdfg import loop as loop_mod
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    g = _load_gyro(args.gyro, args.gimbals)
    overrides = {
        "scale_factor_asymmetry": args.asymmetry,
        "sample_rate_hz": args.sample_rate,
        "delay_samples": args.delay,
    }
    loop = loop_mod.load_loop(args.loop, g, **{k: v for k, v in overrides.items() if v is not None})
    _outputs(args.rrd)
    motion, fraction = _motion(args)
    if args.rrd is not None and args.exaggeration is not None:
        from tdfg import replay

        replay.check_exaggeration(args.exaggeration)  # before the run, not after it
    cl = ClosedLoop(g, loop, ModelOptions(platform="driven", timestep_s=args.timestep), output_rate_hz=args.output_rate)
    t0 = time.monotonic()
    res = cl.run(motion, args.duration, settle_s=args.settle, record=args.rrd is not None, max_steps=args.max_steps)
    wall = time.monotonic() - t0
    if args.rrd is not None:
        from tdfg import replay

        replay.write_rrd(
            args.rrd, cl.sim, res.arrays(), exaggeration=args.exaggeration, name=_recording_name(g, loop, res)
        )
    out = res.to_dict()
    out["wall_time_s"] = wall
    if fraction is not None:
        out["environment_realised_fraction"] = dict(zip(environment.CHANNELS, fraction.tolist()))
    faults = res.faults()
    status = 1 if faults and not args.allow_saturation else 0
    if args.json:
        print(_dumps(out))
        _report_faults(faults, args.allow_saturation)
        return status
    print(f"{g.name}: {g.gimbal.count} gimbal(s), loop {loop.name} at {loop.sample_rate_hz:g} Hz, motion: {res.motion}")
    print(f"{res.duration_s:g} s measured after {res.settle_s:.3g} s settling ({wall:.1f} s wall)")
    print(_run_table(out))
    if fraction is not None:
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


def _key_values(items: list[str], option: str, parse: Callable[[str], Any] = str) -> dict[str, Any]:
    """``KEY=VALUE`` items as {key: parse(value)}; refuses a malformed item, a key given twice and
    a value `parse` rejects (its TdfgError, or a ValueError: not a number), naming `option` and the key."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = (s.strip() for s in item.partition("="))
        if not sep or not key or not value:
            raise OptionError(f"{option}: expected KEY=VALUE, got {item!r}")
        if key in out:
            raise OptionError(f"{option} {key}: given twice")
        try:
            out[key] = parse(value)
        except TdfgError as exc:  # the parser's own refusal, named by the option and key
            raise OptionError(f"{option} {key}: {exc}") from None
        except ValueError:
            raise OptionError(f"{option} {key}: expected a number, got {value!r}") from None
    return out


def cmd_trade(args: argparse.Namespace) -> int:
    from tdfg import files, trade, tradesim

    axes = _key_values(args.sweep or ["bandwidth_hz=3:200:100:log"], "--sweep", trade.values_from_spec)
    fixed = _key_values(args.set, "--set", float)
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
    if args.mount is not None:  # the structure's vibration through the mount (tdfg.mount)
        from tdfg import mount

        env = mount.mounted(env, mount.load_mount(args.mount))
    env = env.accepting_band_loss(args.allow_band_loss)
    points = math.prod(len(v) for v in axes.values())
    if points > args.max_points:
        per_point = 4e-5 * len(env.grid_hz())  # measured: about 0.06 s on ch46c's 1400-point grid
        raise OptionError(
            f"--sweep: {points} points, about {points * per_point:.3g} s of spectral prediction; the limit is "
            f"{args.max_points:g} points (--max-points to raise it)"
        )
    spectrum = env.spectrum()
    _band_check(spectrum.grid_fraction, "the spectral prediction's grid", env.accept_band_loss)
    res = trade.trade_sweep(env, g, axes, fixed, manoeuvre_rate_rad_s=args.manoeuvre_rate, spectrum=spectrum)
    if args.multibody:
        from tdfg import runner

        for i in tradesim.default_multibody_points(res):  # refuses a sweep with no feasible point
            values = {**res.fixed, **res.points[i]["values"]}
            fraction = tradesim.multibody_fraction(env, g, values, args.period)
            _band_check(fraction, f"the multibody realisation at {trade._describe(values)}", env.accept_band_loss)

        with runner.from_arguments(args, "out/trade/.cache", None if not args.json else False) as r:
            mount_file = None if args.mount is None else os.path.abspath(args.mount)  # for the workers
            tradesim.verify(res, g, args.env, seed=args.seed, period_s=args.period, runner=r, mount=mount_file)
            print(runner.report_line(r, "trade multibody"), file=sys.stderr)
    ranking = _rank_position(args, res, g, spectrum) if args.rank_position is not None else None
    if args.plot is not None:
        trade.plot(res, args.plot)
    if args.json:
        print(_dumps({**res.to_dict(), **({"position_ranking": ranking} if ranking else {})}))
    else:
        print(trade.table(res))
        if ranking:
            print(
                f"by position error after {ranking['duration_s'] / 3600:g} h: {trade._describe(ranking['values'])}: "
                f"{ranking['position_error_m']:.0f} m; at the drift optimum "
                f"{ranking['position_at_drift_optimum_m']:.0f} m"
            )
        print(
            f"(spectral sweep of {len(res.points)} points: {res.spectral_time_s:.2f} s; total {res.wall_time_s:.1f} s)"
        )
        if args.plot is not None:
            print(f"plot: {args.plot}")
    return 0


def _rank_position(args: argparse.Namespace, res, g, spectrum) -> dict:
    """--rank-position: the sweep's points by position error after the flight (tdfg.navbudget)."""
    import math

    from tdfg import navbudget, navigation

    duration = navbudget.parse_duration_s(args.rank_position, "--rank-position")
    try:
        lat, heading, speed = (float(x) for x in args.flight.split(","))
    except ValueError:
        raise OptionError(f"--flight: expected LAT,HEADING,SPEED (deg, deg, m/s), got {args.flight!r}") from None
    flight = navigation.Flight(math.radians(lat), math.radians(heading), speed)
    return navbudget.rank_by_position(res, g, spectrum, flight, duration)


def cmd_terms(args: argparse.Namespace) -> int:
    import time

    from tdfg import crosscheck, report, runner

    g = _load_gyro(args.gyro, None)
    if args.out is not None:
        _outputs(f"{args.out}/terms.json", f"{args.out}/terms.csv")
    crosscheck.checks(args.only)  # refuses an unknown mechanism before any run
    t0 = time.monotonic()
    with runner.from_arguments(args, f"{args.out or 'out/terms'}/.cache", None if not args.json else False) as r:
        results = crosscheck.cross_check(g, quick=args.quick, only=args.only, runner=r)
        print(runner.report_line(r, "terms"), file=sys.stderr)
    rows = [dict(zip(crosscheck.HEADER, r.row())) for r in results]
    if args.out is not None:
        report.write_json(f"{args.out}/terms.json", rows)
        report.write_csv(f"{args.out}/terms.csv", crosscheck.HEADER, [r.row() for r in results])
    if args.json:
        print(_dumps({"gyro": g.name, "terms": rows, "wall_time_s": time.monotonic() - t0}))
    else:
        print(
            f"{g.name}: simulated drift vs the closed-form error model (the report's Table 4.4-1), "
            f"{time.monotonic() - t0:.0f} s"
        )
        print(crosscheck.table(results))
        print("(ratio: simulated / analytic total on that axis; scaling: exponent measured over the decade)")
    return 0 if all(r.within_tolerance() for r in results) else 1


def _table_out(args: argparse.Namespace, u: dict | None = None, name: str = "") -> str | None:
    """`sepp --table-out FILE.toml`: without `u`, check the file before the work; with the
    prediction in printed units, write it as the table tdfg calibrate reads (calibrate.table_text)."""
    from tdfg import files

    if args.table_out is None:
        return None
    if u is None:
        if not str(args.table_out).lower().endswith(".toml"):
            raise OptionError(f"--table-out: writes a TOML table (FILE.toml), got {args.table_out!r}")
        files.check_writable(args.table_out)
        return None
    from tdfg.calibrate.table import table_text

    blocks = {"sensor": u["sensor_deg_hr"], "system": u["system_deg_hr"], "accel": u["system_accel_ug"]}
    return str(files.write_text(args.table_out, table_text(blocks, f"sepp {name}")))


def _case_environment(spec: str, mount_file: str | None, sysd=None):
    """The environment at the case: `spec`, through the isolator mount (tdfg.mount) where one is given
    (`spec` is then the structure's vibration at the mount), the block carrying `sysd`'s gyros (Mo-8)."""
    from tdfg import environment

    env = environment.load_environment(spec)
    if mount_file is None:
        return env
    from tdfg import mount, mountreaction

    load = None if sysd is None else (lambda f: mountreaction.system_load(sysd, f))
    return mount.mounted(env, mount.load_mount(mount_file), load)


def cmd_sepp(args: argparse.Namespace) -> int:
    import time

    from tdfg import environment, sepp, systemcompare, trade
    from tdfg import system as system_mod

    if args.period is not None:
        system_mod.check_period(args.period, "--period")
    _table_out(args)
    t0 = time.monotonic()
    sysd = system_mod.load_system(args.system, loop_override=args.loop, asymmetry=args.asymmetry)
    env = _case_environment(args.env, args.mount, sysd).accepting_band_loss(args.allow_band_loss)
    spectrum = env.spectrum()
    for what, fraction in sepp.band_fractions(sysd, spectrum):
        _band_check(fraction, what, env.accept_band_loss)
    if args.simulate:  # the simulation's work, estimated before any of it (or the prediction) starts
        period = 1.2 if args.period is None else args.period
        plan = system_mod.plan_simulation(sysd, env, period, max_steps=args.max_steps, key="--period")
        _band_check(plan.fraction, f"the {plan.period_s:g} s realisation of {env.name}", env.accept_band_loss)
        system_mod.check_simulable(sysd, period, "--period")  # whole updates, before the prediction
    pred = sepp.predict_system_errors(sysd, spectrum, title=system_mod.describe(sysd), lines=True)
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
    if args.table_out is not None:
        out["table_out"] = _table_out(args, u, env.name)
    text = [pred.table(vehicle=env.description or env.name, gyro=sysd.gyros[0].gyro.name, digits=args.digits)]
    text.append(f"(spectral prediction: {spectral_s:.2f} s)")
    if faults:
        text.append("linear range: " + "; ".join(faults) + ": the prediction above assumes the linear regime")
    status = 0
    if args.simulate:
        real = system_mod.realise(env, period, args.seed, sysd)
        fraction = environment.realised_fraction(env, real)
        lines = system_mod.predict_lines(sysd, real.motion())
        run = system_mod.simulate_system(
            sysd, real, progress=None if not args.json else False, max_steps=args.max_steps
        )
        comparison = systemcompare.comparison(pred, lines, run)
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


def cmd_nav(args: argparse.Namespace) -> int:
    import math

    from tdfg import environment, files, navbudget, navigation, sepp
    from tdfg import system as system_mod

    duration = navbudget.parse_duration_s(args.duration, "--duration")
    times = [navbudget.parse_duration_s(t, "--times") for t in args.times.split(",")] if args.times else []
    times = sorted(times) or [duration * k / 4 for k in (1, 2, 3, 4)]
    if args.plot is not None:
        files.check_image(args.plot, "--plot")
    flight = navigation.Flight(math.radians(args.latitude), math.radians(args.heading), args.speed)
    env = environment.load_environment(args.env).accepting_band_loss(args.allow_band_loss)
    sysd = system_mod.load_system(args.system, loop_override=args.loop, asymmetry=args.asymmetry)
    spectrum = env.spectrum()
    for what, fraction in sepp.band_fractions(sysd, spectrum):
        _band_check(fraction, what, env.accept_band_loss)
    title = (
        f"{env.name}, {system_mod.describe(sysd)}: latitude {args.latitude:g} deg, heading {args.heading:g} deg, "
        f"{args.speed:g} m/s"
    )
    grid = sorted({*times, *([duration * k / 120 for k in range(121)] if args.plot is not None else [])})
    fine = navbudget.navigation_budget(sysd, spectrum, flight, grid, title=title)
    b = fine.select(times)
    if args.plot is not None:
        navbudget.plot(fine, args.plot)
    if args.json:
        print(_dumps(b.to_dict()))
    else:
        print(navbudget.table(b))
        print("largest at the last time: " + ", ".join(f"{k} {v:.0f} m" for k, v in navbudget.dominant(b)))
        if args.plot is not None:
            print(f"plot: {args.plot}")
    return 0


def cmd_mjcf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tdfg.model import write_mjcf

    for path in write_mjcf(Path(args.directory), gyro_mod.load_gyro(args.gyro)):
        print(path)
    return 0


HANDLERS: dict[str, Callable[[argparse.Namespace], int]] = {
    "tune": cmd_tune,
    "run": cmd_run,
    "scenario": cmd_scenario,
    "terms": cmd_terms,
    "env": cmd_env,
    "sepp": cmd_sepp,
    "trade": cmd_trade,
    "nav": cmd_nav,
    "mjcf": cmd_mjcf,
}


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The ``tdfg`` parser (tdfg.cli_parser) with this module's handlers, the subcommand that
    `argv` (sys.argv without it) runs declared in full."""
    return cli_parser.build(HANDLERS, __doc__.splitlines()[0] if __doc__ else "", argv)


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Python and NumPy warnings as one line on stderr, like every other report."""
    text = " ".join(str(message).split())
    print(f"tdfg: warning: {category.__name__}: {text}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns the exit status: 0 done, 1 a result outside its tolerance or a
    faulty run, 2 a refusal (one line naming the input, the option first where the library's key
    is an option's: tdfg.cli_parser.option_named), 130 interrupted."""
    import warnings

    args = build_parser(argv).parse_args(argv)
    try:
        from tdfg import limits

        limits.check_settings()  # every command: a malformed limit refused before any work
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            return args.func(args)
    except TdfgError as exc:
        print(f"tdfg: error: {cli_parser.option_named(str(exc), args)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM (tdfg._interrupts)
        print(_interrupts.MESSAGE, file=sys.stderr)
        return _interrupts.exit_status(exc)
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

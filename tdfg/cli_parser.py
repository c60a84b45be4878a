"""The ``tdfg`` command's options: every subcommand's parser, each shared option declared once.

An option that sets a library key (``--delay`` sets a loop's ``delay_samples``) is declared with
that key (:func:`keyed`); a refusal whose message starts with the key is then reported naming the
option first (``--delay (delay_samples: ...)``, :func:`option_named`). The handlers are passed in
(:func:`build`), so that this module imports none of the command line's code; it imports nothing
of the simulation either (the names and defaults it shows come from tdfg.registry), and a
subcommand's options are declared only when that subcommand is run, so that ``tdfg --help`` and
``tdfg SUBCOMMAND --help`` answer at once.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import Any

from tdfg import registry

MAX_STEPS = registry.MAX_STEPS
GYRO_HELP = f"{registry.listed(registry.GYRO_PRESETS)} (the presets) or a TOML file (default sdg1)"
LOOP_HELP = f"{registry.NAMED_LOOPS}, or a loop TOML file (default 25hz)"
ENV_NAMES = f"{registry.listed(registry.ENV_PRESETS)} (the presets), mil810h:AIRCRAFT:LOCATION or a TOML / CSV file"
ENV_HELP = f"{ENV_NAMES} (default ch46c)"
SYSTEM_HELP = f"{registry.listed(registry.SYSTEM_PRESETS)} (the presets) or a TOML file (default sdg1)"
BAND_LOSS_HELP = (
    "run even if more than 1 %% of a channel's variance lies outside what the run realises or the "
    "prediction's grid holds (a warning gives each channel's fraction)"
)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), like every other refusal."""

    def error(self, message: str):
        self.exit(2, f"tdfg: error: {self.prog}: {message}\n")


def seed(text: str) -> int:
    """argparse type of --seed: a whole number >= 0 (numpy's generators take no negative seed)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 0, got {text!r}")
    return v


def limit(text: str) -> float:
    """argparse type of a limit (--max-steps, --max-points): a positive finite number; nan or inf
    would switch the limit off."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text!r}")
    return v


# --------------------------------------------------------------------------- shared options


def keyed(p: argparse.ArgumentParser, flag: str, key: str, **kw: Any) -> None:
    """``p.add_argument(flag, **kw)`` for an option that sets the library key `key`."""
    action = p.add_argument(flag, **kw)
    keys = dict(p.get_default("option_keys") or {})
    keys[key] = (flag, action.dest)
    p.set_defaults(option_keys=keys)


def option_named(message: str, args: argparse.Namespace) -> str:
    """`message` with the option first when it starts with the library key of an option given."""
    for key, (flag, dest) in (getattr(args, "option_keys", None) or {}).items():
        if message.startswith(f"{key}:") and getattr(args, dest, None) not in (None, []):
            return f"{flag} ({message})"
    return message


def system_options(p: argparse.ArgumentParser) -> None:
    """--system, --loop (every gyro's) and --asymmetry (every gyro's torquer), as sepp and nav take them."""
    p.add_argument("--system", default="sdg1", help=SYSTEM_HELP)
    p.add_argument("--loop", default=None, help=f"replace every gyro's loop: {registry.NAMED_LOOPS}, or a file")
    keyed(
        p,
        "--asymmetry",
        "scale_factor_asymmetry",
        type=float,
        default=None,
        help="torquer scale-factor asymmetry of every gyro (default: the system's, the report's 50e-6)",
    )


def gyro_option(p: argparse.ArgumentParser, help: str = GYRO_HELP) -> None:
    p.add_argument("--gyro", default="sdg1", help=help)


def gimbals_option(p: argparse.ArgumentParser) -> None:
    keyed(
        p,
        "--gimbals",
        "gimbal.count",
        type=int,
        default=None,
        help=f"override the gimbal count (1 to {registry.MAX_GIMBALS})",
    )


def json_option(p: argparse.ArgumentParser, help: str = "print one JSON object") -> None:
    p.add_argument("--json", action="store_true", help=help)


def timestep_option(p: argparse.ArgumentParser) -> None:
    keyed(
        p,
        "--timestep",
        "timestep_s",
        type=float,
        default=registry.TIMESTEP_S,
        help=f"physics time step in s (default {registry.TIMESTEP_S:g})",
    )


def max_steps_option(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--max-steps", type=limit, default=MAX_STEPS, help=what.format(default=f"{MAX_STEPS:.0e}"))


def allow_band_loss_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--allow-band-loss", action="store_true", help=BAND_LOSS_HELP)


def guard_options(p: argparse.ArgumentParser, steps: str, saturation: str) -> None:
    """The guards of a simulating command: --max-steps (help `steps`), --allow-saturation (help
    `saturation`) and --allow-band-loss."""
    max_steps_option(p, steps)
    p.add_argument("--allow-saturation", action="store_true", help=saturation)
    allow_band_loss_option(p)


def seed_option(p: argparse.ArgumentParser, default: int, what: str) -> None:
    p.add_argument("--seed", type=seed, default=default, help=f"seed of {what} (default {default})")


def digits(text: str) -> int:
    """argparse type of --digits: a whole number in [0, 12]."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if not 0 <= v <= 12:
        raise argparse.ArgumentTypeError(f"must lie in [0, 12], got {text!r}")
    return v


def digits_option(p: argparse.ArgumentParser, default: int = 3) -> None:
    p.add_argument(
        "--digits",
        type=digits,
        default=default,
        help=f"decimals in the table (default {default}; an entry that rounds to zero reads '—')",
    )


# --------------------------------------------------------------------------- subcommands

#: Each subcommand's line in ``tdfg --help`` (its parser is declared only when it runs).
HELP = {
    "tune": "spin-speed sweep: simulated vs analytic tuned speed",
    "run": "closed-loop strapdown run on a moving case: drift and scale factor",
    "scenario": "run a scenario script (--list shows them)",
    "terms": "error-model cross-check: each mechanism, analytic vs simulated",
    "env": "inspect a vibration environment: show its rms and peaks, plot its spectra, or estimate one",
    "sepp": "system error prediction: the report's Table 5.2-2 / 5.2-3 for a strapdown system",
    "trade": "design trade: total system drift against loop bandwidth, detuning, gimbals, asymmetry",
    "calibrate": "the environment that reproduces a table of sensor and system errors (a semidefinite program)",
    "lab": "the virtual test lab: multi-position, rate-table ... tests and the spec sheet",
    "nav": "navigation errors: each row of the system's error table as position error over a flight",
    "yield": "production yield: a population of builds from tolerances against a budget, Sobol indices, allocation",
    "mjcf": "write the MJCF models (1 and 3 gimbals) and a viewer scene",
}


def _tune(sub: Any) -> argparse.ArgumentParser:
    t = sub.add_parser("tune", help=HELP["tune"])
    t.add_argument("gyro", nargs="?", default="sdg1", help=GYRO_HELP)
    gimbals_option(t)
    keyed(t, "--duration", "duration_s", type=float, default=0.2, help="seconds simulated per speed (default 0.2)")
    timestep_option(t)
    json_option(t)
    max_steps_option(t, "refuse sweeps of more physics steps (default {default})")
    return t


RUN_DESCRIPTION = (
    "Run the rebalanced gyro on a driven platform. Motions add up: "
    "--rate WX WY WZ (rad/s, case axes); --sine AXIS:AMP_RAD_S:FREQ_HZ[:PHASE_RAD] (angular rate "
    "sinusoid, repeatable); --vibration AXIS:AMP_M:FREQ_HZ[:PHASE_RAD] (linear displacement, "
    "world axes, repeatable); --coning HALF_ANGLE_RAD:RATE_RAD_S. Example: "
    "tdfg run --rate 0 0 0.1 --sine x:0.05:20 --duration 1"
)


def _run(sub: Any) -> argparse.ArgumentParser:
    r = sub.add_parser("run", help=HELP["run"], description=RUN_DESCRIPTION)
    gyro_option(r)
    gimbals_option(r)
    r.add_argument("--loop", default="25hz", help=LOOP_HELP)
    r.add_argument("--rate", type=float, nargs=3, metavar=("WX", "WY", "WZ"), default=None)
    r.add_argument("--sine", action="append", default=[], metavar="AXIS:AMP:FREQ[:PHASE]")
    r.add_argument("--vibration", action="append", default=[], metavar="AXIS:AMP_M:FREQ[:PHASE]")
    keyed(r, "--coning", "motion", action="append", default=[], metavar="HALF_ANGLE:RATE")
    keyed(r, "--duration", "duration_s", type=float, default=1.0, help="measured seconds (default 1)")
    keyed(
        r,
        "--settle",
        "settle_s",
        type=float,
        default=None,
        help="seconds before measuring (default: 12 slowest loop time constants)",
    )
    keyed(r, "--asymmetry", "scale_factor_asymmetry", type=float, default=None, help="torquer scale-factor asymmetry")
    keyed(r, "--sample-rate", "sample_rate_hz", type=float, default=None, help="loop sample rate, Hz")
    keyed(r, "--delay", "delay_samples", type=int, default=None, help="loop delay, whole samples")
    keyed(r, "--output-rate", "output_rate_hz", type=float, default=1000.0, help="output rate, Hz (default 1000)")
    timestep_option(r)
    r.add_argument("--rrd", default=None, help="write a Rerun replay here (open with `rerun PATH`)")
    keyed(
        r,
        "--exaggeration",
        "exaggeration",
        type=float,
        default=None,
        help="deflection factor in the replay (default: the largest deflection drawn at about 0.1 rad)",
    )
    r.add_argument(
        "--env",
        default=None,
        metavar="NAME|FILE",
        help=f"vibrate the case with a realisation of this environment: {ENV_NAMES}",
    )
    seed_option(r, 0, "the environment realisation")
    r.add_argument(
        "--period",
        type=float,
        default=None,
        help="period of the environment realisation, s (default: --duration, so window means are exact)",
    )
    json_option(r)
    guard_options(
        r,
        "refuse runs of more physics steps (default {default}, about ten minutes)",
        "exit 0 even if the torquer saturated or the rotor left the linear range (a warning is printed)",
    )
    return r


def _scenario(sub: Any) -> argparse.ArgumentParser:
    sc = sub.add_parser(
        "scenario",
        help=HELP["scenario"],
        description="Run a registered scenario: tdfg scenario NAME [--quick] [--out DIR] [--rrd PATH] "
        "(tdfg scenario NAME --help for its options; --list for the names).",
    )
    sc.add_argument("name", nargs="?", default=None, help="scenario name (see --list)")
    sc.add_argument("--list", action="store_true", help="list the scenarios")
    sc.add_argument("rest", nargs=argparse.REMAINDER)
    return sc


def _terms(sub: Any) -> argparse.ArgumentParser:
    from tdfg import runner

    te = sub.add_parser("terms", help=HELP["terms"])
    gyro_option(te)
    te.add_argument("--quick", action="store_true", help="half-length runs")
    te.add_argument("--out", default=None, help="also write terms.json and terms.csv here")
    keyed(te, "--only", "only", default=None, metavar="MECHANISM", help="only the checks of this mechanism")
    json_option(te)
    runner.add_arguments(te, "OUT/.cache, or out/terms/.cache without --out")
    return te


def _env(sub: Any) -> argparse.ArgumentParser:
    from tdfg import estimate_options

    e = sub.add_parser("env", help=HELP["env"])
    e.add_argument("action", choices=("show", "plot", "estimate", "mil810h"))
    e.add_argument(
        "environment",
        nargs="?",
        default=None,
        help=f"{ENV_NAMES}; estimate: a recording CSV",
    )
    # mil810h: the MIL-STD-810H Category 14 helicopter profile (tdfg.environment.standards)
    e.add_argument("--aircraft", default="UH-1", help="mil810h: UH-1, AH-64, OH-58D or AH-1 (default UH-1)")
    e.add_argument("--location", default="general", help="mil810h: general, instrument_panel or external_stores")
    e.add_argument("--level", default="W0", choices=("W0", "W1"), help="mil810h: the broadband level (default W0)")
    e.add_argument("--axes", default="xyz", help="mil810h: the vibrating axes, a subset of xyz (default xyz)")
    e.add_argument(
        "-o",
        "--output",
        default=None,
        help="plot: the PNG to write (needs matplotlib: pip install 'tdfg[docs]'); estimate: ENV.toml or ENV.csv; "
        "mil810h: the profile (.toml, g) or its freq,x,y,z PSD table (.csv, (m/s^2)^2/Hz)",
    )
    json_option(e, "show: one JSON object (rms per channel in SI, peaks_hz, ...)")
    estimate_options.add_options(e)
    return e


def _sepp(sub: Any) -> argparse.ArgumentParser:
    sp = sub.add_parser(
        "sepp",
        help=HELP["sepp"],
        description="Spectral prediction of the strapdown system's errors per mechanism (sensor drift, "
        "system drift, processed specific-force error); --simulate also runs the multibody system on one "
        "realisation and compares. Example: tdfg sepp --env ch46c --loop 50hz",
    )
    sp.add_argument("--env", default="ch46c", help=ENV_HELP)
    sp.add_argument(
        "--mount",
        default=None,
        help="an isolator mount (TOML, docs/mount.md): --env is then the structure's vibration at the mount",
    )
    system_options(sp)
    sp.add_argument("--simulate", action="store_true", help="also simulate the multibody system on one realisation")
    seed_option(sp, 0, "the realisation")
    sp.add_argument("--period", type=float, default=None, help="period of the realisation, s (default 1.2)")
    digits_option(sp)
    sp.add_argument(
        "--table-out", default=None, metavar="FILE.toml", help="also write the table as tdfg calibrate reads it"
    )
    json_option(sp)
    guard_options(
        sp,
        "--simulate: refuse runs of more physics steps, all gyros together (default {default})",
        "exit 0 even if the environment's 3-sigma demand saturates a torquer or leaves the linear range",
    )
    return sp


def _trade(sub: Any) -> argparse.ArgumentParser:
    from tdfg import runner

    tr = sub.add_parser(
        "trade",
        help=HELP["trade"],
        description="Sweep one or two parameters (bandwidth_hz, spin_ratio, gimbals, asymmetry, damping_gain) "
        "of the report's two-gyro system in an environment; spectral prediction at every point, multibody "
        "verification at selected points (--multibody). Values: LO:HI:N[:log] or A,B,C. Example: "
        "tdfg trade --env broadband --sweep bandwidth_hz=3:200:100:log --plot trade.png (docs/trade.md)",
    )
    tr.add_argument("--env", default="ch46c", help=ENV_HELP)
    tr.add_argument("--mount", default=None, help="an isolator mount (TOML, docs/mount.md): --env is the structure's")
    gyro_option(tr)
    keyed(tr, "--sweep", "sweep", action="append", default=[], metavar="KEY=VALUES", help="a swept parameter (1 or 2)")
    tr.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a fixed parameter")
    tr.add_argument(
        "--manoeuvre-rate",
        type=float,
        default=0.5,
        help="sustained vehicle rate the loop must hold within the linear range, rad/s (default 0.5)",
    )
    tr.add_argument("--multibody", action="store_true", help="verify the first, optimum, worst and last points")
    seed_option(tr, 1, "the multibody realisation")
    tr.add_argument(
        "--max-points", type=limit, default=5000, help="refuse sweeps of more points (default 5000, about 3 minutes)"
    )
    allow_band_loss_option(tr)
    tr.add_argument("--period", type=float, default=1.0, help="multibody realisation length, s (default 1)")
    tr.add_argument("--plot", default=None, metavar="PNG", help="write the plot here (needs matplotlib)")
    json_option(tr, "print one JSON object: points, optimum, multibody")
    tr.add_argument(
        "--rank-position",
        default=None,
        metavar="DURATION",
        help="also rank the points by the position error after this flight time (1h, 90min; docs/navigation.md)",
    )
    tr.add_argument(
        "--flight",
        default="40,0,60",
        metavar="LAT,HEADING,SPEED",
        help="with --rank-position: latitude deg, heading deg, speed m/s (default 40,0,60)",
    )
    runner.add_arguments(tr, "out/trade/.cache")
    return tr


def _nav(sub: Any) -> argparse.ArgumentParser:
    nv = sub.add_parser(
        "nav",
        help=HELP["nav"],
        description="The system's predicted drift and specific-force errors (as tdfg sepp) through the "
        "linear error model of a local-level navigator (Schuler, Earth rate, transport rate; vertical "
        "channel aided): position error per mechanism. Example: tdfg nav --env ch46c --loop 25hz "
        "--duration 1h --heading 45 --latitude 40 (docs/navigation.md)",
    )
    nv.add_argument("--env", default="ch46c", help=ENV_HELP)
    system_options(nv)
    nv.add_argument("--duration", default="1h", help="flight time: 1h, 90min, 3600s (default 1h)")
    nv.add_argument("--times", default=None, help="report times, comma list (default: each quarter of --duration)")
    keyed(nv, "--heading", "heading_rad", type=float, default=0.0, help="true heading, deg (default 0: north)")
    keyed(nv, "--latitude", "latitude_rad", type=float, default=40.0, help="start latitude, deg (default 40)")
    keyed(nv, "--speed", "speed_m_s", type=float, default=60.0, help="ground speed, m/s (default 60, about 117 kt)")
    nv.add_argument("--plot", default=None, metavar="PNG", help="radial error against time (needs matplotlib)")
    allow_band_loss_option(nv)
    json_option(nv, "print one JSON object: times, position error per row (m)")
    return nv


def _mjcf(sub: Any) -> argparse.ArgumentParser:
    x = sub.add_parser("mjcf", help=HELP["mjcf"])
    x.add_argument("directory", nargs="?", default="mjcf", help="the folder to write (default mjcf)")
    gyro_option(x)
    return x


#: The subcommands whose handlers the command line passes in (build), in `tdfg --help`'s order.
SUBCOMMANDS: dict[str, Callable[[Any], argparse.ArgumentParser]] = {
    "tune": _tune,
    "run": _run,
    "scenario": _scenario,
    "terms": _terms,
    "env": _env,
    "sepp": _sepp,
    "trade": _trade,
    "nav": _nav,
    "mjcf": _mjcf,
}


def _calibrate(sub: Any) -> None:
    from tdfg.calibrate import cli as calibrate_cli  # declares its parser and handler; cvxpy on use

    calibrate_cli.add_parser(sub)


def _lab(sub: Any) -> None:
    from tdfg.lab import cli as lab_cli  # declares its parser and handler

    lab_cli.add_parser(sub)


def _yield(sub: Any) -> None:
    from tdfg import yieldcli  # tdfg yield: its parser and handler live in tdfg.yieldcli

    yieldcli.add_parser(sub)


#: The subcommands that declare their own parser and handler, before mjcf in `tdfg --help`.
OWN_HANDLERS: dict[str, Callable[[Any], Any]] = {"calibrate": _calibrate, "lab": _lab, "yield": _yield}


def chosen(argv: list[str] | None) -> str | None:
    """The subcommand `argv` runs: its first argument that is not an option (None: none)."""
    import sys

    for a in sys.argv[1:] if argv is None else argv:
        if not a.startswith("-"):
            return a
    return None


def build(
    handlers: dict[str, Callable[[argparse.Namespace], int]], description: str, argv: list[str] | None = None
) -> argparse.ArgumentParser:
    """The ``tdfg`` parser; `handlers` maps each name of SUBCOMMANDS to the function that runs it.

    Only the subcommand that `argv` runs (sys.argv without it) is declared in full; the others
    appear by name and HELP line, so that no subcommand's imports are paid for another's. A
    subcommand without a HELP line is always declared in full.
    """
    p = Parser(prog="tdfg", description=description)
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = chosen(argv)
    for name, add in SUBCOMMANDS.items():
        if name == "mjcf":
            for own, declare in OWN_HANDLERS.items():
                if own == run or own not in HELP:
                    declare(sub)
                else:
                    sub.add_parser(own, help=HELP[own])
        if name == run or name not in HELP:
            add(sub).set_defaults(func=handlers[name])
        else:
            sub.add_parser(name, help=HELP[name])
    return p

"""`tdfg calibrate TABLE ...`: the environment that reproduces a table of errors, from the command line."""

from __future__ import annotations

import math
import sys

from tdfg import registry

# the parser imports nothing of the simulation (tdfg calibrate --help answers at once); the
# handler and the option readers import the program's modules


def _harmonics(text: str, rotor_hz: float | None) -> tuple[float, ...]:
    """'1,3,6' or '1-22' (multiples of rotor_hz) or, without rotor_hz, frequencies in Hz."""
    from tdfg.calibrate.table import CalibrateError

    out: list[float] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part[1:] and rotor_hz is not None:
                a, b = part.split("-")
                out += [float(k) for k in range(int(a), int(b) + 1)]
            else:
                out.append(float(part))
        except ValueError:
            raise CalibrateError(f"--harmonics: {part!r} is not a number or a range a-b") from None
    if rotor_hz is not None:
        out = [k * rotor_hz for k in out]
    return tuple(out)


def _range(text: str, option: str) -> tuple[float, float, int]:
    from tdfg.calibrate.table import CalibrateError

    try:
        lo, hi, n = text.split(":")
        return float(lo), float(hi), int(n)
    except ValueError:
        raise CalibrateError(f"{option}: expected LO:HI:N (Hz, Hz, nodes), got {text!r}") from None


def _asymmetry_factor(text: str) -> float | tuple[float, float]:
    """--asymmetry-factor: K, or LO:HI (k free in that range)."""
    from tdfg.calibrate.table import CalibrateError

    try:
        if ":" in text:
            lo, hi = (float(x) for x in text.split(":"))
            return (lo, hi)
        return float(text)
    except ValueError:
        raise CalibrateError(f"--asymmetry-factor: K or LO:HI, got {text!r}") from None


def add_parser(sub) -> None:
    """Register `tdfg calibrate` on the CLI's subparsers."""
    c = sub.add_parser(
        "calibrate",
        help="the environment that reproduces a table of sensor and system errors (a semidefinite program)",
        description="Find the vibration environment (a 6 x 6 CSD on a frequency support) that reproduces a "
        "table of sensor and system errors for a system and loop: feasibility within the printed precision, "
        "the most plausible environment when feasible, the least misfit and the entries that resist when not. "
        "Needs the 'calibrate' extra (cvxpy). Example: tdfg calibrate report_5_2_2 --rotor-hz 4.4 "
        "--harmonics 1-22 --broadband 0.2:100:30 -o env.csv (docs/system.md, C-1 ... C-6)",
    )
    c.add_argument("table", nargs="+", help="error table(s): TOML, CSV or report_5_2_2 / report_5_2_3")
    c.add_argument("--system", default="sdg1", help="system preset or TOML file (default sdg1)")
    c.add_argument(
        "--loop", action="append", default=[], help="loop of every gyro, once for all tables or once per table"
    )
    c.add_argument("--asymmetry", type=float, default=None, help="torquer scale-factor asymmetry (default: system's)")
    c.add_argument("--rotor-hz", type=float, default=None, help="rotor frequency: --harmonics are its multiples")
    c.add_argument("--harmonics", default="", help="line frequencies: 1,3,6 or 1-22 (x rotor-hz) or Hz")
    c.add_argument("--broadband", default=None, metavar="LO:HI:N", help="broadband nodes, geometric (Hz, Hz, count)")
    c.add_argument("--line-width", type=float, default=0.005, help="half-width of a line / its frequency")
    c.add_argument("--objective", default="power", choices=registry.CALIBRATE_OBJECTIVES)
    c.add_argument(
        "--asymmetry-factor",
        default="1",
        help="model / project asymmetry convention factor k, or LO:HI to leave it free in that range",
    )
    c.add_argument("--soft-asymmetry", action="store_true", help="let the asymmetry entries miss like the others")
    c.add_argument(
        "--tolerance-scale",
        type=float,
        default=1.0,
        metavar="F",
        help="every tolerance times F (0 < F <= 1; 0.5 fits inside the printed digits, so each entry rounds to them)",
    )
    c.add_argument(
        "--max-rate-rms",
        type=float,
        default=None,
        metavar="DEG_S",
        help="hold every rate channel's rms at or below this, deg/s (a vehicle's levels; default the reader's limit)",
    )
    c.add_argument(
        "--max-force-rms",
        type=float,
        default=None,
        metavar="G",
        help="hold every specific-force channel's rms at or below this, g (default the reader's limit)",
    )
    c.add_argument(
        "-o", "--output", default=None, help="write the environment: .toml (lines as [[peak]], floor beside) or .csv"
    )
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=cmd_calibrate)


def _max_rms(args) -> tuple[float, float] | None:
    """--max-rate-rms (deg/s) and --max-force-rms (g) in SI, the reader's limit for the one not given."""
    from tdfg.calibrate.table import CalibrateError
    from tdfg.environment import MAX_FORCE_RMS_M_S2, MAX_RATE_RMS_RAD_S
    from tdfg.units import STANDARD_GRAVITY_M_S2

    rate, force = args.max_rate_rms, args.max_force_rms
    if rate is None and force is None:
        return None
    for key, v in (("--max-rate-rms", rate), ("--max-force-rms", force)):
        if v is not None and not (math.isfinite(v) and v > 0):
            raise CalibrateError(f"{key}: a positive rms level, got {v!r}")
    return (
        MAX_RATE_RMS_RAD_S if rate is None else math.radians(rate),
        MAX_FORCE_RMS_M_S2 if force is None else force * STANDARD_GRAVITY_M_S2,
    )


def cmd_calibrate(args) -> int:
    """Run `tdfg calibrate` on parsed arguments: print the result (or its JSON) and write the environment."""
    import json

    from tdfg import system as system_mod
    from tdfg.calibrate.nodes import support
    from tdfg.calibrate.output import format_result, write_environment
    from tdfg.calibrate.program import Problem, calibrate
    from tdfg.calibrate.table import ASYMMETRY, CalibrateError, load_table
    from tdfg.environment import writing as env_writing

    if args.output is not None:
        env_writing.check_output(args.output)
    f_tol = args.tolerance_scale
    if not (isinstance(f_tol, float) and math.isfinite(f_tol) and 0 < f_tol <= 1):
        raise CalibrateError(f"--tolerance-scale: a factor in (0, 1] (0.5: the printed digits), got {f_tol!r}")
    tables = [load_table(t).tightened(f_tol) for t in args.table]
    loops = args.loop or [None]
    if len(loops) not in (1, len(tables)):
        raise CalibrateError(f"--loop: give one loop, or one per table ({len(tables)}), got {len(loops)}")
    if len(loops) == 1:
        loops = loops * len(tables)
    probs = [
        Problem(t, system_mod.load_system(args.system, loop_override=lp, asymmetry=args.asymmetry))
        for t, lp in zip(tables, loops)
    ]
    if args.rotor_hz is not None and not (math.isfinite(args.rotor_hz) and args.rotor_hz > 0):
        raise CalibrateError(f"--rotor-hz: a positive frequency, got {args.rotor_hz!r}")
    harm = _harmonics(args.harmonics, args.rotor_hz) if args.harmonics else ()
    bb = _range(args.broadband, "--broadband") if args.broadband else None
    sup = support(harm, bb, args.line_width)
    k = _asymmetry_factor(args.asymmetry_factor)
    res = calibrate(
        probs,
        sup,
        objective=args.objective,
        asymmetry_factor=k,
        hard=() if args.soft_asymmetry else (ASYMMETRY,),
        max_rms=_max_rms(args),
    )
    if args.output is not None:
        note = (
            f"tdfg calibrate {' '.join(args.table)}: {'feasible' if res.feasible else f'misfit {res.misfit:.4g}'}; "
            f"support {res.support}; objective {res.objective}; asymmetry factor {res.asymmetry_factor:.4g}"
        )
        write_environment(args.output, res, note, sup)
    if res.feasible and args.max_rate_rms is None and args.max_force_rms is None:
        force_g = max(res.levels["force_rms_g"])
        print(
            f"note: the fitted levels are bounded only by the reader's plausibility limits (force rms up to "
            f"{force_g:.3g} g here); --max-force-rms G and --max-rate-rms DEG_S hold them at a vehicle's, "
            "and name the entries that then resist",
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(res.as_dict(), indent=1))
        return 0
    print(format_result(res))
    if args.output is not None:
        print(args.output)
    return 0

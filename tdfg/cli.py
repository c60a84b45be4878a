"""Command line: ``tdfg SUBCOMMAND``. Subcommands compose the library; they compute nothing themselves."""

from __future__ import annotations

import argparse
import json
import sys

from tdfg import gyro as gyro_mod
from tdfg.gyro import GyroError
from tdfg.model import ModelError, ModelOptions
from tdfg.sim import SimulationError


def _load_gyro(spec: str, gimbals: int | None) -> gyro_mod.Gyro:
    g = gyro_mod.load(spec)
    if gimbals is not None:
        if gimbals < 1:
            raise GyroError(f"--gimbals: must be >= 1, got {gimbals}")
        g = g.with_gimbal_count(gimbals)
    return g


def cmd_tune(args: argparse.Namespace) -> int:
    from tdfg.tuning import tune_sweep

    g = _load_gyro(args.gyro, args.gimbals)
    res = tune_sweep(g, ModelOptions(timestep_s=args.timestep), duration_s=args.duration)
    if args.json:
        print(json.dumps(res.to_dict(), indent=2))
        return 0
    print(f"{g.name}: {res.gimbals} gimbal(s), time step {res.timestep_s:g} s, "
          f"{args.duration:g} s of free precession per speed")
    print(f"{'spin rad/s':>12} {'precession sim rad/s':>22} {'analytic rad/s':>16}")
    for n, ps, pa in zip(res.spin_rates_rad_s, res.precession_simulated_rad_s, res.precession_analytic_rad_s):
        print(f"{n:12.3f} {ps:22.6e} {pa:16.6e}")
    print(f"tuned speed, analytic (exact linear): {res.tuned_speed_analytic_rad_s:.4f} rad/s")
    print(f"tuned speed, averaged sqrt(k/J):      {res.tuned_speed_averaged_rad_s:.4f} rad/s")
    print(f"tuned speed, simulated:               {res.tuned_speed_simulated_rad_s:.4f} rad/s "
          f"({100 * res.tuned_speed_error:+.5f} %)")
    if res.warning:
        print(f"warning: {res.warning}")
    return 0


def cmd_mjcf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tdfg.model import write_mjcf

    for path in write_mjcf(Path(args.directory), gyro_mod.load(args.gyro)):
        print(path)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tdfg", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    t = sub.add_parser("tune", help="spin-speed sweep: simulated vs analytic tuned speed")
    t.add_argument("gyro", nargs="?", default="sdg1",
                   help=f"preset ({', '.join(gyro_mod.PRESETS)}) or TOML file (default sdg1)")
    t.add_argument("--gimbals", type=int, default=None, help="override the gimbal count")
    t.add_argument("--duration", type=float, default=0.2, help="seconds simulated per speed (default 0.2)")
    t.add_argument("--timestep", type=float, default=ModelOptions.timestep_s,
                   help=f"physics time step in s (default {ModelOptions.timestep_s:g})")
    t.add_argument("--json", action="store_true", help="print one JSON object")
    t.set_defaults(func=cmd_tune)
    x = sub.add_parser("mjcf", help="write the MJCF models (1 and 3 gimbals) and a viewer scene")
    x.add_argument("directory", nargs="?", default="mjcf")
    x.add_argument("--gyro", default="sdg1")
    x.set_defaults(func=cmd_mjcf)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (GyroError, ModelError, SimulationError) as exc:
        print(f"tdfg: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

"""`tdfg lab TEST`: the lab's tests from the command line (tdfg.cli adds this subcommand).

``tdfg lab all --gyro FILE`` runs every test and writes the spec sheet (Markdown, JSON, CSV) into
``--out`` (default out/lab); one test prints its coefficients (``--json``: one object).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from tdfg import files
from tdfg import runner as runner_mod
from tdfg.lab import catalogue
from tdfg.units import STANDARD_GRAVITY_M_S2

# the parser reads plain data (tdfg.lab.catalogue), so that tdfg lab --help imports nothing of the
# simulation; the handlers import it


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the `lab` subcommand to an argparse subparsers object."""
    p = sub.add_parser(
        "lab",
        help="the virtual test lab: multi-position, rate-table ... tests and the spec sheet",
        description="Put a gyro through the lab's tests at a station (local level, the Earth's rate, "
        "gravity). TEST: " + ", ".join(f"{n} ({s})" for n, s in catalogue.SUMMARIES.items()) + "; all: every "
        "test and the spec sheet (lab.md, lab.json, lab.csv in --out).",
    )
    p.add_argument("test", help=f"{', '.join(catalogue.SUMMARIES)} or all")
    p.add_argument("--gyro", default="sdg1", help="preset or TOML file (default sdg1)")
    p.add_argument("--loop", default="25hz", help="25hz, 50hz or a loop TOML file (default 25hz)")
    p.add_argument(
        "--latitude", type=float, default=catalogue.STATION_LATITUDE_DEG, help="station latitude, degrees (default 45)"
    )
    p.add_argument("--gravity", type=float, default=STANDARD_GRAVITY_M_S2, help="gravity, m/s^2 (default 9.80665)")
    p.add_argument("--window", type=float, default=None, help="measured seconds per run (default 0.1, --quick 0.05)")
    p.add_argument("--timestep", type=float, default=catalogue.STATION_TIMESTEP_S, help="physics time step, s")
    p.add_argument(
        "--compliance-model",
        default="quasi_static",
        choices=("quasi_static", "sprung"),
        help="how a rotor compliance enters (default quasi_static; sprung needs a step for its mode)",
    )
    p.add_argument("--quick", action="store_true", help="fewer positions and rates, shorter windows")
    p.add_argument("--out", default=None, help="write the sheet here (default out/lab for 'all')")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--max-steps",
        type=float,
        default=catalogue.LAB_MAX_STEPS,
        help=f"refuse a lab of more physics steps than this, before it starts (default {catalogue.LAB_MAX_STEPS:.0e})",
    )
    runner_mod.add_arguments(p, "OUT/.cache (out/lab/.cache)")
    p.set_defaults(func=cmd_lab)
    return p


#: Bounds of the station's options on the command line (the library's Station checks its own).
WINDOW_RANGE_S = (0.01, 10.0)  # a reading's five batches need ten output intervals at least
TIMESTEP_RANGE_S = (1e-7, 2e-5)  # below, a lab run is millions of steps; above, station.MAX_TIMESTEP_S
GRAVITY_RANGE_M_S2 = (0.0, 100.0)  # open below: without gravity the g-terms have no design matrix


def check_options(args: argparse.Namespace) -> None:
    """Refuse a station option outside its range, naming the option, before any file is read."""
    from tdfg.lab import station as st

    def within(name, value, lo, hi, unit, open_below=False):
        if not (math.isfinite(value) and (lo < value if open_below else lo <= value) and value <= hi):
            bracket = "(" if open_below else "["
            raise st.LabError(f"{name}: must lie in {bracket}{lo:g}, {hi:g}] {unit}, got {value!r}")

    within("--latitude", args.latitude, -90.0, 90.0, "degrees")
    within("--gravity", args.gravity, *GRAVITY_RANGE_M_S2, "m/s^2", open_below=True)
    if args.window is not None:
        within("--window", args.window, *WINDOW_RANGE_S, "s")
    within("--timestep", args.timestep, *TIMESTEP_RANGE_S, "s")
    within("--max-steps", args.max_steps, 0.0, 1e12, "steps", open_below=True)
    if args.out is not None and not str(args.out).strip():
        raise st.LabError("--out: an empty folder name; name the folder the sheet goes to")


def cmd_lab(args: argparse.Namespace) -> int:
    from tdfg import gyro as gyro_mod
    from tdfg import loop as loop_mod
    from tdfg import report
    from tdfg.lab import nominal, plots, sheet, suite
    from tdfg.lab import station as st

    t0 = time.monotonic()
    which = suite.names() if args.test == "all" else suite.check_names([args.test])
    out = args.out if args.out is not None else ("out/lab" if args.test == "all" else None)
    stem = "lab" if args.test == "all" else args.test
    check_options(args)
    if out is not None:
        for ext in ("md", "json", "csv"):
            files.check_writable(Path(out) / f"{stem}.{ext}")
    g = gyro_mod.load_gyro(args.gyro)
    loop = loop_mod.load_loop(args.loop, g)
    window = args.window if args.window is not None else (0.05 if args.quick else 0.1)
    station = st.Station(
        latitude_rad=math.radians(args.latitude),
        gravity_m_s2=args.gravity,
        timestep_s=args.timestep,
        compliance_model=args.compliance_model,
        window_s=window,
    )
    cache = f"{out or 'out/lab'}/.cache"
    with runner_mod.from_arguments(args, cache, None if not args.json else False) as r:
        res = suite.run(g, loop, station, which, quick=args.quick, runner=r, max_steps=args.max_steps)
        print(runner_mod.report_line(r, "lab"), file=sys.stderr)
    conditions = {**res.conditions, "wall_time_s": time.monotonic() - t0}
    title = f"Spec sheet: {g.name}, loop {loop.name}" if args.test == "all" else f"{args.test}: {g.name}"
    head = nominal.nominal(g, loop)
    if out is not None:
        sheet.write(out, stem, title, conditions, res.coefficients, station.gravity_m_s2, head)
        if args.test == "all" and not plots.write(out, g, loop, res.details) and not plots.available():
            print("tdfg lab: plots not drawn: matplotlib is not installed (pip install 'tdfg[docs]')", file=sys.stderr)
    rows = sheet.rows(res.coefficients, station.gravity_m_s2)
    if args.json:
        print(
            json.dumps(
                report.plain({"nominal": head, "conditions": conditions, "coefficients": rows, "details": res.details})
            )
        )
    else:
        print(title)
        for w in head["warnings"]:
            print(f"warning: {w}")
        print(sheet.console_table(rows))
    bad = res.disagreements()
    if bad:
        print(
            f"tdfg lab: {len(bad)} coefficient(s) outside tolerance: {', '.join(c.symbol for c in bad)}",
            file=sys.stderr,
        )
        return 1
    return 0

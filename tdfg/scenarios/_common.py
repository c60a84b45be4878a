"""What every scenario shares: its command line and its output folder."""

from __future__ import annotations

import argparse
import importlib
import re
import sys
import time
from pathlib import Path

from tdfg import cli_parser, runner


def parser(name: str, doc: str) -> argparse.ArgumentParser:
    """The command line of scenario `name` (tdfg.cli_parser's one-line errors and shared options)."""
    p = cli_parser.Parser(prog=f"tdfg scenario {name}", description=doc)
    p.add_argument("--out", type=Path, default=Path("out") / name, help=f"output folder (default out/{name})")
    p.add_argument("--rrd", type=Path, default=None, help="replay path (default OUT/NAME.rrd)")
    cli_parser.gyro_option(p)
    p.add_argument("--quick", action="store_true", help="short runs: a smoke test, not a measurement")
    p.add_argument("--no-progress", action="store_true")
    runner.add_arguments(p, "OUT/.cache")
    return p


def main(name: str, argv=None) -> int:
    """The command line of scenario `name` (``tdfg scenario NAME ...``, ``python scenarios/NAME.py``)."""
    from tdfg import files, scenarios

    scenario = scenarios.load(name)
    args = parser(name, scenario.doc).parse_args(argv)
    rrd = args.rrd or args.out / f"{name}.rrd"
    variants = getattr(importlib.import_module(scenario.module), "VARIANTS", None)
    replay_paths = variant_paths(rrd, list(variants)) if variants else [rrd]
    for path in outputs(args.out, name, None) + replay_paths:  # every file it will write, before any work
        files.check_writable(path)
    t0 = time.monotonic()
    progress = False if args.no_progress else None
    with runner.from_arguments(args, args.out / ".cache", progress) as r:
        result = scenario.run(args.out, rrd=rrd, gyro_spec=args.gyro, quick=args.quick, progress=progress, runner=r)
        print(runner.report_line(r, name), file=sys.stderr)
    print(result["table"])
    if args.quick:
        print(f"[{QUICK_NOTE}]")
    replays = ", ".join(result.get("replay_files", [str(rrd)]))
    print(f"\nwrote {args.out}/{name}.json, {args.out}/{name}.csv, {replays}  ({time.monotonic() - t0:.1f} s)")
    return 0


QUICK_NOTE = "quick run: smoke-test figures, far from converged; not a measurement"


def outputs(out: Path, name: str, rrd: Path | None) -> list[Path]:
    """The files a scenario writes (checked before any computation by ``main``)."""
    return [out / f"{name}.json", out / f"{name}.csv"] + ([rrd] if rrd is not None else [])


def write_outputs(
    out: Path,
    name: str,
    result: dict,
    header: list[str],
    rows: list[list],
    rrd: Path | None,
    replay_source,
    quick: bool = False,
    keep_platform: bool = False,
) -> None:
    """NAME.json (result, with rows keyed by header), NAME.csv (rows) and, where asked, the replay
    of replay_source: (simulation, recording arrays) into `rrd`; or, for a scenario that compares
    variants, a list of (variant label, simulation, recording arrays), one recording and one file
    each (variant_paths: the first at `rrd`, the others beside it), drawn with one exaggeration, so
    that ``rerun DIR/*.rrd`` opens the variants side by side. Recording names: "tdfg scenario NAME
    GYRO[: LABEL]". All together or not at all (tdfg.files.atomic_paths); the replay files are put
    in result["replay_files"] after the JSON is written. Quick output says so in every file: a
    ``quick`` flag and note in the JSON, a ``run`` column in the CSV and rows, and the replay's
    recording names. keep_platform: the replay draws the case where it is (tdfg.replay)."""
    from tdfg import files, replay, report

    header = [*header, "run"]
    rows = [[*r, "quick (unconverged)" if quick else "full"] for r in rows]
    result["quick"] = quick
    if quick:
        result["note"] = QUICK_NOTE
    result["rows"] = [dict(zip(header, r)) for r in rows]
    tag = f"tdfg scenario {name} {result.get('gyro', '')}".rstrip()
    suffix = " (quick, unconverged)" if quick else ""
    if rrd is None:
        runs, rrds = [], []
    elif isinstance(replay_source, tuple):
        runs, rrds = [(tag + suffix, replay_source[0], replay_source[1])], [rrd]
    else:
        runs = [(f"{tag}: {label}{suffix}", sim, arrays) for label, sim, arrays in replay_source]
        rrds = variant_paths(rrd, [label for label, _, _ in replay_source])
    with files.atomic_paths(*outputs(out, name, None), *rrds) as temps:
        if runs:  # the part most likely to fail goes first
            factor = replay.auto_exaggeration([(sim, arrays) for _, sim, arrays in runs])
            for tmp, (title, sim, arrays) in zip(temps[2:], runs):
                replay.write_rrd(tmp, sim, arrays, exaggeration=factor, name=title, keep_platform=keep_platform)
        temps[0].write_text(report.json_text(result), encoding="utf-8")
        temps[1].write_text(report.csv_text(header, rows), encoding="utf-8")
    result["replay_files"] = [str(p) for p in rrds]


def variant_paths(rrd: Path, labels: list[str]) -> list[Path]:
    """Replay files of a scenario's variants: the first at `rrd`, each further one beside it as
    STEM.LABEL.rrd (the label made file-safe)."""
    paths = [rrd]
    for label in labels[1:]:
        slug = re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_") or "variant"
        paths.append(rrd.with_name(f"{rrd.stem}.{slug}{rrd.suffix or '.rrd'}"))
    return paths

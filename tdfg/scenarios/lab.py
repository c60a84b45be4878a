"""The virtual test lab: the gyro through the lab's tests (tdfg.lab) and its spec sheet, with a
replay of the dividing head turning the case through its positions.

The spec sheet (lab.md, lab.json, lab.csv besides the scenario's lab.json and lab.csv rows): every
coefficient with its standard error, the closed form and their ratio (docs/lab.md). The replay is
one closed-loop run of the dividing head turning the case about its y axis in 45 degree steps from
spin axis up through x up to spin axis down, holding between turns (the Earth's rate left out): the
case is drawn where it is (the views follow the case's attitude), the rotor deflection and the
torquer torque show each turn's rate and the hold's g-sensitive torque.
"""

from __future__ import annotations

import math
from pathlib import Path

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg.scenarios import _common

#: Peak turning rate of the replay's dividing head, rad/s: a deflection of W/w_b = 3.2 mrad in the
#: 25 Hz loop, inside the linear range.
TURN_PEAK_RATE_RAD_S = 0.5


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    from tdfg import files
    from tdfg import runner as runner_mod
    from tdfg.closedloop import ClosedLoop
    from tdfg.lab import sheet, suite
    from tdfg.lab import station as st

    g = gyro_mod.load_gyro(gyro_spec)
    loop = loop_mod.loop_preset("25hz", g)
    station = st.Station(window_s=0.02 if quick else 0.1)
    # quick: the rate-table step alone (a smoke run of the lab's machinery: 1.2 s of CPU against
    # 7.7 s for the short multi-position set, which tests/test_lab.py runs in full)
    which = ["step"] if quick else None
    for ext in ("md", "json", "csv"):
        files.check_writable(out / f"sheet.{ext}")
    res = suite.run(g, loop, station, which, quick=quick, runner=runner or runner_mod.Runner(jobs=1, progress=progress))
    rows_shown = sheet.rows(res.coefficients, station.gravity_m_s2)
    header = ["test", "symbol", "quantity", "value", "unit", "std_error", "predicted", "ratio", "agrees"]
    rows = [[r[h] for h in header] for r in rows_shown]
    sheet.write(
        out, "sheet", f"Spec sheet: {g.name}, loop {loop.name}", res.conditions, res.coefficients, station.gravity_m_s2
    )
    replays = None
    if rrd is not None:
        # quick: one 2 degree turn (0.14 s at the peak rate, the replay's machinery only)
        step = math.radians(2.0) if quick else math.pi / 4
        head = st.DividingHead(
            start=tuple(st.position("spin axis up", x="E", z="U").quat()),
            axis=1,
            turns_rad=(step,) * (1 if quick else 4),
            hold_s=0.05 if quick else 0.3,
            turn_s=2 * step / TURN_PEAK_RATE_RAD_S,
        )
        cl = ClosedLoop(g, loop, station.options(), output_rate_hz=1000.0)
        run_ = cl.run(head, head.duration_s(), settle_s=0.0, record=True, progress=progress)
        replays = (cl.sim, run_.arrays())
    result = {
        "scenario": "lab",
        "gyro": g.name,
        "conditions": res.conditions,
        "disagreements": [c.symbol for c in res.disagreements()],
    }
    _common.write_outputs(out, "lab", result, header, rows, rrd, replays, quick=quick, keep_platform=True)
    result["table"] = sheet.console_table(rows_shown, std_error=False)
    return result

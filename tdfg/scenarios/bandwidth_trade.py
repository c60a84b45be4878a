"""Is a wider loop better? The total system drift of the report's two-gyro system against the
rebalance loop's design bandwidth (tdfg.loopfamily, 3 to 200 Hz) in the CH-46C reconstruction,
the spectral prediction at every bandwidth, multibody runs at the optimum and the worst point
(gyro 1 in one realisation, against the closed form of its lines), and the replay of both runs
(docs/trade.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tdfg import environment, trade, tradesim
from tdfg import gyro as gyro_mod
from tdfg.scenarios import _common

ENVIRONMENT = "ch46c"
#: Seconds of each point's replay run (quick: the first 0.05 s of the same realisation).
REPLAY_S, QUICK_REPLAY_S = 0.2, 0.05


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    from tdfg.closedloop import ClosedLoop

    g = gyro_mod.load_gyro(gyro_spec)
    env = environment.load_environment(ENVIRONMENT)
    res = trade.trade_sweep(env, g, {"bandwidth_hz": np.geomspace(3.0, 200.0, 12 if quick else 100).tolist()})
    vals = [p["values"] for p in res.points]
    which = [vals.index(res.optimum["values"]), vals.index(res.optimum["worst_values"])]
    tradesim.verify(res, g, ENVIRONMENT, which=which, period_s=0.2 if quick else 1.0, runner=runner)
    # the replay: both points again, recorded, one after the other in one recording (optimum first)
    replay_source = None
    if rrd is not None:
        arrays, sim = [], None
        for i in which:
            gg, loop = trade.build(g, res.points[i]["values"])
            real = env.realise(REPLAY_S, loop.sample_rate_hz / 2, 1, max_frequency_hz=300.0)
            cl = ClosedLoop(gg, loop, output_rate_hz=1000.0)
            r = cl.run(
                real.motion(), REPLAY_S if not quick else QUICK_REPLAY_S, settle_s=0.0, record=True, progress=progress
            )
            arrays.append(r.arrays())
            sim = sim or cl.sim
        t_end = arrays[0]["time_s"][-1]
        merged = {k: np.concatenate([arrays[0][k], arrays[1][k] + (t_end if k == "time_s" else 0)]) for k in arrays[0]}
        replay_source = (sim, merged)
    header = ["bandwidth_hz", "total_deg_hr", "deflection_rad", "feasible"] + [
        f"{k}_deg_hr" for k in (*trade.SENSOR_ROWS, *trade.SYSTEM_ROWS)
    ]
    rows = [
        [p["values"]["bandwidth_hz"], p["total_deg_hr"], p["deflection_rad"], p["feasible"]]
        + [float(np.linalg.norm(p["system_drift_deg_hr"][k])) for k in (*trade.SENSOR_ROWS, *trade.SYSTEM_ROWS)]
        for p in res.points
    ]
    result = {
        "scenario": "bandwidth_trade",
        **res.to_dict(),
        "replay": f"optimum, then the worst point ({QUICK_REPLAY_S if quick else REPLAY_S:g} s each)",
    }
    _common.write_outputs(out, "bandwidth_trade", result, header, rows, rrd, replay_source, quick=quick)
    result["table"] = trade.table(res)
    return result

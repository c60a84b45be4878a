"""Regenerate the figures and numbers of docs/trade.md: PYTHONPATH=. python docs/trade_figures.py."""

import json
import time

import matplotlib
import numpy as np

from tdfg import environment, trade, tradesim
from tdfg import gyro as gyro_mod

# headroom above the curves, so the legend (placed by trade.plot where it fits best) covers none
matplotlib.rcParams["axes.ymargin"] = 0.35
g = gyro_mod.load_gyro("sdg1")
summary = {}
for name in ("ch46c", "broadband", "harmonic"):
    env = environment.load_environment(name)
    t0 = time.monotonic()
    res = trade.trade_sweep(env, g, {"bandwidth_hz": np.geomspace(3.0, 200.0, 100).tolist()})
    t_spec = time.monotonic() - t0
    vals = [p["values"] for p in res.points]
    which = sorted({0, vals.index(res.optimum["values"]), vals.index(res.optimum["worst_values"]), 99})
    t0 = time.monotonic()
    tradesim.verify(res, g, name, which=which, period_s=1.0)
    t_point = (time.monotonic() - t0) / len(which)
    trade.plot(res, f"docs/trade_{name}.png", title=f"{name}: total system drift against design bandwidth (SDG-1)")
    print(trade.table(res, principal=0.01).splitlines()[-len(which) - 1 :])
    summary[name] = {
        "spectral_s": t_spec,
        "multibody_s_per_point": t_point,
        "optimum": res.optimum,
        "multibody": [
            {
                k: m[k]
                for k in ("values", "simulated_deg_hr", "predicted_deg_hr", "ensemble_deg_hr", "relative_difference")
            }
            for m in res.multibody
        ],
    }
    for i in (0, vals.index(res.optimum["values"]), 99):
        p = res.points[i]
        print(
            name,
            round(p["values"]["bandwidth_hz"], 2),
            round(p["total_deg_hr"], 4),
            {k: np.round(v, 4).tolist() for k, v in p["system_drift_deg_hr"].items() if np.any(np.abs(v) > 1e-3)},
        )
print(json.dumps(summary, indent=1, default=float))

"""Every figure of docs/yield.md: the SDG-1's stated build in the CH-46C against the stated budget.

    python docs/yield_ch46c.py [--jobs N] [--multibody K] [--out out/yield]

Writes OUT/ch46c.json (the yield study, Sobol indices, allocation, multibody check, the bounds the
report's table implies) and docs/yield_cdf.png; prints the tables. Settings: the SDG-1 preset, its
25 Hz loop, docs/yield_tolerances_sdg1.toml, docs/yield_budget_ch46c.toml, 4000 builds (seed 0,
PCG64), 16 through the full spectral prediction, Sobol N = 1024, allocation on 4000 builds checked on
4000 fresh ones (seed 1); the multibody: K builds, four dividing-head positions each, 0.05 s windows,
every tolerance varying (the torquer asymmetry too), with the asymmetry's share of each reading.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

import numpy as np

import tdfg
from tdfg import loop as loop_mod
from tdfg import report, sensitivity, yieldbudget, yieldcheck, yieldstudy
from tdfg import runner as runner_mod
from tdfg import tolerance as tol
from tdfg.lab import multiposition
from tdfg.lab import station as st
from tdfg.units import DEG_HR_PER_RAD_S

DOCS = Path(__file__).resolve().parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--multibody", type=int, default=8)
    ap.add_argument("--out", default="out/yield")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    g = tdfg.load_gyro("sdg1")
    lp = loop_mod.loop_preset("25hz", g)
    tols = tol.load_tolerances(DOCS / "yield_tolerances_sdg1.toml")
    budget = yieldbudget.load_budget(DOCS / "yield_budget_ch46c.toml")
    env = tdfg.load_environment("ch46c")
    res = yieldbudget.yield_study(g, lp, tols, env, budget, 4000, 0, "random", exact_check=16)
    print(yieldbudget.table(res))
    print(res.checks)
    data = res.to_dict()
    t0 = time.perf_counter()
    sob = sensitivity.sobol_indices(tols, sensitivity.budget_outputs(g, lp, budget, res.model), 1024, 0)
    data["sobol_s"] = time.perf_counter() - t0
    data["sobol"] = {k: {n: {m: float(v[m][j]) for m in v} for j, n in enumerate(tols.names)} for k, v in sob.items()}
    rows = [[k, n, v["S1"][j], v["ST"][j]] for k, v in sob.items() for j, n in enumerate(tols.names)]
    print(report.table(["output", "tolerance", "S1", "ST"], rows, ["", "", ".3f", ".3f"]))
    t0 = time.perf_counter()
    alloc = sensitivity.allocate(g, lp, tols, env.spectrum(), budget, exact_check=16)
    data["allocation"] = alloc.to_dict()
    data["allocation_s"] = time.perf_counter() - t0
    print(report.json_text(alloc.to_dict()))
    # what the report's table implies: mechanisms it does not list stayed under 0.001 deg/hr at the
    # sensor level (the report's Sec. 5.2); its torquer-asymmetry row, 0.065 deg/hr, with a = 50e-6
    lim = yieldstudy.implied_limits(g, lp, env.spectrum(), 0.001 / DEG_HR_PER_RAD_S)
    lim["g_drift_deg_hr_per_g_at_limit"] = (
        g.rotor.mass_kg * lim["com_offset_m"] * 9.80665 / tdfg.theory.scale_factor_n_m_s(g) * DEG_HR_PER_RAD_S
    )
    data["report_implies"] = lim
    print(lim)
    if a.multibody:
        pop = tol.sample(tols, 4000, 0)
        valid = np.flatnonzero(tol.screen(g, lp, pop).valid)[: a.multibody]
        with runner_mod.Runner(jobs=a.jobs, progress=True) as r:
            rows_mb = yieldcheck.multibody_check(g, lp, pop, valid, st.Station(window_s=0.05), r)
        data["multibody"] = [x.to_dict() for x in rows_mb]
        worst = max(float(np.max(np.abs(x.measured_rad_s - x.fast_rad_s) / x.allowed_rad_s)) for x in rows_mb)
        rel = max(
            float(np.max(np.abs(x.measured_rad_s - x.fast_rad_s)) / np.max(np.abs(x.measured_rad_s))) for x in rows_mb
        )
        # the asymmetry's share of each reading (the fast path with and without it) against the
        # reading's allowance, and how many readings the fast path without it would fail
        held = tol.Population(tols, {**pop.values, "torquer_asymmetry_ratio": np.zeros(pop.size)}, 0, "")
        share, fail = [], 0
        for x in rows_mb:
            rd_pos = next(p for p in multiposition.positions("short") if p.name == x.position)
            st0 = st.Station(window_s=0.05)
            w, f = rd_pos.earth_rate_case(st0), rd_pos.specific_force_case(st0)
            without = yieldcheck.fast_drift(g, lp, held, x.sample, w, f)
            share.append(float(np.max(np.abs(x.fast_rad_s - without) / x.allowed_rad_s)))
            fail += bool(np.any(np.abs(x.measured_rad_s - without) > x.allowed_rad_s))
        data["multibody_summary"] = {
            "builds": len(valid),
            "readings": len(rows_mb),
            "agree": sum(x.agrees() for x in rows_mb),
            "worst_share_of_allowed": worst,
            "worst_relative_to_reading": rel,
            "asymmetry_over_allowed": [min(share), float(np.median(share)), max(share)],
            "fail_without_asymmetry": fail,
        }
        print(data["multibody_summary"])
    (out / "ch46c.json").write_text(report.json_text(data), encoding="utf-8")
    plots = yieldbudget.plot(res, out / "plots")
    shutil.copyfile(plots[1], DOCS / "yield_cdf.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())

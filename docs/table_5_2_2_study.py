"""Table 5.2-2 as an inverse problem: feasibility under every sign convention and mounting,
asymmetry convention and frequency support (docs/system.md, C-5).

Variants (64): gyro 1's spin along vehicle +z or -z; gyro 2's spin along +-x or +-y (its case x
on vehicle z, supplying z); the signs of the sensor rows, of gyro 2's sensor rows (vehicle z) and
of the system rows (drift and specific force). Turning a gyro about its own spin axis changes no
row, so these are all the distinct mountings. Supports: rotor harmonics of 4.4 Hz with broadband
nodes to 100 Hz; the same to 300 Hz with nodes through the nutation band (H_c/I = 199.7 Hz).
Asymmetry: the project's convention (k = 1), and k free in K_RANGE (then the range of k for
which the table is feasible).

Run: PYTHONPATH=. nice python docs/table_5_2_2_study.py [--quick] > out/table_5_2_2.json
(--quick: the project's mounting and the best variant only). About 4 s a solve on two cores.
"""

from __future__ import annotations

import itertools
import json
import sys
import time

import numpy as np

from tdfg import calibrate as cal
from tdfg import sepp
from tdfg import system as system_mod

ROTOR_HZ = 4.4


def supports() -> dict[str, cal.Support]:
    h = tuple(ROTOR_HZ * k for k in range(1, 23))
    return {
        "lines": cal.support(h),
        "to100": cal.support(h, (0.2, 100.0, 30)),
        "to300": cal.support(h, (0.2, 300.0, 45)),
        "to2400": cal.support(h, (0.2, 2400.0, 70)),
    }


def rotation(cols: list[np.ndarray]) -> tuple[tuple[float, ...], ...]:
    r = np.column_stack(cols)
    return tuple(tuple(float(x) for x in row) for row in r)


def mountings(base: sepp.System) -> dict[str, sepp.System]:
    """Gyro 1 spin +-z (supplies x, y), gyro 2 case x on +z, spin along +-x or +-y (supplies z)."""
    e = np.eye(3)
    out = {}
    g1, g2 = base.gyros
    for s1 in (+1, -1):
        r1 = rotation([e[0], s1 * e[1], s1 * e[2]])  # x -> x, y -> s y, spin -> s z
        for name2, spin in (("+x", e[0]), ("-x", -e[0]), ("+y", e[1]), ("-y", -e[1])):
            x2 = e[2]
            y2 = np.cross(spin, x2)  # right-handed: y = z x x
            r2 = rotation([x2, y2, spin])
            gy = (sepp.MountedGyro(g1.gyro, g1.loop, r1, (0, 1)), sepp.MountedGyro(g2.gyro, g2.loop, r2, (2,)))
            out[f"g1 spin {'+' if s1 > 0 else '-'}z, g2 spin {name2}"] = sepp.System(
                gy, base.computer, base.gravity_m_s2
            )
    return out


def sign_variants(t: cal.ErrorTable) -> dict[str, cal.ErrorTable]:
    out = {}
    for a, b, c in itertools.product((1, -1), repeat=3):
        tt = t
        if a < 0:
            tt = tt.flipped(("sensor",))
        if b < 0:
            tt = tt.flipped(("sensor",), (2,))
        if c < 0:
            tt = tt.flipped(("system", "accel"))
        out[f"sensor {'+-'[a < 0]}, gyro2 sensor {'+-'[b < 0]}, system {'+-'[c < 0]}"] = tt
    return out


def solve(table, system, sup, k, objective="power"):
    t0 = time.monotonic()
    r = cal.calibrate([cal.Problem(table, system)], sup, asymmetry_factor=k, objective=objective)
    return {
        "misfit": r.misfit,
        "feasible": r.feasible,
        "asymmetry_factor": r.asymmetry_factor,
        "resisting": r.resisting[:4],
        "levels": r.levels,
        "wall_s": time.monotonic() - t0,
    }, r


K_RANGE = (0.3, 4.0)  # k free: the model's asymmetry over the project's convention


def main(quick: bool = False) -> dict:
    """Phase 1: every variant at k = 1 on `to100`; phase 2: every variant with k free on `to100`,
    and for the feasible ones the range of model / report = 1 / k on `lines`, `to100`, `to300`;
    phase 3: the three best phase-1 variants and the project's at k = 1 on `to300`, `to2400`."""
    base = system_mod.load_system("sdg1", loop_override="25hz")
    table = cal.load_table("report_5_2_2")
    sups = supports()
    mounts = mountings(base)
    signs = sign_variants(table)
    out: dict = {"to100_k1": {}, "to100_kfree": {}, "k_range": {}, "best": {}}
    project = "g1 spin +z, g2 spin +y; sensor +, gyro2 sensor +, system +"
    variants = [f"{m}; {s}" for m in mounts for s in signs]
    if quick:
        variants = [project, "g1 spin -z, g2 spin -x; sensor +, gyro2 sensor +, system +"]

    def parts(v):
        m, s = v.split("; ")
        return signs[s], mounts[m]

    for v in variants:
        out["to100_k1"][v], _ = solve(*parts(v), sups["to100"], 1.0)
        out["to100_kfree"][v], _ = solve(*parts(v), sups["to100"], K_RANGE)
        print(
            f"{v}: k=1 {out['to100_k1'][v]['misfit']:.4f}  k free {out['to100_kfree'][v]['misfit']:.4f}",
            file=sys.stderr,
        )
    feasible = [v for v in variants if out["to100_kfree"][v]["feasible"]]
    for v in feasible:
        row = {}
        for sname in ("lines", "to100", "to300"):
            lo, _ = solve(*parts(v), sups[sname], K_RANGE, "k_low")
            hi, _ = solve(*parts(v), sups[sname], K_RANGE, "k_high")
            row[sname] = {
                "feasible": lo["misfit"] < 1e-6,
                "misfit": lo["misfit"],
                "model_over_report": [1 / hi["asymmetry_factor"], 1 / lo["asymmetry_factor"]],
            }
        out["k_range"][v] = row
        print(f"{v}: {row}", file=sys.stderr)
    ranked = sorted(out["to100_k1"], key=lambda v: out["to100_k1"][v]["misfit"])
    out["ranked"] = ranked[:8]
    for v in ranked[:3] + ([project] if project not in ranked[:3] else []):
        out["best"][v] = {s: solve(*parts(v), sups[s], 1.0)[0] for s in ("to300", "to2400")}
        print(f"{v}: {[r['misfit'] for r in out['best'][v].values()]}", file=sys.stderr)
    return out


if __name__ == "__main__":
    print(json.dumps(main("--quick" in sys.argv), indent=1))

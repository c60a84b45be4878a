"""A gyro with a rotor centre-of-mass offset in vibration: the multibody sensor drift against the
error model for the same realisation, at several offsets, to read how the remainder scales.

Gyro 1 of the report's system (case = vehicle, spin along vehicle z, gravity -9.81 m/s^2 along it),
25 Hz loop, one period of ch46c (seed 0); offsets 0 and two or more values along the spin axis.
For each: the multibody mean rate error over the period, the error model's total for the
realisation's lines (errormodel.terms, gravity included), its mass-unbalance row, and the
remainder sim - model. A remainder linear in the offset is a term m dz x (something independent
of dz): the tilt of the pendulous rotor under vertical specific force (f_z theta, with gravity a
spring m dz g); one quadratic in it comes through the unbalance's own deflection.

Run: PYTHONPATH=. nice -n 10 python benchmarks/unbalance_vibration.py [--period S] [--offsets 0,3e-6,6e-6]
"""

from __future__ import annotations

import argparse

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions
from tdfg.units import DEG_HR_PER_RAD_S

GRAVITY = (0.0, 0.0, -9.81)


def measure(gyro, loop, real, period_s: float) -> np.ndarray:
    cl = ClosedLoop(gyro, loop, ModelOptions(platform="driven", gravity_m_s2=GRAVITY), output_rate_hz=5000.0)
    arr = cl.run(real.motion(), period_s, record=True, progress=False).arrays()
    n = int(round(period_s * 5000.0))
    return (arr["indicated_increment_rad"][-n:] - arr["true_increment_rad"][-n:, :2]).sum(axis=0) / period_s


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--period", type=float, default=0.6)
    ap.add_argument("--offsets", default="0,3e-6,6e-6")
    args = ap.parse_args()
    base = gyro_mod.load("sdg1")
    env = env_mod.load_environment("ch46c")
    real = env.realise(args.period, 5000.0, 0, max_frequency_hz=358.0)
    d = DEG_HR_PER_RAD_S
    print(f"# ch46c seed 0, {args.period:g} s, gyro 1 (spin vertical), 25 Hz loop; deg/hr, x and y")
    print(
        f"{'offset m':>9}{'sim x':>10}{'model x':>10}{'unbal. x':>10}{'rem x':>10}{'sim y':>10}{'model y':>10}"
        f"{'unbal. y':>10}{'rem y':>10}"
    )
    rows = []
    for off in (float(x) for x in args.offsets.split(",")):
        g = base.replace(rotor={"com_offset_m": off})
        lp = loop_mod.preset("25hz", g)
        sim = measure(g, lp, real, args.period)
        terms = errormodel.terms(g, lp, real.motion(), gravity_m_s2=GRAVITY)
        model = sum(t.drift_rad_s for k, t in terms.items() if k != "loop_lag")
        mu = terms["mass_unbalance"].drift_rad_s
        rem = sim - model
        rows.append((off, rem))
        print(
            f"{off:9.1e}"
            + "".join(f"{v * d:10.5f}" for v in (sim[0], model[0], mu[0], rem[0]))
            + "".join(f"{v * d:10.5f}" for v in (sim[1], model[1], mu[1], rem[1])),
            flush=True,
        )
    if len(rows) >= 3:
        off = np.array([r[0] for r in rows])
        rem = np.array([r[1] for r in rows])
        base_rem = rem[off == 0][0] if np.any(off == 0) else np.zeros(2)
        for k in range(2):
            c = np.polyfit(off, rem[:, k] - base_rem[k], 2)
            print(f"remainder {'xy'[k]} - remainder at 0: {c[1] * d:+.4e} deg/hr per m, {c[0] * d:+.4e} deg/hr per m^2")


if __name__ == "__main__":
    main()

"""A gyro with a rotor centre-of-mass offset in vibration: the multibody sensor drift against the
error model for the same realisation, at several offsets, to read how the remainder scales.

Gyro 1 of the report's system (case = vehicle, spin along vehicle z, gravity -9.81 m/s^2 along it),
25 Hz loop, one period of ch46c (seed 0); offsets 0 and two or more values along the spin axis.
For each: the multibody mean rate error over the period, the error model's total for the
realisation's lines (errormodel.error_terms, gravity included), its mass-unbalance row, and the
remainder sim - model. A remainder linear in the offset is a term m dz x (something independent
of dz): the tilt of the pendulous rotor under vertical specific force (f_z theta, with gravity a
spring m dz g); one quadratic in it comes through the unbalance's own deflection.

Then (unless --no-system) a held-out system: the report's layout (gyro 2 turned) with gyro 1
unbalanced by 6 um, a 2-sample computer, torquer asymmetry 50e-6, one 0.6 s period of ch46c
through tdfg.system.simulate_system, against predict_lines with the mass-unbalance row as it is and with
its first-order form alone (the row before).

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
    ap.add_argument("--no-system", action="store_true")
    args = ap.parse_args()
    base = gyro_mod.load_gyro("sdg1")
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
        lp = loop_mod.loop_preset("25hz", g)
        sim = measure(g, lp, real, args.period)
        terms = errormodel.error_terms(g, lp, real.motion(), gravity_m_s2=GRAVITY)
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
    if not args.no_system:
        held_out_system(env, base)


def held_out_system(env, base) -> None:
    from tdfg import sepp
    from tdfg import system as sy
    from tdfg.units import UG_PER_M_S2

    g1 = base.replace(rotor={"com_offset_m": 6e-6})
    lp = loop_mod.loop_preset("25hz", base, scale_factor_asymmetry=50e-6)
    lp1 = loop_mod.loop_preset("25hz", g1, scale_factor_asymmetry=50e-6)
    system = sepp.System(
        (
            sepp.MountedGyro(g1, lp1, sepp.IDENTITY, (0, 1)),
            sepp.MountedGyro(base, lp, sepp.GYRO2_CASE_TO_VEHICLE, (2,)),
        ),
        sepp.Computer(2e-4, 2),
    )
    real = sy.realise(env, 0.6, 0, system)
    run = sy.simulate_system(system, real, progress=False).as_dict()
    now = sy.totals(sy.predict_lines(system, real.motion()))
    full = errormodel.MECHANISMS["mass_unbalance"]

    def first_order(c):
        t = full(c)
        return errormodel.Term("mass_unbalance", t.approximation_rad_s, t.approximation_rad_s, "")

    errormodel.MECHANISMS["mass_unbalance"] = first_order
    try:
        before = sy.totals(sy.predict_lines(system, real.motion()))
    finally:
        errormodel.MECHANISMS["mass_unbalance"] = full
    print("\n# held-out system: gyro 1 unbalanced 6 um, gyro 2 turned, 2-sample computer, ch46c 0.6 s seed 0")
    print(f"{'block':14}{'axis':>5}{'multibody':>12}{'model':>12}{'diff':>10}{'model before':>14}{'diff':>10}")
    for b, f in (("sensor_drift", DEG_HR_PER_RAD_S), ("system_drift", DEG_HR_PER_RAD_S), ("system_accel", UG_PER_M_S2)):
        for k in range(3):
            sm, nw, bf = run[b][k] * f, now[b][k] * f, before[b][k] * f
            print(f"{b if k == 0 else '':14}{'xyz'[k]:>5}{sm:12.5f}{nw:12.5f}{sm - nw:10.5f}{bf:14.5f}{sm - bf:10.5f}")


if __name__ == "__main__":
    main()

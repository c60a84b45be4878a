"""The second-order scale factor's hinge-ripple part (docs/error_model.md SL-3, SL-4) across speed
loops, loops, rates, gimbal counts and spin rates: a constant rate W about case x, 0.05 s after
twice the default settling (0.6 s for the 5 Hz speed loop), 2e-5 s unless stated.

Columns: the simulated scale-factor error; the error model's total (loop lag aside) without SL-3,
and what the simulation adds to it over SL-3 written out here from its formula (not the code's);
what the full model leaves; and on the cross axis the simulated output against spin_load's, with
SL-3's b part (the along-tilt cubic spring the model leaves out) and the gimbals' quartic kinetic
energy's (C_g - B_g) N^2 |th|^2 th / 4 each (not derived in full, docs/error_model.md SL-4).

    PYTHONPATH=. python benchmarks/spin_load_ripple.py    # about 1 min on one core

With --rate-table: the rate table's cubic L_x, L_y against its closed form (which carries SL-3) as
tests/test_lab.py's fixture runs it (1 % above tune, torquer asymmetry 1e-4, 50 Hz loop, 0.02 s
windows, 0.3 and 1.0 of full scale), with 5, 10, 20 and 40 Hz speed loops (about 90 s), and the
lab's verdict on each row (3 sigma + 0.1 % of the closed form at every bandwidth).
"""

from __future__ import annotations

import math
import sys

import tdfg
from tdfg import errormodel, model
from tdfg import loop as loop_mod
from tdfg.closedloop import ClosedLoop
from tdfg.lab import ratetable as rt
from tdfg.lab import station as st
from tdfg.model import ModelOptions
from tdfg.motion import ConstantRate


def sl3(gyro, loop, w: float) -> tuple[float, float, float]:
    """SL-3 by its formula: the scale-factor error of its a part and the cross-axis drift of its b
    part; and the gimbals' quartic term's cross-axis drift."""
    c = errormodel.Context(gyro, loop, ConstantRate((w, 0.0, 0.0)), None, None, (0.0, 0.0, 0.0))
    th, n, hc = c.th_dc, gyro.motor.spin_rate_rad_s, c.hc
    c_spin, c_r = model.spin_inertia_kg_m2(gyro), gyro.rotor.polar_inertia_kg_m2
    kv = 2 * math.pi * gyro.motor.speed_loop_bandwidth_hz * c_spin
    om = 2 * n
    eps = kv / (om * c_spin)
    a = kv * (c_r / c_spin) ** 2 / (1 + eps**2)
    b = om * (c_r / c_spin) * (c_spin - c_r + eps**2 * c_spin) / (1 + eps**2)
    t2 = float(th @ th)
    # e = -Q, Q = (N |th|^2 / 8) (a (-th_y, th_x) + b th); drift = (-e_y, e_x) / H_c
    drift_a_x = (n * t2 / 8) * a * th[0] / hc
    drift_b_y = -(n * t2 / 8) * b * th[0] / hc
    gm = gyro.gimbal
    quartic_y = -gm.count * (gm.polar_inertia_kg_m2 - gm.outer_axis_inertia_kg_m2) * n**2 * t2 * th[0] / (4 * hc)
    return drift_a_x / w, drift_b_y, quartic_y


def main() -> None:
    g = tdfg.load_gyro("sdg1")
    speed = lambda hz: g.replace(motor={"speed_loop_bandwidth_hz": hz})
    spin = lambda f: g.replace(motor={"spin_rate_rad_s": g.motor.spin_rate_rad_s * f})
    cases = [
        ("25 Hz, speed 10 Hz", g, "25hz", 2e-5, None),
        ("25 Hz, speed 10 Hz, 1e-5 s", g, "25hz", 1e-5, None),
        ("25 Hz, speed 5 Hz", speed(5.0), "25hz", 2e-5, 0.6),
        ("25 Hz, speed 20 Hz", speed(20.0), "25hz", 2e-5, None),
        ("25 Hz, speed 40 Hz", speed(40.0), "25hz", 2e-5, None),
        ("50 Hz, speed 10 Hz", g, "50hz", 2e-5, None),
        ("100 Hz, speed 10 Hz", g, "100hz", 2e-5, None),
        ("25 Hz, 2 gimbals", g.with_gimbal_count(2), "25hz", 2e-5, None),
        ("25 Hz, spin +10 %", spin(1.1), "25hz", 2e-5, None),
        ("25 Hz, spin -10 %", spin(0.9), "25hz", 2e-5, None),
    ]
    print(
        "case                         W rad/s  simulated     without SL-3  (sim-that)/SL-3  sim-model  rel to term"
        "  cross: sim     spin_load   SL-3 b part  gimbal quartic"
    )
    for label, gyro, name, dt, settle in cases:
        lp = loop_mod.loop_preset(name, gyro)
        cl = ClosedLoop(gyro, lp, ModelOptions(platform="driven", timestep_s=dt), output_rate_hz=1000.0)
        for w in (0.1, 0.3, 0.5):
            motion = ConstantRate((w, 0.0, 0.0))
            s = settle if settle is not None else 2 * cl.default_settle_s
            res = cl.run(motion, duration_s=0.05, settle_s=s, progress=False)
            sim = res.stats.scale_factor_error[0]
            terms = errormodel.error_terms(gyro, lp, motion)
            total = sum(t.drift_rad_s[0] for k, t in terms.items() if k != "loop_lag") / w
            a_sf, b_y, q_y = sl3(gyro, lp, w)
            without = total - a_sf
            cross = res.stats.mean_indicated_rate_rad_s[1]
            print(
                f"{label:28s} {w:5.1f}  {sim:12.5e}  {without:12.5e}  {(sim - without) / a_sf:10.4f}  "
                f"{sim - total:+10.2e}  {(sim - total) / total:+10.2e}  {cross:+11.3e}  "
                f"{terms['spin_load'].drift_rad_s[1]:+11.3e}  {b_y:+11.3e}  {q_y:+11.3e}",
                flush=True,
            )


def rate_table() -> None:
    g0 = tdfg.load_gyro("sdg1")
    g0 = g0.replace(motor={"spin_rate_rad_s": 1.01 * g0.motor.spin_rate_rad_s})
    print("speed loop Hz  row  measured ppm  std err ppm  closed form ppm  ratio   agrees")
    for hz in (5.0, 10.0, 20.0, 40.0):
        g = g0.replace(motor={"speed_loop_bandwidth_hz": hz})
        loop = loop_mod.loop_preset("50hz", g, scale_factor_asymmetry=1e-4)
        res = rt.run(g, loop, st.Station(window_s=0.02), fractions=(0.3, 1.0), progress=False)
        for c in res.coefficients:
            if c.symbol in ("L_x", "L_y"):
                print(
                    f"{hz:13.0f}  {c.symbol}  {c.value * 1e6:12.3f}  {c.std_error * 1e6:11.3f}  "
                    f"{c.predicted * 1e6:15.3f}  {c.value / c.predicted:.4f}  {c.agrees()}",
                    flush=True,
                )


if __name__ == "__main__":
    rate_table() if "--rate-table" in sys.argv[1:] else main()

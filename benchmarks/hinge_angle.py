"""What a gimbal's hinge-angle error does that the averaged closed forms could see: why the
tolerance loader does not offer it (tdfg.tolerance.NOT_OFFERED, docs/yield.md).

The SDG-1's three gimbals sit at 0, 60 and 120 degrees, where the twice-spin (2N) terms of each
cancel (sum exp(2 i psi) = 0). Gimbal 2 turned by d: the exact tuned speed (tdfg.theory's shaft-
frame model) against the averaged one, and the dividing-head reading of a build with dz = -3 um
(x up and spin axis up; 25 Hz loop, 0.05 s windows at the station's 2e-5 s step) against d = 0.

    PYTHONPATH=. python benchmarks/hinge_angle.py    # about 20 s
"""

from __future__ import annotations

import tdfg
from tdfg import loop as loop_mod
from tdfg import theory
from tdfg.lab import multiposition as mp
from tdfg.lab import station as st


def turned(gyro, d: float):
    ang = list(gyro.gimbal.hinge_angles_rad)
    ang[1] += d
    return gyro.replace(gimbal={"hinge_angles_rad": tuple(ang)})


def main() -> None:
    g0 = tdfg.load_gyro("sdg1")
    n = g0.motor.spin_rate_rad_s
    print("d rad     exact tuned speed - N (rad/s)  relative   / d^2   (averaged: unchanged)")
    for d in (1e-3, 1e-2, -1e-2):
        w = theory.tuned_speed_exact_rad_s(turned(g0, d))
        print(f"{d:8.0e}  {w - n:12.4e}  {w / n - 1:10.3e}  {(w / n - 1) / d**2:7.3f}")
    station = st.Station(window_s=0.05)
    pos = {p.name: p for p in mp.positions("short")}
    g1 = g0.replace(rotor={"com_offset_m": -3e-6})
    lp = loop_mod.loop_preset("25hz", g1)
    base = {}
    print("\nposition  d rad    change of indicated - true (x, y) rad/s      standard error (x, y)")
    for d in (0.0, 1e-2, -1e-2):
        for name in ("+x up", "+z up"):
            rd = st.read(turned(g1, d), lp, station, st.held(station, pos[name]))
            drift = rd.indicated_rate_rad_s - rd.true_rate_rad_s[:2]
            if d == 0.0:
                base[name] = drift
                continue
            ch = drift - base[name]
            se = rd.std_error_rad_s
            print(f"{name:8s} {d:7.0e}   {ch[0]:11.3e} {ch[1]:11.3e}          {se[0]:9.2e} {se[1]:9.2e}")


if __name__ == "__main__":
    main()

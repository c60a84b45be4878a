"""A longer multibody segment through the navigation: the report's system (25 Hz loop) in one
--period of ch46c (seed 0), its increments through the strapdown computer with the level vehicle's
1 g (tdfg.navsegment), against the linear model driven by the run's own measured drift and
specific-force error, at latitude 40 deg, heading 45 deg.

Printed at eight times: the attitude error |psi| mechanised and its linear growth |eps| t, the
velocity error mechanised and the linear model's (initial psi the following error's mean), and the
tilt tolerance g integral |psi - psi_linear| dt (docs/navigation.md, N-10).

Run: PYTHONPATH=. nice -n 10 python benchmarks/nav_segment.py [--period 2.4]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from tdfg import environment, navigation, navsegment
from tdfg import system as system_mod


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--period", type=float, default=2.4)
    a = p.parse_args()
    env = environment.load_environment("ch46c")
    sysd = system_mod.load_system("sdg1", loop_override="25hz")
    real = system_mod.realise(env.accepting_band_loss(), a.period, 0, sysd)
    run = system_mod.simulate_system(sysd, real, progress=False)
    s = navsegment.segment_errors(sysd, run, navigation.Flight(math.radians(40), math.radians(45)))
    print(f"# {a.period:g} s of ch46c, seed 0, {run.wall_s:.0f} s wall; faults: {list(run.faults)}")
    print(f"# measured drift {s.drift_vehicle_rad_s * 206264.806} deg/hr, accel {s.accel_vehicle_m_s2 / 9.80665e-6} ug")
    print(f"# following error's mean (initial psi) {s.offset_psi_rad * 1e6} urad")
    tol = s.tilt_tolerance_m_s(9.81)
    growth = np.linalg.norm(s.drift_vehicle_rad_s) * s.times_s
    print("   t s  |psi| urad  |eps| t urad   dV mech mm/s (N E D)        dV linear mm/s (N E D)      tilt tol mm/s")
    for k in np.linspace(0, len(s.times_s) - 1, 8).astype(int):
        vm, vl = s.velocity_m_s[k] * 1e3, s.linear_velocity_m_s[k] * 1e3
        print(
            f"{s.times_s[k]:6.3f} {np.linalg.norm(s.psi_rad[k]) * 1e6:11.3f} {growth[k] * 1e6:12.4f}   "
            f"{vm[0]:+8.5f} {vm[1]:+8.5f} {vm[2]:+8.5f}   {vl[0]:+8.5f} {vl[1]:+8.5f} {vl[2]:+8.5f}   "
            f"{tol[k] * 1e3:8.5f}"
        )


if __name__ == "__main__":
    main()

"""One SDG-1 riding on the isolator mount's multibody block against T(w) with and without the
gyro's reaction (docs/mount.md, Mo-8).

The four-point mount of the study (2 kg, 150 Hz, centre of mass 3 cm above the elastic centre),
one gyro (25 Hz loop) on it with its spin along vehicle z (system sdg1's gyro 1) or y (gyro 2);
the structure driven by lines of 1 m/s^2 (x at 60, 110, 200 Hz; y at 50, 100, 170 Hz) over one
0.1 s period after the block's and the loop's settling. Per line: the driven structure's measured
amplitude per its command, and the largest miss of the block's rate phasor (per the structure's
measured motion) as a share of its peak, for T with the reaction, the rigid T and the flipped sign.

Run: PYTHONPATH=. python benchmarks/mount_reaction.py [--damping 0.1] [--spin-axis z] [--spin 628]
[--structure-kg 2000] [--amplitude 1]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from tdfg import environment, mount, mountmodel
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import mountreaction as mr
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions
from tdfg.system import RotatedMotion

PERIOD_S, RATE_HZ = 0.1, 5000.0
LINES = ((5, 1), (6, 0), (10, 1), (11, 0), (17, 1), (20, 0))  # (harmonic of 10 Hz, structure axis)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--damping", type=float, default=0.1)
    ap.add_argument("--spin-axis", choices=("z", "y"), default="z")
    ap.add_argument("--spin", type=float, default=None, help="running spin rate, rad/s (default the gyro's)")
    ap.add_argument("--structure-kg", type=float, default=2000.0, help="the driven structure's mass")
    ap.add_argument("--amplitude", type=float, default=1.0, help="each line's amplitude, m/s^2")
    a = ap.parse_args()
    r = np.eye(3) if a.spin_axis == "z" else np.array([[0.0, 1, 0], [0, 0, 1], [1, 0, 0]])
    g = gyro_mod.load_gyro("sdg1")
    lp = loop_mod.load_loop("25hz", g)
    m = mount.four_point_mount(
        mass_kg=2.0,
        inertia_kg_m2=(0.010, 0.012, 0.015),
        half_span_m=(0.08, 0.06),
        frequency_hz=150.0,
        damping_ratio=a.damping,
        offset_m=(0.0, 0.0, 0.03),
    )
    n = int(PERIOD_S * RATE_HZ)
    ks = np.array([k for k, _ in LINES])
    z = np.zeros((len(LINES), 6), complex)
    for j, (_, ax) in enumerate(LINES):
        z[j, 3 + ax] = a.amplitude
    real = environment.Realisation.from_phasors(n, RATE_HZ, ks, z)
    base = ModelOptions(
        platform="driven",
        gravity_m_s2=(0.0, 0.0, 0.0),
        driven_mass_kg=a.structure_kg,
        driven_inertia_kg_m2=a.structure_kg * 0.006,
    )
    cl = ClosedLoop(g, lp, dataclasses.replace(base, case_mount=mountmodel.case_mount(m, r, g)), RATE_HZ)
    motion = RotatedMotion(real.motion(), tuple(tuple(float(v) for v in row) for row in r.T))
    settle = max(cl.default_settle_s, mountmodel.settle_time_s(m))
    res = cl.run(motion, PERIOD_S, settle_s=settle, spin_rate_rad_s=a.spin, record=True, progress=False)
    rate, structure = mountmodel.riding_phasors(cl.sim.model, res.arrays(), m, r, ks, PERIOD_S, RATE_HZ)
    f = ks / PERIOD_S
    load = r @ mr.case_reaction(g, lp, f, a.spin) @ r.T
    print(
        f"SDG-1 spin along {a.spin_axis}, spin {a.spin or g.motor.spin_rate_rad_s:g} rad/s, damping {a.damping:g}, "
        f"structure {a.structure_kg:g} kg, lines {a.amplitude:g} m/s^2, {PERIOD_S:g} s, dt {base.timestep_s:g} s, "
        f"faults {res.faults()}"
    )
    print("  Hz axis  structure/command  miss: with reaction   rigid T   flipped   (vs command: rigid, reaction)")
    for j, (_, ax) in enumerate(LINES):
        miss = []
        for ld in (load, None, -load):
            p = np.einsum("kij,kj->ki", m.transmissibility(f, ld)[:, :3, :], structure)[j]
            miss.append(np.abs(rate[j] - p).max() / np.abs(p).max())
        cmd = [np.abs(rate[j] - a.amplitude * m.transmissibility(f, ld)[j, :3, 3 + ax]).max() for ld in (None, load)]
        cmd = [c / np.abs(a.amplitude * m.transmissibility(f, load)[j, :3, 3 + ax]).max() for c in cmd]
        follow = structure[j, 3 + ax] / a.amplitude
        print(
            f"{f[j]:5.0f} {'xyz'[ax]:>4s}  {abs(follow):.5f} {np.angle(follow):+.4f}"
            f"  {miss[0]:18.2e} {miss[1]:9.2e} {miss[2]:9.2e}   ({cmd[0]:.2e}, {cmd[1]:.2e})"
        )


if __name__ == "__main__":
    main()

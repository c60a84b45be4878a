"""The mounted two-gyro multibody system against its prediction for the same realisation.

The report's system (sdg1 preset, 25 Hz loops) on a four-point isolator mount (2 kg block,
isolators at +-8 / +-6 cm, damping ratio 0.1, translation modes at --mount-hz, centre of mass
--offset above the elastic centre) in a MIL-STD-810H Category 14 environment (general location,
W0): one period of the structure's realisation (seed 1) through the mount's transmissibility
(tdfg.mount.MountedEnvironment.realise, the block's steady state, itself checked against the
MuJoCo block in tests/test_mount.py) drives the multibody system (tdfg.system.simulate_system);
its totals per block are compared entry by entry with the line prediction of that realisation
(tdfg.system.predict_lines), as ``tdfg sepp --simulate --mount`` does.

With --multibody-mount each gyro's case is instead the block itself on the mount's six
spring-damper joints over the driven structure (Mo-7), the gyro riding on it, driven by the
structure's realisation: the mount, the gyro and their coupling all multibody.

Run: PYTHONPATH=. python benchmarks/mounted_system.py [--aircraft UH-1] [--period 0.6]
[--damping 0.1] [--multibody-mount]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from tdfg import environment, mount, mountreaction, units
from tdfg import system as sy


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--aircraft", default="UH-1")
    ap.add_argument("--period", type=float, default=0.6)
    ap.add_argument("--mount-hz", type=float, default=150.0)
    ap.add_argument("--offset", type=float, default=0.03)
    ap.add_argument("--damping", type=float, default=0.1)
    ap.add_argument("--level", type=float, default=1.0, help="the structure's realisation x this (its phasors)")
    ap.add_argument("--mass-scale", type=float, default=1.0, help="block mass, inertia, stiffness and damping x this")
    ap.add_argument(
        "--multibody-mount",
        action="store_true",
        help="each gyro's case is the block on the mount's joints (Mo-7), driven by the structure's realisation",
    )
    a = ap.parse_args()
    system = sy.load_system("sdg1")
    env = environment.load_environment(f"mil810h:{a.aircraft}:general")
    m = mount.four_point_mount(
        mass_kg=2.0,
        inertia_kg_m2=(0.010, 0.012, 0.015),
        half_span_m=(0.08, 0.06),
        frequency_hz=a.mount_hz,
        damping_ratio=a.damping,
        offset_m=(0.0, 0.0, a.offset),
    )
    if a.mass_scale != 1.0:  # the same modes and T, the gyro a smaller or larger share of the block
        x = a.mass_scale
        isos = tuple(
            mount.Isolator(i.position_m, tuple(x * v for v in i.stiffness_n_m), tuple(x * v for v in i.damping_n_s_m))
            for i in m.isolators
        )
        inertia = tuple(tuple(x * v for v in row) for row in m.inertia_kg_m2)
        m = mount.Mount(isos, x * m.mass_kg, inertia, m.centre_of_mass_m, None, f"{m.name} x{x:g} mass")
    me = mount.mounted(env, m)
    structure = sy.realise(env.accepting_band_loss(), a.period, 1, system)
    if a.level != 1.0:  # the same lines and phases, scaled: how a difference grows with the level
        k = np.rint(structure.frequency_hz * structure.period_s).astype(int)
        n, rate = len(structure.time_s), structure.sample_rate_hz
        structure = environment.Realisation.from_phasors(n, rate, k, a.level * structure.phasors, name=env.name)
    real = mount.mounted_realisation(structure, m)  # what me.realise gives for the same seed
    frac = environment.realised_fraction(me, real)
    preds = {"rigid block's T": sy.predict_lines(system, real.motion())}
    if a.multibody_mount:  # each gyro on its own block, its reaction in T (Mo-8)
        preds = {"T with each gyro's reaction (Mo-8)": mountreaction.predict_on_blocks(system, structure, m)} | preds
    t0 = time.monotonic()
    if a.multibody_mount:  # the block on its joints in each gyro's model, the gyro riding on it
        run = sy.simulate_system(system, structure, progress=False, mount=m)
    else:  # the cases driven with the block's steady state through T (Mo-5)
        run = sy.simulate_system(system, real, progress=False)
    wall = time.monotonic() - t0
    sim = run.as_dict()
    how = "block on joints (Mo-7)" if a.multibody_mount else "case motion through T (Mo-5)"
    print(
        f"{env.name} x{a.level:g} on {m.name}, damping {a.damping:g}, {how}: {a.period:g} s, seed 1, {wall:.0f} s wall"
    )
    print(f"faults {list(run.faults)}")
    print("realised variance:", environment.format_fraction(frac))
    for label, pred in preds.items():
        tot = sy.totals(pred)
        print(f"prediction: {label}")
        for key, scale, unit in (
            ("sensor_drift", units.DEG_HR_PER_RAD_S, "deg/hr"),
            ("system_drift", units.DEG_HR_PER_RAD_S, "deg/hr"),
            ("system_accel", units.UG_PER_M_S2, "ug"),
        ):
            p, s = tot[key] * scale, sim[key] * scale
            rel = np.abs(s - p).max() / np.abs(p).max()
            ps, ss = np.array2string(p, precision=4), np.array2string(s, precision=4)
            print(f"{key:13s} predicted {ps} simulated {ss} {unit}")
            diff = np.array2string(s - p, precision=4)
            print(f"{'':13s} largest difference {100 * rel:.2f} % of the block's largest entry; difference {diff}")


if __name__ == "__main__":
    main()

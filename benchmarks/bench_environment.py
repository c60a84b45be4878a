"""Cost of synthesising one period of an environment realisation (tdfg.environment, E-5).

Prints the wall time of ``Environment.realise(10 s, 5 kHz, seed)`` for each preset (best of
`--repeat`), and the synthesis cost per simulated second as a ratio to raw stepping of the
3-gimbal gyro (what the realisation then drives).
"""

from __future__ import annotations

import argparse
import time

import mujoco

from tdfg import environment
from tdfg import gyro as gyro_mod
from tdfg.model import ModelOptions, build_model


def best(fn, repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return min(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    m = build_model(gyro_mod.load_gyro("sdg1"), ModelOptions())
    d = mujoco.MjData(m)
    raw = best(lambda: mujoco.mj_step(m, d, nstep=10000), a.repeat) / (10000 * m.opt.timestep)
    print(f"raw mj_step, 3 gimbals: {raw:.3f} s wall per simulated s")
    print(f"{'preset':>10} {'realise 10 s @ 5 kHz':>22} {'per simulated s':>16} {'ratio to raw':>13}")
    for name in environment.PRESETS:
        env = environment.load_environment(name)
        t = best(lambda env=env: env.realise(10.0, 5000.0, 1), a.repeat)
        print(f"{name:>10} {t:20.3f} s {t / 10:14.4f} s {t / 10 / raw:13.4f}")


if __name__ == "__main__":
    main()

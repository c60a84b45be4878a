"""The input axes' turn about the spin axis and the system drift: the first-order terms the fast
path leaves out (docs/yield.md, "What the fast path does not hold"), sized in ch46c.

A turn d of a gyro's input axes about its own spin axis in the report's system (system_sdg1):

* gyro 1 senses vehicle x and y, spin on vehicle z: its turn is a rotation of the sensed x-y pair
  about z, the one axis it does not supply, so of the whole sensed triad: the computed frame is
  turned by a constant d, and drifts no more. Its sensor rows, read in the turned axes, move by
  d x row to the other axis: at most d x the largest row.
* gyro 2 senses vehicle z with its case x, spin on vehicle y: the turn tilts its input axis toward
  vehicle x, w_z,sensed = w_z + d w_x, a non-orthogonal triad E = d e_z e_x^T. The attitude error
  phi' = E w - w x phi rectifies as -<w x (E theta)>, theta the attitude's vibration: on vehicle x
  -d <theta_x w_y>, on y d <theta_x w_x> = 0 (a mean of a derivative).

    PYTHONPATH=. python benchmarks/misalignment_system.py
"""

from __future__ import annotations

import numpy as np

import tdfg
from tdfg import means, sepp, trade
from tdfg import system as system_mod
from tdfg.units import DEG_HR_PER_RAD_S

TURN_RAD = 1e-4  # docs/yield_tolerances_sdg1.toml's bound


def _unit(k: int, integrate: bool):
    def row(w):
        w = np.asarray(w, float)
        e = np.zeros(w.shape + (6,), complex)
        e[..., k] = 1.0 / (1j * w) if integrate else 1.0
        return e

    return row


def main() -> None:
    env = tdfg.load_environment("ch46c")
    spectrum = env.spectrum()
    system = system_mod.load_system("sdg1")
    rows = trade.mechanisms(sepp.default_system(system.gyros[0].gyro, system.gyros[0].loop), spectrum)
    largest = max(float(np.max(np.abs(v))) for v in rows.values())
    cone = means.mean_product_spectral(_unit(0, True), _unit(1, False), spectrum)  # <theta_x w_y>
    print(
        f"largest system row {largest * DEG_HR_PER_RAD_S:.4f} deg/hr; turned rows move by at most "
        f"{TURN_RAD * largest * DEG_HR_PER_RAD_S:.2e} deg/hr at d = {TURN_RAD:g} rad"
    )
    print(
        f"<theta_x w_y> = {cone:.3e} rad/s ({cone * DEG_HR_PER_RAD_S:.4f} deg/hr): gyro 2's tilted "
        f"input axis drifts vehicle x by {TURN_RAD * abs(cone) * DEG_HR_PER_RAD_S:.2e} deg/hr at d = {TURN_RAD:g}"
    )


if __name__ == "__main__":
    main()

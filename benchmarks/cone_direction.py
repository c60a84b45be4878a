"""Coning about a gyro's own spin axis, in both directions: the circular gain a -+ i b.

For a cone of half-angle alpha at rate W about the spin axis z (motion.Coning; W > 0 turns with the
spin, W < 0 against it) the oscillating rate is circular on the input axes x, y. The DTG's rate
transfer is G = [[a, b], [-b, a]] on (x, y) (a rotationally symmetric loop), and a circular input
is its eigenvector: G U = (a - i b) U with the spin, (a + i b) U against it (docs/system.md Sy-2).
The undetected coning is -(1 - |a -+ i b|^2) W sin^2(alpha) / 2; the diagonal form
-(1 - |a|^2) W sin^2(alpha) / 2 is wrong in both directions by up to a factor 5 (table 1).

Table 1 (spectral, no simulation): per loop and frequency, a, b, the circular gains, the undetected
coning of sepp.system_level over the true coning in both directions, the diagonal form's ratio to it,
and |total circular gain| (rate part plus angular-acceleration sensitivity and detuning), which
exceeds 1 for cones against the spin over a band (the frequencies are printed).

Table 2 (multibody): the SDG-1 on its driven case under the cone, its rebalance loop; gyro x, y
increments per computer sub-interval (0.2 ms) with a perfect z increment, against the case's true
increments, through the same strapdown computation (3 samples); the computed frame's drift about z
beyond the sensor mean is the undetected coning plus pseudo-coning of the gyro's total response,
compared with sepp.coning_rate of that total (sum of the undetected and pseudo-coning rows).

Run: PYTHONPATH=. nice -n 10 python benchmarks/cone_direction.py [--periods N] [--table 1|2]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg import sepp
from tdfg import strapdown as sd
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions

HALF_ANGLE_RAD = 2e-3
T_SUB = 2e-4


def cone_rows(gyro, loop, f_hz: float, sign: int) -> dict[str, float]:
    """Spectral coning rows (rad/s) about z for a cone of rate sign * 2 pi f about the gyro's spin
    axis, gyro x, y channels with a perfect z: undetected, total (rate + linear mechanisms), true."""
    w = 2 * math.pi * f_hz
    cone = mo.Coning(HALF_ANGLE_RAD, sign * w)
    ((wl, u),) = [(a, b) for a, b in cone.lines() if a > 0]
    spectra = sepp.line_spectra(u[None])
    tr = sepp.case_transfers(gyro, loop, np.array([wl]))
    one = np.ones(1)

    def q_of(parts):
        q = np.zeros((1, 3, 6), complex)
        q[:, :2, :] = sum(tr[p] for p in parts)
        q[:, 2, 2] = 1.0
        return q

    truth = np.zeros((1, 3, 6), complex)
    truth[:, :, :3] = np.eye(3)
    c_true = sepp.coning_rate(truth, spectra, np.array([wl]), one)[2]
    c_rate = sepp.coning_rate(q_of(["rate"]), spectra, np.array([wl]), one)[2]
    c_total = sepp.coning_rate(q_of(list(tr)), spectra, np.array([wl]), one)[2]
    return {"true": c_true, "undetected": c_rate - c_true, "total": c_total - c_true}


def simulate_cone(gyro, loop, f_hz: float, sign: int, periods: int, settle_s: float | None = None) -> dict[str, float]:
    """Multibody: drift about z of the strapdown frame from the gyro's x, y increments (perfect z)
    beyond the sensor mean, against the true increments' frame; rad/s."""
    w = 2 * math.pi * f_hz
    if abs(f_hz * 3 * T_SUB * round(1 / (f_hz * 3 * T_SUB)) - 1) > 1e-9:
        raise ValueError(f"f_hz: {f_hz} Hz is not a whole number of 3-sample updates per period")
    cl = ClosedLoop(gyro, loop, ModelOptions(platform="driven"), output_rate_hz=1.0 / T_SUB)
    duration = periods / f_hz
    res = cl.run(mo.Coning(HALF_ANGLE_RAD, sign * w), duration, settle_s=settle_s, record=True, progress=False)
    a = res.arrays()
    n = int(round(duration / T_SUB))
    tru = a["true_increment_rad"][-n:]
    ind = np.column_stack([a["indicated_increment_rad"][-n:], tru[:, 2]])
    dv = np.zeros_like(tru)
    q_t = sd.compute_strapdown(tru, dv, T_SUB, 3).quaternions[-1]
    q_i = sd.compute_strapdown(ind, dv, T_SUB, 3).quaternions[-1]
    span = n * T_SUB
    total = sd.attitude_error_rad(q_t, q_i) / span
    sensor = (ind - tru).sum(axis=0) / span
    return {"system_z": float(total[2] - sensor[2]), "faults": len(res.faults())}


def table_spectral(gyro) -> None:
    print("# table 1: spectral; undetected coning / true coning, with (+) and against (-) the spin")
    print(
        f"{'loop':>5}{'f Hz':>6}{'a':>18}{'b':>18}{'|a-ib|':>8}{'|a+ib|':>8}"
        f"{'und+/true':>10}{'und-/true':>10}{'diag/und+':>10}{'diag/und-':>10}{'|Gc_tot+|':>10}{'|Gc_tot-|':>10}"
    )
    for name in ("25hz", "50hz"):
        loop = loop_mod.loop_preset(name, gyro)
        for f in (1.0, 7.0, 18.0, 33.0, 50.0, 100.0):
            w = 2 * math.pi * f
            tr = sepp.case_transfers(gyro, loop, np.array([w]))
            g = tr["rate"][0][:, :2]
            gt = sum(tr.values())[0][:, :2]
            a, b = g[0, 0], g[0, 1]
            rows = {s: cone_rows(gyro, loop, f, s) for s in (1, -1)}
            diag = -(1 - abs(a) ** 2)
            und = {s: rows[s]["undetected"] / rows[s]["true"] for s in (1, -1)}
            tot = {s: abs(gt[0, 0] - s * 1j * gt[0, 1]) for s in (1, -1)}
            print(
                f"{name:>5}{f:6.0f}{a.real:9.4f}{a.imag:+8.4f}j{b.real:9.4f}{b.imag:+8.4f}j"
                f"{abs(a - 1j * b):8.4f}{abs(a + 1j * b):8.4f}{und[1]:10.4f}{und[-1]:10.4f}"
                f"{diag / und[1]:10.3f}{diag / und[-1]:10.3f}{tot[1]:10.4f}{tot[-1]:10.4f}"
            )
    print("# where |total circular gain| > 1, scanned 0.1 to 1000 Hz:")
    f = np.geomspace(0.1, 1000.0, 4001)
    for name in ("25hz", "50hz"):
        loop = loop_mod.loop_preset(name, gyro)
        tr = sepp.case_transfers(gyro, loop, 2 * math.pi * f)
        gt = sum(tr.values())[:, :2, :2]
        for s, label in ((1, "with"), (-1, "against")):
            above = np.abs(gt[:, 0, 0] - s * 1j * gt[:, 0, 1]) > 1
            edges = np.flatnonzero(np.diff(above.astype(int))) + 1
            runs = np.split(np.arange(len(f)), edges)
            bands = [f"{f[r[0]]:.2f} to {f[r[-1]]:.1f} Hz" for r in runs if above[r[0]]]
            print(f"{name:>5} {label:>8} the spin: {', '.join(bands) or 'nowhere'}")


def table_multibody(gyro, periods: int) -> None:
    print(f"\n# table 2: multibody against spectral, half-angle {HALF_ANGLE_RAD} rad, {periods} periods, dt 2e-5 s")
    print(
        f"{'loop':>5}{'f Hz':>6}{'dir':>4}{'true deg/hr':>12}{'sim deg/hr':>12}{'spectral':>12}"
        f"{'sim/spec-1':>12}{'diff/true':>11}"
    )
    from tdfg.units import DEG_HR_PER_RAD_S as D

    for name in ("25hz", "50hz"):
        loop = loop_mod.loop_preset(name, gyro)
        for f_near in (7.0, 18.0):
            f = 1 / (3 * T_SUB * round(1 / (3 * T_SUB * f_near)))  # whole updates per period
            for s in (1, -1):
                rows = cone_rows(gyro, loop, f, s)
                sim = simulate_cone(gyro, loop, f, s, periods)
                print(
                    f"{name:>5}{f:6.2f}{'+' if s > 0 else '-':>4}{rows['true'] * D:12.4f}"
                    f"{sim['system_z'] * D:12.4f}{rows['total'] * D:12.4f}{sim['system_z'] / rows['total'] - 1:12.2e}"
                    f"{(sim['system_z'] - rows['total']) / abs(rows['true']):11.1e}"
                )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--periods", type=int, default=7)
    ap.add_argument("--table", type=int, choices=(1, 2))
    args = ap.parse_args()
    gyro = gyro_mod.load_gyro("sdg1")
    if args.table in (None, 1):
        table_spectral(gyro)
    if args.table in (None, 2):
        table_multibody(gyro, args.periods)


if __name__ == "__main__":
    main()

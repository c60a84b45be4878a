"""The multibody loop's transfer as the strapdown computation sees it: indicated against true
increments per computer sub-interval, against tdfg.loop.closed_loop_response.

A sine of 0.02 rad/s about case x (SDG-1 on its driven case, dt 2e-5 s, output at the loop's
5 kHz, so one row per sub-interval); after the default settle, a whole number of periods; the
phasors at f of the indicated increments (x, y) and of the true case increments (x, y, z) are
fitted by least squares (constant, cos, sin). Columns:

* "x/x": ind_x / true_x, the direct ratio alone (what a single-axis phasor ratio measures);
* "a", "b": the rotationally symmetric transfer G = [[a, b], [-b, a]] solved from both indicated
  axes against both true axes (the true motion has a small y part the direct ratio ignores);
* against G/sinc^2(w T/2): the exact sampled-data increment transfer (indicated increments are the
  held torque's integral; the fundamental model G is their ratio to the true rate's fundamental,
  derived in docs/system.md Sy-3; sepp.case_transfers), gain as |ratio| - 1 and phase in
  degrees; "|db|/|a|": the cross-axis term's error as a fraction of the direct gain;
* "vs exact": G/sinc^2 against the exact sampled-data increment transfer
  (tdfg.loop.sampled_increment_response), largest entry difference over |a|.

Run: PYTHONPATH=. nice -n 10 python benchmarks/loop_transfer.py [--loops 25hz,50hz] [--freqs 5,20]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg import sepp
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions

AMPLITUDE_RAD_S = 0.02


def phasors(t: np.ndarray, x: np.ndarray, w: float) -> np.ndarray:
    """Least-squares phasors p (per column) of x ~ c + Re(p e^{i w t})."""
    basis = np.column_stack([np.ones_like(t), np.cos(w * t), -np.sin(w * t)])
    coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
    return coef[1] + 1j * coef[2]


def measure(gyro, loop, f_hz: float, periods: int | None = None, timestep_s: float = 2e-5, **opts) -> dict:
    t_sub = loop.sample_period_s
    n_per = round(1 / (f_hz * t_sub))
    f = 1 / (n_per * t_sub)  # a whole number of sub-intervals per period
    periods = periods or max(2, math.ceil(0.2 * f))
    cl = ClosedLoop(
        gyro, loop, ModelOptions(platform="driven", timestep_s=timestep_s, **opts), output_rate_hz=1 / t_sub
    )
    motion = mo.AngularSine(0, AMPLITUDE_RAD_S, f)
    res = cl.run(motion, periods / f, record=True, progress=False)
    a = res.arrays()
    n = periods * n_per
    t = a["time_s"][-n:] - t_sub  # start of each sub-interval
    w = 2 * math.pi * f
    pi = phasors(t, a["indicated_increment_rad"][-n:], w)
    pt = phasors(t, a["true_increment_rad"][-n:], w)
    # [ind_x; ind_y] = [[tx, ty], [ty, -tx]] [a; b]
    m = np.array([[pt[0], pt[1]], [pt[1], -pt[0]]])
    ab = np.linalg.solve(m, pi)
    g = loop_mod.closed_loop_response(gyro, loop, f)
    g_inc = sum(sepp.case_transfers(gyro, loop, np.array([w])).values())[0][:, :2]  # G / sinc^2
    exact = loop_mod.sampled_increment_response(gyro, loop, f)
    return {
        "f": f,
        "xx": pi[0] / pt[0],
        "a": ab[0],
        "b": ab[1],
        "g": g,
        "g_inc": g_inc,
        "ty/tx": pt[1] / pt[0],
        "exact": exact,
        "faults": res.faults(),
    }


def row(name: str, r: dict) -> str:
    gi = r["g_inc"]

    def gp(x, ref):
        q = x / ref
        return f"{abs(q) - 1:+10.2e}{math.degrees(math.atan2(q.imag, q.real)):+9.4f}"

    cross = abs(r["b"] - gi[0, 1]) / abs(gi[0, 0])
    model = np.abs(gi - r["exact"]).max() / abs(r["exact"][0, 0])
    return (
        f"{name:>5}{r['f']:8.3f}{abs(r['ty/tx']):10.2e}"
        + gp(r["xx"], r["g"][0, 0])
        + gp(r["a"], r["g"][0, 0])
        + gp(r["a"], gi[0, 0])
        + gp(r["b"], gi[0, 1])
        + f"{cross:10.1e}{model:10.1e}"
    )


HEADER = (
    f"{'loop':>5}{'f Hz':>8}{'|ty/tx|':>10}{'x/x vs G':>19}"
    f"{'a vs G':>19}{'a vs G/sinc2':>19}{'b vs G/sinc2':>19}{'|db|/|a|':>10}{'vs exact':>10}"
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--loops", default="25hz,50hz")
    ap.add_argument("--freqs", default="1,5,20,33,50,100")
    ap.add_argument("--timestep", type=float, default=2e-5)
    args = ap.parse_args()
    gyro = gyro_mod.load_gyro("sdg1")
    print(f"# sine {AMPLITUDE_RAD_S} rad/s about x, dt {args.timestep:g} s; each pair: |ratio| - 1, phase (deg)")
    print(HEADER)
    for name in args.loops.split(","):
        loop = loop_mod.loop_preset(name, gyro)
        for f in (float(x) for x in args.freqs.split(",")):
            print(row(name, measure(gyro, loop, f, timestep_s=args.timestep)), flush=True)


if __name__ == "__main__":
    main()

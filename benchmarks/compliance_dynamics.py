"""The compliance cross checks' remainder and how it scales (docs/error_model.md, "The sprung rotor's
dynamic compliance").

``python benchmarks/compliance_dynamics.py [--full]``: the compliance rows of ``tdfg terms``
(rotor compliance (2e-7, 2e-7, 1e-6) m/N in rotor axes, vibration along y and z, +-phase, 25 Hz
loop) at 10, 20, 40 and 80 Hz with the same specific force (the 20 Hz row's d scaled by
(20 / f)^2), K_zz halved and doubled, both levels, the quasi-static compliance model, and the full
3 x 3 rotor-axes K row at 20 and 40 Hz. Each line gives the simulated drift over the closed form,
minus 1, against the sprung rotor's K_d(w) (what tdfg.error_terms gives by default) and against
the quasi-static K f (compliance_model "quasi_static"), and what K_d predicts over K f.
Half-length runs (0.125 s) at ModelOptions' 2e-5 s; --full: the checks' 0.25 s. About 2 minutes.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math

import numpy as np

from tdfg import crosscheck as cc
from tdfg import errormodel
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg.closedloop import ClosedLoop
from tdfg.compliancedyn import spin_averaged
from tdfg.crossrun import Setup, difference, simulate_run
from tdfg.gyro import Gyro, load_gyro
from tdfg.model import ModelOptions

FULL_K = (2e-7, 5e-8, 1e-7, 5e-8, 3e-7, 0.0, 1e-7, 0.0, 1e-6)  # the full-K row's, rotor axes
MODELS = ("sprung", "quasi_static")  # K_d(w) (E-C1) and the report's K f


def setup(base: Gyro, level, sign, duration_s, f_hz=20.0, kzz=1e-6, model="sprung", full=False) -> Setup:
    """The compliance check's run at f_hz with the 20 Hz row's specific force."""
    k = FULL_K[:8] + (kzz,) if full else (2e-7, 2e-7, kzz)
    g = base.replace(rotor={"compliance_m_per_n": k})
    d = level * (20.0 / f_hz) ** 2
    m = mo.LinearSine("x" if full else "y", d, f_hz) + mo.LinearSine("z", d, f_hz, 0.0 if sign > 0 else math.pi)
    return Setup(g, loop_mod.loop_preset("25hz", g), m, options=ModelOptions(platform="driven", compliance_model=model))


def _analytic(st: Setup, axis: int, compliance_model: str) -> float:
    terms = errormodel.error_terms(
        st.gyro, st.loop, st.motion, gravity_m_s2=st.options.gravity_m_s2, compliance_model=compliance_model
    )
    return float(sum(t.drift_rad_s for t in terms.values())[axis])


def row(label: str, duration_s: float, **kw) -> None:
    """One configuration at the check's two levels: the pair's half difference against both closed forms."""
    base = load_gyro("sdg1")
    check = cc.CHECKS[11] if kw.get("full") else cc.CHECKS[10]
    fn = functools.partial(setup, **kw)
    for level in check.levels:
        runs = [simulate_run(fn, base, level, s, duration_s) for s in (1, -1)]
        a, b = (r[0][check.axis][2] for r in runs)
        sim, se = difference(a, b, 0.5).drift_and_error()
        st = [fn(base, level, s, duration_s) for s in (1, -1)]
        kd, kf = (0.5 * (_analytic(st[0], check.axis, m) - _analytic(st[1], check.axis, m)) for m in MODELS)
        extra = ""
        if kw.get("full"):  # the spin average's own K_c (1 - m w^2 K_c)^-1 (E-C2) in place of E-C1
            kc_m = spin_averaged(st[0].gyro.rotor.compliance_matrix())
            kc = tuple(float(x) for x in (0.5 * (kc_m + kc_m.T)).ravel())
            sa = [dataclasses.replace(x, gyro=x.gyro.replace(rotor={"compliance_m_per_n": kc})) for x in st]
            ka = 0.5 * (_analytic(sa[0], check.axis, "sprung") - _analytic(sa[1], check.axis, "sprung"))
            extra = f"  K_c(1 - m w^2 K_c)^-1/Kf - 1 = {ka / kf - 1:+.5f}"
        print(
            f"{label:34s} d={level:<6g} sim/K_d - 1 = {sim / kd - 1:+.5f}  sim/Kf - 1 = {sim / kf - 1:+.5f}"
            f"  K_d/Kf - 1 = {kd / kf - 1:+.5f}  (SE {se / abs(kd):.1e}){extra}",
            flush=True,
        )


def case_deficit(f_hz: float, model: str, duration_s: float = 0.1) -> float:
    """-2 eps: what the driven case's own shortfall eps of the commanded acceleration amplitude (the
    case accelerometer's line at f_hz, y and z averaged) makes of a product f_y f_z."""
    base = load_gyro("sdg1")
    st = setup(base, 1e-3, 1, duration_s, f_hz=f_hz, model=model)
    res = ClosedLoop(st.gyro, st.loop, st.options).run(st.motion, duration_s, record=True, progress=False)
    a = res.arrays()
    keep = a["time_s"] > res.settle_s
    t, w = a["time_s"][keep], 2 * math.pi * f_hz
    coef, *_ = np.linalg.lstsq(
        np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)]), a["specific_force_m_s2"][keep]
    )
    amp = np.hypot(coef[1], coef[2])[1:] / (1e-3 * (20.0 / f_hz) ** 2 * w * w)
    return float(-2 * (1 - np.mean(amp)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="the checks' 0.25 s runs (default half)")
    dur = 0.25 if ap.parse_args().full else 0.125
    for f in (10.0, 20.0, 40.0, 80.0):
        row(f"y row, {f:g} Hz", dur, f_hz=f)
    for kz in (5e-7, 2e-6):
        row(f"y row, 20 Hz, K_zz {kz:g}", dur, kzz=kz)
    for f in (20.0, 80.0):
        row(f"y row, {f:g} Hz, quasi-static", dur, f_hz=f, model="quasi_static")
    for f in (20.0, 40.0):
        row(f"full-K row, {f:g} Hz", dur, f_hz=f, full=True)
    for f in (20.0, 80.0):
        for model in MODELS:
            print(
                f"y row, {f:g} Hz, {model}: the case's acceleration shortfall, -2 eps = {case_deficit(f, model):+.6f}"
            )


if __name__ == "__main__":
    main()

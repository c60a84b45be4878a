"""The torquer asymmetry on a held static torque: multibody against the closed forms.

On the dividing head the loop holds a constant torque on the rotor: the Earth's rate's H_c J W and
the mass unbalance's pendulous torque m dz f. An asymmetric torquer, M_act = M (1 +- a/2) for
M >< 0, gives the command M = M_need (1 -+ a/2) on each axis: the reading changes by
-(a/2) |M_need| / H_c per axis, on the SUM of the held torques (docs/yield.md, Y-7a). A sum of the
separate terms (the Earth rate's |H_c W| and the g torque's |m dz g|) is right only where they share
a sign; the ratio of the change to the g torque alone, -(a/2) (1 + H_c W / T_g), is what looked
like a -0.81 a coefficient at dz = -3 um, x up.

Each row: one build and position, read with a = 0 and with a (SDG-1, station time step 2e-5 s,
0.05 s window after the loop's settling); the measured change of the indicated - true rate on the
axis that holds the torque, the closed form's (tdfg.errormodel.torquer_asymmetry: the static solve
with the asymmetric torquer, first order in a), and their ratio.

    PYTHONPATH=. python benchmarks/asymmetry_static.py    # about 90 s on one core
"""

from __future__ import annotations

import time

import numpy as np

import tdfg
from tdfg import errormodel
from tdfg import loop as loop_mod
from tdfg.lab import multiposition as mp
from tdfg.lab import station as st

SDG1 = tdfg.load_gyro("sdg1")
STATION = st.Station(window_s=0.05)
POS = {p.name: p for p in mp.positions("short")}
CASES = (  # (label, dz m, a, position, loop)
    ("a scaling", -3e-6, 5e-6, "+x up", "25hz"),
    ("a scaling", -3e-6, 5e-5, "+x up", "25hz"),
    ("a scaling", -3e-6, -5e-5, "+x up", "25hz"),
    ("a scaling", -3e-6, 5e-4, "+x up", "25hz"),
    ("torque size/sign", -6e-6, 5e-5, "+x up", "25hz"),
    ("torque size/sign", -1e-6, 5e-5, "+x up", "25hz"),
    ("torque size/sign", 1e-6, 5e-5, "+x up", "25hz"),
    ("torque size/sign", 3e-6, 5e-5, "+x up", "25hz"),
    ("torque size/sign", 0.0, 5e-5, "+x up", "25hz"),
    ("position", -3e-6, 5e-5, "-x up", "25hz"),
    ("position", -3e-6, 5e-5, "+y up", "25hz"),
    ("position", 3e-6, 5e-5, "-y up", "25hz"),
    ("bandwidth", -3e-6, 5e-5, "+x up", "50hz"),
    ("bandwidth", 1e-6, 5e-5, "+x up", "50hz"),
    ("bandwidth", -3e-6, 5e-5, "+x up", "10hz"),
)


def case(dz: float, a: float, pos_name: str, loop_name: str) -> dict:
    g = SDG1.replace(rotor={"com_offset_m": dz})
    pos = POS[pos_name]
    motion = st.held(STATION, pos)
    grav = tuple(-pos.specific_force_case(STATION))
    out = {}
    for level in (0.0, a):
        lp = loop_mod.loop_preset(loop_name, g, scale_factor_asymmetry=level)
        rd = st.read(g, lp, STATION, motion)
        term = errormodel.error_terms(g, lp, motion, gravity_m_s2=grav, only=("torquer_asymmetry",))
        out[level] = (rd.indicated_rate_rad_s - rd.true_rate_rad_s[:2], rd.std_error_rad_s, term["torquer_asymmetry"])
    (m0, s0, _), (m1, s1, t1) = out[0.0], out[a]
    # the held torques in reading units (rad/s): the Earth rate's W and the g torque's drift
    mu = errormodel.error_terms(g, lp, motion, gravity_m_s2=grav, only=("mass_unbalance",))["mass_unbalance"]
    w, t_g = np.asarray(motion.rate_rad_s[:2]), mu.drift_rad_s
    ax = int(np.argmax(np.abs(w + t_g)))  # the axis that reads the larger held torque
    side = (-1.0, 1.0)[ax]  # reading_x = M_y / H_c changes by -(a/2)|M_y|/H_c, reading_y by +(a/2)|M_x|/H_c
    return {
        "measured": (m1 - m0)[ax],
        "std_error": float(np.hypot(s0[ax], s1[ax])),
        "closed_form": t1.drift_rad_s[ax],
        "sum_of_parts": side * (a / 2) * (abs(w[ax]) + abs(t_g[ax])),
        "g_torque_alone": side * (a / 2) * abs(t_g[ax]),
        "axis": "xy"[ax],
        "held_over_g": abs(w[ax] + t_g[ax]) / abs(t_g[ax]) if t_g[ax] else float("inf"),
    }


VIBRATION = (
    (6e-6, 10.0, 5.0),
    (6e-6, 20.0, 5.0),
    (-6e-6, 20.0, 5.0),
    (6e-6, 20.0, 20.0),
)  # dz, f m/s^2, Hz (whole periods at 5 kHz)


def vibration(dz: float, accel_m_s2: float, freq_hz: float, a: float = 2e-4) -> tuple[float, float, float]:
    """A linear sine along case x, no gravity: the pendulous torque m dz f_x oscillates on the y
    torquer, which the loop holds through F (A + F)^-1; the motion itself needs no torque (the
    former term gave zero). The half difference of runs with +a and -a over one period, against
    the closed form (its <|M|> of the held line) and the g-free motion's own term."""
    from tdfg.closedloop import ClosedLoop
    from tdfg.model import ModelOptions

    g = SDG1.replace(rotor={"com_offset_m": dz})
    motion = tdfg.LinearSine("x", accel_m_s2 / (2 * np.pi * freq_hz) ** 2, freq_hz)
    period = 1.0 / freq_hz
    n = int(round(period * 5000.0))
    drifts = []
    for level in (a, -a):
        lp = loop_mod.loop_preset("25hz", g, scale_factor_asymmetry=level)
        cl = ClosedLoop(g, lp, ModelOptions(platform="driven", gravity_m_s2=(0.0, 0.0, 0.0)), output_rate_hz=5000.0)
        arr = cl.run(motion, 2 * period, record=True, progress=False).arrays()
        drifts.append((arr["indicated_increment_rad"][-n:] - arr["true_increment_rad"][-n:, :2]).sum(axis=0) / period)
    sim = (drifts[0] - drifts[1]) / 2
    lp = loop_mod.loop_preset("25hz", g, scale_factor_asymmetry=a)
    term = errormodel.error_terms(g, lp, motion, gravity_m_s2=(0.0, 0.0, 0.0), only=("torquer_asymmetry",))
    t = term["torquer_asymmetry"]
    return float(sim[0]), float(t.drift_rad_s[0]), float(t.approximation_rad_s[0])


def main() -> None:
    print(
        f"{'case':17s} {'dz um':>6s} {'a':>8s} {'pos':6s} {'loop':5s} ax {'measured':>11s} {'s.e.':>9s} "
        f"{'closed form':>11s} {'ratio':>8s} {'|M|/|T_g|':>9s} {'parts/meas':>10s} {'T_g/meas':>8s}"
    )
    t0 = time.time()
    for label, dz, a, pn, ln in CASES:
        r = case(dz, a, pn, ln)
        ratio = r["measured"] / r["closed_form"]
        print(
            f"{label:17s} {dz * 1e6:6.1f} {a:8.1e} {pn:6s} {ln:5s} {r['axis']:2s} {r['measured']:11.4e} "
            f"{r['std_error']:9.2e} {r['closed_form']:11.4e} {ratio:8.5f} {r['held_over_g']:9.3f} "
            f"{r['sum_of_parts'] / r['measured']:10.4f} {r['g_torque_alone'] / r['measured']:8.4f}"
        )
    print(f"({time.time() - t0:.0f} s)")
    print("\nvibration along x, no gravity, a = +-2e-4 (half difference), x axis, 25hz")
    print(
        f"{'dz um':>6s} {'f m/s2':>7s} {'Hz':>4s} {'measured':>11s} {'closed form':>11s} {'ratio':>8s} "
        f"{'motion only':>11s}"
    )
    for dz, acc, hz in VIBRATION:
        m, c, o = vibration(dz, acc, hz)
        print(f"{dz * 1e6:6.1f} {acc:7.1f} {hz:4.0f} {m:11.4e} {c:11.4e} {m / c:8.5f} {o:11.4e}")
    print(f"({time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()

"""Table 5.2-3 out of sample: the report's ~50 Hz loop predicted from the environment fitted to
Table 5.2-2 alone (docs/trade.md, T-7; docs/system.md, C-6).

Two readings of the report's "bandwidth": the design bandwidth w_b of the loop family (the
presets), or the closed-loop -3 dB bandwidth of |G_xx|. For each reading the environment is fitted
to Table 5.2-2 with that reading's 25 Hz loop (mounting of sdg1_table, asymmetry factor free, the
rotor harmonics 1P, 3P, 6P, 9P, 12P and a 0.2-100 Hz floor, objective `harmonics`, the table as
docs/ch46c_table_fit.py holds it: half its printed precision, the other sensor rows within
0.001 deg/hr); then every ~50 Hz member of the family (damping gain, integral and lead-lag
compensation: tdfg.loopfamily.compensated) predicts
Table 5.2-3 with that environment, and its misfit per entry is reported (members whose -3 dB
bandwidth lies outside BAND_3DB_HZ are left out). The design reading's environment is the
ch46c_table preset. Then, for the best members, both tables at once: whether any environment
gives Table 5.2-2 with the 25 Hz loop and Table 5.2-3 with that member (a necessary condition
that does not depend on which environment the 5.2-2 fit picked; k free in JOINT_K_RANGE, stage 1
alone), as printed and with Table 5.2-3's pseudo-coning x reversed.

Run: PYTHONPATH=. nice python docs/loop_50hz_study.py > docs/loop_50hz_study.json (the record C-7
quotes; minutes), then PYTHONPATH=. python docs/loop_50hz_study.py --tables docs/loop_50hz_study.json:
C-7's tables and the joint fits' figures (tests/test_table_5_2_3.py checks C-7 against them).
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import json
import sys

import ch46c_table_fit  # docs/, beside this script: the table the ch46c_table preset is fitted to
import numpy as np
from scipy.optimize import brentq

from tdfg import calibrate as cal
from tdfg import environment, loopfamily, sepp
from tdfg import gyro as gyro_mod
from tdfg import system as system_mod
from tdfg.loop import LoopError

ROTOR_HZ = 4.4
HARMONICS = (1, 3, 6, 9, 12)  # the ch46c_table preset's support (docs/ch46c_table_fit.py)
#: a "~50 Hz" member: its closed-loop -3 dB bandwidth in this band (a lead network can push the
#: -3 dB crossing of a peaking response to hundreds of Hz: such a member is no 50 Hz loop)
BAND_3DB_HZ = (20.0, 80.0)


def flipped_pseudo_coning_x(t3: cal.ErrorTable) -> cal.ErrorTable:
    """Table 5.2-3 with its pseudo-coning x read with Table 5.2-2's sign, everything else kept:
    the table's declaration that its asymmetry row is magnitudes (asymmetry_sign = "magnitude") too
    (a table built afresh would be signed, and calibrate would leave out all three asymmetry entries
    as of the opposite sign: the least misfit then drops to 0.444 over the entries left, a figure of
    a different program)."""
    return dataclasses.replace(
        t3,
        name="report_5_2_3_xflip",
        entries=tuple(
            dataclasses.replace(e, value=-e.value)
            if e.label == "system.angular_acceleration_sensitivity.x" and e.value is not None
            else e
            for e in t3.entries
        ),
    )


#: k in the joint fits: wide enough never to bind (with k capped at 4, as in the 5.2-2 fit, the
#: least misfit of most members sat on the cap, and some above the vanishing environment's)
JOINT_K_RANGE = (0.1, 1000.0)


def joint(base, loop25, member_loop, t3) -> cal.Result:
    """Table 5.2-2 with the 25 Hz loop and `t3` with the member, one environment and one k free in
    JOINT_K_RANGE on the rotor harmonics and the 0.2-100 Hz floor, stage 1 alone (the least misfit
    and its certificate); refused if an entry was left out or k sits on the range's edge."""
    sup = cal.support(tuple(ROTOR_HZ * k for k in HARMONICS), (0.2, 100.0, 30))
    res = cal.calibrate(
        [
            cal.Problem(cal.load_table("report_5_2_2"), with_loop(base, loop25)),
            cal.Problem(t3, with_loop(base, member_loop)),
        ],
        sup,
        asymmetry_factor=JOINT_K_RANGE,
        objective="misfit",
    )
    if not JOINT_K_RANGE[0] * 1.001 < res.asymmetry_factor < JOINT_K_RANGE[1] / 1.001:
        raise RuntimeError(f"joint fit: k = {res.asymmetry_factor} on the edge of {JOINT_K_RANGE}")
    if res.opposite_sign:
        raise RuntimeError(
            f"joint fit left out {res.opposite_sign} (opposite sign): its misfit is not over every entry"
        )
    return res


def vanishing_misfit(tables: list[cal.ErrorTable]) -> float:
    """The misfit of an environment that makes every linear row vanish (k -> infinity keeps the
    asymmetry rows): the largest (|printed| - tolerance) / |printed| over the printed linear entries."""
    return max(
        (abs(e.value) - e.tolerance) / abs(e.value)
        for t in tables
        for e in t.entries
        if e.value is not None and e.mechanism != cal.ASYMMETRY and abs(e.value) > e.tolerance
    )


def with_loop(system: sepp.System, loop) -> sepp.System:
    gy = tuple(
        dataclasses.replace(mg, loop=dataclasses.replace(loop, scale_factor_asymmetry=mg.loop.scale_factor_asymmetry))
        for mg in system.gyros
    )
    return sepp.System(
        gy, dataclasses.replace(system.computer, sub_interval_s=loop.sample_period_s), system.gravity_m_s2
    )


@functools.cache
def design_for_3db(target_hz: float, gyro, damping_gain: float) -> float | None:
    """The design bandwidth whose member has a -3 dB bandwidth of target_hz (None: out of reach)."""

    def f(bw):
        return (
            loopfamily.closed_loop_bandwidth_hz(
                gyro, loopfamily.loop_family_member(bw, gyro, damping_gain, check=False)
            )
            - target_hz
        )

    lo, hi = loopfamily.BANDWIDTH_RANGE_HZ
    if f(lo) > 0 or f(hi) < 0:
        return None
    return float(brentq(f, lo, hi, xtol=1e-6))


def predict(env, system) -> dict:
    pred = sepp.predict_system_errors(system, env.spectrum(), lines=False)
    return {"sensor": pred.sensor_drift_rad_s, "system": pred.system_drift_rad_s, "accel": pred.system_accel_m_s2}


def misfit(rows: dict, table: cal.ErrorTable) -> list[dict]:
    out = []
    for e in table.entries:
        if e.block == "sensor" and e.mechanism == "angular_acceleration_sensitivity":
            continue  # structurally zero (C-5), and printed as dashes in Table 5.2-3
        v = rows[e.block][e.mechanism][e.axis] * cal.BLOCK_SCALE[e.block]
        target = 0.0 if e.value is None else e.value
        if e.mechanism == cal.ASYMMETRY:
            v, target = abs(v), abs(target)
        s = max(abs(target), e.tolerance)
        out.append(
            {
                "entry": e.label,
                "printed": e.value,
                "model": v,
                "excess_relative": max(abs(v - target) - e.tolerance, 0) / s,
            }
        )
    return out


def summary(entries: list[dict]) -> dict:
    x = np.array([e["excess_relative"] for e in entries])
    return {"max": float(x.max()), "rms": float(np.sqrt(np.mean(x * x))), "within": int(np.sum(x == 0)), "n": len(x)}


def fit_environment(system) -> environment.Environment:
    sup = cal.support(tuple(ROTOR_HZ * k for k in HARMONICS), (0.2, 100.0, 30))
    res = cal.calibrate(
        [cal.Problem(ch46c_table_fit.table(), system)],  # half precision, the text's 0.001 deg/hr bound
        sup,
        objective="harmonics",
        asymmetry_factor=(0.3, 4.0),
    )
    print(f"fit: feasible {res.feasible}, misfit {res.misfit:.4g}, k {res.asymmetry_factor:.4g}", file=sys.stderr)
    env = res.environment("fit")
    return env, res.asymmetry_factor


def main() -> dict:
    g = gyro_mod.load_gyro("sdg1")
    base = system_mod.load_system("sdg1_table", asymmetry=50e-6)
    t3 = cal.load_table("report_5_2_3")
    out: dict = {}
    for reading in ("design", "minus3db"):
        if reading == "design":
            loop25 = loopfamily.loop_family_member(25.0, g, 3.0)
        else:
            loop25 = loopfamily.loop_family_member(design_for_3db(25.0, g, 3.0), g, 3.0, name="3db25")
        sys25 = with_loop(base, loop25)
        env, k = fit_environment(sys25)
        asym = 50e-6 * k
        sys_a = system_mod.load_system("sdg1_table", asymmetry=asym)
        rows25 = predict(env, with_loop(sys_a, loop25))
        members = []
        for gd, pi, ll in itertools.product(
            (1.0, 1.5, 2.0, 3.0), (0.0, 1.0, 2.0, 5.0, 10.0, 20.0), (None, (25.0, 100.0), (50.0, 200.0), (100.0, 25.0))
        ):
            if reading == "design":
                bw = 50.0
            else:
                bw = design_for_3db(50.0, g, gd)
                if bw is None:
                    continue
            try:
                lp = loopfamily.compensated(
                    bw,
                    g,
                    gd,
                    integral_hz=pi,
                    lead_zero_hz=None if ll is None else ll[0],
                    lead_pole_hz=None if ll is None else ll[1],
                )
            except LoopError as exc:
                members.append(
                    {"design_hz": bw, "damping_gain": gd, "integral_hz": pi, "lead": ll, "refused": str(exc)}
                )
                continue
            ent = misfit(predict(env, with_loop(sys_a, lp)), t3)
            members.append(
                {
                    "name": lp.name,
                    "design_hz": bw,
                    "damping_gain": gd,
                    "integral_hz": pi,
                    "lead": ll,
                    "minus3db_hz": loopfamily.closed_loop_bandwidth_hz(g, lp),
                    "least_damping": loopfamily.least_damping_ratio(g, lp),
                    "misfit": summary(ent),
                    "entries": ent,
                }
            )
            print(reading, lp.name, members[-1]["misfit"], file=sys.stderr)
        ok = [m for m in members if "refused" not in m and BAND_3DB_HZ[0] <= m["minus3db_hz"] <= BAND_3DB_HZ[1]]
        ok.sort(key=lambda m: m["misfit"]["rms"])
        plain = [m for m in ok if m["integral_hz"] == 0 and m["lead"] is None]
        out[reading] = {
            "loop25": loop25.name,
            "loop25_minus3db_hz": loopfamily.closed_loop_bandwidth_hz(g, loop25),
            "asymmetry_factor": k,
            "table_5_2_2_check": summary(misfit(rows25, cal.load_table("report_5_2_2"))),
            "best": ok[:5],
            "best_uncompensated": plain[:3],
            "preset_50hz": [m for m in ok if m["name"] == "bw50_g3"],
            "refused": sum("refused" in m for m in members),
            "outside_band": len([m for m in members if "refused" not in m]) - len(ok),
            "members": len(members),
            "members_in_band": [{k_: v for k_, v in m.items() if k_ != "entries"} for m in ok],
            # the cross coupling of the g_d = 1 members without lead-lag, by integral frequency
            "cross_coupling_by_integral": {
                f"{m['integral_hz']:g}": [e["model"] for e in m["entries"] if "cross_coupling" in e["entry"]]
                for m in ok
                if m["damping_gain"] == 1.0 and m["lead"] is None
            },
        }
        # both tables at once: is there any environment for Table 5.2-2 with the 25 Hz loop and
        # Table 5.2-3 with this member (one torquer, one k)? A necessary condition, whatever the fit
        chosen = list({m["name"]: m for m in ok[:3] + plain[:1]}.values())
        out[reading]["joint"] = [_joint_row(base, loop25, g, m, t3, reading, "joint") for m in chosen]
        # the same with Table 5.2-3's pseudo-coning x read with Table 5.2-2's sign
        flip = flipped_pseudo_coning_x(t3)
        chosen = list({m["name"]: m for m in ok[:2] + plain[:1]}.values())
        out[reading]["joint_flipped"] = [_joint_row(base, loop25, g, m, flip, reading, "joint flipped") for m in chosen]
    tables_ = [cal.load_table("report_5_2_2"), t3]
    out["vanishing_misfit"] = {
        "joint": vanishing_misfit(tables_),
        "joint_flipped": vanishing_misfit(tables_[:1] + [flip]),
    }
    return out


def member_loop(g, m: dict):
    """The loop of a member row (design Hz, damping gain, integral Hz, lead zero / pole Hz)."""
    ll = m["lead"]
    return loopfamily.compensated(
        m["design_hz"],
        g,
        m["damping_gain"],
        integral_hz=m["integral_hz"],
        lead_zero_hz=None if ll is None else ll[0],
        lead_pole_hz=None if ll is None else ll[1],
    )


def _joint_row(base, loop25, g, m: dict, t3, reading: str, what: str) -> dict:
    res = joint(base, loop25, member_loop(g, m), t3)
    row = {
        "member": m["name"],
        "feasible": res.feasible,
        "hard_met": res.hard_met,
        "misfit": res.misfit,
        "asymmetry_factor": res.asymmetry_factor,
        "resisting": res.resisting[:5],
    }
    print(reading, what, row, file=sys.stderr)
    return row


READINGS = {"design": "design", "minus3db": "−3 dB"}
#: the rows of C-7's per-entry table: Table 5.2-3's entries by mechanism, x / y / z
ENTRY_ROWS = (
    ("anisoinertia", "sensor.anisoinertia"),
    ("cross coupling", "sensor.cross_coupling"),
    ("asymmetry", "sensor.torquer_asymmetry"),
    ("pseudo-coning", "system.angular_acceleration_sensitivity"),
    ("undetected coning", "system.undetected_coning"),
    ("pseudo-sculling (µg)", "accel.angular_acceleration_sensitivity"),
    ("undetected sculling (µg)", "accel.undetected_sculling"),
)


def _cell(x: float) -> str:
    return "—" if x is None else f"{x:.2g}".replace("-", "−")


def _member_row(reading: str, m: dict, label: str) -> str:
    ll = "—" if m["lead"] is None else "/".join(f"{v:g}" for v in m["lead"])
    pi = "—" if not m["integral_hz"] else f"{m['integral_hz']:g}"
    mf = m["misfit"]
    return (
        f"| {READINGS[reading]} | {label} | {m['design_hz']:.4g} | {m['damping_gain']:g} | {pi} | {ll} | "
        f"{m['minus3db_hz']:.1f} | {m['least_damping']:.3g} | {mf['within']} of {mf['n']} | "
        f"{mf['max']:.3g} | {mf['rms']:.3g} |"
    )


def tables(out: dict) -> str:
    """C-7's two tables and the figures of its paragraphs, from main()'s output."""
    lines = [
        "| reading | member | design Hz | g_d | integral Hz | lead-lag Hz | −3 dB Hz | least damping "
        "| entries within precision | max excess | rms excess |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    cols = []
    readings = {k: v for k, v in out.items() if k in READINGS}
    for reading, r in readings.items():
        ok = r["best"]
        preset = r["preset_50hz"]
        if preset:
            lines.append(_member_row(reading, preset[0], "`50hz` preset (bw50_g3)"))
        for i, m in enumerate(ok[:3]):
            lines.append(_member_row(reading, m, m["name"] + (" (best)" if i == 0 else "")))
        plain = r["best_uncompensated"][0]
        if plain["name"] not in [m["name"] for m in ok[:3]]:
            lines.append(_member_row(reading, plain, plain["name"] + " (best uncompensated)"))
        cols += (
            [(reading, ok[0])]
            + ([(reading, plain)] if plain["name"] != ok[0]["name"] else [])
            + [(reading, m) for m in preset]
        )
    lines += [
        "",
        "| reading | members | refused by the pole check | outside 20–80 Hz | k (5.2-2 fit) |",
        "|---|---|---|---|---|",
    ]
    for reading, r in readings.items():
        lines.append(
            f"| {READINGS[reading]} | {r['members']} | {r['refused']} | {r['outside_band']} | "
            f"{r['asymmetry_factor']:.4f} |"
        )
    head = " | ".join(f"{m['name']} ({READINGS[rd]})" for rd, m in cols)
    lines += ["", f"| entry | report | {head} |", "|---" * (2 + len(cols)) + "|"]
    for title, prefix in ENTRY_ROWS:

        def by_axis(m, key, prefix=prefix):
            return [next(e[key] for e in m["entries"] if e["entry"] == f"{prefix}.{ax}") for ax in "xyz"]

        report = " / ".join(_cell(v) for v in by_axis(cols[0][1], "printed"))
        vals = [" / ".join(_cell(v) for v in by_axis(m, "model")) for _, m in cols]
        lines.append(f"| {title} x / y / z | {report} | " + " | ".join(vals) + " |")
    lines.append("")
    vanish = out["vanishing_misfit"]
    lines.append(f"vanishing environment: {vanish['joint']:.4f} (joint), {vanish['joint_flipped']:.4f} (flipped)")
    for reading, r in readings.items():
        for what in ("joint", "joint_flipped"):
            for j in r[what]:
                res = ", ".join(f"{lab} {w:.2f}" for lab, w in j["resisting"][:3])
                lines.append(
                    f"{READINGS[reading]} {what.replace('_', ' ')} {j['member']}: least misfit {j['misfit']:.3f}, "
                    f"k {j['asymmetry_factor']:.3f}; resisting {res}"
                )
        by_pi = sorted(r["cross_coupling_by_integral"].items(), key=lambda kv: float(kv[0]))
        cc = ", ".join(f"{pi}: {v[0]:.3f}" for pi, v in by_pi)
        lines.append(f"{READINGS[reading]} cross coupling x (g_d = 1, no lead-lag) by integral Hz: {cc}")
    return "\n".join(lines)


if __name__ == "__main__":
    if sys.argv[1:2] == ["--tables"]:  # C-7's tables from a saved run
        print(tables(json.loads(open(sys.argv[2]).read())))
    else:
        print(json.dumps(main(), indent=0, default=str))

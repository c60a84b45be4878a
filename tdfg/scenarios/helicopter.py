"""The report's helicopter study (Tables 5.2-2, 5.2-3): the two-gyro SDG-1 strapdown system in the
ch46c environment, 25 Hz and 50 Hz rebalance loops.

For each loop: the spectral prediction per mechanism (tdfg.sepp) beside the report's numbers, and
the multibody system (tdfg.system.simulate_system) on one period of a realisation against the spectral
prediction for that realisation's lines (totals per block and axis). Quick mode: a 0.06 s period,
the 25 Hz loop only in multibody. Figures (drift by mechanism and axis) are made by
docs/make_system_figures.py.
"""

from __future__ import annotations

from pathlib import Path

from tdfg import environment, report, sepp, units
from tdfg import system as sy
from tdfg.scenarios import _common

# The report's Tables 5.2-2 (25 Hz) and 5.2-3 (50 Hz): (block, mechanism) -> [x, y, z]; None: a dash
REPORT: dict[str, dict[tuple[str, str], list[float | None]]] = {
    "25hz": {
        ("sensor", "anisoinertia"): [-0.001, 0.009, -0.003],
        ("sensor", "cross_coupling"): [-0.011, 0.091, 0.081],
        ("sensor", "angular_acceleration_sensitivity"): [None, 0.001, 0.001],
        ("sensor", "torquer_asymmetry"): [0.065, 0.061, 0.035],
        ("system", "angular_acceleration_sensitivity"): [0.075, 0.003, 0.201],
        ("system", "undetected_coning"): [0.042, -0.115, 0.310],
        ("accel", "angular_acceleration_sensitivity"): [0.28, 0.40, -0.11],
        ("accel", "undetected_sculling"): [-15.5, 2.8, 8.1],
    },
    "50hz": {
        ("sensor", "anisoinertia"): [-0.001, 0.009, -0.003],
        ("sensor", "cross_coupling"): [-0.001, None, -0.001],
        ("sensor", "angular_acceleration_sensitivity"): [None, None, None],
        ("sensor", "torquer_asymmetry"): [0.074, 0.069, 0.013],
        ("system", "angular_acceleration_sensitivity"): [-0.067, 0.002, 0.168],
        ("system", "undetected_coning"): [None, None, None],
        ("accel", "angular_acceleration_sensitivity"): [0.33, 0.24, -0.11],
        ("accel", "undetected_sculling"): [-2.3, -3.0, 2.4],
    },
}
BLOCK_KEYS = {"sensor": "sensor_deg_hr", "system": "system_deg_hr", "accel": "system_accel_ug"}


def spectral(loop: str):
    env = environment.load_environment("ch46c")
    system = sy.load_system("sdg1", loop_override=loop)
    return env, system, sepp.predict_environment(system, env)  # as tdfg sepp: the peaks as lines


def comparison_rows(loop: str, pred: sepp.Prediction) -> list[list]:
    """[loop, block, mechanism, axis, report, tdfg, ratio] for every entry of the report's table."""
    u = pred.in_units()
    rows = []
    for (block, mech), values in REPORT[loop].items():
        ours = u[BLOCK_KEYS[block]].get(mech)
        for k, rep in enumerate(values):
            t = None if ours is None else float(ours[k])
            ratio = t / rep if (rep is not None and t is not None and rep != 0) else None
            rows.append([loop, block, mech, "xyz"[k], rep, t, ratio])
    return rows


def run(
    out: Path, rrd: Path | None = None, gyro_spec: str = "sdg1", quick: bool = False, progress=None, runner=None
) -> dict:
    rows: list[list] = []
    detail: dict = {}
    replay_source = None
    tables = []
    for loop in ("25hz", "50hz"):
        env, system, pred = spectral(loop)
        rows += [["report", *r] for r in comparison_rows(loop, pred)]
        u = pred.in_units()
        detail[loop] = {k: {m: v.tolist() for m, v in rows_.items()} for k, rows_ in u.items()}
        tables.append(pred.table(vehicle=env.description, gyro="SDG-1", principal_only=True))
        if quick and loop != "25hz":
            continue
        period = 0.06 if quick else 1.2
        real = sy.realise(
            env.accepting_band_loss(quick), period, 0, system
        )  # quick: a short smoke run, its loss reported
        lines = sy.totals(sy.predict_lines(system, real.motion()))
        res = sy.simulate_system(system, real, settle_s=0.05 if quick else None, progress=progress)
        sim = res.as_dict()
        for b, f in (
            ("sensor_drift", units.DEG_HR_PER_RAD_S),
            ("system_drift", units.DEG_HR_PER_RAD_S),
            ("system_accel", units.UG_PER_M_S2),
        ):
            for k in range(3):
                s_, l_ = float(sim[b][k] * f), float(lines[b][k] * f)
                rows.append(["multibody", loop, b, "total", "xyz"[k], l_, s_, s_ / l_ if l_ else None])
        detail[loop]["multibody"] = {
            "period_s": res.duration_s,
            "wall_s": res.wall_s,
            "faults": list(res.faults),
            "realised_fraction": environment.realised_fraction(env, real).tolist(),
        }
        if replay_source is None:
            replay_source = res.replay
    header = ["kind", "loop", "block", "mechanism", "axis", "reference", "tdfg", "ratio"]
    result = {"scenario": "helicopter", "gyro": "sdg1", "environment": "ch46c", "loops": detail}
    _common.write_outputs(out, "helicopter", result, header, rows, rrd, replay_source, quick=quick)

    def cell(v):
        return "—" if v is None else (v if isinstance(v, str) else f"{v:.4g}")

    result["table"] = (
        "\n\n".join(tables)
        + "\n\n(reference: the report's entry, or for multibody the line prediction; tdfg: prediction or simulation)\n"
        + report.table(header, [[cell(v) for v in r] for r in rows])
    )
    return result

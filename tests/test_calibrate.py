"""tdfg.calibrate: the SEPP rows as linear functionals of the CSD, and the semidefinite fit.

The map is checked against sepp.predict_system_errors on the ch46c preset's own grid (both loops); the fit by a
round trip (a table printed from a known environment on the support is reproduced within its
printed precision by the environment calibrate writes, read back through the CSV loader) and by a
table that is impossible by construction (a pseudo-coning z entry of the sign the model cannot
give: its least misfit is known in closed form and the certificate must name it)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tdfg import calibrate as cal
from tdfg import environment, sepp
from tdfg import system as system_mod


@pytest.mark.parametrize("loop", ["25hz", "50hz"])
def test_linear_map_reproduces_sepp_on_the_ch46c_grid(loop):
    env = environment.load_environment("ch46c")
    sysd = system_mod.load_system("sdg1", loop_override=loop)
    grid = env.grid_rad_s()
    spectra = env.csd_hz(grid / (2 * math.pi)) / (2 * math.pi)
    pred = sepp.predict_system_errors(sysd, env.spectrum(), lines=False)  # the linear (Gaussian) map
    vals = cal.apply_map(cal.grid_map(sysd, grid), spectra)
    checked = 0
    for block, rows in (
        ("sensor", pred.sensor_drift_rad_s),
        ("system", pred.system_drift_rad_s),
        ("accel", pred.system_accel_m_s2),
    ):
        block_scale = max(float(np.max(np.abs(v))) for v in rows.values())
        for mech, v in rows.items():
            if mech == "spin_load":  # needs a mean rate: zero here, and not a functional of S
                assert not np.any(v)
                continue
            scale = max(float(np.max(np.abs(v))), 1e-6 * block_scale)
            for ax in range(3):
                ref = v[ax]  # the asymmetry rows signed as sepp gives them
                assert vals[(block, mech, ax)] == pytest.approx(ref, abs=1e-12 * scale), (block, mech, ax)
                checked += 1
    assert checked >= 45


def _known_environment(sup: cal.Support, seed: int) -> np.ndarray:
    """Random PSD node CSDs at helicopter-like levels (rates ~0.01 rad/s, forces ~1 m/s^2)."""
    rng = np.random.default_rng(seed)
    w = sup.widths_hz()
    d = np.array([0.01] * 3 + [1.0] * 3)
    x = np.zeros((len(sup.nodes_hz), 6, 6), complex)
    for n in np.nonzero(sup.free)[0]:
        a = (rng.standard_normal((6, 3)) + 1j * rng.standard_normal((6, 3))) / math.sqrt(6)
        x[n] = (d[:, None] * a) @ np.conj(d[:, None] * a).T / w[n] / len(sup.nodes_hz)
    return x


def test_round_trip_of_a_table_printed_from_a_known_environment(tmp_path):
    pytest.importorskip("cvxpy")
    sysd = system_mod.load_system("sdg1", loop_override="25hz")
    sup = cal.support((4.4, 13.2, 26.4), (2.0, 60.0, 6))
    truth = _known_environment(sup, 3)
    nm = cal.node_map(sysd, sup)
    table = cal.table_of(cal.evaluate(nm, truth), cal.load_table("report_5_2_2"), "known")
    assert sum(e.value is not None for e in table.entries) >= 18  # mostly printed numbers, few dashes
    res = cal.calibrate([cal.Problem(table, sysd)], sup)
    assert res.feasible and res.misfit < 1e-6
    # the written file, read back as any environment is, and predicted as `tdfg sepp` does
    path = cal.write_environment(tmp_path / "fit.csv", res, "round trip")
    env = environment.load_environment(str(path))
    pred = sepp.predict_system_errors(sysd, env.spectrum())
    rows = {"sensor": pred.sensor_drift_rad_s, "system": pred.system_drift_rad_s, "accel": pred.system_accel_m_s2}
    for e in table.entries:
        if e.key in [k.split(".") for k in res.structural]:
            continue
        if f"{e.block}.{e.mechanism}.{'xyz'[e.axis]}" in res.structural:
            continue
        v = rows[e.block][e.mechanism][e.axis] * cal.BLOCK_SCALE[e.block]
        target = 0.0 if e.value is None else e.value
        if e.mechanism == cal.ASYMMETRY:
            v, target = abs(v), abs(target)
        assert abs(v - target) <= e.tolerance * (1 + 1e-5), (e.label, v, target, e.tolerance)


def test_a_table_impossible_by_construction_is_refused_with_its_resisting_entry():
    """The pseudo-coning z row of the project's mounting is -(I/H_c) <w_x^2 + w_y^2> at low
    frequency and <= 0 at every frequency of the support: a printed +0.201 cannot be met, the best
    environment gives 0, and the least misfit is (0.201 - 0.0005) / 0.201 exactly."""
    pytest.importorskip("cvxpy")
    sysd = system_mod.load_system("sdg1", loop_override="25hz")
    sup = cal.support((4.4, 13.2, 26.4, 52.8), (2.0, 100.0, 8))
    table = cal.table_from_dict(
        {
            "system": {"angular_acceleration_sensitivity": ["-", "-", "0.201"]},
            "sensor": {"anisoinertia": ["-", "0.009", "-"]},
        }
    )
    res = cal.calibrate([cal.Problem(table, sysd)], sup, hard=())
    assert not res.feasible
    assert res.misfit == pytest.approx((0.201 - 0.0005) / 0.201, rel=1e-5)
    assert res.resisting[0][0] == "system.angular_acceleration_sensitivity.z" and res.resisting[0][1] > 0.99
    # and the same entry with the model's sign is met
    ok = cal.table_from_dict({"system": {"angular_acceleration_sensitivity": ["-", "-", "-0.201"]}})
    assert cal.calibrate([cal.Problem(ok, sysd)], sup, hard=()).feasible


def test_table_refusals_name_the_key(tmp_path):
    with pytest.raises(cal.CalibrateError, match=r"sensor\.coning: unknown mechanism"):
        cal.table_from_dict({"sensor": {"coning": ["1", "2", "3"]}})
    with pytest.raises(cal.CalibrateError, match=r"system\.undetected_coning\[1\]"):
        cal.table_from_dict({"system": {"undetected_coning": ["0.1", "x", "0.2"]}})
    with pytest.raises(cal.CalibrateError, match=r"precision"):
        cal.table_from_dict({"system": {"undetected_coning": [0.1, 0.2, 0.3]}})
    p = tmp_path / "t.csv"
    p.write_text("block,mechanism,axis,value\nsensor,anisoinertia,w,0.1\n")
    with pytest.raises(cal.CalibrateError, match="axis must be x, y or z"):
        cal.load_table(str(p))
    p.write_text("block,mechanism,axis,value\nsensor,anisoinertia,x,0.010\nsystem,undetected_coning,z,—\n")
    t = cal.load_table(str(p))
    assert t.entries[0].tolerance == pytest.approx(0.0005) and t.entries[1].value is None


def test_printed_digits_give_the_precision():
    t = cal.load_table("report_5_2_2")
    assert t.get("accel", "undetected_sculling", 0).tolerance == pytest.approx(0.05)
    assert t.get("system", "undetected_coning", 2).tolerance == pytest.approx(0.0005)  # "0.310"
    assert t.get("sensor", "angular_acceleration_sensitivity", 0).value is None


def test_cli_calibrate_refuses_bad_options(capsys):
    from tdfg.cli import main

    assert main(["calibrate", "report_5_2_2", "--broadband", "1:2"]) == 2
    assert "--broadband" in capsys.readouterr().err
    assert main(["calibrate", "nosuch.toml"]) == 2
    assert "nosuch.toml" in capsys.readouterr().err


def test_the_ch46c_table_preset_reproduces_table_5_2_2_with_its_system():
    """The shipped fit (docs/ch46c_table_fit.py) with sdg1_table: every printed entry of Table
    5.2-2 within half its printed precision, as `tdfg sepp --env ch46c_table --system sdg1_table`
    computes it, and every unprinted sensor row (misalignment, ...) within 0.001 deg/hr, the report's
    text's bound; with the project's own system (sdg1) it is not."""
    env = environment.load_environment("ch46c_table")
    table = cal.load_table("report_5_2_2")
    worst = {}
    for name in ("sdg1_table", "sdg1"):
        pred = sepp.predict_system_errors(system_mod.load_system(name), env.spectrum(), lines=False)
        rows = {"sensor": pred.sensor_drift_rad_s, "system": pred.system_drift_rad_s, "accel": pred.system_accel_m_s2}
        excess = []
        for e in table.entries:
            if e.block == "sensor" and e.mechanism == "angular_acceleration_sensitivity":
                continue  # structurally zero in a stationary environment (docs/system.md, C-5)
            v = rows[e.block][e.mechanism][e.axis] * cal.BLOCK_SCALE[e.block]
            target = 0.0 if e.value is None else e.value
            if e.mechanism == cal.ASYMMETRY:
                v, target = abs(v), abs(target)
            excess.append(abs(v - target) / e.tolerance)
        worst[name] = max(excess)
        if name == "sdg1_table":  # the report's text: no other sensor mechanism above 0.001 deg/hr
            others = [m for m in rows["sensor"] if m not in {"anisoinertia", "cross_coupling", cal.ASYMMETRY}]
            text_bound = max(abs(rows["sensor"][m][ax]) * cal.BLOCK_SCALE["sensor"] for m in others for ax in range(3))
    assert worst["sdg1_table"] <= 0.5 * (1 + 1e-3), worst  # to the solver's accuracy
    assert text_bound <= 0.001 * (1 + 1e-3), text_bound
    assert worst["sdg1"] > 10, worst


def test_table_5_2_2_in_the_project_s_mounting_is_infeasible_and_pseudo_coning_z_resists():
    """docs/system.md C-5: the printed table, the 25 Hz loop, sdg1's mounting, the project's
    asymmetry convention, the 22 harmonics of 4.4 Hz with 30 floor nodes to 100 Hz: least misfit 1.210
    (stage 1 alone, objective `misfit`: C-5's figure is the same with the `power` objective, whose
    stage 2 moves neither the misfit nor its certificate)."""
    pytest.importorskip("cvxpy")
    sysd = system_mod.load_system("sdg1", loop_override="25hz")
    sup = cal.support(tuple(4.4 * k for k in range(1, 23)), (0.2, 100.0, 30))
    res = cal.calibrate([cal.Problem(cal.load_table("report_5_2_2"), sysd)], sup, objective="misfit")
    assert res.objective_value == res.misfit
    assert not res.feasible
    assert res.misfit == pytest.approx(1.210, abs=0.002)
    assert res.resisting[0][0] == "system.angular_acceleration_sensitivity.z" and res.resisting[0][1] > 0.9
    assert res.structural == ["sensor.angular_acceleration_sensitivity.y", "sensor.angular_acceleration_sensitivity.z"]

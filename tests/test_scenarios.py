"""Every scenario: a short smoke run that fails on any MuJoCo warning or NaN, and its replay."""

import json
import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from tdfg import cli, replay, scenarios
from tdfg import model as model_mod
from tdfg.sim import Simulation, SimulationError

EXPECTED_ENTITIES = {
    "/case_frame/rotor",
    "/case_frame/gimbal0",
    "/case_frame/gimbal0/hinge_axes",
    "/case_frame/shaft",
    "/case_frame/case",
    "/shaft_frame/rotor",
    "/shaft_frame/gimbal0",
    "/shaft_frame/gimbal0/hinge_axes",
    "/note",
    "/signals/tilt/x_mrad",
    "/signals/tilt/y_mrad",
    "/signals/gimbal/summary/gimbal0_deflection_mrad",
    "/signals/gimbal/each/gimbal0_inner_mrad",
    "/signals/torque/Mx_uNm",
    "/signals/rate/x_indicated_mrad_s",
    "/signals/rate/x_true_mrad_s",
    "/signals/drift/x_deg_hr",
    "/signals/spin/deviation_mrad_s",
}
VARIANT_REPLAYS = {"gimbal_count": 6, "bandwidth": 2}  # scenarios that record every variant, a file each


def check_replay(rrd, verified: bool = False) -> list[tuple[str, str]]:
    """What every replay must be: loadable by the real tool (unless `verified` already, several
    files in one call of it), and in every recording the expected entities and, for every gimbal,
    its bodies and hinge axes in both 3D views."""
    if not verified:
        ok, said = replay.verify(rrd)
        assert ok, said
    recs = replay.recordings(rrd)
    assert recs and all(name.startswith("tdfg ") for _, name in recs), recs
    assert len({rid for rid, _ in recs}) == len(recs)
    for _, name in recs:
        entities, timelines = replay.contents(rrd, recording=name)
        assert EXPECTED_ENTITIES <= entities, EXPECTED_ENTITIES - entities
        assert "time" in timelines
        gimbals = {e for e in entities if re.fullmatch(r"/case_frame/gimbal\d+", e)}
        for g in gimbals:
            i = g.removeprefix("/case_frame/gimbal")
            for view in replay.VIEWS:
                for part in ("", "/capsules", "/boxes", "/hinge_axes"):
                    assert f"/{view}/gimbal{i}{part}" in entities, (name, view, i, part)
            assert f"/signals/gimbal/each/gimbal{i}_outer_mrad" in entities
    return recs


def _finite(x):
    if isinstance(x, dict):
        return all(_finite(v) for v in x.values())
    if isinstance(x, list):
        return all(_finite(v) for v in x)
    if isinstance(x, float):
        return math.isfinite(x)
    return True


@pytest.mark.parametrize("name", scenarios.NAMES)
def test_scenario_smoke(name, tmp_path):
    module = scenarios.load(name)
    rrd = tmp_path / f"{name}.rrd"
    result = module.run(tmp_path, rrd=rrd, quick=True, progress=False)
    data = json.loads((tmp_path / f"{name}.json").read_text())
    assert data["rows"] and _finite(data["rows"])
    assert (tmp_path / f"{name}.csv").read_text().count("\n") == len(data["rows"]) + 1
    assert result["table"]
    files = [Path(p) for p in result["replay_files"]]
    assert files[0] == rrd and len(files) == VARIANT_REPLAYS.get(name, 1)
    assert sorted(tmp_path.glob("*.rrd")) == sorted(files)
    ok, said = replay.verify(*files)  # the real tool, every file in one call
    assert ok and f"{len(files)} file" in said, said
    ids, counts = set(), []
    for f in files:
        ((rid, title),) = check_replay(f, verified=True)  # one recording per file
        assert title.startswith(f"tdfg scenario {name} sdg1") and "quick" in title
        ids.add(rid)
        counts.append(sum(bool(re.fullmatch(r"/case_frame/gimbal\d+", e)) for e in replay.contents(f)[0]))
    assert len(ids) == len(files)  # every variant its own recording
    if name == "gimbal_count":
        assert counts == [1, 2, 2, 3, 3, 4]
    HEADLINES.get(name, lambda rows: None)(data["rows"])


def _gimbal_count_headline(rows):
    """One gimbal's 2N wobble at the linear shaft-frame prediction (the fit resolves it to 1e-6 here);
    two and three gimbals at cancelling spacings at least 40 dB below it."""
    one = rows[0]
    assert one["gimbals"] == 1 and one["wobble_2N_sim"] == pytest.approx(one["wobble_2N_linear"], rel=1e-4)
    for r in rows[1:]:
        if r["wobble_2N_linear"] < 1e-9:
            assert r["wobble_2N_sim_dB"] < one["wobble_2N_sim_dB"] - 40.0, r


def _coning_headline(rows):
    """Indicated coning = |G_c|^2 x the true coning; tolerance: 1 % of the undetected part, the
    first-order loop model's validity at this setting (measured 0.4 %)."""
    for r in rows:
        assert r["indicated_coning_sim_rad_s"] == pytest.approx(
            r["indicated_coning_analytic_rad_s"], abs=0.01 * r["undetected_analytic_rad_s"]
        )


HEADLINES = {"gimbal_count": _gimbal_count_headline, "coning": _coning_headline}


def test_verify_of_several_files_fails_on_any_bad_one(tmp_path):
    """replay.verify with several files (the smoke's one call) fails when one of them is no .rrd,
    and names it; one good file alone passes."""
    good = tmp_path / "good.rrd"
    assert cli.main(["run", "--rate", "0.1", "0", "0", "--duration", "0.002", "--settle", "0", "--rrd", str(good)]) == 0
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"not a recording" * 10)
    ok, said = replay.verify(good)
    assert ok and "1 file" in said, said
    ok, said = replay.verify(good, bad, good)
    assert not ok and "bad.rrd" in said, said


def test_mujoco_warning_stops_a_run(sdg1):
    sim = Simulation(sdg1)
    sim.reset()
    sim.data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 1
    with pytest.raises(SimulationError, match="BADQACC"):
        sim.record_tilt(1e-4)


def test_scenario_cli_lists_and_refuses_unknown(capsys):
    assert cli.main(["scenario", "--list"]) == 0
    listed = capsys.readouterr().out
    assert all(n in listed for n in scenarios.NAMES)
    assert cli.main(["scenario", "no_such"]) == 2
    assert "known: tuning_sweep" in capsys.readouterr().err


def test_run_cli_json_and_replay(tmp_path, capsys):
    rrd = tmp_path / "run.rrd"
    assert (
        cli.main(
            ["run", "--rate", "0.1", "0", "0", "--duration", "0.02", "--settle", "0.02", "--json", "--rrd", str(rrd)]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert len(out["drift_deg_per_hr"]) == 2 and len(out["scale_factor_error"]) == 2
    ((rid, name),) = check_replay(rrd)
    assert name.startswith("tdfg run sdg1 3g 25hz, constant rate")
    # the same command again: another recording, so that the two open side by side
    again = tmp_path / "again.rrd"
    args = ["run", "--rate", "0.1", "0", "0", "--duration", "0.02", "--settle", "0.02", "--rrd", str(again)]
    assert cli.main(args) == 0
    ((rid2, name2),) = replay.recordings(again)
    assert rid2 != rid and name2 == name


def test_flexure_marks_sit_on_the_hinge_axes(sdg1):
    """The display marks of every gimbal's flexures lie on its hinge axes (inner: the gimbal's
    joint; outer: the rotor side's joint, seen from the gimbal), at the ring's radius."""
    m = model_mod.build_model(sdg1.with_gimbal_count(4))
    for i in range(4):
        inner, outer = m.joint(f"gimbal{i}_inner"), m.joint(f"gimbal{i}_outer")
        seg = int(m.jnt_bodyid[outer.id])
        a_out = np.zeros(3)
        mujoco.mju_rotVecQuat(a_out, m.jnt_axis[outer.id], m.body_quat[seg])
        r = model_mod.ring_radius_m(i, 4)
        for side, sign in (("a", 1), ("b", -1)):
            assert np.allclose(m.geom(f"gimbal{i}_inner_flexure_{side}").pos, sign * r * m.jnt_axis[inner.id])
            assert np.allclose(m.geom(f"gimbal{i}_outer_flexure_{side}").pos, sign * r * a_out)


def test_tuning_sweep_headline_detuning_drift(sdg1):
    """The tuning sweep's headline: at 1.1 x the tuned speed under 0.1 rad/s about x, the cross-axis
    drift K theta of the detuned spring, simulated vs its closed form (measured 9.68 vs 9.69 deg/hr);
    tolerance 1 % plus three standard errors of the run's drift over five segments."""
    import numpy as np

    from tdfg import loop as loop_mod
    from tdfg.closedloop import ClosedLoop
    from tdfg.motion import ConstantRate
    from tdfg.scenarios import tuning_sweep

    loop = loop_mod.loop_preset("25hz", sdg1)
    n = 1.1 * sdg1.motor.spin_rate_rad_s
    res = ClosedLoop(sdg1, loop).run(
        ConstantRate((tuning_sweep.RATE_RAD_S, 0.0, 0.0)), duration_s=0.05, spin_rate_rad_s=n, record=True
    )
    a = res.arrays()
    keep = a["time_s"] > res.settle_s + 1e-12
    err = (a["indicated_increment_rad"][keep, 1] - a["true_increment_rad"][keep, 1]) / 1e-3
    seg = np.array([x.mean() for x in np.array_split(err, 5)])
    se = seg.std(ddof=1) / np.sqrt(5)
    _, dy = tuning_sweep.detuning_drift_rad_s(sdg1, loop, n, tuning_sweep.RATE_RAD_S)
    assert res.stats.mean_drift_rad_s[1] == pytest.approx(dy, rel=0.01, abs=3 * se)


def test_bandwidth_headline_gain_at_12hz(sdg1):
    """The bandwidth scenario's headline: the 25 Hz loop's gain and phase at 12 Hz (x) under the
    scenario's vibration, simulated vs the analytic sampled closed loop (measured 0.8916 vs 0.8915
    over the scenario's 0.5 s, whole periods of both 12 Hz and 30 Hz: a 0.25 s window, 7.5 periods of the
    30 Hz line, leaks it into the 12 Hz phasor and reads 0.8798). Tolerance 1e-3 and 0.1 deg."""
    import numpy as np

    from tdfg import loop as loop_mod
    from tdfg import measure
    from tdfg.closedloop import ClosedLoop
    from tdfg.scenarios import bandwidth

    loop = loop_mod.loop_preset("25hz", sdg1)
    res = ClosedLoop(sdg1, loop, output_rate_hz=5000.0).run(bandwidth.vibration(), duration_s=0.5, record=True)
    a = res.arrays()
    t = a["time_s"] - 0.5 / 5000.0  # interval mid-points
    sel = t > res.settle_s
    w = 2 * math.pi * 12.0
    g_sim = measure.phasor(t[sel], a["indicated_rate_rad_s"][sel, 0], w) / measure.phasor(
        t[sel], a["true_rate_rad_s"][sel, 0], w
    )
    g_th = loop_mod.closed_loop_response(sdg1, loop, 12.0)[0, 0]
    assert abs(g_sim) == pytest.approx(abs(g_th), rel=1e-3), (abs(g_sim), abs(g_th))
    assert abs(math.degrees(np.angle(g_sim / g_th))) < 0.1, (np.angle(g_sim, deg=True), np.angle(g_th, deg=True))

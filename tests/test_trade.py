"""The loop family, the spectral trade and its multibody points (docs/trade.md)."""

import json
import math
import pickle

import numpy as np
import pytest

from tdfg import cli, loopfamily, sepp, trade
from tdfg import loop as loop_mod


@pytest.mark.parametrize("name", ["25hz", "50hz"])
def test_family_reproduces_the_presets(sdg1, name):
    p = loop_mod.preset(name, sdg1)
    m = loopfamily.member(loop_mod.PRESET_BANDWIDTH_HZ[name], sdg1)
    for key in ("fd_num", "fd_den", "fc_num", "fc_den", "sample_rate_hz", "delay_samples"):
        assert getattr(m, key) == getattr(p, key), key
    for f in (1.0, 13.2, 60.0, 300.0):
        a = loop_mod.closed_loop_response(sdg1, m, f)
        b = loop_mod.closed_loop_response(sdg1, p, f)
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b))


def test_family_is_damped_across_its_range_and_refuses_outside(sdg1):
    lo, hi = loopfamily.BANDWIDTH_RANGE_HZ
    for bw in np.geomspace(lo, hi, 9):
        m = loopfamily.member(float(bw), sdg1)
        assert loopfamily.least_damping_ratio(sdg1, m) >= 0.05
    for bad in (lo * 0.9, hi * 1.1, math.nan):
        with pytest.raises(loopfamily.LoopFamilyError, match="bandwidth_hz"):
            loopfamily.member(bad, sdg1)
    with pytest.raises(loopfamily.LoopFamilyError, match="damping_gain"):
        loopfamily.member(25.0, sdg1, damping_gain=0.5)
    with pytest.raises(loopfamily.LoopFamilyError, match="bandwidth_hz = 150"):
        loopfamily.member(150.0, sdg1, damping_gain=8.0)  # in the box, but its poles are not damped
    # the design bandwidth is not the -3 dB bandwidth: the damping path turns the precession pole
    assert loopfamily.closed_loop_bandwidth_hz(sdg1, loopfamily.member(25.0, sdg1)) == pytest.approx(20.53, abs=0.02)
    assert loopfamily.closed_loop_bandwidth_hz(sdg1, loopfamily.member(50.0, sdg1)) == pytest.approx(28.22, abs=0.02)


@pytest.mark.parametrize(
    "env_name, values",
    [("harmonic", {}), ("harmonic", {"bandwidth_hz": 80.0, "gimbals": 1, "spin_ratio": 1.03}), ("broadband", {})],
)
def test_fast_prediction_equals_sepp(sdg1, env_name, values):
    env = trade.load_environment(env_name)
    grid, spectra = trade.tabulate(env)
    g, loop = trade.build(sdg1, values)
    system = sepp.default_system(g, loop)
    ref = sepp.predict(system, env.density_rad_s, grid)
    fast = trade.fast_prediction(system, spectra, grid)
    att = trade.system_attitude(system, grid, spectra)
    for a, b in (
        (ref.sensor_drift_rad_s, fast.sensor_drift_rad_s),
        (ref.system_drift_rad_s, fast.system_drift_rad_s),
        (ref.system_drift_rad_s, att),
    ):
        assert set(a) == set(b)
        scale = max(np.max(np.abs(v)) for v in a.values())
        assert max(np.max(np.abs(a[k] - b[k])) for k in a) <= 1e-9 * scale


def test_total_adds_asymmetry_with_the_worst_sign():
    rows = {"cross_coupling": np.array([1.0, -2.0, 0.0]), "torquer_asymmetry": np.array([0.5, 0.5, -1.0])}
    tot, axes = trade.total(rows)
    assert np.allclose(axes, [1.5, 2.5, 1.0]) and tot == pytest.approx(math.sqrt(1.5**2 + 2.5**2 + 1.0))


def test_sweep_json_and_refusals(capsys):
    rc = cli.main(["trade", "--env", "harmonic", "--sweep", "bandwidth_hz=3:200:6:log", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert rc == 0 and len(data["points"]) == 6
    p = data["points"][0]
    assert set(p) >= {"values", "system_drift_deg_hr", "total_deg_hr"} and "bandwidth_hz" in p["values"]
    assert len(p["system_drift_deg_hr"]["undetected_coning"]) == 3
    assert data["optimum"]["values"]["bandwidth_hz"] in [q["values"]["bandwidth_hz"] for q in data["points"]]
    for args, word in (
        (["--sweep", "nope=1,2"], "nope"),
        (["--sweep", "bandwidth_hz=1:2:3:4:5"], "values"),
        (["--sweep", "bandwidth_hz=500"], "bandwidth_hz"),
        (["--set", "asymmetry=x"], "asymmetry"),
        (["--sweep", "a=1", "--sweep", "b=2", "--sweep", "c=3"], "--sweep"),
    ):
        assert cli.main(["trade", "--env", "harmonic", *args]) == 2
        assert word in capsys.readouterr().err


def test_two_parameter_sweep(sdg1):
    env = trade.load_environment("harmonic")
    res = trade.sweep(env, sdg1, {"bandwidth_hz": [10.0, 40.0], "asymmetry": [0.0, 1e-4]})
    assert len(res.points) == 4
    by = {(p["values"]["bandwidth_hz"], p["values"]["asymmetry"]): p for p in res.points}
    assert np.allclose(by[(10.0, 0.0)]["system_drift_deg_hr"]["torquer_asymmetry"], 0.0)
    assert by[(40.0, 1e-4)]["total_deg_hr"] > by[(40.0, 0.0)]["total_deg_hr"]


@pytest.mark.parametrize("name", ["harmonic", "broadband"])
def test_multibody_point_agrees_and_pickles(sdg1, name):
    """One gyro in one realisation (0.3 s, seed 2, 25 Hz loop) against the closed form for its lines:
    the largest axis difference relative to the larger prediction is 1.6 % (harmonic) and 1.4 %
    (broadband) at 2e-5 s (docs/error_model.md, "Misalignment"); 3 % leaves room for the products
    of mechanisms the first-order model leaves out. With the report's misalignment C - A the
    harmonic point is 6.6 % off."""
    env = trade.load_environment(name)
    res = trade.sweep(env, sdg1, {"bandwidth_hz": [25.0]})
    task = trade.multibody_tasks(res, sdg1, name, [0], seed=2, period_s=0.3)[0]
    assert pickle.loads(pickle.dumps(task)) == task
    out = trade.run_multibody(task)
    assert not out["faults"]
    assert max(out["relative_difference"]) < 0.03, out

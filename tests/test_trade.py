"""The loop family, the spectral trade and its multibody points (docs/trade.md)."""

import copy
import json
import math
import pickle

import numpy as np
import pytest

from tdfg import cli, environment, loopfamily, sepp, trade, tradesim
from tdfg import loop as loop_mod
from tdfg.units import DEG_HR_PER_RAD_S


@pytest.mark.parametrize("name", ["25hz", "50hz"])
def test_family_reproduces_the_presets(sdg1, name):
    p = loop_mod.loop_preset(name, sdg1)
    m = loopfamily.loop_family_member(loop_mod.PRESET_BANDWIDTH_HZ[name], sdg1)
    for key in ("fd_num", "fd_den", "fc_num", "fc_den", "sample_rate_hz", "delay_samples"):
        assert getattr(m, key) == getattr(p, key), key
    for f in (1.0, 13.2, 60.0, 300.0):
        a = loop_mod.closed_loop_response(sdg1, m, f)
        b = loop_mod.closed_loop_response(sdg1, p, f)
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b))


def test_family_is_damped_across_its_range_and_refuses_outside(sdg1):
    lo, hi = loopfamily.BANDWIDTH_RANGE_HZ
    for bw in np.geomspace(lo, hi, 9):
        loopfamily.loop_family_member(float(bw), sdg1)  # refuses a member whose poles are not damped (below)
    for bad in (lo * 0.9, hi * 1.1, math.nan):
        with pytest.raises(loopfamily.LoopFamilyError, match="bandwidth_hz"):
            loopfamily.loop_family_member(bad, sdg1)
    with pytest.raises(loopfamily.LoopFamilyError, match="damping_gain"):
        loopfamily.loop_family_member(25.0, sdg1, damping_gain=0.5)
    with pytest.raises(loopfamily.LoopFamilyError, match="bandwidth_hz = 150"):
        loopfamily.loop_family_member(150.0, sdg1, damping_gain=8.0)  # in the box, but its poles are not damped
    # the design bandwidth is not the -3 dB bandwidth: the damping path turns the precession pole
    assert loopfamily.closed_loop_bandwidth_hz(sdg1, loopfamily.loop_family_member(25.0, sdg1)) == pytest.approx(
        20.53, abs=0.02
    )
    assert loopfamily.closed_loop_bandwidth_hz(sdg1, loopfamily.loop_family_member(50.0, sdg1)) == pytest.approx(
        28.22, abs=0.02
    )


@pytest.mark.parametrize(
    "env_name, values",
    [("harmonic", {}), ("harmonic", {"bandwidth_hz": 80.0, "gimbals": 1, "spin_ratio": 1.03}), ("broadband", {})],
)
def test_shared_designs_transfer_once_and_the_trade_rows_are_the_system_level(sdg1, env_name, values):
    """sepp.vehicle_transfers transfers a design (gyro, loop) that both gyros share once: the
    system level equals that of the same system with each gyro's own copy of the design, on the
    report's mounting and on reversed ones; the trade's system rows are sepp.system_level's
    attitude rows. (The trade's sensor level is sepp.sensor_level itself, checked against the gyro
    model in case axes in tests/test_system_branches.py.)"""
    spectrum = environment.load_environment(env_name).spectrum()
    g, loop = trade.build(sdg1, values)
    system = sepp.default_system(g, loop)
    # and on the same gyros mounted reversed (case x on -y, on -z): the signs of the mounting
    reversed_ = sepp.System(
        (
            sepp.MountedGyro(g, loop, ((0.0, 1.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)), (0, 1)),
            sepp.MountedGyro(g, loop, ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0)), (2,)),
        ),
        system.computer,
    )
    for s in (system, reversed_):
        own = sepp.System(
            tuple(
                sepp.MountedGyro(copy.copy(m.gyro), copy.copy(m.loop), m.case_to_vehicle, m.supplies) for m in s.gyros
            ),
            s.computer,
        )
        ref, _ = sepp.system_level(own, spectrum)
        att, acc = sepp.system_level(s, spectrum, accel=False)
        assert set(ref) == set(att) and acc == {}
        scale = max(np.max(np.abs(v)) for v in ref.values())
        assert scale > 0
        assert max(np.max(np.abs(ref[k] - att[k])) for k in ref) <= 1e-12 * scale
        rows = trade.mechanisms(s, spectrum)
        for k, v in att.items():
            assert np.array_equal(rows[k if k in ("undetected_coning", "algorithm") else f"pseudo_coning_{k}"], v)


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
    feasible = [q for q in data["points"] if q["feasible"]]
    best = min(feasible, key=lambda q: q["total_deg_hr"])
    assert data["optimum"]["values"] == best["values"] and data["optimum"]["total_deg_hr"] == best["total_deg_hr"]
    assert data["optimum"]["feasible_points"] == len(feasible)
    for args, word in (
        (["--sweep", "nope=1,2"], "nope"),
        (["--sweep", "bandwidth_hz=1:2:3:4:5"], "values"),
        (["--sweep", "bandwidth_hz=500"], "bandwidth_hz"),
        (["--set", "asymmetry=x"], "asymmetry"),
        (["--sweep", "a=1", "--sweep", "b=2", "--sweep", "c=3"], "--sweep"),
    ):
        assert cli.main(["trade", "--env", "harmonic", *args]) == 2
        assert word in capsys.readouterr().err


def test_a_sweep_with_no_feasible_point_is_refused_once_by_the_library(sdg1, capsys):
    """No point holds the linear range at 50 rad/s: the table says so, and the multibody
    verification (library and CLI alike, before any run) refuses with the library's message."""
    env = environment.load_environment("harmonic")
    res = trade.trade_sweep(env, sdg1, {"bandwidth_hz": [10.0, 40.0]}, manoeuvre_rate_rad_s=50.0)
    assert res.optimum["values"] is None and "no feasible point" in trade.table(res)
    with pytest.raises(trade.TradeError, match="no point of the sweep is feasible"):
        tradesim.verify(res, sdg1, "harmonic")
    args = ["trade", "--env", "harmonic", "--sweep", "bandwidth_hz=10,40", "--manoeuvre-rate", "50", "--multibody"]
    assert cli.main([*args, "--no-cache"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "multibody: no point of the sweep is feasible" in err


def test_two_parameter_sweep(sdg1):
    """A bandwidth x asymmetry grid: the asymmetry changes its own row alone, in proportion, and
    each total is T-2 of its rows (|deterministic sum| + |asymmetry| per axis, then the norm)."""
    env = environment.load_environment("harmonic")
    res = trade.trade_sweep(env, sdg1, {"bandwidth_hz": [10.0, 40.0], "asymmetry": [0.0, 1e-4]})
    assert len(res.points) == 4
    by = {(p["values"]["bandwidth_hz"], p["values"]["asymmetry"]): p for p in res.points}
    for bw in (10.0, 40.0):
        zero, some = by[(bw, 0.0)]["system_drift_deg_hr"], by[(bw, 1e-4)]["system_drift_deg_hr"]
        assert np.all(np.asarray(zero["torquer_asymmetry"]) == 0.0) and np.any(np.asarray(some["torquer_asymmetry"]))
        for k in zero:
            if k != "torquer_asymmetry":
                assert zero[k] == some[k], k
    system = sepp.default_system(*trade.build(sdg1, {"bandwidth_hz": 40.0, "asymmetry": 50e-6}))
    half = trade.mechanisms(system, env.spectrum())
    want = 2 * half["torquer_asymmetry"] * DEG_HR_PER_RAD_S  # the drift is (a/2) <|M|> / H_c
    np.testing.assert_allclose(by[(40.0, 1e-4)]["system_drift_deg_hr"]["torquer_asymmetry"], want, rtol=1e-9)
    # the sweep reads the 60 Hz line as a line: <|M|> = (2/pi) A, sqrt(4/pi) times the Gaussian
    # sqrt(2/pi) sigma of the same variance (the environment is that line alone)
    gauss = trade.mechanisms(system, env.spectrum().without_lines())["torquer_asymmetry"]
    np.testing.assert_allclose(half["torquer_asymmetry"], math.sqrt(4 / math.pi) * gauss, rtol=1e-6)
    for p in res.points:
        rows = {k: np.asarray(v) for k, v in p["system_drift_deg_hr"].items()}
        det = sum(v for k, v in rows.items() if k != "torquer_asymmetry")
        assert p["total_deg_hr"] == pytest.approx(
            np.linalg.norm(np.abs(det) + np.abs(rows["torquer_asymmetry"])), rel=1e-12
        )


@pytest.mark.parametrize("name", ["harmonic", "broadband"])
def test_multibody_point_agrees_and_pickles(sdg1, name):
    """One gyro in one realisation (0.3 s, seed 2, 25 Hz loop) against the closed form for its lines:
    the largest axis difference relative to the larger prediction is 1.6 % (harmonic) and 1.4 %
    (broadband) at 2e-5 s (docs/error_model.md, "Misalignment"); 3 % leaves room for the products
    of mechanisms the first-order model leaves out. With the report's misalignment C - A the
    harmonic point is 6.6 % off."""
    env = environment.load_environment(name)
    res = trade.trade_sweep(env, sdg1, {"bandwidth_hz": [25.0]})
    task = tradesim.multibody_tasks(res, sdg1, name, [0], seed=2, period_s=0.3)[0]
    assert pickle.loads(pickle.dumps(task)) == task
    out = tradesim.run_multibody(task)
    assert not out["faults"]
    assert max(out["relative_difference"]) < 0.03, out


@pytest.mark.parametrize("offset_m", [2e-5, -2e-5])
def test_an_unbalanced_gyro_keeps_static_gravity_out_of_the_trade_rows(sdg1, offset_m):
    """The trade's rows are the motion-induced drift: the prediction minus the same system at rest
    (docs/trade.md, T-2). On a gyro whose rotor's centre of mass lies off its support (both
    signs), at rest the mass unbalance drifts by some hundred deg/hr (vehicle z, gravity's axis);
    in the rows it must not appear: rows = sensor_level(moving) - sensor_level(at rest) for every
    mechanism, and, the mass-unbalance torque being linear in the zero-mean vibration (4.2-3), the
    rows equal the balanced gyro's to 1e-5 (measured 2e-6: the offset's parallel-axis inertia
    m delta^2, 4e-6 of the rotor's transverse inertia, detunes it slightly), all but the torquer
    asymmetry's: its <|M|> is not linear in the held gravity torque mu (errormodel.torquer_asymmetry),
    and its motion-induced row, (a/2) (<|mu + M|> - |mu|) / H_c, is the balanced gyro's less the
    rest row (a/2) |mu| / H_c, to the folded Gaussian's mu^2 / (2 sigma^2) share of it (measured
    2.6 % of the rest row on z, 20 um; asked 10 %)."""
    env = environment.load_environment("harmonic")
    spectrum = env.spectrum()
    gyro = sdg1.replace(rotor={"com_offset_m": offset_m})
    res = trade.trade_sweep(env, gyro, {"bandwidth_hz": [25.0]}, spectrum=spectrum)
    system = sepp.default_system(*trade.build(gyro, {"bandwidth_hz": 25.0}))
    moving = sepp.sensor_level(system, spectrum)
    rest = sepp.sensor_level(system, spectrum.transformed(np.zeros((6, 6))))
    static = rest["mass_unbalance"][2] * DEG_HR_PER_RAD_S
    assert abs(static) > 50.0 and math.copysign(1.0, static) == -math.copysign(1.0, offset_m), static
    rows = res.points[0]["system_drift_deg_hr"]
    scale = max(np.max(np.abs(v)) for v in moving.values()) * DEG_HR_PER_RAD_S
    for k, v in moving.items():
        assert np.allclose(rows[k], (v - rest[k]) * DEG_HR_PER_RAD_S, rtol=0, atol=1e-9 * scale), k
    balanced = trade.trade_sweep(env, sdg1, {"bandwidth_hz": [25.0]}, spectrum=spectrum).points[0]
    for k, v in balanced["system_drift_deg_hr"].items():
        if k != trade.ASYMMETRY:
            assert np.allclose(rows[k], v, rtol=0, atol=1e-5 * max(balanced["axis_deg_hr"])), k
    at_rest = rest[trade.ASYMMETRY] * DEG_HR_PER_RAD_S
    assert abs(at_rest[2]) > 1e-3  # (a/2) |m dz g| / H_c on vehicle z: 2.8e-3 deg/hr
    diff = np.asarray(rows[trade.ASYMMETRY]) - (np.asarray(balanced["system_drift_deg_hr"][trade.ASYMMETRY]) - at_rest)
    assert np.all(np.abs(diff) <= 0.1 * np.max(np.abs(at_rest))), (diff, at_rest)
    assert max(res.points[0]["axis_deg_hr"]) < 1.0  # tenths of a deg/hr at most, not the static hundreds

"""What the identification commands refuse, each naming its option or entry, before the work starts:
`env estimate` (environments the reader would refuse, memory), `calibrate` (a support too large,
a table too long, an asymmetry of the sign the system cannot give, a solver that fails) and the CSD
reader (round-off in an auto-spectrum's imaginary part, stated in units of the entry)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tdfg import estimate as est_mod
from tdfg.cli import main


def _recording(tmp_path, dt_s: float, scale: float):
    rng = np.random.default_rng(0)
    n = 2048
    rec = est_mod.Recording(np.arange(n) * dt_s, scale * rng.standard_normal((n, 6)), 1 / dt_s)
    return est_mod.write_recording(tmp_path / "rec.csv", rec)


@pytest.mark.parametrize(
    "dt_s, scale, why",
    [(1e-3, 1e12, r"W_x rms 1.*e\+12 rad/s"), (1e-12, 1.0, "frequency_hz"), (1e6, 1.0, "frequency_hz")],
    ids=["1e12 rad/s", "1 THz sampling", "1 uHz sampling"],
)
@pytest.mark.parametrize("suffix", [".toml", ".csv"])
def test_env_estimate_refuses_what_the_reader_would_refuse_before_writing(tmp_path, capsys, dt_s, scale, why, suffix):
    p = _recording(tmp_path, dt_s, scale)
    out = tmp_path / f"est{suffix}"
    assert main(["env", "estimate", str(p), "-o", str(out), "--segment", "512"]) == 2
    err = capsys.readouterr().err
    assert "not written" in err and re.search(why, err), err
    assert not out.exists() and not (tmp_path / "est.floor.csv").exists()


def test_env_estimate_checks_its_memory_before_computing(tmp_path, capsys, monkeypatch):
    p = _recording(tmp_path, 1e-3, 1.0)
    monkeypatch.setenv("TDFG_MAX_MEMORY_GB", "1e-4")  # 100 kB; the estimate needs about 1 MB
    assert main(["env", "estimate", str(p), "-o", str(tmp_path / "e.toml"), "--segment", "512"]) == 2
    assert "GB" in capsys.readouterr().err and not (tmp_path / "e.toml").exists()
    # the estimate's figure bounds what it allocates (tracemalloc sees numpy's allocations):
    # measured 0.25 GB against its 0.52 GB for 300 000 samples in 16384-sample segments
    import tracemalloc

    rec = est_mod.read_recording(p)
    monkeypatch.delenv("TDFG_MAX_MEMORY_GB")
    tracemalloc.start()
    est_mod.estimate(rec, segment=512)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < est_mod.estimate_bytes(len(rec.time_s), 512) < 4 * peak + 5e5


def test_auto_spectrum_round_off_in_its_imaginary_part_is_taken_in_units_of_the_entry(tmp_path):
    from tdfg import environment

    head = "frequency_hz,S:W_x:W_x,S:W_y:W_y,S:W_z:W_z,S:f_x:f_x,S:f_y:f_y,S:f_z:f_z"
    ok = "\n".join(f"{f},1e-8-3e-20j,1e-8,1e-8,1,1,1" for f in (1.0, 2.0))
    (tmp_path / "ok.csv").write_text(head + "\n" + ok + "\n")
    env = environment.load_environment(str(tmp_path / "ok.csv"))
    assert env.table.csd[0, 0, 0] == 1e-8  # the -3e-20 (3e-12 of the entry) dropped
    bad = "\n".join(f"{f},1e-8-3e-16j,1e-8,1e-8,1,1,1" for f in (1.0, 2.0))  # 3e-8 of the entry
    (tmp_path / "bad.csv").write_text(head + "\n" + bad + "\n")
    with pytest.raises(environment.EnvError, match="W_x.*1e-09 of the entry"):
        environment.load_environment(str(tmp_path / "bad.csv"))


def test_calibrate_refuses_a_support_and_a_table_too_large_before_solving(tmp_path, capsys):
    assert main(["calibrate", "report_5_2_2", "--broadband", "0.2:100:1000000"]) == 2
    assert "broadband_hz: 1000000 nodes" in capsys.readouterr().err
    rows = "\n".join(f"sensor,cross_coupling,x,0.0{i % 10}" for i in range(200000))
    (tmp_path / "t.csv").write_text("block,mechanism,axis,value\n" + rows + "\n")
    assert main(["calibrate", str(tmp_path / "t.csv"), "--broadband", "1:50:4"]) == 2
    assert "more than 1000 rows" in capsys.readouterr().err
    twice = "block,mechanism,axis,value\nsensor,cross_coupling,x,0.01\nsensor,cross_coupling,x,0.02\n"
    (tmp_path / "twice.csv").write_text(twice)
    assert main(["calibrate", str(tmp_path / "twice.csv"), "--broadband", "1:50:4"]) == 2
    assert "sensor.cross_coupling.x is given twice" in capsys.readouterr().err
    assert main(["calibrate", "report_5_2_2", "--broadband", "1:50:4", "-o", str(tmp_path / "fit.txt")]) == 2
    assert "suffix" in capsys.readouterr().err
    assert main(["calibrate", "report_5_2_2", "--broadband", "1:50:4", "--tolerance-scale", "0"]) == 2
    assert "--tolerance-scale" in capsys.readouterr().err


@pytest.fixture(scope="module")
def small():
    from tdfg import calibrate as cal
    from tdfg import system as system_mod

    pytest.importorskip("cvxpy")
    return cal, system_mod.load_system("sdg1", loop_override="25hz"), cal.support((4.4, 13.2), (2.0, 60.0, 4))


def test_calibrate_an_asymmetry_of_the_sign_the_system_cannot_give_is_not_feasible(small):
    """-5.000 deg/hr on every axis: sdg1 gives x and z negative, y positive (sepp's signs); the y
    entry is named and the table is not feasible (before: "feasible" with model +4.9995)."""
    cal, sysd, sup = small
    cells = '["-5.000", "-5.000", "-5.000"]'
    table = cal.table_from_dict(__import__("tomllib").loads(f"name = 'neg'\n[sensor]\ntorquer_asymmetry = {cells}\n"))
    res = cal.calibrate([cal.Problem(table, sysd)], sup)
    assert not res.feasible and res.opposite_sign == ["sensor.torquer_asymmetry.y"]
    # the misfit counts the entry left out: its row at best 0, an excess of (5.000 - 0.0005) / 5.000
    # (it read 0.0000 over the other two, the trap of a figure that looks like a fit)
    assert res.misfit == pytest.approx(0.9999, abs=1e-12)
    fitted = {f["entry"]: f["model"] for f in res.fitted}
    for ax in "xz":
        assert fitted[f"sensor.torquer_asymmetry.{ax}"] == pytest.approx(
            -5.0, abs=6e-4
        )  # the printed sign, within its 0.0005
    assert "opposite sign" in cal.format_result(res) and "least misfit at least 0.9999" in cal.format_result(res)


def test_calibrate_a_failed_solver_is_retried_with_scs_then_refused_naming_entries(small, monkeypatch):
    from tdfg.calibrate import program

    cal, sysd, sup = small
    sup = cal.support((13.2,), None)  # one free node: SCS is slow on more (and on dashes: 2 s, here 0.1 s)
    table = cal.table_from_dict({"name": "t", "sensor": {"cross_coupling": ["0.010", "0.010", "0.010"]}})
    res = cal.calibrate([cal.Problem(table, sysd)], sup, solver="NOT_A_SOLVER")
    assert res.solver == "SCS" and res.feasible
    monkeypatch.setattr(program, "FALLBACK_SOLVER", "ALSO_NOT_A_SOLVER")
    with pytest.raises(cal.CalibrateError, match="no solver reached an answer.*sensor.cross_coupling.x"):
        cal.calibrate([cal.Problem(table, sysd)], sup, solver="NOT_A_SOLVER")


def test_calibrate_blames_the_held_entry_that_cannot_be_met(small):
    """An asymmetry entry of 500 000 deg/hr needs rates beyond the reader's 100 rad/s: the held
    entries cannot be met, and the blame goes to them alone (the others were free to miss)."""
    import tomllib
    from importlib import resources

    cal, sysd, sup = small
    t = tomllib.loads(resources.files("tdfg.presets").joinpath("table_report_5_2_2.toml").read_text())
    t["sensor"]["torquer_asymmetry"] = ["0.065", "500000.0", "0.035"]
    res = cal.calibrate([cal.Problem(cal.table_from_dict(t), sysd)], sup, objective="misfit")  # the blame is stage 1's
    assert not res.feasible and not res.hard_met
    assert res.resisting[0][0] == "sensor.torquer_asymmetry.y" and res.resisting[0][1] > 0.99
    assert all("torquer_asymmetry" in lab for lab, _ in res.resisting)
    assert max(res.levels["rate_rms_rad_s"]) <= 100.0 * (1 + 1e-6)  # the reader's own limit, held


def test_calibrate_a_held_out_table_to_its_printed_digits_with_half_the_tolerance(small):
    """docs/system.md C-4: a table printed at Table 5.2-2's precision from a random environment on
    3 lines and 6 floor nodes (seed 7): at the full tolerance 4 of its 19 printed entries round to
    their digits (the least-power fit sits on the bands' edges), at --tolerance-scale 0.5 all 19."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    from test_calibrate import _known_environment

    cal, sysd, _ = small
    sup = cal.support((4.4, 13.2, 26.4), (2.0, 60.0, 6))
    table = cal.table_of(
        cal.evaluate(cal.node_map(sysd, sup), _known_environment(sup, 7)), cal.load_table("report_5_2_2")
    )
    printed = {e.label: e for e in table.entries if e.value is not None}
    counts = []
    for f in (1.0, 0.5):
        res = cal.calibrate([cal.Problem(table.tightened(f), sysd)], sup)
        assert res.feasible
        fits = [(printed[x["entry"]], x["model"]) for x in res.fitted if x["entry"] in printed]
        counts.append(sum(abs(round(v / (2 * e.tolerance)) * 2 * e.tolerance - e.value) < 1e-9 for e, v in fits))
    assert counts == [4, 19] and len(fits) == 19


def test_calibrate_a_level_bound_of_the_user_s_names_the_entry_that_needs_more(tmp_path, capsys):
    """Table 5.2-2 with undetected sculling x at -500 ug: feasible within the reader's limits (at
    about 2 g rms, no vehicle's cabin), not within --max-force-rms 0.5 g, and the entry that needs
    the force resists most. The options' units, against factors written here: deg/s -> rad/s
    pi/180, g -> m/s^2 9.80665."""
    pytest.importorskip("cvxpy")
    from importlib import resources

    from tdfg.calibrate import cli as cal_cli
    from tdfg.cli import build_parser

    text = resources.files("tdfg.presets").joinpath("table_report_5_2_2.toml").read_text()
    (tmp_path / "t.toml").write_text(text.replace('undetected_sculling = ["-15.5"', 'undetected_sculling = ["-500.0"'))
    argv = ["calibrate", str(tmp_path / "t.toml"), "--system", "sdg1_table", "--asymmetry-factor", "0.3:4"]
    argv += ["--rotor-hz", "4.4", "--harmonics", "1,3", "--broadband", "2:60:4", "--objective", "misfit", "--json"]
    assert main([*argv, "--max-force-rms", "0.5"]) == 0
    res = __import__("json").loads(capsys.readouterr().out)
    assert not res["feasible"] and res["resisting"][0]["entry"] == "accel.undetected_sculling.x"
    assert res["resisting"][0]["weight"] > 0.8
    args = build_parser(argv).parse_args([*argv, "--max-rate-rms", "2", "--max-force-rms", "0.5"])
    assert cal_cli._max_rms(args) == pytest.approx((2 * 0.017453292519943295, 0.5 * 9.80665), rel=1e-15)
    for bad in (["--max-force-rms", "0"], ["--max-rate-rms", "nan"]):
        assert main([*argv, *bad]) == 2
        assert bad[0] in capsys.readouterr().err

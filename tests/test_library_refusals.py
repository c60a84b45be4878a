"""Every check the command line makes is the library's: the functions it calls refuse the same input
with a TdfgError naming the key, when called directly (no command line in between)."""

from __future__ import annotations

import argparse
import math

import pytest

from tdfg import cli, cli_parser, crosscheck, gyro, model, motion, replay, report, runner, tuning
from tdfg.errors import TdfgError


@pytest.mark.parametrize("only", ["typo", "", "Anisoinertia", "anisoinertia "])
def test_cross_check_refuses_an_unknown_mechanism(only):
    with pytest.raises(crosscheck.CrossCheckError) as exc:
        crosscheck.cross_check(only=only)  # refused before any run: nothing is simulated
    text = str(exc.value)
    assert text.startswith("only:") and repr(only) in text
    for name in ("anisoinertia", "cross_coupling", "misalignment", "torquer_asymmetry"):
        assert name in text


def test_cross_check_selects_a_known_mechanism():
    assert [c.mechanism for c in crosscheck.checks("detuning")] == ["detuning"]
    assert len(crosscheck.checks(None)) == len(crosscheck.CHECKS)


@pytest.mark.parametrize("timestep_s", [0.0, -1e-5, math.nan, math.inf])
def test_cross_check_refuses_a_bad_time_step(timestep_s):
    with pytest.raises(crosscheck.CrossCheckError, match="timestep_s"):
        crosscheck.cross_check(only="detuning", timestep_s=timestep_s)


def test_checks_take_keywords_only():
    c = crosscheck.CHECKS[0]
    with pytest.raises(TypeError):
        crosscheck.Check(c.mechanism, c.axis, c.excitation, c.levels, c.exponent, c.setup)  # type: ignore[misc]


@pytest.mark.parametrize("factor", [0.0, -2.0, math.nan, math.inf])
def test_replay_refuses_a_bad_exaggeration_before_writing(tmp_path, factor):
    with pytest.raises(replay.ReplayError, match="exaggeration"):
        replay.check_exaggeration(factor)
    with pytest.raises(replay.ReplayError, match="exaggeration"):
        replay.write_rrd(tmp_path / "r.rrd", None, {}, exaggeration=factor)  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("key", ["pose_rate_hz", "series_rate_hz"])
@pytest.mark.parametrize("rate", [0.0, math.nan, -1.0])
def test_replay_refuses_a_bad_rate(tmp_path, key, rate):
    with pytest.raises(replay.ReplayError, match=key):
        replay.write_rrd(tmp_path / "r.rrd", None, {}, exaggeration=1.0, **{key: rate})  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


def test_mjcf_refuses_a_file_for_its_folder(tmp_path):
    target = tmp_path / "afile"
    target.write_text("keep me")
    with pytest.raises(TdfgError, match="directory"):
        model.write_mjcf(target, gyro.load_gyro("sdg1"))
    assert target.read_text() == "keep me"


def test_mjcf_writes_nothing_when_one_file_cannot_be_written(tmp_path):
    (tmp_path / "scene.xml").mkdir()  # a folder where a model file goes
    with pytest.raises(TdfgError, match="scene.xml"):
        model.write_mjcf(tmp_path, gyro.load_gyro("sdg1"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.xml"]


@pytest.mark.parametrize("count", [0, -1, gyro.MAX_GIMBALS + 1])
def test_gimbal_count_is_refused_by_the_gyro(count):
    with pytest.raises(gyro.GyroError, match="gimbal.count"):
        gyro.load_gyro("sdg1").with_gimbal_count(count)


def test_a_second_coning_is_refused_by_the_motion():
    with pytest.raises(motion.MotionError, match="^motion:"):
        motion.Coning(0.01, 10.0) + motion.Coning(0.02, 10.0)


@pytest.mark.parametrize("duration_s", [math.nan, math.inf, 0.001])
def test_tune_sweep_refuses_a_bad_duration(duration_s):
    with pytest.raises(tuning.TuningError, match="duration_s"):
        tuning.tune_sweep(gyro.load_gyro("sdg1"), duration_s=duration_s)


@pytest.mark.parametrize(
    "kw, key",
    [({"jobs": 0}, "jobs"), ({"jobs": 2.5}, "jobs"), ({"jobs": True}, "jobs"), ({"cluster": "dask"}, "cluster")],
)
def test_runner_refuses_bad_settings(kw, key):
    with pytest.raises(runner.RunnerError, match=key):
        runner.Runner(**kw)


def test_runner_refuses_a_file_for_its_store(tmp_path):
    (tmp_path / "afile").write_text("")
    with pytest.raises(TdfgError, match="cache"):
        runner.Runner(cache=tmp_path / "afile")


def test_runner_task_refuses_a_local_function():
    with pytest.raises(runner.RunnerError, match="module-level"):
        runner.task(lambda: 1)


@pytest.mark.parametrize(
    "items, message",
    [
        (["a=1", "a=2"], "--set a: given twice"),
        (["a"], "--set: expected KEY=VALUE"),
        (["=1"], "--set: expected KEY=VALUE"),
        (["a="], "--set: expected KEY=VALUE"),
        (["a=x"], "--set a: expected a number"),
    ],
)
def test_key_values_refusals(items, message):
    with pytest.raises(cli.OptionError) as exc:
        cli._key_values(items, "--set", float)
    assert str(exc.value).startswith(message)


def test_key_values_name_the_parsers_own_refusal():
    from tdfg import trade

    with pytest.raises(cli.OptionError, match=r"^--sweep bandwidth_hz: values '3:2:x'"):
        cli._key_values(["bandwidth_hz=3:2:x"], "--sweep", trade.values_from_spec)
    assert cli._key_values([" a = 1 ", "b=2"], "--set", float) == {"a": 1.0, "b": 2.0}


def test_a_library_key_is_named_by_its_option_only_when_given():
    p = cli_parser.Parser()
    cli_parser.keyed(p, "--delay", "delay_samples", type=int, default=None)
    given, absent = p.parse_args(["--delay", "3"]), p.parse_args([])
    assert cli_parser.option_named("delay_samples: too long", given) == "--delay (delay_samples: too long)"
    assert cli_parser.option_named("delay_samples: too long", absent) == "delay_samples: too long"
    assert cli_parser.option_named("other: x", given) == "other: x"
    assert cli_parser.option_named("x", argparse.Namespace()) == "x"


def test_table_refuses_columns_that_do_not_match():
    with pytest.raises(ValueError, match="one entry per column"):
        report.table(["a", "b"], [[1, 2]], [".3f"])
    with pytest.raises(ValueError, match="one entry per column"):
        report.table(["a", "b"], [[1, 2]], align="<^")
    with pytest.raises(ValueError, match="one entry per row"):
        report.table(["a"], [[1], [2]], notes=["x"])


def test_table_layout():
    text = report.table(
        ["name", "value"],
        [["x", 1.5], ["long name", -2.25], ["z"]],
        ["", ".2f"],
        widths=[0, 8],
        align="<>",
        sep=" ",
        notes=["", "", "  (no value)"],
    )
    assert text.splitlines() == [
        "name         value",
        "x             1.50",
        "long name    -2.25",
        "z          (no value)",
    ]


def test_table_heading_rows_take_no_part_in_the_widths():
    text = report.table(["name", "x"], ["a heading longer than the table", ["a", 1.0]], ["", ".1f"], align="<>")
    assert text.splitlines() == ["name    x", "a heading longer than the table", "a     1.0"]


def test_table_markdown_form():
    rows = [["x", 1.5], "| a line as it is |", ["long name", "—"]]
    assert report.table(["name", "value"], rows, ["", ".2f"], markdown=True).splitlines() == [
        "| name | value |",
        "|---|---|",
        "| x | 1.50 |",
        "| a line as it is |",
        "| long name | — |",
    ]
    assert report.table(["a", "b"], [[1, 2]], align="<>", markdown=True).splitlines()[1] == "|:---|---:|"
    for extra in ({"widths": [1, 1]}, {"sep": " "}, {"notes": [""]}):
        with pytest.raises(ValueError, match="Markdown form"):
            report.table(["a", "b"], [[1, 2]], markdown=True, **extra)


@pytest.mark.parametrize(
    "fn",
    [
        "angular_momentum_n_m_s",
        "scale_factor_n_m_s",
        "spring_rate_n_m_per_rad",
        "precession_rate_rad_s",
        "nutation_rate_rad_s",
        "shaft_frame_model",
        "tuning_determinant",
    ],
)
@pytest.mark.parametrize("spin", [math.nan, math.inf])
def test_theory_refuses_a_non_finite_spin_rate(fn, spin):
    from tdfg import theory

    with pytest.raises(theory.TheoryError, match="spin_rate_rad_s"):
        getattr(theory, fn)(gyro.load_gyro("sdg1"), spin)


def test_scenarios_refuse_an_unknown_name_and_tag():
    from tdfg import scenarios

    with pytest.raises(scenarios.ScenarioError, match="coning"):
        scenarios.load("conning")
    with pytest.raises(scenarios.ScenarioError, match="^tag: .*closed-loop"):
        scenarios.names("closed_loop")
    assert "coning" in scenarios.names("coning")


def test_a_cross_check_setup_takes_its_spectrum_with_its_grid():
    """A random-band run without its grid (or a grid without its density) would be predicted as a
    deterministic one: refused when the Setup is made."""
    import numpy as np

    from tdfg import crossrun
    from tdfg import gyro as gyro_mod
    from tdfg import loop as loop_mod
    from tdfg import motion as mo

    g = gyro_mod.load_gyro("sdg1")
    lp = loop_mod.loop_preset("25hz", g)
    m = mo.ConstantRate((0.0, 0.0, 0.0))
    with pytest.raises(crossrun.CrossCheckError, match="density and grid_rad_s go together"):
        crossrun.Setup(g, lp, m, density=lambda w: np.zeros((6, 6)))
    with pytest.raises(crossrun.CrossCheckError, match="density and grid_rad_s go together"):
        crossrun.Setup(g, lp, m, grid_rad_s=np.linspace(1.0, 2.0, 3))

"""Hostile and careless input: every refusal is exit 2 with one line naming the input, no traceback,
no file left behind and nothing written outside the target; faults and interrupts are reported.

The command line runs in-process (tdfg.cli.main) in a fresh folder per case. Hypothesis varies the
option strings and the gyro and loop files; the explicit cases are the ones a careful review found.
"""

import json
import math
import os
import threading
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tdfg import cli, files, replay
from tdfg.closedloop import ClosedLoop

PRESET = (Path(__file__).resolve().parents[1] / "tdfg" / "presets" / "sdg1.toml").read_text()
QUICK = ["--duration", "0.002", "--settle", "0"]


def call(argv, capsys):
    """(exit code, stdout, stderr) of one in-process command."""
    try:
        rc = cli.main([str(a) for a in argv])
    except SystemExit as exc:  # argparse's own exit (--help, usage errors)
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


def assert_refused(rc, err, names):
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tdfg: error:"), err
    assert "Traceback" not in err
    assert names.lower() in lines[0].lower(), (names, lines[0])


def listing(folder):
    return sorted(str(p.relative_to(folder)) for p in Path(folder).rglob("*"))


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir").mkdir()
    return tmp_path


def gyro_file(folder, **replace):
    text = PRESET
    for key, value in replace.items():
        lines = [f"{key} = {value}" if ln.split("=")[0].strip() == key else ln for ln in text.splitlines()]
        text = "\n".join(lines) + "\n"
    path = Path(folder) / "g.toml"
    path.write_text(text)
    return path


# ----------------------------------------------------------------------------- explicit cases

OPTION_CASES = [
    (["run", "--duration", "inf"], "duration_s"),
    (["run", "--duration", "1e300"], "steps"),
    (["run", "--settle", "nan", "--duration", "0.01"], "settle_s"),
    (["run", "--settle", "inf", "--duration", "0.01"], "settle_s"),
    (["run", "--settle", "1e300", "--duration", "0.01"], "steps"),
    (["run", "--timestep", "1e-9", "--duration", "0.01"], "steps"),
    (["run", "--timestep", "nan"], "timestep_s"),
    (["run", "--output-rate", "0", *QUICK], "output_rate_hz"),
    (["run", "--output-rate", "nan", *QUICK], "output_rate_hz"),
    (["run", "--sample-rate", "1e-300", *QUICK], "sample_rate_hz"),
    (["tune", "--duration", "0.004"], "duration_s"),
    (["tune", "--duration", "nan"], "duration_s"),
    (["tune", "--duration", "inf"], "duration_s"),
    (["tune", "--gimbals", "0"], "--gimbals"),
    (["run", "--sine", "x:1:10:nan", *QUICK], "phase_rad"),
    (["run", "--vibration", "x:1e-3:10:nan", *QUICK], "phase_rad"),
    (["run", "--sine", "q:1:10", *QUICK], "axis"),
    (["run", "--sine", "x:1", *QUICK], "--sine"),
    (["run", "--coning=", *QUICK], "--coning"),
    (["run", "--coning", "0.01:10", "--coning", "0.02:10", *QUICK], "--coning"),
    (["run", "--rrd", "", *QUICK], "output path"),
    (["run", "--rrd", "adir", *QUICK], "adir"),
    (["run", "--rrd", "afile/x.rrd", *QUICK], "afile"),
    (["run", "--rrd", "r.rrd", "--exaggeration", "0", *QUICK], "--exaggeration"),
    (["run", "--rrd", "r.rrd", "--exaggeration", "nan", *QUICK], "--exaggeration"),
    (["run", "--rrd", "r.rrd", "--exaggeration", "-3", *QUICK], "--exaggeration"),
    (["run", "--duration", "0.0001", "--settle", "0.01", "--json"], "output interval"),
    (["run", "--env", "nowhere", *QUICK], "nowhere"),
    (["run", "--env", "ch46c", "--period", "nan", *QUICK], "--period"),
    (["terms", "--out", "afile"], "afile"),
    (["env", "plot", "ch46c"], "-o"),
    (["env", "show", "nowhere"], "nowhere"),
    (["scenario", "no_such"], "no_such"),
    (["run", "--nonsense"], "--nonsense"),
    (["run", "--gyro", "missing.toml"], "missing.toml"),
    (["mjcf", "afile"], "afile"),
    (["sepp", "--period", "nan"], "--period"),
    (["sepp", "--system", "missing.toml"], "missing.toml"),
    (["sepp", "--asymmetry", "5"], "--asymmetry"),
    (["trade", "--sweep", "bogus=1"], "bogus"),
    (["trade", "--sweep", "bandwidth_hz=1e9"], "bandwidth_hz"),
    (["trade", "--sweep", "bandwidth_hz=abc"], "abc"),
    (["trade", "--manoeuvre-rate", "nan"], "--manoeuvre-rate"),
    (["trade", "--plot", "afile/x.png"], "afile"),
    (["terms", "--only", "nothing"], "--only"),
    (["terms", "--jobs", "0"], "jobs"),
    (["terms", "--cluster", "bogus"], "cluster"),
]


@pytest.mark.parametrize("argv, names", OPTION_CASES, ids=[" ".join(a)[:40] for a, _ in OPTION_CASES])
def test_bad_option_is_one_line(here, capsys, argv, names):
    before = listing(here)
    rc, _, err = call(argv, capsys)
    assert_refused(rc, err, names)
    assert listing(here) == before


def _pipe(path):
    os.mkfifo(path)
    return path


def test_outputs_replace_only_regular_files(here, capsys):
    """A FIFO, a symlink and a folder are never replaced, before any work."""
    targets = {"fifo": _pipe(here / "fifo"), "link": here / "link", "adir": here / "adir"}
    (here / "link").symlink_to(here / "afile")
    for name, target in targets.items():
        rc, _, err = call(["run", "--rrd", target, *QUICK], capsys)
        assert_refused(rc, err, name)
    assert (here / "link").is_symlink() and (here / "afile").read_text() == "x"
    assert not (here / "fifo").is_file()


BAD_GYROS = [
    ({"spin_rate_rad_s": "1e300"}, "motor.spin_rate_rad_s"),
    ({"inner_stiffness_n_m_per_rad": "1e300"}, "flexure.inner_stiffness_n_m_per_rad"),
    ({"inner_axis_inertia_kg_m2": "1e-300"}, "gimbal.inner_axis_inertia_kg_m2"),
    ({"speed_loop_bandwidth_hz": "1e9"}, "motor.speed_loop_bandwidth_hz"),
    ({"mass_kg": '"heavy"'}, "mass_kg"),
    ({"count": "2.5"}, "gimbal.count"),
    ({"name": '"../escaped"'}, "name"),
    ({"name": '"/abs/path"'}, "name"),
    ({"name": '"a<b&c\\""'}, "name"),
    ({"name": '""'}, "name"),
]


@pytest.mark.parametrize("replace, names", BAD_GYROS, ids=[n for _, n in BAD_GYROS])
def test_bad_gyro_file_is_one_line(here, capsys, replace, names):
    path = gyro_file(here, **replace)
    before = listing(here)
    rc, _, err = call(["mjcf", here / "models", "--gyro", path], capsys)
    assert_refused(rc, err, names)
    assert listing(here) == before


@pytest.mark.parametrize(
    "content, names",
    [
        (b"\x00\xff\xfe binary", "UTF-8"),
        (b"name = [unclosed", "malformed TOML"),
        (b"fd_num = 'x'\nfd_den = [1.0]\nfc_num = [1.0]\nfc_den = [1.0]\n", "fd_num"),
        (
            b"fd_num = [1.0]\nfd_den = [1.0, 1.0]\nfc_num = [1.0]\nfc_den = [1.0]\nsample_rate_hz = 'fast'\n",
            "sample_rate_hz",
        ),
        (b"fd_num = [1e300]\nfd_den = [1.0, 1.0]\nfc_num = [1.0, 0.0]\nfc_den = [1.0, 1.0]\n", "loop"),
        (b"fd_num = [1.0]\nfd_den = [1.0]\nfc_num = [1.0]\nfc_den = [1.0]\nbogus = 1\n", "bogus"),
    ],
)
def test_bad_loop_file_is_one_line(here, capsys, content, names):
    (here / "l.toml").write_bytes(content)
    before = listing(here)
    rc, _, err = call(["run", "--loop", here / "l.toml", *QUICK], capsys)
    assert_refused(rc, err, names)
    assert listing(here) == before


def test_unreadable_file_is_one_line(here, capsys):
    if os.geteuid() == 0:
        pytest.skip("root reads every file")
    path = gyro_file(here)
    path.chmod(0)
    rc, _, err = call(["run", "--gyro", path, *QUICK], capsys)
    assert_refused(rc, err, "permission")


def test_names_stay_inside_the_target(here, capsys):
    rc, out, err = call(["mjcf", here / "models"], capsys)
    assert rc == 0, err
    assert all(Path(p).resolve().parent == (here / "models").resolve() for p in out.split())


# ----------------------------------------------------------------------------- faults and files


def test_saturated_torquer_is_reported_and_fails(here, capsys):
    """A torquer limit below H_c x rate: the output is wrong, so the run says so and exits 1,
    unless --allow-saturation, which still warns."""
    import tdfg

    loop = tdfg.loop_preset("25hz", tdfg.load_gyro("sdg1"))
    coeffs = "".join(f"{k} = {list(getattr(loop, k))}\n" for k in ("fd_num", "fd_den", "fc_num", "fc_den"))
    (here / "sat.toml").write_text(coeffs + "saturation_n_m = 5e-3\n")
    base = ["run", "--loop", here / "sat.toml", "--rate", "0.1", "0", "0", "--duration", "0.02", "--settle", "0.02"]
    rc, out, err = call([*base, "--json"], capsys)
    assert rc == 1 and "saturated" in err and "Traceback" not in err
    assert json.loads(out)["saturated_s"] > 0
    rc, _, err = call([*base, "--allow-saturation"], capsys)
    assert rc == 0 and "warning" in err and "saturated" in err
    # saturated hard (1 rad/s against 5 mN m): the rotor tilts past the 0.05 rad divergence guard,
    # which is the saturation's doing, not a divergence: exit 1, or 0 with --allow-saturation
    hard = ["run", "--loop", here / "sat.toml", "--rate", "1", "0", "0", "--duration", "0.06", "--settle", "0.02"]
    rc, _, err = call(hard, capsys)
    assert rc == 1 and "saturated" in err and "diverged" not in err, err
    rc, _, err = call([*hard, "--allow-saturation"], capsys)
    assert rc == 0 and "saturated" in err and "beyond the linear range" in err, err
    # and where it loses the rotor altogether (past 0.5 rad): one line, no state dump
    hard[4], hard[8] = "4", "0.12"
    rc, _, err = call([*hard, "--allow-saturation"], capsys)
    assert rc == 2 and "saturated and lost the rotor" in err and "qpos" not in err, err
    assert len(err.strip().splitlines()) == 1


def test_json_is_standard(here, capsys):
    """No bare NaN: a zero true rate gives a null scale-factor error."""
    rc, out, err = call(["run", *QUICK, "--json"], capsys)
    assert rc == 0, err

    def refuse(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    data = json.loads(out, parse_constant=refuse)
    assert data["scale_factor_error"] == [None, None]


def test_interrupt_is_one_line_and_leaves_no_output(here, capsys, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(ClosedLoop, "run", interrupted)
    rc, _, err = call(["run", "--rrd", "r.rrd", *QUICK], capsys)
    assert rc == 130 and len(err.strip().splitlines()) == 1 and "interrupted" in err
    assert listing(here) == ["adir", "afile"]


def test_internal_error_is_one_line_with_a_hint(here, capsys, monkeypatch):
    def broken(*args, **kwargs):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(ClosedLoop, "run", broken)
    rc, _, err = call(["run", *QUICK], capsys)
    assert rc == 1 and len(err.strip().splitlines()) == 1 and "--debug" in err and "Traceback" not in err
    with pytest.raises(ZeroDivisionError):
        cli.main(["--debug", "run", *QUICK])


def test_failed_replay_leaves_nothing(here, capsys, monkeypatch):
    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(replay, "_write", broken)
    rc, _, err = call(["run", "--rrd", "r.rrd", *QUICK], capsys)
    assert rc == 1 and "disk full" in err
    assert listing(here) == ["adir", "afile"]


def test_scenario_outputs_appear_together_or_not_at_all(here, monkeypatch):
    from tdfg import scenarios

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(replay, "_write", broken)
    with pytest.raises(OSError):
        scenarios.load("bandwidth").run(here / "out", rrd=here / "out" / "b.rrd", quick=True, progress=False)
    assert not any(p.is_file() for p in (here / "out").rglob("*")) if (here / "out").exists() else True


def test_concurrent_writers_never_tear_a_file(here):
    """Eight threads write the same file; the survivor is one complete version and no temporary
    file is left."""
    target = here / "shared.json"
    texts = [json.dumps({"writer": k, "payload": "x" * 200_000}) for k in range(8)]

    def write(text):
        for _ in range(5):
            files.write_text(target, text)

    threads = [threading.Thread(target=write, args=(t,)) for t in texts]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert target.read_text() in texts
    assert listing(here) == ["adir", "afile", "shared.json"]


# ----------------------------------------------------------------------------- fuzzing

NUMBERS = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-1", "1e300", "-1e300", "1e-300", "", "abc", "0x10", "1e"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
)
FUZZ = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _no_traceback(rc, err):
    assert rc in (0, 1, 2), (rc, err)
    assert "Traceback" not in err, err
    if rc == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("tdfg: error:"), err


@FUZZ
@given(option=st.sampled_from(["--duration", "--settle", "--output-rate", "--timestep", "--asymmetry"]), value=NUMBERS)
def test_fuzz_numeric_options(here, capsys, option, value):
    argv = ["run", "--duration", "0.002", "--settle", "0", "--max-steps", "2e4", f"{option}={value}"]
    rc, _, err = call(argv, capsys)
    _no_traceback(rc, err)
    if rc == 0:  # a value that ran must have been a sound one
        v = float(value)
        assert math.isfinite(v)


@FUZZ
@given(
    kind=st.sampled_from(["--sine", "--vibration", "--coning"]),
    fields=st.lists(st.one_of(NUMBERS, st.sampled_from(["x", "y", "z", "w", ""])), min_size=0, max_size=5),
)
def test_fuzz_motion_strings(here, capsys, kind, fields):
    rc, _, err = call(["run", *QUICK, "--max-steps", "2e4", f"{kind}={':'.join(fields)}"], capsys)
    _no_traceback(rc, err)


GYRO_KEYS = [
    "mass_kg",
    "polar_inertia_kg_m2",
    "transverse_inertia_kg_m2",
    "com_offset_m",
    "count",
    "inner_axis_inertia_kg_m2",
    "polar_inertia_kg_m2",
    "inner_stiffness_n_m_per_rad",
    "inner_damping_n_m_s_per_rad",
    "spin_rate_rad_s",
    "speed_loop_bandwidth_hz",
    "name",
]
TOML_VALUES = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-1", "1e300", "1e-300", '"text"', "[]", "[1.0, 2.0]", "true"]),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.integers(min_value=-(10**6), max_value=10**6).map(str),
    st.text(max_size=12).map(json.dumps),
)


@FUZZ
@given(key=st.sampled_from(GYRO_KEYS), value=TOML_VALUES)
def test_fuzz_gyro_files(here, capsys, key, value):
    path = gyro_file(here, **{key: value})
    rc, out, err = call(["mjcf", here / "m", "--gyro", path], capsys)
    _no_traceback(rc, err)
    written = {p for p in listing(here) if not p.startswith("m")}
    assert written <= {"adir", "afile", "g.toml"}
    if rc == 0:
        assert all(Path(p).resolve().parent == (here / "m").resolve() for p in out.split())


# ----------------------------------------------------------------------------- environments, sepp, trade
# Each class of hostile input on the environment-driven commands: silent wrong answers, unsafe file
# operations, hangs and unbounded work, unclear messages. Most cases are refused before any work,
# so they are cheap; the few that compute use the shortest run that shows the point.

CHANNELS = ("W_x", "W_y", "W_z", "f_x", "f_y", "f_z")
SYSTEM = (Path(__file__).resolve().parents[1] / "tdfg" / "presets" / "system_sdg1.toml").read_text()


def csd_csv(path, coherence=0.5, rate_psd=1e-4, force_psd=1.0, rows=(10.0, 50.0), pair=("W_x", "f_x")):
    """A two-row tabulated CSD with one co-spectrum of the given coherence between `pair`."""
    head = ["frequency_hz", *(f"auto:{c}" for c in CHANNELS), f"co:{pair[0]}:{pair[1]}"]
    psd = [rate_psd] * 3 + [force_psd] * 3
    co = coherence * math.sqrt(psd[CHANNELS.index(pair[0])] * psd[CHANNELS.index(pair[1])])
    lines = [",".join(head)] + [",".join(repr(float(x)) for x in (f, *psd, co)) for f in rows]
    Path(path).write_text("\n".join(lines) + "\n")
    return path


def env_toml(path, body, top=""):
    Path(path).write_text(f'name = "t"\n{top}\n{body}')
    return path


def band(b="[5.0, 50.0]", rate="[0.01, 0.01, 0.01]", force="[1.0, 1.0, 1.0]", extra=""):
    return f"[[broadband]]\nband_hz = {b}\nrate_rms_rad_s = {rate}\nforce_rms_m_s2 = {force}\n{extra}"


def peak(f="10.0", width="0.1", rate="[0.01, 0.0, 0.0]", extra=""):
    head = f"[[peak]]\nfrequency_hz = {f}\nwidth_hz = {width}\n"
    return head + f"rate_rms_rad_s = {rate}\nforce_rms_m_s2 = [0, 0, 0]\n{extra}"


def system_file(folder, **computer):
    text = SYSTEM
    for k, v in computer.items():
        text = "\n".join(f"{k} = {v}" if ln.split("=")[0].strip() == k else ln for ln in text.splitlines())
    path = Path(folder) / "s.toml"
    path.write_text(text + "\n")
    return path


def saturating_loop(folder, limit):
    import tdfg

    loop = tdfg.loop_preset("25hz", tdfg.load_gyro("sdg1"))
    coeffs = "".join(f"{k} = {list(getattr(loop, k))}\n" for k in ("fd_num", "fd_den", "fc_num", "fc_den"))
    path = Path(folder) / "sat.toml"
    path.write_text(coeffs + f"saturation_n_m = {limit}\n")
    return path


@pytest.fixture
def no_synthesis(monkeypatch):
    """Any realisation (or multibody task) fails the test: a refusal must come before the work."""
    from tdfg import environment, runner

    def never(*args, **kwargs):
        raise AssertionError("work started before the refusal")

    monkeypatch.setattr(environment.Environment, "realise", never)
    monkeypatch.setattr(runner.Runner, "map", never)


# --- silent wrong answers: impossible spectra, unit-free


@pytest.mark.parametrize("coherence", [1.5, 3.0])
@pytest.mark.parametrize("command", [["env", "show"], ["sepp", "--env"], ["run", *QUICK, "--env"], ["trade", "--env"]])
def test_impossible_coherence_is_refused_everywhere(here, capsys, coherence, command):
    """A rate / specific-force coherence above 1 (units 1e4 apart) is refused by every command."""
    csd_csv(here / "c.csv", coherence)
    rc, _, err = call([*command, here / "c.csv"], capsys)
    assert_refused(rc, err, "coherence")
    assert f"{coherence:g} exceeds 1" in err


def test_impossible_spectra_are_refused_by_the_prediction(sdg1):
    from tdfg import environment, sepp

    grid = np.array([10.0, 20.0])
    s = np.zeros((2, 6, 6), complex)
    s[:, 0, 0], s[:, 3, 3] = 1e-8, 1e2
    s[:, 0, 3] = s[:, 3, 0] = 1.2 * math.sqrt(1e-8 * 1e2)
    system = sepp.default_system(sdg1, __import__("tdfg").loop_preset("25hz", sdg1))
    with pytest.raises(sepp.SeppError, match="coherence"):
        sepp.predict_system_errors(system, environment.Spectrum(grid, s))


@FUZZ
@given(
    coherence=st.floats(0.0, 4.0),
    rate_psd=st.floats(1e-12, 1e2),
    force_psd=st.floats(1e-6, 1e6),
    pair=st.sampled_from([("W_x", "f_x"), ("W_y", "W_z"), ("f_y", "f_z"), ("W_z", "f_y")]),
)
def test_fuzz_definiteness_is_unit_free(here, coherence, rate_psd, force_psd, pair):
    """Accepted exactly when the coherence is at most 1, whatever the channels' scales."""
    from tdfg import environment

    f = np.array([10.0, 20.0])
    s = np.zeros((2, 6, 6), complex)
    psd = np.array([rate_psd] * 3 + [force_psd] * 3)
    s[:, range(6), range(6)] = psd
    a, b = CHANNELS.index(pair[0]), CHANNELS.index(pair[1])
    s[:, a, b] = s[:, b, a] = coherence * math.sqrt(psd[a] * psd[b])
    if coherence <= 1.0:
        environment.from_csd(f, s)
    elif coherence > 1.0 + 1e-6:
        with pytest.raises(environment.EnvError, match="coherence"):
            environment.from_csd(f, s)


def test_a_quiet_channel_is_realised():
    """A rate channel 1e-16 of the specific force's variance keeps its rms in the realisation (a
    factorisation in mixed units dropped it as round-off)."""
    from tdfg import environment

    env = environment.from_dict(
        {
            "name": "q",
            "broadband": [
                {"band_hz": [5.0, 50.0], "rate_rms_rad_s": [1e-7, 0, 0], "force_rms_m_s2": [10.0, 0, 0]},
            ],
        }
    )
    real = env.realise(2.0, 1000.0, seed=1)
    rms = float(np.sqrt(np.mean(real.rate_rad_s[:, 0] ** 2)))
    assert rms == pytest.approx(1e-7, rel=0.05)  # 90 lines: the rms of random phases within 5 %


# --- silent wrong answers: content a run cannot realise or a prediction's grid does not hold


@pytest.mark.parametrize(
    "body, argv",
    [
        (band("[20.0, 2000.0]"), ["--duration", "0.02", "--settle", "0"]),  # above the loop's 358 Hz
        (band("[400.0, 500.0]"), ["--duration", "0.02", "--settle", "0"]),  # entirely above it
        (peak("4.4", "0.02"), ["--duration", "0.05", "--settle", "0"]),  # below 1 / (2 T)
    ],
    ids=["20-2000 Hz", "400-500 Hz", "below 1/T"],
)
def test_run_refuses_an_environment_it_cannot_realise(here, capsys, no_synthesis, monkeypatch, body, argv):
    from tdfg import environment

    monkeypatch.undo()  # realisation allowed (the check needs its lines); the run itself is not
    from tdfg.closedloop import ClosedLoop

    monkeypatch.setattr(ClosedLoop, "run", lambda *a, **k: (_ for _ in ()).throw(AssertionError("ran")))
    env_toml(here / "e.toml", body)
    rc, _, err = call(["run", "--env", here / "e.toml", *argv], capsys)
    assert_refused(rc, err, "variance")
    assert "--allow-band-loss" in err and "%" in err
    assert environment.MATERIAL_LOSS == 0.01


def test_run_reports_the_realised_fraction(here, capsys):
    """--allow-band-loss runs with a one-line warning, and the JSON gives each channel's fraction:
    a 20-2000 Hz band realised up to 358 Hz keeps (358 - 20) / 1980 of it, 17.1 %."""
    env_toml(here / "e.toml", band("[20.0, 2000.0]"))
    argv = ["run", "--env", here / "e.toml", "--duration", "0.02", "--settle", "0", "--json", "--allow-band-loss"]
    rc, out, err = call(argv, capsys)
    lines = err.strip().splitlines()
    assert rc in (0, 1) and lines[0].startswith("tdfg: warning:") and "variance" in lines[0], err
    frac = json.loads(out)["environment_realised_fraction"]
    edge = 350.0 + 25.0  # lines every 50 Hz up to 350 Hz carry [25, 375] Hz
    assert frac["W_x"] == pytest.approx((edge - 25.0) / 1980.0, rel=1e-9) and set(frac) == set(CHANNELS)


def test_prediction_refuses_content_outside_its_grid(here, capsys):
    """A lever arm turns a gentle rate roll-off (9.2 dB/octave: S_W ~ f^-3.06) into specific force
    W' x r that falls as f^-1.06, mostly beyond the grid's 60 dB: the prediction says so."""
    env_toml(
        here / "e.toml",
        band(rate="[0.01, 0.0, 0.0]", force="[0, 0, 0]", extra="rolloff_db_per_octave = [inf, 9.2]\n"),
        top="lever_arm_m = [0.0, 1.0, 0.0]",
    )
    for cmd in (["sepp"], ["trade", "--sweep", "bandwidth_hz=25"]):
        rc, _, err = call([*cmd, "--env", here / "e.toml"], capsys)
        assert_refused(rc, err, "grid")
        assert "f_z" in err and "--allow-band-loss" in err
        rc, out, err = call([*cmd, "--env", here / "e.toml", "--allow-band-loss"], capsys)
        assert rc == 0 and out and err.startswith("tdfg: warning:") and "f_z" in err, err  # the flag, once


def test_sepp_simulate_refuses_a_realisation_that_loses_content(here, capsys, no_synthesis, monkeypatch):
    monkeypatch.undo()
    from tdfg import system

    monkeypatch.setattr(system, "simulate_system", lambda *a, **k: (_ for _ in ()).throw(AssertionError("ran")))
    rc, _, err = call(["sepp", "--simulate", "--period", "0.05"], capsys)  # the 1P line at 4.4 Hz is lost
    assert_refused(rc, err, "variance")


def test_sepp_simulate_refuses_partial_updates_before_predicting(capsys, monkeypatch):
    """A period that is not a whole number of computer updates is refused before the spectral
    prediction runs, with the nearest valid periods."""
    from tdfg import sepp

    monkeypatch.setattr(
        sepp, "predict_system_errors", lambda *a, **k: (_ for _ in ()).throw(AssertionError("predicted"))
    )
    rc, _, err = call(["sepp", "--simulate", "--period", "1.0001"], capsys)
    assert_refused(rc, err, "nearest valid periods: 0.9996 s, 1.0002 s")


# --- silent wrong answers: absurd but finite values


ABSURD_ENVIRONMENTS = [
    (band(rate="[1e200, 0, 0]"), "broadband[0].rate_rms_rad_s"),
    (band(force="[0, 1e200, 0]"), "broadband[0].force_rms_m_s2"),
    (band("[1e300, 1e301]"), "broadband[0].band_hz"),
    (band("[0.0, 1e-300]"), "broadband[0].band_hz[1]"),
    (band("[10.0, 10.000000000001]"), "broadband[0].band_hz"),
    (band(extra="rolloff_db_per_octave = [12.0, 1e300]\n"), "rolloff_db_per_octave[1]"),
    (band(extra="rolloff_db_per_octave = [1e-300, 24.0]\n"), "rolloff_db_per_octave[0]"),
    (peak("1e160", "1e150"), "peak[0].frequency_hz"),
    (peak("1e300", "1e290"), "peak[0].frequency_hz"),
    (peak("10.0", "1e-300"), "peak[0].width_hz"),
    (peak("1e-310", "1e-312"), "peak[0].frequency_hz"),
    (
        "[[peak]]\nharmonic = 1000000000\nwidth_hz = 1.0\nrate_rms_rad_s = [0.01, 0, 0]\nforce_rms_m_s2 = [0, 0, 0]\n",
        "peak[0].harmonic",
    ),
    (band(), "lever_arm_m"),
    (band(), "rotor_frequency_hz"),
]
ABSURD_TOP = {"lever_arm_m": "lever_arm_m = [1e200, 0.0, 0.0]", "rotor_frequency_hz": "rotor_frequency_hz = 1e300"}


@pytest.mark.parametrize("body, key", ABSURD_ENVIRONMENTS, ids=[k for _, k in ABSURD_ENVIRONMENTS])
def test_absurd_environment_values_are_refused(here, capsys, body, key):
    top = ABSURD_TOP.get(key, "rotor_frequency_hz = 4.4" if "harmonic" in body else "")
    env_toml(here / "e.toml", body, top)
    rc, _, err = call(["env", "show", here / "e.toml"], capsys)
    assert_refused(rc, err, key)


@pytest.mark.parametrize("rows, names", [((10.0, 1e80), "1e+80"), ((0.0, 1e-310, 10.0), "1e-310")])
@pytest.mark.parametrize("command", [["env", "show"], ["sepp", "--env"]])
def test_absurd_table_rows_are_refused(here, capsys, rows, names, command):
    csd_csv(here / "t.csv", rows=rows)
    rc, _, err = call([*command, here / "t.csv"], capsys)
    assert_refused(rc, err, names)


TOML_ENV_KEYS = {
    "band_hz": lambda v: band(f"[5.0, {v}]"),
    "band_lo": lambda v: band(f"[{v}, 50.0]"),
    "rate_rms": lambda v: band(rate=f"[{v}, 0.0, 0.0]"),
    "force_rms": lambda v: band(force=f"[0.0, 0.0, {v}]"),
    "rolloff": lambda v: band(extra=f"rolloff_db_per_octave = {v}\n"),
    "frequency_hz": lambda v: peak(v, "0.1"),
    "width_hz": lambda v: peak("10.0", v),
    "magnitude": lambda v: band(extra=f"[[broadband.coherence]]\npair = ['W_x', 'f_x']\nmagnitude = {v}\n"),
    "lever": lambda v: f"lever_arm_m = [{v}, 0.0, 0.0]\n" + band(),
}


@FUZZ
@given(key=st.sampled_from(sorted(TOML_ENV_KEYS)), value=TOML_VALUES)
def test_fuzz_environment_files(here, capsys, key, value):
    """Whatever a value: a refusal on one line, or an environment whose levels are finite and plausible."""
    from tdfg import environment

    body = TOML_ENV_KEYS[key](value)
    top = ""
    if body.startswith("lever_arm_m"):
        top, body = body.split("\n", 1)
    env_toml(here / "e.toml", body, top)
    rc, out, err = call(["env", "show", "--json", here / "e.toml"], capsys)
    _no_traceback(rc, err)
    assert rc in (0, 2)
    if rc == 0:
        data = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-finite {c}"))
        rms = data["rms"]
        assert all(math.isfinite(v) for v in rms.values())
        assert max(rms[c] for c in CHANNELS[:3]) <= environment.MAX_RATE_RMS_RAD_S
        assert max(rms[c] for c in CHANNELS[3:]) <= environment.MAX_FORCE_RMS_M_S2
        assert all(0 <= c["max_coherence"] <= 1 and c["magnitude"] <= 1 + 1e-9 for c in data["coherences"])


@FUZZ
@given(cell=NUMBERS, column=st.integers(0, 7), row=st.integers(0, 1))
def test_fuzz_table_cells(here, capsys, cell, column, row):
    csd_csv(here / "t.csv")
    lines = (here / "t.csv").read_text().splitlines()
    cells = lines[1 + row].split(",")
    cells[column] = cell
    lines[1 + row] = ",".join(cells)
    (here / "t.csv").write_text("\n".join(lines) + "\n")
    rc, out, err = call(["env", "show", "--json", here / "t.csv"], capsys)
    _no_traceback(rc, err)
    if rc == 0:
        data = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-finite {c}"))
        assert all(math.isfinite(v) for v in data["rms"].values())
        assert all(c["max_coherence"] <= 1 for c in data["coherences"])


# --- silent wrong answers: a loop that saturates in the environment


def test_prediction_flags_a_saturating_loop(here, capsys):
    """saturation_n_m = 1e-3 against ch46c's 3-sigma demand of about 4e-3 N m (the run saturates
    most of the time): exit 1 with one line, as `run` does; --allow-saturation warns."""
    path = saturating_loop(here, 1e-3)
    rc, out, err = call(["sepp", "--loop", path, "--json"], capsys)
    assert rc == 1 and len(err.strip().splitlines()) == 1 and "saturation" in err and "--allow-saturation" in err
    faults = json.loads(out)["faults"]
    assert len(faults) == 2 and all("3-sigma" in f for f in faults)
    rc, _, err = call(["sepp", "--loop", path, "--allow-saturation"], capsys)
    assert rc == 0 and err.startswith("tdfg: warning:") and "saturation" in err
    rc, out, err = call(["sepp", "--loop", saturating_loop(here, 1e-2), "--json"], capsys)  # 2.5 x margin
    assert rc == 0 and json.loads(out)["faults"] == [], err


def test_prediction_flags_a_rotor_beyond_the_linear_range(here, capsys):
    env_toml(here / "e.toml", band("[2.0, 20.0]", rate="[2.0, 2.0, 0.0]", force="[0, 0, 0]"))
    rc, out, err = call(["sepp", "--env", here / "e.toml", "--json"], capsys)
    assert rc == 1 and "linear range" in err and len(err.strip().splitlines()) == 1


# --- silent wrong answers: computer, manoeuvre rate, sweep specs


@pytest.mark.parametrize("value", ["1e9", "1e-300", "0.0", "-2e-4", "nan"])
def test_absurd_computer_sub_interval_is_refused(here, capsys, value):
    path = system_file(here, sub_interval_s=value)
    rc, _, err = call(["sepp", "--system", path], capsys)
    assert_refused(rc, err, "computer.sub_interval_s")


def test_computer_that_cannot_read_the_gyros_is_refused_before_simulating(here, capsys, no_synthesis):
    path = system_file(here, sub_interval_s="3e-4")  # 1.5 samples of the 5 kHz loops
    rc, _, err = call(["sepp", "--system", path, "--simulate"], capsys)
    assert_refused(rc, err, "computer.sub_interval_s")
    assert "output_rate_hz" not in err


def test_no_feasible_point_names_no_optimum(here, capsys):
    argv = ["trade", "--env", "harmonic", "--sweep", "bandwidth_hz=25", "--manoeuvre-rate", "1e9"]
    rc, out, err = call(argv, capsys)
    assert rc == 0 and "no feasible point" in out and "optimum:" not in out, err
    rc, out, _ = call([*argv, "--json"], capsys)
    o = json.loads(out)["optimum"]
    assert o["feasible_points"] == 0 and o["values"] is None and o["total_deg_hr"] is None
    rc, _, err = call([*argv, "--multibody", "--no-cache"], capsys)
    assert_refused(rc, err, "feasible")


@pytest.mark.parametrize("scale", ["LOG", "Log", "log"])
def test_sweep_scale_is_parsed_whatever_its_case(scale):
    from tdfg import trade

    assert trade.values_from_spec(f"3:300:3:{scale}") == pytest.approx([3.0, 30.0, 300.0])
    assert trade.values_from_spec("3:300:3:LIN") == pytest.approx([3.0, 151.5, 300.0])


SWEEP_REFUSALS = [
    (["--sweep", "bandwidth_hz=3:200:4:cubic"], "cubic"),
    (["--sweep", "bandwidth_hz=3:200:4", "--sweep", "bandwidth_hz=5:6:2"], "--sweep bandwidth_hz"),
    (["--set", "asymmetry=1e-4", "--set", "asymmetry=2e-4"], "--set asymmetry"),
    (["--sweep", "bandwidth_hz=3:200:1000000"], "--max-points"),
    (["--sweep", "bandwidth_hz=3:200:100", "--sweep", "asymmetry=0:1e-3:100"], "--max-points"),
    (["--max-points", "nan"], "--max-points"),
    (["--max-points", "inf"], "--max-points"),
    (["--seed", "-1"], "--seed"),
]


@pytest.mark.parametrize("args, names", SWEEP_REFUSALS, ids=[" ".join(a)[:40] for a, _ in SWEEP_REFUSALS])
def test_trade_refusals(here, capsys, args, names):
    rc, _, err = call(["trade", "--env", "harmonic", *args], capsys)
    assert_refused(rc, err, names)


@FUZZ
@given(
    fields=st.lists(st.one_of(NUMBERS, st.sampled_from(["log", "LOG", "lin", "x", "3", "1e6", ""])), max_size=5),
    sep=st.sampled_from([":", ","]),
)
def test_fuzz_sweep_specs(here, capsys, fields, sep):
    rc, out, err = call(
        ["trade", "--env", "harmonic", "--max-points", "3", f"--sweep=bandwidth_hz={sep.join(fields)}"], capsys
    )
    _no_traceback(rc, err)
    if rc == 0:
        assert "optimum" in out or "no feasible point" in out


# --- unsafe file operations


@pytest.mark.parametrize(
    "argv, names",
    [
        (["env", "plot", "ch46c", "-o", "noext"], "image suffix"),
        (["env", "plot", "ch46c", "-o", "x.txt"], "image suffix"),
        (["env", "plot", "ch46c", "-o", "link.png"], "symbolic link"),
        (["env", "plot", "ch46c", "-o", "adir"], "image suffix"),
        (["env", "plot", "ch46c", "-o", "afile/x.png"], "afile"),
        (["trade", "--plot", "t", "--sweep", "bandwidth_hz=25"], "image suffix"),
        (["trade", "--plot", "link.png", "--sweep", "bandwidth_hz=25"], "symbolic link"),
        (["terms", "--cache", ""], "--cache"),
        (["terms", "--cache", "afile"], "--cache"),
        (["terms", "--cache", "fifo"], "--cache"),
        (["trade", "--multibody", "--cache", "", "--sweep", "bandwidth_hz=25"], "--cache"),
        (["trade", "--multibody", "--cache", "afile", "--sweep", "bandwidth_hz=25"], "--cache"),
        (["trade", "--env", "wide.toml", "--multibody", "--no-cache", "--sweep", "bandwidth_hz=25"], "variance"),
        (["scenario", "bandwidth", "--quick", "--cache", ""], "--cache"),
        (["scenario", "bandwidth", "--quick", "--cache", "fifo"], "--cache"),
    ],
)
def test_unsafe_outputs_are_refused_before_computing(here, capsys, no_synthesis, argv, names):
    _pipe(here / "fifo")
    (here / "link.png").symlink_to(here / "afile")
    env_toml(here / "wide.toml", band("[20.0, 2000.0]"))  # the multibody realisation keeps 17 % of it
    before = listing(here)
    rc, _, err = call(argv, capsys)
    assert_refused(rc, err, names)
    assert listing(here) == before and (here / "afile").read_text() == "x"


def test_plots_are_written_atomically_as_named(here, capsys):
    """A plot replaces its target by rename (a hard link keeps the old bytes) and is written under
    the name given, in a folder made for it."""
    import matplotlib.pyplot as plt

    (here / "old.png").write_bytes(b"old")
    os.link(here / "old.png", here / "other.png")
    rc, out, err = call(["env", "plot", "harmonic", "-o", "old.png"], capsys)
    assert rc == 0, err
    assert (here / "other.png").read_bytes() == b"old"
    assert (here / "old.png").read_bytes()[:4] == b"\x89PNG"
    fig = plt.figure(figsize=(1, 1))
    try:
        assert files.save_figure(fig, "new/e.PDF") == Path("new/e.PDF")
    finally:
        plt.close(fig)
    assert (here / "new" / "e.PDF").read_bytes()[:4] == b"%PDF"
    assert not [p for p in listing(here) if p.endswith(".tmp")]


def test_scenario_variant_replays_are_checked_before_computing(here, capsys, no_synthesis, monkeypatch):
    from tdfg import runner

    monkeypatch.setattr(runner, "run", lambda *a, **k: (_ for _ in ()).throw(AssertionError("computed")))
    (here / "out").mkdir()
    _pipe(here / "out" / "g.3_at_60_deg.rrd")
    rc, _, err = call(["scenario", "gimbal_count", "--quick", "--out", "out", "--rrd", "out/g.rrd"], capsys)
    assert_refused(rc, err, "g.3_at_60_deg.rrd")


def test_mujoco_warnings_stay_in_the_process(here):
    """A MuJoCo warning is refused as a SimulationError quoting it; MuJoCo writes no MUJOCO_LOG.TXT."""
    import mujoco

    from tdfg import model
    from tdfg.sim import Simulation, SimulationError

    s = Simulation(__import__("tdfg").load_gyro("sdg1"))
    s.data.qvel[:] = 1e300
    with pytest.raises(SimulationError, match="Nan, Inf or huge value"):
        mujoco.mj_step(s.model, s.data)
        s._check_warnings()
    assert model.MUJOCO_WARNINGS and not (here / "MUJOCO_LOG.TXT").exists()


# --- hangs and unbounded work


def test_a_fifo_named_by_a_description_is_refused(here, capsys):
    _pipe(here / "fifo.csv")
    env_toml(here / "e.toml", "", top='table = "fifo.csv"')
    for command in (["env", "show"], ["sepp", "--env"], ["run", *QUICK, "--env"]):
        rc, _, err = call([*command, here / "e.toml"], capsys)
        assert_refused(rc, err, "FIFO")
    _pipe(here / "fifo.toml")
    for key in ("gyro", "loop"):  # the files a system description names
        path = here / "s.toml"
        path.write_text(SYSTEM.replace(f'{key} = "{"sdg1" if key == "gyro" else "25hz"}"', f'{key} = "fifo.toml"', 1))
        rc, _, err = call(["sepp", "--system", path], capsys)
        assert_refused(rc, err, "fifo.toml")


def test_inputs_of_the_identification_commands_are_checked_before_reading(here, capsys):
    """`tdfg env estimate RECORDING` and `tdfg calibrate TABLE`: a FIFO, a folder, a missing file or
    non-UTF-8 bytes are refused on one line, never read (a FIFO would block forever)."""
    _pipe(here / "fifo.csv")
    (here / "latin1.csv").write_bytes(b"time_s,W_x,W_y,W_z,f_x,f_y,f_z\n# \xe9\n")
    cases = {"fifo.csv": "FIFO", "": "folder", "missing.csv": "no such file", "latin1.csv": "cannot read"}
    for name, why in cases.items():
        rc, _, err = call(["env", "estimate", here / name, "-o", here / "out.csv"], capsys)
        assert_refused(rc, err, why)
        rc, _, err = call(["calibrate", here / name], capsys)
        assert_refused(rc, err, why)
    assert not (here / "out.csv").exists()


def test_many_peaks_are_refused_over_the_limit(here, capsys):
    from tdfg import environment

    n = environment.MAX_PARTS + 1
    env_toml(here / "e.toml", "".join(peak(f"{10 + 0.01 * i}", "0.001") for i in range(n)))
    rc, _, err = call(["env", "show", here / "e.toml"], capsys)
    assert_refused(rc, err, f"above the limit of {environment.MAX_PARTS}")


WORK_REFUSALS = [
    (["run", "--max-steps", "nan", *QUICK], "--max-steps"),
    (["run", "--max-steps", "inf", *QUICK], "--max-steps"),
    (["run", "--max-steps", "0", *QUICK], "--max-steps"),
    (["tune", "--max-steps", "nan"], "--max-steps"),
    (["sepp", "--simulate", "--max-steps", "-inf"], "--max-steps"),
    (["sepp", "--simulate", "--period", "1000"], "--max-steps"),
    (["sepp", "--simulate", "--period", "1e12"], "--max-steps"),
    (["sepp", "--simulate", "--period", "1e5", "--max-steps", "1e20"], "GB"),
    (["run", "--duration", "1e6", "--env", "ch46c"], "--max-steps"),
    (["run", "--period", "1e5", "--env", "ch46c", *QUICK], "--period"),
    (["run", "--period", "1e12", "--env", "ch46c", *QUICK], "--period"),
    (["run", "--delay", "100000", *QUICK], "delay_samples"),
]


@pytest.mark.parametrize("argv, names", WORK_REFUSALS, ids=[" ".join(a)[:40] for a, _ in WORK_REFUSALS])
def test_unbounded_work_is_refused_with_an_estimate(here, capsys, no_synthesis, argv, names):
    rc, _, err = call(argv, capsys)
    assert_refused(rc, err, names)
    assert "MemoryError" not in err and "internal" not in err


def test_workers_end_when_their_parent_is_killed(here):
    """SIGKILL of a runner's process: its workers (and the resource tracker) go within seconds."""
    import signal
    import subprocess
    import sys
    import time

    code = (
        "from tdfg import runner\n"
        "with runner.Runner(jobs=2) as r:\n"
        "    r.map([runner.task(runner.echo, value=i, seconds=60) for i in range(2)])\n"
    )
    parent = subprocess.Popen([sys.executable, "-c", code])

    def children():
        out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(parent.pid)], capture_output=True, text=True)
        return [int(p) for p in out.stdout.split()]

    deadline = time.monotonic() + 30
    while len(children()) < 3 and time.monotonic() < deadline:  # two workers and the tracker
        time.sleep(0.1)
    kids = children()
    assert len(kids) >= 2
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + 5
    alive = kids
    while alive and time.monotonic() < deadline:
        time.sleep(0.1)
        alive = [
            k for k in kids if Path(f"/proc/{k}").exists() and "Z" not in Path(f"/proc/{k}/stat").read_text().split()[2]
        ]
    assert not alive, f"orphans left: {alive}"


# --- unclear messages


UNCLEAR = [
    (["run", "--seed", "-1", "--env", "ch46c", *QUICK], "--seed"),
    (["sepp", "--simulate", "--seed", "-3"], "--seed"),
    (["sepp", "--simulate", "--period", "0.0016"], "--period"),
    (["sepp", "--simulate", "--period", "1e-9"], "--period"),
    (["run", "--env", "ch46c", "--period", "1e-9", *QUICK], "--period"),
    (["run", "--env", "ch46c", "--duration", "1e-6", "--settle", "0"], "--duration"),
    (["scenario", "bandwidth", "--bogus"], "--bogus"),
    (["scenario", "bandwidth", "--jobs", "x"], "--jobs"),
]


@pytest.mark.parametrize("argv, names", UNCLEAR, ids=[" ".join(a)[:40] for a, _ in UNCLEAR])
def test_messages_name_the_option(here, capsys, no_synthesis, argv, names):
    rc, _, err = call(argv, capsys)
    assert_refused(rc, err, names)
    for internal in ("duration_s x sample_rate_hz", "output_rate_hz", "realise:", "internal error"):
        assert internal not in err


@pytest.mark.parametrize(
    "argv, option",
    [
        (["run", "--delay", "100000", *QUICK], "--delay (delay_samples"),
        (["run", "--output-rate", "0", *QUICK], "--output-rate (output_rate_hz"),
        (["run", "--sample-rate", "1e-300", *QUICK], "--sample-rate (sample_rate_hz"),
        (["tune", "--duration", "nan"], "--duration (duration_s"),
    ],
)
def test_library_keys_are_named_by_their_option(here, capsys, argv, option):
    rc, _, err = call(argv, capsys)
    assert_refused(rc, err, option)
    assert err.startswith(f"tdfg: error: {option}")


def test_non_utf8_table_is_refused(here, capsys):
    csd_csv(here / "t.csv")
    (here / "t.csv").write_bytes(b"# caf\xe9\n" + (here / "t.csv").read_bytes())
    env_toml(here / "e.toml", "", top='table = "t.csv"')
    for spec in ("t.csv", "e.toml"):
        rc, _, err = call(["env", "show", here / spec], capsys)
        assert_refused(rc, err, "UTF-8")


def test_warnings_are_one_line(here, capsys, monkeypatch):
    import warnings

    from tdfg import environment

    def noisy(env):
        warnings.warn("overflow encountered\nin multiply", RuntimeWarning, stacklevel=1)
        return {"rms": {}}

    monkeypatch.setattr(environment, "format_summary", lambda env: (noisy(env), "table")[1])
    rc, out, err = call(["env", "show", "ch46c"], capsys)
    assert rc == 0 and err.strip().splitlines() == ["tdfg: warning: RuntimeWarning: overflow encountered in multiply"]


@FUZZ
@given(option=st.sampled_from(["--period", "--seed", "--max-steps", "--asymmetry"]), value=NUMBERS)
def test_fuzz_sepp_simulate_options(here, capsys, option, value):
    """Never a traceback; with a step limit of 1e3 nothing simulates, so what runs must refuse."""
    argv = ["sepp", "--simulate", "--max-steps", "1e3", f"{option}={value}"]
    if option == "--max-steps":
        argv = ["sepp", "--simulate", "--period", "0.01", f"{option}={value}"]
    rc, _, err = call(argv, capsys)
    _no_traceback(rc, err)
    assert rc == 2


@FUZZ
@given(
    samples=st.integers(8, 4000),
    rate=st.sampled_from([500.0, 2500.0, 5000.0]),
    f_max=st.one_of(st.none(), st.floats(1.0, 3000.0)),
    name=st.sampled_from(["ch46c", "broadband", "harmonic"]),
)
def test_fuzz_the_band_found_before_synthesis_is_the_realised_one(samples, rate, f_max, name):
    """The refusal before synthesis (realisable_fraction) judges the realisation that follows."""
    from tdfg import environment

    env = environment.load_environment(name)
    real = env.realise(samples / rate, rate, seed=0, max_frequency_hz=f_max)
    before = environment.realisable_fraction(env, samples / rate, rate, f_max)
    assert np.array_equal(before, environment.realised_fraction(env, real))


# ----------------------------------------------------------------------------- tdfg lab

LAB_CASES = [
    (["lab", "bogus"], "bogus"),
    (["lab", "multiposition", "--latitude", "nan"], "--latitude"),
    (["lab", "multiposition", "--latitude", "91"], "--latitude"),
    (["lab", "multiposition", "--latitude", "-1e300"], "--latitude"),
    (["lab", "multiposition", "--gravity", "0"], "--gravity"),
    (["lab", "multiposition", "--gravity", "-9.8"], "--gravity"),
    (["lab", "multiposition", "--gravity", "1e9"], "--gravity"),
    (["lab", "multiposition", "--gravity", "inf"], "--gravity"),
    (["lab", "ratetable", "--window", "0"], "--window"),
    (["lab", "ratetable", "--window", "-0.1"], "--window"),
    (["lab", "ratetable", "--window", "0.001"], "--window"),
    (["lab", "ratetable", "--window", "1e300"], "--window"),
    (["lab", "ratetable", "--window", "nan"], "--window"),
    (["lab", "vibration", "--timestep", "1e-12"], "--timestep"),
    (["lab", "vibration", "--timestep", "nan"], "--timestep"),
    (["lab", "vibration", "--timestep", "-2e-5"], "--timestep"),
    (["lab", "vibration", "--timestep", "5e-5"], "--timestep"),  # coarser than the tolerances were measured at
    (["lab", "multiposition", "--gyro", "missing.toml"], "missing.toml"),
    (["lab", "multiposition", "--loop", "missing.toml"], "missing.toml"),
    (["lab", "multiposition", "--compliance-model", "soft"], "--compliance-model"),
    (["lab", "multiposition", "--jobs", "0"], "jobs"),
    (["lab", "all", "--out", "afile"], "afile"),
    (["lab", "all", "--out", "adir", "--cache", "afile"], "--cache"),
    (["lab", "multiposition", "--out", "linkdir"], "symbolic link"),
    (["lab", "multiposition", "--out", "fifodir"], "fifo"),
]


@pytest.fixture
def never_computes(monkeypatch):
    """A lab refusal comes before any run: the runner is not reached."""
    from tdfg import runner

    def never(*args, **kwargs):
        raise AssertionError("the lab computed before refusing")

    monkeypatch.setattr(runner, "run", never)


@pytest.mark.parametrize("argv, names", LAB_CASES, ids=[" ".join(a[1:])[:40] for a, _ in LAB_CASES])
def test_lab_refusals_are_one_line_before_computing(here, capsys, never_computes, argv, names):
    """Bad station options, test names, gyro and loop files and unsafe outputs: one line naming the
    option, nothing written, no run started."""
    (here / "linkdir").mkdir()
    (here / "linkdir" / "multiposition.md").symlink_to(here / "afile")
    (here / "fifodir").mkdir()
    _pipe(here / "fifodir" / "multiposition.json")
    before = listing(here)
    rc, _, err = call(argv, capsys)
    assert_refused(rc, err, names)
    assert listing(here) == before and (here / "afile").read_text() == "x"


@pytest.mark.parametrize("replace, names", BAD_GYROS[:5], ids=[n for _, n in BAD_GYROS[:5]])
def test_lab_bad_gyro_file_is_one_line(here, capsys, never_computes, replace, names):
    path = gyro_file(here, **replace)
    rc, _, err = call(["lab", "ratetable", "--gyro", path], capsys)
    assert_refused(rc, err, names)


def test_lab_bad_loop_file_is_one_line(here, capsys, never_computes):
    (here / "l.toml").write_bytes(b"fd_num = [1.0]\nfd_den = [1.0]\nfc_num = [1.0]\nfc_den = [1.0]\nbogus = 1\n")
    rc, _, err = call(["lab", "multiposition", "--loop", here / "l.toml"], capsys)
    assert_refused(rc, err, "bogus")


# ----------------------------------------------------------------------------- limits


@pytest.mark.parametrize("value", ["abc", "nan", "-1", "0", "inf"])
def test_a_malformed_memory_limit_is_refused_by_every_command(value, here, capsys, monkeypatch):
    """TDFG_MAX_MEMORY_GB is checked before any command starts (tdfg.limits.check_settings), not
    only where a realisation is sized: one line naming the variable, exit 2."""
    monkeypatch.setenv("TDFG_MAX_MEMORY_GB", value)
    for argv in (["env", "show", "broadband"], ["run", *QUICK], ["mjcf", "m"]):
        rc, out, err = call(argv, capsys)
        assert rc == 2 and err.startswith("tdfg: error: TDFG_MAX_MEMORY_GB:") and value in err, (argv, err)
        assert len(err.strip().splitlines()) == 1 and not Path("m").exists()
    monkeypatch.setenv("TDFG_MAX_MEMORY_GB", "2")
    assert call(["env", "show", "broadband"], capsys)[0] == 0


def test_the_work_estimate_is_one_check():
    """tdfg.limits.check_work: memory against TDFG_MAX_MEMORY_GB and steps against max_steps, with
    the estimate; tdfg.sim.check_run_length goes through it."""
    from tdfg import limits, sim
    from tdfg.gyro import load_gyro

    limits.check_work("fits", memory_bytes=1e9, steps=10, max_steps=100)
    with pytest.raises(limits.LimitError, match=r"--window 10: needs about 5 GB .* limit of 4 GB"):
        limits.check_work("--window 10", memory_bytes=5e9)
    with pytest.raises(limits.LimitError, match=r"refusing 200 physics steps \(x, about 2 s of wall time\).*--steps"):
        limits.check_work("x", steps=200, max_steps=100, seconds_per_step=0.01, steps_option="--steps")
    with pytest.raises(limits.LimitError, match="memory_bytes estimate is not a number"):
        limits.check_work("x", memory_bytes=math.nan)
    with pytest.raises(sim.SimulationError, match=r"refusing 1e\+06 physics steps \(1 s at timestep 1e-06 s"):
        sim.check_run_length(load_gyro("sdg1"), 1e-6, 1.0, max_steps=1e5)


# ----------------------------------------------------------------------------- hostile names and gyros

LONG = "a" * 300


@pytest.mark.parametrize(
    "argv",
    [
        ["env", "plot", "broadband", "--out", f"{LONG}.png"],
        ["env", "show", f"{LONG}.toml"],
        ["env", "show", f"{LONG}.csv"],
        ["mjcf", LONG],
        ["terms", "--quick", "--out", LONG],
        ["sepp", "--env", f"{LONG}.toml"],
        ["sepp", "--system", f"{LONG}.toml"],
        ["sepp", "--loop", f"{LONG}.toml"],
        ["run", "--gyro", f"{LONG}.toml", *QUICK],
        ["run", "--loop", f"{LONG}.toml", *QUICK],
    ],
)
def test_a_name_over_255_bytes_is_refused_in_one_line(argv, here, capsys):
    """File and folder names longer than a file system takes (tdfg.files.check_name_length): one
    line naming the length and the limit, exit 2, before any work; never an OSError."""
    rc, _, err = call(argv, capsys)
    assert rc == 2 and "internal error" not in err and "OSError" not in err, err
    assert "bytes a name may have" in err and len(err.strip().splitlines()) == 1, err


def test_a_name_that_leaves_no_room_for_the_temporary_file_is_refused(here):
    files.check_name_length("x" * 255, "input")  # an input of 255 bytes: fine
    with pytest.raises(files.OutputError, match=r"--out .*: a name of 250 bytes in it, above the 241 bytes"):
        files.check_writable("y" * 250, "--out")  # an output: its temporary name adds 14
    with pytest.raises(files.TdfgValueError, match=r"the path is 4097 bytes, above the 4096"):
        files.check_name_length("a/" * 2048 + "b", "input")


@pytest.mark.parametrize(
    "key, value, named",
    [
        ("spin_rate_rad_s", "1e5", "motor.spin_rate_rad_s 100000 rad/s is 159 x the tuned speed"),
        ("inner_damping_n_m_s_per_rad", "1e6", "flexure.inner_damping_n_m_s_per_rad 1e+06 N m s/rad"),
    ],
)
def test_a_loop_refusal_names_the_gyro_key_at_fault(key, value, named, here, capsys):
    """A gyro far off its design makes the preset loop under-damped: the refusal names the gyro's
    key, not only the loop."""
    path = gyro_file(here, **{key: value})
    rc, _, err = call(["run", "--gyro", path, *QUICK], capsys)
    assert rc == 2 and "loop '25hz' is under-damped" in err and named in err, err

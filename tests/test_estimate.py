"""tdfg.estimate: Welch's CSD of a recording in tdfg's convention, its confidence bounds, lines,
and the SEPP prediction from the estimate against the prediction from the truth.

The synthetic recording is one 60 s Gaussian realisation (5 kHz) of the ch46c preset without its
lever arm (whose quadratic term is not part of a CSD)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from tdfg import calibrate as cal
from tdfg import environment, sepp
from tdfg import estimate as est_mod
from tdfg import system as system_mod

#: docs/environment.md E-10 and E-12 quote this recording's figures; the tests below check them.
_DOC = (Path(__file__).resolve().parents[1] / "docs" / "environment.md").read_text().replace("\n", " ")


def test_conjugation_a_leading_channel_has_positive_quad_spectrum():
    """x_b lags x_a by tau: S_ab = E[X_a X_b^*] has phase +w tau (read_csd_csv: quad > 0 when A
    leads B); scipy's csd(x_a, x_b) would give the conjugate."""
    fs, n, f0, tau = 1000.0, 2**15, 50.0, 1e-3
    rng = np.random.default_rng(0)
    t = np.arange(n) / fs
    x = 0.01 * rng.standard_normal((n, 6))
    x[:, 0] += np.cos(2 * np.pi * f0 * t)
    x[:, 3] += np.cos(2 * np.pi * f0 * (t - tau))
    e = est_mod.estimate(est_mod.Recording(t, x, fs), segment=1024)
    k = int(np.argmin(np.abs(e.frequency_hz - f0)))
    assert np.angle(e.csd_hz[k, 0, 3]) == pytest.approx(2 * np.pi * f0 * tau, abs=0.02)
    assert e.csd_hz[k, 3, 0] == np.conj(e.csd_hz[k, 0, 3])
    assert [round(f0_) for f0_, _ in e.lines] == [50]
    # the line's band CSD carries the tone's variance 1/2 on both channels
    assert np.real(e.lines[0][1][0, 0]) == pytest.approx(0.5, rel=0.01)


def _nu(segments: int) -> float:
    """nu = 2 K_eff for that many 16384-sample Hann segments at half overlap (E-10)."""
    from scipy import signal

    return 2 * est_mod.equivalent_segments(signal.get_window("hann", 16384), 8192, segments)


@pytest.fixture(scope="module")
def synthetic():
    env = dataclasses.replace(environment.load_environment("ch46c"), lever_arm_m=(0.0, 0.0, 0.0))
    r = env.realise(60.0, 5000.0, seed=3, gaussian=True, max_frequency_hz=400.0)
    rec = est_mod.recording_from_realisation(r)
    return env, rec, est_mod.estimate(rec, segment=16384, max_frequency_hz=120.0)


def test_estimated_csd_within_its_confidence_bounds(synthetic):
    env, _, e = synthetic
    assert [round(f, 1) for f, _ in e.lines] == [4.4, 13.2, 26.4, 39.6, 52.8]
    assert 2 * 35 * 0.9 < e.dof < 2 * 35  # 35 half-overlapping Hann segments: (300000 - 8192) // 8192
    off = ~e.line_bins & (e.frequency_hz > 3) & (e.frequency_hz < 90)
    truth = env.csd_hz(e.frequency_hz[off])
    auto = np.real(np.einsum("kii->ki", truth))
    inside = (auto >= e.auto_low[off]) & (auto <= e.auto_high[off])
    assert 0.92 < inside.mean() < 0.98, inside.mean()  # 95 % bounds
    sd_re, sd_im = e.cross_sd()
    iu = np.triu_indices(6, 1)
    z_re = (np.real(e.csd_hz[off]) - np.real(truth))[:, iu[0], iu[1]] / sd_re[off][:, iu[0], iu[1]]
    assert 0.92 < np.mean(np.abs(z_re) < 1.96) < 0.98
    quoted = (
        f"95 % bounds: {100 * inside.mean():.1f} % of {inside.size} (bin, channel) pairs;",
        f"within 1.96 sd: {100 * np.mean(np.abs(z_re) < 1.96):.1f} % of {z_re.size};",
        f"ν = {', '.join(f'{d:.1f}' for d in e.line_dof)} (1P … 12P) against the floor's {e.dof:.1f}",
        f"for 35 Hann segments at half overlap ν = {e.dof:.1f} (not 70; 36 segments give {_nu(36):.1f})",
        f"(df {e.df_hz:.3f} Hz)",
    )
    for text in quoted:
        assert text in _DOC, text


def test_sepp_from_the_estimate_within_its_propagated_uncertainty(synthetic):
    env, _, e = synthetic
    sysd = system_mod.load_system("sdg1", loop_override="25hz")
    grid = env.grid_rad_s()
    truth = cal.apply_map(cal.grid_map(sysd, grid), env.csd_hz(grid / (2 * math.pi)) / (2 * math.pi))
    x, s, is_line = e.nodes()
    nm = cal.node_map(sysd, cal.Support(x, np.ones(len(x), bool), is_line))
    got = cal.evaluate(nm, s)
    # the same through the written environment and sepp.predict_system_errors
    ee = e.environment()
    pred = sepp.predict_system_errors(sysd, ee.spectrum())
    assert got[("sensor", "cross_coupling", 1)] == pytest.approx(pred.sensor_drift_rad_s["cross_coupling"][1], rel=1e-9)
    z = {}
    for key, c in nm.coef.items():
        sd = est_mod.functional_sd(e, c)
        if sd > 1e-6 * max(abs(truth[key]), 1e-300) and abs(truth[key]) * cal.BLOCK_SCALE[key[0]] > 1e-3:
            z[key] = (got[key] - truth[key]) / sd
    for ax, c in nm.variance.items():
        v = float(np.real(np.sum(c * s)))
        sd = nm.asymmetry_gain[ax] * est_mod.functional_sd(e, c) / (2 * math.sqrt(v))
        z[("sensor", cal.ASYMMETRY, ax)] = (
            got[("sensor", cal.ASYMMETRY, ax)] - truth[("sensor", cal.ASYMMETRY, ax)]
        ) / sd
    assert len(z) >= 20
    assert max(abs(v) for v in z.values()) < 3.0, z
    # two-sided: an sd inflated 1.8 times (rms z 0.63 -> 0.35) fails as a deflated one does; the sd
    # itself is held to closed forms with hand-written constants in the test below
    assert 0.35 < math.sqrt(np.mean([v * v for v in z.values()])) < 1.5
    top = max(z, key=lambda k: abs(z[k]))
    text = (
        f"{len(z)} rows, largest |z| {abs(z[top]):.2f} ({top[1].replace('_', ' ')} {'xyz'[top[2]]}), "
        f"rms z {math.sqrt(np.mean([v * v for v in z.values()])):.2f}"
    )
    assert text in _DOC, text  # docs/environment.md E-12
    readme = " ".join((Path(__file__).resolve().parents[1] / "docs" / "commands.md").read_text().split())
    assert f"the estimate lie within {abs(z[top]):.1f} sd of its propagated uncertainty" in readme


def test_functional_sd_against_closed_forms(synthetic):
    """Not through the code's own formula: one floor bin's auto-spectrum has sd S_aa / sqrt(K_eff)
    (a chi-square of nu = 2 K_eff); a sum over a run of adjacent floor bins adds the Hann window's
    bin correlations, written here by hand: |rho|^2 = 4/9 one bin apart, 1/36 two apart, 0 three
    apart (E-10). A factor 2 in the sd, or a correlation left out, fails it."""
    _, _, e = synthetic
    x, s, is_line = e.nodes()
    k_eff = e.dof / 2
    run = np.nonzero((x > 60.0) & (x < 90.0))[0]  # floor bins, no line within
    assert not np.any(is_line[run[0] - 3 : run[-1] + 4]) and np.all(np.diff(run) == 1)
    for a in (0, 4):
        one = np.zeros(s.shape, complex)
        one[run[5], a, a] = 1.0
        assert est_mod.functional_sd(e, one) == pytest.approx(np.real(s[run[5], a, a]) / math.sqrt(k_eff), rel=1e-12)
        c = np.zeros(s.shape, complex)
        c[run, a, a] = 1.0
        p = np.real(s[run, a, a])
        var = np.sum(p * p) + 2 * (4 / 9) * np.sum(p[:-1] * p[1:]) + 2 * (1 / 36) * np.sum(p[:-2] * p[2:])
        assert est_mod.functional_sd(e, c) == pytest.approx(math.sqrt(var / k_eff), rel=1e-6)


def test_recording_csv_round_trip_and_refusals(tmp_path, synthetic):
    _, rec, _ = synthetic
    short = est_mod.Recording(rec.time_s[:2000], rec.channels[:2000], rec.sample_rate_hz)
    p = est_mod.write_recording(tmp_path / "rec.csv", short)
    back = est_mod.read_recording(p)
    assert np.array_equal(back.channels, short.channels) and back.sample_rate_hz == pytest.approx(5000.0)
    # a file numpy's parser does not take (a quoted cell, a comment line) is read row by row, the same bits
    lines = p.read_text().splitlines()
    odd = tmp_path / "odd.csv"
    odd.write_text(
        "\n".join([lines[0], "# a comment", f'"{lines[1].split(",")[0]}",' + lines[1].split(",", 1)[1], *lines[2:]])
    )
    assert np.array_equal(est_mod.read_recording(odd).channels, short.channels)
    with pytest.raises(est_mod.EstimateError, match="segment"):
        est_mod.estimate(back, segment=10**6)
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,W_x\n0,1\n")
    with pytest.raises(est_mod.EstimateError, match="header"):
        est_mod.read_recording(bad)


@pytest.fixture(scope="module")
def part_written(synthetic, tmp_path_factory):
    """The synthetic recording's first 10 s as a recording CSV: (the recording, its path)."""
    _, rec, _ = synthetic
    part = est_mod.Recording(rec.time_s[:50000], rec.channels[:50000], rec.sample_rate_hz)
    return part, est_mod.write_recording(tmp_path_factory.mktemp("part") / "rec.csv", part)


def test_cli_env_estimate_writes_a_loadable_environment(tmp_path, part_written):
    from tdfg.cli import main

    part, p = part_written
    out = tmp_path / "env.csv"
    assert main(["env", "estimate", str(p), "-o", str(out), "--segment", "4096", "--max-hz", "100"]) == 0
    env = environment.load_environment(str(out))
    assert env.rms()["W_x"] == pytest.approx(float(np.std(part.channels[:, 0])), rel=0.1)
    assert main(["env", "estimate", str(p)]) == 2


def test_cli_env_estimate_confidence_writes_bounds_and_each_row_s_sd(tmp_path, part_written, capsys):
    """--confidence 0.9: the bounds file holds the estimate's own bounds at 0.9 (chi-square of nu,
    recomputed here), and each SEPP row's value is sepp's from the environment written."""
    import json

    from scipy import stats

    from tdfg.cli import main

    _, p = part_written
    out = tmp_path / "env.csv"
    argv = ["env", "estimate", str(p), "-o", str(out), "--segment", "4096", "--max-hz", "100", "--confidence", "0.9"]
    assert main([*argv, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    rows = np.loadtxt(tmp_path / "env.bounds.csv", delimiter=",", comments="#", skiprows=2)
    nu = summary["degrees_of_freedom"]
    auto = rows[:, 1]
    assert np.allclose(rows[:, 2], nu * auto / stats.chi2.ppf(0.95, nu), rtol=1e-12)
    assert np.allclose(rows[:, 3], nu * auto / stats.chi2.ppf(0.05, nu), rtol=1e-12)
    pred = sepp.predict_system_errors(system_mod.load_system("sdg1"), environment.load_environment(str(out)).spectrum())
    got = {r["row"]: r for r in summary["rows"]}["sensor.cross_coupling.y"]
    assert got["value"] == pytest.approx(pred.sensor_drift_rad_s["cross_coupling"][1] * 3600 * 180 / math.pi, rel=1e-9)
    assert 0 < got["sd"] < abs(got["value"])


def test_a_periodic_recording_as_motion_has_the_realisation_s_lines():
    """realisation_of: the recording's DFT lines are the realisation's own (one whole period)."""
    env = dataclasses.replace(environment.load_environment("ch46c"), lever_arm_m=(0.0, 0.0, 0.0))
    r = env.realise(0.2, 5000.0, seed=4, max_frequency_hz=300.0)
    back = est_mod.realisation_of(est_mod.recording_from_realisation(r), max_frequency_hz=300.0)
    assert np.array_equal(back.frequency_hz, r.frequency_hz)
    scale = np.max(np.abs(r.phasors), axis=0)
    assert np.max(np.abs(back.phasors - r.phasors) / scale) < 1e-10
    assert np.max(np.abs(back.rate_rad_s - r.rate_rad_s)) < 1e-12 * np.max(np.abs(r.rate_rad_s))
    t = r.time_s[10:20]
    assert np.allclose(back.interval_means(t, 2e-4), r.interval_means(t, 2e-4), rtol=0, atol=1e-10 * scale.max())

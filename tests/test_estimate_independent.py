"""tdfg.estimate on a recording no part of tdfg made: a numpy-only generator with an exact CSD.

Six white-noise inputs through a 6 x 6 matrix of short FIR filters with delays (each output a sum
of delayed, decaying cosine-tapered responses) plus two sinusoids, one on the rates W_x, W_z and
one on the forces f_x, f_z. The process is stationary with the exact one-sided CSD
S(f) = (2 / fs) H(f) H(f)^H, H(f) = sum_n h[n] exp(-2 pi i f n / fs) (S_ab = E[X_a X_b^*]), and
each sinusoid A_a cos(2 pi f0 t + phi_a) is a line of band CSD A_a A_b exp(i (phi_a - phi_b)) / 2.
The levels mix units as a vehicle does (rates ~1e-3 rad/s, forces ~1 m/s^2).
"""

from __future__ import annotations

import numpy as np
import pytest

from tdfg import estimate as est_mod

FS_HZ = 1000.0
N = 2**17
TAPS = 12
LINES = (  # (frequency Hz, amplitude per channel, phase rad per channel): off-bin frequencies
    (17.3, np.array([6e-3, 0, 4e-3, 0, 0, 0]), np.array([0.0, 0, 0.7, 0, 0, 0])),
    (61.7, np.array([0, 0, 0, 2.0, 0, 1.2]), np.array([0, 0, 0, 0.3, 0, -1.1])),
)


def _filters() -> np.ndarray:
    g = np.random.default_rng(5)
    h = np.zeros((6, 6, TAPS))
    for a in range(6):
        for b in range(6):
            if a == b or g.random() < 0.5:
                d = int(g.integers(0, 6))  # delay, samples
                k = np.arange(TAPS - d)
                h[a, b, d:] = (1.0 if a == b else 0.5 * g.standard_normal()) * np.exp(-k / 2.0) * np.cos(k * g.random())
    return h * np.array([6e-4, 4e-4, 3e-4, 0.2, 0.3, 0.4])[:, None, None]  # rad/s and m/s^2 per unit input


def exact_csd_hz(f_hz: np.ndarray) -> np.ndarray:
    """(k, 6, 6) the floor's exact one-sided CSD per Hz."""
    z = np.exp(-2j * np.pi * np.outer(f_hz, np.arange(TAPS)) / FS_HZ)
    hf = np.einsum("abn,kn->kab", _filters(), z)
    return (2 / FS_HZ) * hf @ np.conj(np.swapaxes(hf, 1, 2))


def exact_lines() -> list[tuple[float, np.ndarray]]:
    """Per sinusoid: its frequency, Hz, and band CSD (6, 6)."""
    return [(f0, 0.5 * np.outer(a * np.exp(1j * p), np.conj(a * np.exp(1j * p)))) for f0, a, p in LINES]


def generate(seed: int = 11) -> est_mod.Recording:
    rng = np.random.default_rng(seed)
    h = _filters()
    e = rng.standard_normal((N + TAPS, 6))
    x = np.zeros((N, 6))
    for a in range(6):
        for b in range(6):
            if np.any(h[a, b]):
                x[:, a] += np.convolve(e[:, b], h[a, b], mode="full")[TAPS : TAPS + N]
    t = np.arange(N) / FS_HZ
    for f0, amp, ph in LINES:
        x += amp[None, :] * np.cos(2 * np.pi * f0 * t[:, None] + ph[None, :])
    return est_mod.Recording(t, x, FS_HZ)


@pytest.fixture(scope="module")
def recording():
    return generate()


@pytest.fixture(scope="module")
def independent(recording):
    return recording, est_mod.estimate(recording, segment=4096, max_frequency_hz=200.0)


@pytest.fixture(scope="module")
def written(tmp_path_factory, recording):
    """The recording as a CSV and `tdfg env estimate rec.csv -o est.toml` of it (the files' folder)."""
    from tdfg.cli import main

    d = tmp_path_factory.mktemp("independent")
    p = est_mod.write_recording(d / "rec.csv", recording)
    assert main(["env", "estimate", str(p), "-o", str(d / "est.toml"), "--segment", "4096", "--max-hz", "200"]) == 0
    return d


def test_lines_of_an_independent_recording_within_1_percent_and_a_tenth_of_a_bin(independent):
    """Before the estimate was unit-free the rate line came back 3.0 % high, 0.80 bin off (the
    projection and the frequency weighting in mixed SI units); now 0.24 % and 0.000 bin."""
    _, e = independent
    assert len(e.lines) == 2
    for (f0, band), (ft, ct) in zip(e.lines, exact_lines()):
        assert abs(f0 - ft) < 0.1 * e.df_hz, (f0, ft)
        on = np.nonzero(np.real(np.diag(ct)) > 0)[0]
        off = np.nonzero(np.real(np.diag(ct)) == 0)[0]
        for a in on:
            assert np.real(band[a, a]) == pytest.approx(np.real(ct[a, a]), rel=0.01)
        a, b = on
        assert abs(band[a, b] / ct[a, b] - 1) < 0.01
        # a channel the line is not on keeps no more than the noise of its own floor over the
        # line's 9 bins: 3 sd of the interpolated floor, F / sqrt(K_eff) (on its own scale)
        floor_band = 9 * e.df_hz * np.real(np.diag(exact_csd_hz(np.array([ft]))[0]))
        assert np.all(np.real(band[off, off]) < 3 * floor_band[off] / np.sqrt(e.dof / 2))


def test_floor_of_an_independent_recording_within_its_bounds(independent):
    rec, e = independent
    truth = exact_csd_hz(e.frequency_hz)
    off = ~e.line_bins
    auto = np.real(np.einsum("kii->ki", truth))[off]
    inside = (auto >= e.auto_low[off]) & (auto <= e.auto_high[off])
    assert 0.93 < inside.mean() < 0.97, inside.mean()  # 95 % bounds, 12k (bin, channel) pairs
    sd_re, sd_im = e.cross_sd()
    iu = np.triu_indices(6, 1)
    for part, sd in ((np.real, sd_re), (np.imag, sd_im)):
        z = (part(e.floor_hz[off]) - part(truth[off]))[:, iu[0], iu[1]] / sd[off][:, iu[0], iu[1]]
        assert 0.93 < np.mean(np.abs(z) < 1.96) < 0.97
    # each channel's variance in the estimate's band (floor and lines) against the recording's own
    # there (its periodogram over the bins' edges): measured within 0.37 %, held to 0.5 % (before the
    # estimate was unit-free the rate channels of the line were 2.75 % high)
    var = np.real(np.einsum("kii->i", e.floor_hz)) * e.df_hz + sum(np.real(np.diag(b)) for _, b in e.lines)
    x = rec.channels - rec.channels.mean(axis=0)
    fr = np.fft.rfftfreq(len(x), 1 / FS_HZ)
    band = (fr > e.frequency_hz[0] - e.df_hz / 2) & (fr <= e.frequency_hz[-1] + e.df_hz / 2)
    own = 2 * np.sum(np.abs(np.fft.rfft(x, axis=0)[band]) ** 2, axis=0) / len(x) ** 2
    assert np.max(np.abs(var / own - 1)) < 0.005


def _exact_environment(df_hz: float):
    from tdfg import environment

    f = np.arange(1, 1601) * 0.125  # the floor on a grid finer than the estimate's bins, to 200 Hz (its --max-hz)
    floor = environment.from_csd(f, exact_csd_hz(f), name="exact")
    w = [environment.writing.line_width_hz(f0, df_hz) for f0, _ in exact_lines()]
    parts = tuple(environment.Part(f"{f0} Hz", environment.Peak(f0, wi), c) for (f0, c), wi in zip(exact_lines(), w))
    import dataclasses

    return dataclasses.replace(floor, parts=parts)


def test_env_estimate_toml_keeps_the_lines_for_sepp(written, independent, tmp_path):
    """`env estimate -o est.toml`: the sinusoids come back as [[peak]] lines, and sepp's asymmetry
    rows from it (lines=True, as `tdfg sepp` reads them) are within 1 % of the exact environment's;
    from the .csv (lines read as Gaussian) they are not. A suffix it cannot write, and a --max-hz
    that keeps no bins, are refused before anything is computed."""
    from tdfg import environment, sepp
    from tdfg import system as system_mod

    out = written / "est.toml"
    assert (written / "est.floor.csv").is_file()
    env = environment.load_environment(str(out))
    assert [round(x, 2) for x in env.peaks_hz] == [17.3, 61.7]
    sysd = system_mod.load_system("sdg1")
    exact = _exact_environment(FS_HZ / 4096)
    want = sepp.predict_system_errors(sysd, exact.spectrum(), lines=True).sensor_drift_rad_s["torquer_asymmetry"]
    got = sepp.predict_system_errors(sysd, env.spectrum(), lines=True).sensor_drift_rad_s["torquer_asymmetry"]
    assert np.all(np.abs(got / want - 1) < 0.01), got / want
    # the same estimate as a CSD table (what -o est.csv writes: tests/test_estimate.py)
    gauss = sepp.predict_system_errors(sysd, independent[1].environment().spectrum(), lines=True)
    assert np.max(np.abs(gauss.sensor_drift_rad_s["torquer_asymmetry"] / want - 1)) > 0.02
    # refused before computing, naming the option: a suffix, --max-hz, too many rows (on the
    # recording's first 4096 samples: the options are refused whatever the data)
    from tdfg import estimate_cli

    part = est_mod.write_recording(tmp_path / "part.csv", est_mod.Recording(*_head(independent[0], 4096)))
    for bad, why in (
        (["-o", str(tmp_path / "est.txt")], "suffix"),
        (["-o", str(out), "--max-hz", "0"], "--max-hz"),
        (["-o", str(out), "--max-hz", "nan"], "--max-hz"),
        (["-o", str(out), "--max-hz", "-5"], "--max-hz"),
        (["-o", str(out), "--max-hz", "1e-3"], "max_frequency_hz"),
    ):
        with pytest.raises(Exception, match=why):
            estimate_cli.cmd_estimate(_args(part, bad))


def _head(rec: est_mod.Recording, n: int) -> tuple:
    return rec.time_s[:n], rec.channels[:n], rec.sample_rate_hz


def _args(recording, extra):
    from tdfg.cli import build_parser

    argv = ["env", "estimate", str(recording), "--segment", "1024", *extra]
    return build_parser(argv).parse_args(argv)


def test_chain_recording_estimate_sepp_calibrate_to_the_printed_digits(written, tmp_path, capsys):
    """docs/identification.md: recording -> env estimate (.toml) -> sepp --table-out -> calibrate
    --tolerance-scale 0.5 -o fit.toml; every fitted entry rounds to its printed digits, the
    asymmetry's with its sign."""
    import json

    from tdfg import environment
    from tdfg.cli import main

    est, tab, fit = written / "est.toml", tmp_path / "table.toml", tmp_path / "fit.toml"
    assert main(["sepp", "--env", str(est), "--table-out", str(tab), "--json"]) == 0
    capsys.readouterr()
    args = ["calibrate", str(tab), "--harmonics", "17.3,61.7", "--broadband", "1:200:12", "--tolerance-scale", "0.5"]
    assert main([*args, "-o", str(fit), "--json"]) == 0
    out, err = capsys.readouterr()
    res = json.loads(out)
    assert "bounded only by the reader's plausibility limits" in err and "--max-force-rms" in err
    assert res["feasible"]
    for e in res["entries"]:
        if e["printed"] is not None:
            dec = 1 if e["entry"].startswith("accel") else 3
            assert round(e["model"], dec) == pytest.approx(e["printed"], abs=1e-12), e
    assert [round(f, 1) for f in environment.load_environment(str(fit)).peaks_hz] == [17.3, 61.7]

"""The Spectrum every analysis takes: its conjugation against scipy, its rule, its bookkeeping."""

import math

import numpy as np
import pytest
import scipy.signal

from tdfg import environment, sepp, trade, tradesim
from tdfg import loop as loop_mod
from tdfg.environment import EnvError, Spectrum

FS_HZ, PERIOD_S = 1000.0, 4.0


def _coherent_env(phase_rad: float = 1.0):
    """W_x and f_y fully coherent (rank one), f_y leading W_x by phase_rad, on a 5-50 Hz band."""
    return environment.from_dict(
        {
            "name": "coherent",
            "broadband": [
                {
                    "band_hz": [5.0, 50.0],
                    "rate_rms_rad_s": [0.01, 0.0, 0.0],
                    "force_rms_m_s2": [0.0, 1.0, 0.0],
                    "coherence": [{"pair": ["W_x", "f_y"], "magnitude": 1.0, "phase_rad": phase_rad}],
                }
            ],
        }
    )


def test_scipy_csd_is_the_conjugate():
    """scipy.signal.csd(x_a, x_b) estimates E[conj(X_a) X_b] = conj(S_ab) for tdfg's S_ab = E[X_a X_b^*].
    A rank-one part realised with unit eigen-amplitudes carries each bin's integrated spectrum
    exactly, and one whole period through a boxcar periodogram reads it back exactly: the sum of
    scipy's estimate over its bins is conj of the exact band integral to 1e-9 (measured 1e-13),
    and the Spectrum's trapezoid integral agrees with both to its grid's loss (1 - grid_fraction)."""
    env = _coherent_env()
    real = env.realise(PERIOD_S, FS_HZ, 3)
    x, y = real.rate_rad_s[:, 0], real.specific_force_m_s2[:, 1]
    n = len(x)
    f, p = scipy.signal.csd(x, y, fs=FS_HZ, window="boxcar", nperseg=n, detrend=False, scaling="density")
    got = np.sum(p) * (f[1] - f[0])
    exact = env.band_csd_hz()[0, 4]  # S_{W_x f_y} integrated over all frequencies
    assert abs(exact.imag) > 0.5 * abs(exact)  # the check resolves the sign of the quad-spectrum
    assert abs(got - np.conj(exact)) <= 1e-9 * abs(exact), (got, exact)
    assert abs(got - exact) > 0.5 * abs(exact)  # scipy's is not tdfg's own
    spectrum = env.spectrum()
    integral = spectrum.integrate(spectrum.values[:, 0, 4])
    loss = 1 - float(np.min(spectrum.grid_fraction))
    assert abs(integral - exact) <= (loss + 1e-6) * abs(exact), (integral, exact, loss)


def test_the_rule_the_views_and_the_refusals():
    env = environment.load_environment("ch46c")
    s = env.spectrum()
    assert s.values.shape == (len(s.grid_rad_s), 6, 6) and len(s.lines) == len(env.peaks_hz)
    assert np.array_equal(s.values, env.csd_hz(s.frequency_hz) / (2 * math.pi))
    assert np.allclose(s.values_hz(), env.csd_hz(s.frequency_hz), rtol=1e-12, atol=1e-15 * np.abs(s.values_hz()).max())
    # the grid keeps all but 1.2e-5 of the rates' variance; exact within the band below 100 Hz
    assert np.all(s.grid_fraction > 1 - 2e-5) and np.all(s.grid_fraction <= 1)
    np.testing.assert_allclose(
        s.variance_fraction(0.0, 2 * math.pi * 100.0), env.variance_fraction(0.0, 100.0), rtol=1e-12
    )
    # the trapezoid rule: its weights integrate a piecewise-linear function exactly
    g = s.grid_rad_s
    exact = 1.5 * (g[-1] ** 2 - g[0] ** 2) + (g[-1] - g[0])
    assert s.integrate(3.0 * g + 1.0) == pytest.approx(exact, rel=1e-12)
    assert s.weights @ (3.0 * g + 1.0) == pytest.approx(exact, rel=1e-12)  # the weights system_level uses
    assert Spectrum(g, s.values, weights=s.weights).integrate(3.0 * g + 1.0) == pytest.approx(exact, rel=1e-12)
    # a transform and the lines: T S T^T, and (1/2) U U^H with weight 1
    t = np.eye(6)[[1, 2, 0, 4, 5, 3]]
    assert np.array_equal(s.transformed(t).values[:, 0, 0], s.values[:, 1, 1])
    u = np.array([[1.0, 2j, 0, 0, 0, 0.5]])
    lines = Spectrum.of_lines(np.array([10.0]), u)
    assert lines.covariance()[0, 1] == pytest.approx(0.0) and lines.covariance()[0, 0] == pytest.approx(0.5)
    assert not s.without_lines().lines and s.without_lines().grid_fraction is not None
    with pytest.raises(EnvError, match="grid_rad_s"):
        Spectrum(g[::-1], s.values)
    with pytest.raises(EnvError, match="spectrum"):
        Spectrum(g, s.values[:-1])
    bad = s.values.copy()
    bad[3, 0, 0] = np.nan
    with pytest.raises(EnvError, match="NaN"):
        Spectrum(g, bad)
    with pytest.raises(ValueError):
        s.values[0, 0, 0] = 1.0  # frozen


def test_content_outside_the_grid_or_band_is_refused(sdg1):
    """A spectrum whose grid misses the upper half of ch46c (above 40 Hz) keeps 75 % of f_z's
    variance: sepp.predict_system_errors refuses it naming the loss, and takes it when told to."""
    env = environment.load_environment("ch46c")
    full = env.spectrum()
    keep = full.grid_rad_s < 2 * math.pi * 40.0
    cut = Spectrum(full.grid_rad_s[keep], full.values[keep], band_variance=full.band_variance)
    assert np.min(cut.grid_fraction) < 0.9
    system = sepp.default_system(sdg1, loop_mod.loop_preset("25hz", sdg1))
    with pytest.raises(sepp.SeppError, match="spectral prediction's grid carries only"):
        sepp.predict_system_errors(system, cut)
    accepted = cut.accepting_band_loss()
    for s in (accepted, accepted.without_lines(), accepted.positive(), accepted.transformed(np.eye(6))):
        assert s.accept_band_loss and not cut.accept_band_loss  # the mark survives what is made of it
    a = sepp.predict_system_errors(system, accepted).sensor_drift_rad_s
    b = sepp.predict_system_errors(system, Spectrum(cut.grid_rad_s, cut.values, accept_band_loss=True))
    assert all(np.array_equal(a[k], b.sensor_drift_rad_s[k]) for k in a)  # the mark changes no number
    with pytest.raises(sepp.SeppError, match="grid carries only"):
        sepp.predict_system_errors(system, accepted.accepting_band_loss(False))
    with pytest.raises(trade.TradeError, match="grid carries only"):
        trade.trade_sweep(env, sdg1, {"bandwidth_hz": [25.0]}, spectrum=cut)
    res = trade.trade_sweep(env, sdg1, {"bandwidth_hz": [25.0]}, spectrum=accepted)
    assert res.accept_band_loss and tradesim.multibody_tasks(res, sdg1, "ch46c", [0])[0].accept_band_loss


def test_an_environment_accepts_band_loss_in_one_place():
    """env.accepting_band_loss() is the one switch: its spectrum, its realisations (0.05 s of ch46c
    loses the 4.4 Hz 1P line) and a mounted copy's inherit it; the original still refuses."""
    env = environment.load_environment("ch46c")
    accepted = env.accepting_band_loss()
    assert accepted == env and accepted.spectrum().accept_band_loss and not env.spectrum().accept_band_loss
    with pytest.raises(EnvError, match="accepting_band_loss"):
        environment.realise_followable(env, 0.05, 1, [5000.0])
    real = environment.realise_followable(accepted, 0.05, 1, [5000.0])
    assert np.min(environment.realised_fraction(env, real)) < 0.99
    from tdfg import mount

    assert mount.mounted(accepted, mount.load_mount("docs/mount_offset.toml")).accept_band_loss


def test_the_realisation_a_loop_can_follow():
    """realise_followable keeps every line below the loop's max_motion_frequency_hz and refuses a
    period too short to carry the low rotor harmonics (naming the key)."""
    env = environment.load_environment("ch46c")
    rate = 5000.0  # the 25 Hz loop's
    real = environment.realise_followable(env, 1.2, 1, [rate])
    assert real.frequency_hz[-1] <= loop_mod.max_motion_frequency_hz(rate)
    assert real.sample_rate_hz == rate / 2 and real.period_s == pytest.approx(1.2)
    with pytest.raises(EnvError, match="the 0.05 s realisation of ch46c"):
        environment.realise_followable(env, 0.05, 1, [rate], key="--period")
    with pytest.raises(EnvError, match="--period: must be a positive"):
        environment.realise_followable(env, math.nan, 1, [rate], key="--period")


def test_trade_checks_what_the_command_line_checks(sdg1):
    env = environment.load_environment("harmonic")
    for rate in (math.nan, -1.0, math.inf):
        with pytest.raises(trade.TradeError, match="manoeuvre_rate_rad_s"):
            trade.trade_sweep(env, sdg1, {"bandwidth_hz": [25.0]}, manoeuvre_rate_rad_s=rate)
    with pytest.raises(trade.TradeError, match="period_s"):
        tradesim.MultibodyTask(sdg1, (), "harmonic", period_s=30.0)

"""The virtual test lab (tdfg.lab) against closed forms: the station's frames, the quasi-static
compliance against the sprung rotor, the multi-position and rate-table coefficients."""

import math

import numpy as np
import pytest

from tdfg import errormodel, loopfamily, theory
from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg.closedloop import ClosedLoop
from tdfg.lab import multiposition as mp
from tdfg.lab import ratetable as rt
from tdfg.lab import sheet
from tdfg.lab import station as st
from tdfg.model import ModelOptions
from tdfg.units import DEG_HR_PER_RAD_S

#: The report's Table 5.2-1: major compliance 1.42e-12 cm/dyne = 1.42e-9 m/N
ANCHOR_COMPLIANCE_M_PER_N = 1.42e-12 * 1e-2 / 1e-5


def test_station_frames():
    """ENU: the Earth's rate (0, W cos lat, W sin lat); a position's case axes; f = +g up."""
    s = st.Station(latitude_rad=math.radians(30.0))
    w = st.EARTH_RATE_RAD_S
    np.testing.assert_allclose(s.earth_rate_local(), [0, w * math.cos(math.radians(30)), w / 2], rtol=1e-15)
    p = st.position("x up", x="U", z="N")  # y = z x x = N x U = E
    np.testing.assert_allclose(p.rotation[:, 1], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(p.specific_force_case(s), [s.gravity_m_s2, 0, 0], atol=1e-12)
    np.testing.assert_allclose(p.earth_rate_case(s), [w / 2, 0, w * math.cos(math.radians(30))], atol=1e-18)
    with pytest.raises(st.LabError, match="orthogonal"):
        st.position("bad", x="U", z="U")
    with pytest.raises(st.LabError, match="latitude_rad"):
        st.Station(latitude_rad=2.0)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_table_rate_lines_and_window_mean(sign):
    """The table motion's rate is its lines (constant + the Earth rate turning at -w) and its
    exact window mean is the integral of the rate (Simpson over 2001 points)."""
    s = st.Station()
    m = st.table_rate(s, st.position("z up", x="E", z="U"), sign * 0.7)
    t = np.linspace(0.3, 0.45, 2001)
    rate = m.angular_rate(t)
    from_lines = sum(np.real(np.outer(np.exp(1j * w * t), u[:3])) for w, u in m.lines())
    np.testing.assert_allclose(rate, from_lines, atol=1e-17)
    from scipy.integrate import simpson

    mean = simpson(rate, x=t, axis=0) / (t[-1] - t[0])
    np.testing.assert_allclose(m.mean_rate_rad_s(0.3, 0.45), mean, atol=1e-16)
    np.testing.assert_allclose(np.gradient(rate, t, axis=0)[5:-5], m.angular_accel(t)[5:-5], atol=1e-11)


def test_quasi_static_compliance_matches_sprung(sdg1):
    """Where both run (K = diag(2, 2, 10) e-7 m/N: a 712 Hz mode, 70 steps a period at 2e-5 s), the
    quasi-static compliance torque m^2 (K f) x f and the sprung slides give the same anisoelastic
    drift at 45 degrees (f_x = f_z = g/sqrt 2): measured 1.4e-6 apart, and each within 2e-6 of the
    closed form m^2 (K_a - K_r) f_x f_z / H_c. Tolerance 1e-4 (the sprung rotor starts at its sag;
    released undisplaced it was 0.2 % off)."""
    g = sdg1.replace(rotor={"compliance_m_per_n": (2e-7, 2e-7, 1e-6)})
    loop = loop_mod.loop_preset("50hz", g)
    s = 9.80665 / math.sqrt(2)
    grav = (-s, 0.0, -s)
    drift = {}
    for model in ("sprung", "quasi_static"):
        cl = ClosedLoop(g, loop, ModelOptions(platform="driven", gravity_m_s2=grav, compliance_model=model))
        drift[model] = cl.run(mo.Motion(), 0.05).stats.mean_drift_rad_s
    closed = g.rotor.mass_kg**2 * 8e-7 * s * s / theory.scale_factor_n_m_s(g)
    assert errormodel.error_terms(g, loop, gravity_m_s2=grav)["compliance"].drift_rad_s[0] == pytest.approx(
        closed, rel=1e-12
    )
    assert drift["quasi_static"][0] == pytest.approx(drift["sprung"][0], rel=1e-4)
    assert drift["quasi_static"][0] == pytest.approx(closed, rel=1e-4)
    assert abs(drift["sprung"][1]) < 1e-4 * closed


@pytest.fixture(scope="module")
def unbalanced(sdg1):
    """The SDG-1 with its rotor's centre of mass 1 um above the support and the report's major
    compliance along the spin axis, through the short multi-position test (12 positions,
    0.02 s windows after the loop's 0.108 s settling, 50 Hz loop)."""
    g = sdg1.replace(rotor={"com_offset_m": 1e-6, "compliance_m_per_n": (1e-15, 1e-15, ANCHOR_COMPLIANCE_M_PER_N)})
    loop = loop_mod.loop_preset("50hz", g)
    station = st.Station(window_s=0.02)
    return g, station, mp.run(g, loop, station, kind="short")


def _coef(res, symbol):
    return next(c for c in res.coefficients if c.symbol == symbol)


def test_anchor_arithmetic():
    """Table 5.2-1: m = 250 g, H = 8.84e5 g cm^2/s, K = 1.42e-12 cm/dyne 'corresponds to 0.02
    deg/hr/g^2': m^2 K g^2 / H = 0.0199 deg/hr/g^2 (with the rotor's H; SI throughout)."""
    m, h = 0.25, 8.84e5 * 1e-7
    d = m * m * ANCHOR_COMPLIANCE_M_PER_N * 9.80665**2 / h * DEG_HR_PER_RAD_S
    assert d == pytest.approx(0.0199, abs=5e-5)
    assert round(d, 2) == 0.02


def test_multiposition_mass_unbalance(unbalanced):
    """D_x(x) = D_y(y) = -m dz g / H_c (the report's 4.2-3, 4.2-4): measured 1 + 9.2e-7 and
    1 + 9.0e-7 (-2.5e-11 rad/s, standard errors 1.5e-11 and 1.0e-11; 1 + 8e-9 over 0.05 s windows);
    the cross terms D_x(y), D_y(x) and the spin-axis terms stay at the floor."""
    g, station, res = unbalanced
    expect = -g.rotor.mass_kg * 1e-6 * station.gravity_m_s2 / theory.scale_factor_n_m_s(g)
    assert expect < 0  # centre of mass above the support: f along +x gives a negative x drift
    assert mp.explicit(g, station)["mass_unbalance_rad_s_per_g"] == pytest.approx(expect, rel=1e-14)
    for sym in ("D_x(x)", "D_y(y)"):
        c = _coef(res, sym)
        assert abs(c.value - expect) <= 3 * c.std_error + 1e-4 * abs(expect), (sym, c.value, expect)
        assert c.agrees()
    for sym in ("D_x(y)", "D_y(x)", "D_x(z)", "D_y(z)"):
        assert abs(_coef(res, sym).value) < 1e-5 * abs(expect), sym


def test_multiposition_anisoelastic_anchor(unbalanced):
    """D_x(xz) = D_y(yz) = m^2 (K_a - K_r) g^2 / H_c = 0.0198 deg/hr/g^2 (H_c with the gimbals,
    0.8 % above the rotor's H); measured within its fit's standard error (3.7e-4 of it)."""
    g, station, res = unbalanced
    expect = mp.explicit(g, station)["anisoelastic_rad_s_per_g2"]
    assert expect * DEG_HR_PER_RAD_S == pytest.approx(0.0198, abs=1e-4)
    for sym in ("D_x(xz)", "D_y(yz)"):
        c = _coef(res, sym)
        assert c.std_error < 3e-3 * expect
        assert abs(c.value - expect) <= 3 * c.std_error + 1e-3 * abs(expect), (sym, c.value, expect)
    assert all(c.agrees() for c in res.coefficients), [c.symbol for c in res.coefficients if not c.agrees()]
    assert res.fit.condition_number < 20
    assert res.earth_check_rad_s < 1e-9  # the driven case turns with the Earth


def test_positions_refuse_an_unidentifiable_set():
    s = st.Station()
    with pytest.raises(st.LabError, match="rank"):
        mp.fit(mp.design_matrix(s, mp.positions("short")[:6]), np.zeros((6, 2)))


@pytest.fixture(scope="module")
def table(sdg1):
    """1 % above tune, torquer asymmetry 1e-4, 50 Hz loop: two rates each way per mount, 0.02 s
    windows after the speed loop's 0.127 s settling."""
    g = sdg1.replace(motor={"spin_rate_rad_s": 1.01 * sdg1.motor.spin_rate_rad_s})
    loop = loop_mod.loop_preset("50hz", g, scale_factor_asymmetry=1e-4)
    station = st.Station(window_s=0.02)
    return g, loop, rt.run(g, loop, station, fractions=(0.3, 1.0))


def test_rate_table_asymmetry_and_misalignment(table):
    """Asymmetry (S+ - S-)/S = -a on x, +a on y (M_act = M (1 +- a/2), measured 0.99966 of it); the
    detuning spring
    K = k - J N^2 reads as a cross-axis sensitivity M_yx = -M_xy (the report's 4.3-10); the rate
    about the spin axis gives none. Each within its tolerance of the closed form."""
    g, loop, res = table
    a = _coef(res, "A_x")
    assert a.value == pytest.approx(-1e-4, rel=1e-3)
    assert _coef(res, "A_y").value == pytest.approx(1e-4, rel=1e-3)
    mx, my = _coef(res, "M_yx"), _coef(res, "M_xy")
    for c in (mx, my):  # measured 1.0017, 1.0018 here (standard error 7.5 %; 1.0007 over 0.04 s)
        assert c.ratio() == pytest.approx(1.0, abs=0.02) and c.agrees(), (c.symbol, c.value, c.predicted)
    assert mx.value * my.value < 0
    assert abs(_coef(res, "M_xz").value) < 1e-3 * abs(mx.value)
    for sym in ("L_x", "L_y"):  # the spin load's cubic with SL-3: 0.9999, 0.9989 (se 1.5 %; 1.0049, 1.0038 without)
        c = _coef(res, sym)
        assert c.tolerance is not None and c.agrees(), (sym, c.value, c.predicted)
    bad = [c.symbol for c in res.coefficients if c.agrees() is False]
    assert not bad, bad


def test_sheet_writes_all_three(tmp_path):
    c = [sheet.Coefficient("t", "drift", "D", "g2", 1e-7, 1e-10, 1.0001e-7, 1e-9)]
    paths = sheet.write(tmp_path, "s", "title", {"latitude_deg": 45.0}, c, 9.80665)
    assert [p.name for p in paths] == ["s.md", "s.json", "s.csv"]
    assert "deg/hr/g^2" in paths[0].read_text() and "# latitude_deg: 45.0" in paths[2].read_text()
    assert c[0].ratio() == pytest.approx(1 / 1.0001) and c[0].agrees()


def test_cli_refuses_unknown_test(capsys):
    """In process (``python -m tdfg.cli`` itself runs in tests/test_runner.py): exit 2, one line
    naming the test and the known ones."""
    from tdfg import cli

    try:
        rc = cli.main(["lab", "bogus"])
    except SystemExit as exc:  # argparse's own exit
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2
    assert err.strip().count("\n") == 0 and "bogus" in err and "multiposition" in err


def test_noise_off_by_default_and_refused_when_bad(sdg1):
    """No [noise] table: no noise (the description is the same gyro); a negative density is refused."""
    from tdfg import gyro as gyro_mod

    assert not sdg1.noise.any()
    with pytest.raises(gyro_mod.GyroError, match="noise.torquer_psd_n2_m2_per_hz"):
        sdg1.replace(noise={"torquer_psd_n2_m2_per_hz": -1.0})


def _held_torque_drift_psd(gyro, loop, f_hz, s_n2m2_per_hz, output_rate_hz):
    """(n, 2, 2) one-sided density matrix, (rad/s)^2/Hz, of the drift series (x, y) that a white
    torque on the rotor about the case axes (one-sided density S on each axis, independent, held
    over each loop sample, as tdfg.controlperiod.NoiseSources draws it) gives at the frequencies
    f_hz, exact for the sampled-data loop (the model of tdfg.loop.sampled_increment_response).

    Derivation. The held torque e[k] enters the rotor where the applied torque M[k] enters:
    x[k+1] = Ad x[k] - Bd (M[k] + e[k]) with M = D(z) C x (controller and delay, z = e^{sT}), so
    x = -(z - Ad + Bd D C)^-1 Bd e and the indicated increment per sample is
    h(z) e = R D C x T / H_c. The drift over an output interval of L samples sums L increments,
    b(z) = sum_{l<L} z^-l, and keeps every L-th: the decimated series' two-sided density is the sum
    over the L images f + a / T_out of (S / 2) |b h|^2 (S / 2: e's two-sided density, its variance
    S / (2T) per sample times T); over T_out^2 a rate, doubled one-sided. At low frequency
    h -> T / H_c and b -> L: S / H_c^2, the closed form N = sqrt(S / 2) / H_c rests on."""
    n = gyro.spin_rate(None)
    ac, bc = loop_mod.plant_state_space(gyro, n)
    t = loop.sample_period_s
    ad, bd = loop_mod.zoh(ac, bc, t)
    c = np.hstack([np.eye(2), np.zeros((2, 2))])
    per = int(round(1.0 / (output_rate_hz * t)))
    t_out = per * t
    disc = loop_mod.discretise(loop)
    hc = theory.scale_factor_n_m_s(gyro)
    out = np.zeros((len(f_hz), 2, 2), complex)
    for i, f in enumerate(f_hz):
        for a in range(per):
            z = np.exp(2j * math.pi * (f + a / t_out) * t)
            dz = disc.transfer(z) * z ** (-loop.delay_samples)
            h = -loop_mod.R2 @ dz @ c @ np.linalg.solve(z * np.eye(4) - ad + bd @ dz @ c, bd) * t / hc
            hb = h * sum(z ** (-m) for m in range(per))
            out[i] += 0.5 * s_n2m2_per_hz * hb @ hb.conj().T
    return 2 * out / t_out**2


def _spectral_ratio(y, gyro, loop, s_n2m2_per_hz, rate_hz):
    """The drift series' periodogram over the model density (_held_torque_drift_psd), averaged
    over both axes and every bin 0 < f < rate/2, and the equivalent degrees of freedom of that
    mean. Each bin of each axis is exponential with mean 1 (two degrees of freedom); the axes of a
    bin are correlated by their coherence g^2, which the variance 2 + 2 g^2 of their sum carries
    (Satterthwaite: for K bins, nu = 4 K^2 / (K + sum g^2))."""
    n = len(y)
    f = np.fft.rfftfreq(n, 1.0 / rate_hz)
    sel = (f > 0) & (f < 0.5 * rate_hz)
    per = 2 * np.abs(np.fft.rfft(y - y.mean(axis=0), axis=0)[sel]) ** 2 / (n * rate_hz)
    p = _held_torque_drift_psd(gyro, loop, f[sel], s_n2m2_per_hz, rate_hz)
    px, py = p[:, 0, 0].real, p[:, 1, 1].real
    coh = np.abs(p[:, 0, 1]) ** 2 / (px * py)
    k = int(sel.sum())
    ratio = float(np.mean(per / np.column_stack([px, py])))
    return ratio, 4 * k * k / (k + float(np.sum(coh)))


#: The spectral check's two-sided confidence: the periodogram's mean ratio to the model density must
#: lie in this chi-squared interval of its degrees of freedom.
SPECTRAL_CONFIDENCE = 0.999


def test_random_drift_angle_random_walk(sdg1):
    """A white torque on the rotor of density S (the torquer's error; the rotor torque noise alone)
    against its closed forms, on 0.5 s records of the 50 Hz loop at 2e-5 s.

    The spectral check, with the power: the drift series' periodogram over the exact sampled-loop
    density (_held_torque_drift_psd: S / H_c^2 below the bandwidth) averaged over both axes and
    every bin below the output's Nyquist frequency, within its 99.9 % chi-squared interval
    (_spectral_ratio: 2 x 249 bins, 878 degrees of freedom, the interval 0.850 ... 1.165).
    Measured 0.992 (torquer) and 1.005 (rotor); the density x sqrt 2 reads 1.40, x 1/sqrt 2 0.70.
    The density holds across the band (five 1 s records pooled, per band 0-25 / 25-50 / 50-100 /
    100-200 / 200-300 / 300-400 / 400-500 Hz: 0.91 / 0.88 / 1.05 / 0.97 / 0.98 / 1.00 / 0.99,
    each within 1.5 of its standard deviation 0.065 ... 0.032), so the whole band carries power.
    The product's closed form N = sqrt(S/2)/H_c against that white level (N^2 = S_y / 2 for white
    rate noise of one-sided density S_y), within the square root of the same interval, and by
    hand. The product's verdict: N inside the 95 % interval of the Allan deviation at 0.108 s (a
    short record's wide interval: measured 1.28 / 1.26 and 0.81 / 1.12 of N on x / y), and that
    interval's standard error. Same seed, same series, bit for bit (0.01 s after the settling)."""
    from scipy import stats

    from tdfg.lab import noise

    s = 2e-14
    rate = noise.OUTPUT_RATE_HZ
    q = ((1 - SPECTRAL_CONFIDENCE) / 2, (1 + SPECTRAL_CONFIDENCE) / 2)
    for key in ("torquer_psd_n2_m2_per_hz", "rotor_torque_psd_n2_m2_per_hz"):
        g = sdg1.replace(noise={key: s, "seed": 5})
        loop = loop_mod.loop_preset("50hz", g)
        station = st.Station()
        y = noise.series(g, loop, station, 0.5)
        ratio, dof = _spectral_ratio(y, g, loop, s, rate)
        lo, hi = (float(stats.chi2.ppf(p, dof) / dof) for p in q)
        assert lo < ratio < hi, (key, ratio, dof, lo, hi)
        # as docs/lab.md quotes (seed 5; a density x sqrt 2 or x 1/sqrt 2 scales the ratio exactly so)
        assert (round(dof), round(lo, 3), round(hi, 3)) == (878, 0.850, 1.165)
        assert round(ratio, 3) == {"torquer_psd_n2_m2_per_hz": 0.992, "rotor_torque_psd_n2_m2_per_hz": 1.005}[key]
        coefs, _ = noise.analyse(g, loop, station, [y], True)
        checked = [c for c in coefs if c.tolerance is not None]  # N_x, N_y; the IEEE 952 rows: measured
        assert [c.symbol for c in checked] == ["N_x", "N_y"]
        hc = theory.scale_factor_n_m_s(g)
        for c in checked:
            assert c.agrees(), (key, c.symbol, c.value, c.predicted, c.note)
            # the product's closed form against the white level the periodogram measured
            assert math.sqrt(lo) < math.sqrt(ratio * s / 2) / hc / c.predicted < math.sqrt(hi), (key, c.predicted)
            assert c.predicted == pytest.approx(math.sqrt(s / 2) / hc, rel=1e-12)
            # the standard error is the 95 % interval's half-width over 1.96 (the note prints the
            # interval to 4 digits)
            lo95, hi95 = (float(v) for v in c.note.split("[", 1)[1].split("]", 1)[0].split(","))
            assert c.std_error == pytest.approx((hi95 - lo95) / (2 * 1.96), rel=2e-3), (c.std_error, lo95, hi95)
    np.testing.assert_array_equal(noise.series(g, loop, station, 0.01), noise.series(g, loop, station, 0.01))


def test_vibration_compliance_at_45_degrees(sdg1):
    """1 g at 10 Hz at 45 degrees in the x-z plane on a compliant rotor: m^2 dK <f_x f_z> / H_c
    (the error model, spin axis up in gravity) on x, within its tolerance (measured 1.0019 for the
    report's compliance over the full window)."""
    from tdfg.lab import vibration

    g = sdg1.replace(rotor={"compliance_m_per_n": (1e-15, 1e-15, 1e-7)})
    loop = loop_mod.loop_preset("50hz", g)
    station = st.Station(window_s=0.05)
    held = st.held(station, st.position("up", x="E", z="U"))
    m = held + vibration._linear(vibration.LINEAR_DIRECTIONS["xz"], 10.0)
    r = st.read(g, loop, station, m, 0.1, st.settle_time_s(g, loop, vibration.SETTLE_TIME_CONSTANTS))
    pred = sum(
        (
            t.drift_rad_s
            for n, t in errormodel.error_terms(g, loop, m, gravity_m_s2=(0, 0, -station.gravity_m_s2)).items()
            if n != "loop_lag"
        ),
        start=np.zeros(2),
    )
    assert pred[0] > 1e-7
    assert r.drift_fit_rad_s[0] == pytest.approx(pred[0], rel=5e-3)


def test_frequency_response_point(sdg1):
    """One point of the response test: gain and phase at the -3 dB frequency against the exact
    sampled closed loop, each within three standard errors of its phasor fit plus the time step's
    measured effect (50 Hz loop, 28.2 Hz, 0.05 s, 2e-5 s: measured |G_xx| +4.95e-5 of an 8.4e-5
    tolerance, arg G_xx -4.4e-6 of 3.1e-5 rad, |G_yx| +2.8e-5 of 4.6e-5; standard errors 3.5e-8
    and 4.9e-8 rad). The tolerance catches a loop gain 1 % off (the closed form of Fc, Fd x 1.01
    moves |G_xx| by 2.1e-3 and the phase by 2.5e-3 rad here: 25 and 80 tolerances) and a phase of
    the wrong sign."""
    import dataclasses

    from tdfg.lab import response

    loop = loop_mod.loop_preset("50hz", sdg1)
    f = loopfamily.closed_loop_bandwidth_hz(sdg1, loop)
    assert abs(loop_mod.closed_loop_response(sdg1, loop, f)[0, 0]) == pytest.approx(1 / math.sqrt(2), rel=1e-9)
    station = st.Station()
    out = response.phasor_run(sdg1, loop, station, f, 0.05)
    tol_g, tol_p, tol_y = response.response_tolerances(sdg1, loop, station, out)
    assert 0 < out["gain_xx_std_error"] < 1e-6 and 0 < out["phase_xx_std_error_rad"] < 1e-6
    g_th = response.exact_response(sdg1, loop, f)
    assert abs(abs(out["gain_xx"]) - abs(g_th[0, 0])) < tol_g
    assert abs(np.angle(out["gain_xx"]) - np.angle(g_th[0, 0])) < tol_p
    assert abs(abs(out["gain_yx"]) - abs(g_th[1, 0])) < tol_y
    bad = dataclasses.replace(
        loop, fc_num=tuple(1.01 * c for c in loop.fc_num), fd_num=tuple(1.01 * c for c in loop.fd_num)
    )
    g_bad = response.exact_response(sdg1, bad, f)
    assert abs(abs(out["gain_xx"]) - abs(g_bad[0, 0])) > 10 * tol_g
    assert abs(np.angle(out["gain_xx"]) - np.angle(g_bad[0, 0])) > 10 * tol_p
    assert abs(np.angle(np.conj(out["gain_xx"])) - np.angle(g_th[0, 0])) > 10 * tol_p


def test_phasor_fit_standard_error_against_monte_carlo():
    """phasor_fit's standard errors of a line's modulus and argument against a Monte Carlo: a line
    of amplitude 1 over 5 whole periods in white noise of sigma 0.01 (1000 samples): the textbook
    sigma sqrt(2/n) = 4.47e-4 for the modulus (and / amplitude for the argument), and the spread
    of 400 seeded realisations within 10 % of the mean reported standard error."""
    from tdfg.lab import response

    rng = np.random.default_rng(7)
    t = np.arange(1000) / 1000.0
    w = 2 * math.pi * 5.0
    fits = [
        response.phasor_fit(t, np.cos(w * t + 0.3) + 0.2 + 0.01 * rng.standard_normal(t.size), w) for _ in range(400)
    ]
    c = np.array([x[0] for x in fits])
    se_mod, se_arg = np.mean([x[1] for x in fits]), np.mean([x[2] for x in fits])
    assert se_mod == pytest.approx(0.01 * math.sqrt(2 / 1000), rel=0.02)
    assert se_arg == pytest.approx(0.01 * math.sqrt(2 / 1000), rel=0.02)
    assert np.std(np.abs(c), ddof=1) == pytest.approx(se_mod, rel=0.1)
    assert np.std(np.angle(c), ddof=1) == pytest.approx(se_arg, rel=0.1)
    assert np.mean(np.angle(c)) == pytest.approx(0.3, abs=3 * se_arg)  # c = a - i b: e^{i 0.3}


@pytest.fixture(scope="module")
def rate_step(sdg1):
    """A rate step of 0.05 of full scale (0.039 rad/s) about case x, 25 Hz loop, read 0.1 s (12 time
    constants of the slowest closed-loop pole)."""
    from tdfg.lab import step

    loop = loop_mod.loop_preset("25hz", sdg1)
    w = step.STEP_SHARE * rt.full_scale_rad_s(sdg1, loop)
    return w, step.run_step(sdg1, loop, st.Station(), w, st.settle_time_s(sdg1, loop), 0.1)


def test_rate_step_against_the_sampled_closed_loop(sdg1, rate_step):
    """Rise time, overshoot, 2 % settling and final value of the simulated step against the sampled
    closed loop of the averaged rotor model driven by the measured case rate
    (tdfg.lab.step.linear_response), each within its tolerance (step.tolerances: the time step's
    measured effect). Measured at 2e-5 s: rise -0.593 us of 15.72 ms (tolerance 0.84 us),
    overshoot -1.5e-6 (3.2e-6), settling -0.28 us, final -1e-7 of the step; the largest difference
    of the two responses 2e-4 of the step. Driven by the commanded step instead the rise read
    +7.2 us and the overshoot -9e-5, the same at 1e-5 s: the table lags its command by up to 3.2e-3
    of the step. Breaks caught here: the closed form's loop gain x 1.01 (rise, overshoot), its
    gyroscopic input H_c J W x 1.01 (final value), one loop sample more delay (rise time)."""
    import dataclasses

    from tdfg.lab import step

    w, out = rate_step
    sm, lm = out["simulated_metrics"], out["closed_form_metrics"]
    assert not out["faults"]
    assert 1e-3 < out["table_lag_max"] < 1e-2  # the reason the measured rate drives the closed form
    tol = step.tolerances(out, 2e-5)
    assert tol["rise_s"] == pytest.approx(0.0419 * 2e-5, rel=1e-12)
    assert lm["final"] == pytest.approx(w, rel=1e-4)  # scale factor one; the slowest pole's tail: -1.8e-5
    for key in ("rise_s", "overshoot", "settling_s", "final"):
        scale = w if key == "final" else 1.0
        assert abs(sm[key] - lm[key]) / scale < tol[key], (key, sm[key], lm[key], tol[key])
    assert 1e-3 < lm["overshoot"] < 0.05
    assert np.max(np.abs(out["simulated"] - out["closed_form"])) < 1e-3 * w
    # the breaks: the closed form recomputed on the same measured input with a wrong coefficient
    loop = loop_mod.loop_preset("25hz", sdg1)
    t = out["time_s"]
    rest = out["closed_form_input_rad_s"]
    bad_loops = {
        "loop gain x 1.01": dataclasses.replace(
            loop, fc_num=tuple(1.01 * c for c in loop.fc_num), fd_num=tuple(1.01 * c for c in loop.fd_num)
        ),
        "one sample more delay": dataclasses.replace(loop, delay_samples=loop.delay_samples + 1),
    }
    t_end = t + loop.sample_period_s
    before = (t_end > 0.5 * out["start_s"]) & (t_end <= out["start_s"] + 1e-12)

    def read(lp, gain=1.0):
        y = step.linear_response(sdg1, lp, step.RateStep(gain * w, 0, out["start_s"]), len(t), gain * rest)[:, 0]
        return step.metrics(t, y - np.mean(y[before]), out["start_s"], w)

    assert read(loop)["rise_s"] == pytest.approx(lm["rise_s"], abs=1e-12)
    for name, bad in bad_loops.items():
        m = read(bad)
        assert abs(sm["rise_s"] - m["rise_s"]) > 10 * tol["rise_s"], (name, m["rise_s"] - sm["rise_s"])
    m = read(bad_loops["loop gain x 1.01"])
    assert abs(sm["overshoot"] - m["overshoot"]) > 10 * tol["overshoot"], m["overshoot"] - sm["overshoot"]
    m = read(loop, 1.01)  # H_c J W x 1.01: the input the loop answers 1 % larger
    assert abs(sm["final"] - m["final"]) / w > 10 * tol["final"]


def test_vibration_sweep_frequencies(sdg1):
    """The sweep rises through N and 2N, each of them included; --quick keeps N and 2N."""
    from tdfg.lab import vibration

    n_hz = sdg1.motor.spin_rate_rad_s / (2 * math.pi)
    full = vibration.frequencies_hz(sdg1, False)
    hz = [f for _, f in full]
    assert hz == sorted(hz) and hz[0] < n_hz / 4 and hz[-1] > 2 * n_hz
    assert ("N", n_hz) in full and ("2N", 2 * n_hz) in full and ("0.9N", 0.9 * n_hz) in full
    assert [lab for lab, _ in vibration.frequencies_hz(sdg1, True)] == ["20 Hz", "N", "2N"]
    s = st.Station()
    assert vibration.case_fixed_linear_torque(sdg1, s)
    assert not vibration.case_fixed_linear_torque(sdg1.replace(rotor={"com_offset_m": 1e-7}), s)
    assert not vibration.case_fixed_linear_torque(sdg1.replace(rotor={"compliance_m_per_n": (1e-9, 2e-9, 1e-7)}), s)
    assert not vibration.case_fixed_linear_torque(sdg1, st.Station(compliance_model="sprung"))


@pytest.mark.parametrize("of_n", [1.0, 2.0])
def test_vibration_compliance_at_n_and_2n(sdg1, of_n):
    """At N and 2N a linear vibration still reaches an axisymmetric compliant rotor without a
    centre-of-mass offset only through the case-fixed torque m^2 (K_a - K_r) f_z (f_y, -f_x): the
    averaged model's m^2 dK <f_x f_z> / H_c holds (tdfg.lab.vibration.case_fixed_linear_torque).
    1 g at 45 degrees in x-z, 50 Hz loop, 12 loop time constants, 2 ... 4 periods: measured
    1 - 2.2e-4 at N, 1 - 1.1e-4 at 2N (standard error 1.5e-5; the same share at compliances 5e-8,
    1e-7, 2e-7 m/N, so linear in it); held to 5e-4 beyond three standard errors."""
    from tdfg.lab import vibration

    g = sdg1.replace(rotor={"compliance_m_per_n": (1e-15, 1e-15, 1e-7)})
    loop = loop_mod.loop_preset("50hz", g)
    station = st.Station()
    f = of_n * g.motor.spin_rate_rad_s / (2 * math.pi)
    m = st.held(station, st.position("up", x="E", z="U")) + vibration._linear(vibration.LINEAR_DIRECTIONS["xz"], f)
    r = st.read(g, loop, station, m, round(0.02 * f) / f, st.settle_time_s(g, loop))
    only = tuple(x for x in errormodel.MECHANISMS if x != "loop_lag")
    pred = sum(
        t.drift_rad_s
        for t in errormodel.error_terms(
            g, loop, m, gravity_m_s2=(0, 0, -9.80665), only=only, compliance_model=station.compliance_model
        ).values()
    )  # the station's quasi-static rotor (the sprung rotor's K_d(w) is 1 % above it at N: E-C2)
    assert pred[0] > 1e-6
    assert abs(r.drift_fit_rad_s[0] - pred[0]) <= 3 * r.std_error_rad_s[0] + 5e-4 * pred[0]
    assert abs(r.drift_fit_rad_s[1]) < 1e-4 * pred[0]


@pytest.mark.parametrize("window_s", [0.1, 1.0])
def test_null_gyro_reads_the_floor_and_gravity_stays_put(sdg1, window_s):
    """A gyro with no error source (the preset: balanced, rigid, tuned) held at 45 degrees in x-z
    reads the Earth's rate of its position to the floor at 0.1 and 1 s windows (50 Hz loop, 2e-5 s:
    measured 1.1e-11 and 5.4e-12 rad/s), and the case accelerometer reads the position's gravity
    R^T f, constant in case axes: within 1.05e-7 m/s^2 at both windows (the gravity update's
    sawtooth). With gravity held fixed in the world instead (Station(gravity_turns=False)) it read
    -5.6e-5 m/s^2 on x and z at the 0.1 s window and -2.2e-4 at 1 s, growing with the window."""
    loop = loop_mod.loop_preset("50hz", sdg1)
    station = st.Station(window_s=window_s)
    pos = st.tilted("x-z 45", st.position("up", x="E", z="U"), 1, math.pi / 4)
    r = st.read(sdg1, loop, station, st.held(station, pos))
    np.testing.assert_allclose(r.indicated_rate_rad_s, pos.earth_rate_case(station)[:2], rtol=0, atol=2e-11)
    np.testing.assert_allclose(r.specific_force_m_s2, pos.specific_force_case(station), rtol=0, atol=5e-7)
    assert r.true_rate_rad_s == pytest.approx(pos.earth_rate_case(station), abs=1e-12)  # driver: 3e-9 of it


def test_sheet_unit_factors_by_hand():
    """Each SI -> shown factor against a number written here: 1 rad/s = 206264.806 deg/hr
    (180/pi x 3600), 1 rad/sqrt(s) = 3437.747 deg/sqrt(hr) (180/pi x 60), 1 rad/s/sqrt(s) =
    1.2375888e7 deg/hr/sqrt(hr) (206264.806 x 60), 1 rad = 206264.806 arcsec, 1 rad/s = 0.1591549 Hz,
    1 rad = 57.29578 deg, and per g the standard 9.80665 m/s^2 whatever the station's gravity."""
    hand = {
        "drift": ("deg/hr", 206264.80625),
        "g": ("deg/hr/g", 206264.80625),
        "g2": ("deg/hr/g^2", 206264.80625),
        "ppm": ("ppm", 1e6),
        "arcsec": ("arcsec", 206264.80625),
        "rad_s_hz": ("Hz", 0.15915494309),
        "hz": ("Hz", 1.0),
        "deg": ("deg", 57.295779513),
        "deg_per_sqrt_hr": ("deg/sqrt(hr)", 3437.7467708),
        "deg_hr_per_sqrt_hr": ("deg/hr/sqrt(hr)", 12375888.375),
        "deg_hr_per_g2_rms": ("deg/hr per g^2", 206264.80625 * 96.1703842225),
    }
    for gravity in (9.80665, 1.0):
        for kind, (unit, factor) in hand.items():
            u, f = sheet.unit_factor(kind, gravity)
            assert u == unit and f == pytest.approx(factor, rel=1e-9), kind
    c = sheet.Coefficient("t", "q", "D", "g", -2.758e-6, 1e-10, -2.758e-6, 1e-9)
    row = c.shown(1.0)
    assert row["value"] == pytest.approx(-2.758e-6 * 206264.80625, rel=1e-9) and row["unit"] == "deg/hr/g"


def test_design_matrix_per_standard_g():
    """At a station gravity of 1 m/s^2 the regressors are 1/9.80665 of a g (the coefficients per g)."""
    a = mp.design_matrix(st.Station(gravity_m_s2=1.0), [st.position("x up", x="U", z="N")])
    assert a[0, 1] == pytest.approx(1 / 9.80665, rel=1e-12) and a[0, 7] == pytest.approx(1 / 9.80665**2, rel=1e-12)


def test_measured_only_rows_show_no_ratio_and_no_verdict():
    """A row without a tolerance (no closed form, or an incomplete one) has no ratio and no verdict,
    in the console ("measured") and in the Markdown sheet."""
    c = sheet.Coefficient("t", "q", "D", "drift", 1e-7, 1e-10, 2e-7, None, "measured only")
    assert c.ratio() is None and c.agrees() is None
    rows = sheet.rows([c], 9.80665)
    assert "measured" in sheet.console_table(rows) and " NO" not in sheet.console_table(rows)
    md = sheet.markdown("t", {}, [c], 9.80665)
    assert "| measured" in md and "NO" not in md


def test_lab_csv_rows_have_the_header_cell_count(tmp_path):
    """lab.csv: one '# key: value' line per condition (lists on one line), then every row the
    header's cell count."""
    import csv

    c = [sheet.Coefficient("t", "q, with a comma", "D", "g2", 1e-7, 1e-10, 1.0001e-7, 1e-9, "a note")]
    paths = sheet.write(tmp_path, "s", "title", {"tests": ["a", "b"], "latitude_deg": 45.0}, c, 9.80665)
    text = paths[2].read_text()
    head = [x for x in text.splitlines() if x.startswith("#")]
    assert head == ['# tests: ["a", "b"]', "# latitude_deg: 45.0"]
    body = list(csv.reader([x for x in text.splitlines() if not x.startswith("#")]))
    assert len({len(r) for r in body}) == 1 and len(body) == 2
    md = paths[0].read_text()
    assert '- tests: ["a", "b"]\n' in md  # the Markdown list keeps one line per condition


def test_rate_table_pair_standard_error_by_hand():
    """The mean of two independent readings with standard errors 3 and 4 has standard error 2.5."""
    se = np.array([[3.0, 6.0], [4.0, 8.0]])
    np.testing.assert_allclose(rt.pair_std_error(se), [[2.5, 5.0]], rtol=1e-15)
    np.testing.assert_allclose(rt.pair_mean(np.array([[1.0], [2.0]])), [[1.5]], rtol=1e-15)


def test_step_metrics_of_a_first_order_response():
    """step.metrics on 1 - exp(-t/tau) (no overshoot): rise 10-90 % = tau ln 9, 2 % settling =
    tau ln 50, both written here, not through the code under test (tau = 8 ms, 5 kHz samples:
    the linear interpolation's error below 1e-6 s)."""
    from tdfg.lab import step

    tau, w = 8e-3, 0.04
    t = np.arange(0.0, 0.2, 2e-4)
    y = np.where(t >= 0.01, w * (1 - np.exp(-(t - 0.01) / tau)), 0.0)
    m = step.metrics(t, y, 0.01, w)
    assert m["rise_s"] == pytest.approx(tau * math.log(9.0), abs=1e-6)
    assert m["settling_s"] == pytest.approx(tau * math.log(50.0), abs=1e-6)
    assert abs(m["overshoot"]) < 1e-9 and m["final"] == pytest.approx(w, rel=1e-9)


def test_cli_refuses_unbounded_work_and_an_empty_out(tmp_path, capsys):
    """The whole lab's work is estimated before any run: --timestep 1e-7 (5.1e8 steps for the full
    lab) is refused with one line naming --max-steps, which `lab` takes; --out '' is refused."""
    from tdfg import cli

    assert cli.main(["lab", "all", "--timestep", "1e-7", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.strip().count("\n") == 0 and "refusing the lab" in err and "--max-steps" in err, err
    assert cli.main(["lab", "all", "--window", "10", "--out", str(tmp_path), "--max-steps", "1e6"]) == 2
    assert "8.32e+07 physics steps" in capsys.readouterr().err
    assert cli.main(["lab", "step", "--out", ""]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and err.strip().count("\n") == 0, err
    assert not list(tmp_path.iterdir())  # nothing written


def test_nominal_head_and_the_nutation_warning(sdg1):
    """The sheet's head: H = (C_r + 3 A_g) N, H_c, 1/H_c in deg/hr per uN m (206264.806e-6 / H_c, written
    here), N, 2N in Hz (rad/s / 2 pi), and the warning of nutation within 5 % of 2N: the preset's
    199.84 Hz against 199.90 Hz."""
    from tdfg.lab import nominal

    loop = loop_mod.loop_preset("25hz", sdg1)
    h = nominal.nominal(sdg1, loop)
    hc = theory.scale_factor_n_m_s(sdg1)
    assert h["angular momentum H = (C_r + sum A_i) N, N m s"] == pytest.approx(
        (1.4076e-4 + 3 * 2.8e-7) * 628.0, rel=1e-12
    )
    assert h["rate per torque 1/H_c, deg/hr per uN m"] == pytest.approx(0.20626480625 / hc, rel=1e-9)
    assert h["2N, Hz"] == pytest.approx(2 * 628.0 / 6.283185307179586, rel=1e-12)
    assert h["nutation frequency, Hz"] == pytest.approx(199.84, abs=0.01)
    assert len(h["warnings"]) == 1 and "2N" in h["warnings"][0]
    far = sdg1.replace(rotor={"transverse_inertia_kg_m2": 8.0e-5})  # C/A = 1.76: nutation 12 % below 2N
    assert nominal.nominal(far, loop_mod.loop_preset("25hz", far))["warnings"] == []


@pytest.mark.parametrize(
    "offset_m, count, spin_share",
    [(-3e-6, 4, 1.0), (2e-6, 2, 1.2)],
    ids=["offset -3um, 4 gimbals", "offset +2um, 2 gimbals, 1.2 x spin retuned"],
)
def test_tuning_with_the_pendulous_spring(sdg1, offset_m, count, spin_share):
    """Spin axis up, a centre of mass dz along the spin axis is the spring -m dz g on the rotor: the
    tuned speed and K = -p H at five speeds against the exact linear model with it (measured
    within 3e-6 and 4e-5 on a 2 um offset; without the spring N_t read 9e-5 off, "NO"). --quick's
    0.05 s runs, on gyros unlike the preset: an offset of each sign, 2 and 4 gimbals, a faster spin
    with its springs retuned (k x 1.44)."""
    from tdfg import runner
    from tdfg.lab import response

    k = sdg1.flexure.inner_stiffness_n_m_per_rad * spin_share**2
    g = sdg1.with_gimbal_count(count).replace(
        rotor={"com_offset_m": offset_m},
        motor={"spin_rate_rad_s": 628.0 * spin_share},
        flexure={"inner_stiffness_n_m_per_rad": k, "outer_stiffness_n_m_per_rad": k},
    )
    loop = loop_mod.loop_preset("25hz", g)
    station = st.Station(window_s=0.05)
    assert response.pendulous_spring_n_m_per_rad(g, station) == pytest.approx(-0.25 * offset_m * 9.80665, rel=1e-12)
    res = runner.run(response.tuning_tasks(g, loop, station, True), None, "tuning", False)
    coefs, _ = response.tuning_analyse(g, loop, station, res, True)
    assert all(c.agrees() for c in coefs), [(c.symbol, c.value, c.predicted) for c in coefs if not c.agrees()]
    n_t = coefs[0]
    assert abs(n_t.predicted - theory.tuned_speed_exact_rad_s(g)) > 5 * n_t.tolerance  # the spring matters (9.7 x)


def test_angular_vibrator_attitude_has_zero_mean():
    """The vibrator's rate A cos(w t) gives the attitude (A/w) sin(w t): its mean over whole periods
    is zero (Simpson over 4001 points of the integrated rate); a rate sine at phase 0 would hold the
    case at a mean tilt A/w = 0.5 mrad."""
    from scipy.integrate import cumulative_simpson

    from tdfg.lab import vibration

    f = 20.0
    m = vibration._angular("x", f)
    t = np.linspace(0.0, 3 / f, 4001)
    angle = cumulative_simpson(m.angular_rate(t)[:, 0], x=t, initial=0.0)
    assert np.max(np.abs(angle)) == pytest.approx(vibration.ANGLE_AMPLITUDE_RAD, rel=1e-6)
    assert abs(np.mean(angle)) < 1e-6 * vibration.ANGLE_AMPLITUDE_RAD


def test_ieee_952_readings_by_hand():
    """On sigma(tau) = N / sqrt(tau) for tau < 0.1 s and flat at 2e-6 beyond: N read at tau = 1 s of
    the -1/2 line fitted over tau >= 0.01 s (the fit stops where the curve flattens: here over
    0.01 ... 0.0625 s), B = 2e-6 / 0.664, K = sigma(tau_max) sqrt(3 / tau_max)."""
    from tdfg.lab import noise

    tau = 2.0 ** np.arange(-9, 0)
    n = 5e-7
    ad = np.maximum(n / np.sqrt(tau), 2e-6)
    out = noise.ieee_952(tau[tau < 0.07], ad[tau < 0.07], 0.01)
    assert out["N_rad_sqrt_s"] == pytest.approx(n, rel=1e-12)
    full = noise.ieee_952(tau, ad, 0.01)
    assert full["B_rad_s"] == pytest.approx(2e-6 / 0.664, rel=1e-12)
    assert full["K_rad_s_per_sqrt_s"] == pytest.approx(2e-6 * math.sqrt(3 / 0.5), rel=1e-12)


def test_response_analyse_reads_the_3db_point(sdg1, tmp_path):
    """response_analyse on gains equal to the exact sampled closed loop's at the quick test
    frequencies: every row agrees, and the interpolated f_3dB lies within 0.5 % of the closed loop's
    -3 dB frequency by root search (20.533 Hz); read at -6 dB it would be 32.7 Hz. Its tolerance is
    the gains' carried through the interpolation (by hand: |d ln f / d ln g_i| tol_i / g_i), and a
    gain off by that much at one bracketing point moves f_3dB by its share of it."""
    from tdfg.lab import response

    loop = loop_mod.loop_preset("25hz", sdg1)
    fs = response.frequencies_hz(sdg1, loop, True)
    results = []
    for f in fs:
        g = response.exact_response(sdg1, loop, f)
        results.append({"frequency_hz": f, "gain_xx": complex(g[0, 0]), "gain_yx": complex(g[1, 0]), "faults": []})
    station = st.Station()
    coefs, _ = response.response_analyse(sdg1, loop, station, results, True)
    assert all(c.agrees() is True for c in coefs)  # plain bools and floats: the sheet writes JSON
    assert all(type(c.tolerance) is float for c in coefs)
    sheet.write(tmp_path, "r", "response", {}, coefs, 9.80665)
    row = next(c for c in coefs if c.symbol == "f_3dB")
    bw = row.value / (2 * math.pi)
    assert bw == pytest.approx(loopfamily.closed_loop_bandwidth_hz(sdg1, loop), rel=5e-3)
    assert bw == pytest.approx(20.533, abs=0.1)
    i = max(k for k, r in enumerate(results) if abs(r["gain_xx"]) >= 0.5**0.5)  # the bracket: 1 and 1.6 x
    (f0, g0), (f1, g1) = [(f, abs(r["gain_xx"])) for f, r in zip(fs, results)][i : i + 2]
    tol0, tol1 = (response.response_tolerances(sdg1, loop, station, r)[0] for r in results[i : i + 2])
    y0, y1, x0, x1 = math.log(g0), math.log(g1), math.log(f0), math.log(f1)
    u = (math.log(0.5**0.5) - y0) / (y1 - y0)
    hand = bw * (abs((u - 1) * (x1 - x0) / (y1 - y0)) * tol0 / g0 + abs(u * (x1 - x0) / (y1 - y0)) * tol1 / g1)
    assert row.tolerance / (2 * math.pi) == pytest.approx(hand, rel=1e-9)
    moved, _ = response.interpolated_bandwidth(f0, f1, g0 + tol0, g1)
    assert 0 < moved - bw < hand


def test_plots_are_written_beside_the_sheet(sdg1, tmp_path):
    """lab_allan.png (N, B, K marked), lab_bode.png and lab_vibration.png from a lab's details."""
    from tdfg.lab import noise, plots

    tau = 2.0 ** np.arange(-9, -1)
    ad = 5e-7 / np.sqrt(tau)
    axis = {"taus_s": tau.tolist(), "adev_rad_s": ad.tolist(), "lo": (0.9 * ad).tolist(), "hi": (1.1 * ad).tolist()}
    axis["ieee"] = noise.ieee_952(tau, ad, 0.01)
    loop = loop_mod.loop_preset("25hz", sdg1)
    fs = [10.0, 20.0, 30.0]
    g = [loop_mod.closed_loop_response(sdg1, loop, f)[0, 0] for f in fs]
    details = {
        "noise": {"x": axis, "y": axis},
        "response": {
            "frequencies_hz": fs,
            "gain_abs": [abs(x) for x in g],
            "phase_rad": [float(np.angle(x)) for x in g],
        },
        "vibration": {
            "runs": [
                {"kind": "linear", "direction": "x", "label": lab, "frequency_hz": f}
                for lab, f in (("N", 99.9), ("2N", 199.9))
            ],
            "spin_frequency_hz": 99.9,
            "readings": [{"drift_fit_rad_s": [1e-9, 2e-9]}, {"drift_fit_rad_s": [3e-9, 1e-10]}],
        },
    }
    paths = plots.write(tmp_path, sdg1, loop, details)
    assert [p.name for p in paths] == ["lab_allan.png", "lab_bode.png", "lab_vibration.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in paths)


def test_sweep_root_standard_error_by_hand():
    """The sweep root's standard error: zero on an exact line p N = c1 (N^2 - N0^2); with residuals
    r added (orthogonal to the line), the textbook covariance of a straight-line fit, s^2 = r.r / 3,
    var c0 = s^2 (1/n + mean(x)^2 / Sxx), var c1 = s^2 / Sxx, cov = -s^2 mean(x) / Sxx, carried to
    N0 = sqrt(-c0 / c1) by its gradient; the tolerance adds the time step's 0.16 x dt."""
    from tdfg.lab import response

    n = np.array([0.9, 0.95, 1.0, 1.05, 1.1]) * 600.0
    c1 = 2e-3
    p = c1 * (n**2 - 600.0**2) / n
    assert response.sweep_root_standard_error(n, p) < 1e-15
    x = n**2
    r = np.array([1.0, -0.5, 0.0, -0.5, 1.0])  # even in N^2 - mean: orthogonal to the line
    r -= np.polyval(np.polyfit(x, r, 1), x)
    eps = 1e-6
    se = response.sweep_root_standard_error(n, p + eps * r / n)
    sxx = np.sum((x - x.mean()) ** 2)
    var_c0 = (eps**2 * (r @ r) / 3) * (1 / 5 + x.mean() ** 2 / sxx)
    var_c1 = (eps**2 * (r @ r) / 3) / sxx
    cov01 = -(eps**2 * (r @ r) / 3) * x.mean() / sxx
    c0 = -c1 * 600.0**2
    g0, g1 = -0.5 / (600.0 * c1), 0.5 * c0 / (600.0 * c1**2)
    hand = math.sqrt(g0**2 * var_c0 + g1**2 * var_c1 + 2 * g0 * g1 * cov01) / 600.0
    assert se == pytest.approx(hand, rel=1e-6)
    tol = response.tuned_speed_tolerance(st.Station(timestep_s=2e-5), n, p + eps * r / n)
    assert tol == pytest.approx(3 * hand + 0.16 * 2e-5, rel=1e-6)


def test_arw_standard_error_against_monte_carlo(sdg1):
    """noise.analyse on synthetic white rate noise of known angle random walk N (numpy only, seeded;
    1 s at 1 kHz, 25 Hz loop: read at tau = 0.097 s): over 80 realisations of both axes the
    estimates of N scatter by their reported standard error (the 95 % interval's half-width / 1.96;
    measured spread 0.91 of it, held within 15 %: the spread's own resolution is 5.6 %), centre on N
    (measured 0.991 of it), and the interval holds
    the true N in 95 % of them (within three binomial standard deviations)."""
    from tdfg.lab import noise

    n_true = 2e-6  # rad/sqrt(s): white rate noise of sigma N sqrt(f_s) per 1 ms sample
    hc = theory.scale_factor_n_m_s(sdg1)
    g = sdg1.replace(noise={"torquer_psd_n2_m2_per_hz": 2 * (n_true * hc) ** 2})
    loop = loop_mod.loop_preset("25hz", g)
    assert noise.predicted_arw(g) == pytest.approx(n_true, rel=1e-12)
    rng = np.random.default_rng(11)
    sigma = n_true * math.sqrt(noise.OUTPUT_RATE_HZ)
    est, se, inside = [], [], 0
    for _ in range(80):
        y = sigma * rng.standard_normal((int(noise.OUTPUT_RATE_HZ), 2))
        coefs, _ = noise.analyse(g, loop, st.Station(), [y], True)
        for c in (c for c in coefs if c.symbol in ("N_x", "N_y")):
            est.append(c.value)
            se.append(c.std_error)
            inside += c.agrees()
    est_a = np.array(est)
    assert np.std(est_a, ddof=1) == pytest.approx(np.mean(se), rel=0.15)
    assert abs(np.mean(est_a) - n_true) < 3 * np.std(est_a, ddof=1) / math.sqrt(len(est_a)) + 0.02 * n_true
    assert 0.95 - 3 * math.sqrt(0.95 * 0.05 / len(est)) < inside / len(est) < 1.0


def test_vibration_analyse_returns_a_known_drift_through_n_and_2n_lines(sdg1):
    """Readings built by hand: a drift series per run with a known constant (the rectified drift),
    a line at the vibration frequency and one at twice it (at N: the N and 2N lines, of 1e3 times
    the drift), and white noise, over a window that is no whole number of periods; window_drift
    fits the lines out and vibration.analyse returns each constant within three standard errors,
    checks the linear rows at N and 2N of a gyro with a case-fixed linear torque (the preset:
    predicted 0 here, the drifts built small) and marks the angular rows there measured only."""
    from tdfg.lab import vibration

    station = st.Station(window_s=0.05)
    loop = loop_mod.loop_preset("25hz", sdg1)
    freqs = vibration.frequencies_hz(sdg1, True)[1:]  # N and 2N
    runs = vibration.runs(sdg1, station, True, freqs)
    rng = np.random.default_rng(3)
    t = (np.arange(53) + 0.5) / 1000.0  # 53 ms: no whole number of periods at N or 2N
    readings, truth = [], []
    for kind, _, _, f, m in runs:
        w = 2 * math.pi * f
        d = rng.uniform(-2e-11, 2e-11, 2)
        lines = 3e-8 * np.cos(w * t + 0.4)[:, None] + 2e-8 * np.sin(2 * w * t + 1.1)[:, None] * [1, -1]
        y = d + lines + 1e-12 * rng.standard_normal((len(t), 2))
        fit, se = st.window_drift(t, y, m.max_frequency_rad_s())
        assert m.max_frequency_rad_s() == pytest.approx(w, rel=1e-12)
        assert np.all(np.abs(fit - d) < 3 * se + 1e-13), (kind, f, fit, d, se)
        zero = np.zeros(2)
        readings.append(st.Reading("hand", 0.0, t[-1], zero, se, np.zeros(3), np.zeros(3), (), fit))
        truth.append(d)
    assert abs(np.mean(y, axis=0) - d).max() > 1e3 * abs(fit - d).max()  # a plain mean keeps the lines
    coefs, details = vibration.analyse(sdg1, loop, station, readings, True, freqs)
    assert len(coefs) == 2 * len(runs) and len(details["readings"]) == len(runs)
    for (kind, *_), d, pair in zip(runs, truth, zip(coefs[::2], coefs[1::2])):
        for k, c in enumerate(pair):
            assert c.value == pytest.approx(d[k], abs=3 * c.std_error + 1e-13)
            if kind == "linear":
                assert c.tolerance is not None and c.agrees(), (c.symbol, c.value, c.predicted, c.tolerance)
            else:
                assert c.tolerance is None and c.agrees() is None and "measured only" in c.note, c.symbol


def test_a_station_coarser_than_its_measured_time_step_is_refused():
    """The sheet's time-step tolerances are bounds measured at 2e-5 s and below: a coarser station
    is refused with the reason (its verdicts would fail good gyros), the command line's range ends
    at the same step."""
    from tdfg.lab import cli as lab_cli

    assert st.MAX_TIMESTEP_S == 2e-5 == lab_cli.TIMESTEP_RANGE_S[1]
    st.Station(timestep_s=2e-5)
    with pytest.raises(st.LabError, match=r"timestep_s: 5e-05 s is coarser than 2e-05 s.*fail good gyros"):
        st.Station(timestep_s=5e-5)

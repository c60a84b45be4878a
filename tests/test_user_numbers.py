"""Numbers a user sees (`tdfg env show`, `tdfg sepp`, `tdfg trade`, the result store's keys), each
against an independent path: the description's own numbers, a numerical integral written out here,
the closed form of a constraint, a copy of the package edited on disk."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
import shutil
import tomllib

import numpy as np
import pytest

from tdfg import cli, errormodel, runner, sepp, trade
from tdfg import environment as env_mod
from tdfg.units import DEG_HR_PER_RAD_S

PRESETS = runner.PACKAGE_DIR / "presets"

# --------------------------------------------------------------------------- tdfg env show


def _show_rows(capsys, name):
    assert cli.main(["env", "show", name]) == 0
    out = capsys.readouterr().out
    rows = {}
    for line in out.splitlines():
        cells = line.split()
        if len(cells) == 4 and cells[0] in ("x", "y", "z"):
            rows[cells[0]] = [float(c) for c in cells[1:]]
    assert set(rows) == {"x", "y", "z"}, out
    return rows, out


def test_env_show_ch46c_rates_and_accelerations(capsys):
    """The rate rms is sqrt(sum over the description's parts of their rms^2) (each part's shape has
    unit area, E-3), read from the TOML file; the angular-acceleration rms the integral of
    (2 pi f)^2 S_WW over a uniform 0.002 Hz grid to 2 kHz (the narrowest peak, 0.022 Hz wide, has
    11 points per standard deviation; the grid's quadrature agrees to 1e-8). The printed 4 decimals
    hold both (the preset: 1.0437 / 1.0418 / 0.5291 deg/s, 2.6628 / 2.6585 / 1.3500 rad/s^2)."""
    rows, _ = _show_rows(capsys, "ch46c")
    data = tomllib.loads((PRESETS / "env_ch46c.toml").read_text())
    parts = data["broadband"] + data["peak"]
    rate = np.sqrt(sum(np.asarray(p["rate_rms_rad_s"]) ** 2 for p in parts))
    env = env_mod.load_environment("ch46c")
    f = np.arange(0.0, 2000.0, 0.002)
    acc2 = np.zeros(3)
    for p in env.parts:
        acc2 += np.trapezoid((2 * math.pi * f) ** 2 * p.shape.value(f), f) * np.real(np.diag(p.matrix))[:3]
    for i, ax in enumerate("xyz"):
        assert rows[ax][0] == pytest.approx(math.degrees(rate[i]), abs=6e-5)
        assert rows[ax][1] == pytest.approx(math.sqrt(acc2[i]), abs=6e-5)
    np.testing.assert_allclose(np.sqrt(np.diag(env.angular_accel_covariance())), np.sqrt(acc2), rtol=1e-6)
    np.testing.assert_allclose(np.sqrt(np.diag(env.covariance())[:3]), rate, rtol=1e-6)


def test_summary_reports_the_described_coherence_and_phase():
    """One band, no lever arm: the band-integrated coherence of a pair is the description's
    magnitude and phase, exactly (Gamma_ab = magnitude e^{i phase}, S_ab = s_a Gamma_ab s_b)."""
    band = {
        "band_hz": [2.0, 50.0],
        "rolloff_db_per_octave": [12.0, 24.0],
        "rate_rms_rad_s": [0.01, 0.02, 0.005],
        "force_rms_m_s2": [0.5, 0.3, 1.0],
        "coherence": [
            {"pair": ["W_x", "f_y"], "magnitude": 0.6, "phase_rad": 0.7},
            {"pair": ["W_z", "W_y"], "magnitude": 0.4, "phase_rad": -1.2},
        ],
    }
    env = env_mod.from_dict({"name": "coh", "broadband": [band]})
    got = {tuple(c["pair"]): c for c in env_mod.summary(env)["coherences"]}
    assert got[("W_x", "f_y")]["magnitude"] == pytest.approx(0.6, abs=1e-9)
    assert got[("W_x", "f_y")]["phase_rad"] == pytest.approx(0.7, abs=1e-9)
    # listed in channel order: W_y-W_z carries the conjugate of the W_z-W_y the description gives
    assert got[("W_y", "W_z")]["phase_rad"] == pytest.approx(1.2, abs=1e-9)
    c = env.band_csd_hz()
    assert c[0, 4] == pytest.approx(0.6 * 0.01 * 0.3 * np.exp(0.7j), rel=1e-6)


# --------------------------------------------------------------------------- tdfg sepp


#: The report's Table 5.2-2 rebalance-loop asymmetry (25 Hz loop, a = 50e-6), deg/hr: the ch46c
#: angular scales are solved to give these (docs/environment.md, E-8), with the sign of -a.
REPORT_ASYMMETRY_DEG_HR = (0.065, 0.061, 0.035)


def test_sepp_cli_numbers(capsys):
    """`tdfg sepp --env ch46c --loop 25hz`: the asymmetry row is the report's (the calibration's
    target, within 1e-4, with the peaks as lines); the printed cross coupling z (0.079) is that of the
    calibration's fit (the report: 0.081)."""
    assert cli.main(["sepp", "--env", "ch46c", "--loop", "25hz", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    asym = np.asarray(out["sensor_drift_deg_hr"]["torquer_asymmetry"])
    np.testing.assert_allclose(np.abs(asym), REPORT_ASYMMETRY_DEG_HR, rtol=1e-4)
    assert asym[0] < 0 < asym[1] and asym[2] < 0  # -a on gyro 1's x; gyro 2's case x supplies z
    assert out["sensor_drift_deg_hr"]["cross_coupling"][2] == pytest.approx(0.079, abs=5e-4)


def _t2_total(rows):
    """T-2 written out: per axis |sum of the deterministic rows| + |asymmetry|, then the norm."""
    det = sum(v for k, v in rows.items() if k != "torquer_asymmetry")
    return float(np.linalg.norm(np.abs(det) + np.abs(rows["torquer_asymmetry"])))


def test_trade_cli_total_is_t2_of_the_prediction(capsys, sdg1):
    """`tdfg trade --env ch46c --sweep bandwidth_hz=25`: the total is T-2 of sepp.predict_environment's
    rows (the peaks as lines) of the same system without gravity (motion-induced only): 0.156 deg/hr."""
    assert cli.main(["trade", "--env", "ch46c", "--sweep", "bandwidth_hz=25", "--json"]) == 0
    point = json.loads(capsys.readouterr().out)["points"][0]
    env = env_mod.load_environment("ch46c")
    g, loop = trade.build(sdg1, {"bandwidth_hz": 25.0})
    system = dataclasses.replace(sepp.default_system(g, loop), gravity_m_s2=(0.0, 0.0, 0.0))
    p = sepp.predict_system_errors(system, env.spectrum(), lines=True)
    rows = {**p.sensor_drift_rad_s, **p.system_drift_rad_s}
    assert point["total_deg_hr"] == pytest.approx(_t2_total(rows) * DEG_HR_PER_RAD_S, rel=1e-9)
    assert point["total_deg_hr"] == pytest.approx(0.156, abs=5e-4)


# --------------------------------------------------------------------------- trade: the constraint


def _deflection_closed_form(system, env, bandwidth_hz):
    """T-3 for the harmonic environment: the steady deflection under the manoeuvre rate m is
    m / w_b (the loop's DC torque kd = H_c w_b balances H_c m), plus 3 sigma of the 60 Hz line,
    sigma_j^2 = theta_j(w0) P C P^T theta_j(w0)^H with C the line's band CSD, per gyro."""
    w0 = 2 * math.pi * env.peaks_hz[0]
    c = env.band_csd_hz()
    worst, three_sigma = 0.0, 0.0
    for mg in system.gyros:
        th = errormodel.Signals(mg.gyro, mg.loop).theta(w0)
        p = np.kron(np.eye(2), mg.matrix().T)
        cc = p @ c @ p.T
        sig = max(math.sqrt(float(np.real(th[j] @ cc @ np.conj(th[j])))) for j in (0, 1))
        steady = trade.MANOEUVRE_RATE_RAD_S / (2 * math.pi * bandwidth_hz)
        worst, three_sigma = max(worst, steady + 3 * sig), max(three_sigma, 3 * sig)
    return worst, three_sigma


def test_trade_feasibility_boundary_and_optimum(sdg1):
    """Harmonic environment, bandwidth 6 ... 20 Hz: each point's deflection is the closed form (within
    10 (width / f0)^2 of its 3 sigma: the line's width; measured 2.3 x), so the boundary lies where
    m / w_b + 3 sigma = 0.01 rad: 8.02 Hz. 8.0 Hz is infeasible by its 3 sigma alone; the total
    rises with bandwidth, so the optimum is the first feasible point, and the "within 10 %" band the
    contiguous run of points within 1.1 x of it."""
    env = env_mod.load_environment("harmonic")
    bws = [6.0, 8.0, 8.1, 8.4, 9.0, 20.0]
    res = trade.trade_sweep(env, sdg1, {"bandwidth_hz": bws})
    width = env.parts[0].shape.describe()
    rel_width = 0.3 / env.peaks_hz[0]  # the preset's line: 0.3 Hz at 60 Hz
    assert "0.3 Hz" in width
    for bw, p in zip(bws, res.points):
        g, loop = trade.build(sdg1, {"bandwidth_hz": bw})
        closed, three_sigma = _deflection_closed_form(sepp.default_system(g, loop), env, bw)
        assert p["deflection_rad"] == pytest.approx(closed, abs=10 * rel_width**2 * three_sigma), bw
        assert p["feasible"] == (closed <= trade.LINEAR_TILT_RAD)
    # the boundary from the closed form: m / (2 pi (0.01 - 3 sigma))
    _, three_sigma = _deflection_closed_form(sepp.default_system(*trade.build(sdg1, {"bandwidth_hz": 8.0})), env, 8.0)
    boundary = trade.MANOEUVRE_RATE_RAD_S / (2 * math.pi * (trade.LINEAR_TILT_RAD - three_sigma))
    assert 8.0 < boundary < 8.1
    assert trade.MANOEUVRE_RATE_RAD_S / (2 * math.pi * 8.0) < trade.LINEAR_TILT_RAD  # feasible without vibration
    assert [p["feasible"] for p in res.points] == [b > boundary for b in bws]
    tot = [p["total_deg_hr"] for p in res.points]
    assert all(a < b for a, b in zip(tot, tot[1:]))
    o = res.optimum
    assert o["values"]["bandwidth_hz"] == 8.1 and o["limited_by_deflection"]
    assert o["unconstrained_values"]["bandwidth_hz"] == 6.0
    i = bws.index(8.1)
    j = i
    while j + 1 < len(bws) and tot[j + 1] <= 1.1 * tot[i]:
        j += 1
    assert o["within_10_percent"] == [8.1, bws[j]]
    assert any(1.1 * tot[i] < t <= 1.2 * tot[i] for t in tot[j + 1 :])  # the band's edge is resolved


def test_every_sweepable_parameter_changes_what_it_should(sdg1):
    """Each parameter of the trade, at two values, changes the running gyro or loop as its
    definition says and the rows it drives (harmonic environment)."""
    env = env_mod.load_environment("harmonic")
    spectrum = env.spectrum().without_lines()

    def point(**values):
        g, loop = trade.build(sdg1, values)
        return g, loop, trade.mechanisms(sepp.default_system(g, loop), spectrum)

    g0, l0, r0 = point()
    # spin ratio: the gyro runs at ratio x its tuned speed; detuning appears, the loop is the tuned one's
    g1, l1, r1 = point(spin_ratio=1.03)
    assert g1.motor.spin_rate_rad_s == pytest.approx(1.03 * g0.motor.spin_rate_rad_s, rel=1e-12)
    assert l1 == l0
    pc = "pseudo_coning_detuning"
    assert not np.any(r0[pc]) and np.all(r1[pc] != 0)  # K = k - J N^2 no longer zero
    assert not np.allclose(r1["undetected_coning"], r0["undetected_coning"], rtol=1e-6, atol=0)
    # bandwidth: the loop's design bandwidth; the undetected coning of the 60 Hz line changes
    _, l2, r2 = point(bandwidth_hz=50.0)
    assert l2 != l0 and not np.allclose(r2["undetected_coning"], r0["undetected_coning"], rtol=0.01, atol=0)
    # gimbals: the gyro's gimbal count; the anisoinertia (gimbal inertias) changes
    g3, _, r3 = point(gimbals=2)
    assert g3.gimbal.count == 2 and g0.gimbal.count == 3
    assert not np.allclose(r3["anisoinertia"], r0["anisoinertia"], rtol=1e-5, atol=0)  # 1.8e-4 apart
    # asymmetry: the loop's torquer asymmetry; its row is proportional to it
    _, l4, r4 = point(asymmetry=2e-4)
    assert l4.scale_factor_asymmetry == 2e-4 and l0.scale_factor_asymmetry == 50e-6
    np.testing.assert_allclose(r4["torquer_asymmetry"], 4 * r0["torquer_asymmetry"], rtol=1e-9)
    # damping gain: the loop's nutation damping; the loop's response, so the coning rows, change
    _, l5, r5 = point(damping_gain=5.0)
    assert l5 != l0 and not np.allclose(r5["undetected_coning"], r0["undetected_coning"], rtol=1e-4, atol=0)


# --------------------------------------------------------------------------- runner keys


@pytest.fixture
def package_copy(tmp_path, monkeypatch):
    """A copy of the tdfg package (.py and .toml) that code_version() reads in place of the real one."""
    dst = tmp_path / "tdfg"
    shutil.copytree(runner.PACKAGE_DIR, dst, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    monkeypatch.setattr(runner, "PACKAGE_DIR", dst)

    def version():
        monkeypatch.setattr(runner, "_CODE_VERSION", None)
        return runner.code_version()

    return dst, version


def test_code_version_follows_the_package_on_disk(package_copy):
    dst, version = package_copy
    v0 = version()
    assert version() == v0  # the same files: the same key
    theory = dst / "theory.py"
    text = theory.read_text()
    st = theory.stat()
    os.utime(theory, (st.st_atime + 10, st.st_mtime + 10))  # touched, unchanged
    assert version() == v0
    theory.write_text(text + "\nEDITED = 1\n")  # an edited source file
    v1 = version()
    assert v1 != v0
    theory.write_text(text)
    assert version() == v0
    preset = dst / "presets" / "sdg1.toml"
    ptext = preset.read_text()
    preset.write_text(ptext + "\n# a comment\n")  # an edited preset
    assert version() != v0
    preset.write_text(ptext)
    (dst / "notes.txt").write_text("not code")  # neither .py nor .toml
    assert version() == v0


def _leaves(obj, path=()):
    """(path, value) of every leaf field of a (nested) dataclass."""
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            yield from _leaves(v, (*path, f.name))
        else:
            yield (*path, f.name), v


def _perturbed(obj, path, value):
    """obj with the field at `path` set to `value`, bypassing validation (the key hashes any value)."""
    new = copy.copy(obj)
    if len(path) == 1:
        object.__setattr__(new, path[0], value)
    else:
        object.__setattr__(new, path[0], _perturbed(getattr(obj, path[0]), path[1:], value))
    return new


def _other(v):
    if isinstance(v, bool):
        return not v
    if isinstance(v, (int, float)):
        return v + 1 if isinstance(v, int) else (v * (1 + 1e-12) if v and math.isfinite(v) else 1e-9)
    if isinstance(v, str):
        return v + "_"
    if isinstance(v, tuple):
        return (*v, 0.0)
    raise AssertionError(f"no perturbation for {v!r}")


def test_a_key_per_dataclass_field(sdg1):
    """Every leaf field of the gyro (rotor, gimbals, motor ...) and of a loop enters the task key."""
    from tdfg import loop as loop_mod

    for obj in (sdg1, loop_mod.loop_preset("25hz", sdg1)):
        base = runner.task(runner.echo, value=obj).key
        seen = 0
        for path, v in _leaves(obj):
            if v is None or (isinstance(v, tuple) and any(dataclasses.is_dataclass(x) for x in v)):
                continue
            assert runner.task(runner.echo, value=_perturbed(obj, path, _other(v))).key != base, path
            seen += 1
        assert seen >= 8
    com = sdg1.replace(rotor={"com_offset_m": 1e-6})
    assert runner.task(runner.echo, value=com).key != runner.task(runner.echo, value=sdg1).key

"""Tolerances, populations, the fast path and the yield study (tdfg.tolerance, tdfg.yieldstudy,
tdfg.yieldbudget, tdfg.sensitivity, tdfg.yieldcheck, tdfg yield)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import tdfg
from tdfg import cli, theory
from tdfg import loop as loop_mod
from tdfg import sensitivity as se
from tdfg import tolerance as tol
from tdfg import yieldbudget as yb
from tdfg import yieldcheck as yc
from tdfg import yieldstudy as ys
from tdfg.lab import multiposition as mp
from tdfg.lab import station as st

SDG1 = tdfg.load_gyro("sdg1")
LOOP = loop_mod.loop_preset("25hz", SDG1)
TOLS = {
    "com_offset_m": {"distribution": "normal", "sigma_m": 2e-6},
    "stiffness_error_ratio": {"distribution": "normal", "sigma_ratio": 2e-3},
    "gimbal_inertia_mismatch_kg_m2": {"distribution": "uniform", "half_width_kg_m2": 5e-9},
    "torquer_asymmetry_ratio": {"distribution": "normal", "sigma_ratio": 5e-5},
    "loop_gain_error_ratio": {"distribution": "uniform", "half_width_ratio": 0.05},
    "input_axis_misalignment_rad": {"distribution": "bound", "bound_rad": 1e-4},
}


def _set(data=None) -> tol.ToleranceSet:
    return tol.tolerances_from_dict(data or TOLS, "test")


def _pop(values: dict[str, list[float]]) -> tol.Population:
    return tol.Population(_set(), {k: np.asarray(v, float) for k, v in values.items()}, 0, "given")


# --------------------------------------------------------------------------- descriptions


@pytest.mark.parametrize(
    "data, key",
    [
        ({"com_offset": {"distribution": "normal", "sigma_m": 1e-6}}, "com_offset"),
        ({"com_offset_m": {"distribution": "gauss", "sigma_m": 1e-6}}, "com_offset_m.distribution"),
        ({"com_offset_m": {"distribution": "normal", "sigma_mm": 1e-3}}, "com_offset_m.sigma_mm"),
        ({"com_offset_m": {"distribution": "normal"}}, "com_offset_m.sigma_m"),
        ({"com_offset_m": {"distribution": "uniform", "half_width_m": 0.0}}, "com_offset_m.half_width_m"),
        ({"com_offset_m": {"distribution": "bound", "bound_m": float("nan")}}, "com_offset_m.bound_m"),
        ({"com_offset_m": {"distribution": "normal", "sigma_m": 0.01}}, "com_offset_m"),
        ({"com_offset_m": 1e-6}, "com_offset_m"),
        ({}, "no parameter"),
        (
            {"hinge_angle_error_rad": {"distribution": "normal", "sigma_rad": 1e-3}},
            "hinge_angle_error_rad: not offered",
        ),
    ],
)
def test_tolerance_description_refusals_name_the_key(data, key):
    with pytest.raises(tol.ToleranceError, match=key.replace(".", r"\.")):
        tol.tolerances_from_dict(data)


@pytest.mark.parametrize(
    "data, key",
    [
        ({"system_drift_deg_h": 0.2}, "system_drift_deg_h"),
        ({"system_drift_deg_hr": -0.2}, "system_drift_deg_hr"),
        ({"system_drift_deg_hr": 0.2, "required_yield": 1.0}, "required_yield"),
        ({"required_yield": 0.9}, "no budget line"),
    ],
)
def test_budget_refusals_name_the_key(data, key):
    with pytest.raises(tol.ToleranceError, match=key):
        yb.budget_from_dict(data)


def test_budget_units_against_factors_written_by_hand():
    # 1 rad/s = 180/pi*3600 = 206264.806 deg/hr; g = 9.80665 m/s^2; 1 rad = 206264.806 arcsec
    b = yb.budget_from_dict(
        {"system_drift_deg_hr": 206264.806, "g_drift_deg_hr_per_g": 2022766.76, "cross_axis_arcsec": 206264.806}
    )
    assert b.limit_si("system_drift_deg_hr") == pytest.approx(1.0, rel=1e-8)
    assert b.limit_si("g_drift_deg_hr_per_g") == pytest.approx(1.0, rel=1e-8)
    assert b.limit_si("cross_axis_arcsec") == pytest.approx(1.0, rel=1e-8)
    b2 = yb.budget_from_dict({"g2_drift_deg_hr_per_g2": 19836565.6, "scale_factor_error_ppm": 1.0})
    assert b2.limit_si("g2_drift_deg_hr_per_g2") == pytest.approx(1.0, rel=1e-7)
    assert b2.limit_si("scale_factor_error_ppm") == 1e-6


def test_clopper_pearson_against_its_closed_form():
    # k = 0: upper = 1 - (alpha/2)^(1/n); k = n: lower = (alpha/2)^(1/n)
    lo, hi = yb.interval(0, 100)
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / 100), rel=1e-9)
    lo, hi = yb.interval(100, 100)
    assert lo == pytest.approx(0.025 ** (1 / 100), rel=1e-9) and hi == 1.0


# --------------------------------------------------------------------------- sampling and screening


@pytest.mark.parametrize("sampling", tol.SAMPLINGS)
def test_sampling_reproducible_and_distributed(sampling):
    t = _set()
    a, b = tol.sample(t, 4096, 7, sampling), tol.sample(t, 4096, 7, sampling)
    c = tol.sample(t, 4096, 8, sampling)
    for k in t.names:
        assert np.array_equal(a.values[k], b.values[k])  # bit for bit
        assert not np.array_equal(a.values[k], c.values[k])
    dz = a.values["com_offset_m"]
    assert np.std(dz) == pytest.approx(2e-6, rel=0.05) and abs(np.mean(dz)) < 0.1 * 2e-6
    u = a.values["gimbal_inertia_mismatch_kg_m2"]
    assert np.max(np.abs(u)) <= 5e-9 and np.std(u) == pytest.approx(5e-9 / math.sqrt(3), rel=0.05)
    assert set(np.unique(a.values["input_axis_misalignment_rad"])) == {-1e-4, 1e-4}


def test_refused_builds_are_counted_with_their_reason():
    pop = _pop(
        {
            "com_offset_m": [0, 0, 0, 0],
            "stiffness_error_ratio": [0, -1.5, 0, 0],  # negative stiffness: cannot tune
            "gimbal_inertia_mismatch_kg_m2": [0, 0, 0, 0],
            "torquer_asymmetry_ratio": [0, 0, 0, 0],
            "loop_gain_error_ratio": [0, 0, -2.0, 0.0],  # the loop's sign reversed: unstable
            "input_axis_misalignment_rad": [0, 0, 0, 0],
        }
    )
    scr = tol.screen(SDG1, LOOP, pop)
    assert scr.valid.tolist() == [True, False, False, True]
    assert scr.counts() == {"cannot tune": 1, "loop unstable": 1}
    assert "stiffness" in scr.examples["cannot tune"]


def test_batched_poles_equal_check_stabilitys():
    delayed = loop_mod.loop_preset("50hz", SDG1, delay_samples=2)
    pop = tol.sample(_set(), 6, 3)
    for lp in (LOOP, delayed):
        for i in range(pop.size):
            g, built = tol.build(SDG1, lp, pop.row(i))
            ref = np.sort_complex(loop_mod.closed_loop_poles(g, built))
            _, h, _, k, d, lam = loop_mod._plant_matrices(g, g.motor.spin_rate_rad_s)
            plant = np.array([[theory.transverse_inertia_kg_m2(g), h, k, d, lam]])
            got = tol.sampled_poles(lp, plant, 1 + pop.value("loop_gain_error_ratio")[i : i + 1])[0]
            got = np.sort_complex(got[~np.isnan(got)])
            np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-6)


# --------------------------------------------------------------------------- the fast path


@pytest.mark.parametrize("gimbals", [1, 3])
def test_coefficients_equal_the_closed_forms_per_build(gimbals):
    g0 = SDG1.with_gimbal_count(gimbals).replace(rotor={"compliance_m_per_n": (2e-9, 2e-9, 5e-9)})
    lp = loop_mod.loop_preset("25hz", g0)
    data = {**TOLS, "radial_compliance_m_per_n": {"distribution": "uniform", "half_width_m_per_n": 1e-9}}
    pop = tol.sample(tol.tolerances_from_dict(data), 5, 11)
    pop.values["com_offset_m"][:2] = (-3e-6, 4e-6)  # both signs
    c = ys.coefficients(g0, lp, pop)
    station = st.Station()
    for i in range(pop.size):
        g, built = tol.build(g0, lp, pop.row(i))
        ex = mp.explicit(g, station)
        gee = station.gravity_m_s2
        assert c["g_drift_rad_s_per_m_s2"][i] * gee == pytest.approx(ex["mass_unbalance_rad_s_per_g"], rel=1e-12)
        assert c["g2_drift_rad_s_per_m2_s4"][i] * gee**2 == pytest.approx(ex["anisoelastic_rad_s_per_g2"], rel=1e-12)
        assert c["tuned_speed_rad_s"][i] == pytest.approx(theory.tuned_speed_averaged_rad_s(g), rel=1e-13)
        assert c["nutation_hz"][i] == pytest.approx(theory.nutation_rate_rad_s(g) / (2 * math.pi), rel=1e-13)
        resp = loop_mod.closed_loop_response(g, built, 1e-9) * theory.scale_factor_n_m_s(g)
        resp = np.real(resp) / theory.scale_factor_n_m_s(g0)  # read with the design's scale factor
        assert c["scale_factor_error_ratio"][i] == pytest.approx(resp[0, 0] - 1, rel=1e-7, abs=1e-14)
        turn = math.sin(pop.value("input_axis_misalignment_rad")[i])
        assert c["cross_axis_rad"][i] - turn == pytest.approx(resp[0, 1], rel=1e-7, abs=1e-14)
        assert c["asymmetry_ratio"][i] == built.scale_factor_asymmetry


@pytest.fixture(scope="module")
def ch46c():
    return tdfg.load_environment("ch46c")


@pytest.fixture(scope="module")
def model(ch46c):
    return ys.system_model(SDG1, LOOP, _set(), ch46c.spectrum())


def test_system_model_against_the_full_prediction(model, ch46c):
    # measured: 5.7e-5 relative at most over 8 builds of this set, dz from -6 to 6 um (second-order
    # cross terms left out); a 1e-3 change of any row's coefficient exceeds the 1.5e-4 asked, and so
    # does leaving out the asymmetry row's m dz (its <|M|> holds the pendulous torque: 1.0e-3 here)
    pop = tol.sample(_set(), 2, 5)
    pop.values["com_offset_m"][:] = (-4e-6, 3e-6)
    fast = model.system_drift(SDG1, LOOP, pop)
    exact = ys.exact_system_drift(SDG1, LOOP, pop, range(2), ch46c.spectrum())
    np.testing.assert_allclose(fast, exact, rtol=1.5e-4)
    assert model.evaluations == 9  # 1 + 2 x 3 dynamic parameters + 2 for the asymmetry row's m dz


def test_yield_study_reproducible_and_counts(model, ch46c, tmp_path):
    budget = yb.budget_from_dict({"g_drift_deg_hr_per_g": 15.0, "asymmetry_ppm": 150.0})
    a = yb.yield_study(SDG1, LOOP, _set(), ch46c, budget, samples=200, seed=2)
    b = yb.yield_study(SDG1, LOOP, _set(), ch46c, budget, samples=200, seed=2)
    assert a.lines == b.lines and a.overall == b.overall
    # g drift = m dz g / H_c: |dz| <= 15 deg/hr/g x H_c / (m g) over dz ~ N(0, 2 um)
    hc = theory.scale_factor_n_m_s(SDG1)
    dz_max = 15.0 / 206264.806 / 9.80665 * hc / 0.25
    expected = math.erf(dz_max / (2e-6 * math.sqrt(2)))
    line = a.lines[0]
    assert line["ci_low"] <= expected <= line["ci_high"]
    paths = yb.plot(a, tmp_path / "plots")
    assert [p.name for p in paths] == ["histograms.png", "cdf.png"] and all(p.stat().st_size > 0 for p in paths)


# --------------------------------------------------------------------------- sensitivity and allocation


def test_sobol_indices_of_an_additive_function():
    t = _set()
    coef = {"com_offset_m": 1.0 / 2e-6, "torquer_asymmetry_ratio": 2.0 / 5e-5, "stiffness_error_ratio": 0.0}
    # var of each term: (c sigma)^2 -> 1 and 4 of 5
    s = se.sobol_indices(t, lambda p: {"y": sum(c * p.value(k) for k, c in coef.items())}, n=512, seed=1)["y"]
    names = list(t.names)
    for k, share in (("com_offset_m", 0.2), ("torquer_asymmetry_ratio", 0.8), ("stiffness_error_ratio", 0.0)):
        j = names.index(k)
        assert abs(s["S1"][j] - share) <= max(3 * s["S1_conf"][j], 0.02)
        assert abs(s["ST"][j] - share) <= max(3 * s["ST_conf"][j], 0.02)


def test_allocation_meets_the_analytic_width():
    # one line per tolerance: g drift from dz ~ N(0, s sigma), asymmetry from a ~ N(0, s sigma);
    # the Bonferroni quantile y' = 1 - 0.01/2 gives sigma_max = limit / z((1 + y')/2)
    from scipy.special import ndtri

    data = {k: TOLS[k] for k in ("com_offset_m", "torquer_asymmetry_ratio", "input_axis_misalignment_rad")}
    t = tol.tolerances_from_dict(data)
    budget = yb.budget_from_dict({"g_drift_deg_hr_per_g": 15.0, "asymmetry_ppm": 150.0, "required_yield": 0.99})
    a = se.allocate(SDG1, LOOP, t, None, budget, samples=3000, check_samples=1000)
    z = ndtri((1 + (1 - 0.01 / 2)) / 2)
    hc = theory.scale_factor_n_m_s(SDG1)
    dz_sigma = 15.0 / 206264.806 / 9.80665 * hc / 0.25 / z
    assert a.tolerances["com_offset_m"].width == pytest.approx(dz_sigma, rel=0.06)  # the 0.9975 quantile of 3000
    assert a.tolerances["torquer_asymmetry_ratio"].width == pytest.approx(150e-6 / z, rel=0.06)
    assert a.factors["input_axis_misalignment_rad"] == pytest.approx(se.FACTOR_SPAN)  # no line depends on it
    assert a.check["consistent"] and a.check["ci_high"] >= 0.99


# --------------------------------------------------------------------------- the multibody


def test_fast_path_against_the_dividing_head():
    # a build with a positive offset, a stiffness error, a gimbal mismatch, a loop gain error and a
    # large torquer asymmetry (5e-4), spin axis horizontal, x up: the g torque (-7.4e-6 N m) and the
    # Earth rate's (+4.6e-6 N m) share the y torquer with opposite signs. Measured: x (the g drift,
    # -8.28e-5 rad/s) 4.5e-12 rad/s from the fast path, allowed 1.6e-11 (3 standard errors + the
    # omitted mechanisms); the asymmetry's share, -(a/2) |M_y| / H_c = -7.9e-9 rad/s, on the sum of
    # the held torques: taken on the g torque alone (-a/2 of a constant torque, 2.1e-8) or on each
    # torque separately (3.4e-8) it fails by 1000x the allowance; y: the detuned spring's cross path
    # K/kd of the balancing torque, fast 1.24e-10, measured 1.58e-10, allowed 7.9e-11 (the error
    # model's mass unbalance, which has no loop, gives -2.2e-10; leaving the path out fails the test)
    pop = _pop(
        {
            "com_offset_m": [3e-6],
            "stiffness_error_ratio": [2e-3],
            "gimbal_inertia_mismatch_kg_m2": [4e-9],
            "torquer_asymmetry_ratio": [5e-4],
            "loop_gain_error_ratio": [0.03],
            "input_axis_misalignment_rad": [0.0],
        }
    )
    rows = yc.multibody_check(SDG1, LOOP, pop, [0], st.Station(window_s=0.05), positions=("+x up",))
    for r in rows:
        assert r.agrees(), r.to_dict()
        assert np.max(np.abs(r.measured_rad_s)) > 1e3 * np.max(r.allowed_rad_s)  # the g drift itself is resolved
        share = 5e-4 / 2 * 2.79e-6 / theory.scale_factor_n_m_s(SDG1)  # the asymmetry's, by hand
        assert share > 100 * r.allowed_rad_s[0]


@pytest.mark.parametrize("dz", [-3e-6, 1e-6, 3e-6])
def test_error_models_asymmetry_is_the_held_torques_first_order(dz):
    # the error model's torquer asymmetry (first order in a, <|M|> of every held torque) against the
    # fast path's static solve with the asymmetric torquer (which the multibody reads: the test
    # above, benchmarks/asymmetry_static.py), on a detuned build, both signs of a and of the g torque
    # against the Earth rate's, three positions: measured |a|/2 of the larger entry (the solve's
    # second order) + 4e-6 (the detuned spring's cross share); the motion's torque alone fails
    ts = _set({k: TOLS[k] for k in ("com_offset_m", "torquer_asymmetry_ratio", "stiffness_error_ratio")})
    station = st.Station()
    known = {p.name: p for p in mp.positions("short")}
    for a in (5e-5, -5e-4):
        vals = {"com_offset_m": [dz], "stiffness_error_ratio": [2e-3]}
        pop = tol.Population(ts, {k: np.asarray(v) for k, v in {**vals, "torquer_asymmetry_ratio": [a]}.items()}, 0, "")
        pop0 = tol.Population(
            ts, {k: np.asarray(v) for k, v in {**vals, "torquer_asymmetry_ratio": [0.0]}.items()}, 0, ""
        )
        g, lp = tol.build(SDG1, LOOP, pop.row(0))
        for name in ("+x up", "-y up", "+x+z up"):
            pos = known[name]
            w, f = pos.earth_rate_case(station), pos.specific_force_case(station)
            exact = yc.fast_drift(SDG1, LOOP, pop, 0, w, f) - yc.fast_drift(SDG1, LOOP, pop0, 0, w, f)
            terms = tdfg.error_terms(g, lp, st.held(station, pos), gravity_m_s2=tuple(-f), only=("torquer_asymmetry",))
            term = terms["torquer_asymmetry"].drift_rad_s
            assert np.all(np.abs(term - exact) <= (abs(a) / 2 * 1.05 + 1e-5) * np.max(np.abs(exact))), (
                a,
                name,
                term,
                exact,
            )


# --------------------------------------------------------------------------- the command


def test_cli_yield(tmp_path, capsys):
    tf = tmp_path / "tol.toml"
    tf.write_text('[com_offset_m]\ndistribution = "normal"\nsigma_m = 2e-6\n', encoding="utf-8")
    bf = tmp_path / "budget.toml"
    bf.write_text("g_drift_deg_hr_per_g = 15.0\nrequired_yield = 0.9\n", encoding="utf-8")
    rc = cli.main(
        ["yield", "--tolerances", str(tf), "--budget", str(bf), "--samples", "200", "--sobol", "64", "--json"]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["samples"] == 200 and out["lines"][0]["line"] == "g_drift_deg_hr_per_g"
    assert out["sobol"]["g_drift_deg_hr_per_g"]["com_offset_m"]["S1"] == pytest.approx(1.0, abs=0.1)
    tf.write_text('[com_offset_m]\ndistribution = "normal"\nsigma_um = 2\n', encoding="utf-8")
    assert cli.main(["yield", "--tolerances", str(tf), "--budget", str(bf)]) == 2
    assert "com_offset_m.sigma_um" in capsys.readouterr().err
    assert cli.main(["yield", "--tolerances", str(tmp_path / "none.toml"), "--budget", str(bf)]) == 2
    assert "no such file" in capsys.readouterr().err


def test_what_the_reports_table_implies_about_the_build(ch46c):
    # docs/yield.md: mass unbalance and compliance are not among the report's sensor-level rows
    # above 0.001 deg/hr: |dz| <= 6.62 um and |K_a - K_r| <= 3.61e-9 m/N for the SDG-1 in ch46c
    lp = loop_mod.loop_preset("25hz", SDG1, scale_factor_asymmetry=50e-6)
    lim = ys.implied_limits(SDG1, lp, ch46c.spectrum(), 0.001 / 206264.806)
    assert lim["com_offset_m"] == pytest.approx(6.62e-6, rel=2e-3)
    assert lim["anisoelasticity_m_per_n"] == pytest.approx(3.61e-9, rel=2e-3)

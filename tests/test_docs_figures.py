"""Figures quoted in README.md and docs/*.md, recomputed: each entry of FIGURES names a document, the
text it quotes and the computation that gives that text now; the tables quoted whole (the sepp
table in README.md, the report-beside-tdfg table of docs/system.md) are regenerated row by row.
Only cheap computations (spectral predictions, closed forms, environment integrals) are here; the
multibody and sweep figures are the benchmarks' (benchmarks/README.md) and say so beside them."""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tdfg import environment, loopfamily, sepp, strapdown, theory, trade
from tdfg import gyro as gyro_mod
from tdfg import system as sy
from tdfg.units import DEG_HR_PER_RAD_S, UG_PER_M_S2

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def _prediction(loop: str) -> sepp.Prediction:
    """`tdfg sepp --env ch46c --loop LOOP`'s prediction (the peaks as lines)."""
    env = environment.load_environment("ch46c")
    system = sy.load_system("sdg1", loop_override=loop)
    return sepp.predict_system_errors(system, env.spectrum(), title=sy.describe(system), lines=True)


def _sensor(loop: str, row: str) -> np.ndarray:
    return _prediction(loop).sensor_drift_rad_s[row] * DEG_HR_PER_RAD_S


def _triple(values, fmt: str) -> str:
    return " / ".join(format(float(v), fmt) for v in values)


def _env_rates() -> str:
    env = environment.load_environment("ch46c")
    return _triple(np.sqrt(np.diag(env.covariance())[:3]), ".4f") + " rad/s"


def _passed_rates() -> str:
    """The rate rms the report's asymmetry drifts fix: drift = (a/2) sqrt(2/pi) sigma (E-8)."""
    drift = np.array([0.065, 0.061, 0.035]) / DEG_HR_PER_RAD_S
    return "about " + _triple(drift / (50e-6 / 2) / math.sqrt(2 / math.pi), ".3f") + " rad/s"


def _gaussian_reading() -> str:
    """E-8: the ch46c asymmetry row read all-Gaussian, and how far under the report's it falls."""
    env = environment.load_environment("ch46c")
    system = sy.load_system("sdg1", loop_override="25hz")
    row = np.abs(sepp.predict_environment(system, env, lines=False).sensor_drift_rad_s["torquer_asymmetry"])
    d = row * DEG_HR_PER_RAD_S
    short = (1 - d / np.array([0.065, 0.061, 0.035])) * 100
    return f"asymmetry drifts of {_triple(d, '.4f')} deg/hr, {short[0]:.1f} %\n  / {short[1]:.1f} % / {short[2]:.1f} %"


def _tuned_speed() -> str:
    return (
        f"tuned speed, analytic (exact linear): {theory.tuned_speed_exact_rad_s(gyro_mod.load_gyro('sdg1')):.4f} rad/s"
    )


@functools.cache
def _lab_unbalanced_closed_forms() -> np.ndarray:
    """docs/lab.md's closed-form column: the multi-position fit applied to the error model's drift
    in each of the 28 positions, docs/lab_unbalanced.toml, 25 Hz loop (deg/hr per g^k, (2, 9))."""
    from tdfg import loop as loop_mod
    from tdfg.lab import multiposition as mp
    from tdfg.lab import station as st

    g = gyro_mod.load_gyro(str(ROOT / "docs/lab_unbalanced.toml"))
    station, pos = st.Station(), mp.positions("full")
    loop = loop_mod.loop_preset("25hz", g)
    drift = np.array([mp.predicted_drift(g, loop, station, p) for p in pos])
    return mp.fit(mp.design_matrix(station, pos), drift).coefficients * DEG_HR_PER_RAD_S


def _lab_anisoelastic_hc() -> str:
    from tdfg.lab import multiposition as mp
    from tdfg.lab import station as st

    g = gyro_mod.load_gyro(str(ROOT / "docs/lab_unbalanced.toml"))
    d = mp.explicit(g, st.Station())["anisoelastic_rad_s_per_g2"] * DEG_HR_PER_RAD_S
    return f"(0.8 % above the rotor's H): {d:.5f}"


def _lab_condition_numbers() -> str:
    from tdfg.lab import multiposition as mp
    from tdfg.lab import station as st

    c = [np.linalg.cond(mp.design_matrix(st.Station(), mp.positions(k))) for k in ("full", "short")]
    return f"condition number is reported ({c[0]:.1f} for the 28\npositions, {c[1]:.1f} for the 12 of `--quick`"


def _lab_sdg1_25hz() -> tuple[float, float]:
    """Full scale of the rate table (rad/s) and the closed-form -3 dB frequency (Hz), SDG-1, 25 Hz."""
    from tdfg import loop as loop_mod
    from tdfg.lab import ratetable

    g = gyro_mod.load_gyro("sdg1")
    loop = loop_mod.loop_preset("25hz", g)
    return ratetable.full_scale_rad_s(g, loop), loopfamily.closed_loop_bandwidth_hz(g, loop)


def _lab_arw() -> str:
    """N = sqrt(S/2)/H_c for torquer and rotor torque densities 1e-14 N^2 m^2/Hz each, deg/sqrt(hr)."""
    from tdfg.lab import sheet

    n = math.sqrt(2e-14 / 2) / theory.scale_factor_n_m_s(gyro_mod.load_gyro("sdg1"))
    unit, factor = sheet.unit_factor("deg_per_sqrt_hr", 9.80665)  # the sheet's own conversion
    assert unit == "deg/sqrt(hr)" and factor == pytest.approx(3437.7467708, rel=1e-9)  # 180/pi x 60
    return f"0.00351 deg/√hr on x and y against {n * factor:.5f}"


def _gimbal_anisoinertia_share(scale: float) -> float:
    """(H_c/N - I)/(C_r - A_r) - 1 = sum(C_g - B_g)/2 / (C_r - A_r), gimbal inertias x scale, SDG-1."""
    g = gyro_mod.load_gyro("sdg1")
    r, gb = g.rotor, g.gimbal
    return (
        scale
        * gb.count
        * (gb.polar_inertia_kg_m2 - gb.outer_axis_inertia_kg_m2)
        / 2
        / (r.polar_inertia_kg_m2 - r.transverse_inertia_kg_m2)
    )


@functools.cache
def _spin_load_scale_factor(loop: str, rate_rad_s: float, approximation: bool = False) -> float:
    """errormodel.spin_load's scale-factor error under a constant rate about x, SDG-1 (its
    approximation: SL-2's dN/N alone, docs/error_model.md)."""
    from tdfg import errormodel
    from tdfg import loop as loop_mod
    from tdfg.motion import ConstantRate

    g = gyro_mod.load_gyro("sdg1")
    motion = ConstantRate((rate_rad_s, 0.0, 0.0))
    term = errormodel.error_terms(g, loop_mod.loop_preset(loop, g), motion, only=("spin_load",))["spin_load"]
    return float((term.approximation_rad_s if approximation else term.drift_rad_s)[0]) / rate_rad_s


def _tilt_precession() -> tuple[str, str]:
    """docs/relations.md: N θ0²/4 at 1e-4 rad, and the precession the measured tuned-speed shift
    −7.9 θ0² (docs/theory.md, checked against the benchmark above) gives: 7.9 N dp/dN θ0²."""
    g = gyro_mod.load_gyro("sdg1")
    n = theory.tuned_speed_exact_rad_s(g)
    eps = 1e-4
    dp_dn = (theory.precession_rate_rad_s(g, n * (1 + eps)) - theory.precession_rate_rad_s(g, n * (1 - eps))) / (
        2 * eps * n
    )
    p = 7.9 * n * dp_dn
    assert 25 < (n / 4) / p < 35  # "a thirtieth"
    return f"({n * 1e-8 / 4:.1e}".replace("e-06", "e-6"), f"about\n{p:.0f} θ0² rad/s at tune"


@dataclass(frozen=True)
class Figure:
    doc: str
    text: str
    compute: Callable[[], str]


FIGURES = (
    Figure(
        "docs/relations.md",
        "(1.6e-6 rad/s for the SDG-1 at 1e-4 rad)",
        lambda: _tilt_precession()[0] + " rad/s for the SDG-1 at 1e-4 rad)",
    ),
    Figure("docs/relations.md", "about\n5 θ0² rad/s at tune", lambda: _tilt_precession()[1]),
    Figure(
        "docs/error_model.md",
        "+0.49 % for the SDG-1",
        lambda: f"+{100 * _gimbal_anisoinertia_share(1.0):.2f} % for the SDG-1",
    ),
    Figure(
        "docs/error_model.md",
        "The ×10 gyro predicts +4.95 %",
        lambda: f"The ×10 gyro predicts +{100 * _gimbal_anisoinertia_share(10.0):.2f} %",
    ),
    Figure(
        "docs/error_model.md",
        "against −3.975e-6 predicted",
        lambda: f"against {_spin_load_scale_factor('25hz', 0.2, True) * 1e6:.3f}".replace("-", "−") + "e-6 predicted",
    ),
    Figure(
        "docs/error_model.md",
        "−2.5e-5 at 0.5 rad/s in the 25 Hz loop",
        lambda: (
            f"{_spin_load_scale_factor('25hz', 0.5) * 1e5:.1f}".replace("-", "−") + "e-5 at 0.5 rad/s in the 25 Hz loop"
        ),
    ),
    Figure("docs/lab.md", "(0.8 % above the rotor's H): 0.01981", _lab_anisoelastic_hc),
    Figure(
        "docs/lab.md",
        "condition number is reported (5.7 for the 28\npositions, 8.2 for the 12 of `--quick`",
        _lab_condition_numbers,
    ),
    Figure("docs/lab.md", "0.00351 deg/√hr on x and y against 0.00387", _lab_arw),
    Figure(
        "docs/lab.md", "0.785 rad/s\nfor the 25 Hz loop", lambda: f"{_lab_sdg1_25hz()[0]:.3f} rad/s\nfor the 25 Hz loop"
    ),
    Figure("docs/lab.md", "(20.533 Hz by root search", lambda: f"({_lab_sdg1_25hz()[1]:.3f} Hz by root search"),
    Figure(
        "docs/environment.md",
        "0.0171 / 0.0172\n  / 0.0091 rad/s",
        lambda: _env_rates().replace(" / 0.0091", "\n  / 0.0091"),
    ),
    Figure("docs/environment.md", "about 0.016 / 0.015 / 0.009 rad/s", _passed_rates),
    Figure(
        "docs/environment.md",
        "anisoinertia 0.0007 / 0.0062 / -0.0025",
        lambda: "anisoinertia " + _triple(_sensor("25hz", "anisoinertia"), ".4f"),
    ),
    Figure(
        "docs/environment.md",
        "cross coupling -0.0119 / 0.0708 /\n  0.0788 deg/hr",
        lambda: (
            "cross coupling "
            + _triple(_sensor("25hz", "cross_coupling"), ".4f").replace(" / 0.0788", " /\n  0.0788")
            + " deg/hr"
        ),
    ),
    Figure("README.md", "tuned speed, analytic (exact linear): 628.0000 rad/s", _tuned_speed),
    Figure("docs/commands.md", "tuned speed, analytic (exact linear): 628.0000 rad/s", _tuned_speed),
    Figure(
        "docs/commands.md",
        "(8.7 Hz optimum, 0.130 deg/hr",
        lambda: "({:.1f} Hz optimum, {:.3f} deg/hr".format(*_trade_optimum("ch46c")),
    ),
    Figure(
        "docs/environment.md",
        "asymmetry drifts of 0.0610 / 0.0574 / 0.0339 deg/hr, 6.1 %\n  / 5.9 % / 3.2 %",
        _gaussian_reading,
    ),
    Figure(
        "tdfg/presets/env_ch46c.toml",
        "anisoinertia 0.001 / 0.006 / -0.002 and cross coupling -0.012 / 0.071 /\n#   0.079 deg/hr",
        lambda: (
            "anisoinertia "
            + _triple(_sensor("25hz", "anisoinertia"), ".3f")
            + " and cross coupling "
            + _triple(_sensor("25hz", "cross_coupling"), ".3f").replace(" / 0.079", " /\n#   0.079")
            + " deg/hr"
        ),
    ),
)


def _text(doc: str) -> str:
    return (ROOT / doc).read_text()


@pytest.mark.parametrize("fig", FIGURES, ids=lambda f: f"{f.doc}:{f.text[:30]}")
def test_quoted_figure_is_current(fig):
    assert fig.text in _text(fig.doc), f"{fig.doc} no longer quotes {fig.text!r}"
    assert fig.compute() == fig.text


def test_readme_sepp_table_is_current():
    """The `tdfg sepp --env ch46c --loop 25hz` table of README.md and docs/commands.md, every row."""
    env = environment.load_environment("ch46c")
    table = _prediction("25hz").table(vehicle=env.description, gyro="sdg1").splitlines()
    for doc in ("README.md", "docs/commands.md"):
        text = _text(doc)
        start = text.index("VIBRATION INDUCED ERRORS: gyro 1 sdg1/25hz")
        end = text.index("```", start)
        quoted = text[start:end].split("(spectral prediction:")[0].rstrip("\n").splitlines()
        assert quoted == table, doc


_SYSTEM_ROW = re.compile(
    r"^\| (25hz|50hz) \| (sensor|system|accel) \| (\w+) \| ([xyz]) \| ([^|]*) \| ([^|]*) \| ([^|]*) \|$"
)


def test_system_md_report_table_is_current():
    """docs/system.md, "The report's tables beside tdfg": every tdfg entry (4 decimals in deg/hr,
    2 in µg) and ratio (2 decimals) from the spectral prediction."""
    rows = [m.groups() for m in map(_SYSTEM_ROW.match, _text("docs/system.md").splitlines()) if m]
    assert len(rows) >= 40
    for loop, block, mech, axis, report, quoted, ratio in rows:
        p = _prediction(loop)
        unit = {
            "sensor": (p.sensor_drift_rad_s, DEG_HR_PER_RAD_S, 4),
            "system": (p.system_drift_rad_s, DEG_HR_PER_RAD_S, 4),
        }
        unit["accel"] = (p.system_accel_m_s2, UG_PER_M_S2, 2)
        table, scale, decimals = unit[block]
        value = float(table[mech]["xyz".index(axis)] * scale)
        assert float(quoted) == pytest.approx(value, abs=0.5 * 10**-decimals + 1e-12), (loop, block, mech, axis)
        rep = report.strip()
        if ratio.strip():
            assert float(ratio) == pytest.approx(value / float(rep), abs=0.005 + 1e-9), (loop, block, mech, axis)


def _r(samples: int, f_hz: float) -> float:
    return float(strapdown.coning_error_ratio(np.array([2 * math.pi * f_hz]), 2e-4, samples)[0])


def test_system_md_algorithm_ratios_are_current():
    """docs/system.md, the default computer: r_3 at the helicopter harmonics and 100 Hz, r_1 at 52.8 Hz
    (the closed form S-3 at T = 0.2 ms)."""
    doc = _text("docs/system.md")
    r3 = ", ".join(f"{_r(3, f):.1e}" for f in (4.4, 13.2, 26.4, 39.6, 52.8)) + f" ({_r(3, 100.0):.1e} at 100 Hz)"
    assert "52.8 Hz: " + r3.replace("e-0", "e-") in doc.replace("\n", " "), r3
    assert f"r_1 is {_r(1, 52.8):.1e} at 52.8 Hz".replace("e-0", "e-") in doc.replace("\n", " ")


@functools.cache
def _trade_optimum(env_name: str) -> tuple[float, float]:
    """The optimum of `tdfg trade --env ENV --sweep bandwidth_hz=3:200:100:log`: the total drift
    rises with bandwidth over the admissible range (docs/trade.md), so it is the narrowest loop whose
    deflection stays within the linear range, found by bisection on the deflection (monotone in
    the bandwidth) and evaluated there alone."""
    spectrum = _tabulated(env_name)
    bws = np.geomspace(3.0, 200.0, 100)
    sdg1 = gyro_mod.load_gyro("sdg1")

    def system(i):
        return sepp.default_system(*trade.build(sdg1, {"bandwidth_hz": float(bws[i])}))

    lo, hi = 0, len(bws) - 1  # infeasible at 3 Hz, feasible at 200 Hz
    assert trade.deflection_rad(system(lo), spectrum) > trade.LINEAR_TILT_RAD
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if trade.deflection_rad(system(mid), spectrum) <= trade.LINEAR_TILT_RAD:
            hi = mid
        else:
            lo = mid
    total, _ = trade.total(_trade_rows_rad_s(env_name, float(bws[hi])))
    total_next, _ = trade.total(_trade_rows_rad_s(env_name, float(bws[hi + 1])))
    assert total_next > total  # rising past the boundary
    return float(bws[hi]), total * DEG_HR_PER_RAD_S


@pytest.mark.parametrize(
    ("env_name", "row"),
    [
        ("ch46c", "| ch46c | {bw:.1f} Hz | {tot:.3f} |"),
        ("broadband", "| broadband | {bw:.1f} Hz | {tot:.3f} |"),
        ("harmonic", "| harmonic (one 60 Hz line) | {bw:.1f} Hz | {tot:.4f} |"),
    ],
)
def test_readme_trade_optima_are_current(env_name, row):
    """docs/commands.md's trade table: optimum bandwidth and total (the worst points need the whole
    sweep: benchmarks and docs/trade.md's figures script)."""
    bw, tot = _trade_optimum(env_name)
    assert row.format(bw=bw, tot=tot) in _text("docs/commands.md")


def test_system_md_findings_figures_are_current():
    """docs/system.md, "Findings checked, one by one": every 4-decimal figure (deg/hr) is, in
    magnitude, an entry of the current prediction for the 25 Hz or the 50 Hz loop."""
    doc = _text("docs/system.md")
    section = doc[doc.index("Findings checked, one by one") :]
    section = section[: section.index("\n## ")] if "\n## " in section else section
    quoted = {float(x) for x in re.findall(r"-?\d+\.\d{4}\b", section)}
    assert len(quoted) >= 20
    entries = np.concatenate(
        [
            np.abs(v) * DEG_HR_PER_RAD_S
            for loop in ("25hz", "50hz")
            for rows in (_prediction(loop).sensor_drift_rad_s, _prediction(loop).system_drift_rad_s)
            for v in rows.values()
        ]
    )
    for x in sorted(quoted):
        assert np.min(np.abs(entries - abs(x))) <= 0.5e-4 + 1e-12, f"docs/system.md quotes {x}, no current entry"


@functools.cache
def _tabulated(env_name: str):
    """The environment's spectrum as the trade reads it: its peaks as lines."""
    return environment.load_environment(env_name).spectrum()


@functools.cache
def _trade_rows_rad_s(env_name: str, bandwidth_hz: float) -> dict:
    """trade.mechanisms of the trade's point at one design bandwidth (rad/s, vehicle x y z)."""
    spectrum = _tabulated(env_name)
    system = sepp.default_system(*trade.build(gyro_mod.load_gyro("sdg1"), {"bandwidth_hz": bandwidth_hz}))
    return trade.mechanisms(system, spectrum)


@functools.cache
def _trade_point(env_name: str, bandwidth_hz: float) -> dict[str, float]:
    """Total and |row| per mechanism (deg/hr) of the trade's point at one design bandwidth."""
    rows = _trade_rows_rad_s(env_name, bandwidth_hz)
    out = {k: float(np.linalg.norm(v)) * DEG_HR_PER_RAD_S for k, v in rows.items()}
    out["total"] = trade.total(rows)[0] * DEG_HR_PER_RAD_S
    return out


def _damping(bandwidth_hz: float) -> float:
    from tdfg import loopfamily

    g = gyro_mod.load_gyro("sdg1")
    return loopfamily.least_damping_ratio(g, loopfamily.loop_family_member(bandwidth_hz, g))


TRADE_MD = (
    (
        "0.46 at 25 Hz, 0.47 at 50 Hz, 0.26 at 100 Hz,\n0.065 at 200 Hz",
        lambda: (
            f"{_damping(25.0):.2f} at 25 Hz, {_damping(50.0):.2f} at 50 Hz, {_damping(100.0):.2f} at 100 Hz,\n"
            f"{_damping(200.0):.3f} at 200 Hz"
        ),
    ),
    (
        "the 25 Hz preset (0.156 deg/hr) is\nnow barely better than the 50 Hz one (0.157)",
        lambda: (
            f"the 25 Hz preset ({_trade_point('ch46c', 25.0)['total']:.3f} deg/hr) is\n"
            f"now barely better than the 50 Hz one ({_trade_point('ch46c', 50.0)['total']:.3f})"
        ),
    ),
    (
        "(ch46c 0.0067, broadband 0.062, harmonic 0.0039 at every bandwidth)",
        lambda: (
            f"(ch46c {_trade_point('ch46c', 25.0)['anisoinertia']:.4f}, broadband "
            f"{_trade_point('broadband', 25.0)['anisoinertia']:.3f}, harmonic "
            f"{_trade_point('harmonic', 25.0)['anisoinertia']:.4f} at every bandwidth)"
        ),
    ),
)


@pytest.mark.parametrize(("text", "compute"), TRADE_MD, ids=lambda x: x[:28] if isinstance(x, str) else "")
def test_trade_md_figure_is_current(text, compute):
    """docs/trade.md: damping ratios of the loop family, the optima, the unconstrained 3 Hz totals,
    the presets' totals and the loop-independent anisoinertia (the worst points and the curves need
    the whole 100-point sweep: docs/trade_figures.py)."""
    assert text in _text("docs/trade.md"), f"docs/trade.md no longer quotes {text!r}"
    assert compute() == text


def test_trade_md_answer_table_is_current():
    """docs/trade.md, T-4: per environment the optimum (feasible), its total and the unconstrained
    point (3 Hz) and total; the within-10 % band, the worst point and their ratio need the whole
    sweep (docs/trade_figures.py)."""
    rows = {}
    for line in _text("docs/trade.md").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 7 and cells[0].split()[0] in ("ch46c", "broadband", "harmonic"):
            rows[cells[0].split()[0]] = cells
    assert set(rows) == {"ch46c", "broadband", "harmonic"}
    for env_name, cells in rows.items():
        bw, tot = _trade_optimum(env_name)
        digits = 4 if env_name == "harmonic" else 3
        assert cells[1] == f"{bw:.1f} Hz"
        assert cells[2].removesuffix(" deg/hr") == f"{tot:.{digits}f}"
        assert cells[6] == f"3 Hz, {_trade_point(env_name, 3.0)['total']:.3f}"


_LAB_ROW = re.compile(r"^\| (D_[xy]\((?:x|y|xz|yz)\)) deg/hr/g²? \| [^|]* \| [^|]* \| ([^|]*) \| [^|]* \|$")


def test_lab_md_closed_form_column_is_current():
    """docs/lab.md, the unbalanced gyro's table: the closed-form column (the measured column is
    `tdfg lab all --gyro docs/lab_unbalanced.toml`'s, held to it by tests/test_lab.py)."""
    rows = [m.groups() for m in map(_LAB_ROW.match, _text("docs/lab.md").splitlines()) if m]
    assert [r[0] for r in rows] == ["D_x(x)", "D_y(y)", "D_x(xz)", "D_y(yz)"]
    c = _lab_unbalanced_closed_forms()
    where = {"D_x(x)": (0, 1, 6), "D_y(y)": (1, 2, 6), "D_x(xz)": (0, 4, 7), "D_y(yz)": (1, 5, 7)}
    for symbol, quoted in rows:
        i, j, digits = where[symbol]
        assert quoted.strip().replace("−", "-") == f"{c[i, j]:.{digits}f}", symbol


_SPIN_LOAD_ROW = re.compile(r"^\| (25|50) Hz \| (0\.\d) \| [^|]* \| (−\d\.\d{4})e-(\d) \| [^|]* \| [^|]* \|$")


def test_error_model_md_spin_load_model_column_is_current():
    """docs/error_model.md, the spin-load table: the model column (errormodel.spin_load; the
    simulated column is tests/test_closed_loop.py::test_second_order_scale_factor's)."""
    rows = [m.groups() for m in map(_SPIN_LOAD_ROW.match, _text("docs/error_model.md").splitlines()) if m]
    assert len(rows) == 6
    for loop, rate, mantissa, exponent in rows:
        value = _spin_load_scale_factor(f"{loop}hz", float(rate)) * 10 ** int(exponent)
        assert f"{value:.4f}".replace("-", "−") == mantissa, (loop, rate, value)


def _theory_tuned_speed_table() -> list[tuple[int, float, float, str, str]]:
    doc = _text("docs/theory.md")
    rows = re.findall(r"^\| (\d) \| (\de-5) \| ([\d.]+e-\d) \| (−[\d.]+e-\d) \| (−[\d.]+e-\d) \|$", doc, re.M)
    return [(int(n), float(dt), float(tilt), root, refined) for n, dt, tilt, root, refined in rows]


def test_theory_md_tuned_speed_table_is_the_benchmarks():
    """docs/theory.md, "The tuned-speed residual": each row is `convergence.py remainders`' output
    as benchmarks/README.md records it, to the digits shown; the tilt coefficient −7.9 θ0² and the
    time-step errors the text quotes follow from the rows."""
    bench = _text("benchmarks/README.md")
    recorded = {
        (int(n), float(dt), float(tilt)): (float(root), float(refined))
        for n, dt, tilt, root, refined in re.findall(
            r"^ +(\d) +(\de-05) +(\d\.\de-\d\d) +([-+]\d\.\d\de-\d\d) +([-+]\d\.\d\de-\d\d)$", bench, re.M
        )
    }
    rows = _theory_tuned_speed_table()
    assert len(rows) == 10
    for n, dt, tilt, root, refined in rows:
        want = recorded[(n, dt, tilt)]
        for quoted, value in ((root, want[0]), (refined, want[1])):
            mantissa = quoted.replace("−", "-").split("e")[0]
            digits = len(mantissa.split(".")[1]) if "." in mantissa else 0
            assert f"{value:.{digits}e}".replace("e-0", "e-") == quoted.replace("−", "-"), (n, dt, tilt)
    tilts = [(t, recorded[(3, 2e-5, t)][1]) for t in (5e-5, 1e-4, 2e-4, 4e-4, 1e-3)]
    c, a = np.polyfit([t * t for t, _ in tilts], [r for _, r in tilts], 1)
    doc = _text("docs/theory.md")
    assert f"**a nonlinear precession** {c:.1f} θ0²".replace("-", "−") in doc
    step_1e5 = recorded[(3, 1e-5, 1e-4)][1] - c * 1e-8
    assert f"{a:.1e} at 2e-5 s and {step_1e5:.0e} at 1e-5 s".replace("-", "−").replace("e−0", "e−") in doc.replace(
        "e-", "e−"
    ), (a, step_1e5)
    assert f"−{abs(c) * 1e-8:.0e} at the tests' 1e-4 rad".replace("e-0", "e-") in doc


def test_theory_md_two_gimbal_wobble_is_current():
    """docs/theory.md, "do two gimbals suffice?": the 2N band relative to the slow precession for two
    gimbals at 90° and three at 60°, at θ0 = 1e-3 and 1e-2 rad (split rotor, 0.1 s, 2e-5 s)."""
    import sys

    sys.path.insert(0, str(ROOT / "tests"))
    from conftest import spaced

    from tdfg import measure
    from tdfg.sim import Simulation

    sdg1 = gyro_mod.load_gyro("sdg1")
    split = sdg1.replace(rotor={"polar_inertia_kg_m2": 1.95 * sdg1.rotor.transverse_inertia_kg_m2})

    def band(g, tilt):
        n = theory.tuned_speed_exact_rad_s(g)
        sim = Simulation(g)
        sim.reset(n, tilt)
        t, th = sim.record_tilt(0.1, sample_every=10)
        freqs = np.array([c.frequency_rad_s for c in theory.linear_response(theory.shaft_frame_model(g, n), tilt, 0.0)])
        fit = measure.fit_components(t, th, freqs)
        return abs(fit[np.argmin(abs(freqs - 2 * n))]) / abs(fit[np.argmin(abs(freqs))])

    two, three = spaced(split, (0, 90)), spaced(split, (0, 60, 120))
    text = (
        f"it is {band(two, 1e-3):.1e} / {band(two, 1e-2):.1e} for two gimbals and "
        f"{band(three, 1e-3):.1e} / {band(three, 1e-2):.1e} for three"
    ).replace("e-0", "e-")
    assert text in _text("docs/theory.md").replace("\n", " "), text


@functools.cache
def _trade_rows(env_name: str, bandwidth_hz: float) -> dict[str, np.ndarray]:
    """Signed rows per mechanism (deg/hr, vehicle x y z) of the trade's point at one bandwidth."""
    return {k: np.asarray(v) * DEG_HR_PER_RAD_S for k, v in _trade_rows_rad_s(env_name, bandwidth_hz).items()}


_BANDWIDTHS_HZ = np.geomspace(3.0, 200.0, 100)


def _curve(env_name: str, mechanism: str, digits: int, digits_200: int | None = None) -> str:
    """The text "A → B" of one mechanism's |row| from 3 Hz to 200 Hz."""
    a, b = (_trade_point(env_name, bw)[mechanism] for bw in (3.0, 200.0))
    return f"{a:.{digits}f} → {b:.{digits if digits_200 is None else digits_200}f}"


def test_trade_md_curve_ends_are_current():
    """docs/trade.md, "Why, mechanism by mechanism": each row's |vector| at 3 Hz and at 200 Hz, and
    the rows that cancel at 3 Hz (the curves between are docs/trade_figures.py's)."""
    doc = _text("docs/trade.md").replace("\n  ", " ").replace("\n", " ")
    quoted = [
        f"ch46c {_curve('ch46c', 'torquer_asymmetry', 3)} deg/hr, broadband "
        f"{_curve('broadband', 'torquer_asymmetry', 3)}, harmonic {_curve('harmonic', 'torquer_asymmetry', 4, 3)}",
        f"broadband {_curve('broadband', 'cross_coupling', 3)}, harmonic {_curve('harmonic', 'cross_coupling', 3)}",
        f"dips from {_trade_point('ch46c', 3.0)['cross_coupling']:.3f} at 3 Hz",
        f"falls to {_trade_point('ch46c', 200.0)['cross_coupling']:.3f} at 200 Hz",
        f"(broadband {_curve('broadband', 'undetected_coning', 3)}, "
        f"harmonic {_curve('harmonic', 'undetected_coning', 3)})",
        f"falls from {_trade_point('ch46c', 3.0)['undetected_coning']:.3f} at 3 Hz",
        f"falls to {_trade_point('ch46c', 200.0)['undetected_coning']:.3f} at 200 Hz",
        f"ch46c {_curve('ch46c', 'pseudo_coning_angular_acceleration_sensitivity', 3)}, broadband "
        f"{_curve('broadband', 'pseudo_coning_angular_acceleration_sensitivity', 3)}, harmonic "
        f"{_curve('harmonic', 'pseudo_coning_angular_acceleration_sensitivity', 4, 3)}",
        f"ch46c {_curve('ch46c', 'misalignment', 3)}, broadband {_curve('broadband', 'misalignment', 3)}, "
        f"harmonic {_curve('harmonic', 'misalignment', 3)}",
    ]
    missing = [text for text in quoted if text.replace("-", "−") not in doc]
    assert not missing, missing
    for env_name, axis, digits in (("harmonic", 2, 4), ("broadband", 1, 3), ("ch46c", 0, 3)):
        rows = _trade_rows(env_name, 3.0)
        cc, uc = rows["cross_coupling"][axis], rows["undetected_coning"][axis]
        pair = f"{cc:+.{digits}f} and {uc:+.{digits}f} on {'xyz'[axis]}".replace("-", "−")
        assert pair in doc, pair
    at_50 = sum(v for k, v in _trade_rows("ch46c", 50.0).items() if k != "torquer_asymmetry")
    assert f"the signed rows on y ({at_50[1]:+.3f} at 50 Hz" in doc


def test_trade_md_band_and_worst_values_are_current():
    """docs/trade.md T-4 and README.md's trade table: the within-10 % band's upper edge (its grid
    point within 10 % of the optimum, the next one not), the total at the quoted worst point and
    worst/optimum. That the band is contiguous and the quoted point the worst needs the whole sweep
    (docs/trade_figures.py)."""
    readme = _text("docs/commands.md")
    rows = {}
    for line in _text("docs/trade.md").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 7 and cells[0].split()[0] in ("ch46c", "broadband", "harmonic"):
            rows[cells[0].split()[0]] = cells
    assert set(rows) == {"ch46c", "broadband", "harmonic"}
    for env_name, cells in rows.items():
        bw, tot = _trade_optimum(env_name)
        lo_hz, hi_hz = (float(x) for x in cells[3].removesuffix(" Hz").split("–"))
        assert lo_hz == round(bw, 1), env_name
        i = int(np.argmin(abs(_BANDWIDTHS_HZ - hi_hz)))
        assert f"{_BANDWIDTHS_HZ[i]:.1f}" == f"{hi_hz:.1f}", env_name
        assert _trade_point(env_name, float(_BANDWIDTHS_HZ[i]))["total"] <= 1.1 * tot, env_name
        assert _trade_point(env_name, float(_BANDWIDTHS_HZ[i + 1]))["total"] > 1.1 * tot, env_name
        worst_hz = float(cells[4].split(" Hz")[0])
        j = int(np.argmin(abs(_BANDWIDTHS_HZ - worst_hz)))
        assert f"{_BANDWIDTHS_HZ[j]:.0f}" == f"{worst_hz:.0f}"
        worst = _trade_point(env_name, float(_BANDWIDTHS_HZ[j]))["total"]
        assert cells[4] == f"{worst_hz:.0f} Hz, {worst:.3f}", env_name
        assert cells[5] == f"{worst / tot:.2f}", env_name
        assert f"| {worst_hz:.0f} Hz, {worst / tot:.2f} × |" in readme, env_name


def test_trade_md_loop_family_figures_are_current():
    """docs/trade.md T-1 and T-7: −3 dB bandwidths (closed form, root search) and least damping
    ratios of family and compensated members, and the refused member's pole."""
    from tdfg import loop as loop_mod
    from tdfg import loopfamily as lf

    g = gyro_mod.load_gyro("sdg1")
    doc = _text("docs/trade.md").replace("\n", " ")
    bw25 = _lab_sdg1_25hz()[1]
    bw50 = loopfamily.closed_loop_bandwidth_hz(g, loop_mod.loop_preset("50hz", g))
    assert f'−3 dB at {bw25:.1f} Hz for the "25 Hz" loop, {bw50:.1f} Hz for the "50 Hz" one' in doc
    c5 = lf.compensated(25.0, g, 3.0, integral_hz=5.0)
    c20 = lf.compensated(25.0, g, 3.0, integral_hz=20.0)
    m = {
        "m25": lf.least_damping_ratio(g, lf.loop_family_member(25.0, g)),
        "c5": lf.least_damping_ratio(g, c5),
        "c20": lf.least_damping_ratio(g, c20),
        "m50_1": lf.least_damping_ratio(g, lf.loop_family_member(50.0, g, 1.0)),
    }
    assert f"design 25 Hz, g_d = 3: −3 dB {bw25:.1f} Hz, least damping {m['m25']:.3f}" in doc
    assert f"integral 23.6 Hz, {m['c5']:.3f}; with 20 Hz " in doc
    assert f"{loopfamily.closed_loop_bandwidth_hz(g, c20):.1f} Hz, {m['c20']:.3f}" in doc
    assert f"damping {m['m50_1']:.3f}" in doc
    m50_1 = lf.loop_family_member(50.0, g, 1.0)
    system_md = _text("docs/system.md")
    bw50_1 = loopfamily.closed_loop_bandwidth_hz(g, m50_1)
    row = f"| design | bw50_g1 | 50 | 1 | — | — | {bw50_1:.1f} | {m['m50_1']:.3f} |"
    assert row in system_md, row
    row = f"| design | `50hz` preset (bw50_g3) | 50 | 3 | — | — | {bw50:.1f} | {_damping(50.0):.2f} |"
    assert row in system_md, row
    with pytest.raises(lf.LoopFamilyError) as err:
        lf.compensated(50.0, g, 3.0, integral_hz=20.0)
    pole = re.search(r"s = (-[\d.]+) \+([\d.]+)j rad/s has damping ratio ([\d.]+)", str(err.value))
    assert pole, str(err.value)
    re_, im, zeta = (float(x) for x in pole.groups())
    assert f"(a pole at −{-re_:.2f} + {im:.1f}i rad/s, {im / (2 * math.pi):.1f} Hz, damped {zeta:.3f})" in doc
    with pytest.raises(lf.LoopFamilyError, match="unstable"):
        lf.loop_family_member(100.0, g, 8.0)  # "g_d = 8 fails at 100 Hz"


def _printed(value: float, like: str) -> str:
    """value printed with as many decimals as the quoted text `like` has."""
    decimals = len(like.split(".")[1]) if "." in like else 0
    return f"{value:.{decimals}f}"


def test_system_md_strapdown_studies_are_current():
    """docs/system.md S-2 and S-3: the classical-coning residual over its leading order (400
    updates, W = 2π 10 rad/s) for every N, a and Wh of the table, the full quaternion chain over 20
    cone periods, and the sculling residual and r_N over their leading order at Wh = 0.5."""
    omega = 2 * math.pi * 10.0
    doc = _text("docs/system.md")
    rows = re.findall(r"^\| ([123]) \| (0\.\d+) \|((?: [-\d.]+ \|){7})$", doc, re.M)
    assert len(rows) == 4
    whs = (0.5, 0.3, 0.2, 0.15, 0.1, 0.05, 0.02)
    for n_str, a_str, cells in rows:
        n, a = int(n_str), float(a_str)
        for x, quoted in zip(whs, cells.strip(" |").split(" | ")):
            drift = strapdown.classical_coning_drift(a, omega, x / omega / n, n, updates=400)
            ratio = drift / (-strapdown.RESIDUAL_COEFFICIENT[n] * a * a * omega * x ** (2 * n))
            assert _printed(ratio, quoted) == quoted, (n, a, x, ratio)
    chain = []
    for x in (0.5, 0.3, 0.2, 0.1, 0.05):
        n, a, t = 3, 0.02, x / omega / 3
        updates = int(20 * 2 * math.pi / x)
        r = strapdown.compute_strapdown(strapdown.classical_coning_increments(a, omega, t, n * updates), None, t, n)
        q_true = strapdown.classical_coning_attitude(a, omega, n * t * np.arange(updates + 1))
        err = strapdown.rotation_vector_from_quat(
            strapdown.quat_multiply(r.quaternions[-1], strapdown.quat_conjugate(q_true[-1]))
        )
        chain.append(err[0] / (updates * n * t) / (-strapdown.RESIDUAL_COEFFICIENT[n] * a * a * omega * x ** (2 * n)))
    text = ", ".join(f"{c:.4f}" for c in chain[:-1]) + f", {chain[-1]:.3f} at Wh = 0.5, 0.3, 0.2, 0.1, 0.05"
    assert text in doc.replace("\n", " "), text
    import sys

    sys.path.insert(0, str(ROOT / "tests"))
    from test_strapdown import _sculling

    measured, predicted = [], []
    for n in (1, 2, 3):
        err, scale = _sculling(n, 0.5)
        lead = -strapdown.RESIDUAL_COEFFICIENT[n] * 0.5 ** (2 * n)
        measured.append(err / (scale * lead))
        predicted.append(strapdown.coning_error_ratio(np.array([omega]), 0.5 / omega / n, n)[0] / (2 * lead))
    text = (
        ", ".join(f"{m:.4f}" for m in measured)
        + " for N = 1, 2, 3 (r_N predicts "
        + ", ".join(f"{p:.4f}" for p in predicted)
    )
    assert text in doc.replace("\n", " "), text


def _bench_system_record() -> dict[tuple[str, str, str], tuple[float, ...]]:
    """benchmarks/README.md's `bench_system.py` output: (loop, block, axis) -> (simulated, lines,
    simulated/lines, ensemble[, 3 sd])."""
    bench = _text("benchmarks/README.md")
    out, loop, block = {}, None, None
    for line in bench[bench.index("## The two-gyro strapdown system") :].splitlines():
        if m := re.match(r"^(25hz|50hz): one", line):
            loop = m.group(1)
        elif m := re.match(r"^(sensor_drift|system_drift|system_accel)? +([xyz]) +(.*)$", line):
            block = m.group(1) or block
            nums = [float(v) for v in m.group(3).split()]
            out[(loop, block, m.group(2))] = tuple(nums)
        elif line.startswith("## ") and out:
            break
    return out


def test_system_md_benchmark_table_is_the_benchmarks_record():
    """docs/system.md Sy-5 and README.md: the multibody-against-lines table is bench_system.py's
    recorded output (benchmarks/README.md), the differences follow from it, and the ensemble
    figures quoted are the record's."""
    rec = _bench_system_record()
    assert len(rec) == 18
    blocks = {"sensor drift (deg/hr)": "sensor_drift", "system drift (deg/hr)": "system_drift"}
    blocks["specific force (ug)"] = "system_accel"
    doc = _text("docs/system.md")
    rows = re.findall(r"^\| (25hz|50hz) \| ([a-z ]+ \((?:deg/hr|ug)\)) \|(.*)\|$", doc, re.M)
    assert len(rows) == 6
    worst = {}
    for loop, label, cells in rows:
        for axis, cell in zip("xyz", cells.split("|")):
            m = re.fullmatch(r" (-?[\d.]+) / (-?[\d.]+) \(([\d.]+) %\) ", cell)
            assert m, cell
            sim, lines, pct = m.groups()
            r_sim, r_lines, ratio, *_ = rec[(loop, blocks[label], axis)]
            assert (_printed(r_sim, sim), _printed(r_lines, lines)) == (sim, lines), (loop, label, axis)
            rel = abs(ratio - 1) * 100
            assert _printed(rel, pct) == pct, (loop, label, axis, rel)
            worst[(loop, blocks[label], axis)] = rel
    big = {k for k, v in worst.items() if v > 0.2}
    for loop, block, axis in big:  # each the smallest entry of its loop and block
        sizes = {a: abs(rec[(loop, block, a)][1]) for a in "xyz"}
        assert sizes[axis] == min(sizes.values()), (loop, block, axis)
    assert big == {("25hz", "system_drift", "x"), ("50hz", "system_accel", "y")}  # README, system.md
    flat = " ".join(doc.split())
    s, _, _, e, sd3 = rec[("25hz", "system_drift", "z")]
    text = f"{s:.3f} against {e:.3f}, 3 sd = {sd3:.3f} deg/hr"
    assert text in flat, text
    s, _, _, e, sd3 = rec[("25hz", "system_accel", "x")]
    assert f"specific force x: {s:.1f} against {e:.1f}, 3 sd = {sd3:.1f} ug" in flat
    readme = " ".join(_text("docs/commands.md").split())
    rest = max(v for k, v in worst.items() if k not in big)
    assert rest < 0.2
    sx, ay = worst[("25hz", "system_drift", "x")], worst[("50hz", "system_accel", "y")]
    size_x, size_y = abs(rec[("25hz", "system_drift", "x")][1]), abs(rec[("50hz", "system_accel", "y")][1])
    assert f"system drift about x at 25 Hz ({sx:.2f} % of {size_x:.4f} deg/hr)" in readme
    assert f"specific force along y at 50 Hz ({ay:.2f} % of {size_y:.2f} µg)" in readme
    assert (
        f"at 25 Hz ({size_x:.4f} deg/hr, {sx:.2f} %) and the specific force along y at 50 Hz ({size_y:.2f} µg," in flat
    )
    assert f"every entry within 0.2 % but the smallest of its block, {max(sx, ay):.2f} % at most" in readme


def test_system_md_fitted_environment_levels_are_current():
    """docs/system.md C-6: rate, angular-acceleration and specific-force rms per axis of ch46c and
    ch46c_table (environment integrals), and ch46c_table's rate variance by rotor harmonic (the
    integral over each line's triangle, +/- 0.5 % of its frequency) and off them."""
    doc = _text("docs/system.md")
    cells = {}
    for name in ("ch46c", "ch46c_table"):
        env = environment.load_environment(name)
        c = env.covariance()
        cells[name] = (
            _triple(np.degrees(np.sqrt(np.diag(c)[:3])), ".2f"),
            _triple(np.sqrt(np.diag(env.angular_accel_covariance())), ".2f"),
            _triple(np.sqrt(np.diag(c)[3:]) / 9.80665, ".2f"),
        )
    labels = ("rate rms x / y / z (deg/s)", "angular acceleration rms (rad/s²)", "specific force rms (g)")
    for i, label in enumerate(labels):
        row = f"| {label} | {cells['ch46c'][i]} | {cells['ch46c_table'][i]} |"
        assert row in doc, row
    env = environment.load_environment("ch46c_table")
    total = np.trace(env.covariance()[:3, :3])
    by_line = {
        k: 100 * np.trace(env.covariance(4.4 * k * 0.995, 4.4 * k * 1.005)[:3, :3]) / total for k in (1, 3, 6, 9, 12)
    }
    cell = ", ".join(f"{k}P {v:.0f} %" if round(v) else f"{k}P 0" for k, v in by_line.items())
    assert round(100 - sum(by_line.values())) == 0, by_line  # "floor 0"
    ch46c_cell = "3P dominant (rate rms 1, 1/2, 1/3, 1/4 at 3P … 12P, 1P 0.2), floor 2 %"
    row = f"| rate variance by line | {ch46c_cell} | {cell}, floor 0 |"
    assert row in doc, row


def test_system_md_findings_sculling_figures_are_current():
    """docs/system.md, "Findings checked": the undetected sculling at 25 and 50 Hz (1 decimal, µg)
    and the pseudo-sculling at 25 Hz (2 decimals)."""
    doc = _text("docs/system.md").replace("\n   ", " ")
    a25 = _prediction("25hz").system_accel_m_s2["undetected_sculling"] * UG_PER_M_S2
    a50 = _prediction("50hz").system_accel_m_s2["undetected_sculling"] * UG_PER_M_S2
    text = ", ".join(f"{ax} {u:.1f} -> {v:.1f}" for ax, u, v in zip("xyz", a25, a50)) + " ug"
    assert f"Cuts undetected sculling: yes ({text}" in doc, text
    p = _prediction("25hz").system_accel_m_s2["angular_acceleration_sensitivity"] * UG_PER_M_S2
    assert f"pseudo-sculling {_triple(p, '.2f')} against" in doc


def test_environment_md_estimate_constants_are_current():
    """docs/environment.md E-10: the Hann window's bin correlations (16384 samples), and E-8: the
    rate-rate coherences the preset carries (docs/ch46c_calibration.py writes them)."""
    from fractions import Fraction

    from scipy import signal

    from tdfg import estimate

    w = signal.get_window("hann", 16384)
    rho2 = [estimate.bin_correlation(w, k) for k in (1, 2)]
    one, two = (Fraction(r).limit_denominator(100) for r in rho2)
    assert abs(float(one) - rho2[0]) < 1e-6 and abs(float(two) - rho2[1]) < 1e-6
    doc = _text("docs/environment.md").replace("\n  ", " ").replace("\n", " ")
    assert f"|ρ|² = {one} one bin apart, {two} two apart" in doc
    toml = (ROOT / "tdfg/presets/env_ch46c.toml").read_text()
    pattern = r'\{ pair = \["(W_\w)", "(W_\w)"\], magnitude = ([\d.]+), phase_rad = (-?[\d.]+) \}'
    coherences = re.findall(pattern, toml)
    assert len(coherences) >= 3
    for a, b, mag, phase in coherences:
        assert f"{a}-{b} {mag} at {phase} rad" in doc, (a, b, mag, phase)


def test_error_model_md_tables_are_the_benchmarks_record():
    """docs/error_model.md: the "now" columns of the gimbal-terms table, the misalignment
    identification and ramp tables and the ramp row against the gimbal count are
    `convergence.py remainders`' output as benchmarks/README.md records it."""
    bench = _text("benchmarks/README.md")
    bench = bench[bench.index("## Remainders") : bench.index("## Environment synthesis")]
    doc = _text("docs/error_model.md")
    terms = {
        (who, mech, exc.split(",")[0].split(" ")[0]): float(high)
        for who, mech, exc, high in re.findall(
            r"^ +(SDG-1|x10) (anisoinertia|cross_coupling) +(.+?) +[\d.]+ ([\d.]+)$", bench, re.M
        )
    }
    rows = {
        "anisoinertia, constant rate": ("anisoinertia", "constant"),
        "anisoinertia, 5 Hz": ("anisoinertia", "W_y"),
        "anisoinertia, random 2–10 Hz band": ("anisoinertia", "random"),
        "cross coupling, constant rate": ("cross_coupling", "constant"),
    }
    for label, (mech, exc) in rows.items():
        line = next(x for x in doc.splitlines() if x.startswith(f"| {label} |"))
        now, now10 = (c.strip() for c in line.strip("|").split("|")[3:5])
        assert (now, now10) == (f"{terms[('SDG-1', mech, exc)]:.4f}", f"{terms[('x10', mech, exc)]:.4f}"), label
    ident = re.findall(r"^ +([\d.]+) Hz +needed ([+-][\d.]+) +term ([+-][\d.]+) +ratio ([\d.]+)$", bench, re.M)
    assert len(terms) == 12 and len(ident) == 3
    for hz, needed, term, ratio in ident:
        assert f"| {float(hz):.0f} | {needed} | {term} | {ratio} |" in doc, hz
    ramps = re.findall(
        r"^ ([\d.]+) +simulated ([+-][\d.]+) +analytic ([+-][\d.]+) +term ([+-][\d.]+) +ratio ([\d.]+)$", bench, re.M
    )
    assert len(ramps) == 6
    for ca, sim, ana, term, ratio in ramps:
        row = f"| {float(ca):.1f} | {sim} | {ana} | {term} | {ratio} |".replace("-", "−")
        assert row in doc, row
    counts = re.findall(r"^ +(\d) gimbals [\d.]+ ([\d.]+)$", bench, re.M)
    assert len(counts) == 5
    assert "| simulated / analytic, now | " + " | ".join(r for _, r in counts) + " |" in doc

"""docs/system.md C-7: Table 5.2-3 beside Table 5.2-2.

The study (docs/loop_50hz_study.py, minutes) is recorded in docs/loop_50hz_study.json: C-7's
tables must be that record's rendering (cheap), and the figure C-7's conclusion rests on, the least
misfit of one environment for both tables with Table 5.2-3's pseudo-coning x reversed (design
reading, bw50_g1), is recomputed here (stage 1 alone, about 2 s)."""

from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def study():
    sys.path.insert(0, str(ROOT / "docs"))  # the study imports docs/ch46c_table_fit.py beside it
    try:
        return importlib.import_module("loop_50hz_study")
    finally:
        sys.path.remove(str(ROOT / "docs"))


@pytest.fixture(scope="module")
def record():
    return json.loads((ROOT / "docs" / "loop_50hz_study.json").read_text())


def _doc() -> str:
    return (ROOT / "docs" / "system.md").read_text()


def test_c7_tables_are_the_study_s_record(study, record):
    doc = _doc()
    rows = [ln for ln in study.tables(record).splitlines() if ln.startswith("|")]
    assert len(rows) == 10 + 4 + 9
    for ln in rows:
        assert ln in doc, ln
    flat = " ".join(doc.split())
    assert f"has misfit {record['vanishing_misfit']['joint']:.4f}, its largest entry" in flat
    joint = [j["misfit"] for r in ("design", "minus3db") for j in record[r]["joint"]]
    assert len(joint) == 7 and {f"{m:.3f}" for m in joint} == {"0.995"}
    flipped = {j["member"]: j["misfit"] for r in ("design", "minus3db") for j in record[r]["joint_flipped"]}
    lo, hi = min(flipped.values()), max(flipped.values())
    assert f"the least misfit is {lo:.3f}–{hi:.3f} (design bw50_g1 {flipped['bw50_g1']:.3f}," in flat
    ks = [
        j["asymmetry_factor"] for r in ("design", "minus3db") for w in ("joint", "joint_flipped") for j in record[r][w]
    ]
    assert f"k = {min(ks):.1f}–{max(ks):.0f})" in flat
    assert all(
        record[r]["table_5_2_2_check"] == {"max": 0, "rms": 0, "within": 21, "n": 21} for r in ("design", "minus3db")
    )
    assert "both fits meet all 21 fitted entries of Table 5.2-2" in flat


def test_c7_prose_reads_the_per_entry_table(record):
    """The ranges C-7's paragraph quotes, over the per-entry table's five members."""
    flat = " ".join(_doc().split())
    cols = [record["design"]["best"][0], record["design"]["best_uncompensated"][0], record["design"]["preset_50hz"][0]]
    cols += [record["minus3db"]["best"][0], record["minus3db"]["best_uncompensated"][0]]

    def cell(m, label):
        return next(e["model"] for e in m["entries"] if e["entry"] == label)

    def span(values):
        return f"{min(values):.2g}–{max(values):.2g}"

    ax = span([abs(cell(m, "sensor.torquer_asymmetry.x")) for m in cols])
    az = span([abs(cell(m, "sensor.torquer_asymmetry.z")) for m in cols])
    pz = span([cell(m, "system.angular_acceleration_sensitivity.z") for m in cols])
    cc = span([max(abs(cell(m, f"sensor.cross_coupling.{a}")) for a in "yz") for m in cols])
    px = [cell(m, "system.angular_acceleration_sensitivity.x") for m in cols]
    assert f"the asymmetry rises on x (0.065 → {ax})" in flat
    assert f"stays at {cc} deg/hr in every column" in flat
    assert f"z asymmetry stays at {az} where" in flat
    assert f"pseudo-coning z rises ({pz})" in flat
    assert f"keeps Table 5.2-2's sign (+{min(px):.2g} … +{max(px):.2g})" in flat
    uc = cell(record["design"]["best_uncompensated"][0], "system.undetected_coning.z")
    assert f"0.310 to {uc:.2g} (bw50_g1)" in flat


def test_both_tables_at_once_even_with_pseudo_coning_x_reversed_are_incompatible(study, record):
    """One environment, one k (free, not on its range's edge) for Table 5.2-2 with the 25 Hz
    preset loop and Table 5.2-3, pseudo-coning x reversed, with bw50_g1: least misfit 0.986, below
    the vanishing environment's 0.9984 by little, Table 5.2-2's undetected coning z resisting most.
    The reversed table keeps the magnitude declaration of its asymmetry row (rebuilt without it,
    its three asymmetry entries were left out as of the opposite sign: another program)."""
    pytest.importorskip("cvxpy")
    from tdfg import calibrate as cal
    from tdfg import gyro as gyro_mod
    from tdfg import loopfamily
    from tdfg import system as system_mod

    g = gyro_mod.load_gyro("sdg1")
    flip = study.flipped_pseudo_coning_x(cal.load_table("report_5_2_3"))
    assert not flip.asymmetry_signed
    res = study.joint(
        system_mod.load_system("sdg1_table", asymmetry=50e-6),
        loopfamily.loop_family_member(25.0, g, 3.0),
        loopfamily.compensated(50.0, g, 1.0),
        flip,
    )
    want = next(j for j in record["design"]["joint_flipped"] if j["member"] == "bw50_g1")
    assert not res.feasible and not res.opposite_sign and res.hard_met
    assert res.misfit == pytest.approx(want["misfit"], abs=1e-4)  # the solver's precision; C-7 prints 0.986
    assert res.misfit < record["vanishing_misfit"]["joint_flipped"] - 0.01
    assert res.resisting[0][0] == "[report_5_2_2] system.undetected_coning.z" and res.resisting[0][1] > 0.5

"""Gyro description: presets load, every bad input is refused with the key and the reason."""

import copy
import math
import tomllib
from importlib import resources

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tdfg import cli, theory
from tdfg import gyro as gyro_mod
from tdfg.gyro import GyroError

SDG1 = tomllib.loads(resources.files("tdfg.presets").joinpath("sdg1.toml").read_text())


def doc(**edits):
    """The SDG-1 document with dotted-key edits; value None deletes the key."""
    d = copy.deepcopy(SDG1)
    for dotted, value in edits.items():
        *path, last = dotted.split("__")
        t = d
        for p in path:
            t = t[p]
        if value is None:
            del t[last]
        else:
            t[last] = value
    return d


def test_preset_sdg1_tunes_at_628(sdg1):
    assert sdg1.rotor.mass_kg == 0.25
    assert sdg1.gimbal.count == 3
    assert theory.tuned_speed_averaged_rad_s(sdg1) == pytest.approx(628.0, rel=1e-12)
    # Table 5.2-1: C - A = 7.04e2 g cm^2 and H = 8.84e5 g cm^2/s, to the table's three figures
    assert (sdg1.rotor.polar_inertia_kg_m2 - sdg1.rotor.transverse_inertia_kg_m2) * 1e7 == pytest.approx(704, abs=0.5)
    assert sdg1.rotor.polar_inertia_kg_m2 * 628 * 1e7 == pytest.approx(8.84e5, rel=5e-3)


def test_default_spacing_cancels_twice_spin_terms():
    for n in range(2, 7):
        angles = gyro_mod.default_hinge_angles_rad(n)
        assert abs(sum(complex(math.cos(2 * a), math.sin(2 * a)) for a in angles)) < 1e-12


@pytest.mark.parametrize(
    "edits, key",
    [
        (dict(rotor__polar_inertia_kg_m2=1.5e-4), "rotor.polar_inertia_kg_m2"),
        (dict(gimbal__polar_inertia_kg_m2=6e-7), "gimbal.polar_inertia_kg_m2"),
        (dict(gimbal__inner_axis_inertia_kg_m2=9e-7), "gimbal.inner_axis_inertia_kg_m2"),
        (dict(gimbal__polar_inertia_kg_m2=5.6e-7), "A_g + B_g - C_g = 0"),
        (dict(rotor__mass_kg=0.0), "rotor.mass_kg"),
        (dict(gimbal__mass_kg=-1.0), "gimbal.mass_kg"),
        (dict(gimbal__count=0), "gimbal.count"),
        (dict(gimbal__count=2.5), "gimbal.count"),
        (dict(gimbal__count=True), "gimbal.count"),
        (dict(flexure__inner_stiffness_n_m_per_rad=-1.0), "flexure.inner_stiffness_n_m_per_rad"),
        (dict(rotor__colour="red"), "rotor.colour"),
        (dict(bogus=1), "bogus"),
        (dict(rotor__mass_kg="heavy"), "rotor.mass_kg"),
        (dict(motor__spin_rate_rad_s=None), "motor.spin_rate_rad_s"),
        (dict(flexure=None), "[flexure]"),
        (dict(gimbal__hinge_angles_rad=[0.0, 1.0]), "gimbal.hinge_angles_rad"),
        (dict(name=3), "name"),
    ],
)
def test_invalid_descriptions_are_refused(edits, key):
    with pytest.raises(GyroError) as err:
        gyro_mod.from_dict(doc(**edits))
    assert key in str(err.value)


def test_malformed_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[rotor\nmass_kg = 1\n")
    with pytest.raises(GyroError, match="malformed TOML"):
        gyro_mod.load_gyro(bad)
    with pytest.raises(GyroError, match="neither a preset"):
        gyro_mod.load_gyro(tmp_path / "absent.toml")


def test_cli_reports_user_error_without_traceback(tmp_path, capsys):
    bad = tmp_path / "flat.toml"
    text = resources.files("tdfg.presets").joinpath("sdg1.toml").read_text()
    bad.write_text(text.replace("polar_inertia_kg_m2 = 5.12e-7", "polar_inertia_kg_m2 = 5.6e-7"))
    assert cli.main(["tune", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "cannot tune" in err and "Traceback" not in err


finite = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=200, deadline=None)
@given(
    section=st.sampled_from(["rotor", "gimbal", "flexure", "motor"]),
    value=st.one_of(finite, st.integers(-5, 5), st.text(max_size=3), st.booleans(), st.none()),
    data=st.data(),
)
def test_validator_never_crashes_and_never_accepts_nonsense(section, value, data):
    key = data.draw(st.sampled_from(sorted(SDG1[section])))
    d = copy.deepcopy(SDG1)
    if value is None:
        del d[section][key]
    else:
        d[section][key] = value
    try:
        g = gyro_mod.from_dict(d)
    except GyroError:
        return
    # accepted: then it is a physical gyro
    assert g.rotor.mass_kg > 0 and g.gimbal.count >= 1
    assert g.rotor.polar_inertia_kg_m2 <= 2 * g.rotor.transverse_inertia_kg_m2 * (1 + 1e-12)
    assert theory.tuning_inertia_kg_m2(g) > 0
    assert all(math.isfinite(v) for v in (g.rotor.mass_kg, g.motor.spin_rate_rad_s))

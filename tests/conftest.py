"""Shared fixtures: the SDG-1 preset and a single-gimbal test rotor whose modes are well separated."""

import math

import pytest

from tdfg import gyro as gyro_mod


@pytest.fixture(scope="session")
def sdg1() -> gyro_mod.Gyro:
    return gyro_mod.load_gyro("sdg1")


@pytest.fixture(scope="session")
def split_rotor(sdg1) -> gyro_mod.Gyro:
    """SDG-1 with C_r = 1.95 A_r. The SDG-1's own C_r = 2 A_r puts a single gimbal's two shaft-frame
    modes within 0.07 % of each other (the report's 2.3-6); here nutation sits 5 % below 2N, so one
    precession mode exists and its 2N wobble (k_out / 2|h| ~ 0.34 %) can be measured alone."""
    return sdg1.replace(rotor={"polar_inertia_kg_m2": 1.95 * sdg1.rotor.transverse_inertia_kg_m2})


def spaced(g: gyro_mod.Gyro, degrees: tuple[float, ...]) -> gyro_mod.Gyro:
    g = g.with_gimbal_count(len(degrees))
    return g.replace(gimbal={"hinge_angles_rad": tuple(math.radians(d) for d in degrees)})

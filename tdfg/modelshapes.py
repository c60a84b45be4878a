"""Display geometry of the model: massless geoms in group 1 with no contacts, presentation only
(the inertias are explicit, tdfg.model). Gimbal i is a ring of radius ring_radius_m(i, n) in its
own plane, with its inner flexures on its x axis (joined to the shaft by a hub arm) and its outer
flexures on its y axis (joined to the rotor rim by two rotor arms); the rotor is a rim, so that the
gimbals inside it stay visible.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np


def visual(
    body: mujoco.MjsBody,
    kind: mujoco.mjtGeom,
    size: list[float],
    rgba: list[float],
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    quat: list[float] | None = None,
    name: str = "",
) -> None:
    geom = body.add_geom(type=kind, size=size, rgba=rgba, pos=list(pos), contype=0, conaffinity=0, group=1, mass=0.0)
    if quat is not None:
        geom.quat = quat
    if name:
        geom.name = name


# Display geometry (group 1, massless, no contacts: presentation only, the inertias are explicit).
# Gimbal i is a ring of radius ring_radius_m(i, n) in its own plane, with its inner flexures on its
# x axis (joined to the shaft by a hub arm) and its outer flexures on its y axis (joined to the
# rotor rim by two rotor arms); the rotor is a rim, so that the gimbals inside it stay visible.
RING_M = 0.009  # display radius of gimbal 0 (m); further gimbals nest outwards, up to RING_SPAN_M more
RING_SPAN_M = 0.005
RIM_M = 0.018  # display radius of the rotor rim (m)
RING_SEGMENTS, RIM_SEGMENTS = 16, 24
GREY, STEEL, GOLD = [0.6, 0.6, 0.65, 0.25], [0.7, 0.7, 0.75, 1], [0.85, 0.65, 0.2, 1]
INNER_FLEXURE, OUTER_FLEXURE = [0.85, 0.15, 0.15, 1], [0.95, 0.55, 0.1, 1]
GIMBAL_COLOURS = (
    [0.2, 0.4, 0.85, 1],
    [0.2, 0.65, 0.35, 1],
    [0.55, 0.3, 0.75, 1],
    [0.1, 0.6, 0.65, 1],
    [0.75, 0.3, 0.55, 1],
    [0.45, 0.45, 0.2, 1],
)


def ring_radius_m(i: int, gimbals: int) -> float:
    """Display radius of gimbal i of `gimbals` (nested rings, so that none hides another)."""
    return RING_M + (RING_SPAN_M * i / (gimbals - 1) if gimbals > 1 else 0.0)


def segment(body: mujoco.MjsBody, a, b, radius: float, rgba: list[float], name: str = "") -> None:
    """A display capsule from point a to point b (body frame)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, b - a)
    half = float(np.linalg.norm(b - a)) / 2
    visual(
        body, mujoco.mjtGeom.mjGEOM_CAPSULE, [radius, half], rgba, pos=tuple((a + b) / 2), quat=list(quat), name=name
    )


def ring(
    body: mujoco.MjsBody, radius: float, tube: float, segments: int, rgba: list[float], z: float, name: str
) -> None:
    """A display ring about the body's z axis, as a closed chain of capsules."""
    for k in range(segments):
        a0, a1 = 2 * math.pi * k / segments, 2 * math.pi * (k + 1) / segments
        segment(
            body,
            (radius * math.cos(a0), radius * math.sin(a0), z),
            (radius * math.cos(a1), radius * math.sin(a1), z),
            tube,
            rgba,
            name=f"{name}{k}",
        )


def gimbal_display(shaft: mujoco.MjsBody, gimbal: mujoco.MjsBody, i: int, gimbals: int, psi: float) -> None:
    """Gimbal i's display: the ring, its inner flexures (x axis) and outer flexures (y axis), and the
    shaft's hub arm out to the inner flexures along the gimbal's inner axis (hinge angle psi, rad)."""
    radius = ring_radius_m(i, gimbals)
    ring(gimbal, radius, 0.0006, RING_SEGMENTS, GIMBAL_COLOURS[i % len(GIMBAL_COLOURS)], 0.0, f"gimbal{i}_ring")
    for side, sign in (("a", 1.0), ("b", -1.0)):
        visual(
            gimbal,
            mujoco.mjtGeom.mjGEOM_BOX,
            [0.0012, 0.0008, 0.0012],
            INNER_FLEXURE,
            pos=(sign * radius, 0.0, 0.0),
            name=f"gimbal{i}_inner_flexure_{side}",
        )
        visual(
            gimbal,
            mujoco.mjtGeom.mjGEOM_BOX,
            [0.0008, 0.0012, 0.0012],
            OUTER_FLEXURE,
            pos=(0.0, sign * radius, 0.0),
            name=f"gimbal{i}_outer_flexure_{side}",
        )
    cs, sn = math.cos(psi), math.sin(psi)
    segment(
        shaft,
        (-cs * (radius - 0.0012), -sn * (radius - 0.0012), 0.0),
        (cs * (radius - 0.0012), sn * (radius - 0.0012), 0.0),
        0.0005,
        STEEL,
        name=f"shaft_hub_arm{i}",
    )


def rotor_display(seg: mujoco.MjsBody, i: int, gimbals: int, psi: float, dz: float) -> None:
    """The rotor's arms from the rim in to gimbal i's outer flexures (the hinge plane is at -dz in
    the rotor frame), and on the rotor (i = 0) the rim and a mark that shows the spin.
    psi: gimbal i's hinge angle (rad); dz: the rotor's centre-of-mass offset (m)."""
    radius = ring_radius_m(i, gimbals)
    for sign in (1.0, -1.0):
        u = (-sign * math.sin(psi), sign * math.cos(psi))
        segment(
            seg,
            (u[0] * (radius + 0.0012), u[1] * (radius + 0.0012), -dz),
            (u[0] * RIM_M, u[1] * RIM_M, -dz),
            0.0006,
            GOLD,
            name=f"rotor_arm{i}_{'ab'[sign < 0]}",
        )
    if i == 0:
        ring(seg, RIM_M, 0.0016, RIM_SEGMENTS, GOLD, -dz, "rotor_rim")
        visual(
            seg,
            mujoco.mjtGeom.mjGEOM_BOX,
            [0.0025, 0.0012, 0.0025],
            [0.3, 0.2, 0.1, 1],
            pos=(RIM_M, 0.0, -dz),
            name="rotor_mark",
        )

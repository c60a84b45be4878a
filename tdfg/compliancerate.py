"""The compliance under gravity as a rate error linear in the motion (docs/system.md, "The
compliance under gravity").

A compliant rotor under a static specific force f0 = -g (case axes) carries the torque
m^2 f x (K f) (K spin-averaged, tdfg.compliancedyn.spin_averaged) at f = f0 + df. Its part linear in
df, m^2 [df x (K f0) + f0 x (K df)] = M df, is a torque at the motion's own frequencies, and the
loop turns it into indicated rate as it does the mass unbalance's torque m dz J f. The
oscillating specific force in case axes is df = a + f0 x theta, theta = W / (i w): the linear
acceleration and gravity turned into the oscillating case. Per unit case motion [W, a]:

    E = T(w) [ M (f0x / (i w) + (m K_d(0) f0)x i w) Phi(w) , M ]     (f0x: the cross-product matrix),

T(w) the indicated case rate (x, y) per unit torque about the case axes x, y. Gravity turns in the
rotor's axes, not the case's: the rotor, precessed by the rebalance torque, follows the case's
rotation about x, y with the loop's rate transfer G(w) (its lag at 20 Hz on the 25 Hz loop is
some 40 deg), about the spin axis with the shaft; Phi = blockdiag(G, 1). The rotor mass is sprung:
at w it is displaced by -m K_d(w) df (tdfg.compliancedyn, docs/error_model.md E-C1), by -m K_d(0) f0
under gravity, and the suspension's force on it, -m (f + d''), is m (1 + m w^2 K_d(w)) df at w: the
torque d x (force) has M(w) = m^2 [f0x K_d(w) - (K_d(0) f0)x (1 + m w^2 K_d(w))] (E-C3), the
quasi-static M at w = 0; the rotor's angular acceleration on the mass's sag d0 = -m K_d(0) f0 adds
alpha x d0 to the specific force at the mass (E-C4, the second term of E's W part). tdfg.sepp folds
E into each compliant gyro's indicated-rate transfer, so that its system rows (coning and sculling
with the motion) carry it.
"""

from __future__ import annotations

import numpy as np

from tdfg.compliancedyn import dynamic_compliance, spin_averaged
from tdfg.gyro import Gyro


def cross_matrix(v) -> np.ndarray:
    """The cross-product matrix of v: cross_matrix(v) @ u = v x u.

    Parameters
    ----------
    v : (3,) sequence of float
        the vector.

    Returns
    -------
    (3, 3) ndarray of float
        [[0, -v_z, v_y], [v_z, 0, -v_x], [-v_y, v_x, 0]].
    """
    x, y, z = (float(c) for c in v)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def gravity_torque_matrix(gyro: Gyro, gravity_case_m_s2, w_rad_s=None) -> np.ndarray | None:
    """M: the compliance torque's change per unit change of specific force about f0 = -g.

    d(m^2 f x (K f)) = m^2 [df x (K f0) + f0 x (K df)] = m^2 [f0x K - (K f0)x] df, K the spin
    average; at frequencies w the sprung rotor's m^2 [f0x K_d(w) - (K_d(0) f0)x (1 + m w^2 K_d(w))] (E-C3).

    Parameters
    ----------
    gyro : Gyro
        the gyro (its rotor's mass and compliance).
    gravity_case_m_s2 : (3,) sequence of float
        gravity in the gyro's case axes, m/s^2.
    w_rad_s : (n,) ndarray of float, optional
        frequencies of df, rad/s: the sprung rotor's M(w) there (None: the quasi-static M).

    Returns
    -------
    (3, 3) or (n, 3, 3) ndarray or None
        N m per m/s^2, case axes (complex with w_rad_s); None for a rotor without compliance.
    """
    k_rotor = gyro.rotor.compliance_matrix()
    if k_rotor is None:
        return None
    f0 = -np.asarray(gravity_case_m_s2, float)
    m2 = gyro.rotor.mass_kg**2
    if w_rad_s is None:
        k = spin_averaged(k_rotor)
        return m2 * (cross_matrix(f0) @ k - cross_matrix(k @ f0))
    n, m, w = gyro.motor.spin_rate_rad_s, gyro.rotor.mass_kg, np.asarray(w_rad_s, float)
    k0 = np.real(dynamic_compliance(k_rotor, m, n, 0.0))  # real at w = 0 (E-C1)
    kd = dynamic_compliance(k_rotor, m, n, w)
    force = np.eye(3) + m * (w * w)[:, None, None] * kd  # the suspension's force per m df (E-C3)
    return m2 * (cross_matrix(f0) @ kd - cross_matrix(k0 @ f0) @ force)


def compliance_gravity_transfer(
    gyro: Gyro, per_torque: np.ndarray, w_rad_s: np.ndarray, gravity_case_m_s2, follow=None
) -> np.ndarray:
    """E: the indicated case rate per unit case motion from the compliance under gravity.

    Parameters
    ----------
    gyro : Gyro
        the gyro (its rotor's mass and compliance).
    per_torque : (n, 2, 2) ndarray of complex
        T(w): the indicated case rate (x, y) per unit torque about case x, y at each frequency
        (what tdfg.sepp.case_transfers makes of the mass unbalance's torque m dz J f).
    w_rad_s : (n,) ndarray of float
        the frequencies, rad/s, all positive.
    gravity_case_m_s2 : (3,) sequence of float
        gravity in the gyro's case axes, m/s^2.
    follow : (n, 2, 2) ndarray of complex or None, optional
        the rotor's rate about case x, y per unit case rate (the loop's: the rotor, precessed by the
        rebalance torque, follows the case with the loop's lag); None: the rotor turns with the
        case. Gravity turns in the rotor's axes, theta = follow W / (i w) about x, y.

    Returns
    -------
    (n, 2, 6) ndarray of complex
        per unit case motion (W rad/s, a m/s^2); zero for a rotor without compliance.
    """
    w = np.asarray(w_rad_s, float)
    m = gravity_torque_matrix(gyro, gravity_case_m_s2, w)
    out = np.zeros((len(w), 2, 6), complex)
    if m is None:
        return out
    f0 = -np.asarray(gravity_case_m_s2, float)
    m = m[:, :2]  # the torque about case x, y
    out[:, :, 3:] = per_torque @ m
    turn = np.broadcast_to(np.eye(3, dtype=complex), (len(w), 3, 3)).copy()
    if follow is not None:
        turn[:, :2, :2] = follow
    # the specific force at the rotor mass per unit rotor rate: gravity turned in the rotor's axes,
    # f0 x theta, and the rotor's angular acceleration on the mass's sag d0 = -m K_d(0) f0, alpha x d0 (E-C4)
    r = gyro.rotor
    sag = r.mass_kg * np.real(dynamic_compliance(r.compliance_matrix(), r.mass_kg, gyro.motor.spin_rate_rad_s, 0.0))
    s_ = (1j * w)[:, None, None]
    turned = cross_matrix(f0) / s_ + cross_matrix(sag @ f0) * s_
    out[:, :, :3] = per_torque @ m @ turned @ turn
    return out

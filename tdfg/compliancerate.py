"""The compliance under gravity as a rate error linear in the motion (docs/system.md, "The
compliance under gravity").

A compliant rotor under a static specific force f0 = -g (case axes) carries the torque
m^2 f x (K f) (K spin-averaged, tdfg.errormodel.spin_averaged) at f = f0 + df. Its part linear in
df, m^2 [df x (K f0) + f0 x (K df)] = M df, is a torque at the motion's own frequencies, and the
loop turns it into indicated rate as it does the mass unbalance's torque m dz J f. The
oscillating specific force in case axes is df = a + f0 x theta, theta = W / (i w): the linear
acceleration and gravity turned into the oscillating case. Per unit case motion [W, a]:

    E = T(w) [ M f0x Phi(w) / (i w) , M ]     (f0x the cross-product matrix of f0),

T(w) the indicated case rate (x, y) per unit torque about the case axes x, y. Gravity turns in the
rotor's axes, not the case's: the rotor, precessed by the rebalance torque, follows the case's
rotation about x, y with the loop's rate transfer G(w) (its lag at 20 Hz on the 25 Hz loop is
some 40 deg), about the spin axis with the shaft; Phi = blockdiag(G, 1). tdfg.sepp folds E
into each compliant gyro's indicated-rate transfer, so that its system rows (coning and sculling
with the motion) carry it.
"""

from __future__ import annotations

import numpy as np

from tdfg import errormodel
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


def gravity_torque_matrix(gyro: Gyro, gravity_case_m_s2) -> np.ndarray | None:
    """M: the compliance torque's change per unit change of specific force about f0 = -g.

    d(m^2 f x (K f)) = m^2 [df x (K f0) + f0 x (K df)] = m^2 [f0x K - (K f0)x] df.

    Parameters
    ----------
    gyro : Gyro
        the gyro (its rotor's mass and compliance).
    gravity_case_m_s2 : (3,) sequence of float
        gravity in the gyro's case axes, m/s^2.

    Returns
    -------
    (3, 3) ndarray of float or None
        N m per m/s^2, case axes; None for a rotor without compliance.
    """
    k_rotor = gyro.rotor.compliance_matrix()
    if k_rotor is None:
        return None
    f0 = -np.asarray(gravity_case_m_s2, float)
    k = errormodel.spin_averaged(k_rotor)
    return gyro.rotor.mass_kg**2 * (cross_matrix(f0) @ k - cross_matrix(k @ f0))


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
    m = gravity_torque_matrix(gyro, gravity_case_m_s2)
    w = np.asarray(w_rad_s, float)
    out = np.zeros((len(w), 2, 6), complex)
    if m is None:
        return out
    f0x = cross_matrix(-np.asarray(gravity_case_m_s2, float))
    out[:, :, 3:] = per_torque @ m[:2]
    turn = np.broadcast_to(np.eye(3, dtype=complex), (len(w), 3, 3)).copy()
    if follow is not None:
        turn[:, :2, :2] = follow
    out[:, :, :3] = (per_torque @ (m[:2] @ f0x) @ turn) / (1j * w)[:, None, None]
    return out

"""The compliant rotor's displacement per unit specific force, case axes: quasi-static or sprung.

The report's 4.2-5 ... 4.2-9 (B-2) take the rotor mass displaced quasi-statically, d = -m K f,
K the rotor-axes compliance averaged over a spin turn (spin_averaged). A rotor mass m on a
suspension of compliance K has its own modes: in the rotor's axes, turning at the spin rate N
about z, the mass obeys the linear, time-invariant

    m (d'' + 2 Om x d' + Om x (Om x d)) + K^-1 d = -m f_r,        Om = (0, 0, N),

and a case-axes specific force F exp(i w t) reaches it as the three rotor-axes lines P_a F
exp(i (w - a N) t), a = -1, 0, 1 (R(N t) = sum_a P_a exp(i a N t), R the spin's turn). The part of
the case-axes displacement at w itself, the only one a product with f at w rectifies, is
d(w) = -m K_d(w) F with (docs/error_model.md, "The sprung rotor's dynamic compliance", E-C1)

    K_d(w) = sum_a P_a Z(w - a N)^-1 P_a,   Z(v) = K^-1 - m v^2 1 + 2 i v m Om x + m Om x Om x.

For a spin-axisymmetric K it is K (1 - m w^2 K)^-1 in case axes (E-C2), and K at w = 0.
"""

from __future__ import annotations

import math

import numpy as np

from tdfg.errors import TdfgValueError

#: R(N t) = sum_a P_a exp(i a N t) for the turn about z: a = +1, -1, 0.
_P = (
    (1, 0.5 * np.array([[1, 1j, 0], [-1j, 1, 0], [0, 0, 0]])),
    (-1, 0.5 * np.array([[1, -1j, 0], [1j, 1, 0], [0, 0, 0]])),
    (0, np.diag([0.0, 0.0, 1.0]).astype(complex)),
)


def spin_averaged(k_rotor: np.ndarray) -> np.ndarray:
    """Case-frame compliance seen by the spinning rotor: the mean of R K R^T over a turn (exact
    with 8 equally spaced angles for a quadratic form).

    Parameters
    ----------
    k_rotor : (3, 3) ndarray of float
        the compliance in rotor axes, m/N.

    Returns
    -------
    (3, 3) ndarray of float
        the case-axes mean, m/N.
    """
    out = np.zeros((3, 3))
    for a in np.arange(8) * math.pi / 4:
        c, s = math.cos(a), math.sin(a)
        rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        out += rz @ k_rotor @ rz.T
    return out / 8


def dynamic_compliance(k_rotor: np.ndarray, mass_kg: float, spin_rate_rad_s: float, w_rad_s) -> np.ndarray:
    """K_d(w): the sprung rotor's case-axes displacement per unit specific force at w (E-C1).

    Parameters
    ----------
    k_rotor : (3, 3) ndarray of float
        the compliance in rotor axes, m/N (symmetric positive definite).
    mass_kg : float
        the sprung rotor mass, kg.
    spin_rate_rad_s : float
        the spin rate N, rad/s.
    w_rad_s : float or (k,) ndarray of float
        the case-axes frequencies, rad/s.

    Returns
    -------
    (3, 3) or (k, 3, 3) ndarray of complex
        m/N, case axes; K (1 - m w^2 K)^-1 for a spin-axisymmetric K.
    """
    w = np.atleast_1d(np.asarray(w_rad_s, float))
    om = np.array([[0.0, -spin_rate_rad_s, 0.0], [spin_rate_rad_s, 0.0, 0.0], [0.0, 0.0, 0.0]])  # Om x
    base = np.linalg.inv(k_rotor) + mass_kg * om @ om
    out = np.zeros((len(w), 3, 3), complex)
    for a, p in _P:
        v = (w - a * spin_rate_rad_s)[:, None, None]
        z = base - mass_kg * v * v * np.eye(3) + 2j * mass_kg * v * om
        out += p @ np.linalg.inv(z) @ p
    return out if np.ndim(w_rad_s) else out[0]


#: Refused: a dynamic compliance this many times the static one (within some 5e-7 of a mode's
#: frequency, where the undamped response is rounding, not physics).
RESONANCE_LIMIT = 1e6


class DisplacementRows:
    """Transfer rows of the rotor's displacement per unit mass, K f along case axis j = 0, 1, 2 (rows
    as tdfg.errormodel.Signals gives them: (6,) at a scalar w, (k, 6) on an array): for the sprung
    rotor K = K_d(w) (dynamic_compliance, once per frequency array), else the spin average at every
    w. A frequency at a mode of the suspension (K_d not finite, or above RESONANCE_LIMIT times K) is
    refused: the undamped response is unbounded there."""

    def __init__(self, k_rotor: np.ndarray, mass_kg: float, spin_rate_rad_s: float, sprung: bool = True) -> None:
        self.k_rotor, self.mass_kg, self.spin_rate_rad_s, self.sprung = k_rotor, mass_kg, spin_rate_rad_s, sprung
        self.k_static = spin_averaged(k_rotor)
        self._last: tuple = (None, None)

    def compliance(self, w) -> np.ndarray:
        """K at w: K_d(w) (the last frequency or array asked kept), or the spin average."""
        if not self.sprung:
            return np.broadcast_to(self.k_static, np.shape(w) + (3, 3))
        if self._last[0] is not w:
            with np.errstate(all="ignore"):
                try:
                    kd = dynamic_compliance(self.k_rotor, self.mass_kg, self.spin_rate_rad_s, w)
                except np.linalg.LinAlgError:
                    kd = np.full((3, 3), np.nan)
            if not np.all(np.isfinite(kd)) or np.max(np.abs(kd)) > RESONANCE_LIMIT * np.max(np.abs(self.k_rotor)):
                raise TdfgValueError(
                    "motion: a specific force at a mode of the sprung rotor's suspension (rotor.compliance_m_per_n,"
                    " compliance_model 'sprung'): its undamped response is unbounded there"
                )
            self._last = (w, kd)
        return self._last[1]

    def row(self, j: int):
        """The row function of case axis j: w -> (..., 6), the specific-force columns K[j, :]."""

        def r(w):
            out = np.zeros(np.shape(w) + (6,), complex)
            out[..., 3:] = self.compliance(w)[..., j, :]
            return out

        return r

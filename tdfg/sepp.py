"""Spectral system error prediction: the report's SEPP for a two-gyro strapdown system.

The motion is a one-sided 6 x 6 cross-spectral density S(w) per rad/s over (W_x, W_y, W_z rad/s,
f_x, f_y, f_z m/s^2) in vehicle axes, on a frequency grid; a mean product of two signals with
transfer rows h_a, h_b is <a b> = integral Re(h_a S h_b^H) dw (as tdfg.errormodel).

Rows of the result (docs/system.md):

* sensor level: each gyro's rectified drift per mechanism (tdfg.errormodel.error_terms with the density
  taken into its case axes), mapped to the vehicle axis it supplies;
* system level, attitude: the drift of the computed frame from rectification in the strapdown
  computation, 1/2 <phi x w> over the gyros' indicated rates (Sy-2): `undetected_coning` (the
  bandwidth-limited rate response against the true rate), one pseudo-coning row per mechanism whose
  rate error is linear in the motion (angular acceleration sensitivity, mass unbalance, detuning),
  and `algorithm` (the computer's N-sample coning residual, S-3); a compliant rotor's rate error under
  gravity (tdfg.compliancerate) is folded into its indicated rate, so undetected_coning carries it;
* system level, specific force: the processed specific force's rectified error <dphi x f> (Sy-4):
  `undetected_sculling`, pseudo-sculling per linear mechanism, `algorithm`.

The indicated-rate transfer of each gyro is the closed loop of tdfg.loop.closed_loop_response,
G = P (H_c J - I s), P = R F (A + F)^-1 / H_c, split into its parts (Sy-3), times the increments'
1 / sinc^2(w T / 2) (increment_gain); it is evaluated here on the whole grid at once and equals
closed_loop_response / sinc^2 at every frequency (tested).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from tdfg import compliancerate, errormodel, report, strapdown
from tdfg import loop as loop_mod
from tdfg.environment import Environment, Spectrum, checked_spectrum, refuse_loss
from tdfg.environment import line_spectra as line_spectra  # (1/2) U U^H of lines, for Spectrum.of_lines
from tdfg.errors import TdfgValueError
from tdfg.gyro import Gyro
from tdfg.loop import LoopDesign
from tdfg.units import DEG_HR_PER_RAD_S, UG_PER_M_S2

SeppError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
# gyro 2: case x -> vehicle z, case y -> vehicle x, case z (spin) -> vehicle y (columns: case axes)
GYRO2_CASE_TO_VEHICLE = ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))

SENSOR_NAMES = {
    "anisoinertia": "anisoinertia",
    "cross_coupling": "cross_coupling",
    "acceleration_sensitivity": "angular_acceleration_sensitivity",
    "torquer_asymmetry": "torquer_asymmetry",
    "misalignment": "misalignment",
    "mass_unbalance": "mass_unbalance",
    "compliance": "compliance",
    "detuning": "detuning",
    "spin_load": "spin_load",  # the second-order scale factor: zero without a mean rate
}
LINEAR_MECHANISMS = ("angular_acceleration_sensitivity", "mass_unbalance", "detuning")
CYCLIC = ((1, 2, 0), (2, 0, 1), (0, 1, 2))  # (i, j, k): (a x b)_k = a_i b_j - a_j b_i


# --------------------------------------------------------------------------- the system


@dataclass(frozen=True)
class MountedGyro:
    """A gyro, its loop, and its mounting in the vehicle.

    Parameters
    ----------
    gyro : Gyro
        the gyro.
    loop : LoopDesign
        its rebalance loop.
    case_to_vehicle : 3 x 3 tuple of float, optional
        the proper rotation taking case components to vehicle ones (rows: vehicle axes).
    supplies : tuple of int, optional
        the vehicle axes (0, 1, 2) this gyro's output provides, each along case x or y.

    Raises
    ------
    SeppError
        for a matrix that is not a proper rotation, or an axis not along an input axis.
    """

    gyro: Gyro
    loop: LoopDesign
    case_to_vehicle: tuple[tuple[float, ...], ...] = IDENTITY
    supplies: tuple[int, ...] = (0, 1)

    def __post_init__(self):
        r = self.matrix()
        if r.shape != (3, 3) or not np.allclose(r @ r.T, np.eye(3), atol=1e-9) or np.linalg.det(r) < 0:
            raise SeppError(f"case_to_vehicle: not a proper rotation: {self.case_to_vehicle!r}")
        for a in self.supplies:
            if a not in (0, 1, 2):
                raise SeppError(f"supplies: vehicle axis {a!r} is not 0, 1 or 2")
            if not max(abs(r[a, 0]), abs(r[a, 1])) > 1 - 1e-9:
                raise SeppError(f"supplies: vehicle axis {'xyz'[a]} is not along an input axis of {self.gyro.name}")

    def matrix(self) -> np.ndarray:
        """The mounting as an array.

        Returns
        -------
        (3, 3) ndarray of float
            case_to_vehicle.
        """
        return np.asarray(self.case_to_vehicle, float)

    def case_axis(self, vehicle_axis: int) -> tuple[int, float]:
        """The case input axis that carries a vehicle axis.

        Parameters
        ----------
        vehicle_axis : int
            0, 1 or 2.

        Returns
        -------
        tuple of (int, float)
            (case axis 0 or 1, sign +1 or -1).
        """
        r = self.matrix()
        c = int(np.argmax(np.abs(r[vehicle_axis, :2])))
        return c, float(np.sign(r[vehicle_axis, c]))


@dataclass(frozen=True)
class Computer:
    """The strapdown computer.

    Parameters
    ----------
    sub_interval_s : float, optional
        the sub-interval T, s (the gyros' sample period), in [1e-6, 1].
    samples : int, optional
        N, the samples per attitude update (1, 2 or 3: the coning and sculling algorithm).

    Raises
    ------
    SeppError
        for a sub-interval out of range or an N without coefficients.
    """

    sub_interval_s: float = 2.0e-4
    samples: int = 3

    def __post_init__(self):
        if not (self.sub_interval_s > 0 and math.isfinite(self.sub_interval_s)):
            raise SeppError(f"sub_interval_s: must be positive, got {self.sub_interval_s!r}")
        if not 1e-6 <= self.sub_interval_s <= 1.0:  # plausibility: a strapdown computer's cycle
            raise SeppError(f"sub_interval_s: must lie in [1e-06, 1] s, got {self.sub_interval_s!r}")
        if self.samples not in strapdown.CONING_COEFFICIENTS:
            raise SeppError(f"samples: {self.samples!r} not available (1, 2 or 3)")


@dataclass(frozen=True)
class System:
    """A strapdown system: its gyros (each supplying some vehicle axes), its computer, and gravity.

    What tdfg.load_system returns and tdfg.predict_system_errors takes. Accelerometers are perfect.

    Parameters
    ----------
    gyros : tuple of MountedGyro
        the gyros; together they supply each vehicle axis once.
    computer : Computer, optional
        the strapdown computer.
    gravity_m_s2 : tuple of 3 float, optional
        gravity in vehicle axes, m/s^2.

    Raises
    ------
    SeppError
        for vehicle axes supplied twice or not at all.
    """

    gyros: tuple[MountedGyro, ...]
    computer: Computer = field(default_factory=Computer)
    gravity_m_s2: tuple[float, float, float] = (0.0, 0.0, -9.81)  # vehicle axes

    def __post_init__(self):
        got = sorted(a for g in self.gyros for a in g.supplies)
        if got != [0, 1, 2]:
            raise SeppError(f"gyros: the vehicle axes must each be supplied once, got {got}")


def default_system(
    gyro: Gyro, loop: LoopDesign, loop2: LoopDesign | None = None, computer: Computer | None = None
) -> System:
    """The report's system: gyro 1 (case = vehicle) supplies x and y, gyro 2 (its x input axis on
    vehicle z) supplies z; three perfect accelerometers. The computer's sub-interval defaults to the
    rebalance loop's sample period, 3-sample coning and sculling."""
    comp = computer or Computer(sub_interval_s=loop.sample_period_s, samples=3)
    return System(
        (MountedGyro(gyro, loop, IDENTITY, (0, 1)), MountedGyro(gyro, loop2 or loop, GYRO2_CASE_TO_VEHICLE, (2,))), comp
    )


# --------------------------------------------------------------------------- transfers


def increment_gain(loop: LoopDesign, w_rad_s: np.ndarray) -> np.ndarray:
    """1 / sinc^2(w T / 2), T the loop's sample period: indicated increments (the held torque's
    integral over each sample) against the fundamental-model indicated rate of closed_loop_response,
    in units of the same rate's exact increments (docs/system.md Sy-3). Real: no phase."""
    x = np.asarray(w_rad_s, float) * loop.sample_period_s / 2
    return 1.0 / np.sinc(x / np.pi) ** 2


def case_transfers(gyro: Gyro, loop: LoopDesign, w_rad_s: np.ndarray, gravity_case_m_s2=None) -> dict[str, np.ndarray]:
    """Indicated case rate (x, y) per unit motion in case axes, as the strapdown computation sees it
    (its increments per sample), (n, 2, 6) per part (Sy-3): rate = P0 H_c J, angular_acceleration_
    sensitivity = -P0 I s, mass_unbalance = -P0 m dz J (on f), detuning = (P - P0)(H_c J - I s);
    P0 with the spring K = k - J N^2 set to zero (tuned); each times increment_gain. With gravity in
    case axes (m/s^2), rate also carries the compliance under gravity (tdfg.compliancerate, -P0 per torque)."""
    w = np.asarray(w_rad_s, float)
    n = gyro.motor.spin_rate_rad_s
    i, h, hc, k, d, lam = loop_mod._plant_matrices(gyro, n)
    s = 1j * w
    f = loop_mod.loop_transfer_grid(loop, s)
    eye = np.eye(2)

    def p_of(kk):
        a = (i * s * s + d * s + kk)[:, None, None] * eye + (h * s + lam)[:, None, None] * loop_mod.R2
        # P = R F (A + F)^-1 / H_c  (solve from the right: X (A + F) = R F)
        rf = loop_mod.R2 @ f
        x = np.linalg.solve(np.swapaxes(a + f, 1, 2), np.swapaxes(rf, 1, 2))
        return np.swapaxes(x, 1, 2) / hc

    p0 = p_of(0.0)
    out = {key: np.zeros((len(w), 2, 6), complex) for key in ("rate",) + LINEAR_MECHANISMS}
    out["rate"][:, :, :2] = p0 @ (hc * loop_mod.J2)
    out["angular_acceleration_sensitivity"][:, :, :2] = -p0 * (i * s)[:, None, None]
    r = gyro.rotor
    out["mass_unbalance"][:, :, 3:5] = -p0 @ (r.mass_kg * r.com_offset_m * loop_mod.J2)
    if gravity_case_m_s2 is not None:  # E (zero for a rigid rotor)
        out["rate"] += compliancerate.compliance_gravity_transfer(
            gyro, -p0, w, gravity_case_m_s2, p0 @ (hc * loop_mod.J2)
        )
    if k != 0.0:
        pk = p_of(k)
        out["detuning"][:, :, :2] = (pk - p0) @ (hc * loop_mod.J2 - (i * s)[:, None, None] * eye)
    g_inc = increment_gain(loop, w)[:, None, None]
    return {key: v * g_inc for key, v in out.items()}


def motion_rotation(r: np.ndarray) -> np.ndarray:
    """6 x 6: vehicle-axis motion to case-axis motion, blockdiag(R^T, R^T)."""
    t = np.zeros((6, 6))
    t[:3, :3] = t[3:, 3:] = r.T
    return t


def vehicle_transfers(system: System, w_rad_s: np.ndarray, blocks=None) -> dict[str, np.ndarray]:
    """Indicated vehicle rate per unit vehicle motion, (n, 3, 6) per part; parts add to the total
    (`blocks`: as system_level's)."""
    w = np.asarray(w_rad_s, float)
    out = {key: np.zeros((len(w), 3, 6), complex) for key in ("rate",) + LINEAR_MECHANISMS}
    done: list[tuple[MountedGyro, object, dict[str, np.ndarray]]] = []  # the report's two gyros share one design
    for mg in system.gyros:  # gravity in case axes for a compliant rotor (its rate carries the compliance's E)
        g = None if mg.gyro.rotor.compliance_matrix() is None else tuple(mg.matrix().T @ system.gravity_m_s2)
        tr = next((t for m, gm, t in done if m.gyro is mg.gyro and m.loop is mg.loop and gm == g), None)
        if tr is None:
            tr = case_transfers(mg.gyro, mg.loop, w, g)
            done.append((mg, g, tr))
        t6 = motion_rotation(mg.matrix())
        if blocks is not None:
            t6 = t6 @ blocks[system.gyros.index(mg)](w)
        for a in mg.supplies:
            c, sign = mg.case_axis(a)
            for key, val in tr.items():
                row = val[:, c, :]
                out[key][:, a, :] = sign * (row @ t6 if t6.ndim == 2 else np.einsum("kj,kji->ki", row, t6))
    return out


# --------------------------------------------------------------------------- system-level means


def coning_rate(
    q: np.ndarray, spectra: np.ndarray, w: np.ndarray, weights: np.ndarray, ratio: np.ndarray | None = None
) -> np.ndarray:
    """1/2 <phi x w> (3,) of signals w = Q(motion), phi their zero-mean integral (Sy-2):
    component k = integral Im((Q S Q^H)_ij) / w dw, optionally weighted by ratio(w)."""
    sh = q @ spectra @ np.conj(np.swapaxes(q, 1, 2))
    f = weights / w if ratio is None else weights * ratio / w
    return np.array([np.sum(f * sh[:, i, j].imag) for i, j, _ in CYCLIC])


def sculling_rate(
    q: np.ndarray, spectra: np.ndarray, w: np.ndarray, weights: np.ndarray, ratio: np.ndarray | None = None
) -> np.ndarray:
    """<phi x f> (3,): phi the integral of the signals Q(motion), f the specific force (Sy-4):
    <phi_i f_j> = integral Im((Q S)_i,3+j) / w dw."""
    m = (q @ spectra)[:, :, 3:]
    f = weights / w if ratio is None else weights * ratio / w
    pf = np.einsum("n,nij->ij", f, m.imag)
    return np.array([pf[i, j] - pf[j, i] for i, j, _ in CYCLIC])


def system_level(
    system: System, spectrum: Spectrum, *, accel: bool = True, blocks=None
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The system-level rows: the computed frame's drift and the processed specific force's error.

    Parameters
    ----------
    system : System
        the gyros, their mountings and the computer.
    spectrum : Spectrum
        the motion in vehicle axes: a density on a grid (trapezoid weights) or lines
        (Spectrum.of_lines: weight 1, values (1/2) U U^H). Zero frequencies are left out (phi has
        zero mean); line parts play no role here (mean products only).
    accel : bool, optional
        also the specific-force rows (False: the attitude rows alone, the second dict empty).
    blocks : sequence of callable or None, optional
        per gyro, w (n,) -> (n, 6, 6): its own block's motion per unit motion (each axis's true
        rate its gyro's block's; docs/mount.md, Mo-8). None: the gyros share the case.

    Returns
    -------
    (dict of str to (3,) ndarray, dict of str to (3,) ndarray)
        attitude drift (rad/s) and specific-force error (m/s^2) per row, vehicle axes.

    Raises
    ------
    SeppError
        for a `spectrum` that is not a Spectrum or not Hermitian positive semidefinite.
    """
    sp = checked_spectrum(spectrum, "spectrum", SeppError).positive()
    w, spectra, weights = sp.grid_rad_s, sp.values, sp.weights
    tr = vehicle_transfers(system, w, blocks)
    truth = np.zeros((len(w), 3, 6), complex)
    truth[:, :, :3] = np.eye(3)
    for mg, block in zip(system.gyros, blocks or ()):
        truth[:, list(mg.supplies), :] = block(w)[:, list(mg.supplies), :]
    rate = tr["rate"]
    att: dict[str, np.ndarray] = {}
    acc: dict[str, np.ndarray] = {}
    c_rate = coning_rate(rate, spectra, w, weights)
    att["undetected_coning"] = c_rate - coning_rate(truth, spectra, w, weights)
    if accel:
        s_rate = sculling_rate(rate, spectra, w, weights)
        acc["undetected_sculling"] = s_rate - sculling_rate(truth, spectra, w, weights)
    total = rate.copy()
    for key in LINEAR_MECHANISMS:
        if not np.any(tr[key]):
            continue
        q = rate + tr[key]
        att[key] = coning_rate(q, spectra, w, weights) - c_rate
        if accel:
            acc[key] = sculling_rate(q, spectra, w, weights) - s_rate
        total = total + tr[key]
    cp = system.computer
    r = strapdown.coning_error_ratio(w, cp.sub_interval_s, cp.samples)
    att["algorithm"] = coning_rate(total, spectra, w, weights, r)
    if accel:
        acc["algorithm"] = sculling_rate(total, spectra, w, weights, r)
    return att, acc


# --------------------------------------------------------------------------- the prediction


@dataclass(frozen=True)
class Prediction:
    """The SEPP table: rows per mechanism, [x, y, z] vehicle axes, SI.

    What tdfg.predict_system_errors and tdfg.predict_environment return.

    Parameters
    ----------
    sensor_drift_rad_s : dict of str to (3,) ndarray of float
        each gyro's rectified drift per mechanism, mapped to the vehicle axes it supplies, rad/s.
    system_drift_rad_s : dict of str to (3,) ndarray of float
        the computed frame's drift per row (coning, pseudo-coning, algorithm), rad/s.
    system_accel_m_s2 : dict of str to (3,) ndarray of float
        the processed specific force's rectified error per row, m/s^2.
    title : str, optional
        the table's title.
    """

    sensor_drift_rad_s: dict[str, np.ndarray]
    system_drift_rad_s: dict[str, np.ndarray]
    system_accel_m_s2: dict[str, np.ndarray]
    title: str = ""

    def in_units(self) -> dict[str, dict[str, np.ndarray]]:
        """The rows in the report's units.

        Returns
        -------
        dict of str to dict
            ``sensor_deg_hr`` and ``system_deg_hr`` (deg/hr), ``system_accel_ug`` (µg), each
            mechanism -> (3,) ndarray.
        """
        return {
            "sensor_deg_hr": {k: v * DEG_HR_PER_RAD_S for k, v in self.sensor_drift_rad_s.items()},
            "system_deg_hr": {k: v * DEG_HR_PER_RAD_S for k, v in self.system_drift_rad_s.items()},
            "system_accel_ug": {k: v * UG_PER_M_S2 for k, v in self.system_accel_m_s2.items()},
        }

    def table(self, vehicle: str = "", gyro: str = "", principal_only: bool = False, digits: int = 3) -> str:
        """The text table in the layout of the report's Table 5.2-2.

        Parameters
        ----------
        vehicle, gyro : str, optional
            the header's vehicle and gyro lines (left out when empty).
        principal_only : bool, optional
            keep only the rows with an entry that shows at `digits`.
        digits : int, optional
            decimals printed (deg/hr, µg); an entry that rounds to zero reads '—' as in the report
            (3: below 0.0005).

        Returns
        -------
        str
            the table.

        Raises
        ------
        SeppError
            for `digits` not a whole number in [0, 12].

        Examples
        --------
        >>> import tdfg
        >>> p = tdfg.predict_environment(tdfg.load_system("sdg1"), tdfg.load_environment("harmonic"))
        >>> print(p.table(digits=4).splitlines()[7])
          * Cross Coupling                               -0.0019   -0.0017    0.0326
        """
        if isinstance(digits, bool) or not isinstance(digits, int) or not 0 <= digits <= 12:
            raise SeppError(f"digits: expected a whole number in [0, 12], got {digits!r}")
        threshold = 0.5 * 10.0**-digits
        u = self.in_units()
        lines = ["VIBRATION INDUCED ERRORS" + (f": {self.title}" if self.title else ""), ""]
        if vehicle:
            lines.append(f"Vehicle: {vehicle}")
        if gyro:
            lines.append(f"Gyro: {gyro}")
        lines += ["Accelerometer: Perfect Accelerometer Assumed", ""]
        rows: list[list | str] = []

        def block(heading, entries, rename):
            rows.append(heading)
            for key, v in entries.items():
                if principal_only and not np.any(np.abs(v) >= threshold):
                    continue
                name = rename.get(key, key.replace("_", " ").title())
                rows.append([f"  * {name}", *("—" if abs(x) < threshold else x for x in v)])

        names = {
            "torquer_asymmetry": "Rebalance Loop Asymmetry",
            "undetected_coning": "Undetected Coning Motion",
            "undetected_sculling": "Undetected Sculling Motion",
            "algorithm": "Computer Algorithm",
        }
        block("Gyro Drift Rates (deg/hr)", u["sensor_deg_hr"], names)
        block("System Drift Rates (deg/hr)", u["system_deg_hr"], names)
        block("System Acceleration Errors (µg)", u["system_accel_ug"], names)
        header = ["Principal Sources of Vibration-Induced Error", "x", "y", "z"]
        fmts = ["", *[f".{digits}f"] * 3]
        width = max(8, digits + 5)  # and one space before each column: wide values never run together
        lines.append(report.table(header, rows, fmts, widths=[46, width, width, width], align="<>>>", sep=" "))
        return "\n".join(lines)


def sensor_level(system: System, spectrum: Spectrum, gravity_m_s2=None) -> dict[str, np.ndarray]:
    """Each gyro's errormodel.error_terms drift with the spectrum in its case axes, mapped to the vehicle
    axes it supplies (Sy-1).

    Parameters
    ----------
    system : System
        the gyros, their mountings and the computer.
    spectrum : Spectrum
        the motion in vehicle axes; its line parts, if any, enter the torquer asymmetry as lines.
    gravity_m_s2 : (3,) sequence of float or None, optional
        gravity in vehicle axes, replacing the system's (zero: the motion-induced part alone).

    Returns
    -------
    dict of str to (3,) ndarray of float
        drift per mechanism (SENSOR_NAMES' values), rad/s, vehicle axes.

    Raises
    ------
    SeppError
        for gravity that is not 3 finite numbers.
    ErrorModelError
        for a spectrum that is not a valid Spectrum (tdfg.errormodel.error_terms).
    """
    out: dict[str, np.ndarray] = {}
    g_v = np.asarray(system.gravity_m_s2 if gravity_m_s2 is None else gravity_m_s2, dtype=object)
    if g_v.shape != (3,) or not all(isinstance(x, numbers.Real) and math.isfinite(x) for x in g_v):
        raise SeppError(f"gravity_m_s2: expected 3 finite numbers, m/s^2, got {gravity_m_s2!r}")
    g_v = g_v.astype(float)
    for mg in system.gyros:
        r = mg.matrix()
        res = errormodel.error_terms(
            mg.gyro,
            mg.loop,
            spectrum=spectrum.transformed(motion_rotation(r)),
            gravity_m_s2=tuple(r.T @ g_v),
            only=tuple(SENSOR_NAMES),
        )
        for key, name in SENSOR_NAMES.items():
            row = out.setdefault(name, np.zeros(3))
            for a in mg.supplies:
                c, sign = mg.case_axis(a)
                row[a] = sign * res[key].drift_rad_s[c]
    return out


def band_fractions(system: System, spectrum: Spectrum) -> list[tuple[str, np.ndarray]]:
    """What a prediction's result rests on, as (what, fraction (6,) of each channel's variance it
    keeps): the grid (Spectrum.grid_fraction) and the computer's band up to its Nyquist frequency."""
    t_sub = system.computer.sub_interval_s
    return [
        ("the spectral prediction's grid", spectrum.grid_fraction),
        (
            f"the computer's band (up to its Nyquist frequency {0.5 / t_sub:g} Hz, computer.sub_interval_s)",
            spectrum.variance_fraction(0.0, math.pi / t_sub),
        ),
    ]


def predict_system_errors(system: System, spectrum: Spectrum, title: str = "", *, lines: bool = True) -> Prediction:
    """The SEPP table (the report's Table 5.2-2) for a vibration spectrum: the numbers ``tdfg sepp``
    prints (an environment's spectrum, Environment.spectrum, carries its peaks as line parts, and they
    are read as lines by default, as the command reads them).

    Parameters
    ----------
    system : System
        the gyros, their mountings and the computer.
    spectrum : Spectrum
        the one-sided CSD per rad/s in vehicle axes on its grid.
    title : str, optional
        the table's title.
    lines : bool, optional
        read the spectrum's line parts (an environment's peaks) as lines in the sensor level, the
        default and ``tdfg sepp``'s reading (only the mean of abs(M) in the torquer asymmetry tells
        them apart); False: all of it Gaussian. A spectrum without line parts reads alike either way.

    Returns
    -------
    Prediction

    Raises
    ------
    SeppError
        for a `spectrum` that is not a Spectrum, values or line parts that are not Hermitian
        positive semidefinite (or lines above the values), a grid or computer band that keeps less
        than 1 - MATERIAL_LOSS of a channel's variance (band_fractions) unless the spectrum accepts
        it (Spectrum.accepting_band_loss), or a `system` that is not a System.

    Examples
    --------
    >>> import tdfg
    >>> system, env = tdfg.load_system("sdg1"), tdfg.load_environment("harmonic")
    >>> p = tdfg.predict_system_errors(system, env.spectrum())
    >>> p.in_units()["sensor_deg_hr"]["cross_coupling"].round(4)  # deg/hr, vehicle x, y, z
    array([-0.0019, -0.0017,  0.0326])
    """
    if not isinstance(system, System):
        raise SeppError(f"system: expected a tdfg.sepp.System, got {type(system).__name__} {system!r:.60}")
    checked_spectrum(spectrum, "spectrum", SeppError)  # Hermitian and positive semidefinite, checked unit-free
    for what, fraction in band_fractions(system, spectrum):
        refuse_loss(fraction, what, spectrum.accept_band_loss, SeppError)
    sensor = sensor_level(system, spectrum if lines else spectrum.without_lines())
    att, acc = system_level(system, spectrum)
    return Prediction(sensor, att, acc, title)


def predict_environment(system: System, env: Environment, title: str = "", *, lines: bool = True) -> Prediction:
    """predict_system_errors(system, env.spectrum()) for an environment on its own grid: the same
    numbers, the same defaults.

    Parameters
    ----------
    system : System
        the gyros, their mountings and the computer.
    env : Environment
        the vibration environment, vehicle axes.
    title : str, optional
        the table's title.
    lines : bool, optional
        the peaks as lines (constant amplitude); False: the whole spectrum Gaussian.

    Returns
    -------
    Prediction

    Raises
    ------
    SeppError
        for an `env` that is not an Environment; otherwise as predict_system_errors.

    Examples
    --------
    >>> import tdfg
    >>> system, env = tdfg.load_system("sdg1"), tdfg.load_environment("harmonic")
    >>> p = tdfg.predict_environment(system, env)
    >>> bool((p.sensor_drift_rad_s["torquer_asymmetry"]
    ...       == tdfg.predict_system_errors(system, env.spectrum()).sensor_drift_rad_s["torquer_asymmetry"]).all())
    True
    """
    if not isinstance(env, Environment):
        raise SeppError(
            f"env: expected a tdfg.Environment (a Spectrum goes to predict_system_errors), got {type(env).__name__}"
        )
    return predict_system_errors(system, env.spectrum(), title, lines=lines)

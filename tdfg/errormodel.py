"""Closed-form error model: the rectified drift of each mechanism of the report's Chapter 4 (Table 4.4-1).

Error torques (the report's 4.1-1, 4.1-2, 4.2-1, 4.2-2, 4.3-8; the report's sign convention, where the
rotor equations read A th_x'' + H th_y' = -A W_x' - H W_y - M_x - e_x) are bilinear in signals
that are linear in the motion: case rate W, its derivative, specific force f, the rotor deflection
theta (through the closed loop, the report's 3.2-8 / 4.1-7 in matrix form) and the rotor's share of the
spin-axis rate (through the spin-motor speed loop, the report's 4.1.1). The steady output then errs by
(the report's 3.2-16, 3.3-3): drift_x = -<e_y> / H_c, drift_y = +<e_x> / H_c.

The motion is either deterministic, a sum of components Re(U_k exp(i w_k t)) with U a complex
6-vector (W_x, W_y, W_z, f_x, f_y, f_z in case axes), or stationary random, a one-sided
cross-spectral density S(w) (6 x 6, per rad/s; a tdfg.environment.Spectrum). A mean product <a b> is
sum_k c_k Re(a_k conj(b_k)) (c = 1 at w = 0, 1/2 otherwise), or the integral of
Re(h_a(w) S(w) h_b(w)^H) over w. Derivations and the places where the report's scan is garbled:
docs/error_model.md.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tdfg import loop as loop_mod
from tdfg import means, theory
from tdfg import model as model_mod
from tdfg import motion as mo
from tdfg.compliancedyn import DisplacementRows, spin_averaged
from tdfg.environment.spectrum import Spectrum, checked_spectrum
from tdfg.errors import TdfgValueError
from tdfg.gyro import Gyro
from tdfg.loop import LoopDesign

ErrorModelError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


# --------------------------------------------------------------------------- motion as components

Component = mo.Component


def components(motion: mo.Motion, gravity_m_s2=(0.0, 0.0, -9.81)) -> list[Component]:
    """The motion's frequency components with gravity (Motion.components)."""
    return motion.components(gravity_m_s2)


# --------------------------------------------------------------------------- signals


class Signals:
    """Transfer rows h(w) from the motion to each signal, for one gyro and loop: (6,) at a scalar
    w, (k, 6) on an array of k frequencies (one batched evaluation; the hot path of a spectrum)."""

    def __init__(self, gyro: Gyro, loop: LoopDesign, spin_rate_rad_s: float | None = None):
        self.gyro, self.loop = gyro, loop
        self.n = gyro.spin_rate(spin_rate_rad_s)
        self.i = theory.transverse_inertia_kg_m2(gyro)
        self.h = theory.angular_momentum_n_m_s(gyro, self.n)
        self.hc = theory.scale_factor_n_m_s(gyro, self.n)  # the rotor's, at the running spin rate
        self.hc_nominal = theory.scale_factor_n_m_s(gyro)  # the instrument's calibration
        self.k = theory.spring_rate_n_m_per_rad(gyro, self.n)
        self.speed_bw = 2 * math.pi * gyro.motor.speed_loop_bandwidth_hz
        self._cache: dict[float, np.ndarray] = {}
        self._f_cache: dict[float, np.ndarray] = {}
        self._discrete = loop_mod.discretise(loop)
        self._grid: np.ndarray | None = None  # the spectrum's grid (on_grid), evaluated once
        self._grid_theta = self._grid_f = np.zeros((0, 2, 2), complex)

    def on_grid(self, w: np.ndarray) -> None:
        """Evaluate the loop and theta once on a spectrum's grid `w` (k,): rows asked on that very
        array take them from here."""
        self._grid = None
        f = self._f(w)
        self._grid, self._grid_f = w, f
        self._grid_theta = self._solve_theta(w, f)

    def theta(self, w) -> np.ndarray:
        """(2, 6) (or (k, 2, 6)): rotor deflection per unit motion, theta = (A + F)^-1 (H_c J - I s) W."""
        if np.ndim(w):
            return self._theta_grid(np.asarray(w, float))
        if w not in self._cache:
            self._cache[w] = self._solve_theta(np.array([w], float), self._f(w)[None])[0]
        return self._cache[w]

    def _theta_grid(self, w: np.ndarray) -> np.ndarray:
        if w is self._grid:
            return self._grid_theta
        return self._solve_theta(w, self._f(w))

    def _solve_theta(self, w: np.ndarray, f: np.ndarray) -> np.ndarray:
        """theta (k, 2, 6) at the frequencies w (k,), the loop's transfer f (k, 2, 2) there."""
        t = np.zeros((len(w), 2, 6), complex)
        rhs = self.hc * loop_mod.J2 - (self.i * 1j * w)[:, None, None] * np.eye(2)
        t[:, :, :2] = np.linalg.solve(self._dynamics(w) + f, rhs)
        return t

    def _dynamics(self, w: np.ndarray) -> np.ndarray:
        """(k, 2, 2) the rotor's (I s^2 + K) 1 + H s R at s = i w."""
        s = 1j * w
        return (self.i * s * s + self.k)[:, None, None] * np.eye(2) + (self.h * s)[:, None, None] * loop_mod.R2

    def torque(self, w) -> np.ndarray:
        """(2, 6): rebalance torque M = F theta."""
        return self._f(w) @ self.theta(w)

    def rotor_torque_response(self, w) -> np.ndarray:
        """(2, 2) (or (k, 2, 2)): rebalance torque per unit torque on the rotor, F (A + F)^-1, A the
        rotor's dynamics (_dynamics); F(0) (K + F(0))^-1 = 1 but for the detuned spring's share."""
        f = self._f(w) if np.ndim(w) else self._f(w)[None]
        out = f @ np.linalg.inv(self._dynamics(np.atleast_1d(np.asarray(w, float))) + f)
        return out if np.ndim(w) else out[0]

    def torque_dc_gain(self) -> np.ndarray:
        """(2, 2) DC gain theta -> M of the discrete loop (F(0))."""
        return self._f(0.0)

    def _f(self, w) -> np.ndarray:
        if np.ndim(w):
            if w is self._grid:
                return self._grid_f
            return loop_mod.loop_transfer_grid(self.loop, 1j * np.asarray(w, float))
        f = self._f_cache.get(w)
        if f is None:
            f = loop_mod.loop_transfer(self.loop, 1j * w) if w > 0 else self._discrete.transfer(1.0 + 0j)
            self._f_cache[w] = f
        return f

    def rate(self, axis: int, w) -> np.ndarray:
        e = np.zeros(np.shape(w) + (6,), complex)
        e[..., axis] = 1.0
        return e

    def accel(self, axis: int, w) -> np.ndarray:
        return 1j * np.asarray(w)[..., None] * self.rate(axis, w)

    def force(self, axis: int, w) -> np.ndarray:
        return self.rate(3 + axis, w)

    def spin_axis_rate_followed(self, w) -> np.ndarray:
        """The part of W_z the rotor follows through a first-order speed loop: w_b / (s + w_b)."""
        return (self.speed_bw / (1j * np.asarray(w) + self.speed_bw))[..., None] * self.rate(2, w)


# --------------------------------------------------------------------------- mean products (tdfg.means)

Row = means.Row
mean_product = means.mean_product
mean_product_spectral = means.mean_product_spectral


# --------------------------------------------------------------------------- the mechanisms


@dataclass(frozen=True)
class Term:
    """One mechanism's rectified drift: what tdfg.error_terms returns per mechanism.

    Parameters
    ----------
    mechanism : str
        the mechanism's name (a key of tdfg.MECHANISMS).
    drift_rad_s : (2,) ndarray of float
        case x, y drift of the full expression, rad/s.
    approximation_rad_s : (2,) ndarray of float
        the report's most significant term (its Table 4.4-1), rad/s.
    note : str, optional
        what the term assumes or leaves out.
    """

    mechanism: str
    drift_rad_s: np.ndarray  # (2,) x, y: the full expression
    approximation_rad_s: np.ndarray  # (2,) the report's most significant term (Table 4.4-1)
    note: str = ""


def _drift(ex: float, ey: float, hc: float) -> np.ndarray:
    return np.array([-ey / hc, ex / hc])


class Context:
    """What every mechanism reads: the signals of one gyro and loop, the motion's components (and
    random part), and the mean products over them."""

    def __init__(
        self,
        gyro: Gyro,
        loop: LoopDesign,
        motion: mo.Motion | None,
        spectrum: Spectrum | None,
        spin_rate_rad_s: float | None,
        gravity_m_s2,
        compliance_model: str = "sprung",
    ) -> None:
        self.gyro, self.loop = gyro, loop
        self.compliance_model = compliance_model  # tdfg.model.COMPLIANCE_MODELS: what the rotor's K is
        self.sg = sg = Signals(gyro, loop, spin_rate_rad_s)
        self.comps = components(motion if motion is not None else mo.Motion(), gravity_m_s2)
        self.spectrum = spectrum  # the random part, with its line parts
        if spectrum is not None:
            sg.on_grid(spectrum.grid_rad_s)
        self.dc = _dc(self.comps)  # the constant part of the motion (6,)
        self.alpha = motion.mean_angular_accel_rad_s2() if motion is not None else np.zeros(3)  # rate ramps
        r = gyro.rotor
        self.cr, self.ar, self.m = r.polar_inertia_kg_m2, r.transverse_inertia_kg_m2, r.mass_kg
        # effective coefficients of rotor + gimbals (docs/error_model.md, "Gimbal terms"): the polar
        # inertia that follows the spin rate, H_c/N = C_r + sum (A_g - B_g + C_g)/2, the transverse
        # inertia I = A_r + sum A_g/2, and the tuning inertia J, through which a change of the
        # inertial spin rate changes the spring K = k - J N^2
        self.c_eff = theory.scale_factor_n_m_s(gyro, 1.0)
        self.a_eff = theory.transverse_inertia_kg_m2(gyro)
        self.j = theory.tuning_inertia_kg_m2(gyro)
        self.hc, self.h = sg.hc_nominal, sg.h  # the output is read with the nominal scale factor
        self.kd = -float(np.real(sg.torque_dc_gain()[1, 0]))  # My = -Fd(0) th_x
        # a torque that ramps reaches the output through the loop's lag tau = H/kd: over a window
        # centred on the ramp's zero the output errs by tau x slope / H_c
        self.tau = self.h / self.kd
        self.th_dc = np.real(sg.theta(0.0) @ self.dc)
        # the spin motor's proportional speed loop: torque = kv (N_ref - N), kv = w_s C_spin
        self.spin_gain = sg.speed_bw * model_mod.spin_inertia_kg_m2(gyro)

    def mean(self, a: Row, b: Row) -> float:
        """<a b> over the deterministic components and the random part."""
        total = mean_product(a, b, self.comps)
        if self.spectrum is not None:
            total += mean_product_spectral(a, b, self.spectrum)
        return total

    def mean1(self, a: Row) -> float:
        """Mean of one signal: its w = 0 part (the random part has zero mean)."""
        return float(np.real(a(0.0) @ self.dc))

    def w(self, k: int) -> Row:
        return lambda w: self.sg.rate(k, w)

    def dw(self, k: int) -> Row:
        return lambda w: self.sg.accel(k, w)

    def f(self, k: int) -> Row:
        return lambda w: self.sg.force(k, w)

    def th(self, k: int) -> Row:
        return lambda w: self.sg.theta(w)[..., k, :]


Mechanism = Callable[[Context], Term]
#: The registry of mechanisms: name -> the function that gives its Term from a Context (each
#: registered by @mechanism below, in the report's Ch. 4 order).
MECHANISMS: dict[str, Mechanism] = {}


def mechanism(fn: Mechanism) -> Mechanism:
    """Register an error mechanism under its function name (the order of registration is the
    order of the table)."""
    MECHANISMS[fn.__name__] = fn
    return fn


@mechanism
def anisoinertia(c: Context) -> Term:
    """The report's 4.1-3, 4.1-4: e_x = C W_y W_z,rotor - A W_y W_z, e_y = -(C W_x W_z,rotor - A W_x W_z),
    with the effective C = H_c/N and A = I of rotor + gimbals (docs/error_model.md, "Gimbal terms").
    A spin-axis rate ramp is followed 1/w_b late by the first-order speed loop: <W_z,rotor> -= a_z/w_b; the
    ramping torque reaches the output through the loop's lag tau (e -> e - tau e')."""
    sg, w_ = c.sg, c.w
    wz_f = sg.spin_axis_rate_followed
    lag_z = c.alpha[2] / sg.speed_bw
    dcv = np.real(c.dc)
    ce, ae = c.c_eff, c.a_eff
    ex = ce * (c.mean(w_(1), wz_f) - dcv[1] * lag_z) - ae * c.mean(w_(1), w_(2))
    ey = -(ce * (c.mean(w_(0), wz_f) - dcv[0] * lag_z) - ae * c.mean(w_(0), w_(2)))
    # a ramping torque reaches the output through the loop's lag tau: e -> e - tau e'
    ex -= c.tau * (ce - ae) * dcv[1] * c.alpha[2]
    ey += c.tau * (ce - ae) * dcv[0] * c.alpha[2]
    approx = _drift((c.cr / 2) * c.mean(w_(1), w_(2)), -(c.cr / 2) * c.mean(w_(0), w_(2)), c.hc)
    return Term(
        "anisoinertia",
        _drift(ex, ey, c.hc),
        approx,
        "full: H_c/N and I of rotor + gimbals, the rotor follows W_z through the speed loop; approx: (C/2) W W_z",
    )


@mechanism
def cross_coupling(c: Context) -> Term:
    """The report's 4.1-6 ... 4.1-15: e_x = H W_z theta_x, e_y = H W_z theta_y, and the spring change
    -2 J N W_z,rotor theta of the inertial spin rate N + W_z,rotor (K = k - J N^2; docs/error_model.md,
    "Gimbal terms"); a ramping torque is seen through the loop lag."""
    h, az, w_, th, sg = c.h, c.alpha[2], c.w, c.th, c.sg
    dk = 2 * c.j * sg.n  # dK / dW_z,rotor
    lag_z = az / sg.speed_bw

    def e(k: int) -> float:
        return (
            h * c.mean(th(k), w_(2))
            - dk * (c.mean(th(k), sg.spin_axis_rate_followed) - c.th_dc[k] * lag_z)
            - c.tau * (h - dk) * c.th_dc[k] * az
        )

    approx = _drift(-(h * h / c.kd) * c.mean(w_(0), w_(2)), -(h * h / c.kd) * c.mean(w_(1), w_(2)), c.hc)
    return Term(
        "cross_coupling",
        _drift(e(0), e(1), c.hc),
        approx,
        "full: theta through the sampled loop (Q1, Q2), H W_z - 2 J N W_z,rotor; approx: theta = -(H/kd) W (4.1-13)",
    )


@mechanism
def misalignment(c: Context) -> Term:
    """The report's 4.1-16 ... 4.1-19, A-19, A-20, rederived for a rotor whose spin the speed loop
    follows, on gimbals that turn with the shaft (docs/error_model.md, "Misalignment"):

        e_x = [(H/2N) W_z,rotor' - I W_z'] theta_y + [(H/N) W_z,rotor - 2 I W_z] theta_y',
        e_y = -([(H/2N) W_z,rotor' - I W_z'] theta_x + [(H/N) W_z,rotor - 2 I W_z] theta_x'),

    W_z,rotor = T_s W_z the followed spin-rate change (T_s = w_b / (s + w_b)), H/N = C_r + sum A_g
    (the coefficient of theta') and I = A_r + sum A_g / 2. The first bracket is the spin acceleration
    that the gimbals do not transmit (half of C_r; each gimbal adds A_g/2 through the shaft angle's
    acceleration) and the case frame's angular acceleration; the second the change of the spin
    momentum and the frame's rotation acting on the tilt rate. Under a ramp theta' = 0 and the
    coefficient is H/2N - I = C_r/2 - A_r; under stationary vibration <x' y> = -<x y'> makes the two
    brackets one coefficient of theta W_z', k(w) = I - (H/2N) T_s(w): about I - C/2 below the
    speed-loop bandwidth (the opposite sign of the ramp's), I above it."""
    sg, az = c.sg, c.alpha[2]
    c_m, ie = c.h / sg.n, c.a_eff  # H/N = C_r + sum A_g, and I

    followed = sg.spin_axis_rate_followed  # T_s W_z

    def accel_row(w):  # (H/2N) T_s W_z' - I W_z'
        return 0.5 * c_m * 1j * np.asarray(w)[..., None] * followed(w) - ie * c.dw(2)(w)

    def rate_row(w):  # (H/N) T_s W_z - 2 I W_z
        return c_m * followed(w) - 2 * ie * c.w(2)(w)

    def tilt_rate(k: int) -> Row:
        return lambda w: 1j * np.asarray(w)[..., None] * c.th(k)(w)

    k0 = 0.5 * c_m - ie  # a ramp: theta' = 0, and the rotor's mean spin acceleration is the case's
    ex = c.mean(c.th(1), accel_row) + c.mean(tilt_rate(1), rate_row) + k0 * c.th_dc[1] * az
    ey = -(c.mean(c.th(0), accel_row) + c.mean(tilt_rate(0), rate_row) + k0 * c.th_dc[0] * az)
    d = _drift(ex, ey, c.hc)
    approx = _drift(
        (c.cr - c.ar) * (c.mean(c.th(1), c.dw(2)) + c.th_dc[1] * az),
        -(c.cr - c.ar) * (c.mean(c.th(0), c.dw(2)) + c.th_dc[0] * az),
        c.hc,
    )
    return Term(
        "misalignment",
        d,
        approx,
        "full: [(H/2N) T_s W_z' - I W_z'] theta + [(H/N) T_s W_z - 2 I W_z] theta'; approx: (C - A) theta W_z'",
    )


@mechanism
def acceleration_sensitivity(c: Context) -> Term:
    """The report's 3.3-7, 4.1.4: dW = (I/H_c) z x W'. It rectifies at the sensor only for a mean
    acceleration (a ramp), and otherwise feeds pseudo-coning (4.1-20)."""
    i, hc, alpha = c.sg.i, c.hc, c.alpha
    acc = np.array([-(i / hc) * alpha[1], (i / hc) * alpha[0]])
    approx = np.array([-(c.ar / c.h) * alpha[1], (c.ar / c.h) * alpha[0]])
    return Term("acceleration_sensitivity", acc, approx, "full: I/H_c with gimbals (docs/theory.md); approx: A/H")


@mechanism
def mass_unbalance(c: Context) -> Term:
    """The report's 4.2-3, 4.2-4: e_x = -m dz f_y, e_y = m dz f_x, over the mean specific force in
    the case's axes, and the pendulous rotor's own tilt, e = -m dz <f_z theta> (docs/error_model.md,
    "Mass unbalance in vibration"). The mean specific force in case axes takes the case's attitude:
    gravity (a constant specific force) is given in case axes at t = 0, and a case oscillating with
    attitude phasors Phi = U_w / (i w) from there sits on average at -Re sum Phi, which tilts it,
    df = -phi_mean x f_dc; and the oscillating linear acceleration, the case origin's in world axes,
    rectifies in case axes as -<phi x a>."""
    mdz = c.m * c.gyro.rotor.com_offset_m
    approx = _drift(-mdz * c.mean1(c.f(1)), mdz * c.mean1(c.f(0)), c.hc)
    if mdz == 0:
        return Term("mass_unbalance", approx, approx, "")
    f_dc = np.real(c.dc[3:])
    lines = [cp for cp in c.comps if cp.frequency_rad_s > 0]
    att = [cp.phasor[:3] / (1j * cp.frequency_rad_s) for cp in lines]  # attitude phasors
    phi_mean = -np.real(sum(att, start=np.zeros(3, complex)))

    # the linear acceleration is the case origin's in world axes: in case axes it is turned by the
    # attitude, a mean -<phi x a> (lines: -(1/2) Re sum Phi x conj(A)); a stationary product, so
    # taken through c.mean on the lines and the random part alike
    def phi(k: int) -> Row:
        def row(w):
            wa = np.asarray(w, float)
            with np.errstate(divide="ignore", invalid="ignore"):
                out = c.w(k)(w) / (1j * wa)[..., None]
            return np.where((wa == 0)[..., None], 0.0, out)

        return row

    def pa(i: int, j: int) -> float:
        return c.mean(phi(i), c.f(j))

    turned = -np.array([pa(1, 2) - pa(2, 1), pa(2, 0) - pa(0, 2), pa(0, 1) - pa(1, 0)])
    f_mean = f_dc - np.cross(phi_mean, f_dc) + turned

    def theta(k: int) -> Row:
        return lambda w: c.sg.theta(w)[..., k, :]

    tilt = np.array([c.mean(c.f(2), theta(0)), c.mean(c.f(2), theta(1))])
    d = _drift(-mdz * f_mean[1] - mdz * tilt[0], mdz * f_mean[0] - mdz * tilt[1], c.hc)
    return Term("mass_unbalance", d, approx, "approx: the mean specific force alone (4.2-3, 4.2-4)")


@mechanism
def compliance(c: Context) -> Term:
    """The report's 4.2-5 ... 4.2-9, B-2: e = m^2 <f x (K f)>, K spin-averaged into case axes; for the
    sprung rotor (compliance_model "sprung") K is its dynamic compliance K_d(w) at each frequency of
    f (tdfg.compliancedyn, docs/error_model.md E-C1), for "quasi_static" the spin average."""
    kmat = c.gyro.rotor.compliance_matrix()
    if kmat is None:
        full = approx = np.zeros(2)
    else:
        kc, m2, f_ = spin_averaged(kmat), c.m * c.m, c.f
        kf = DisplacementRows(kmat, c.m, c.sg.n, c.compliance_model == "sprung").row
        full = _drift(
            m2 * (c.mean(f_(1), kf(2)) - c.mean(f_(2), kf(1))), m2 * (c.mean(f_(2), kf(0)) - c.mean(f_(0), kf(2))), c.hc
        )
        approx = _drift(
            m2 * (kc[2, 2] - kc[1, 1]) * c.mean(f_(1), f_(2)), m2 * (kc[0, 0] - kc[2, 2]) * c.mean(f_(2), f_(0)), c.hc
        )
    note = "K_d(w) of the sprung rotor (E-C1)" if c.compliance_model == "sprung" else "quasi-static K"
    return Term("compliance", full, approx, f"full 3x3 {note}; approx: diagonal, spin-averaged (4.2-9)")


@mechanism
def detuning(c: Context) -> Term:
    """The report's 4.3-8, 4.3-10: e = K theta, K = k - J N^2 at the running spin rate. Full: the linear
    steady output of the off-speed rotor, read with the nominal scale factor, minus the truth: the
    spring K theta on the cross axis and the rotor's own H_c(N)/H_c(N_0) on the input axis."""
    sg, dc = c.sg, c.dc
    indicated = np.real(loop_mod.R2 @ (sg.torque(0.0) @ dc)) / c.hc
    full = indicated - np.real(dc[:2]) if np.any(dc[:2]) else np.zeros(2)
    approx = _drift(-sg.k * (sg.hc / c.kd) * c.mean1(c.w(0)), -sg.k * (sg.hc / c.kd) * c.mean1(c.w(1)), c.hc)
    return Term(
        "detuning",
        full,
        approx,
        "full: includes the scale-factor change H_c(N)/H_c(N_t); approx: K theta, theta = -(H_c/kd) W (4.3-10)",
    )


@mechanism
def spin_load(c: Context) -> Term:
    """The second-order scale factor (docs/error_model.md, "Second-order scale factor", SL-1 ... SL-4).
    SL-1: the torquer's -M has the part M_y th_x - M_x th_y along the tilted spin axis; the speed loop
    (kv = w_s C_spin, C_spin the polar inertia the spin hinge turns) answers with dN = <that> / kv, and
    the output errs by (dN/N) W, the spring by -2 J N dN (K theta on the cross axis). SL-3: the hinge's
    Hooke-joint twist ripples its rate at 2N; the speed loop damps the ripple, and that torque
    rectifies into e = r (th_y, -th_x), r = kv (C_r/C_spin)^2 N |th|^2 / (8 (1 + (w_s/2N)^2)), on the
    mean deflection. Approx (SL-2): th = -(H_c/kd) W, -|W|^2/(w_b w_s) for the preset loops."""
    sg, th = c.sg, c.th
    kv = c.spin_gain

    def tq(k: int) -> Row:
        return lambda w: sg.torque(w)[..., k, :]

    load = c.mean(tq(1), th(0)) - c.mean(tq(0), th(1))
    dn = load / kv
    w_dc, t = np.real(c.dc[:2]), c.th_dc
    dk = -2 * c.j * sg.n * dn
    # SL-3: the hinge's 2N rate ripple damped by the speed loop, rectified (C_r/C_spin = C_r w_s / kv)
    r = kv * (c.cr * sg.speed_bw / kv) ** 2 * sg.n * float(t @ t) / (8 * (1 + (sg.speed_bw / (2 * sg.n)) ** 2))
    full = (dn / sg.n) * w_dc + _drift(dk * t[0] + r * t[1], dk * t[1] - r * t[0], c.hc)
    approx = -(c.hc / c.kd) * (c.hc / sg.n) * float(w_dc @ w_dc) / kv * w_dc
    return Term(
        "spin_load",
        full,
        approx,
        "full: dN/N = <M_y th_x - M_x th_y>/(kv N), the spring change, the 2N ripple (SL-3); approx: th = -(H_c/kd) W",
    )


@mechanism
def torquer_asymmetry(c: Context) -> Term:
    """Torquer scale-factor asymmetry: M_act = M (1 +- a/2) for M >< 0. The loop's mean actual torque
    is what it must hold, so <M_cmd> = M_need - (a/2) <|M|>: drift_x = -(a/2) <|M_y|>/H_c, drift_y =
    +(a/2) <|M_x|>/H_c, M the commanded torque: the motion's F theta and the held torques, the mass
    unbalance's -e = m dz (f_y, -f_x) (gravity and vibration) and the compliance's mean, through
    F (A + F)^-1 (docs/error_model.md, "Torquer asymmetry on held torques"); approx: the motion's."""
    a, sg, mdz = c.loop.scale_factor_asymmetry, c.sg, c.m * c.gyro.rotor.com_offset_m

    def row(k: int, held: bool) -> Row:  # the motion's torque, and the mass unbalance's held by the loop
        def r(w):
            out = sg.torque(w)[..., k, :].copy()
            if held:
                t = sg.rotor_torque_response(w)[..., k, :]  # (..., 2) per unit rotor torque
                out[..., 3] -= mdz * t[..., 1]
                out[..., 4] += mdz * t[..., 0]
            return out

        return r

    held_c = a != 0 and c.gyro.rotor.compliance_matrix() is not None  # its mean e = H_c (d_y, -d_x), held as -e
    comp = compliance(c).drift_rad_s if held_c else np.zeros(2)
    held_dc = np.real(sg.rotor_torque_response(0.0)) @ (-c.hc * np.array([comp[1], -comp[0]]))

    def drift(held: bool, offset: np.ndarray) -> np.ndarray:
        m_abs = [means.mean_abs(row(k, held), c.comps, c.spectrum, float(offset[k])) for k in (0, 1)]
        return np.array([-(a / 2) * m_abs[1] / c.hc, (a / 2) * m_abs[0] / c.hc])

    approx = drift(False, np.zeros(2))
    full = approx if a == 0 or (mdz == 0 and not np.any(held_dc)) else drift(True, held_dc)
    return Term("torquer_asymmetry", full, approx, "full: <|M|> of the motion's and the held torques; approx: motion")


@mechanism
def loop_lag(c: Context) -> Term:
    """Not an error torque: the input-axis lag of a type-0 loop under a mean angular acceleration,
    -(H/kd) alpha to first order (tdfg.loop: dG/ds at 0, diagonal part)."""
    eps, alpha = 1e-3, c.alpha
    g1 = (
        loop_mod.closed_loop_response(c.gyro, c.loop, eps / (2 * math.pi), c.sg.n)
        - loop_mod.closed_loop_response(c.gyro, c.loop, 0.0 + 1e-12, c.sg.n)
    ) / (1j * eps)
    lag = np.real(np.diag(g1)) * alpha[:2]
    return Term(
        "loop_lag",
        lag,
        np.array([-(c.h / c.kd) * alpha[0], -(c.h / c.kd) * alpha[1]]),
        "input-axis lag of the loop under a rate ramp, not a drift source",
    )


def error_terms(
    gyro: Gyro,
    loop: LoopDesign,
    motion: mo.Motion | None = None,
    *,
    spectrum: Spectrum | None = None,
    spin_rate_rad_s: float | None = None,
    gravity_m_s2=(0.0, 0.0, -9.81),
    only: tuple[str, ...] | None = None,
    compliance_model: str = "sprung",
) -> dict[str, Term]:
    """Every mechanism's rectified drift, case x and y (the report's Table 4.4-1).

    Parameters
    ----------
    gyro : Gyro
        the instrument.
    loop : LoopDesign
        its rebalance loop.
    motion : Motion or None, optional
        a deterministic motion (its components, gravity added), case axes; None: at rest.
    spectrum : Spectrum or None, optional
        a zero-mean random part, the one-sided CSD per rad/s over (W_x, W_y, W_z rad/s,
        f_x, f_y, f_z m/s^2) in case axes; its line parts (Spectrum.lines: a sinusoid of constant
        amplitude whose frequency wanders over the part) differ from a Gaussian only in the mean of abs(x),
        the torquer asymmetry (docs/error_model.md, "Lines and a Gaussian part").
    spin_rate_rad_s : float or None, optional
        the running spin rate, rad/s (default: the gyro's).
    gravity_m_s2 : (3,) sequence of float, optional
        gravity in case axes, m/s^2.
    only : tuple of str or None, optional
        mechanism names to evaluate (default all of MECHANISMS, in their order).
    compliance_model : {"sprung", "quasi_static"}, optional
        the rotor compliance's model (tdfg.model.COMPLIANCE_MODELS, as ModelOptions): "sprung" (the
        default, the physical rotor) with the suspension's dynamics, K_d(w) (docs/error_model.md,
        E-C1); "quasi_static" the report's K f, the spin average at every frequency.

    Returns
    -------
    dict of str to Term
        per mechanism, its drift_rad_s (2,) (case x, y, rad/s) and the report's approximation.

    Raises
    ------
    ErrorModelError
        for a spin rate that is not a positive finite number, gravity that is not 3 finite
        numbers, an unknown mechanism or compliance model, a specific force at a mode of the sprung
        rotor's suspension, or a spectrum that is not a Spectrum or not Hermitian
        positive semidefinite, its line parts alike (Spectrum.check), or a gyro, loop or
        motion of another type (naming the argument).
    MotionError
        for a motion with no closed-form components.

    Examples
    --------
    >>> import tdfg
    >>> gyro = tdfg.load_gyro("sdg1")
    >>> terms = tdfg.error_terms(gyro, tdfg.load_loop("25hz", gyro), tdfg.Coning(0.01, 20.0))
    >>> sorted(terms)[:3]
    ['acceleration_sensitivity', 'anisoinertia', 'compliance']
    """
    for key, x, kind, want in (
        ("gyro", gyro, Gyro, "a tdfg.Gyro"),
        ("loop", loop, LoopDesign, "a tdfg.LoopDesign"),
        ("motion", motion, (mo.Motion, type(None)), "a tdfg.Motion or None (a spectrum goes by spectrum=)"),
    ):
        if not isinstance(x, kind):
            raise ErrorModelError(f"{key}: expected {want}, got {type(x).__name__} {x!r:.60}")
    if spin_rate_rad_s is not None and not (
        isinstance(spin_rate_rad_s, numbers.Real) and math.isfinite(spin_rate_rad_s) and spin_rate_rad_s > 0
    ):
        raise ErrorModelError(f"spin_rate_rad_s: must be a positive finite number of rad/s, got {spin_rate_rad_s!r}")
    g = np.asarray(gravity_m_s2, dtype=object)
    if g.shape != (3,) or not all(isinstance(x, numbers.Real) and math.isfinite(x) for x in g):
        raise ErrorModelError(f"gravity_m_s2: expected 3 finite numbers, m/s^2, got {gravity_m_s2!r}")
    names = tuple(MECHANISMS) if only is None else only
    unknown = [n for n in names if n not in MECHANISMS]
    if unknown:
        raise ErrorModelError(f"only: unknown mechanism(s) {unknown}; known: {', '.join(MECHANISMS)}")
    if spectrum is not None:  # Hermitian positive semidefinite: a variance is never negative
        checked_spectrum(spectrum, "spectrum", ErrorModelError)
    if compliance_model not in model_mod.COMPLIANCE_MODELS:
        raise ErrorModelError(f"compliance_model: {compliance_model!r} unknown (known: {model_mod.COMPLIANCE_MODELS})")
    ctx = Context(gyro, loop, motion, spectrum, spin_rate_rad_s, gravity_m_s2, compliance_model)
    return {n: MECHANISMS[n](ctx) for n in names}


def _dc(comps: list[Component]) -> np.ndarray:
    return sum((c.phasor for c in comps if c.frequency_rad_s == 0), start=np.zeros(6, complex))

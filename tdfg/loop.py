"""Rebalance loop: design, discretisation, and the stability check made before any run.

Torquer law (the report's 3.2-6): [Mx; My] = [Fc Fd; -Fd Fc] [theta_x; theta_y], with M the report's
rebalance torque (the torque on the rotor is -M; the report's equations 3.1-5/3.1-6 carry -M).
Fd is the direct path, Fc the same-axis path that damps nutation: pure cross-axis feedback drives
nutation unstable at about kd/H (docs/mujoco.md), so Fc(s) = c s / (1 + s/w_f) with c/I > kd/H.

Continuous transfer functions are given as polynomial coefficients (highest power first, SI:
N m/rad and seconds), realised in state space and discretised exactly for a zero-order-held input
at the loop's sample rate; the output is held too and applied `delay_samples` periods late.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import signal

from tdfg import registry, theory, tomlfile
from tdfg.errors import TdfgValueError
from tdfg.gyro import Gyro

LoopError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


PRESET_BANDWIDTH_HZ = registry.LOOP_PRESET_BANDWIDTH_HZ
BANDWIDTH_RANGE_HZ = registry.LOOP_BANDWIDTH_RANGE_HZ  # of a loop named "NNhz" (the loop family)
NAMED_LOOPS = registry.NAMED_LOOPS
#: Most samples of loop delay (the discretised loop carries one state per sample of delay).
MAX_DELAY_SAMPLES = 100
PRESETS = tuple(PRESET_BANDWIDTH_HZ)


@dataclass(frozen=True)
class LoopDesign:
    """A rebalance loop: the torquer law [Mx; My] = [Fc Fd; -Fd Fc] [theta_x; theta_y] (the report's 3.2-6).

    Fd(s) (cross axis, precession) and Fc(s) (same axis, nutation damping) are realised in state
    space and sampled with a zero-order hold and whole samples of delay. Stability is checked
    against a gyro by ``check_stability`` (and by every ClosedLoop), not here.

    Parameters
    ----------
    name : str
        The design's name (tables, replays).
    fd_num, fd_den : tuple of float
        Numerator and denominator of Fd(s), polynomial coefficients in s (highest power first;
        N m/rad with s in 1/s); deg fd_num <= deg fd_den.
    fc_num, fc_den : tuple of float
        The same for Fc(s).
    sample_rate_hz : float
        Controller sample rate, Hz, in [1, 1e7].
    delay_samples : int
        Whole samples of output delay, 0 to MAX_DELAY_SAMPLES.
    scale_factor_asymmetry : float
        (SF+ - SF-)/SF: the torque is M (1 +- a/2) for M >< 0; abs(a) < 0.1.
    saturation_n_m : float
        Torquer limit, N m (> 0; inf: none).
    min_damping_ratio : float
        Least damping ratio ``check_stability`` accepts for a closed-loop pole.

    Raises
    ------
    LoopError
        For non-finite or empty coefficients, an improper transfer function, a zero leading
        denominator coefficient, or a sample rate, delay, asymmetry or saturation out of range.
    """

    name: str
    fd_num: tuple[float, ...]
    fd_den: tuple[float, ...]
    fc_num: tuple[float, ...]
    fc_den: tuple[float, ...]
    sample_rate_hz: float = 5000.0
    delay_samples: int = 0
    scale_factor_asymmetry: float = 0.0  # (SF+ - SF-)/SF: torque x (1 +- a/2) for M >< 0
    saturation_n_m: float = math.inf
    min_damping_ratio: float = 0.05

    def __post_init__(self):
        for key in ("fd_num", "fd_den", "fc_num", "fc_den"):
            v = getattr(self, key)
            if len(v) == 0 or not all(math.isfinite(x) for x in v):
                raise LoopError(f"{key}: expected finite polynomial coefficients, got {v!r}")
        for num, den in (("fd_num", "fd_den"), ("fc_num", "fc_den")):
            if len(getattr(self, num)) > len(getattr(self, den)):
                raise LoopError(
                    f"{num}: improper transfer function (numerator order above {den}'s); "
                    "a realizable network needs deg num <= deg den"
                )
            if getattr(self, den)[0] == 0:
                raise LoopError(f"{den}: leading coefficient must be non-zero")
        if not (math.isfinite(self.sample_rate_hz) and 1.0 <= self.sample_rate_hz <= 1e7):
            raise LoopError(f"sample_rate_hz: must lie in [1, 1e7] Hz, got {self.sample_rate_hz!r}")
        if not (isinstance(self.delay_samples, int) and self.delay_samples >= 0):
            raise LoopError(f"delay_samples: must be a whole number >= 0, got {self.delay_samples!r}")
        if self.delay_samples > MAX_DELAY_SAMPLES:  # the discretised state grows with the delay
            raise LoopError(f"delay_samples: at most {MAX_DELAY_SAMPLES}, got {self.delay_samples!r}")
        if not (0.0 <= abs(self.scale_factor_asymmetry) < 0.1):
            raise LoopError(
                f"scale_factor_asymmetry: must be below 0.1 in magnitude, got {self.scale_factor_asymmetry!r}"
            )
        if not self.saturation_n_m > 0:
            raise LoopError(f"saturation_n_m: must be positive, got {self.saturation_n_m!r}")

    @property
    def sample_period_s(self) -> float:
        return 1.0 / self.sample_rate_hz

    def fd(self, s: np.ndarray) -> np.ndarray:
        """Fd(s), N m/rad.

        Parameters
        ----------
        s : complex or ndarray of complex
            Laplace variable(s), 1/s.

        Returns
        -------
        complex or ndarray of complex
            Fd at each s, the shape of `s`.
        """
        return np.polyval(self.fd_num, s) / np.polyval(self.fd_den, s)

    def fc(self, s: np.ndarray) -> np.ndarray:
        """Fc(s), N m/rad.

        Parameters
        ----------
        s : complex or ndarray of complex
            Laplace variable(s), 1/s.

        Returns
        -------
        complex or ndarray of complex
            Fc at each s, the shape of `s`.
        """
        return np.polyval(self.fc_num, s) / np.polyval(self.fc_den, s)


def named_bandwidth_hz(name: object) -> float | None:
    """The bandwidth a loop's name gives: 25.0 for "25hz", 35.5 for "35.5Hz"; None for other names.

    Parameters
    ----------
    name : object
        a loop specification (a preset's name, "NNhz", a file's path).

    Returns
    -------
    float or None
        the bandwidth, Hz (not range-checked: loop_preset refuses one out of BANDWIDTH_RANGE_HZ).
    """
    if isinstance(name, str) and name in PRESET_BANDWIDTH_HZ:
        return PRESET_BANDWIDTH_HZ[name]
    m = re.fullmatch(r"(\d+(?:\.\d*)?|\.\d+)hz", name.strip(), re.IGNORECASE) if isinstance(name, str) else None
    return float(m.group(1)) if m else None


def loop_preset(name: str, gyro: Gyro, **overrides) -> LoopDesign:
    """The report's 25 Hz and 50 Hz loops (Tables 5.2-2, 5.2-3) for this gyro, and any bandwidth
    between them and beyond as "NNhz": the loop family's member of that bandwidth
    (tdfg.loop_family_member(NN, gyro) with its default damping gain 3 and 1 kHz filter).

    Fd(s) = kd / (1 + s/w_f), kd = H_c w_b: closed-loop precession pole at -kd/H, bandwidth w_b.
    Fc(s) = c s / (1 + s/w_f), c = 3 I w_b: nutation damped at c/I - kd/H = 2 w_b (docs/mujoco.md).
    w_f = 2 pi 1 kHz, above nutation (~200 Hz for the SDG-1). The report gives bandwidths only;
    these networks are this project's realisation of them.

    Parameters
    ----------
    name : str
        "25hz" or "50hz" (PRESETS), or "NNhz" with NN in BANDWIDTH_RANGE_HZ (3 to 200 Hz).
    gyro : Gyro
        The instrument: H_c and I at its nominal spin rate set kd and c.
    **overrides
        LoopDesign fields to set (sample_rate_hz, delay_samples, scale_factor_asymmetry,
        saturation_n_m, min_damping_ratio, ...).

    Returns
    -------
    LoopDesign
        The design (not yet pole-checked: ``check_stability``).

    Raises
    ------
    LoopError
        For an unknown preset or an override LoopDesign refuses.

    Examples
    --------
    >>> import tdfg
    >>> loop = tdfg.loop_preset("50hz", tdfg.load_gyro("sdg1"), scale_factor_asymmetry=50e-6)
    >>> loop.name, loop.scale_factor_asymmetry
    ('50hz', 5e-05)
    """
    bw_hz = named_bandwidth_hz(name)
    if bw_hz is None:
        raise LoopError(f"loop {name!r}: unknown preset (known: {NAMED_LOOPS})")
    lo, hi = BANDWIDTH_RANGE_HZ
    if not lo <= bw_hz <= hi:
        raise LoopError(f"loop {name!r}: a bandwidth of {bw_hz:g} Hz lies outside the family's [{lo:g}, {hi:g}] Hz")
    wb = 2 * math.pi * bw_hz
    wf = 2 * math.pi * 1000.0
    kd = theory.scale_factor_n_m_s(gyro) * wb
    c = 3.0 * theory.transverse_inertia_kg_m2(gyro) * wb
    return LoopDesign(
        name=name, fd_num=(kd,), fd_den=(1.0 / wf, 1.0), fc_num=(c, 0.0), fc_den=(1.0 / wf, 1.0), **overrides
    )


def load_loop(spec: str, gyro: Gyro, **overrides) -> LoopDesign:
    """A loop from a preset name or a TOML file.

    Parameters
    ----------
    spec : str
        A preset name ("25hz", "50hz"), "NNhz" (the loop family's member of NN Hz bandwidth,
        loop_preset), or the path of a TOML file with the LoopDesign fields (name optional: the
        file's stem by default).
    gyro : Gyro
        The instrument a preset is designed for (unused for a file).
    **overrides
        LoopDesign fields to replace.

    Returns
    -------
    LoopDesign
        The design (not yet pole-checked: ``check_stability``).

    Raises
    ------
    LoopError
        For an unknown preset, a file that cannot be read, an unknown key, or a design that
        LoopDesign refuses.

    Examples
    --------
    >>> import tdfg
    >>> gyro = tdfg.load_gyro("sdg1")
    >>> tdfg.load_loop("25hz", gyro).sample_rate_hz
    5000.0
    >>> tdfg.load_loop("35hz", gyro).name  # the loop family's 35 Hz member
    '35hz'
    """
    if spec in PRESETS or named_bandwidth_hz(spec) is not None:
        return loop_preset(spec, gyro, **overrides)
    data, source = tomlfile.read(spec, PRESETS, "loop", LoopError)
    data.setdefault("name", Path(spec).stem)
    design = tomlfile.section("", LoopDesign, data, LoopError)
    return dataclasses.replace(design, **overrides) if overrides else design


@dataclass(frozen=True)
class DiscreteLoop:
    """Both axes' controller as one discrete system: [s'; M] = step @ [s; theta]."""

    step: np.ndarray  # (ns + 2, ns + 2)
    nstate: int

    def transfer(self, z) -> np.ndarray:
        """2x2 discrete transfer matrix theta -> M at z: (2, 2) at a complex z, (k, 2, 2) at an
        array z (k,) (one batched solve)."""
        z = np.asarray(z, complex)
        ns = self.nstate
        a, b = self.step[:ns, :ns], self.step[:ns, ns:]
        c, d = self.step[ns:, :ns], self.step[ns:, ns:]
        if ns == 0:
            return np.broadcast_to(d.astype(complex), z.shape + d.shape).copy()
        m = z[..., None, None] * np.eye(ns) - a
        return c @ np.linalg.solve(m, np.broadcast_to(b, z.shape + b.shape)) + d


def _ss(num, den):
    with warnings.catch_warnings():  # a zero numerator (an absent path) is legitimate here
        warnings.simplefilter("ignore", signal.BadCoefficients)
        return signal.tf2ss(np.asarray(num, float), np.asarray(den, float))


@functools.lru_cache(maxsize=64)
def discretise(loop: LoopDesign) -> DiscreteLoop:
    """Exact ZOH discretisation of Mx = Fc th_x + Fd th_y, My = -Fd th_x + Fc th_y. Cached per
    design (frozen, hashable): each costs two matrix exponentials; callers must not modify it."""
    blocks = []
    for num, den in ((loop.fd_num, loop.fd_den), (loop.fc_num, loop.fc_den)):
        a, b, c, d = _ss(num, den)
        ad, bd, cd, dd, _ = signal.cont2discrete((a, b, c, d), loop.sample_period_s, method="zoh")
        blocks.append((ad, bd, cd, dd))
    # four SISO blocks: Fd on theta_y, Fd on theta_x, Fc on theta_x, Fc on theta_y
    routes = [(0, 1, 0, 1.0), (0, 0, 1, -1.0), (1, 0, 0, 1.0), (1, 1, 1, 1.0)]  # (block, input, output, sign)
    ns = sum(blocks[b][0].shape[0] for b, *_ in routes)
    step = np.zeros((ns + 2, ns + 2))
    k = 0
    for bidx, inp, out, sign in routes:
        ad, bd, cd, dd = blocks[bidx]
        n = ad.shape[0]
        step[k : k + n, k : k + n] = ad
        step[k : k + n, ns + inp] = bd[:, 0]
        step[ns + out, k : k + n] += sign * cd[0]
        step[ns + out, ns + inp] += sign * dd[0, 0]
        k += n
    return DiscreteLoop(step=step, nstate=ns)


def _plant_matrices(gyro: Gyro, spin_rate_rad_s: float):
    """Averaged case-frame rotor model (docs/relations.md B, docs/theory.md T-4), real form:
    I th'' + D th' + H R th' + K th + lam R th = T_rotor - I W' + H_c J W,
    R = [[0, 1], [-1, 0]], J = [[0, -1], [1, 0]]."""
    i = theory.transverse_inertia_kg_m2(gyro)
    h = theory.angular_momentum_n_m_s(gyro, spin_rate_rad_s)
    hc = theory.scale_factor_n_m_s(gyro, spin_rate_rad_s)
    k = theory.spring_rate_n_m_per_rad(gyro, spin_rate_rad_s)
    f, n = gyro.flexure, gyro.gimbal.count
    ds = n * (f.inner_damping_n_m_s_per_rad + f.outer_damping_n_m_s_per_rad) / 2
    return i, h, hc, k, ds, ds * spin_rate_rad_s


#: Largest rotor deflection the linear error model and the rebalance loop design assume, rad
#: (tdfg.closedloop reports a run beyond it; docs/trade.md, T-3).
LINEAR_TILT_RAD = 0.01


def steady_deflection(gyro: Gyro, loop: LoopDesign, spin_rate_rad_s: float | None = None) -> np.ndarray:
    """The rotor's steady deflection per unit constant case rate, (2, 2) rad per rad/s (column j:
    theta_x, theta_y per unit rate about case axis j): theta = (K 1 + F(0))^-1 H_c J W, the averaged
    model of _plant_matrices at s = 0 (docs/trade.md T-3), F(0) the discrete loop's DC gain D(z = 1);
    spin_rate_rad_s None is the nominal. numpy.linalg.LinAlgError for a singular K 1 + F(0)."""
    k = theory.spring_rate_n_m_per_rad(gyro, gyro.spin_rate(spin_rate_rad_s))
    f0 = np.real(discretise(loop).transfer(1.0 + 0j))
    return np.linalg.solve(k * np.eye(2) + f0, theory.scale_factor_n_m_s(gyro, spin_rate_rad_s) * J2)


#: the fastest motion a loop follows: w T at most this (ClosedLoop refuses faster motion)
MAX_MOTION_W_T = 0.5


def max_motion_frequency_hz(sample_rate_hz: float, margin: float = 0.9) -> float:
    """The highest line (Hz) a motion realised for a loop sampled at sample_rate_hz may carry:
    w T <= MAX_MOTION_W_T, times a margin."""
    return margin * MAX_MOTION_W_T * sample_rate_hz / (2 * math.pi)


R2 = np.array([[0.0, 1.0], [-1.0, 0.0]])
J2 = np.array([[0.0, -1.0], [1.0, 0.0]])


def plant_state_space(gyro: Gyro, spin_rate_rad_s: float, inertia_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(A (4, 4), B (4, 2)) of _plant_matrices' model in the state x = (th, th'), input T_rotor
    (the transverse inertia I times inertia_scale)."""
    i, h, hc, k, d, lam = _plant_matrices(gyro, spin_rate_rad_s)
    i *= inertia_scale
    ac = np.zeros((4, 4))
    ac[:2, 2:] = np.eye(2)
    ac[2:, :2] = -(k * np.eye(2) + lam * R2) / i
    ac[2:, 2:] = -(d * np.eye(2) + h * R2) / i
    return ac, np.vstack([np.zeros((2, 2)), np.eye(2) / i])


def zoh(ac: np.ndarray, bc: np.ndarray, t_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation (e^{A t}, integral_0^t e^{A u} du B) over t_s."""
    from scipy.linalg import expm

    n, m = bc.shape
    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = ac * t_s, bc * t_s
    e = expm(aug)
    return e[:n, :n], e[:n, n:]


def loop_transfer(loop: LoopDesign, s: complex) -> np.ndarray:
    """Effective continuous 2x2 theta -> M transfer of the sampled loop at s = j w:
    D(e^{sT}) (1 - e^{-sT})/(sT) e^{-s d T}, the fundamental of the sampled-data loop (ZOH output).
    The discretised loop is discretise's, cached per design."""
    dl = discretise(loop)
    t = loop.sample_period_s
    zoh = (1 - np.exp(-s * t)) / (s * t) if s != 0 else 1.0
    return dl.transfer(np.exp(s * t)) * zoh * np.exp(-s * loop.delay_samples * t)


def loop_transfer_grid(loop: LoopDesign, s: np.ndarray) -> np.ndarray:
    """loop_transfer on an array of s = j w (k,) -> (k, 2, 2), in one batched solve."""
    s = np.asarray(s, complex)
    t = loop.sample_period_s
    out = discretise(loop).transfer(np.exp(s * t))
    zoh = np.where(s != 0, (1 - np.exp(-s * t)) / np.where(s != 0, s * t, 1.0), 1.0)
    return out * (zoh * np.exp(-s * loop.delay_samples * t))[:, None, None]


def closed_loop_response(
    gyro: Gyro, loop: LoopDesign, frequency_hz: float, spin_rate_rad_s: float | None = None
) -> np.ndarray:
    """The closed loop's gain from true case rate to indicated rate at one frequency.

    The report's 3.2-8 and 3.3-7 in matrix form: G = R F (A + F)^-1 (H_c J - I s) / H_c with
    A = (I s^2 + D s + K) 1 + (H s + lam) R, s = j 2 pi frequency_hz, and F the sampled loop's
    effective transfer (``loop_transfer``).

    Parameters
    ----------
    gyro : Gyro
        The instrument.
    loop : LoopDesign
        The rebalance loop.
    frequency_hz : float
        Frequency of the case rate, Hz (> 0).
    spin_rate_rad_s : float or None
        Running spin rate, rad/s (None: the nominal).

    Returns
    -------
    (2, 2) ndarray of complex
        Indicated (x, y) per unit true case rate (x, y); 1 on the diagonal at low frequency.

    Raises
    ------
    numpy.linalg.LinAlgError
        For a singular A + F (a loop that exactly cancels the rotor's dynamics there).

    Examples
    --------
    >>> import tdfg
    >>> gyro = tdfg.load_gyro("sdg1")
    >>> g = tdfg.closed_loop_response(gyro, tdfg.load_loop("25hz", gyro), 5.0)
    >>> g.shape, round(float(abs(g[0, 0])), 3)  # within the bandwidth: close to 1
    ((2, 2), 0.982)
    """
    n = gyro.spin_rate(spin_rate_rad_s)
    i, h, hc, k, d, lam = _plant_matrices(gyro, n)
    s = 2j * math.pi * frequency_hz
    a = (i * s * s + d * s + k) * np.eye(2) + (h * s + lam) * R2
    f = loop_transfer(loop, s)
    return R2 @ f @ np.linalg.solve(a + f, hc * J2 - i * s * np.eye(2)) / hc


def sampled_increment_response(
    gyro: Gyro,
    loop: LoopDesign,
    frequency_hz: float,
    spin_rate_rad_s: float | None = None,
    inertia_scale: float = 1.0,
) -> np.ndarray:
    """2x2 complex gain from the true case increments (x, y) over each loop sample to the indicated
    increments R M[k - d] T / H_c, exact for the sampled-data loop (docs/system.md Sy-3): the
    averaged rotor model driven continuously by the case rate and by the held torque, discretised
    exactly at the sample rate, the discrete controller and the delay at z = e^{sT}. Equals
    closed_loop_response / sinc^2(w T / 2) up to the plant's response to the held torque's images
    (tests/test_sepp.py). `inertia_scale` multiplies the transverse inertia I (the lab's measure of
    a time step's effect, docs/lab.md "Frequency response")."""
    n = gyro.spin_rate(spin_rate_rad_s)
    i, h, hc, k, d, lam = _plant_matrices(gyro, n)
    i *= inertia_scale
    ac, bc = plant_state_space(gyro, n, inertia_scale)
    t = loop.sample_period_s
    ad, bd = zoh(ac, bc, t)  # held torque over one sample
    s = 2j * math.pi * frequency_hz
    z = np.exp(s * t)
    dz = discretise(loop).transfer(z) * z ** (-loop.delay_samples)  # applied M per theta sample
    c = np.hstack([np.eye(2), np.zeros((2, 2))])
    # x[k+1] = Ad x[k] - Bd M_applied[k] + X e^{s t_k}: the case rate's forcing (H_c J - I s) W
    # integrated exactly over the sample, (s - A)^-1 (z - e^{AT}) B
    xw = np.linalg.solve(s * np.eye(4) - ac, (z * np.eye(4) - ad) @ bc) @ (hc * J2 - i * s * np.eye(2))
    x = np.linalg.solve(z * np.eye(4) - ad + bd @ dz @ c, xw)  # (4, 2) per unit W
    ind = R2 @ dz @ c @ x * t / hc
    return ind / ((z - 1) / s)


def closed_loop_poles(gyro: Gyro, loop: LoopDesign, spin_rate_rad_s: float | None = None) -> np.ndarray:
    """Continuous-equivalent poles s = ln(z)/T of the sampled closed loop: the averaged rotor model
    discretised by ZOH at the loop rate, the discrete controller, and the delay line."""
    n = gyro.spin_rate(spin_rate_rad_s)
    ac, bc = plant_state_space(gyro, n)  # x = (th, th'), input T_rotor (2), output th
    t = loop.sample_period_s
    ap, bp, *_ = signal.cont2discrete((ac, bc, np.eye(4), np.zeros((4, 2))), t, method="zoh")
    dl = discretise(loop)
    ns, d = dl.nstate, loop.delay_samples
    a_c, b_c = dl.step[:ns, :ns], dl.step[:ns, ns:]
    c_c, d_c = dl.step[ns:, :ns], dl.step[ns:, ns:]
    # state: plant (4), controller (ns), delay line M[k-1] ... M[k-d] (2d).
    # At sample k: M[k] = D th[k] + C s[k]; applied u[k] = M[k-d]; x[k+1] = Ap x - Bp u (torque -M).
    nt = 4 + ns + 2 * d
    big = np.zeros((nt, nt))
    m_row = np.zeros((2, nt))
    m_row[:, :2] = d_c
    m_row[:, 4 : 4 + ns] = c_c
    u_row = m_row if d == 0 else np.eye(nt)[4 + ns + 2 * (d - 1) : 4 + ns + 2 * d]
    big[:4, :4] = ap
    big[:4] -= bp @ u_row
    big[4 : 4 + ns, :2] = b_c
    big[4 : 4 + ns, 4 : 4 + ns] = a_c
    if d > 0:
        big[4 + ns : 4 + ns + 2] = m_row
        for j in range(1, d):
            r = 4 + ns + 2 * j
            big[r : r + 2, r - 2 : r] = np.eye(2)
    z = np.linalg.eigvals(big)
    z = z[np.abs(z) > 1e-12]
    return np.log(z.astype(complex)) / t


def check_stability(gyro: Gyro, loop: LoopDesign, spin_rate_rad_s: float | None = None) -> np.ndarray:
    """Refuse an unstable or under-damped loop before any run; returns the poles (rad/s)."""
    with np.errstate(all="ignore"):
        try:
            poles = closed_loop_poles(gyro, loop, spin_rate_rad_s)
        except (np.linalg.LinAlgError, ValueError, OverflowError) as exc:
            raise LoopError(
                f"loop {loop.name!r}: its closed-loop poles cannot be computed ({exc}); check the coefficients' scale"
            ) from None
    if not np.all(np.isfinite(poles)):
        raise LoopError(f"loop {loop.name!r}: non-finite closed-loop poles; check the coefficients' scale")
    for p in poles:
        if p.real >= 0:
            raise LoopError(
                f"loop {loop.name!r} is unstable: closed-loop pole at s = {p.real:.4g} "
                f"{p.imag:+.4g}j rad/s ({abs(p.imag) / (2 * math.pi):.1f} Hz){_gyro_at_fault(gyro, spin_rate_rad_s)}"
            )
    for p in poles:
        if abs(p) > 1e-9 and -p.real / abs(p) < loop.min_damping_ratio:
            raise LoopError(
                f"loop {loop.name!r} is under-damped: closed-loop pole at s = {p.real:.4g} "
                f"{p.imag:+.4g}j rad/s has damping ratio {-p.real / abs(p):.3f} "
                f"< min_damping_ratio {loop.min_damping_ratio}{_gyro_at_fault(gyro, spin_rate_rad_s)}"
            )
    return poles


def _gyro_at_fault(gyro: Gyro, spin_rate_rad_s: float | None = None) -> str:
    """The gyro keys that make any rebalance loop fail, for a refusal that would name only the
    loop: a spin far off the tuned speed (the flexure's residual spring then dominates the
    rebalance), or hinge damping comparable with the rotor's angular momentum (it couples the
    axes faster than the loop acts). Empty when neither holds."""
    out = []
    try:
        spin = gyro.motor.spin_rate_rad_s if spin_rate_rad_s is None else spin_rate_rad_s
        tuned = theory.tuned_speed_averaged_rad_s(gyro)
        h = theory.angular_momentum_n_m_s(gyro, spin)
    except (ValueError, ZeroDivisionError, ArithmeticError, TdfgValueError):
        return ""
    if math.isfinite(tuned) and tuned > 0 and not 0.5 <= spin / tuned <= 2.0:
        out.append(f"motor.spin_rate_rad_s {spin:g} rad/s is {spin / tuned:.3g} x the tuned speed {tuned:.4g} rad/s")
    for key in ("inner_damping_n_m_s_per_rad", "outer_damping_n_m_s_per_rad"):
        d = getattr(gyro.flexure, key)
        if h > 0 and abs(d) > 0.1 * h:
            out.append(f"flexure.{key} {d:g} N m s/rad is {abs(d) / h:.3g} x the rotor's angular momentum")
    return f" (the gyro is at fault: {'; '.join(out)})" if out else ""

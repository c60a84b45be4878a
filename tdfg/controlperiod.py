"""The steps of one control period of a closed-loop run (tdfg.closedloop, whose docstring numbers
them): the controller and the torquer (2), the platform driver (4), the noise sources, the rotor's
other torques, the truth (5), and the sums over each output interval (3, 5) with their recording.

Each part holds the arrays it reads and writes in place (MuJoCo's data, the controller's state);
tdfg.closedloop calls them once per period, in the order of the physics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from tdfg.gyro import Noise
from tdfg.loop import DiscreteLoop, LoopDesign
from tdfg.measure import DriftStatistics
from tdfg.motion import Motion
from tdfg.sim import Simulation


@dataclass
class Recording:
    """Decimated time series (one row per output sample), for plots, tests and replays."""

    time_s: list = field(default_factory=list)
    indicated_rate_rad_s: list = field(default_factory=list)  # (2,) mean over the output interval
    true_rate_rad_s: list = field(default_factory=list)  # (3,)
    tilt_rad: list = field(default_factory=list)  # (2,) at the sample instant
    torque_n_m: list = field(default_factory=list)  # (2,) M applied
    spin_rate_rad_s: list = field(default_factory=list)
    qpos: list = field(default_factory=list)  # full MuJoCo qpos at the sample instant (replays)
    indicated_increment_rad: list = field(default_factory=list)  # (2,) over the output interval
    true_increment_rad: list = field(default_factory=list)  # (3,) case rotation over the interval
    specific_force_m_s2: list = field(default_factory=list)  # (3,) case accelerometer, case axes

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(v) for k, v in self.__dict__.items()}


class Controller:
    """Step 2: the discrete controller (tdfg.loop.discretise) with its delay line, and the torquer
    (scale-factor asymmetry, saturation) that applies its output through the torquer actuators."""

    def __init__(self, loop: LoopDesign, discrete: DiscreteLoop, ctrl: np.ndarray, torquer_actuators) -> None:
        self.step, self.ns = discrete.step, discrete.nstate
        self.xs = np.zeros(self.ns + 2)  # controller state followed by the input theta
        self.delay = [np.zeros(2) for _ in range(loop.delay_samples)]
        self.half_a = loop.scale_factor_asymmetry / 2
        self.sat = loop.saturation_n_m
        self.ctrl = ctrl
        self.tq_x, self.tq_y = (int(i) for i in torquer_actuators)
        self.n_sat = 0  # control periods with the torquer at its limit

    def command(self, th_x: float, th_y: float) -> tuple[float, float]:
        """M[k - d] (N m, case x and y) for the pickoff reading theta[k] (rad): the controller
        steps once and the delay line shifts by one sample."""
        xs, ns = self.xs, self.ns
        xs[ns] = th_x
        xs[ns + 1] = th_y
        nxt = self.step @ xs
        xs[:ns] = nxt[:ns]
        if self.delay:
            self.delay.append(nxt[ns:])
            mx, my = self.delay.pop(0)
            return mx, my
        return nxt[ns], nxt[ns + 1]

    def apply(self, mx: float, my: float) -> None:
        """Torque -M_act on the rotor about the case axes, M_act = M (1 +- a/2) for M >< 0, clipped
        at the saturation; the actuators apply it in the case frame at every physics step, and its
        reaction on the case."""
        ax, ay = self._actual(mx, my)
        self.ctrl[self.tq_x] = -ax
        self.ctrl[self.tq_y] = -ay

    def apply_noisy(self, mx: float, my: float, err_x: float, err_y: float) -> None:
        """As ``apply``, with the torquer's torque error (N m), which the read-out M does not carry."""
        ax, ay = self._actual(mx, my)
        self.ctrl[self.tq_x] = -ax - err_x
        self.ctrl[self.tq_y] = -ay - err_y

    def _actual(self, mx: float, my: float) -> tuple[float, float]:
        half_a, sat = self.half_a, self.sat
        ax = mx * (1.0 + half_a if mx > 0 else 1.0 - half_a)
        ay = my * (1.0 + half_a if my > 0 else 1.0 - half_a)
        if ax > sat or ax < -sat or ay > sat or ay < -sat:
            self.n_sat += 1
            ax = min(max(ax, -sat), sat)
            ay = min(max(ay, -sat), sat)
        return ax, ay


class PlatformDriver:
    """Step 4: the joint forces that make a driven platform follow the commanded motion, computed
    force with velocity feedback, held over the control period.

    The feedforward is the platform rows of M qacc + bias with the platform's own accelerations
    commanded: the bias force at the platform joints carries the gyro's internal Coriolis terms, and
    the coupling M_pg qacc_g of the gyro's own accelerations (the last step's) balances them.
    Without that coupling the velocity feedback alone left a rate error of 2 H_c / (wc I) of every
    transverse rate (-5.7e-4 for the SDG-1) and a spurious 5e-5 rad/s cross-axis line under
    vibration (docs/mujoco.md). The integral term (critically damped with wc) removes what is left
    at DC."""

    def __init__(
        self,
        sim: Simulation,
        dofs: tuple[int, int],
        masses: tuple[np.ndarray, np.ndarray],
        motion: Motion,
        sample_period_s: float,
        bandwidth_hz: float,
    ) -> None:
        d = sim.data
        self.m, self.d, self.motion, self.T = sim.model, d, motion, sample_period_s
        self.m_ang, self.m_lin = masses  # (3, 3) mass-matrix blocks of the ball joint, the slides
        self.wc = 2 * math.pi * bandwidth_hz
        self.wi = self.wc * self.wc / 4
        self.int_ang = np.zeros(3)
        self.int_lin = np.zeros(3)
        self.acc_g = np.zeros(self.m.nv)
        self.coupling = np.zeros(self.m.nv)
        self.qacc = d.qacc
        # views of the ball joint's (ang) and the slides' (lin) three dofs, made once
        ang, lin = (slice(dof, dof + 3) for dof in dofs)
        self.vel_ang, self.vel_lin = d.qvel[ang], d.qvel[lin]
        self.frc_ang, self.frc_lin = d.qfrc_applied[ang], d.qfrc_applied[lin]
        self.bias_ang, self.bias_lin = d.qfrc_bias[ang], d.qfrc_bias[lin]
        self.acc_g_ang, self.acc_g_lin = self.acc_g[ang], self.acc_g[lin]
        self.coupling_ang, self.coupling_lin = self.coupling[ang], self.coupling[lin]

    def chunk(self, kk: np.ndarray) -> None:
        """The commanded rates (at t_k) and feedforward forces (mid-period) of the periods kk."""
        T, motion = self.T, self.motion
        t_mid = (kk + 0.5) * T
        self.w_des = motion.angular_rate(kk * T)  # compared with the velocity now, at t_k
        self.a_ang = motion.angular_accel(t_mid) @ self.m_ang.T
        self.v_des = motion.linear_velocity(kk * T)
        self.a_lin = motion.linear_accel(t_mid) @ self.m_lin.T

    def apply(self, j: int) -> None:
        """Set the platform's joint forces for period j of the chunk."""
        T, wc, wi = self.T, self.wc, self.wi
        e_ang = self.w_des[j] - self.vel_ang
        e_lin = self.v_des[j] - self.vel_lin
        int_ang, int_lin = self.int_ang, self.int_lin
        int_ang += e_ang * T
        int_lin += e_lin * T
        self.acc_g[:] = self.qacc
        self.acc_g_ang[:] = 0.0
        self.acc_g_lin[:] = 0.0
        mujoco.mj_mulM(self.m, self.d, self.coupling, self.acc_g)
        self.frc_ang[:] = self.a_ang[j] + self.bias_ang + self.coupling_ang + self.m_ang @ (wc * e_ang + wi * int_ang)
        self.frc_lin[:] = self.a_lin[j] + self.bias_lin + self.coupling_lin + self.m_lin @ (wc * e_lin + wi * int_lin)


class NoiseSources:
    """The optional noise sources (Gyro.noise), white over the loop's band: a one-sided density S
    sampled at f_s = 1/T has the variance S f_s / 2. Drawn a chunk of periods at a time, always in
    the same order (pickoff, torquer, rotor), so that a seed gives one realisation."""

    def __init__(self, noise: Noise, sample_period_s: float) -> None:
        self.rng = np.random.default_rng(noise.seed)
        self.sd = [
            math.sqrt(v / (2 * sample_period_s))
            for v in (
                noise.pickoff_psd_rad2_per_hz,
                noise.torquer_psd_n2_m2_per_hz,
                noise.rotor_torque_psd_n2_m2_per_hz,
            )
        ]

    def chunk(self, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(pickoff rad, torquer N m, rotor N m), each (count, 2)."""
        pick, torq, rot = (self.rng.standard_normal((count, 2)) * sd_k for sd_k in self.sd)
        return pick, torq, rot


class RotorTorque:
    """Torques on the rotor other than the torquer's, held over the loop period: a quasi-static
    compliance (ModelOptions.compliance_model), the rotor mass displaced by -K m f (rotor axes, the
    report's B-2) putting the torque m^2 (K f) x f on the rotor, with f the case accelerometer's
    carried into world axes; and the rotor noise, a random torque about the case x, y axes."""

    def __init__(self, sim: Simulation, accel_adr: int, k_qs: np.ndarray | None) -> None:
        d, h = sim.data, sim.h
        self.k_qs = k_qs  # (3, 3) m/N, rotor axes; None: no quasi-static compliance
        self.m2 = sim.gyro.rotor.mass_kg**2
        self.xfrc_rotor = d.xfrc_applied[h.rotor_body]
        self.torque_w = self.xfrc_rotor[3:6]
        # views, made once: the case and rotor attitude (3, 3), the case accelerometer (3,)
        self.r_case, self.r_rotor = d.xmat[h.case_body].reshape(3, 3), d.xmat[h.rotor_body].reshape(3, 3)
        self.f_case = d.sensordata[accel_adr : accel_adr + 3]

    def apply(self, noise_x: float | None, noise_y: float = 0.0) -> None:
        """Set the rotor's applied torque (world axes); noise_x None: no rotor noise."""
        xfrc_rotor, k_qs = self.xfrc_rotor, self.k_qs
        if k_qs is not None:
            rr = self.r_rotor
            f_w = self.r_case @ self.f_case
            kf = rr @ (k_qs @ (rr.T @ f_w))
            m2 = self.m2
            xfrc_rotor[3] = m2 * (kf[1] * f_w[2] - kf[2] * f_w[1])
            xfrc_rotor[4] = m2 * (kf[2] * f_w[0] - kf[0] * f_w[2])
            xfrc_rotor[5] = m2 * (kf[0] * f_w[1] - kf[1] * f_w[0])
        if noise_x is not None:
            rc = self.r_case
            tq_w = rc[:, 0] * noise_x + rc[:, 1] * noise_y
            if k_qs is None:
                self.torque_w[:] = tq_w
            else:
                self.torque_w[:] += tq_w


class OutputSums:
    """Steps 3 and 5 summed over each output interval: the indicated increment (2,) and the true
    case rotation (3,), rad, into the drift statistics (after the settling) and the recording."""

    def __init__(self, sim: Simulation, accel_adr: int, dt_s: float, n_settle: int, record: bool) -> None:
        d = sim.data
        self.d, self.spin_dof = d, sim.h.spin_dof
        self.f_case = d.sensordata[accel_adr : accel_adr + 3]  # the case accelerometer (a view)
        self.dt_s = dt_s  # the output interval
        self.n_settle = n_settle
        self.stats = DriftStatistics()
        self.rec = Recording() if record else None
        self.ind = np.zeros(2)
        self.true = np.zeros(3)
        self.max_th2 = 0.0  # largest |theta|^2 seen

    def sample(self, k: int, ind: np.ndarray, true: np.ndarray, th_x: float, th_y: float, mx: float, my: float):
        """Close the output interval ending with period k; returns fresh (ind, true) sums."""
        if k >= self.n_settle:
            self.stats.add(self.dt_s, ind, true, self.f_case)
        rec = self.rec
        if rec is not None:
            dt_out, d = self.dt_s, self.d
            rec.time_s.append(d.time)
            rec.indicated_rate_rad_s.append(ind / dt_out)
            rec.true_rate_rad_s.append(true / dt_out)
            rec.tilt_rad.append((th_x, th_y))
            rec.torque_n_m.append((mx, my))
            rec.spin_rate_rad_s.append(d.qvel[self.spin_dof])
            rec.qpos.append(d.qpos.copy())
            rec.indicated_increment_rad.append(ind.copy())
            rec.true_increment_rad.append(true.copy())
            rec.specific_force_m_s2.append(self.f_case.copy())
        return np.zeros(2), np.zeros(3)


class Truth:
    """Step 5: the case rotation over each control period, log(R_k^T R_k+1) in case axes, from the
    simulated case attitude (its quaternion, read in place)."""

    def __init__(self, xquat_case: np.ndarray) -> None:
        self.q = xquat_case
        self.q_prev = xquat_case.copy()
        self.q_rel = np.zeros(4)
        self.q_conj = np.zeros(4)
        self.rot = np.zeros(3)

    def increment(self) -> np.ndarray:
        """The rotation (3,), rad, since the last call (the returned array is reused)."""
        mujoco.mju_negQuat(self.q_conj, self.q_prev)
        mujoco.mju_mulQuat(self.q_rel, self.q_conj, self.q)
        mujoco.mju_quat2Vel(self.rot, self.q_rel, 1.0)
        self.q_prev[:] = self.q
        return self.rot

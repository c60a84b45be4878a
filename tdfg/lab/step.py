"""Rate-table step: the captured gyro's response to a step of rate about an input axis.

Procedure (docs/lab.md, "Rate-table step"): the case is mounted with case x on the table's vertical
axis (as the rate-table test's first mount), held until the loop has settled, then the table steps
to a rate W; the step is a raised cosine of duration STEP_RISE_S, short against the loop's time
constants (the table's own acceleration limit). The indicated x rate, read every loop sample, is
normalised by its final value; rise time (10 to 90 %), overshoot (peak over final, less one) and
the 2 % settling time are read from it by linear interpolation between samples.

Closed form: the measured input (the driven case's rate, a mean over each loop sample: it lags
the commanded raised cosine by up to 4e-3 of the step, and the Earth's rate is on from the start)
through the sampled closed loop of the averaged rotor model, the plant
I th'' + D th' + H R th' + K th + lam R th = -M + H_c J W - I W' (docs/relations.md B, as
tdfg.loop._plant_matrices; the report's 3.2-8 in the time domain), integrated exactly between
samples for a forcing held over sub-intervals of a loop sample, the discrete controller and its
delay as the simulation applies them, and the indicated rate R M / H_c, read as the simulation's
(less its mean before the step). Its step response's metrics are the closed form of the measured
ones (a second-order estimate from the least damped closed-loop pole pair is no substitute: the
loop's zeros make the 25 Hz loop's overshoot 0.6 %, where the pair alone gives 19 %).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tdfg import loop as loop_mod
from tdfg import motion as mo
from tdfg import theory
from tdfg.gyro import Gyro
from tdfg.lab import station as st
from tdfg.lab.analysis import check_count
from tdfg.loop import LoopDesign

#: The table's step: a raised cosine of this duration, s (the 25 Hz loop's time constant is 8 ms; the
#: closed loop asks a motion to stay below 0.08 of its 5 kHz sampling: 1.25 ms at least).
STEP_RISE_S = 2e-3
#: The step's size as a fraction of the rate table's full scale: small, so that the response is the
#: linear one (the cross coupling H W theta grows with W^2).
STEP_SHARE = 0.05
#: Sub-intervals of a loop sample over which the closed form holds the forcing constant.
SUBSTEPS = 40
SETTLING_BAND = 0.02


@dataclass(frozen=True)
class RateStep(mo.Motion):
    """A rate step about case axis `axis`: 0 before start_s, rate_rad_s after start_s + rise_s,
    a raised cosine (1 - cos(pi tau / rise_s)) / 2 between."""

    rate_rad_s: float = 0.0
    axis: int = 0
    start_s: float = 0.0
    rise_s: float = STEP_RISE_S

    def _tau(self, t):
        return np.clip((np.atleast_1d(np.asarray(t, float)) - self.start_s) / self.rise_s, 0.0, 1.0)

    def angular_rate(self, t):
        out = np.zeros((np.size(t), 3))
        out[:, self.axis] = self.rate_rad_s * 0.5 * (1 - np.cos(math.pi * self._tau(t)))
        return out

    def angular_accel(self, t):
        tau = self._tau(t)
        inside = (tau > 0) & (tau < 1)
        out = np.zeros((np.size(t), 3))
        out[:, self.axis] = np.where(inside, self.rate_rad_s * 0.5 * math.pi / self.rise_s * np.sin(math.pi * tau), 0.0)
        return out

    def angle_rad(self, t):
        """(k,) the rotation about `axis` since t = 0, rad: the rate's integral, exact."""
        tau = self._tau(t)
        return self.rate_rad_s * (self.rise_s * tau / 2 - self.rise_s / (2 * math.pi) * np.sin(math.pi * tau)) + (
            self.rate_rad_s * np.clip(np.atleast_1d(np.asarray(t, float)) - self.start_s - self.rise_s, 0.0, None)
        )

    def max_frequency_rad_s(self):
        return math.pi / self.rise_s

    def describe(self):
        return f"rate step {self.rate_rad_s:.6g} rad/s about case {'xyz'[self.axis]} at {self.start_s:g} s"


def linear_response(
    gyro: Gyro, loop: LoopDesign, motion: mo.Motion, n_samples: int, correction: np.ndarray | None = None
) -> np.ndarray:
    """(n_samples, 2) the indicated rate R M / H_c over each loop sample of the averaged rotor model
    in the sampled closed loop, from rest, under the case rate of `motion` (its x, y components):
    the plant's state (th, th') propagated exactly over SUBSTEPS sub-intervals per sample with the
    forcing H_c J W - I W' at each sub-interval's middle held constant. `correction` (n_samples, 2),
    rad/s, is added to the case rate: a mean over each loop sample, interpolated linearly between
    the samples' middles (its slope the acceleration), zero before the first sample's middle."""
    n = gyro.spin_rate()
    i, h, hc, k, d, lam = loop_mod._plant_matrices(gyro, n)
    r2, j2 = loop_mod.R2, loop_mod.J2
    ac, bc = loop_mod.plant_state_space(gyro, n)
    t_s = loop.sample_period_s
    hsub = t_s / SUBSTEPS
    ad, bd = loop_mod.zoh(ac, bc, hsub)  # exact over one sub-interval
    # over a loop sample: x -> A^S x + sum_j A^(S-1-j) B f_j, with f_j = u_j - M (M held over the sample)
    powers = [np.eye(4)]
    for _ in range(SUBSTEPS):
        powers.append(ad @ powers[-1])
    a_sample = powers[SUBSTEPS]
    p_sub = np.stack([powers[SUBSTEPS - 1 - j] @ bd for j in range(SUBSTEPS)])  # (S, 4, 2)
    q_held = p_sub.sum(axis=0)
    dl = loop_mod.discretise(loop)
    ns = dl.nstate
    xs = np.zeros(ns + 2)
    delay = [np.zeros(2) for _ in range(loop.delay_samples)]
    x = np.zeros(4)
    out = np.zeros((n_samples, 2))
    t_all = (np.arange(n_samples)[:, None] * t_s + (np.arange(SUBSTEPS) + 0.5) * hsub).ravel()
    dw, dwd = _interpolated(correction, t_s, t_all)
    w = motion.angular_rate(t_all)[:, :2] + dw
    wd = motion.angular_accel(t_all)[:, :2] + dwd
    u = (hc * w @ j2.T - i * wd).reshape(n_samples, SUBSTEPS, 2)
    driven = np.einsum("jab,kjb->ka", p_sub, u)  # (n_samples, 4): the case rate's part of each sample
    for kk in range(n_samples):
        xs[ns:] = x[:2]
        nxt = dl.step @ xs
        xs[:ns] = nxt[:ns]
        if delay:
            delay.append(nxt[ns:])
            m = delay.pop(0)
        else:
            m = nxt[ns:]
        x = a_sample @ x + driven[kk] - q_held @ m
        out[kk] = r2 @ m / hc
    return out


def _interpolated(means: np.ndarray | None, t_s: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rate, its slope) at times t of a (k, 2) series of means over loop samples of period t_s:
    linear between the samples' middles, from zero one sample before the first middle (None: zeros)."""
    if means is None:
        return np.zeros((len(t), 2)), np.zeros((len(t), 2))
    mid = (np.arange(len(means)) + 0.5) * t_s
    k = np.clip(np.searchsorted(mid, t) - 1, -1, len(means) - 2)
    padded = np.vstack([np.zeros((1, 2)), means])  # index k + 1: the mean at mid[k], 0 before mid[0]
    lo_t = np.where(k >= 0, mid[np.maximum(k, 0)], mid[0] - t_s)
    lo, hi = padded[k + 1], padded[k + 2]
    slope = (hi - lo) / t_s
    return lo + slope * (t - lo_t)[:, None], slope


def metrics(t_s: np.ndarray, y: np.ndarray, start_s: float, step_rad_s: float) -> dict:
    """Rise time (10 to 90 %), overshoot and 2 % settling time (s from start_s) of a step response
    y normalised by the step step_rad_s, interpolated linearly between samples; `final` is the
    mean of its last tenth."""
    final = float(np.mean(y[-max(len(y) // 10, 1) :]))
    u = y / step_rad_s
    sel = t_s >= start_s
    t, u = t_s[sel] - start_s, u[sel]

    def crossing(level):
        k = int(np.argmax(u >= level))
        return float(t[k - 1] + (level - u[k - 1]) / (u[k] - u[k - 1]) * (t[k] - t[k - 1]))

    outside = np.nonzero(np.abs(u - 1) > SETTLING_BAND)[0]
    if len(outside) == 0 or outside[-1] + 1 >= len(u):
        settle = float("nan") if len(outside) else 0.0
    else:
        k = outside[-1]
        lvl = 1 + math.copysign(SETTLING_BAND, u[k] - 1)
        settle = float(t[k] + (lvl - u[k]) / (u[k + 1] - u[k]) * (t[k + 1] - t[k]))
    return {
        "final": final,
        "rise_s": crossing(0.9) - crossing(0.1),
        "overshoot": float(u.max() - 1.0),
        "settling_s": settle,
    }


def step_motion(gyro: Gyro, loop: LoopDesign, station: st.Station, rate_rad_s: float, start_s: float):
    """The held case with case x vertical (the Earth's rate constant over the run: it turns with the
    table by W t, 5e-3 rad over 0.1 s at 0.04 rad/s, a change of 4e-7 rad/s at most) plus the step."""
    pos = st.position("x on table", x="U", z="N")
    return st.held(station, pos) + RateStep(rate_rad_s, 0, start_s)


def run_step(
    gyro: Gyro, loop: LoopDesign, station: st.Station, rate_rad_s: float, settle_s: float, after_s: float
) -> dict:
    """Simulate the step (from rest at the station, settled for settle_s, then after_s after the
    step) and the closed form; returns both responses on the loop's samples and their metrics."""
    motion = step_motion(gyro, loop, station, rate_rad_s, settle_s)
    cl = station.closed_loop(gyro, loop, loop.sample_rate_hz)
    # a progress bar on a terminal: a slowly spun gyro's step runs for minutes (its loop's poles)
    res = cl.run(motion, settle_s + after_s, settle_s=0.0, record=True, progress=None)
    a = res.arrays()
    t_end = a["time_s"]
    ind = a["indicated_rate_rad_s"][:, 0]
    before = (t_end > 0.5 * settle_s) & (t_end <= settle_s + 1e-12)  # the baseline: before the step
    sim_y = ind - float(np.mean(ind[before]))
    t_start = t_end - loop.sample_period_s  # the sample's start: M[k] is computed at it
    # the closed form is driven by the case's measured rate (the driven case's, a mean over each
    # loop sample: the Earth's rate from the start, and the table's, which lags the commanded
    # raised cosine): the commanded step plus the difference; it is read as the simulation is,
    # less its mean over the same span before the step (the loop's onset under the Earth's rate)
    cmd = RateStep(rate_rad_s, 0, settle_s)
    rest = a["true_rate_rad_s"][:, :2].copy()
    rest[:, 0] -= (cmd.angle_rad(t_end) - cmd.angle_rad(t_start)) / loop.sample_period_s
    lin = linear_response(gyro, loop, cmd, len(t_end), rest)[:, 0]
    lin -= np.mean(lin[before])
    lag = rest - np.mean(rest[before], axis=0)
    return {
        "time_s": t_start,
        "simulated": sim_y,
        "closed_form": lin,
        "simulated_metrics": metrics(t_start, sim_y, settle_s, rate_rad_s),
        "closed_form_metrics": metrics(t_start, lin, settle_s, rate_rad_s),
        "step_rad_s": rate_rad_s,
        "start_s": settle_s,
        "table_lag_max": float(np.max(np.abs(lag[:, 0]))) / abs(rate_rad_s),
        "closed_form_input_rad_s": rest,
        "scale_factor_n_m_s": theory.scale_factor_n_m_s(gyro),
        "faults": res.faults(),
    }


TEST = "rate step"
#: Seconds read after the step: 12 time constants of the slowest closed-loop pole at least.
AFTER_TIME_CONSTANTS = 12.0
#: The time step's effect on the step's metrics against the closed form driven by the measured
#: case rate, per second of time step: at 2e-5 s the rise time read -0.593, -0.488, -0.658 us, the
#: overshoot -1.47e-6, -1.17e-6, -2.20e-6 and the 2 % settling time -0.28, -0.22, -0.24 us on the
#: preset, lab_c and lab_b (docs/lab_gyros; 25 Hz loop, a step of 0.05 of full scale), at 1e-5 s
#: 4 to 6 times less (rise -0.122, -0.096, -0.125 us). Each is the mean of the differences at
#: 2e-5 s over that step plus three standard deviations (n - 1) over the three gyros: a bound
#: c x dt holds below 2e-5 s (docs/lab.md, "Rate-table step").
RISE_TIMESTEP_S_PER_S = 0.0419
OVERSHOOT_TIMESTEP_PER_S = 0.1596
SETTLING_TIMESTEP_S_PER_S = 0.0169


def tolerances(out: dict, timestep_s: float) -> dict:
    """The agreement asked of a step's rise time (s), overshoot, settling time (s) and final value
    (of the step): each the time step's measured effect (RISE_TIMESTEP_S_PER_S ... x dt); the
    settling time also the time the closed form's response takes to move by the overshoot's
    tolerance where it leaves the 2 % band (the settling time is the band's last crossing, and
    moves by dy / |dy/dt|); the final value the closed form's own distance from the step, the
    slowest pole's tail in the last tenth (the same pole in both), plus e^-AFTER_TIME_CONSTANTS,
    that tail's bound for a unit residue (it is the same at 2e-5 and 1e-5 s: no time-step term)."""
    t, y = np.asarray(out["time_s"]), np.asarray(out["closed_form"]) / out["step_rad_s"]
    lm = out["closed_form_metrics"]
    overshoot = OVERSHOOT_TIMESTEP_PER_S * timestep_s
    settling = SETTLING_TIMESTEP_S_PER_S * timestep_s
    if math.isfinite(lm["settling_s"]):
        k = int(np.clip(np.searchsorted(t, out["start_s"] + lm["settling_s"]), 1, len(t) - 1))
        slope = abs(y[k] - y[k - 1]) / (t[k] - t[k - 1])
        settling += overshoot / slope if slope > 0 else 0.0
    return {
        "rise_s": RISE_TIMESTEP_S_PER_S * timestep_s,
        "overshoot": overshoot,
        "settling_s": settling,
        "final": abs(1.0 - lm["final"] / out["step_rad_s"]) + math.exp(-AFTER_TIME_CONSTANTS),
    }


def _signs(quick: bool) -> tuple[float, ...]:
    return (1.0,) if quick else (1.0, -1.0)


def tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, quick: bool) -> list:
    from tdfg import runner
    from tdfg.lab import ratetable

    w = STEP_SHARE * ratetable.full_scale_rad_s(gyro, loop)
    settle = st.settle_time_s(gyro, loop)
    after = st.settle_time_s(gyro, loop, AFTER_TIME_CONSTANTS)
    return [
        runner.task(
            run_step,
            cost=settle + after,
            gyro=gyro,
            loop=loop,
            station=station,
            rate_rad_s=sign * w,
            settle_s=settle,
            after_s=after,
        )
        for sign in _signs(quick)
    ]


def analyse(gyro: Gyro, loop: LoopDesign, station: st.Station, results: list, quick: bool):
    """Rise time, overshoot, settling time and final value of each step against the closed form.

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station (latitude, gravity, time step, window) the runs were made at
    results : list
        one dict of :func:`run_step` per task of :func:`tasks` (the same `quick`), in its order
    quick : bool
        the quick form: one step (positive) instead of one each way

    Returns
    -------
    coefficients : list of Coefficient
        per step, rise time (s), overshoot and final value (ratios) and settling time (s) against
        the sampled closed loop of the averaged rotor model, with their tolerances
    details : dict
        what the sheet's details keep of the runs (JSON-ready)

    Raises
    ------
    LabError
        the results are not one per task
    """
    from tdfg.lab.sheet import Coefficient

    check_count(TEST, len(_signs(quick)), results)
    coefs = []
    for sign, out in zip(_signs(quick), results):
        sm, lm = out["simulated_metrics"], out["closed_form_metrics"]
        tag = "+" if sign > 0 else "-"
        tols = tolerances(out, station.timestep_s)
        rows = [
            ("rise time 10-90 %", "t_r", "s", sm["rise_s"], lm["rise_s"], tols["rise_s"]),
            ("overshoot", "OS", "ratio", sm["overshoot"], lm["overshoot"], tols["overshoot"]),
            ("2 % settling time", "t_s", "s", sm["settling_s"], lm["settling_s"], tols["settling_s"]),
            (
                "final value / step",
                "y_f",
                "ratio",
                sm["final"] / out["step_rad_s"],
                lm["final"] / out["step_rad_s"],
                tols["final"],
            ),
        ]
        for quantity, symbol, kind, value, pred, tol in rows:
            coefs.append(
                Coefficient(
                    TEST,
                    f"{quantity}, step {tag}{abs(out['step_rad_s']):.3g} rad/s about x",
                    f"{symbol}[{tag}x]",
                    kind,
                    float(value),
                    0.0,
                    float(pred),
                    float(tol),
                    "closed form: the sampled closed loop of the averaged rotor model driven by the measured "
                    "case rate (docs/lab.md)",
                )
            )
    return coefs, {"steps": [{k: v for k, v in r.items() if "metrics" in k or k == "step_rad_s"} for r in results]}

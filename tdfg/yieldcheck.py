"""The fast path against the multibody: builds of a population read on the lab's dividing head.

Each chosen build (tdfg.tolerance.build) is held in dividing-head positions at the lab's station
(tdfg.lab.station.read through the runner: ``--jobs``, ``--cluster ray``) and its measured drift,
indicated - true rate over the window, is set beside the fast path's (docs/yield.md, Y-7):

    drift = R M / H_c - W,   (K 1 + lam R + D F0) theta = H_c J W + T,   M = F0 theta,
    T = H_c (-d_y, d_x),   d = D_g f + D_g2 f_z (f_x, f_y),   D = 1 + (a/2) diag(sign M),

F0 the settled loop's gain (tdfg.yieldstudy.dc_loop: the detuned spring K passes part of the held
torque to the other axis, K / kd), D the asymmetric torquer acting (1 +- a/2) on the command of
each sign, a the build's asymmetry, on the sum of the held torques: the Earth rate's and the g
torque's (docs/yield.md, Y-7a), W the Earth's rate of the position,
H_c the build's own scale factor (as the closed loop reads it), D_g and D_g2 the build's g and g^2
coefficients (the tuned rotor's drift d from the torque T), f the specific force in case axes.
The agreement asked of each reading is three of its standard errors plus the size of each
mechanism of the full error model (tdfg.errormodel, the lab's MECHANISMS) that the fast path leaves
out (the second-order terms in the Earth's rate), computed per reading, mechanism by mechanism
(never from the fast path itself).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tdfg import errormodel
from tdfg import loop as loop_mod
from tdfg import runner as runner_mod
from tdfg import tolerance as tol
from tdfg import yieldstudy as ys
from tdfg.gyro import Gyro
from tdfg.lab import analysis, multiposition
from tdfg.lab import station as st
from tdfg.loop import LoopDesign

#: The error model's mechanisms the fast path holds (the rest are its omissions, bounded per reading).
FAST = ("detuning", "mass_unbalance", "compliance", "torquer_asymmetry")
#: The dividing-head positions of the check: each input axis up and down (f along +-x, +-y).
POSITIONS = ("+x up", "-x up", "+y up", "-y up")


@dataclass
class CheckRow:
    sample: int
    position: str
    measured_rad_s: np.ndarray  # (2,)
    fast_rad_s: np.ndarray
    full_rad_s: np.ndarray
    std_error_rad_s: np.ndarray
    allowed_rad_s: np.ndarray

    def agrees(self) -> bool:
        return bool(np.all(np.abs(self.measured_rad_s - self.fast_rad_s) <= self.allowed_rad_s))

    def to_dict(self) -> dict[str, Any]:
        return {
            "sample": self.sample,
            "position": self.position,
            "measured_rad_s": self.measured_rad_s.tolist(),
            "fast_rad_s": self.fast_rad_s.tolist(),
            "full_error_model_rad_s": self.full_rad_s.tolist(),
            "std_error_rad_s": self.std_error_rad_s.tolist(),
            "allowed_rad_s": self.allowed_rad_s.tolist(),
            "agrees": self.agrees(),
        }


def fast_drift(
    gyro: Gyro, loop: LoopDesign, pop: tol.Population, i: int, true_rate_rad_s: np.ndarray, force_m_s2: np.ndarray
) -> np.ndarray:
    """(2,) the fast path's drift of build i under a constant case rate and specific force (module docstring)."""
    one = tol.Population(pop.tolerances, {k: v[i : i + 1] for k, v in pop.values.items()}, pop.seed, pop.sampling)
    c = ys.coefficients(gyro, loop, one)
    hc, spring = ys.build_dynamics(gyro, one)
    f0, stiff = (m[0] for m in ys.dc_loop(gyro, loop, one, spring))
    w = np.asarray(true_rate_rad_s, float)[:2]
    fv = np.asarray(force_m_s2, float)
    # the g and g^2 drifts of a tuned rotor, d = (-e_y, e_x) / H_c, are the torque -e on the rotor
    d = c["g_drift_rad_s_per_m_s2"][0] * fv[:2] + c["g2_drift_rad_s_per_m2_s4"][0] * fv[2] * fv[:2]
    need = hc[0] * loop_mod.J2 @ w + hc[0] * np.array([-d[1], d[0]])  # what the loop holds
    # the asymmetric torquer acts (1 +- a/2) on the command M of each sign: (K + lam R + D F0) theta
    # = need, M = F0 theta, D = 1 + (a/2) sign(M) (docs/yield.md, Y-7a)
    m = f0 @ np.linalg.solve(stiff + f0, need)
    half = c["asymmetry_ratio"][0] / 2 * np.sign(m)
    m = f0 @ np.linalg.solve(stiff + (1.0 + half)[:, None] * f0, need)
    return loop_mod.R2 @ m / hc[0] - w  # read with the build's own H_c


def multibody_check(
    gyro: Gyro,
    loop: LoopDesign,
    pop: tol.Population,
    indices,
    station: st.Station,
    runner: runner_mod.Runner | None = None,
    positions: tuple[str, ...] = POSITIONS,
    hold: tuple[str, ...] = (),
) -> list[CheckRow]:
    """Read builds `indices` of `pop` in `positions` (multiposition's short set) and compare (module docstring).

    Parameters
    ----------
    gyro : Gyro
        The design.
    loop : LoopDesign
        The design's loop.
    pop : Population
        The population.
    indices : sequence of int
        The builds to read (valid ones: tdfg.tolerance.screen).
    station : Station
        The lab's station (window, time step, gravity).
    runner : Runner or None, optional
        Where the runs go (None: in this process).
    positions : tuple of str, optional
        Names of tdfg.lab.multiposition.positions("short").
    hold : tuple of str, optional
        Tolerances held at the design's value in the builds read (none by default).

    Returns
    -------
    list of CheckRow
        One per build and position.
    """
    pop = tol.Population(
        pop.tolerances,
        {k: (np.zeros_like(v) if k in hold else v) for k, v in pop.values.items()},
        pop.seed,
        pop.sampling,
    )
    known = {p.name: p for p in multiposition.positions("short")}
    pos = [known[p] for p in positions]
    jobs, meta = [], []
    for i in indices:
        g, lp = tol.build(gyro, loop, pop.row(int(i)))
        for p in pos:
            jobs.append(st.read_task(g, lp, station, st.held(station, p)))
            meta.append((int(i), p, g, lp))
    readings = runner_mod.run(jobs, runner, label="yield multibody")
    rows = []
    for (i, p, g, lp), rd in zip(meta, readings):
        measured = rd.indicated_rate_rad_s - rd.true_rate_rad_s[:2]
        fast = fast_drift(gyro, loop, pop, i, rd.true_rate_rad_s, rd.specific_force_m_s2)
        grav = tuple(-p.specific_force_case(station))
        terms = errormodel.error_terms(
            g,
            lp,
            st.held(station, p),
            gravity_m_s2=grav,
            only=analysis.MECHANISMS,
            compliance_model=station.compliance_model,
        )
        full = sum((t.drift_rad_s for t in terms.values()), start=np.zeros(2))
        left_out = sum((np.abs(t.drift_rad_s) for n, t in terms.items() if n not in FAST), start=np.zeros(2))
        allowed = 3 * rd.std_error_rad_s + left_out
        rows.append(CheckRow(i, p.name, measured, fast, full, rd.std_error_rad_s, allowed))
    return rows

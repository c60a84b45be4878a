"""The fast path of a population: spec-sheet coefficients and system drift per build, vectorised.

Coefficients (docs/yield.md, Y-1 ... Y-6), each an array over the samples, SI:

* ``g_drift_rad_s_per_m_s2``: the g-sensitive drift D_x(x) = -m dz / H_c of the multi-position test
  (the report's 4.2-3; tdfg.lab.multiposition.explicit per unit of specific force);
* ``g2_drift_rad_s_per_m2_s4``: the anisoelastic drift D_x(xz) = m^2 (K_a - K_r) / H_c, the
  spin-averaged compliance (4.2-9);
* ``scale_factor_error_ratio`` and ``cross_axis_rad``: the settled response to a constant rate,
  G(0) = R F(0) (K 1 + lam R + F(0))^-1 H_c J / H_c,design (tdfg.loop.closed_loop_response at
  s = 0, read with the design's scale factor): G_xx - 1, and G_xy plus the input axes' turn;
* ``asymmetry_ratio``: the torquer's (SF+ - SF-)/SF, which the rate table reads as 2 q / S;
* ``tuned_speed_rad_s`` sqrt(k / J) (2.2-7), ``detuning_ratio`` (w_t - N) / N and
  ``nutation_hz`` (H + sqrt(H^2 + 4 I K)) / (4 pi I).

The system drift in an environment (``system_drift_rad_s``: tdfg.trade's total T-2 of the report's
two-gyro system, both gyros the same build) comes from SystemModel: each mechanism's rows of
tdfg.sepp at the design, exactly proportional to the build's m dz (mass unbalance and its
pseudo-coning), torquer asymmetry and K_a - K_r (compliance), and a second-order expansion in the
parameters that change the dynamics (stiffness, gimbal inertia mismatch, loop gain) from central
differences of the full prediction. The torquer-asymmetry row also depends on m dz, its <|M|>
holding the pendulous torque (docs/yield.md, Y-7a): its prediction in gravity is expanded to second
order in m dz, and the rest row it is taken less (tdfg.trade.asymmetry_at_rest, exactly
proportional to |m dz|) scaled. ``exact_system_drift`` runs tdfg.sepp per sample to check it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel, sepp, theory, trade
from tdfg import loop as loop_mod
from tdfg import tolerance as tol
from tdfg.errors import TdfgValueError
from tdfg.gyro import Gyro


class YieldError(TdfgValueError):
    """An invalid yield study: the message names the argument or key."""


COEFFICIENTS = (
    "g_drift_rad_s_per_m_s2",
    "g2_drift_rad_s_per_m2_s4",
    "scale_factor_error_ratio",
    "asymmetry_ratio",
    "cross_axis_rad",
    "tuned_speed_rad_s",
    "detuning_ratio",
    "nutation_hz",
)
#: The parameters that change the rotor's dynamics (expanded to second order in SystemModel).
DYNAMIC = ("stiffness_error_ratio", "gimbal_inertia_mismatch_kg_m2", "loop_gain_error_ratio")
#: Rows of tdfg.trade.mechanisms exactly proportional to one factor of the build (the asymmetry
#: row times its m dz expansion: SystemModel.held_grad).
FACTOR_ROWS = {
    "mass_unbalance": "mdz",
    "pseudo_coning_mass_unbalance": "mdz",
    "torquer_asymmetry": "asymmetry",
    "compliance": "anisoelasticity",
}


def _anisoelasticity(gyro: Gyro, pop: tol.Population) -> np.ndarray:
    """K_a - K_r of the spin-averaged compliance (m/N) per sample."""
    k = gyro.rotor.compliance_matrix()
    base = 0.0
    if k is not None:
        kc = errormodel.spin_averaged(k)
        base = kc[2, 2] - 0.5 * (kc[0, 0] + kc[1, 1])
    return base + pop.value("axial_compliance_m_per_n") - pop.value("radial_compliance_m_per_n")


def factors(gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population) -> dict[str, np.ndarray]:
    """The build's m dz (kg m), torquer asymmetry and K_a - K_r (m/N) per sample."""
    r = gyro.rotor
    return {
        "mdz": r.mass_kg * (r.com_offset_m + pop.value("com_offset_m")),
        "asymmetry": loop.scale_factor_asymmetry + pop.value("torquer_asymmetry_ratio"),
        "anisoelasticity": _anisoelasticity(gyro, pop),
    }


def coefficients(gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population) -> dict[str, np.ndarray]:
    """The spec-sheet coefficients of every sample (module docstring), SI, vectorised.

    Parameters
    ----------
    gyro : Gyro
        The design.
    loop : LoopDesign
        The design's loop.
    pop : Population
        The builds (tdfg.tolerance.sample).

    Returns
    -------
    dict of str to ndarray
        COEFFICIENTS, each (n,).
    """
    r, g, f = gyro.rotor, gyro.gimbal, gyro.flexure
    n_spin, cnt = gyro.motor.spin_rate_rad_s, g.count
    a_g = g.inner_axis_inertia_kg_m2 + pop.value("gimbal_inertia_mismatch_kg_m2") / 2
    hc, spring = build_dynamics(gyro, pop)  # theory.scale_factor_n_m_s, spring_rate_n_m_per_rad
    h = (r.polar_inertia_kg_m2 + cnt * a_g) * n_spin  # theory.angular_momentum_n_m_s
    inertia = r.transverse_inertia_kg_m2 + cnt * a_g / 2  # theory.transverse_inertia_kg_m2
    j = theory.tuning_inertia_kg_m2(gyro)  # A_g + B_g is kept by the mismatch
    k_design = cnt * (f.inner_stiffness_n_m_per_rad + f.outer_stiffness_n_m_per_rad) / 2
    k_mean = k_design * (1.0 + pop.value("stiffness_error_ratio"))
    fac = factors(gyro, loop, pop)
    out = {
        "g_drift_rad_s_per_m_s2": -fac["mdz"] / hc,
        "g2_drift_rad_s_per_m2_s4": r.mass_kg**2 * fac["anisoelasticity"] / hc,
        "asymmetry_ratio": fac["asymmetry"],
        "tuned_speed_rad_s": np.sqrt(k_mean / j),
        "nutation_hz": (h + np.sqrt(np.maximum(h * h + 4 * inertia * spring, 0.0))) / (4 * math.pi * inertia),
    }
    out["detuning_ratio"] = out["tuned_speed_rad_s"] / n_spin - 1.0
    g0 = dc_response(gyro, loop, pop, hc, spring)
    out["scale_factor_error_ratio"] = g0[:, 0, 0] - 1.0
    out["cross_axis_rad"] = g0[:, 0, 1] + np.sin(pop.value("input_axis_misalignment_rad"))
    return {k: np.asarray(out[k], float) for k in COEFFICIENTS}


def dc_loop(
    gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population, spring: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """((n, 2, 2) F(0), (n, 2, 2) K 1 + lam R): the discrete loop's DC gain with the build's gain
    error, and the rotor's static stiffness (tdfg.loop._plant_matrices at s = 0)."""
    f = gyro.flexure
    ds = gyro.gimbal.count * (f.inner_damping_n_m_s_per_rad + f.outer_damping_n_m_s_per_rad) / 2
    lam = np.full(pop.size, ds * gyro.motor.spin_rate_rad_s)
    f0 = np.real(loop_mod.discretise(loop).transfer(1.0 + 0j))  # the discrete loop's DC gain
    f0 = (1.0 + pop.value("loop_gain_error_ratio"))[:, None, None] * f0
    return f0, spring[:, None, None] * np.eye(2) + lam[:, None, None] * loop_mod.R2


def dc_transfer(gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population, spring: np.ndarray) -> np.ndarray:
    """(n, 2, 2) P0 = R F(0) (K 1 + lam R + F(0))^-1: the settled torque reading per unit constant
    torque on the rotor (tdfg.loop._plant_matrices at s = 0; the indicated rate is P0 (H_c J W + T) / H_c)."""
    f0, a = dc_loop(gyro, loop, pop, spring)
    return loop_mod.R2 @ f0 @ np.linalg.inv(a + f0)


def dc_response(
    gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population, hc: np.ndarray, spring: np.ndarray
) -> np.ndarray:
    """(n, 2, 2) indicated per true constant case rate, read with the design's H_c (module docstring)."""
    p0 = dc_transfer(gyro, loop, pop, spring)
    return p0 @ (hc[:, None, None] * loop_mod.J2) / theory.scale_factor_n_m_s(gyro)


def build_dynamics(gyro: Gyro, pop: tol.Population) -> tuple[np.ndarray, np.ndarray]:
    """(H_c (n,) N m s, K (n,) N m/rad) of every build at the design's spin rate (theory's
    scale_factor_n_m_s and spring_rate_n_m_per_rad, vectorised)."""
    r, g, f = gyro.rotor, gyro.gimbal, gyro.flexure
    n_spin = gyro.motor.spin_rate_rad_s
    x = pop.value("gimbal_inertia_mismatch_kg_m2")
    a_g, b_g = g.inner_axis_inertia_kg_m2 + x / 2, g.outer_axis_inertia_kg_m2 - x / 2
    hc = (r.polar_inertia_kg_m2 + g.count * (a_g - b_g + g.polar_inertia_kg_m2) / 2) * n_spin
    j = g.count * (a_g + b_g - g.polar_inertia_kg_m2) / 2
    k_design = g.count * (f.inner_stiffness_n_m_per_rad + f.outer_stiffness_n_m_per_rad) / 2
    return hc, k_design * (1.0 + pop.value("stiffness_error_ratio")) - j * n_spin**2


# --------------------------------------------------------------------------- system drift


def _rows(gyro: Gyro, loop: loop_mod.LoopDesign, spectrum: env_mod.Spectrum) -> dict[str, np.ndarray]:
    return trade.mechanisms(sepp.default_system(gyro, loop), spectrum)


def totals(rows: dict[str, np.ndarray]) -> np.ndarray:
    """tdfg.trade.total over samples: rows name -> (n, 3) rad/s; (n,) rad/s."""
    det = sum((v for k, v in rows.items() if k != trade.ASYMMETRY), start=np.zeros(1))
    axes = np.abs(det) + np.abs(rows.get(trade.ASYMMETRY, 0.0))
    return np.sqrt(np.sum(axes**2, axis=-1))


@dataclass
class SystemModel:
    """Each mechanism's system rows (rad/s per vehicle axis) as a function of the build (module
    docstring): rows(q, factors) = (factor / factor_ref) (R0 + sum_j g_j q_j + c_j q_j^2 / 2)."""

    reference: dict[str, float]  # the factors (m dz, asymmetry, K_a - K_r) the rows were taken at
    r0: dict[str, np.ndarray]  # (3,) per mechanism at the design's dynamics
    grad: dict[str, dict[str, np.ndarray]]  # parameter -> mechanism -> (3,)
    curv: dict[str, dict[str, np.ndarray]]
    steps: dict[str, float]
    evaluations: int
    # the torquer-asymmetry row's dependence on m dz (its <|M|> holds the mass unbalance's torque,
    # docs/yield.md, Y-7a): (3,) gradient and curvature per kg m about the reference m dz, or None
    held_grad: np.ndarray | None = None
    held_curv: np.ndarray | None = None
    rest_per_mdz: np.ndarray | None = None  # (3,) the asymmetry's rest row per kg m of |m dz| (trade.asymmetry_at_rest)

    def rows(self, pop: tol.Population, fac: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Every mechanism's rows (n, 3) for the population (fac: factors())."""
        out = {}
        for mech, r0 in self.r0.items():
            r = np.broadcast_to(r0, (pop.size, 3)).copy()
            for p in self.grad:
                q = pop.value(p)[:, None]
                r += self.grad[p][mech] * q + 0.5 * self.curv[p][mech] * q * q
            if mech == trade.ASYMMETRY and self.held_grad is not None and self.held_curv is not None:
                q = (fac["mdz"] - self.reference["mdz"])[:, None]
                r += self.held_grad * q + 0.5 * self.held_curv * q * q
                if self.rest_per_mdz is not None:
                    r -= self.rest_per_mdz * (np.abs(fac["mdz"]) - abs(self.reference["mdz"]))[:, None]
            key = FACTOR_ROWS.get(mech)
            if key is not None:
                ref = self.reference[key]
                r *= (fac[key] / ref)[:, None] if ref != 0.0 else 0.0
            out[mech] = r
        return out

    def system_drift(self, gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population) -> np.ndarray:
        """(n,) the total system drift (trade's T-2), rad/s."""
        return totals(self.rows(pop, factors(gyro, loop, pop)))


def _reference_deviations(tolerances: tol.ToleranceSet) -> dict[str, float]:
    """The factor deviations the rows are taken at: mean + std of each factor's tolerance (exactly
    linear rows: any non-zero value serves)."""
    out: dict[str, float] = {}
    for name in ("com_offset_m", "torquer_asymmetry_ratio", "axial_compliance_m_per_n"):
        if name in tolerances.names:
            t = tolerances[name]
            out[name] = abs(t.mean) + t.std
    if "radial_compliance_m_per_n" in tolerances.names:
        t = tolerances["radial_compliance_m_per_n"]
        out["radial_compliance_m_per_n"] = abs(t.mean) + t.std
        out.setdefault("axial_compliance_m_per_n", 0.0)
        out["axial_compliance_m_per_n"] += 2 * out["radial_compliance_m_per_n"]
    return out


def system_model(
    gyro: Gyro, loop: loop_mod.LoopDesign, tolerances: tol.ToleranceSet, spectrum: env_mod.Spectrum
) -> SystemModel:
    """Build the SystemModel of a design and tolerance set in an environment's spectrum: 1 + 2 x
    (dynamic parameters given) full predictions (tdfg.sepp), central differences at +-3 (|mean| +
    std), halved (up to six times) where a build there is refused; 2 more for the asymmetry row's
    m dz where the offset is a tolerance.

    Parameters
    ----------
    gyro : Gyro
        The design.
    loop : LoopDesign
        The design's loop.
    tolerances : ToleranceSet
        The build's tolerances (which parameters vary, and by how much).
    spectrum : Spectrum
        The environment's spectrum (Environment.spectrum()).

    Returns
    -------
    SystemModel

    Raises
    ------
    YieldError
        Where the design with the reference factors is not a valid, stable build.
    """
    ref = _reference_deviations(tolerances)
    probe = tol.Population(tolerances, {k: np.array([v]) for k, v in ref.items()} or {"x": np.zeros(1)}, 0, "")

    def at(extra: dict[str, float]) -> dict[str, np.ndarray]:
        try:
            g, lp = tol.build(gyro, loop, {**ref, **extra})
            loop_mod.check_stability(g, lp)
        except (tol.GyroError, loop_mod.LoopError) as exc:
            raise YieldError(f"the design at {extra or 'its reference factors'} is not a valid build: {exc}") from None
        return _rows(g, lp, spectrum)

    fac = factors(gyro, loop, probe)
    reference = {k: float(v[0]) for k, v in fac.items()}
    r0 = at({})
    grad: dict[str, dict[str, np.ndarray]] = {}
    curv: dict[str, dict[str, np.ndarray]] = {}
    steps = {}
    for p in DYNAMIC:
        if p not in tolerances.names:
            continue
        t = tolerances[p]
        step = 3.0 * (abs(t.mean) + t.std)
        for _ in range(6):  # a step beyond what builds (a loop gain of zero) is halved
            try:
                hi, lo = at({p: step}), at({p: -step})
                break
            except YieldError:
                step /= 2
        else:
            hi, lo = at({p: step}), at({p: -step})
        grad[p] = {m: (hi[m] - lo[m]) / (2 * step) for m in r0}
        curv[p] = {m: (hi[m] + lo[m] - 2 * r0[m]) / step**2 for m in r0}
        steps[p] = step
    model = SystemModel(reference, r0, grad, curv, steps, 1 + 2 * len(steps))
    if "com_offset_m" in tolerances.names and trade.ASYMMETRY in r0:  # the asymmetry row's m dz
        t = tolerances["com_offset_m"]
        step = 3.0 * (abs(t.mean) + t.std)
        dz = ref.get("com_offset_m", 0.0)
        a_hi, a_lo = (at({"com_offset_m": dz + sgn * step})[trade.ASYMMETRY] for sgn in (1.0, -1.0))
        dq, mdz = gyro.rotor.mass_kg * step, reference["mdz"]
        # the row is the prediction in gravity less the rest row (a/2) |mu| / H_c, mu = m dz g held:
        # exactly proportional to |m dz| (taken per unit at the larger of m dz and m dz + dq); the
        # first is smooth in m dz and expanded
        at_dz = dz if abs(mdz) >= abs(mdz + dq) else dz + step
        system = sepp.default_system(*tol.build(gyro, loop, {**ref, "com_offset_m": at_dz}))
        rest = trade.asymmetry_at_rest(system, spectrum) if trade.holds_static_torque(system) else np.zeros(3)
        model.rest_per_mdz = rest / max(abs(mdz), abs(mdz + dq))
        g0, g_hi, g_lo = (
            r + model.rest_per_mdz * abs(q) for r, q in ((r0[trade.ASYMMETRY], mdz), (a_hi, mdz + dq), (a_lo, mdz - dq))
        )
        model.held_grad = (g_hi - g_lo) / (2 * dq)
        model.held_curv = (g_hi + g_lo - 2 * g0) / dq**2
        model.evaluations += 2
    return model


def exact_system_drift(
    gyro: Gyro, loop: loop_mod.LoopDesign, pop: tol.Population, indices, spectrum: env_mod.Spectrum
) -> np.ndarray:
    """The total system drift (rad/s) of the samples `indices`, each through the full prediction."""
    out = []
    for i in indices:
        g, lp = tol.build(gyro, loop, pop.row(int(i)))
        out.append(float(totals(_rows(g, lp, spectrum))))
    return np.asarray(out)


def implied_limits(
    gyro: Gyro, loop: loop_mod.LoopDesign, spectrum: env_mod.Spectrum, threshold_rad_s: float
) -> dict[str, float]:
    """The largest build deviations whose sensor-level rows (tdfg.trade.mechanisms, motion-induced,
    every vehicle axis) stay below `threshold_rad_s`: |m dz| from the mass-unbalance row and
    |K_a - K_r| from the compliance row, each exactly linear in it (docs/yield.md, Y-11).

    Returns
    -------
    dict
        ``com_offset_m`` (m) and ``anisoelasticity_m_per_n`` (m/N), with the rows per unit
        (``mass_unbalance_per_m``, ``compliance_per_m_per_n``, rad/s per unit, largest axis).
    """
    dz, c = 1e-6, 1e-9
    g1 = gyro.replace(rotor={"com_offset_m": dz})
    g2 = gyro.replace(rotor={"compliance_m_per_n": (c, c, 2 * c)})
    mu = float(np.max(np.abs(_rows(g1, loop, spectrum)["mass_unbalance"]))) / dz
    co = float(np.max(np.abs(_rows(g2, loop, spectrum)["compliance"]))) / c
    return {
        "com_offset_m": threshold_rad_s / mu,
        "anisoelasticity_m_per_n": threshold_rad_s / co,
        "mass_unbalance_per_m": mu,
        "compliance_per_m_per_n": co,
    }

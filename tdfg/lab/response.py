"""Frequency response and bandwidth of the captured gyro, and the tuned-speed test with the spring
rate against speed.

Frequency response (docs/lab.md): the case on an angular vibrator, a rate sinusoid about case x at
each test frequency, the gyro held spin axis up at the station. The gain and phase of the x output
against the true case rate (the phasor of each at the vibration frequency, least squares over the
measured window, as the bandwidth scenario reads them) against the sampled closed loop, exact for
the sampled-data loop (tdfg.loop.sampled_increment_response: the report's 3.2-8 with the held
torque's images), each within three standard errors of its phasors' fits plus the time step's
measured effect; the bandwidth is where the gain crosses
1/sqrt 2, interpolated in the measured gains and found by root search in the closed form.

Tuned speed (tdfg.tuning): the free precession of the released rotor at five spin speeds about the
analytic tuned speed; the spring rate at each speed is K = -p H (p the precession rate), against the
exact linear model's (tdfg.theory.precession_mode).
"""

from __future__ import annotations

import math

import numpy as np

from tdfg import loop as loop_mod
from tdfg import loopfamily, measure, theory, tuning
from tdfg import runner as runner_mod
from tdfg.gyro import Gyro
from tdfg.lab import station as st
from tdfg.lab.analysis import check_count
from tdfg.lab.sheet import Coefficient
from tdfg.loop import LoopDesign
from tdfg.model import ModelOptions
from tdfg.motion import AngularSine

TEST_RESPONSE = "frequency response"
TEST_TUNING = "tuned speed"
#: Test frequencies as fractions of the loop's nominal bandwidth (its sample rate bounds them).
FRACTIONS = (0.2, 0.5, 0.8, 1.0, 1.2, 1.6, 2.4)
QUICK_FRACTIONS = (0.5, 1.0, 1.6)
#: Rate amplitude, rad/s: a deflection of about W/w_b, well inside the linear range.
AMPLITUDE_RAD_S = 0.02
OUTPUT_RATE_HZ = 5000.0


def phasor_fit(t: np.ndarray, y: np.ndarray, w_rad_s: float) -> tuple[complex, float, float]:
    """The phasor c of y(t) = Re(c exp(i w t)) + constant + residual (as tdfg.measure.phasor) with
    the standard errors of its modulus and of its argument (rad) from the fit's residual: the
    covariance s^2 (B^T B)^-1 of (a, b) (y = a cos wt + b sin wt + c0, c = a - i b, s^2 the residual's
    variance over n - 3 degrees of freedom) carried along c's radial and tangential directions
    (docs/lab.md, "Frequency response").

    Parameters
    ----------
    t : (n,) ndarray of float
        the sample times, s
    y : (n,) ndarray of float
        the signal
    w_rad_s : float
        the line's frequency, rad/s

    Returns
    -------
    phasor : complex
        the line's complex amplitude
    modulus_std_error : float
        the standard error of its modulus (y's unit)
    argument_std_error_rad : float
        the standard error of its argument, rad (infinite for a zero phasor)
    """
    basis = np.stack([np.cos(w_rad_s * t), np.sin(w_rad_s * t), np.ones_like(t)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
    resid = y - basis @ coef
    cov = float(resid @ resid) / max(len(t) - 3, 1) * np.linalg.inv(basis.T @ basis)[:2, :2]
    a, b = float(coef[0]), float(coef[1])
    r = math.hypot(a, b)
    if r == 0.0:
        return 0j, float(math.sqrt(max(cov[0, 0], cov[1, 1]))), math.inf
    # in the (a, b) plane c = a - i b: its modulus moves along (a, b)/r, its argument along (b, -a)/r^2
    radial, tangential = np.array([a, b]) / r, np.array([b, -a]) / r
    return (
        complex(a - 1j * b),
        float(math.sqrt(radial @ cov @ radial)),
        float(math.sqrt(tangential @ cov @ tangential) / r),
    )


def phasor_run(gyro: Gyro, loop: LoopDesign, station: st.Station, frequency_hz: float, window_s: float) -> dict:
    """One sinusoid about case x: the complex gain x output / true x rate, and y output / true x
    rate (cross-axis), over the measured window, with the standard errors of |G_xx|, arg G_xx and
    |G_yx| from the fits' residuals (:func:`phasor_fit`; the true rate's fit, the driven case's,
    is exact to 1e-9 of it and its error is left out) (a runner task)."""
    pos = st.position("z up", x="E", z="U")
    motion = st.held(station, pos) + AngularSine("x", AMPLITUDE_RAD_S, frequency_hz, math.pi / 2)
    cl = station.closed_loop(gyro, loop, OUTPUT_RATE_HZ)
    periods = max(1, round(window_s * frequency_hz))
    res = cl.run(motion, periods / frequency_hz, record=True, progress=False)
    a = res.arrays()
    t = a["time_s"] - 0.5 / OUTPUT_RATE_HZ
    sel = t > res.settle_s
    w = 2 * math.pi * frequency_hz
    tru = measure.phasor(t[sel], a["true_rate_rad_s"][sel, 0], w)
    px, se_mod_x, se_arg_x = phasor_fit(t[sel], a["indicated_rate_rad_s"][sel, 0], w)
    py, se_mod_y, _ = phasor_fit(t[sel], a["indicated_rate_rad_s"][sel, 1], w)
    return {
        "frequency_hz": frequency_hz,
        "gain_xx": px / tru,
        "gain_yx": py / tru,
        "gain_xx_std_error": se_mod_x / abs(tru),
        "phase_xx_std_error_rad": se_arg_x,
        "gain_yx_std_error": se_mod_y / abs(tru),
        "faults": res.faults(),
    }


def frequencies_hz(gyro: Gyro, loop: LoopDesign, quick: bool) -> list[float]:
    bw = loopfamily.closed_loop_bandwidth_hz(gyro, loop)
    return [round(f * bw, 3) for f in (QUICK_FRACTIONS if quick else FRACTIONS)]


def response_tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, quick: bool) -> list:
    return [
        runner_mod.task(
            phasor_run,
            cost=station.window_s + st.settle_time_s(gyro, loop),
            gyro=gyro,
            loop=loop,
            station=station,
            frequency_hz=f,
            window_s=station.window_s,
        )
        for f in frequencies_hz(gyro, loop, quick)
    ]


#: The time step's effect on the response against the exact sampled closed loop is that of a
#: larger transverse inertia: one factor 1 + eps on I fits the differences of |G_xx|, arg G_xx and
#: |G_yx| at all seven test frequencies (0.2 ... 2.4 x the -3 dB frequency, 25 Hz loop, 0.05 s
#: windows) to a sixth of their size; eps = 8.79e-4, 9.32e-4, 9.78e-4 at a 2e-5 s time step on the
#: preset, lab_c and lab_b (docs/lab_gyros), 2.55e-4, 2.79e-4, 2.77e-4 at 1e-5 s (faster than first
#: order: a bound c x dt from 2e-5 s holds below it). TIMESTEP_INERTIA_PER_S is the mean of eps at
#: 2e-5 s plus three standard deviations (n - 1) over the three gyros, per second of time step;
#: TIMESTEP_REMAINDER_PER_S the same of what each gyro's own factor leaves (largest 8.8e-6 in
#: |G_xx|, 1.45e-5 rad in arg G_xx, 6.6e-6 in |G_yx|, lab_b) (docs/lab.md, "Frequency response").
TIMESTEP_INERTIA_PER_S = 53.9
TIMESTEP_REMAINDER_PER_S = (0.532, 0.944, 0.364)


def response_tolerances(gyro: Gyro, loop: LoopDesign, station: st.Station, run: dict) -> tuple[float, float, float]:
    """The agreement asked of one test frequency's |G_xx|, arg G_xx (rad) and |G_yx|: three
    standard errors of the phasors' fits (:func:`phasor_run`) plus the time step's measured effect:
    the change of the exact sampled closed loop's gains when its transverse inertia grows by
    TIMESTEP_INERTIA_PER_S x dt, and the remainder TIMESTEP_REMAINDER_PER_S x dt."""
    dt, f = station.timestep_s, run["frequency_hz"]
    g0 = exact_response(gyro, loop, f)
    g1 = exact_response(gyro, loop, f, 1.0 + TIMESTEP_INERTIA_PER_S * dt)
    shift = (
        abs(abs(g1[0, 0]) - abs(g0[0, 0])),
        abs(float(np.angle(g1[0, 0] / g0[0, 0]))),
        abs(abs(g1[1, 0]) - abs(g0[1, 0])),
    )
    keys = ("gain_xx_std_error", "phase_xx_std_error_rad", "gain_yx_std_error")
    g_t, p_t, y_t = (
        float(3.0 * run.get(k, 0.0) + s + r * dt) for k, s, r in zip(keys, shift, TIMESTEP_REMAINDER_PER_S)
    )
    return g_t, p_t, y_t


def exact_response(gyro: Gyro, loop: LoopDesign, frequency_hz: float, inertia_scale: float = 1.0) -> np.ndarray:
    """The closed form a test frequency is held to: the gain from the true case increments over
    each loop sample to the indicated ones, exact for the sampled-data loop
    (tdfg.loop.sampled_increment_response), which is what a phasor of the means over loop samples
    reads; tdfg.loop.closed_loop_response (the report's 3.2-8 with the loop's effective transfer)
    leaves out the held torque's images, up to 1.3e-4 in |G_xx| at 2.4 x the -3 dB frequency.
    `inertia_scale` multiplies the transverse inertia (the time step's effect, TIMESTEP_INERTIA_PER_S)."""
    return loop_mod.sampled_increment_response(gyro, loop, frequency_hz, inertia_scale=inertia_scale)


def interpolated_bandwidth(
    f0: float, f1: float, g0: float, g1: float, tol0: float = 0.0, tol1: float = 0.0
) -> tuple[float, float]:
    """(f, tolerance) Hz: where log gain crosses 1/sqrt 2, interpolated linearly in log frequency
    between (f0, g0) and (f1, g1), and how far it moves when the gains move by tol0 and tol1: the
    derivative of log f with respect to each log gain, |d ln f / d ln g_i| tol_i / g_i summed."""
    x0, x1, y0, y1 = math.log(f0), math.log(f1), math.log(g0), math.log(g1)
    level = math.log(1 / math.sqrt(2))
    u = (level - y0) / (y1 - y0)
    f = math.exp(x0 + u * (x1 - x0))
    # ln f = x0 + u (x1 - x0): d u / d y0 = (u - 1) / (y1 - y0), d u / d y1 = -u / (y1 - y0)
    d0, d1 = (u - 1) * (x1 - x0) / (y1 - y0), -u * (x1 - x0) / (y1 - y0)
    return f, f * (abs(d0) * tol0 / g0 + abs(d1) * tol1 / g1)


def response_analyse(gyro: Gyro, loop: LoopDesign, station: st.Station, results: list, quick: bool):
    """Gain and phase at each test frequency and the -3 dB bandwidth, against the sampled closed loop.

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station (latitude, gravity, time step, window) the runs were made at
    results : list
        one dict of :func:`phasor_run` per test frequency (frequency_hz, gain_xx, gain_yx, faults)
    quick : bool
        the quick form (three frequencies); the analysis is the same

    Returns
    -------
    coefficients : list of Coefficient
        per frequency |G_xx|, arg G_xx (rad) and |G_yx| against :func:`exact_response`, and the
        bandwidth interpolated between the two frequencies that bracket 1/sqrt 2 (where two do),
        each with its tolerance (:func:`response_tolerances`, :func:`interpolated_bandwidth`)
    details : dict
        what the sheet's details keep of the runs (JSON-ready)

    Raises
    ------
    LabError
        no results
    """
    if not results:
        raise st.LabError(f"{TEST_RESPONSE}: no runs to analyse")
    coefs = []
    freqs = [r["frequency_hz"] for r in results]
    gains = [abs(r["gain_xx"]) for r in results]
    tols = [response_tolerances(gyro, loop, station, r) for r in results]
    for r, (tol_g, tol_p, tol_y) in zip(results, tols):
        f, gm = r["frequency_hz"], r["gain_xx"]
        gt = exact_response(gyro, loop, f)
        rows = (
            (f"gain |G_xx| at {f:g} Hz", f"|G|({f:g} Hz)", "ratio", abs(gm), "gain_xx_std_error", abs(gt[0, 0]), tol_g),
            (
                f"phase of G_xx at {f:g} Hz",
                f"arg G({f:g} Hz)",
                "deg",
                float(np.angle(gm)),
                "phase_xx_std_error_rad",
                float(np.angle(gt[0, 0])),
                tol_p,
            ),
            (
                f"cross-axis gain |G_yx| at {f:g} Hz",
                f"|G_yx|({f:g} Hz)",
                "ratio",
                abs(r["gain_yx"]),
                "gain_yx_std_error",
                abs(gt[1, 0]),
                tol_y,
            ),
        )
        for quantity, symbol, kind, value, se_key, pred, tol in rows:
            coefs.append(
                Coefficient(
                    TEST_RESPONSE, quantity, symbol, kind, float(value), float(r.get(se_key, 0.0)), float(pred), tol
                )
            )
    bw_th = loopfamily.closed_loop_bandwidth_hz(gyro, loop)
    order = np.argsort(freqs)
    fs, gs = np.array(freqs)[order], np.array(gains)[order]
    tg = np.array([t[0] for t in tols])[order]
    below = np.flatnonzero(gs >= 1 / math.sqrt(2))
    if len(below) and below[-1] + 1 < len(fs):
        i = below[-1]
        # log gain interpolated in log frequency between the two points that bracket 1/sqrt 2; the
        # closed form's gains interpolated the same way (its error is the interpolation's), and the
        # tolerance the gains' tolerances carried through the interpolation
        bw, tol_bw = interpolated_bandwidth(fs[i], fs[i + 1], gs[i], gs[i + 1], tg[i], tg[i + 1])
        g_th = [abs(exact_response(gyro, loop, f)[0, 0]) for f in (fs[i], fs[i + 1])]
        bw_interp, _ = interpolated_bandwidth(fs[i], fs[i + 1], g_th[0], g_th[1])
        coefs.append(
            Coefficient(
                TEST_RESPONSE,
                "bandwidth (-3 dB), interpolated between test frequencies",
                "f_3dB",
                "rad_s_hz",
                2 * math.pi * bw,
                0.0,
                2 * math.pi * bw_interp,
                float(2 * math.pi * tol_bw),
                f"closed form by root search: {bw_th:.4f} Hz; interpolated as measured: {bw_interp:.4f} Hz",
            )
        )
    return coefs, {
        "frequencies_hz": freqs,
        "gain_abs": gains,
        "phase_rad": [float(np.angle(r["gain_xx"])) for r in results],
        "bandwidth_closed_form_hz": bw_th,
        "faults": [r["faults"] for r in results],
    }


TUNE_DURATION_S = 0.2


def _tuning_options(station: st.Station) -> ModelOptions:
    """The case held spin axis up on a fixed mount in the station's gravity: a rotor
    centre-of-mass offset along the spin axis then feels no torque (to first order in the tilt)."""
    return ModelOptions(
        timestep_s=station.timestep_s,
        gravity_m_s2=(0.0, 0.0, -station.gravity_m_s2),
        compliance_model=station.compliance_model,
    )


def pendulous_spring_n_m_per_rad(gyro: Gyro, station: st.Station) -> float:
    """The spring -m dz f_z of a rotor centre of mass dz above the support along the spin axis, the
    spin axis up in the station's gravity (f_z = +g): a tilt phi moves the centre of mass across by
    dz phi, and gravity's torque m g dz phi turns it further (docs/lab.md, "Tuned speed")."""
    return -gyro.rotor.mass_kg * gyro.rotor.com_offset_m * station.gravity_m_s2


def precession_closed_form(gyro: Gyro, station: st.Station, spin_rate_rad_s: float) -> float:
    """The exact linear precession rate (tdfg.theory.shaft_frame_model) with the pendulous spring
    added to the stiffness, rad/s."""
    import dataclasses

    model = theory.shaft_frame_model(gyro, spin_rate_rad_s)
    k = model.stiffness + pendulous_spring_n_m_per_rad(gyro, station) * np.eye(2)
    return theory.precession_mode(dataclasses.replace(model, stiffness=k))[0]


def tuned_speed_closed_form(gyro: Gyro, station: st.Station) -> float:
    """The spin rate at which :func:`precession_closed_form` crosses zero, rad/s (within 10 % of the
    exact linear tuned speed without the pendulous spring)."""
    from scipy.optimize import brentq

    n0 = theory.tuned_speed_exact_rad_s(gyro)
    if pendulous_spring_n_m_per_rad(gyro, station) == 0.0:
        return n0
    return float(brentq(lambda n: precession_closed_form(gyro, station, n), 0.9 * n0, 1.1 * n0, xtol=1e-13 * n0))


def tuning_tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, quick: bool) -> list:
    opts = _tuning_options(station)
    return tuning.sweep_tasks(gyro, opts, tuning.DEFAULT_FRACTIONS, 0.05 if quick else TUNE_DURATION_S)


#: The time step's effect on the tuned speed, relative, per second of time step: the root reads
#: -2.93e-6 of the closed form at 2e-5 s and -1.37e-6 at 1e-5 s on the preset (the 1.2 x faster
#: 2-gimbal gyro -2.92e-6 at 2e-5 s), first order in the step and 1.6e-7 extrapolated to zero
#: (docs/lab.md, "Tuned speed"; --quick sweep, 0.05 s runs).
TUNED_SPEED_TIMESTEP_PER_S = 0.16
#: The spring rate's remainder against the exact linear model, relative, per squared relative
#: detuning (N / N_t - 1)^2: +3.08e-5 and -3.77e-5 of K at 0.9 and 1.1 N_t on the preset at 2e-5 s
#: (+3.30e-5 at 0.9 N_t at 1e-5 s), +3.16e-5 and -3.60e-5 on lab_b (4 gimbals), -2.2e-5 on lab_c;
#: a quarter of that or less at 0.95 and 1.05 N_t: the same at both time steps, so the rate
#: estimator's or the model's, not the time step's; the largest, 3.77e-5 at (0.1)^2 (docs/lab.md,
#: "Tuned speed"; --quick sweep, 0.05 s runs). It replaces a round relative 2e-4.
SPRING_RATE_DETUNING_REMAINDER = 3.8e-3


def _sweep_line(spin_rates_rad_s, precession_rad_s):
    """The least-squares line p N = c0 + c1 N^2 through the sweep: (c, its covariance, the residual's
    standard deviation over n - 2 degrees of freedom)."""
    n = np.asarray(spin_rates_rad_s, float)
    x, y = n**2, np.asarray(precession_rad_s, float) * n
    a = np.stack([np.ones_like(x), x], axis=1)
    c, *_ = np.linalg.lstsq(a, y, rcond=None)
    r = y - a @ c
    var = float(r @ r) / max(len(x) - 2, 1)
    return c, var * np.linalg.inv(a.T @ a), math.sqrt(var)


def sweep_root_standard_error(spin_rates_rad_s, precession_rad_s) -> float:
    """Standard error of the sweep line's root (tdfg.tuning.tuned_speed_from_sweep), relative: the
    least-squares line p N = c0 + c1 N^2 through the five speeds, its covariance from the residuals
    (n - 2 degrees of freedom), carried to N_t = sqrt(-c0/c1) by its gradient."""
    c, cov, _ = _sweep_line(spin_rates_rad_s, precession_rad_s)
    root = math.sqrt(-c[0] / c[1])
    grad = np.array([-0.5 / (root * c[1]), 0.5 * c[0] / (root * c[1] ** 2)])
    return float(math.sqrt(grad @ cov @ grad)) / root


def spring_rate_std_error(gyro: Gyro, spin_rates_rad_s, precession_rad_s) -> list[float]:
    """The standard error of K = -p H at each speed of the sweep, N m/rad: the sweep line's residual
    standard deviation in p N (n - 2 degrees of freedom) over N, times H at that speed."""
    _, _, s = _sweep_line(spin_rates_rad_s, precession_rad_s)
    return [s / n * theory.angular_momentum_n_m_s(gyro, n) for n in spin_rates_rad_s]


def tuned_speed_tolerance(station: st.Station, spin_rates_rad_s, precession_rad_s) -> float:
    """The tuned speed's agreement, relative: three standard errors of the sweep's root (about
    1.3e-6 on the preset) plus the time step's measured effect TUNED_SPEED_TIMESTEP_PER_S x dt
    (3.2e-6 at 2e-5 s); 7e-6 on the preset at 2e-5 s, against the former round 1e-5."""
    se = sweep_root_standard_error(spin_rates_rad_s, precession_rad_s)
    return 3.0 * se + TUNED_SPEED_TIMESTEP_PER_S * station.timestep_s


def tuning_analyse(gyro: Gyro, loop: LoopDesign, station: st.Station, results: list, quick: bool):
    """The tuned speed of the free-precession sweep and the spring rate at each speed, against the exact linear model.

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station (latitude, gravity, time step, window) the runs were made at
    results : list
        the precession runs of :func:`tuning_tasks` (the same `quick`), in its order
    quick : bool
        the quick form (shorter runs); the speeds are the same

    Returns
    -------
    coefficients : list of Coefficient
        the tuned speed (rad/s) and the spring rate K = -p H (N m/rad) at each speed, with their tolerances
    details : dict
        what the sheet's details keep of the runs (JSON-ready)

    Raises
    ------
    LabError
        the results are not one per task
    """
    opts = _tuning_options(station)
    t = tuning_tasks(gyro, loop, station, quick)
    rates = [dict(x.inputs)["spin_rate_rad_s"] for x in t]
    check_count(TEST_TUNING, len(t), results)
    res = tuning.sweep_result(gyro, opts, rates, results)
    # the closed form with the pendulous spring -m dz f_z (a centre-of-mass offset along the spin axis)
    n_sim, n_th = res.tuned_speed_simulated_rad_s, tuned_speed_closed_form(gyro, station)
    p_closed = [precession_closed_form(gyro, station, n) for n in rates]
    tol_n = tuned_speed_tolerance(station, rates, res.precession_simulated_rad_s)
    coefs = [
        Coefficient(
            TEST_TUNING,
            "tuned speed (free precession sweep)",
            "N_t",
            "rad_s_hz",
            n_sim,
            0.0,
            n_th,
            tol_n * n_th,
        )
    ]
    # near tune K -> 0: the floor is the spring change of a tuned speed off by its tolerance,
    # dK = 2 k dN/N (K = k - J N^2)
    k_floor = 2 * theory.mean_stiffness_n_m_per_rad(gyro) * tol_n
    se_k = spring_rate_std_error(gyro, rates, res.precession_simulated_rad_s)
    for n, p_sim, p_th, se in zip(rates, res.precession_simulated_rad_s, p_closed, se_k):
        h = theory.angular_momentum_n_m_s(gyro, n)
        k_sim, k_th = -p_sim * h, -p_th * h
        # three standard errors of the sweep line, the estimator's remainder (N / N_t - 1)^2 of K, the floor
        remainder = SPRING_RATE_DETUNING_REMAINDER * (n / n_th - 1.0) ** 2 * abs(k_th)
        coefs.append(
            Coefficient(
                TEST_TUNING,
                f"spring rate at {n / n_th:.3f} x tuned speed",
                f"K({n / n_th:.2f} N_t)",
                "n_m_per_rad",
                k_sim,
                se,
                k_th,
                float(3.0 * se + remainder + k_floor),
            )
        )
    return coefs, res.to_dict()

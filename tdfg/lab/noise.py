"""Random drift: the Allan deviation of the output of a gyro with noise sources (Gyro.noise), with
its confidence intervals, against the closed form where one applies.

Procedure (docs/lab.md): the case held spin axis up at the station for one long window; the drift
series is indicated - true over each output interval (1 ms). Its overlapping Allan deviation at
octave averaging times (allantools.oadev) with the confidence interval of each point from its
equivalent degrees of freedom (white rate noise, allantools.edf_simple and confidence_interval).

Closed form: below the loop's bandwidth the loop answers a torque it does not command (the
torquer's error, a torque on the rotor) with the torque itself, so a white torque of one-sided
density S (N^2 m^2/Hz) reads as white rate noise S / H_c^2: sigma(tau) = sqrt(S / (2 tau)) / H_c,
an angle random walk N = sqrt(S / 2) / H_c (rad/sqrt(s)). The pickoff's noise, white in angle,
reads as a rate through the loop's derivative and falls as 1/tau; it is measured only.
"""

from __future__ import annotations

import math

import numpy as np

from tdfg import runner as runner_mod
from tdfg import theory
from tdfg.gyro import Gyro
from tdfg.lab import station as st
from tdfg.lab.analysis import check_count
from tdfg.lab.sheet import Coefficient
from tdfg.loop import LoopDesign

TEST = "random drift"
DURATION_S = 2.0
QUICK_DURATION_S = 1.0
OUTPUT_RATE_HZ = 1000.0
#: The averaging time of the checked point, in time constants of the slowest closed-loop pole: the
#: loop passes the torque noise unfiltered only well below its bandwidth (at 0.01 s the 25 Hz
#: loop's output read 0.58 of the white level, at 0.02 s 0.78); 12 of them are 0.097 s for the
#: 25 Hz loop, 0.108 s for the 50 Hz loop (its slowest pole, 111 rad/s, is below the 25 Hz loop's
#: 123), and still 18 averages in a 2 s record.
CHECK_TIME_CONSTANTS = 12.0
#: Two-sided confidence of the interval the closed form must lie in.
CONFIDENCE = 0.95


def series(gyro: Gyro, loop: LoopDesign, station: st.Station, duration_s: float) -> np.ndarray:
    """(k, 2) drift over each output interval, rad/s, after settling (a runner task)."""
    pos = st.position("spin axis up", x="E", z="U")
    cl = station.closed_loop(gyro, loop, OUTPUT_RATE_HZ)
    res = cl.run(st.held(station, pos), duration_s, record=True, progress=False)
    return st.drift_series(res, OUTPUT_RATE_HZ)[1]


def tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, quick: bool) -> list:
    if not gyro.noise.any():
        return []
    d = QUICK_DURATION_S if quick else DURATION_S
    return [runner_mod.task(series, cost=d, gyro=gyro, loop=loop, station=station, duration_s=d)]


def allan(y: np.ndarray, rate_hz: float, taus_s: np.ndarray):
    """(taus, adev, lo, hi): overlapping Allan deviation of the rate series y and its CONFIDENCE
    interval (white rate noise degrees of freedom)."""
    import allantools

    tau, ad, _, n = allantools.oadev(np.asarray(y, float), rate=rate_hz, data_type="freq", taus=taus_s)
    lo, hi = np.zeros_like(ad), np.zeros_like(ad)
    for k, (t, d) in enumerate(zip(tau, ad)):
        m = int(round(t * rate_hz))
        edf = allantools.edf_simple(len(y), m, 0)
        lo[k], hi[k] = allantools.confidence_interval(d, edf, ci=CONFIDENCE)
    return tau, ad, lo, hi


def predicted_arw(gyro: Gyro) -> float | None:
    """sqrt(S / 2) / H_c rad/sqrt(s) of the torque noise; None where pickoff noise is present."""
    nz = gyro.noise
    if nz.pickoff_psd_rad2_per_hz > 0:
        return None
    s = nz.torquer_psd_n2_m2_per_hz + nz.rotor_torque_psd_n2_m2_per_hz
    return math.sqrt(s / 2) / theory.scale_factor_n_m_s(gyro)


def analyse(gyro: Gyro, loop: LoopDesign, station: st.Station, results: list, quick: bool):
    """The angle random walk per axis from the Allan deviation of the drift series, against the closed form.

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station (latitude, gravity, time step, window) the runs were made at
    results : list
        the drift series (k, 2) rad/s of :func:`series` (one, or none for a gyro without noise sources)
    quick : bool
        the quick form (a shorter record); the analysis is the same

    Returns
    -------
    coefficients : list of Coefficient
        per axis x, y the angle random walk N (rad/sqrt(s)) read at the checked averaging time with
        its confidence interval, against sqrt(S / 2) / H_c (None with pickoff noise: measured only)
    details : dict
        what the sheet's details keep of the runs (JSON-ready)

    Raises
    ------
    LabError
        more than one series
    """
    if not results:
        return [], {"note": "the gyro has no noise sources (Gyro.noise)"}
    check_count(TEST, 1, results)
    y = results[0]
    n = len(y)
    taus = np.array([t for t in 2.0 ** np.arange(-9, 4) if t * OUTPUT_RATE_HZ >= 1 and t <= n / OUTPUT_RATE_HZ / 4])
    pred = predicted_arw(gyro)
    check_tau = round(st.settle_time_s(gyro, loop, CHECK_TIME_CONSTANTS) * OUTPUT_RATE_HZ) / OUTPUT_RATE_HZ
    coefs = []
    detail: dict = {"taus_s": taus.tolist()}
    for k, axis in enumerate("xy"):
        tau, ad, lo, hi = allan(y[:, k], OUTPUT_RATE_HZ, taus)
        detail[axis] = {"taus_s": tau.tolist(), "adev_rad_s": ad.tolist(), "lo": lo.tolist(), "hi": hi.tolist()}
        tc, adc, loc, hic = allan(y[:, k], OUTPUT_RATE_HZ, np.array([check_tau]))
        arw, arw_lo, arw_hi = (float(v[0] * math.sqrt(tc[0])) for v in (adc, loc, hic))
        tol = None
        if pred is not None:
            # the closed form must lie in the interval: the tolerance is its half-width on that side
            tol = (arw - arw_lo) if pred < arw else (arw_hi - arw)
        coefs.append(
            Coefficient(
                TEST,
                f"angle random walk, {axis} axis (Allan deviation x sqrt(tau) at tau = {check_tau:g} s)",
                f"N_{axis}",
                "deg_per_sqrt_hr",
                arw,
                0.5 * (arw_hi - arw_lo) / 1.96,
                pred,
                tol,
                f"{CONFIDENCE:.0%} interval [{arw_lo:.4g}, {arw_hi:.4g}] rad/sqrt(s)"
                + ("" if pred is not None else "; pickoff noise present: measured only"),
            )
        )
        ieee = ieee_952(tau, ad, check_tau)
        detail[axis]["ieee"] = ieee
        coefs += [
            Coefficient(
                TEST,
                f"angle random walk N, {axis} axis (IEEE Std 952: the -1/2 line at tau = 1 s)",
                f"N952_{axis}",
                "deg_per_sqrt_hr",
                ieee["N_rad_sqrt_s"],
                0.0,
                None,
                None,
                f"the -1/2 slope line fitted for tau >= {check_tau:g} s, read at 1 s; measured only",
            ),
            Coefficient(
                TEST,
                f"bias instability B, {axis} axis (IEEE Std 952: minimum / 0.664)",
                f"B952_{axis}",
                "drift",
                ieee["B_rad_s"],
                0.0,
                None,
                None,
                f"the Allan deviation's minimum over tau <= {tau[-1]:g} s / 0.664: an upper bound where the "
                "record ends on the -1/2 slope; measured only",
            ),
            Coefficient(
                TEST,
                f"rate random walk K, {axis} axis (IEEE Std 952: the +1/2 line at tau = 3 s)",
                f"K952_{axis}",
                "deg_hr_per_sqrt_hr",
                ieee["K_rad_s_per_sqrt_s"],
                0.0,
                None,
                None,
                f"a +1/2 line through the longest tau ({tau[-1]:g} s), read at 3 s: an upper bound; measured only",
            ),
        ]
    return coefs, detail


#: IEEE Std 952's bias-instability factor: the flat part of the Allan deviation is 0.664 B.
BIAS_INSTABILITY_FACTOR = 0.664


def ieee_952(tau: np.ndarray, adev: np.ndarray, tau_min_s: float) -> dict:
    """N, B, K by IEEE Std 952's conventions from an Allan deviation (rad/s) at taus (s): N the
    -1/2 slope line sigma = N / sqrt(tau) (fitted in log over tau >= tau_min_s) at tau = 1 s; B the
    minimum over tau >= tau_min_s over 0.664; K the +1/2 line sigma = K sqrt(tau / 3) through the
    longest tau, at tau = 3 s (an upper bound where the record is shorter than 3 s)."""
    sel = tau >= tau_min_s * (1 - 1e-9)
    if not np.any(sel):
        sel = tau == tau.max()
    n = float(np.exp(np.mean(np.log(adev[sel] * np.sqrt(tau[sel])))))
    return {
        "N_rad_sqrt_s": n,
        "B_rad_s": float(np.min(adev[sel]) / BIAS_INSTABILITY_FACTOR),
        "K_rad_s_per_sqrt_s": float(adev[-1] * math.sqrt(3.0 / tau[-1])),
    }

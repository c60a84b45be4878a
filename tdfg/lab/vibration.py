"""Vibration tests: the rectified drift under linear vibration along case axes (and at 45 degrees
between the spin axis and an input axis) and under angular vibration about each case axis, swept
through frequency, the spin frequency N and twice it included.

Procedure (docs/lab.md): the case spin axis up at the station, on the shaker (a sinusoidal
acceleration of stated amplitude) or on the angular vibrator (a sinusoidal rate whose angle
amplitude is stated); each run settles, then its window is a whole number of vibration periods.
The drift is the indicated rate less the case's true rate (the Earth's with it), the constant of a
least-squares fit that also takes the vibration's line and its second harmonic: at N and 2N a
window is no whole number of periods on the loop's sample grid, and a plain mean would keep part
of the linear response.

What is predicted: tdfg.errormodel's rectified drift (the report's Ch. 4, an averaged model of the
rotor: it holds well below the spin frequency). At N and 2N the gimbals' own dynamics, which the
averaged model leaves out, can rectify; those rows are measured only: their "closed form" is
the averaged model's value, shown for comparison and not checked.
"""

from __future__ import annotations

import math

from tdfg import motion as mo
from tdfg.gyro import Gyro
from tdfg.lab import station as st
from tdfg.lab.analysis import check_count, predicted_drift, tolerance
from tdfg.lab.sheet import Coefficient
from tdfg.loop import LoopDesign
from tdfg.units import STANDARD_GRAVITY_M_S2

TEST = "vibration"
#: Linear acceleration amplitude, m/s^2 (about 1 g).
ACCEL_AMPLITUDE_M_S2 = STANDARD_GRAVITY_M_S2
#: Angular amplitude, rad: a deflection well inside the linear range at every test frequency.
ANGLE_AMPLITUDE_RAD = 5e-4
#: Test frequencies that are not tied to the spin, Hz.
PLAIN_HZ = (10.0, 40.0)
QUICK_PLAIN_HZ = (20.0,)
_S2 = 1 / math.sqrt(2)
LINEAR_DIRECTIONS = {
    "x": (1.0, 0.0, 0.0),
    "y": (0.0, 1.0, 0.0),
    "z": (0.0, 0.0, 1.0),
    "xz": (_S2, 0.0, _S2),
    "yz": (0.0, _S2, _S2),
}


#: The sweep through the spin frequency, in multiples of N: either side of N and 2N, and between.
SWEEP_OF_N = (0.5, 0.9, 1.0, 1.1, 1.5, 1.9, 2.0, 2.1)
QUICK_SWEEP_OF_N = (1.0, 2.0)


def _label(k: float) -> str:
    return {1.0: "N", 2.0: "2N"}.get(k, f"{k:g}N")


def frequencies_hz(
    gyro: Gyro, quick: bool, plain_hz: tuple[float, ...] | None = None, of_n: tuple[float, ...] | None = None
) -> list[tuple[str, float]]:
    """(label, Hz) in rising frequency: the plain frequencies, then the sweep through N and 2N
    (multiples of the spin frequency N; default SWEEP_OF_N, --quick N and 2N only)."""
    n_hz = gyro.motor.spin_rate_rad_s / (2 * math.pi)
    plain = plain_hz if plain_hz is not None else (QUICK_PLAIN_HZ if quick else PLAIN_HZ)
    sweep = of_n if of_n is not None else (QUICK_SWEEP_OF_N if quick else SWEEP_OF_N)
    out = [(f"{f:g} Hz", float(f)) for f in plain] + [(_label(k), k * n_hz) for k in sweep]
    return sorted(out, key=lambda x: x[1])


def _position() -> st.Position:
    return st.position("spin axis up", x="E", z="U")  # case axes = station axes


def _linear(direction, f_hz: float) -> mo.Motion:
    w = 2 * math.pi * f_hz
    amp = ACCEL_AMPLITUDE_M_S2 / (w * w)
    parts = [mo.LinearSine("xyz"[k], amp * d, f_hz) for k, d in enumerate(direction) if d != 0.0]
    out: mo.Motion = parts[0]
    for p in parts[1:]:
        out = out + p
    return out


#: The angular vibrator's rate phase: a rate A cos(w t) (sin at phase pi/2) gives the attitude
#: (A/w) sin(w t), zero-mean. A rate sine at phase 0 tilts the case by (A/w)(1 - cos w t), a mean
#: tilt of the whole amplitude (0.5 mrad), which reads as the static g-sensitivity times that tilt
#: and, turning the Earth's rate, as a false "2N" drift about the spin axis (docs/lab.md).
ANGULAR_PHASE_RAD = math.pi / 2


def _angular(axis: str, f_hz: float) -> mo.Motion:
    return mo.AngularSine(axis, ANGLE_AMPLITUDE_RAD * 2 * math.pi * f_hz, f_hz, ANGULAR_PHASE_RAD)


def runs(
    gyro: Gyro, station: st.Station, quick: bool, frequencies: list[tuple[str, float]] | None = None
) -> list[tuple[str, str, str, float, mo.Motion]]:
    """(kind, direction, frequency label, Hz, motion) of every run (`frequencies`: (label, Hz) pairs,
    default :func:`frequencies_hz`)."""
    held = st.held(station, _position())
    out = []
    for label, f in frequencies if frequencies is not None else frequencies_hz(gyro, quick):
        for d, vec in LINEAR_DIRECTIONS.items():
            out.append(("linear", d, label, f, held + _linear(vec, f)))
        for axis in "xyz":
            out.append(("angular", axis, label, f, held + _angular(axis, f)))
    return out


def _window(station: st.Station, f_hz: float) -> float:
    """The station's window, rounded up to whole vibration periods."""
    return math.ceil(station.window_s * f_hz - 1e-9) / f_hz


#: Settling, in time constants of the slowest closed-loop pole: a vibration's onset leaves a
#: transient of the order of its rate amplitude, and at the closed loop's default (12) its tail
#: still read 3e-8 rad/s over 0.05 s under 0.063 rad/s at 20 Hz; 2e-10 after 24, 2e-11 after 36
#: (docs/lab.md).
SETTLE_TIME_CONSTANTS = 36.0


def tasks(gyro: Gyro, loop: LoopDesign, station: st.Station, quick: bool, frequencies: list | None = None) -> list:
    settle = st.settle_time_s(gyro, loop, SETTLE_TIME_CONSTANTS)
    return [
        st.read_task(gyro, loop, station, m, _window(station, f), settle)
        for *_, f, m in runs(gyro, station, quick, frequencies)
    ]


def case_fixed_linear_torque(gyro: Gyro, station: st.Station) -> bool:
    """True where a linear vibration reaches the rotor only through a torque fixed in the case, so
    that the averaged model's rectified drift holds at every frequency, N and 2N included: no
    centre-of-mass offset, and a compliance (if any) that is axisymmetric (K_x = K_y) in the
    quasi-static model. Then the torque m^2 (K f) x f = m^2 (K_a - K_r) f_z (f_y, -f_x, 0) (the
    report's B-2) does not depend on the spin angle: its mean, m^2 (K_a - K_r) <f_x f_z> (and f_y f_z),
    is a constant torque the loop answers as at any frequency, and its line at twice the vibration
    frequency is a tilt oscillation, which rectifies only at second order in the compliance
    (docs/lab.md, "Vibration"). A sprung compliance has its own mode and is left out."""
    r = gyro.rotor
    k = r.compliance_m_per_n
    axisymmetric = not k or (len(k) == 3 and k[0] == k[1])
    return r.com_offset_m == 0.0 and axisymmetric and station.compliance_model == "quasi_static"


#: Beyond three standard errors and the floor, the relative agreement asked below N/4, where the
#: averaged model holds (docs/lab.md).
RELATIVE_TOLERANCE = 5e-3
#: The drift a reading resolves: a gyro with no error source reads below 2e-11 rad/s under every
#: vibration of the sweep (docs/lab.md); 1e-10 keeps a 3.6 % error of a 2.4e-8 rad/s drift outside.
FLOOR_RAD_S = 1e-10


def analyse(
    gyro: Gyro,
    loop: LoopDesign,
    station: st.Station,
    readings: list[st.Reading],
    quick: bool,
    frequencies: list | None = None,
):
    """The rectified drift of every vibration run against the averaged model (module docstring).

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station
        the station the readings were taken at
    readings : list of Reading
        one per run of :func:`runs` (the same `quick` and `frequencies`), in its order
    quick : bool
        the quick form (fewer frequencies), as the tasks were made
    frequencies : list of (str, float), optional
        (label, Hz) pairs as the tasks were made (default :func:`frequencies_hz`)

    Returns
    -------
    coefficients : list of Coefficient
        per run the x and y drift (rad/s) against the averaged model's, checked below N/4 (and at
        every frequency for a linear vibration that reaches the rotor through a case-fixed torque)
    details : dict
        the readings (JSON-ready)

    Raises
    ------
    LabError
        the readings are not one per run
    """
    pos = _position()
    fixed = case_fixed_linear_torque(gyro, station)
    grav = tuple(pos.rotation.T @ station.gravity_local())
    n_hz = gyro.motor.spin_rate_rad_s / (2 * math.pi)
    coefs = []
    all_runs = runs(gyro, station, quick, frequencies)
    check_count(TEST, len(all_runs), readings)
    for (kind, d, label, f, m), r in zip(all_runs, readings):
        # indicated - true (the case's rate, the Earth's with it), the constant of a fit with the
        # vibration's line and second harmonic: N and 2N are no whole number of loop samples a period
        drift = r.drift_fit_rad_s
        pred = predicted_drift(gyro, loop, m, grav, station.compliance_model)
        # checked below N/4, where the averaged model holds (with the zero-mean vibrator an angular
        # row's drift there is the model's, about 0: the mean tilt that read as the static
        # g-sensitivity times 0.5 mrad is gone, docs/lab.md); a linear vibration that reaches the
        # rotor only through a case-fixed torque (case_fixed_linear_torque), or along the spin axis
        # (m dz x f and m^2 (K f) x f vanish for f along z: zero is a prediction), at every frequency
        along_spin = kind == "linear" and d == "z"
        checked = f < n_hz / 4 or (kind == "linear" and (fixed or along_spin))
        if kind == "linear":
            what = f"linear vibration {ACCEL_AMPLITUDE_M_S2 / STANDARD_GRAVITY_M_S2:.3g} g along {d}"
        else:
            what = f"angular vibration {ANGLE_AMPLITUDE_RAD * 1e3:g} mrad about {d}"
        for k, axis in enumerate("xy"):
            coefs.append(
                Coefficient(
                    TEST,
                    f"{axis} drift, {what} at {label} ({f:.4g} Hz)",
                    f"D_{axis}[{kind[:3]} {d} {label}]",
                    "drift",
                    float(drift[k]),
                    float(r.std_error_rad_s[k]),
                    float(pred[k]) if checked else None,
                    tolerance(float(r.std_error_rad_s[k]), float(pred[k]), RELATIVE_TOLERANCE, FLOOR_RAD_S)
                    if checked
                    else None,
                    ""
                    if checked
                    else f"measured only: no closed form here (the averaged model gives {pred[k]:.3g} rad/s)",
                )
            )
    return coefs, {
        "runs": [
            {"kind": kind, "direction": d, "label": label, "frequency_hz": f} for kind, d, label, f, _ in all_runs
        ],
        "spin_frequency_hz": n_hz,
        "readings": [r.to_dict() for r in readings],
    }

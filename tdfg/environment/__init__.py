"""Vibration environment: a stationary random 6-DOF motion given by its cross-spectral density.

Six channels in vehicle axes: the angular rate W_x, W_y, W_z (rad/s) and the specific force
f_x, f_y, f_z (m/s^2, vibration about the mean; gravity is added by whoever uses it). The
environment is a one-sided cross-spectral density S(f), a 6 x 6 Hermitian positive semidefinite
matrix per Hz at every frequency, S_ab = E[X_a X_b^*] so that the covariance is
<x_a x_b> = integral of Re S_ab df (docs/environment.md, E-1). Analyses take it per rad/s, as a
Spectrum on a grid (Environment.spectrum).

A rigid lever arm r carries the motion from the vibration centre to the IMU:
f_imu = f + W' x r + W x (W x r). The linear part enters the CSD exactly, S_imu = T S T^H with
T = [[1, 0], [-i w [r]x, 1]] (E-4); the quadratic part is second order in the motion and left out
of the CSD, but applied exactly, in the time domain, to a realisation (E-5).

The package, by job (each module imports only those listed before it):

* ``spectrum``: the Spectrum every analysis takes, its integration rule and band bookkeeping;
* ``shapes``: the parts' shapes (band, peak, table);
* ``realisation``: realisations, the vibrating platform's motion, the realisation a loop can follow;
* ``description``: the Environment, its CSD and covariances;
* ``reading``: TOML descriptions, presets and CSD tables, validated;
* ``inspection``: summaries and plots.
"""

from tdfg.environment.description import Environment
from tdfg.environment.inspection import format_summary, plot, summary
from tdfg.environment.reading import (
    CSV_PAIRS,
    MAX_FORCE_RMS_M_S2,
    MAX_FREQUENCY_HZ,
    MAX_LEVER_ARM_M,
    MAX_PARTS,
    MAX_RATE_RMS_RAD_S,
    MAX_ROLLOFF_DB_PER_OCTAVE,
    MAX_TABLE_ROWS,
    MIN_FREQUENCY_HZ,
    PRESETS,
    csd_csv_text,
    from_csd,
    from_dict,
    load_environment,
    read_csd_csv,
)
from tdfg.environment.realisation import (
    Followable,
    Realisation,
    VibrationMotion,
    followable,
    realisable_fraction,
    realisation_bytes,
    realise,
    realise_followable,
    realised_fraction,
)
from tdfg.environment.shapes import DB_PER_OCTAVE, TABLE_POINTS_PER_DECADE, Band, Part, Peak, Table, table_grid_hz
from tdfg.environment.spectrum import (
    CHANNELS,
    MATERIAL_LOSS,
    PSD_TOLERANCE,
    EnvError,
    Spectrum,
    band_loss,
    check_spectra,
    checked_spectrum,
    format_fraction,
    line_spectra,
    refuse_loss,
    trapezoid_weights,
)

__all__ = [
    "CHANNELS",
    "CSV_PAIRS",
    "DB_PER_OCTAVE",
    "MATERIAL_LOSS",
    "MAX_FORCE_RMS_M_S2",
    "MAX_FREQUENCY_HZ",
    "MAX_LEVER_ARM_M",
    "MAX_PARTS",
    "MAX_RATE_RMS_RAD_S",
    "MAX_ROLLOFF_DB_PER_OCTAVE",
    "MAX_TABLE_ROWS",
    "MIN_FREQUENCY_HZ",
    "PRESETS",
    "PSD_TOLERANCE",
    "TABLE_POINTS_PER_DECADE",
    "Band",
    "EnvError",
    "Environment",
    "Followable",
    "Part",
    "Peak",
    "Realisation",
    "Spectrum",
    "Table",
    "VibrationMotion",
    "band_loss",
    "check_spectra",
    "checked_spectrum",
    "csd_csv_text",
    "followable",
    "format_fraction",
    "format_summary",
    "from_csd",
    "from_dict",
    "line_spectra",
    "load_environment",
    "plot",
    "read_csd_csv",
    "realisable_fraction",
    "realisation_bytes",
    "realise",
    "realise_followable",
    "realised_fraction",
    "refuse_loss",
    "summary",
    "table_grid_hz",
    "trapezoid_weights",
]

"""What the lab's tests share in their analysis: the error model's drift under a test's motion (the
closed form each reading is compared with) and least squares with standard errors."""

from __future__ import annotations

import numpy as np

from tdfg import errormodel
from tdfg import motion as mo
from tdfg.gyro import Gyro
from tdfg.lab.station import LabError
from tdfg.loop import LoopDesign

#: The error model's mechanisms a lab reading is compared with: all but the loop's lag, which a
#: settled reading of a constant or a periodic input does not hold.
MECHANISMS = tuple(n for n in errormodel.MECHANISMS if n != "loop_lag")


def predicted_drift(
    gyro: Gyro,
    loop: LoopDesign,
    motion: mo.Motion,
    gravity_case_m_s2: tuple[float, float, float],
    compliance_model: str = "sprung",
) -> np.ndarray:
    """The error model's total drift (2,) about case x and y, rad/s, under `motion` (case axes) with
    gravity_case_m_s2 (case axes): errormodel.error_terms, every mechanism of MECHANISMS summed, the
    compliance as the station simulates it (Station.compliance_model)."""
    terms = errormodel.error_terms(
        gyro, loop, motion, gravity_m_s2=gravity_case_m_s2, only=MECHANISMS, compliance_model=compliance_model
    )
    return sum((t.drift_rad_s for t in terms.values()), start=np.zeros(2))


def least_squares(
    a: np.ndarray, y: np.ndarray, std_error: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least squares y = a c per column of y, with standard errors from the larger of the residual
    variance (over n - p degrees of freedom, at least 1) and the readings' own mean variance.

    Parameters
    ----------
    a : (n, p) ndarray of float
        the design matrix
    y : (n, m) ndarray of float
        the observations, one fit per column
    std_error : (n, m) ndarray of float, optional
        the observations' own standard errors

    Returns
    -------
    coefficients : (p, m) ndarray of float
    std_errors : (p, m) ndarray of float
        sqrt(var_j (a^T a)^-1_ii) per coefficient i of column j
    residuals : (n, m) ndarray of float
    """
    n, p = a.shape
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    resid = y - a @ coef
    var_res = (resid**2).sum(axis=0) / max(n - p, 1)
    var_read = (std_error**2).mean(axis=0) if std_error is not None else np.zeros(y.shape[1])
    var = np.maximum(var_res, var_read)
    se = np.sqrt(np.outer(np.diag(np.linalg.inv(a.T @ a)), var))
    return coef, se, resid


def tolerance(std_error: float, predicted: float, relative: float, floor: float, sigmas: float = 3.0) -> float:
    """The agreement a coefficient is asked: `sigmas` standard errors, the share `relative` of the
    prediction, and a floor (the resolution below which a prediction counts as zero), SI."""
    return sigmas * std_error + relative * abs(predicted) + floor


def check_count(test: str, runs: int, readings: list) -> None:
    """Refuse readings that are not one per run (a test's analysis pairs them by position)."""
    if len(readings) != runs:
        raise LabError(f"{test}: {len(readings)} readings for {runs} runs (one per task, in the tasks' order)")

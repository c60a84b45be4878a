"""Work a command may take on: one estimate of memory and physics steps, checked before anything starts.

Every command consults this module before it starts: :func:`check_settings` (the command line calls
it first, whatever the command) refuses a malformed limit, and :func:`check_work` refuses work
estimated above a limit, with the estimate and the option that raises it. Callers pass what they
estimated; the limits live here alone:

* memory: ``TDFG_MAX_MEMORY_GB`` in the environment (default 4 GB): a positive finite number;
  ``abc``, ``nan``, ``-1`` or ``0`` are refused, naming the variable;
* physics steps: the caller's ``max_steps`` (the commands' ``--max-steps``, default
  tdfg.sim.MAX_STEPS), with the wall time the steps would take.
"""

from __future__ import annotations

import math
import numbers
import os

from tdfg.errors import TdfgValueError

DEFAULT_MAX_MEMORY_GB = 4.0


class LimitError(TdfgValueError):
    """Work above a stated limit, refused before it starts; the message gives the estimate."""


def max_memory_bytes() -> float:
    """The memory limit: TDFG_MAX_MEMORY_GB (GB) or DEFAULT_MAX_MEMORY_GB, bytes.

    Returns
    -------
    float
        bytes.

    Raises
    ------
    LimitError
        for a TDFG_MAX_MEMORY_GB that is not a positive finite number.
    """
    raw = os.environ.get("TDFG_MAX_MEMORY_GB", "")
    if not raw.strip():
        return DEFAULT_MAX_MEMORY_GB * 1e9
    try:
        gb = float(raw)
    except ValueError:
        raise LimitError(f"TDFG_MAX_MEMORY_GB: expected a number of GB, got {raw!r}") from None
    if not (math.isfinite(gb) and gb > 0):
        raise LimitError(f"TDFG_MAX_MEMORY_GB: must be a positive finite number of GB, got {raw!r}")
    return gb * 1e9


def check_settings() -> None:
    """Refuse (LimitError) a TDFG_MAX_MEMORY_GB that is not a positive finite number, before any work."""
    max_memory_bytes()


def check_memory(nbytes: float, what: str) -> None:
    """Refuse (LimitError, with the estimate) work estimated at `nbytes` above the memory limit, or an
    estimate that is not a number; `what` names the option and value that need it."""
    check_work(what, memory_bytes=nbytes)


def check_work(
    what: str,
    *,
    memory_bytes: float = 0.0,
    steps: float = 0.0,
    max_steps: float | None = None,
    seconds_per_step: float = 0.0,
    steps_option: str = "--max-steps",
    error: type[Exception] = LimitError,
) -> None:
    """The one check of a command's estimated work against the limits, before it starts.

    Parameters
    ----------
    what : str
        the work (an option and its value: ``"--duration 1e6 s"``), for the message.
    memory_bytes : float, optional
        its memory estimate, bytes (0: none), against TDFG_MAX_MEMORY_GB.
    steps : float, optional
        its physics steps (0: none), against `max_steps`.
    max_steps : float or None, optional
        the most steps allowed (None: no step limit).
    seconds_per_step : float, optional
        wall seconds per step, for the estimate in the message.
    steps_option : str, optional
        the option that raises the step limit, for the message.
    error : type of Exception, optional
        the error raised for too many steps (default LimitError; tdfg.sim passes its SimulationError).

    Raises
    ------
    LimitError
        for memory above the limit, a malformed TDFG_MAX_MEMORY_GB, or estimates that are not numbers.
    Exception
        `error`, for more steps than `max_steps`.
    """
    for key, x in (("memory_bytes", memory_bytes), ("steps", steps)):
        if isinstance(x, bool) or not isinstance(x, numbers.Real) or math.isnan(x):
            raise LimitError(f"{what}: its {key} estimate is not a number ({x!r})")
    limit = max_memory_bytes()
    if memory_bytes > limit:
        raise LimitError(
            f"{what}: needs about {memory_bytes / 1e9:.3g} GB of memory, above the limit of {limit / 1e9:.3g} GB "
            "(TDFG_MAX_MEMORY_GB to raise it)"
        )
    if max_steps is not None and steps > max_steps:
        wall = steps * seconds_per_step
        raise error(
            f"refusing {steps:.3g} physics steps ({what}, about {wall:.3g} s of wall time); the limit is "
            f"{max_steps:.3g} steps ({steps_option} to raise it)"
        )

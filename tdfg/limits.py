"""Work a command may take on: memory estimates checked before anything is allocated.

Every command estimates what it will need (physics steps: tdfg.sim.check_run_length; memory:
:func:`check_memory`) before it starts, and refuses over the limit with the estimate and the
option that raises it. The memory limit is ``TDFG_MAX_MEMORY_GB`` in the environment (default 4).
"""

from __future__ import annotations

import math
import os

from tdfg.errors import TdfgValueError

DEFAULT_MAX_MEMORY_GB = 4.0


class LimitError(TdfgValueError):
    """Work above a stated limit, refused before it starts; the message gives the estimate."""


def max_memory_bytes() -> float:
    """The memory limit: TDFG_MAX_MEMORY_GB (GB) or DEFAULT_MAX_MEMORY_GB."""
    raw = os.environ.get("TDFG_MAX_MEMORY_GB", "")
    if not raw:
        return DEFAULT_MAX_MEMORY_GB * 1e9
    try:
        gb = float(raw)
    except ValueError:
        raise LimitError(f"TDFG_MAX_MEMORY_GB: expected a number of GB, got {raw!r}") from None
    if not (math.isfinite(gb) and gb > 0):
        raise LimitError(f"TDFG_MAX_MEMORY_GB: must be a positive finite number of GB, got {raw!r}")
    return gb * 1e9


def check_memory(nbytes: float, what: str) -> None:
    """Refuse work estimated at `nbytes` above the limit; `what` names the option that sets it."""
    limit = max_memory_bytes()
    if not nbytes <= limit:
        raise LimitError(
            f"{what}: needs about {nbytes / 1e9:.3g} GB of memory, above the limit of {limit / 1e9:.3g} GB "
            "(TDFG_MAX_MEMORY_GB to raise it)"
        )

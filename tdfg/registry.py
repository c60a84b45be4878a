"""The names a user types and the defaults the command line shows, read without importing the
simulation: the preset registries (the files in tdfg/presets and the loops named by bandwidth) and
the defaults of the time step and the step limit.

Every list of presets, in the library's refusals and in the command line's help, is built from
here, so that a preset file added to tdfg/presets is listed everywhere at once.
"""

from __future__ import annotations

from pathlib import Path

PRESET_DIR = Path(__file__).parent / "presets"


def _stems(prefix: str, first: str) -> tuple[str, ...]:
    """The presets PREFIXNAME.toml in PRESET_DIR, `first` (the default) first, the others sorted."""
    names = {p.stem[len(prefix) :] for p in PRESET_DIR.glob(f"{prefix}*.toml")}
    if not prefix:
        names = {n for n in names if not n.startswith(("env_", "system_", "table_"))}
    return tuple(sorted(names, key=lambda n: (n != first, n)))


#: Gyro presets (tdfg/presets/NAME.toml).
GYRO_PRESETS = _stems("", "sdg1")
#: Vibration environment presets (tdfg/presets/env_NAME.toml).
ENV_PRESETS = _stems("env_", "ch46c")
#: Strapdown system presets (tdfg/presets/system_NAME.toml).
SYSTEM_PRESETS = _stems("system_", "sdg1")
#: The report's two loops by name, Hz (tdfg.loop.loop_preset); any other "NNhz" is the loop family's.
LOOP_PRESET_BANDWIDTH_HZ = {"25hz": 25.0, "50hz": 50.0}
#: Design bandwidths of a loop named by its bandwidth, "NNhz" (the loop family, tdfg.loopfamily), Hz.
LOOP_BANDWIDTH_RANGE_HZ = (3.0, 200.0)
#: How a loop is named: the presets, or NNhz.
NAMED_LOOPS = "25hz, 50hz, or NNhz (the loop family's member of NN Hz bandwidth, 3 to 200)"

#: The physics time step, s (tdfg.model.ModelOptions.timestep_s).
TIMESTEP_S = 2.0e-5
#: Most physics steps a run may take unless the caller raises the limit (about ten minutes for the
#: three-gimbal gyro on this project's 2-core reference machine, benchmarks/README.md; tdfg.sim).
MAX_STEPS = 3e7
#: Most gimbals a gyro may have (tdfg.gyro).
MAX_GIMBALS = 32
#: How a yield population is drawn (tdfg.tolerance).
SAMPLINGS = ("random", "sobol")
#: Stage 2's plausibility objectives of tdfg calibrate (tdfg.calibrate.program).
CALIBRATE_OBJECTIVES = ("power", "harmonics", "acceleration", "k_low", "k_high", "misfit")


def listed(names: tuple[str, ...] | list[str]) -> str:
    """Names as a help text lists them: "a, b or c"."""
    names = list(names)
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]

"""The lab's tests by name, and the whole lab as one batch of runs (the spec sheet).

Each test is a registered :class:`LabTest`: ``tasks(gyro, loop, station, quick)`` gives its runner
tasks, ``analyse(gyro, loop, station, results, quick)`` its coefficients. ``run(names, ...)``
submits every test's tasks in one map, so that the runner keeps all workers busy and a killed
lab resumes from its store.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from tdfg import runner as runner_mod
from tdfg.gyro import Gyro
from tdfg.lab import catalogue, multiposition, noise, ratetable, response, step, vibration
from tdfg.lab import station as st
from tdfg.lab.sheet import Coefficient
from tdfg.loop import LoopDesign


@dataclass(frozen=True)
class LabTest:
    name: str
    summary: str
    tasks: Callable[[Gyro, LoopDesign, st.Station, bool], list]
    analyse: Callable[[Gyro, LoopDesign, st.Station, list, bool], tuple[list[Coefficient], dict]]


def _mp_tasks(gyro, loop, station, quick):
    return multiposition.tasks(gyro, loop, station, multiposition.positions("short" if quick else "full"))


def _mp_analyse(gyro, loop, station, results, quick):
    pos = multiposition.positions("short" if quick else "full")
    res = multiposition.analyse(gyro, loop, station, pos, results)
    return res.coefficients, {
        "positions": [p.name for p in pos],
        "condition_number": res.fit.condition_number,
        "residual_rms_rad_s": res.fit.residual_rms_rad_s,
        "earth_rate_check_rad_s": res.earth_check_rad_s,
        "readings": [r.to_dict() for r in results],
    }


QUICK_FRACTIONS = (0.2, 1.0)


def _rt_tasks(gyro, loop, station, quick):
    return ratetable.tasks(gyro, loop, station, QUICK_FRACTIONS if quick else ratetable.FRACTIONS)


def _rt_analyse(gyro, loop, station, results, quick):
    fr = QUICK_FRACTIONS if quick else ratetable.FRACTIONS
    res = ratetable.analyse(gyro, loop, station, results, fr)
    return res.coefficients, {
        "full_scale_rad_s": res.full_scale_rad_s,
        "rates_rad_s": ratetable.rates(gyro, loop, fr),
        "readings": [r.to_dict() for r in results],
    }


TESTS: dict[str, LabTest] = {
    t.name: t
    for t in (
        LabTest(
            "multiposition",
            catalogue.SUMMARIES["multiposition"],
            _mp_tasks,
            _mp_analyse,
        ),
        LabTest(
            "ratetable",
            catalogue.SUMMARIES["ratetable"],
            _rt_tasks,
            _rt_analyse,
        ),
        LabTest(
            "step",
            catalogue.SUMMARIES["step"],
            step.tasks,
            step.analyse,
        ),
        LabTest(
            "response",
            catalogue.SUMMARIES["response"],
            response.response_tasks,
            response.response_analyse,
        ),
        LabTest(
            "tuning",
            catalogue.SUMMARIES["tuning"],
            response.tuning_tasks,
            response.tuning_analyse,
        ),
        LabTest(
            "vibration",
            catalogue.SUMMARIES["vibration"],
            vibration.tasks,
            vibration.analyse,
        ),
        LabTest(
            "noise",
            catalogue.SUMMARIES["noise"],
            noise.tasks,
            noise.analyse,
        ),
    )
}


def names() -> list[str]:
    return list(TESTS)


def check_names(which: list[str]) -> list[str]:
    unknown = [n for n in which if n not in TESTS]
    if unknown:
        raise st.LabError(f"test: unknown {', '.join(unknown)} (known: {', '.join(TESTS)}, all)")
    return which


@dataclass
class LabResult:
    """What tdfg.lab.run returns: the coefficients of the tests run, their details and conditions.

    Parameters
    ----------
    gyro, loop : str
        their names.
    coefficients : list of Coefficient
        the sheet's rows, in the tests' order.
    details : dict of str to dict
        per test: its readings and fit diagnostics.
    conditions : dict
        the station's conditions, the tests, the number of runs.
    """

    gyro: str
    loop: str
    coefficients: list[Coefficient]
    details: dict[str, Any]
    conditions: dict[str, Any]

    def disagreements(self) -> list[Coefficient]:
        """The rows whose measurement and closed form disagree beyond their tolerance."""
        return [c for c in self.coefficients if c.agrees() is False]


#: The whole lab's physics steps refused before any run starts (tdfg.lab.catalogue).
LAB_MAX_STEPS = catalogue.LAB_MAX_STEPS


def work_estimate(gyro: Gyro, station: st.Station, tasks: list) -> tuple[float, float]:
    """(physics steps, estimated CPU seconds) of the runner tasks of a lab: each task's cost is its
    simulated seconds (tdfg.lab.station.read_task and the tests' tasks), at the station's time step
    and tdfg.sim.STEP_COST_S per step."""
    from tdfg.sim import STEP_COST_S

    steps = sum(t.cost for t in tasks) / station.timestep_s
    return steps, steps * (STEP_COST_S[0] + STEP_COST_S[1] * gyro.gimbal.count)


def check_work(gyro: Gyro, station: st.Station, tasks: list, max_steps: float = LAB_MAX_STEPS) -> float:
    """Refuse a lab of more than `max_steps` physics steps before it starts (the count, the
    simulated seconds and the estimated CPU time in the message); returns the steps."""
    steps, cpu = work_estimate(gyro, station, tasks)
    if steps > max_steps:
        raise st.LabError(
            f"refusing the lab: {steps:.3g} physics steps ({sum(t.cost for t in tasks):.4g} s simulated in "
            f"{len(tasks)} runs at timestep {station.timestep_s:g} s, about {cpu:.3g} s of CPU); the limit is "
            f"{max_steps:.3g} steps (--max-steps to raise it)"
        )
    return steps


def run(
    gyro: Gyro,
    loop: LoopDesign,
    station: st.Station | None = None,
    which: list[str] | None = None,
    quick: bool = False,
    runner: runner_mod.Runner | None = None,
    progress: bool | None = None,
    max_steps: float = LAB_MAX_STEPS,
) -> LabResult:
    """Run the named tests (default all) as one batch of runs; their coefficients in order.

    Every test's runner tasks are submitted in one map, so that the runner keeps all workers busy
    and a killed lab resumes from its store.

    Parameters
    ----------
    gyro : Gyro
        the gyro tested
    loop : LoopDesign
        its rebalance loop
    station : Station, optional
        the station (default Station(): 45 degrees latitude, standard gravity)
    which : list of str, optional
        the tests by name (default every test of TESTS, in its order)
    quick : bool
        the quick forms: fewer positions, rates and frequencies, shorter runs
    runner : tdfg.runner.Runner, optional
        where the runs go (default: local processes, one per core)
    progress : bool, optional
        show a progress bar (default: on a terminal)
    max_steps : float
        refuse a lab of more physics steps than this before it starts (:func:`check_work`)

    Returns
    -------
    LabResult
        the coefficients of every test (SI, with standard errors, closed forms and tolerances), the
        details per test and the test conditions

    Raises
    ------
    LabError
        an unknown test name, a lab of more than `max_steps` steps, or a test's own refusal (see
        each test's analyse)
    """
    station = station or st.Station()
    which = check_names(list(which) if which is not None else names())
    per = {n: TESTS[n].tasks(gyro, loop, station, quick) for n in which}
    flat = [t for n in which for t in per[n]]
    check_work(gyro, station, flat, max_steps)
    results = runner_mod.run(flat, runner, "lab", progress)
    coefs: list[Coefficient] = []
    details: dict[str, Any] = {}
    k = 0
    for n in which:
        mine = results[k : k + len(per[n])]
        k += len(per[n])
        c, d = TESTS[n].analyse(gyro, loop, station, mine, quick)
        coefs += c
        details[n] = d
    conditions = {
        "gyro": gyro.name,
        "loop": loop.name,
        **station.conditions(),
        "tests": which,
        "runs": len(flat),
        "quick": quick,
    }
    return LabResult(gyro.name, loop.name, coefs, details, conditions)

"""Scenarios: each composes the library into one experiment a user runs first.

A registry in the manner of a task suite: ``ALL`` lists every scenario (name, one-line summary,
tags, run function); ``load(name)`` returns one; ``names(tag)`` filters by tag. Each run function
has the signature ``run(out, rrd=None, gyro_spec="sdg1", quick=False, progress=None) -> dict``:
it writes ``NAME.json``, ``NAME.csv`` and, where asked, the replay ``NAME.rrd`` into ``out`` and
returns the result with a printable ``table``. Run one with ``tdfg scenario NAME`` or
``python scenarios/NAME.py``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

from tdfg.errors import TdfgValueError


class ScenarioError(TdfgValueError):
    """Unknown scenario name or tag."""


@dataclass(frozen=True)
class Scenario:
    """One registered scenario: `module` is imported on first use (scenarios import heavy parts)."""

    name: str
    summary: str
    tags: tuple[str, ...]
    module: str

    @property
    def run(self) -> Callable[..., dict]:
        return importlib.import_module(self.module).run

    @property
    def doc(self) -> str:
        return importlib.import_module(self.module).__doc__ or self.summary


ALL: tuple[Scenario, ...] = (
    Scenario(
        "tuning_sweep",
        "free precession and closed-loop drift from 0.9 to 1.1 x the tuned speed",
        ("tuning", "closed-loop"),
        "tdfg.scenarios.tuning_sweep",
    ),
    Scenario(
        "gimbal_count",
        "1 to 4 gimbals and their spacings: the 2N wobble and the output ripple",
        ("gimbals", "open-loop", "closed-loop"),
        "tdfg.scenarios.gimbal_count",
    ),
    Scenario(
        "bandwidth",
        "the report's 25 Hz and 50 Hz loops under one angular vibration",
        ("loop", "closed-loop"),
        "tdfg.scenarios.bandwidth",
    ),
    Scenario(
        "coning",
        "coning of 2 mrad half-angle at 2 to 40 Hz: indicated against true coning",
        ("coning", "closed-loop", "system"),
        "tdfg.scenarios.coning",
    ),
    Scenario(
        "helicopter",
        "the report's Tables 5.2-2/5.2-3: two-gyro strapdown system in the CH-46C, spectral and multibody",
        ("system", "environment", "closed-loop"),
        "tdfg.scenarios.helicopter",
    ),
    Scenario(
        "bandwidth_trade",
        "is a wider loop better? total system drift against loop bandwidth in the CH-46C environment",
        ("loop", "trade", "system", "closed-loop"),
        "tdfg.scenarios.bandwidth_trade",
    ),
    Scenario(
        "lab",
        "the virtual test lab: multi-position, rate table, response, tuning, vibration; the spec sheet",
        ("lab", "closed-loop"),
        "tdfg.scenarios.lab",
    ),
)

NAMES: tuple[str, ...] = tuple(s.name for s in ALL)


def load(name: str) -> Scenario:
    """The scenario called `name`; raises ScenarioError naming the known ones."""
    for s in ALL:
        if s.name == name:
            return s
    raise ScenarioError(f"unknown scenario {name!r}; known: {', '.join(NAMES)}")


def names(tag: str | None = None) -> tuple[str, ...]:
    """Names of the scenarios carrying `tag` (all when None)."""
    return tuple(s.name for s in ALL if tag is None or tag in s.tags)

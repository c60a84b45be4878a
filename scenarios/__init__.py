"""Scenario scripts: each composes tdfg modules into one experiment a user runs first.

Run one with ``tdfg scenario NAME`` or ``python scenarios/NAME.py``; each writes JSON, CSV and an
.rrd replay into its output folder (default ``out/NAME``) and prints a short table.
"""

from __future__ import annotations

import importlib

NAMES = ("tuning_sweep", "gimbal_count", "bandwidth", "coning")


def load(name: str):
    if name not in NAMES:
        raise KeyError(f"unknown scenario {name!r}; known: {', '.join(NAMES)}")
    return importlib.import_module(f"scenarios.{name}")

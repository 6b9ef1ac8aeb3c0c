"""Scenario files: TOML, validated into frozen specifications (SI units, radians)."""

from seamujoco.scenario.load import load_scenario, scenario_from_dict
from seamujoco.scenario.schema import (
    ConstantsSpec,
    CurrentSpec,
    EnvironmentSpec,
    Scenario,
    SeaSpec,
    WindSpec,
)

__all__ = [
    "ConstantsSpec",
    "CurrentSpec",
    "EnvironmentSpec",
    "Scenario",
    "SeaSpec",
    "WindSpec",
    "load_scenario",
    "scenario_from_dict",
]

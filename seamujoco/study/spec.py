"""Study files (TOML): a base scenario, sweep axes, criteria and outputs.

    base = "paper_wavezone_hs1_tp7.toml"      # relative to the study file
    title = "splash zone"
    [overrides]                               # applied to every case
    duration_s = 120.0
    [sweep]
    mode = "grid"                             # every combination of the axes; or "list"
    axes = { "sea.hs_m" = [1.0, 2.0], "sea.tp_s" = [7.0, 10.0], seed = [1, 2, 3] }
    # mode = "list": cases = [{ "sea.hs_m" = 1.0, "sea.tp_s" = 7.0 }, ...]
    [criteria]
    slack_fraction = 0.1                      # min sling tension >= 10 % of the static one
    safe_working_load_N = 1.5e5               # max wire tension <= SWL
    max_daf = 1.3                             # optional
    max_slamming_N = 5.0e4                    # optional

Axis keys are dotted paths into the scenario's tables ("schedule.0.speed_m_s" indexes a
list), with the scenario file's units (``_deg`` in degrees).
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from seamujoco.errors import InputError
from seamujoco.scenario.load import (
    format_validation_error,
    read_scenario_toml,
    read_toml,
    require_runnable,
    scenario_from_dict,
)
from seamujoco.scenario.schema import Range, Scenario

MAX_CASES = 10000


class _Settings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


class SweepSettings(_Settings):
    mode: Literal["grid", "list"] = "grid"
    axes: dict[str, list[Any]] = {}
    cases: list[dict[str, Any]] = []

    @model_validator(mode="after")
    def _consistent(self) -> SweepSettings:
        if self.mode == "grid" and not self.axes:
            raise ValueError("axes: a grid sweep needs at least one axis")
        if self.mode == "grid" and self.cases:
            raise ValueError("cases: only for mode 'list' (a grid is given by its axes)")
        if self.mode == "list" and not self.cases:
            raise ValueError("cases: a list sweep needs at least one case")
        if self.mode == "list" and self.axes:
            raise ValueError("axes: only for mode 'grid' (a list gives its cases)")
        for key, values in self.axes.items():
            if not values:
                raise ValueError(f"axes.{key}: needs at least one value")
        return self


class CriteriaSettings(_Settings):
    slack_fraction: Range(0.0, 1.0) = 0.1
    safe_working_load_N: Range(0.0, 1.0e9, above=True) | None = None
    max_daf: Range(1.0, 100.0, above=True) | None = None
    max_slamming_N: Range(0.0, 1.0e9, above=True) | None = None
    no_hull_contact: bool = False
    """Whether a case group fails where any seed's payload touched the hull (off the deck)."""
    max_landing_velocity_m_s: Range(0.0, 100.0, above=True) | None = None
    """The payload's most probable speed on touching the seabed or deck; a case group where
    it did not land fails this criterion."""
    max_position_offset_m: Range(0.0, 1.0e4, above=True) | None = None
    """The DP's position limit: the most probable largest horizontal distance of the vessel
    from its set point (summary's max_position_offset_m, from the statistics' start)."""


class StudyOutputSettings(_Settings):
    heatmap_metric: Literal["dynamic_amplification_factor", "max_wire_tension_N",
                            "min_sling_tension_N", "max_slamming_force_N",
                            "landing_velocity_m_s"] = \
        "dynamic_amplification_factor"
    plots: bool = True
    capability_axis: Literal["current.speed_m_s", "sea.hs_m", "wind.speed_m_s"] | None = None
    """The DP capability (capability.csv, capability.png): the largest value of this swept
    axis that every smaller one of the sweep passes (with max_position_offset_m: the largest
    current, Hs or wind held within the position limit), for each combination of the other
    axes (dp.jets = [false, true]: with and without level 4)."""


class StudySettings(_Settings):
    base: Annotated[str, Field(min_length=1, max_length=4096)]
    title: Annotated[str, Field(max_length=200)] = ""
    overrides: dict[str, Any] = {}
    sweep: SweepSettings
    criteria: CriteriaSettings = CriteriaSettings()
    output: StudyOutputSettings = StudyOutputSettings()

    @model_validator(mode="after")
    def _capability_swept(self) -> StudySettings:
        axis = self.output.capability_axis
        if axis is not None and self.sweep.mode == "grid" and axis not in self.sweep.axes:
            raise ValueError(f"output.capability_axis: {axis!r} is not an axis of the sweep")
        return self


def set_path(data: dict, path: str, value: Any) -> None:
    """data["a"]["b"][0]["c"] = value for path "a.b.0.c" (tables created as needed)."""
    keys = path.split(".")
    node = data
    for key, nxt in itertools.pairwise(keys):
        if isinstance(node, list):
            node = node[int(key)]
            continue
        if key not in node:
            node[key] = [] if nxt.isdigit() else {}
        node = node[key]
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def canonical_path(data: dict, path: str) -> str:
    """The path with each list index as the position it selects in ``data`` ("schedule.-2"
    of a 3-event schedule is "schedule.1"): two paths to one value are then one string.
    Indices past a list's end and names not in ``data`` are left as written."""
    out, node = [], data
    for key in path.split("."):
        if isinstance(node, list):
            try:
                index = int(key)
            except ValueError:
                return ".".join([*out, *path.split(".")[len(out):]])
            if -len(node) <= index < len(node):
                index %= len(node)
                out.append(str(index))
                node = node[index]
                continue
            out.append(key)
            node = None
        else:
            out.append(key)
            node = node.get(key) if isinstance(node, dict) else None
    return ".".join(out)


def _distinct_keys(data: dict, keys, where: str) -> None:
    """Refuse two keys that name one value of the scenario (both would be set, one lost)."""
    seen: dict[str, str] = {}
    for key in keys:
        canonical = canonical_path(data, key)
        if canonical in seen:
            raise InputError(f"{where}: {seen[canonical]!r} and {key!r} name the same scenario "
                             f"key ({canonical}); each case would run with only one of them")
        seen[canonical] = key


class Case(BaseModel):
    """One case: its index, the swept values, the scenario (validated) and its digest."""

    model_config = ConfigDict(arbitrary_types_allowed=True, frozen=True)
    index: int
    values: dict[str, Any]
    scenario: Scenario
    name: str


def load_study(path) -> tuple[StudySettings, list[Case]]:
    """Read and validate a study and every one of its cases (one-line errors naming the case
    and the key)."""
    path = Path(path)
    raw = read_toml(path, "study")
    try:
        spec = StudySettings.model_validate(raw)
    except ValidationError as exc:
        raise InputError(f"{path.name}: {format_validation_error(exc, raw, StudySettings)}") from None
    base_path = (path.parent / spec.base).resolve()
    base = read_scenario_toml(base_path)
    for key, value in spec.overrides.items():
        set_path(base, key, value)
    grid = spec.sweep.mode == "grid"
    count = math.prod(len(v) for v in spec.sweep.axes.values()) if grid else len(spec.sweep.cases)
    if count > MAX_CASES:
        raise InputError(f"{path.name}: sweep: {count} cases; a study has at most {MAX_CASES}")
    if grid:
        keys = list(spec.sweep.axes)
        _distinct_keys(base, keys, f"{path.name}: sweep.axes")
        combos = [dict(zip(keys, combo, strict=True))
                  for combo in itertools.product(*spec.sweep.axes.values())]
    else:
        combos = [dict(c) for c in spec.sweep.cases]
        for i, values in enumerate(combos):
            _distinct_keys(base, values, f"{path.name}: sweep.cases.{i}")
    cases = []
    for i, values in enumerate(combos):
        data = copy.deepcopy(base)
        try:
            for key, value in values.items():
                set_path(data, key, value)
        except (KeyError, IndexError, ValueError, TypeError):
            raise InputError(f"{path.name}: case {i}: {key!r} is not a path into the "
                             f"scenario") from None
        scenario = scenario_from_dict(data, f"{path.name}: case {i} ({values})")
        require_runnable(scenario, f"{path.name}: case {i}")
        digest = hashlib.sha256(json.dumps(values, sort_keys=True, default=str).encode())
        cases.append(Case(index=i, values=values, scenario=scenario,
                          name=f"case_{i:04d}_{digest.hexdigest()[:8]}"))
    return spec, cases

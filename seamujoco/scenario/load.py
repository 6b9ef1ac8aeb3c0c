"""Loading scenario files: TOML, ``include`` of base files, validation with one-line errors."""

from __future__ import annotations

import json
import math
import stat
import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from seamujoco.errors import InputError
from seamujoco.scenario.schema import Scenario


def _merge(base: dict, override: dict) -> dict:
    """Tables merge key by key; any other value in ``override`` replaces the base's."""
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


MAX_FILE_BYTES = 1 << 20
"""The largest scenario or study file read (1 MiB; the largest shipped is a few kB)."""
MAX_INCLUDE_DEPTH = 16


def read_toml(path: Path, what: str = "scenario") -> dict:
    """The tables of a TOML file, refusing (one line) what is not a regular UTF-8 text file
    of at most MAX_FILE_BYTES: devices, FIFOs and folders are never opened."""
    try:
        info = path.stat()
    except FileNotFoundError:
        raise InputError(f"{what}: file not found: {path}") from None
    except OSError as exc:
        raise InputError(f"{what}: {path}: cannot be read: {exc.strerror}") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"{what}: {path} is a folder, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{what}: {path} is not a regular file (a device, FIFO or socket)")
    if info.st_size > MAX_FILE_BYTES:
        raise InputError(f"{what}: {path.name} is {info.st_size} bytes; a scenario or study "
                         f"file has at most {MAX_FILE_BYTES} bytes")
    try:
        with path.open("rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise InputError(f"{what}: {path}: cannot be read: {exc.strerror}") from None
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InputError(f"{path.name}: is UTF-16 text; TOML files are UTF-8 (save it as UTF-8)")
    if b"\x00" in raw:
        raise InputError(f"{path.name}: is a binary file, not TOML text")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path.name}: is not UTF-8 text (byte {exc.start}); TOML files are "
                         "UTF-8") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path.name}: not valid TOML: {exc}") from None
    except RecursionError:
        raise InputError(f"{path.name}: arrays or tables nested too deeply") from None


def _leaves(table: dict, prefix: str = ""):
    """(dotted key, value) of every value that is not a table, depth first."""
    for key, value in table.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def read_scenario_toml(path: Path, chain: tuple[Path, ...] = (),
                       sources: dict[str, Path] | None = None) -> dict:
    """The merged tables of a scenario file and its includes (not yet validated). Where
    ``sources`` is given it receives {dotted key: file} of the value each file gave, in the
    order they merge (a later file's replaces an earlier one's; a list is one value)."""
    path = path.resolve()
    if path in chain:
        cycle = " -> ".join(p.name for p in (*chain, path))
        raise InputError(f"{chain[-1].name}: include = {path.name!r}: includes form a cycle "
                         f"({cycle})")
    if len(chain) >= MAX_INCLUDE_DEPTH:
        raise InputError(f"{chain[-1].name}: include = {path.name!r}: more than "
                         f"{MAX_INCLUDE_DEPTH} levels of includes")
    data = read_toml(path, f"{chain[-1].name}: include" if chain else "scenario")
    _anchor_part_files(data, path.parent)
    includes = data.pop("include", [])
    if isinstance(includes, str):
        includes = [includes]
    if not isinstance(includes, list) or not all(isinstance(i, str) for i in includes):
        raise InputError(f"{path.name}: include = {_fmt(includes)}: must be a file name or a "
                         "list of file names")
    merged: dict = {}
    for name in includes:
        merged = _merge(merged, read_scenario_toml(path.parent / name, (*chain, path),
                                                   sources))
    if sources is not None:
        sources.update((key, path) for key, _ in _leaves(data))
    return _merge(merged, data)


def _anchor_part_files(data: dict, folder: Path) -> None:
    """The files a scenario names (a payload part's mesh ``file``, the vessel's ``mesh_file``
    and ``database``) are relative to the scenario file that names them: made absolute here,
    so that an including file, a run's scenario.json and a render find them."""

    def anchor(table: dict, key: str) -> None:
        if isinstance(table.get(key), str) and not Path(table[key]).is_absolute():
            table[key] = str((folder / table[key]).resolve())

    payload, vessel = data.get("payload"), data.get("vessel")
    parts = payload.get("parts") if isinstance(payload, dict) else None
    for part in parts if isinstance(parts, list) else []:
        if isinstance(part, dict):
            anchor(part, "file")
    if isinstance(vessel, dict):
        anchor(vessel, "mesh_file")
        anchor(vessel, "database")


def effective_scenario_lines(path: str | Path) -> list[str]:
    """The effective scenario of a file, one ``key = value`` line each (keys as in the file,
    degrees in ``_deg`` keys), each value set by a file followed by the file it came from
    and each other by ``(default)``: what an ``include`` brought in shows where from."""
    from seamujoco.scenario.schema import to_input_dict

    p = Path(path)
    sources: dict[str, Path] = {}
    scenario = scenario_from_dict(read_scenario_toml(p, sources=sources), p.name)
    data = to_input_dict(scenario)
    for key in list(data):
        value = data[key]
        if isinstance(value, list) and value and isinstance(value[0], dict):
            data[key] = {str(i): item for i, item in enumerate(value)}
    lines = []
    for dotted, value in _leaves(data):
        origin = sources.get(dotted)
        if origin is None:  # a value inside a list of tables (the schedule, thrusters)
            origin = next((sources[k] for k in sources if dotted.startswith(k + ".")), None)
        where = f"  # {_shown_path(origin)}" if origin is not None else "  # (default)"
        lines.append(f"{dotted} = {json.dumps(value)}{where}")
    return lines


def _shown_path(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _value_at(data: Any, loc: tuple) -> Any:
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _fields_of(model: type[BaseModel], loc: tuple) -> list[str] | None:
    """The keys allowed in the table at ``loc``."""
    for part in loc:
        if isinstance(part, int):
            continue
        field = next((f for n, f in model.model_fields.items() if (f.alias or n) == part), None)
        if field is None:
            return None
        ann = field.annotation
        candidates = [ann, *getattr(ann, "__args__", ())]
        sub = next((c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)),
                   None)
        if sub is None:
            return None
        model = sub
    return [f.alias or n for n, f in model.model_fields.items()]


def _fmt(value: Any) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if isinstance(value, str):
        return repr(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _dotted(path: tuple) -> str:
    """A key's path as the file writes it: a.b.c, a part that is not a bare key (a space, a
    newline, any control character) quoted as TOML quotes it, so that the error stays one
    line."""
    parts = []
    for part in path:
        text = str(part)
        bare = text and all(c.isascii() and (c.isalnum() or c in "_-") for c in text)
        parts.append(text if bare else json.dumps(text, ensure_ascii=False))
    return ".".join(parts)


def format_validation_error(exc: ValidationError, data: dict, model: type[BaseModel]) -> str:
    """One line: ``key = value: rule`` for the first problem (and how many more there are)."""
    err = exc.errors()[0]
    loc = tuple(err["loc"])
    kind = err["type"]
    msg = err["msg"]
    if kind == "value_error" and msg.startswith("Value error, "):
        # model-level rules are written as "key: rule"
        msg = msg.removeprefix("Value error, ")
        key, _, rule = msg.partition(": ")
        path = (*loc, *key.split("."))
        dotted = _dotted(path)
        value = _value_at(data, path)
        text = f"{dotted}: {rule}" if value is None else f"{dotted} = {_fmt(value)}: {rule}"
    else:
        dotted = _dotted(loc)
        value = _value_at(data, loc)
        if kind == "extra_forbidden":
            allowed = _fields_of(model, loc[:-1])
            rule = "unknown key" + (f" (allowed: {', '.join(allowed)})" if allowed else "")
        elif kind == "missing":
            rule = "required key is missing"
        else:
            rule = msg.replace("Input should be ", "must be ")
            rule = rule[0].lower() + rule[1:]
        text = f"{dotted}: {rule}" if kind == "missing" else f"{dotted} = {_fmt(value)}: {rule}"
    more = len(exc.errors()) - 1
    if more:
        text += f" (and {more} more problem{'s' if more > 1 else ''})"
    return text


def scenario_from_dict(data: dict, source: str = "scenario") -> Scenario:
    """Validate a scenario given as a dict (as read from TOML); raises InputError."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise InputError(f"{source}: {format_validation_error(exc, data, Scenario)}") from None


def load_scenario(path: str | Path) -> Scenario:
    """Read, merge the includes of, and validate a scenario file; raises InputError."""
    p = Path(path)
    return scenario_from_dict(read_scenario_toml(p), p.name)


def require_runnable(scenario: Scenario, source: str) -> None:
    """A scenario to run must say how long and in what sea: an empty file would otherwise
    run 30 s of calm-water defaults that nobody asked for."""
    for key, what in (("duration_s", "the simulated time, s"),
                      ("sea", 'a [sea] table (spectrum = "none" for calm water)')):
        if key not in scenario.model_fields_set:
            raise InputError(f"{source}: {key}: required to run ({what})")

"""The fingerprint verdict on a co-simulation run by another engine (``seamujoco
cosim-check``): the system's levels detected from its structure, as ``seamujoco cosim`` does,
and the fingerprints every model reported read from that engine's CSV results, judged by the
same rule (seamujoco.cosim.run.fingerprint_verdict).

The results are CSV files with a header row, in one of the layouts engines write:

- one file per simulator, named after it: ``lift.csv`` (seamujoco cosim), or
  ``lift_20261218_092259_008166.csv`` (OSP cosim's file observer, libcosim's
  ``create_to_dir``; also the OSP command line's ``cosim run``), its columns the variables;
- one file for the whole system, its columns ``lift::environment_fingerprint_used`` (ecos's
  CSV writer, which may add a type in brackets, ``[STR]``) or
  ``lift.environment_fingerprint_used``.

A model's fingerprint is the value in the last row of its column: a consumer whose received
content changed says so there and keeps saying it.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

from seamujoco.cosim.run import FINGERPRINT_PORTS, detect_levels, fingerprint_verdict, read_structure
from seamujoco.errors import InputError
from seamujoco.io.files import naming_failures

_SUFFIX = re.compile(r"\s*\[[^\]]*\]\s*$")  # "[STR]", " [m/s]": a type or a unit after a name
MAX_FILES = 1000


def _last_row(path: Path) -> tuple[list[str], list[str]]:
    """The header and the last row of a CSV file."""
    with naming_failures(path), path.open(newline="", encoding="utf-8", errors="replace") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError(f"{path}: empty, no header row") from None
        except csv.Error as exc:
            raise InputError(f"{path}: not CSV ({exc})") from None
        last = None
        try:
            for row in reader:
                if row:
                    last = row
        except csv.Error as exc:
            raise InputError(f"{path}: not CSV ({exc})") from None
    if last is None:
        raise InputError(f"{path}: has a header and no rows (the run took no step)")
    return [_SUFFIX.sub("", name).strip() for name in header], last


def _owner(stem: str, simulators) -> str | None:
    """The simulator a per-simulator file is named after (its name, or name_timestamp)."""
    found = [n for n in simulators if stem == n or stem.startswith(f"{n}_")]
    return max(found, key=len) if found else None


def read_results(results: Path, simulators) -> dict[str, dict[str, str]]:
    """The FINGERPRINT_PORTS values each simulator reported last, from the CSV file or the
    folder of CSV files ``results`` (the layouts of the module's docstring)."""
    results = Path(results)
    if results.is_dir():
        files = sorted(p for p in results.iterdir() if p.suffix.lower() == ".csv" and p.is_file())
    elif results.is_file():
        files = [results]
    else:
        raise InputError(f"RESULTS {results}: no such file or folder")
    if not files:
        raise InputError(f"RESULTS {results}: holds no .csv file")
    if len(files) > MAX_FILES:
        raise InputError(f"RESULTS {results}: holds {len(files)} .csv files, more than "
                         f"{MAX_FILES}; give the run's own folder")
    found: dict[str, dict[str, str]] = {}
    for path in files:
        header, last = _last_row(path)
        owner = _owner(path.stem, simulators)
        for column, name in enumerate(header):
            if column >= len(last):
                break
            sim, port = owner, name
            for separator in ("::", "."):
                head, _, tail = name.partition(separator)
                if tail and head in simulators:
                    sim, port = head, tail
                    break
            if sim is not None and port in FINGERPRINT_PORTS:
                found.setdefault(sim, {})[port] = last[column].strip()
    return found


def check_results(system: Path, results: Path) -> dict:
    """The verdict of ``seamujoco cosim`` on another engine's run of the system in the
    folder ``system`` (its OspSystemStructure.xml and FMUs): status ("completed" where
    every model used the shared environment, else "failed" with the models), levels and
    fingerprints. A consumer of the environment whose fingerprint is missing from the
    results is refused in one line: the engine must record that string output."""
    structure = read_structure(system)
    levels = detect_levels(structure)
    fingerprints = read_results(results, set(structure.simulators))
    env = levels["environment"]
    if "fingerprint" not in fingerprints.get(env, {}):
        raise InputError(f"RESULTS {results}: no column of the environment's {env}.fingerprint "
                         "(record the string outputs of every model)")
    for name, model in levels["models"].items():
        if model["level"] is not None and "environment_fingerprint_used" not in \
                fingerprints.get(name, {}):
            raise InputError(f"RESULTS {results}: no column of {name}."
                             "environment_fingerprint_used (record the string outputs of "
                             "every model)")
    return fingerprint_verdict(structure, levels, fingerprints)

"""Level 4's cost (issue 33): the paper's lowering with its four thrusters, [dp] jets on beside
the same run with jets off, in one process, alternated (off, on, off, on, ...) so that the
machine's noise falls on both alike.

    .venv/bin/python bench/bench_jets.py [SCENARIO] [--repeats N] [--duration S]

Prints each run's stepping CPU seconds (summary.json's cpu_s: the step loop, the model build
and the outputs left out) and simulated seconds per CPU second, and the ratio of the best
jets-on run to the best jets-off run (issue 33: jets add at most 10 %).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from seamujoco import load_scenario
from seamujoco.runs import runner

ROOT = Path(__file__).resolve().parents[1]


def stepping_cpu(sc, jets: bool) -> float:
    """The stepping CPU seconds of a run of ``sc`` with [dp] jets = ``jets``."""
    case = sc.model_copy(update={"dp": sc.dp.model_copy(update={"jets": jets})})
    with tempfile.TemporaryDirectory() as out:
        result = runner.run(case, Path(out), plots=False, progress=False)
        if result.status != "completed":
            raise SystemExit(f"the run with jets = {jets} ended {result.status}")
        return result.summary["cpu_s"]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" /
                                                          "paper_lowering_hs1_tp7.toml"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=None,
                        help="simulated seconds (default: the scenario's)")
    args = parser.parse_args()
    sc = load_scenario(args.scenario)
    if args.duration is not None:
        sc = sc.model_copy(update={"duration_s": args.duration})
    print(f"{sc.title}: {sc.duration_s:g} s, {len(sc.vessel.thrusters)} thrusters")
    stepping_cpu(sc.model_copy(update={"duration_s": 1.0}), True)  # compiled, off the clock
    times: dict[bool, list[float]] = {False: [], True: []}
    for _ in range(args.repeats):
        for jets in (False, True):
            cpu = stepping_cpu(sc, jets)
            times[jets].append(cpu)
            print(f"  jets {'on ' if jets else 'off'}: {cpu:7.2f} CPU s "
                  f"({sc.duration_s / cpu:6.1f} simulated s per CPU s)")
    best = {jets: min(values) for jets, values in times.items()}
    print(f"best: off {best[False]:.2f} CPU s, on {best[True]:.2f} CPU s: jets add "
          f"{100 * (best[True] / best[False] - 1):+.1f} % (issue 33: at most +10 %)")


if __name__ == "__main__":
    main()

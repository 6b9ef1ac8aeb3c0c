"""The lift from deck to seabed against the paper's lowering (issue 31's speed goal).

    .venv/bin/python bench/bench_deck_to_seabed.py

Runs scenarios/deck_to_seabed.toml (the construction vessel, its knuckle-boom crane, the
60 t suction anchor with its interior water, deck contact, two tuggers, 480 s) and the
paper's 1200 s lowering (scenarios/paper_lowering_hs1_tp7.toml) in this process, each the
best of two runs, and prints the CPU seconds each needs per simulated second (the whole run:
model build, start, stepping, outputs without plots) and their ratio. Goal: the deck to
seabed lift at most 2 x the paper lowering's CPU per simulated second.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from seamujoco import load_scenario
from seamujoco.runs import runner

ROOT = Path(__file__).resolve().parents[1]
CASES = ("paper_lowering_hs1_tp7", "deck_to_seabed")


def cpu_per_simulated_second(name: str, repeats: int = 2) -> tuple[float, float]:
    """(best CPU s per simulated s, the simulated s) of a ready scenario's run."""
    sc = load_scenario(ROOT / "scenarios" / f"{name}.toml")
    best = float("inf")
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as out:
            cpu0 = time.process_time()
            result = runner.run(sc, out, plots=False, progress=False)
            cpu = time.process_time() - cpu0
        if result.status != "completed":
            raise SystemExit(f"{name}: {result.status}")
        best = min(best, cpu / sc.duration_s)
    return best, sc.duration_s


def main() -> None:
    figures = {name: cpu_per_simulated_second(name) for name in CASES}
    for name, (per_second, simulated) in figures.items():
        print(f"{name:<26} {simulated:6.0f} s simulated: {1e3 * per_second:7.2f} ms CPU per "
              f"simulated s ({per_second * simulated:5.1f} CPU s)")
    ratio = figures["deck_to_seabed"][0] / figures["paper_lowering_hs1_tp7"][0]
    print(f"deck to seabed / paper lowering: {ratio:.2f} x (goal <= 2)")


if __name__ == "__main__":
    main()

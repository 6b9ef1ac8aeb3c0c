"""CPU seconds of a scenario co-simulated in OSP cosim (environment, vessel with DP, lift as
FMUs, 0.01 s communication step; default the paper's 120 s wave-zone case) against the
monolithic ``seamujoco run`` of the same scenario, in the same script on the same machine.
Issue 32's goal is for the 1200 s lowering (scenarios/paper_lowering_hs1_tp7.toml): <= 60 CPU
s (5 x the monolithic run), bar <= 120. (The paper's co-simulation needed 1006 CPU-s for it.)

    python bench/bench_cosim.py [SCENARIO] [--duration S]
"""

import os

# as seamujoco run and seamujoco cosim have it (seamujoco.cli.main), before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yardstick

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("scenario", nargs="?",
                        default=str(ROOT / "scenarios" / "paper_wavezone_hs1_tp7.toml"))
    parser.add_argument("--duration", type=float, default=None)
    args = parser.parse_args()
    import seamujoco
    from seamujoco.cosim.build import system

    sc = seamujoco.load_scenario(args.scenario)
    if args.duration:
        sc = sc.model_copy(update={"duration_s": args.duration})
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cpu = time.process_time()
        mono = seamujoco.run(sc, tmp / "mono", plots=False)
        mono_cpu = time.process_time() - cpu
        system(sc, tmp / "system")
        extra = ["--duration", str(args.duration)] if args.duration else []
        subprocess.run([sys.executable, "-m", "seamujoco", "cosim", str(tmp / "system"),
                        "--out", str(tmp / "cosim"), *extra], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        co = json.loads((tmp / "cosim" / "summary.json").read_text())
    print(f"simulated {sc.duration_s:g} s")
    print(f"monolithic run: {mono.summary['cpu_s']:.1f} CPU s stepping "
          f"({mono_cpu:.1f} CPU s with the build)")
    print(f"co-simulation : {co['cpu_s']:.1f} CPU s stepping in OSP cosim "
          f"(status {co['status']}, level {co['cosimulation_level']['level']})")
    print(f"split cost    : {co['cpu_s'] / mono.summary['cpu_s']:.2f} x the monolithic stepping")


if __name__ == "__main__":
    main()
    print(yardstick.report())  # this machine against the one of the goals

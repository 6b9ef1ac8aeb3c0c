"""Frames per second of ``seamujoco render`` with OSMesa on this machine (issue 7).

    .venv/bin/python bench/bench_render.py

Runs scenarios/quick.toml once, then renders 6 s of it at 30 fps (180 frames) at 640x480
and 1280x720, with 1 and 2 drawing processes: the sea surface update, the drawing, the
overlay and the H.264 encoding all included, start-up (model build, GL context) too.
Goal: >= 10 frames/s at 1280x720. Printed: frames per second overall, and after the start-up
(worker processes importing, building the model and opening their GL contexts, ~3 s).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "osmesa")

import yardstick

from seamujoco import run
from seamujoco.render import RenderOptions, render

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        run(ROOT / "scenarios" / "quick.toml", out / "run", plots=False, progress=False)
        print(f"MUJOCO_GL={os.environ['MUJOCO_GL']}, 180 frames (6 s at 30 fps) of quick.toml")
        for width, height in ((640, 480), (1280, 720)):
            for workers in (1, 2):
                done = render(out / "run", out / "bench.mp4",
                              RenderOptions(width=width, height=height, start=8.0, end=14.0,
                                            workers=workers), progress=False)
                print(f"  {width}x{height}, {workers} process(es): {done['fps_drawn']:5.1f} "
                      f"frames/s overall ({done['seconds']:.1f} s), "
                      f"{done['fps_after_startup']:5.1f} after start-up")


if __name__ == "__main__":
    main()
    print(yardstick.report())  # this machine against the one of the goals

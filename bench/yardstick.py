"""The yardstick of the benchmarks (issue 18): how fast this machine steps MuJoCo.

A bare ``mj_step`` of a fixed chain of 10 bodies, each 0.5 m below the last on one ball
joint, with a capsule of radius 0.02 m from its joint 0.5 m down; MuJoCo's default options.
Best of 7 x 5000 steps of process time. The issue's goals are set for a machine whose
yardstick is 13.5 us: scale a figure by (13.5 / yardstick) to compare it with them.

    .venv/bin/python bench/yardstick.py
"""

from __future__ import annotations

import time

import mujoco

REFERENCE_US = 13.5
"""The yardstick of the machine the issue's goals were measured on."""


def chain_xml(bodies: int = 10, link: float = 0.5, radius: float = 0.02) -> str:
    xml = ""
    for _ in range(bodies):
        xml = (f'<body pos="0 0 -{link}"><joint type="ball"/>'
               f'<geom type="capsule" fromto="0 0 0 0 0 -{link}" size="{radius}"/>'
               f"{xml}</body>")
    return f"<mujoco><worldbody>{xml}</worldbody></mujoco>"


def yardstick_us(steps: int = 5000, repeats: int = 7) -> float:
    """Microseconds of process time per bare mj_step of the chain, best of ``repeats``."""
    model = mujoco.MjModel.from_xml_string(chain_xml())
    data = mujoco.MjData(model)
    best = float("inf")
    for _ in range(repeats):
        mujoco.mj_resetData(model, data)
        t0 = time.process_time()
        for _ in range(steps):
            mujoco.mj_step(model, data)
        best = min(best, (time.process_time() - t0) / steps)
    return best * 1e6


def report() -> str:
    """One line for the other benchmarks to print beside their figures."""
    us = yardstick_us()
    return (f"yardstick: {us:.1f} us per bare mj_step of the 10-body chain (the goals are for "
            f"{REFERENCE_US} us: scale by {REFERENCE_US / us:.2f})")


if __name__ == "__main__":
    print(report())

"""Cost of the sea per physics step: microseconds per call of Environment.kinematics.

    .venv/bin/python bench/bench_kinematics.py

Goal (issue 2): <= 30 us for 24 components at 100 points, so that evaluating the sea for a
whole physics step costs less than the MuJoCo step itself (about 50 us). Timings on a shared
machine wander: the figures printed are the best of several repeats, and the ratio to a bare
MuJoCo step of a small model is measured in the same process for scale.
"""

from __future__ import annotations

import math

import numpy as np
import yardstick
from _timing import best_us

from seamujoco import Environment


def mujoco_step_us() -> float | None:
    try:
        import mujoco
    except ImportError:
        return None
    xml = """<mujoco><option timestep="0.005"/><worldbody>
      <body><freejoint/><geom type="box" size="18 4.8 1.35" mass="574000"/></body>
      <body pos="0 0 -5"><freejoint/><geom type="box" size="0.5 0.5 0.5" mass="5000"/></body>
    </worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    return best_us(lambda: mujoco.mj_step(model, data))


def main() -> None:
    rng = np.random.default_rng(0)
    print("Environment.kinematics: 24 wave components (JONSWAP Hs 2.5 m, Tp 10 s, cos2)")
    step = mujoco_step_us()
    for depth in (math.inf, 100.0):
        env = Environment.realise({"sea": {"hs_m": 2.5, "tp_s": 10.0, "components": 24,
                                           "water_depth_m": depth}})
        for n in (100, 1000):
            pts = np.column_stack([rng.uniform(-20, 20, n), rng.uniform(-5, 5, n),
                                   rng.uniform(-20, 2, n)])
            env.kinematics(pts, 0.0)  # compile and warm up
            t = [0.0]

            def call(env=env, pts=pts, t=t):
                t[0] += 0.005
                env.kinematics(pts, t[0])

            us = best_us(call, number=2000 if n == 100 else 300)
            water = "deep water" if math.isinf(depth) else f"depth {depth:g} m"
            ratio = f"  ({us / step:.2f} x a bare 2-body MuJoCo step)" if step else ""
            print(f"  {water:>14}, {n:5d} points: {us:8.1f} us/call, "
                  f"{us * 1e3 / (24 * n):5.2f} ns per point-component{ratio}")
    if step:
        print(f"  bare MuJoCo step of a 2-body model in this process: {step:.1f} us")


if __name__ == "__main__":
    main()
    print(yardstick.report())  # this machine against the one of the goals

"""Whether a model's time step is stable, found before a run from MuJoCo's own linearisation.

One step of the plant maps the state x = (q, q') to the next, x_{n+1} = A x_n + ...; MuJoCo
gives A by finite differences (mjd_transitionFD) with the loads of this instant held. A mode
whose eigenvalue lies outside the unit circle grows every step: the run would diverge. The
explicit parts of the step (rope and servo stiffness, the wire's lateral modes, whose
stiffness grows with its tension: omega ~ sqrt(12 T / mu) / l for a link of length l)
set the largest stable step; the loads' own stiffness (hydrostatics, added mass) is slow
and left out, and so are the contacts (solved implicitly within the step).
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from seamujoco.errors import InputError

GROWTH_LIMIT = 1.01
"""The largest |eigenvalue| of A taken as stable: stable models of the lift give 1.001-1.002
(the finite differences about a hanging, turning payload), unstable ones 1.5 and more."""


FD_STEP = 1e-8
"""The finite differences' step (m, rad, m/s): within a rope's stretch at the start (a short
stiff wire's, on the theta method, was 3.6e-7 m, and 1e-6 stepped across its slack limit,
where the force is not differentiable: a growth of 158 read for a stable model); centred
differences keep their error at 1e-8 of the derivatives."""


def step_growth(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, int]:
    """(|lambda|_max of the step's transition matrix, the dof that leads its mode) at the
    state of ``data`` (left as it was: the differences are taken on a copy)."""
    work = mujoco.MjData(model)
    mujoco.mj_copyData(work, model, data)
    n = 2 * model.nv + model.na
    a = np.zeros((n, n))
    # without the contacts: their forces are found implicitly with the step (MuJoCo keeps a
    # contact's time constant at two steps or more), and resting with friction they are not
    # differentiable: a cube at rest on a deck read as growing 187 times a step
    flags = model.opt.disableflags
    model.opt.disableflags = flags | mujoco.mjtDisableBit.mjDSBL_CONTACT
    try:
        mujoco.mjd_transitionFD(model, work, FD_STEP, True, a, None, None, None)
    finally:
        model.opt.disableflags = flags
    values, vectors = np.linalg.eig(a)
    k = int(np.argmax(np.abs(values)))
    dof = int(np.argmax(np.abs(vectors[: 2 * model.nv, k]).reshape(2, -1).max(axis=0)))
    return float(np.abs(values[k])), dof


def _cause(model: mujoco.MjModel, dof: int) -> str:
    body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.dof_bodyid[dof])) or ""
    if body.startswith("wire"):
        return (f"the wire, {body}, whose lateral modes stiffen with its tension (fewer, "
                "longer cable.segments also help)")
    if body in ("hook", "payload"):
        return f"the {body} on its ropes (slings.ea_N, cable.ea_N)"
    if body.startswith("crane"):
        return f"the crane's servo ({body})"
    return f"body {body or dof}"


def check_time_step(model: mujoco.MjModel, data: mujoco.MjData, dt: float,
                    build: Callable[[float], tuple[mujoco.MjModel, mujoco.MjData]]) -> None:
    """Refuse a step the model cannot take stably (InputError naming the largest stable
    ``solver.timestep_s`` found among dt x 0.8, 0.5, 0.4, 0.25, 0.2, 0.1, each checked on the
    model ``build(dt)`` makes for it), before anything runs."""
    growth, dof = step_growth(model, data)
    if growth <= GROWTH_LIMIT:
        return
    cause = _cause(model, dof)
    for factor in (0.8, 0.5, 0.4, 0.25, 0.2, 0.1):
        smaller = float(f"{dt * factor:.2g}")
        if step_growth(*build(smaller))[0] <= GROWTH_LIMIT:
            raise InputError(f"solver.timestep_s = {dt:g}: the model is unstable at this step "
                             f"(its fastest mode grows {growth:.3g} times a step, in {cause}); "
                             f"the largest stable step is about {smaller:g} s")
    raise InputError(f"solver.timestep_s = {dt:g}: the model is unstable at this step and at "
                     f"every step down to {dt * 0.1:.2g} s (its fastest mode grows "
                     f"{growth:.3g} times a step, in {cause})")


def unstable_remedy(model: mujoco.MjModel, dof: int | None) -> str:
    """A line for a run that diverged: the likely cause by the dof that went first."""
    if dof is None or not 0 <= dof < model.nv:
        return ("a smaller solver.timestep_s is the usual remedy (the start was stable: a "
                "snap load or a shorter wire may have stiffened it)")
    return (f"likely cause: {_cause(model, dof)}; a smaller solver.timestep_s is the usual "
            "remedy (the start was checked stable: a snap load or a shorter wire stiffens it)")

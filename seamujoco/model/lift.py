"""MjSpec builder of the lifting system (work in progress towards issue 4): crane on the
vessel, wire as a chain of links, hook, four slings and the payload.

Frames: the crane base is a named point of the vessel (the paper's offset (5.5, -4.5, 1.15) m
read in the vessel frame: x forward, y to port, z up from the reference point midship on the
calm waterline; 1.15 m lies just above the deck at 1.09 m). Slew turns about the vessel's z,
luff tilts the boom about the slewing frame's y (0 = horizontal, positive = boom up).

Wire: N rigid links joined by ball joints (bending free, negligible bending stiffness), hung
from the crane tip by a ball joint and an axial slide joint that carries the whole wire's
elasticity, stiffness EA / L and damping, in series with the rigid links: the stretch of a wire
under tension T is T L / EA wherever along it the compliance sits. The unstretched length L is
changed continuously by the winch (``set_wire_length``: all links lengthen while the axial
joint takes the difference back), so the tension does not jump. The hook hangs from the last
link; four slings run from the hook to the payload's top corners as tendons with a length
limit (one-way ropes: they go slack).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class LiftParameters:
    """SI units. crane_base (3,) in the vessel frame. The crane starts slewed to 0 (boom along
    the vessel's x) and luffed to 0 (boom horizontal); its servos hold the angles in
    ``data.ctrl`` (slew, luff), rad. The servos are stiff (see add_lift): command them as a
    crane driver does, with targets moving at the slewing / luffing speed (a 0.1 rad step of
    the target makes the step unstable)."""

    crane_base: tuple = (5.5, -4.5, 1.15)
    crane_height: float = 8.0
    boom_length: float = 5.0
    wire_length: float = 15.0
    segments: int = 10
    wire_diameter: float = 0.03
    wire_mass_per_length: float = 5.55
    wire_ea: float = 6.0e7
    wire_damping_ratio: float = 0.02
    hook_mass: float = 200.0
    sling_length: float = 2.0
    payload_size: tuple = (1.0, 1.0, 1.0)
    payload_mass: float = 5000.0


@dataclass(frozen=True)
class LiftHandles:
    tip_site: int
    wire_bodies: tuple
    wire_slide: int
    wire_slide_dof: int
    hook: int
    payload: int
    payload_dof: int
    slings: tuple
    sling_sensors: tuple


def add_lift(spec: mujoco.MjSpec, parent, p: LiftParameters) -> None:
    """Add crane, wire, hook, slings and payload; ``parent`` is the vessel body."""
    slew = parent.add_body(name="crane_slew", pos=list(p.crane_base))
    slew.add_joint(name="slew", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1], armature=1e5,
                   damping=1e5)
    slew.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, p.crane_height],
                  size=[0.3, 0, 0], mass=8000.0, contype=0, conaffinity=0)
    boom = slew.add_body(name="crane_boom", pos=[0, 0, p.crane_height])
    boom.add_joint(name="luff", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, -1, 0],
                   armature=1e5, damping=1e5)
    boom.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, p.boom_length, 0, 0],
                  size=[0.2, 0, 0], mass=3000.0, contype=0, conaffinity=0)
    boom.add_site(name="crane_tip", pos=[p.boom_length, 0, 0], size=[0.1, 0.1, 0.1])
    for name, joint in (("slew", "slew"), ("luff", "luff")):
        act = spec.add_actuator(name=f"{name}_servo", target=joint,
                                trntype=mujoco.mjtTrn.mjTRN_JOINT)
        # stiff servos: with kp = 1e8 N m/rad the luff servo alone gave the 5 m boom tip a
        # vertical stiffness kp / l^2 = 4e6 N/m, as soft as the wire, and lengthened the bounce
        act.set_to_position(kp=1e10, kv=2e9)

    # the wire hangs from the tip: world-vertical at rest whatever the boom angle
    seg = p.wire_length / p.segments
    mass = p.wire_mass_per_length * seg
    k = p.wire_ea / p.wire_length
    top = boom.add_body(name="wire_top", pos=[p.boom_length, 0, 0])
    top.add_joint(name="wire_swing", type=mujoco.mjtJoint.mjJNT_BALL, damping=0.0,
                  armature=0.01)
    # the axial damping acts on the stretch rate, not on the joint's velocity (which also
    # holds the paid-out speed): it is applied by ``axial_damping_force``, not by MuJoCo
    top.add_joint(name="wire_axial", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, -1],
                  stiffness=k, damping=0.0, armature=0.0)
    top.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.02, 0, 0], mass=1e-3, contype=0,
                 conaffinity=0)
    body = top
    for i in range(p.segments):
        link = body.add_body(name=f"wire_{i}", pos=[0, 0, 0] if i == 0 else [0, 0, -seg])
        if i > 0:
            link.add_joint(name=f"wire_ball_{i}", type=mujoco.mjtJoint.mjJNT_BALL,
                           armature=0.01)
        link.add_geom(name=f"wire_geom_{i}", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                      fromto=[0, 0, 0, 0, 0, -seg], size=[p.wire_diameter / 2, 0, 0],
                      mass=mass, contype=0, conaffinity=0)
        body = link
    hook = body.add_body(name="hook", pos=[0, 0, -seg])
    hook.add_joint(name="hook_ball", type=mujoco.mjtJoint.mjJNT_BALL, armature=0.01)
    hook.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.15, 0, 0], mass=p.hook_mass,
                  contype=0, conaffinity=0)
    hook.add_site(name="hook_point", pos=[0, 0, 0], size=[0.05, 0.05, 0.05])

    # the payload is a free body; place_payload puts it under the hook
    a, b, c = p.payload_size
    payload = spec.worldbody.add_body(name="payload")
    payload.add_freejoint(name="payload_free")
    payload.add_geom(name="payload_box", type=mujoco.mjtGeom.mjGEOM_BOX,
                     size=[a / 2, b / 2, c / 2], mass=p.payload_mass, rgba=[0.9, 0.8, 0.1, 1])
    payload.simple = 0
    for i, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1))):
        payload.add_site(name=f"corner_{i}", pos=[sx * a / 2, sy * b / 2, c / 2],
                         size=[0.03, 0.03, 0.03])
        tendon = spec.add_tendon(name=f"sling_{i}", limited=True, range=[0.0, p.sling_length],
                                 solref_limit=[0.01, 1.0], solimp_limit=[0.95, 0.99, 0.001,
                                                                            0.5, 2])
        tendon.wrap_site("hook_point")
        tendon.wrap_site(f"corner_{i}")
        spec.add_sensor(name=f"sling_tension_{i}", type=mujoco.mjtSensor.mjSENS_TENDONLIMITFRC,
                        objtype=mujoco.mjtObj.mjOBJ_TENDON, objname=f"sling_{i}")


def place_payload(model: mujoco.MjModel, data: mujoco.MjData, p: LiftParameters) -> None:
    """Put the payload at rest under the hook with the slings just taut (after mj_forward)."""
    mujoco.mj_forward(model, data)
    hook = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "hook")
    payload = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "payload")
    a, b, c = p.payload_size
    drop = math.sqrt(max(p.sling_length**2 - math.hypot(a / 2, b / 2) ** 2, 1e-6))
    q = model.jnt_qposadr[model.body_jntadr[payload]]
    data.qpos[q:q + 3] = data.xpos[hook] - np.array([0, 0, drop + c / 2])
    data.qpos[q + 3:q + 7] = [1, 0, 0, 0]
    mujoco.mj_forward(model, data)


def resolve(model: mujoco.MjModel, p: LiftParameters) -> LiftHandles:
    def bid(name):
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)

    slide = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "wire_axial")
    payload = bid("payload")
    return LiftHandles(
        tip_site=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "crane_tip"),
        wire_bodies=tuple(bid(f"wire_{i}") for i in range(p.segments)),
        wire_slide=slide, wire_slide_dof=int(model.jnt_dofadr[slide]), hook=bid("hook"),
        payload=payload, payload_dof=int(model.jnt_dofadr[model.body_jntadr[payload]]),
        slings=tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"sling_{i}")
                     for i in range(4)),
        sling_sensors=tuple(int(model.sensor_adr[mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_SENSOR, f"sling_tension_{i}")]) for i in range(4)))


def set_wire_length(model: mujoco.MjModel, data: mujoco.MjData, handles: LiftHandles,
                    p: LiftParameters, length: float) -> None:
    """Change the unstretched wire length to ``length`` (m) between two steps.

    Moving the links alone would move the hook kinematically, without velocity, and jerk the
    slings. Instead the links lengthen by dL / N each while the axial slide joint moves back by
    dL along the wire: the hook stays where it was (exactly where the wire is straight; the
    error is of second order in its curvature) and the spring's stretch q - q_ref shrinks by
    dL, so the tension drops by k dL, as a winch paying out dL of unstretched wire makes it,
    and the load then follows dynamically. Link masses and inertias follow the length, the
    axial stiffness becomes EA / L.
    """
    seg_old = -float(model.body_pos[handles.hook][2])
    old = seg_old * p.segments
    delta = length - old
    seg = length / p.segments
    mass = p.wire_mass_per_length * seg
    r = p.wire_diameter / 2
    for i, body in enumerate(handles.wire_bodies):
        if i > 0:
            model.body_pos[body] = [0.0, 0.0, -seg]
        model.body_mass[body] = mass
        model.body_ipos[body] = [0.0, 0.0, -seg / 2]
        transverse = mass * (3 * r * r + seg * seg) / 12.0
        model.body_inertia[body] = [transverse, transverse, 0.5 * mass * r * r]
    model.body_pos[handles.hook] = [0.0, 0.0, -seg]
    adr = model.jnt_qposadr[handles.wire_slide]
    data.qpos[adr] -= delta
    model.jnt_stiffness[handles.wire_slide] = p.wire_ea / length


def wire_length(model: mujoco.MjModel, handles: LiftHandles, p: LiftParameters) -> float:
    """The current unstretched wire length (m)."""
    return -float(model.body_pos[handles.hook][2]) * p.segments


def axial_damping(model: mujoco.MjModel, handles: LiftHandles, p: LiftParameters) -> float:
    """Axial damping coefficient (N s/m) of the wire: the ratio ``wire_damping_ratio`` of
    critical for the load (payload, hook, wire) on the wire's stiffness EA / L."""
    total = p.payload_mass + p.hook_mass + p.wire_mass_per_length * wire_length(model, handles, p)
    return 2.0 * p.wire_damping_ratio * math.sqrt(model.jnt_stiffness[handles.wire_slide] * total)


def stretch_rate(data: mujoco.MjData, handles: LiftHandles, payout_speed: float) -> float:
    """Rate of stretch of the wire (m/s): the axial joint's velocity less the paid-out speed."""
    return float(data.qvel[handles.wire_slide_dof]) - payout_speed


def apply_axial_damping(model, data, handles, p, payout_speed: float) -> None:
    """Set the axial damper's force on the wire's joint (into qfrc_applied), each step."""
    data.qfrc_applied[handles.wire_slide_dof] = -axial_damping(model, handles, p) * stretch_rate(
        data, handles, payout_speed)


def wire_tension(data: mujoco.MjData, handles: LiftHandles) -> float:
    """Tension (N) at the crane tip: the force the wire's axial spring and damper exerted in
    the last step (read from the joint's passive and applied forces, so that it is the force
    the dynamics saw: with an explicit spring, a reading from the positions after the step is
    one step ahead, off by k v dt while the winch runs)."""
    dof = handles.wire_slide_dof
    return float(-(data.qfrc_passive[dof] + data.qfrc_applied[dof]))

"""MjSpec builder of the lifting system: crane on the vessel, wire as a chain of links, hook,
four slings and the payload.

Frames: the crane base is a named point of the vessel (the paper's offset (5.5, -4.5, 1.15) m
read in the vessel frame: x forward, y to port, z up from the reference point midship on the
calm waterline; 1.15 m lies just above the deck at 1.09 m). Slew turns about the vessel's z,
luff tilts the boom about the slewing frame's y (0 = horizontal, positive = boom up).

Wire: N rigid links joined by ball joints (bending free, negligible bending stiffness) hang from
the crane tip; its axial elasticity and mass are a lumped-mass line (seamujoco.model.wire):
n elastic segments, each a slide joint along its link at the middle of the segment whose
coordinate s is the segment's stretch, with a tension-only spring and damper T = k s + c s',
k = n EA / L, T >= 0 (a joint spring would push when the wire is slack, and the chain,
compressed, buckles): the slide's limit at s = 0, parameterised like the slings' (below) to
be exactly that spring, so that MuJoCo's solver finds the slack and taut segments together
with the slings within the step. The wire between two slides moves with the node below it, as
the mass of a lumped-mass line does; the top half segment stays with the tip. n is as many
segments as the time step resolves explicitly (segment length >= 2 c dt, c the axial wave
speed) or the ``axial_segments`` asked for; a segment the step cannot resolve (a wire hauled
in) is integrated by the theta method (seamujoco.model.wire).
The unstretched length L is changed continuously by the winch (seamujoco.model._winch_kernel
.set_wire_length_kernel: all links lengthen while the slides take the difference back), so the
tension does not jump.

Slings: four spatial tendons from the hook to the payload's top corners with a length limit,
one-way ropes that go slack, solved by MuJoCo's constraint solver with parameters that make
the limit exactly an elastic sling: stiffness k_s = EA_s / L_s and damping, integrated by the
same theta method. MuJoCo's soft limit gives the force f = (a_ref - a0) / (A + R), a_ref =
-b v - k' d r (r the constraint's violation, v its rate, a0 its acceleration without it, A
its inverse inertia, R = (1 - d) / d A0 with A0 MuJoCo's approximation of A, d the impedance);
the theta-integrated spring-damper gives T = (k_s r + B v + B dt a0) / (1 + B dt A), B =
theta dt k_s + c_s. They are the same force for R = 1 / (B dt), b = 1 / dt and k' d =
k_s / (B dt): d = A0 B dt / (1 + A0 B dt), solref = (-d k_s / (B dt), -d / dt) (MuJoCo's
direct form: k' = -solref[0] / d^2, b = -solref[1] / d) and solimp = (d, d, ...) (a constant
impedance). The limit is then the sling's EA, no added compliance, and couples the hook's and
the payload's trees implicitly (MuJoCo's implicit damping does not: a tendon's damping across
two trees is left out of its implicit step).

Contacts: the payload's geoms collide with the hull (set down on the deck), with the seabed
(``add_seabed``) and with the crane's column, boom and jib; the wire and the hook do not
collide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from seamujoco.model import wire
from seamujoco.model._winch_kernel import wire_tension_kernel
from seamujoco.model.wire import STEEL_DENSITY

SLINGS = 4
CRANE_CONTACT = {"contype": 2, "conaffinity": 0}
"""The crane's rods collide with the payload alone (its conaffinity takes this bit), not with
the hull they stand on, the wire or each other."""
DECK_SLACK = 0.005
"""m the slings hang slack at a deck start: taut ropes at zero stretch are at the corner of
their tension-only law, which the start's stability check cannot linearise."""


@dataclass(frozen=True)
class PassiveCompensator:
    """A gas-spring heave compensator between the crane tip and the wire: a piston of area
    ``area`` (m^2) on gas of volume ``volume`` (m^3) at mid-stroke, compressed polytropically
    (p V^index constant) as the sheave moves down by s from there, ``stroke`` (m) in all,
    ``damping`` (N s/m), ``mass`` (kg) moving with the wire. Its stiffness about mid-stroke
    is n p0 A^2 / V0 = n F0 A / V0, F0 = p0 A the load it is charged for
    (seamujoco.plant.lift_loads.LiftLoads: the static load in air)."""

    stroke: float = 4.0
    area: float = 0.05
    volume: float = 5.0
    index: float = 1.3
    damping: float = 500.0
    mass: float = 2000.0


@dataclass(frozen=True)
class LiftParameters:
    """SI units. crane_base (3,) in the vessel frame. The crane starts slewed to ``slew`` (0 =
    boom along the vessel's x, positive anticlockwise seen from above) and luffed to ``luff``
    (0 = boom horizontal, positive up), rad; its servos hold the angles in ``data.ctrl``
    (slew, luff). payload_cog (3,) is the payload's centre of gravity from its box centre.
    segments: rigid links of the wire (its bending and swing); axial_segments: elastic
    segments (0: as many as the time step resolves explicitly at ``shortest_length``, the
    shortest wire the run will reach, default wire_length; see seamujoco.model.wire: hauled
    in shorter, the segments fall to the theta method, whose snap loads are not to be
    trusted).
    wire_damping_ratio: the axial damping as a ratio of critical for the load on the wire and
    slings, as a stiffness-proportional damper c = beta k of every spring (wire segments and
    slings alike), beta = 2 zeta sqrt(M / k_vertical).
    wire_joint_damping (N m s/rad) damps the relative rotation at the joints between links and
    at the hook (the rope's bending and twist hysteresis; MuJoCo integrates it implicitly). It
    leaves the swing and the bounce alone (the links turn together) and overdamps the chain's
    shortest transverse waves, which otherwise limit the step to the time a wave of speed
    sqrt(T / m') takes to cross one link (3 ms for 0.45 m links under 110 kN), and the free
    twist of the links and the hook, which gains energy through MuJoCo's explicit gyroscopic
    terms (10 N m s/rad: blow-ups after ~100 s of undamped swinging and on a snap with short
    links). The servos are stiff (see add_lift): command them as a
    crane driver does, with targets moving at the slewing / luffing speed (a 0.1 rad step of
    the target makes the step unstable)."""

    crane_base: tuple = (5.5, -4.5, 1.15)
    crane_height: float = 8.0
    boom_length: float = 5.0
    pedestal_mass: float = 8000.0
    boom_mass: float = 3000.0
    jib_length: float = 0.0  # a knuckle-boom crane's jib at the boom's tip; 0: none
    jib_mass: float = 0.0
    knuckle: float = 0.0  # the jib's angle to the boom, rad, positive up
    wire_length: float = 15.0
    segments: int = 10
    axial_segments: int = 0
    shortest_length: float | None = None
    wire_diameter: float = 0.03
    wire_fill_factor: float = 1.0
    wire_mass_per_length: float = 5.55
    wire_ea: float = 6.0e7
    wire_damping_ratio: float = 0.02
    wire_joint_damping: float = 100.0
    hook_mass: float = 200.0
    hook_volume: float | None = None
    hook_drag_area: float | None = None
    sling_length: float = 2.0
    sling_ea: float = 2.0e7
    payload_size: tuple = (1.0, 1.0, 1.0)
    payload_mass: float = 5000.0
    compensator: PassiveCompensator | None = None
    payload_cog: tuple = (0.0, 0.0, 0.0)
    payload_radii: tuple | None = None  # of gyration about the centre of gravity, m
    slew: float = 0.0
    luff: float = 0.0
    payload_parts: tuple | None = None  # seamujoco.hydro.parts.Part; None: the box
    payload_added_mass: np.ndarray | None = None  # (6, 6) about the cog: the BEM's, or parts'
    pad_eyes: tuple | None = None  # SLINGS points (3,) in the payload's axes
    payload_inertia: tuple | None = None  # (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the cog
    rigging: tuple | None = None  # slings ((x, y, z) pad-eye, length m, EA N); None: four
    deck_origin: tuple | None = None  # the payload's origin on the deck (vessel frame), level
    tuggers: tuple = ()  # lines ((vessel point), (pad-eye), tension N, speed m/s, EA N)
    spreader: tuple | None = None  # a spreader bar: (length m, mass kg, upper sling m, EA N)
    tugger_names: tuple = ()

    @property
    def crane_joints(self) -> tuple[str, ...]:
        """The crane's servo-held joints: slew, luff and, on a knuckle-boom crane, knuckle."""
        return ("slew", "luff", "knuckle") if self.jib_length > 0 else ("slew", "luff")

    @property
    def payload_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The payload's bounding box (low, high (3,)) in its axes: the box's, the parts'."""
        if self.payload_parts is None:
            half = np.array(self.payload_size, float) / 2
            return -half, half
        corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5)
                            for z in (-0.5, 0.5)])
        points = np.vstack([part.centre + (corners * part.size) @ part.rotation.T
                            for part in self.payload_parts])
        return points.min(axis=0), points.max(axis=0)

    @property
    def taut_hook_point(self) -> np.ndarray:
        """The hook point (3,) in the payload's axes with the payload level and its slings
        just taut: over the pad-eyes' middle by the slings' drop (the rigging's: over the
        centre of gravity, where its shortest reach is taut)."""
        eyes = self.pad_eye_points
        if self.rigging is None:
            return np.array([*eyes[:, :2].mean(axis=0), eyes[:, 2].max() + self.sling_drop])
        cog = np.array(self.payload_cog, float)
        tops = cog[:2] + (self.spreader_end_offsets()[:, :2] if self.spreader else 0.0)
        reach = np.hypot(*(eyes[:, :2] - tops).T)
        lengths = self.sling_lengths
        drop = np.sqrt(np.maximum(lengths**2 - reach**2, 0.0)) + eyes[:, 2]
        above = self.spreader_drop if self.spreader else 0.0
        return np.array([cog[0], cog[1], float(drop.min()) + above])

    @property
    def spreader_ends(self) -> np.ndarray:
        """Each sling's end at the spreader (n,) (0: its -x end, 1: its +x end): the end on
        its pad-eye's side of the centre of gravity along the payload's x."""
        return (self.pad_eye_points[:, 0] >= self.payload_cog[0]).astype(int)

    @property
    def spreader_drop(self) -> float:
        """Height (m) of the hook above the spreader with its upper slings just taut."""
        length, _, upper, _ = self.spreader
        return math.sqrt(upper**2 - (length / 2) ** 2)

    def spreader_end_offsets(self) -> np.ndarray:
        """Each sling's top (n, 3) on a level spreader, from the spreader's middle (its
        length along x)."""
        half = self.spreader[0] / 2
        return np.array([[-half if end == 0 else half, 0.0, 0.0] for end in self.spreader_ends])

    @property
    def sling_count(self) -> int:
        return SLINGS if self.rigging is None else len(self.rigging)

    @property
    def sling_eas(self) -> np.ndarray:
        """Each sling's axial stiffness EA (N)."""
        if self.rigging is None:
            return np.full(SLINGS, float(self.sling_ea))
        return np.array([ea for _, _, ea in self.rigging], float)

    @property
    def pad_eye_points(self) -> np.ndarray:
        """Where the slings hook on (n, 3), payload axes: the rigging's pad-eyes, or the four
        pad-eyes, by default the top corners of the box (of the parts' bounding box)."""
        if self.rigging is not None:
            return np.array([eye for eye, _, _ in self.rigging], float)
        if self.pad_eyes is not None:
            return np.array(self.pad_eyes, float)
        low, high = self.payload_bounds
        middle = (low + high) / 2
        half = (high - low) / 2
        return np.array([[middle[0] + sx * half[0], middle[1] + sy * half[1], high[2]]
                         for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))])

    @property
    def sling_lengths(self) -> np.ndarray:
        """Each sling's length (SLINGS,), m: ``sling_length`` to the pad-eyes farthest out
        from the hook (above the pad-eyes' middle, ``sling_drop`` over the highest), the others
        cut so that the payload hangs as it sits; the rigging's own."""
        if self.rigging is not None:
            return np.array([length for _, length, _ in self.rigging], float)
        eyes, hook = self.pad_eye_points, self.taut_hook_point
        lengths = np.linalg.norm(eyes - hook, axis=1)
        outermost = (np.isclose(np.hypot(*(eyes[:, :2] - hook[:2]).T), self.sling_corner_radius,
                                rtol=1e-12) & (eyes[:, 2] == eyes[:, 2].max()))
        return np.where(outermost, self.sling_length, lengths)

    @property
    def hanging_mass(self) -> float:
        """What hangs from the crane tip at the start (kg): payload, spreader, hook and wire."""
        spreader = self.spreader[1] if self.spreader else 0.0
        return (self.payload_mass + spreader + self.hook_mass
                + self.wire_mass_per_length * self.wire_length)

    @property
    def wire_metallic_area(self) -> float:
        """The rope's steel section (m^2), fill factor x pi d^2 / 4: what it displaces."""
        return self.wire_fill_factor * math.pi * self.wire_diameter**2 / 4

    @property
    def hook_displacement(self) -> float:
        """The hook's volume (m^3): as given, or that of its mass of steel (7850 kg/m^3)."""
        return self.hook_mass / STEEL_DENSITY if self.hook_volume is None else self.hook_volume

    @property
    def hook_drag(self) -> float:
        """The hook's drag area C_D A (m^2): as given, or C_D = 1 on the section of the sphere
        of its volume (a choice: a hook block is bluff, between a sphere's 0.5 and a plate's
        1.2)."""
        if self.hook_drag_area is not None:
            return self.hook_drag_area
        radius = (3.0 * self.hook_displacement / (4.0 * math.pi)) ** (1.0 / 3.0)
        return math.pi * radius**2

    @property
    def sling_corner_radius(self) -> float:
        """Horizontal distance (m) from the hook to the pad-eye farthest from it (the box:
        its top corners)."""
        if self.pad_eyes is None and self.payload_parts is None:
            a, b, _ = self.payload_size
            return math.hypot(a / 2, b / 2)
        eyes = self.pad_eye_points
        return float(np.hypot(*(eyes[:, :2] - eyes[:, :2].mean(axis=0)).T).max())

    @property
    def sling_drop(self) -> float:
        """Height (m) of the hook above the payload's top face with the slings just taut."""
        return math.sqrt(max(self.sling_length**2 - self.sling_corner_radius**2, 1e-6))

    @property
    def sling_stiffness(self) -> float:
        """Axial stiffness of one sling, EA_s / L_s (N/m)."""
        return self.sling_ea / self.sling_length

    @property
    def slings_vertical_stiffness(self) -> float:
        """Vertical stiffness (N/m) of the slings together at their angle a from the
        vertical: n k_s cos^2 a, cos a = drop / L_s (the rigging's: the sum of its slings'
        EA / L cos^2 a, a from the hook over the pad-eyes' middle; under a spreader from its
        ends, in series with its two upper slings')."""
        if self.rigging is not None:
            eyes, lengths = self.pad_eye_points, self.sling_lengths
            tops = eyes[:, :2].mean(axis=0) + (self.spreader_end_offsets()[:, :2]
                                               if self.spreader else 0.0)
            reach = np.hypot(*(eyes[:, :2] - tops).T)
            cos_a = np.sqrt(np.maximum(lengths**2 - reach**2, 1e-6 * lengths**2)) / lengths
            lower = float(np.sum(self.sling_eas / lengths * cos_a**2))
            if not self.spreader:
                return lower
            _, _, upper, ea = self.spreader
            vertical = 2.0 * ea / upper * (self.spreader_drop / upper) ** 2
            return 1.0 / (1.0 / lower + 1.0 / vertical)
        cos_a = self.sling_drop / self.sling_length
        return SLINGS * self.sling_stiffness * cos_a**2

    def axial_stiffness(self, length: float) -> float:
        """Vertical stiffness (N/m) of an unstretched wire ``length`` and the slings in
        series, 1 / k = L / EA + 1 / (n k_s cos^2 a): what the payload bounces on."""
        return wire.series_stiffness(length, self.wire_ea, self.slings_vertical_stiffness)

    def damping_beta(self, length: float) -> float:
        """Stiffness-proportional damping beta = c / k (s) of every rope for a wire
        ``length`` (seamujoco.model.wire.damping_beta)."""
        return wire.damping_beta(length, self.wire_ea, self.wire_mass_per_length,
                                 self.hook_mass, self.payload_mass,
                                 self.slings_vertical_stiffness, self.wire_damping_ratio)

    def elastic_segments(self, dt: float) -> int:
        """The number of elastic segments of the wire for step dt (at its shortest length)."""
        shortest = self.wire_length if self.shortest_length is None else self.shortest_length
        return wire.elastic_segment_count(shortest, self.segments, self.wire_ea,
                                          self.wire_mass_per_length, dt, self.axial_segments)

    def hook_stiffness_ratio(self, length: float, count: int, dt: float) -> float:
        """x = (omega dt)^2 of the hook's own axial mode (seamujoco.model.wire)."""
        return wire.hook_stiffness_ratio(length, count, dt, self.wire_ea,
                                         self.wire_mass_per_length, self.hook_mass,
                                         self.payload_mass, self.slings_vertical_stiffness)

    def axial_arguments(self) -> tuple:
        """The wire's data in the order seamujoco.model.wire.axial_coefficients takes them
        after (length, dt)."""
        return (self.wire_ea, self.wire_mass_per_length, self.hook_mass, self.payload_mass,
                self.slings_vertical_stiffness, self.wire_damping_ratio)

    def axial_coefficients(self, length: float, count: int, dt: float) -> np.ndarray:
        """Coefficients (3, count) of the wire's elastic segments for an unstretched
        ``length``: k, B, c' (seamujoco.model.wire.axial_coefficients)."""
        out = np.zeros((3, count))
        wire.axial_coefficients(length, dt, *self.axial_arguments(), out)
        return out


@dataclass(frozen=True)
class LiftHandles:
    tip_site: int
    wire_bodies: tuple
    hook: int
    payload: int
    payload_dof: int
    slings: tuple
    sling_sensors: tuple
    spreader_sensors: tuple  # the spreader bar's two upper slings'; () without one
    wire_ids: np.ndarray  # wire_bodies as an int64 array, for the compiled kernels
    slide_joints: np.ndarray  # (n,) the elastic segments' slide joints, top first
    slide_dofs: np.ndarray  # (n,) their dofs
    slide_qpos: np.ndarray  # (n,) their qpos addresses
    slide_inverse_weight: np.ndarray  # (n,) MuJoCo's A0 of their limits (dof_invweight0)
    segment_sensors: np.ndarray  # (n,) sensordata addresses of their tensions (limit forces)
    top_links: np.ndarray  # body ids of the links above the first slide (they stay at the tip)
    material_lag: np.ndarray  # (N,) per link: 1 - the fraction of the elastic segments above it
    top_weight: np.ndarray  # (1,) per step: the top links' weight less their vertical loads

    @property
    def axial_segments(self) -> int:
        return int(self.slide_dofs.shape[0])


def add_lift(spec: mujoco.MjSpec, parent, p: LiftParameters) -> None:
    """Add crane, wire, hook, slings and payload; ``parent`` is the vessel body. The number of
    elastic segments follows the spec's time step (``LiftParameters.elastic_segments``)."""
    slew = parent.add_body(name="crane_slew", pos=list(p.crane_base))
    slew.add_joint(name="slew", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1], armature=1e5,
                   damping=1e5)
    # column, boom and jib: rods of their masses (MuJoCo gives each its capsule's inertia)
    slew.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, p.crane_height],
                  size=[0.3, 0, 0], mass=p.pedestal_mass, **CRANE_CONTACT)
    boom = slew.add_body(name="crane_boom", pos=[0, 0, p.crane_height])
    boom.add_joint(name="luff", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, -1, 0],
                   armature=1e5, damping=1e5)
    boom.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, p.boom_length, 0, 0],
                  size=[0.2, 0, 0], mass=p.boom_mass, **CRANE_CONTACT)
    tip_body, tip = boom, [p.boom_length, 0, 0]
    if p.jib_length > 0:
        tip_body = boom.add_body(name="crane_jib", pos=tip)
        tip_body.add_joint(name="knuckle", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, -1, 0],
                           armature=1e5, damping=1e5)
        tip_body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                          fromto=[0, 0, 0, p.jib_length, 0, 0], size=[0.15, 0, 0],
                          mass=p.jib_mass, **CRANE_CONTACT)
        tip = [p.jib_length, 0, 0]
    tip_body.add_site(name="crane_tip", pos=tip, size=[0.1, 0.1, 0.1])
    for joint in p.crane_joints:
        act = spec.add_actuator(name=f"{joint}_servo", target=joint,
                                trntype=mujoco.mjtTrn.mjTRN_JOINT)
        # stiff servos: with kp = 1e8 N m/rad the luff servo alone gave the 5 m boom tip a
        # vertical stiffness kp / l^2 = 4e6 N/m, as soft as the wire, and lengthened the bounce
        act.set_to_position(kp=1e10, kv=2e9)

    # the wire hangs from the tip: world-vertical at rest whatever the boom angle; with a
    # passive compensator, from its sheave, which slides along the boom's vertical there
    seg = p.wire_length / p.segments
    mass = p.wire_mass_per_length * seg
    slides = wire.slide_links(p.segments, p.elastic_segments(spec.option.timestep))
    body, top = tip_body, tip
    if p.compensator is not None:
        c = p.compensator
        body = boom.add_body(name="compensator", pos=top)
        # end stops as buffers: a 0.2 s critically damped limit, not a wall (a sheave that
        # runs into its stop at a metre per second would otherwise snap the wire)
        body.add_joint(name="compensator_stroke", type=mujoco.mjtJoint.mjJNT_SLIDE,
                       axis=[0, 0, -1], limited=True, range=[-c.stroke / 2, c.stroke / 2],
                       damping=c.damping, solref_limit=[0.2, 1.0])
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.3, 0.3, 0], mass=c.mass,
                      contype=0, conaffinity=0)
        top = [0, 0, 0]
    for i in range(p.segments):
        link = body.add_body(name=f"wire_{i}", pos=top if i == 0 else [0, 0, -seg])
        if i == 0:
            link.add_joint(name="wire_swing", type=mujoco.mjtJoint.mjJNT_BALL, armature=0.01)
        else:
            link.add_joint(name=f"wire_ball_{i}", type=mujoco.mjtJoint.mjJNT_BALL,
                           armature=0.01, damping=p.wire_joint_damping)
        if i in slides:
            # the segment's tension-only spring: the limit at zero stretch (set_wire_compliance)
            k = slides.index(i)
            link.add_joint(name=f"wire_axial_{k}", type=mujoco.mjtJoint.mjJNT_SLIDE,
                           axis=[0, 0, -1], limited=True, range=[-1.0e3, 0.0])
            spec.add_sensor(name=f"wire_tension_{k}", type=mujoco.mjtSensor.mjSENS_JOINTLIMITFRC,
                            objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=f"wire_axial_{k}")
        link.add_geom(name=f"wire_geom_{i}", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                      fromto=[0, 0, 0, 0, 0, -seg], size=[p.wire_diameter / 2, 0, 0],
                      mass=mass, contype=0, conaffinity=0)
        body = link
    hook = body.add_body(name="hook", pos=[0, 0, -seg])
    hook.add_joint(name="hook_ball", type=mujoco.mjtJoint.mjJNT_BALL, armature=0.01,
                   damping=p.wire_joint_damping)
    hook.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.15, 0, 0], mass=p.hook_mass,
                  contype=0, conaffinity=0)
    hook.add_site(name="hook_point", pos=[0, 0, 0], size=[0.05, 0.05, 0.05])

    # the payload is a free body; place_payload puts it under the hook
    payload = spec.worldbody.add_body(name="payload")
    payload.add_freejoint(name="payload_free")
    # mass and inertia (a uniform box's, or the given radii of gyration's, or the parts')
    # about the given centre of gravity; each part a geom that collides
    add_payload_geoms(spec, payload, p)
    payload.mass = p.payload_mass
    payload.ipos = list(p.payload_cog)
    a, b, c = p.payload_size
    if p.payload_inertia is not None:
        payload.fullinertia = list(p.payload_inertia)
    else:
        payload.inertia = ([p.payload_mass * r * r for r in p.payload_radii]
                           if p.payload_radii is not None else
                           [p.payload_mass * (b * b + c * c) / 12,
                            p.payload_mass * (a * a + c * c) / 12,
                            p.payload_mass * (a * a + b * b) / 12])
    payload.explicitinertial = True
    payload.simple = 0
    tops = ["hook_point"] * p.sling_count
    if p.spreader:
        # a rigid beam on its own free joint, hung from the hook by two upper slings; it
        # collides with nothing and takes no hydrodynamic load (it stays above the water)
        length, mass, upper, _ = p.spreader
        bar = spec.worldbody.add_body(name="spreader")
        bar.add_freejoint(name="spreader_free")
        bar.add_geom(name="spreader_beam", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                     fromto=[-length / 2, 0, 0, length / 2, 0, 0], size=[0.12, 0, 0],
                     mass=mass, contype=0, conaffinity=0)
        for end, x in enumerate((-length / 2, length / 2)):
            bar.add_site(name=f"spreader_end_{end}", pos=[x, 0, 0], size=[0.03, 0.03, 0.03])
            tendon = spec.add_tendon(name=f"spreader_sling_{end}", limited=True,
                                     range=[0.0, float(upper)])
            tendon.wrap_site("hook_point")
            tendon.wrap_site(f"spreader_end_{end}")
            spec.add_sensor(name=f"spreader_tension_{end}",
                            type=mujoco.mjtSensor.mjSENS_TENDONLIMITFRC,
                            objtype=mujoco.mjtObj.mjOBJ_TENDON, objname=f"spreader_sling_{end}")
        tops = [f"spreader_end_{end}" for end in p.spreader_ends]
    for i, (eye, length) in enumerate(zip(p.pad_eye_points, p.sling_lengths, strict=True)):
        payload.add_site(name=f"corner_{i}", pos=list(eye), size=[0.03, 0.03, 0.03])
        # the limit's solref / solimp make it the sling's EA (set_sling_compliance)
        tendon = spec.add_tendon(name=f"sling_{i}", limited=True, range=[0.0, float(length)])
        tendon.wrap_site(tops[i])
        tendon.wrap_site(f"corner_{i}")
        spec.add_sensor(name=f"sling_tension_{i}", type=mujoco.mjtSensor.mjSENS_TENDONLIMITFRC,
                        objtype=mujoco.mjtObj.mjOBJ_TENDON, objname=f"sling_{i}")


PAYLOAD_RGBA = [0.9, 0.8, 0.1, 1]


def add_payload_geoms(spec: mujoco.MjSpec, payload, p: LiftParameters) -> None:
    """The payload's geoms, massless (the body carries its mass), colliding with the deck, the
    seabed and the crane: the box, or each part as its shape (a plate a thin box, a mesh its
    mesh)."""
    contact = dict(mass=0.0, rgba=PAYLOAD_RGBA, contype=1,
                   conaffinity=1 | CRANE_CONTACT["contype"], condim=3,
                   friction=[0.3, 0.005, 0.0001])
    if p.payload_parts is None:
        a, b, c = p.payload_size
        payload.add_geom(name="payload_box", type=mujoco.mjtGeom.mjGEOM_BOX,
                         size=[a / 2, b / 2, c / 2], **contact)
        return
    for i, part in enumerate(p.payload_parts):
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.ascontiguousarray(part.rotation).ravel())
        place = dict(name=f"payload_part_{i}", pos=list(part.centre), quat=list(quat), **contact)
        if part.shape == "cylinder":
            payload.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                             size=[part.size[0] / 2, part.size[2] / 2, 0], **place)
        elif part.shape == "mesh":
            spec.add_mesh(name=f"payload_mesh_{i}", uservert=part.vertices.ravel().tolist(),
                          userface=part.faces.ravel().tolist())
            payload.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"payload_mesh_{i}",
                             **place)
        else:
            payload.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=list(part.size / 2), **place)


def add_seabed(spec: mujoco.MjSpec, depth: float) -> None:
    """A flat seabed at z = -depth that the payload lands on (no geom in deep water)."""
    if math.isfinite(depth):
        spec.worldbody.add_geom(name="seabed", type=mujoco.mjtGeom.mjGEOM_PLANE,
                                pos=[0, 0, -depth], size=[0, 0, 1], contype=1, conaffinity=1,
                                rgba=[0.45, 0.4, 0.3, 1])


def set_sling_compliance(model: mujoco.MjModel, p: LiftParameters) -> None:
    """The slings' limits for their stiffness k_s = EA_s / L_s and damping beta k_s,
    theta-integrated at the model's step (seamujoco.model.wire.limit_parameters), B =
    max(c_s, theta dt k_s) with theta from the hook's mode."""
    dt = model.opt.timestep
    count = len(resolve_slides(model))
    theta = wire.implicitness(p.hook_stiffness_ratio(p.wire_length, count, dt))
    ropes = [(f"sling_{i}", length, ea)
             for i, (length, ea) in enumerate(zip(p.sling_lengths, p.sling_eas, strict=True))]
    if p.spreader:
        ropes += [(f"spreader_sling_{end}", p.spreader[2], p.spreader[3]) for end in (0, 1)]
    for name, length, ea in ropes:
        k = ea / length
        implicit = max(p.damping_beta(p.wire_length) * k, theta * dt * k)
        tendon = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, name)
        wire.limit_parameters(k, implicit, float(model.tendon_invweight0[tendon]), dt,
                              model.tendon_solref_lim[tendon], model.tendon_solimp_lim[tendon])


def set_wire_compliance(model: mujoco.MjModel, p: LiftParameters, length: float,
                        joints: np.ndarray | None = None,
                        inverse_weight: np.ndarray | None = None) -> np.ndarray:
    """The elastic segments' limits for an unstretched wire ``length``
    (``LiftParameters.axial_coefficients``, seamujoco.model.wire.set_segment_limits); joints
    and their inverse weights as resolved (LiftHandles), by default looked up. Returns the
    coefficients (3, n)."""
    if joints is None:
        joints = np.array(resolve_slides(model), dtype=np.int64)
        inverse_weight = model.dof_invweight0[model.jnt_dofadr[joints]]
    axial = p.axial_coefficients(length, len(joints), model.opt.timestep)
    wire.set_segment_limits(axial, inverse_weight, model.opt.timestep, joints,
                            model.jnt_solref, model.jnt_solimp)
    return axial


def resolve_slides(model: mujoco.MjModel) -> list[int]:
    """Joint ids of the wire's elastic segments, top first."""
    joints = []
    while (j := mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT,
                                  f"wire_axial_{len(joints)}")) >= 0:
        joints.append(j)
    return joints


EQUILIBRIUM_TOLERANCE = 1e-6
"""Relative agreement of the start's rope forces with the static tensions (place_payload)."""


class _OnDeck:
    """The payload resting on the deck (start = "deck"): level with the vessel at its deck
    origin, the rigging just taut and carrying nothing."""

    def __init__(self, p: LiftParameters, data: mujoco.MjData, vessel: int) -> None:
        self.origin, self.data, self.vessel = np.array(p.deck_origin, float), data, vessel

    def place(self, qpos: np.ndarray, hook: np.ndarray) -> None:
        d = self.data
        qpos[:3] = d.xpos[self.vessel] + d.xmat[self.vessel].reshape(3, 3) @ self.origin
        qpos[3:] = d.xquat[self.vessel]

    def correct(self, forces: np.ndarray) -> float:
        return 0.0


class _EqualSlings:
    """The payload level under the hook on four equal slings (or to four pad-eyes cut to
    hang it level), all stretched alike until their mean force carries ``hanging`` (N)."""

    def __init__(self, p: LiftParameters, hanging: float) -> None:
        self.p, self.hanging = p, hanging
        eyes = p.pad_eye_points
        self.below_hook = np.array([*eyes[:, :2].mean(axis=0), eyes[:, 2].max()])
        self.radius = p.sling_corner_radius
        self.stretch = hanging * p.sling_length / (SLINGS * p.sling_drop * p.sling_stiffness)
        self.target = 0.0

    def place(self, qpos: np.ndarray, hook: np.ndarray) -> None:
        """The payload's free-joint qpos (7,) under the hook at the slings' current stretch;
        the sling force that carries the hanging weight at their angle into self.target."""
        taut = self.p.sling_length + self.stretch
        drop = math.sqrt(taut**2 - self.radius**2)
        below = self.below_hook
        qpos[:3] = hook - np.array([*below[:2], drop + below[2]])
        qpos[3:] = [1, 0, 0, 0]
        self.target = self.hanging * taut / (SLINGS * drop)

    def correct(self, forces: np.ndarray) -> float:
        """The stretch scaled by the mean sling force's shortfall; returns the error."""
        if self.target <= 0.0:
            return 0.0
        force = float(np.mean(forces))
        error = abs(force - self.target) / self.target
        self.stretch *= self.target / max(force, 1e-9 * self.target)
        return error


class RiggingStatics:
    """The payload on the rigging's slings as statics hangs it: the pose (position, rotation)
    where the slings' tensions T_i = k_i max(|h - e_i| - L_i, 0) along them carry ``hanging``
    (N, down at the centre of gravity) with no moment about it, h the hook point, e_i the
    pad-eyes (their tops at ``anchors`` from it: a spreader's ends); solved by least squares
    from the payload level under the hook, its heading kept. k_i starts as
    EA_i / L_i and is then each sling's force over its stretch as MuJoCo gives them (its soft
    limits are nearly, not exactly, linear), as _EqualSlings corrects its stretch."""

    def __init__(self, p: LiftParameters, hanging: float) -> None:
        self.p, self.hanging = p, hanging
        self.eyes, self.lengths = p.pad_eye_points, p.sling_lengths
        self.stiffness = p.sling_eas / self.lengths
        self.cog = np.array(p.payload_cog, float)
        self.pose = None  # the last solution: offset of the origin from the hook, rotation
        self.tensions = np.zeros(len(self.lengths))
        self.stretches = np.zeros(len(self.lengths))
        self.anchors = np.zeros((len(self.lengths), 3))  # each sling's top from the hook

    def _residual(self, x, hook):
        """x: the origin from the hook (3) and the rotation vector's level components (2):
        turned about a level axis only (the turn about the vertical through the hook is free
        for a payload hung from one point: it keeps its heading)."""
        from scipy.spatial.transform import Rotation

        rot = Rotation.from_rotvec([x[3], x[4], 0.0]).as_matrix()
        eyes = hook + x[:3] + self.eyes @ rot.T
        along = hook + self.anchors - eyes
        span = np.linalg.norm(along, axis=1)
        tension = self.stiffness * np.maximum(span - self.lengths, 0.0)
        pulls = (tension / span)[:, None] * along
        cog = hook + x[:3] + rot @ self.cog
        force = pulls.sum(axis=0) - np.array([0.0, 0.0, self.hanging])
        moment = np.cross(eyes - cog, pulls).sum(axis=0)
        scale = max(self.hanging, 1.0)
        size = max(float(np.ptp(self.eyes, axis=0).max()), 0.1)
        return np.concatenate([force / scale, moment / (scale * size)]), tension, span

    def place(self, qpos: np.ndarray, hook: np.ndarray) -> None:
        from scipy.optimize import least_squares
        from scipy.spatial.transform import Rotation

        if self.pose is None:
            # level, the centre of gravity under the hook, low enough that every sling is
            # taut (a slack one has no gradient for the solver to follow)
            origin = -self.cog
            reach = np.hypot(*(self.anchors[:, :2] - origin[:2] - self.eyes[:, :2]).T)
            drop = np.sqrt(np.maximum(self.lengths**2 - reach**2, 0.0))
            origin[2] = float(np.min(self.anchors[:, 2] - drop - self.eyes[:, 2]))
            origin[2] -= 1e-3 * float(self.lengths.max())
            self.pose = np.array([*origin, 0.0, 0.0])
        solution = least_squares(lambda x: self._residual(x, hook)[0], self.pose, xtol=1e-14,
                                 ftol=1e-14, gtol=1e-14, method="lm")
        self.pose = solution.x
        _, self.tensions, span = self._residual(self.pose, hook)
        self.stretches = span - self.lengths
        qpos[:3] = hook + self.pose[:3]
        w, x, y, z = Rotation.from_rotvec([*self.pose[3:], 0.0]).as_quat()[[3, 0, 1, 2]]
        qpos[3:] = [w, x, y, z]

    def correct(self, forces: np.ndarray) -> float:
        """Each sling's stiffness from MuJoCo's force at its stretch; returns the error of
        the forces against the tensions statics asked for."""
        largest = max(float(self.tensions.max()), 1e-9)
        error = float(np.abs(forces - self.tensions).max()) / largest
        taut = (self.stretches > 0.0) & (forces > 0.0)
        self.stiffness[taut] = forces[taut] / self.stretches[taut]
        return error


class _SpreaderHang:
    """The payload on the slings from a level spreader bar, the bar under the hook on its
    two upper slings stretched until their mean force carries the payload's and the bar's
    weight at their angle (as _EqualSlings stretches its slings); the payload under the
    bar's ends as RiggingStatics hangs it. A payload whose slings pull the bar unevenly
    starts with the bar level all the same, and the bar finds its tilt in the first steps."""

    def __init__(self, p: LiftParameters, hanging: float, data: mujoco.MjData,
                 qpos: int, g: float) -> None:
        self.lower = RiggingStatics(p, hanging)
        self.data, self.qpos = data, qpos
        self.offsets = p.spreader_end_offsets()
        length, mass, self.upper, ea = p.spreader
        self.half = length / 2
        self.carry = hanging + mass * g
        # each upper sling's tension over its stiffness EA / L
        self.stretch = self.carry * self.upper / (2.0 * p.spreader_drop) * self.upper / ea
        self.target = 0.0

    def place(self, qpos: np.ndarray, hook: np.ndarray) -> None:
        taut = self.upper + self.stretch
        drop = math.sqrt(taut**2 - self.half**2)
        self.data.qpos[self.qpos:self.qpos + 3] = hook - [0.0, 0.0, drop]
        self.data.qpos[self.qpos + 3:self.qpos + 7] = [1.0, 0.0, 0.0, 0.0]
        self.lower.anchors = self.offsets - [0.0, 0.0, drop]
        self.lower.place(qpos, hook)
        self.target = self.carry * taut / (2.0 * drop)

    def correct(self, forces: np.ndarray) -> float:
        """forces: the slings' and then the two upper slings'."""
        error = self.lower.correct(forces[:-2])
        if self.target <= 0.0:
            return error
        force = float(np.mean(forces[-2:]))
        self.stretch *= self.target / max(force, 1e-9 * self.target)
        return max(error, abs(force - self.target) / self.target)


def hang_plumb(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Turn the wire's top ball joint so that the wire hangs world-vertical from a tilted tip
    (a luffed boom, a knuckle's jib): the least rotation taking the link's axis to the world's
    z seen from the tip's body; nothing where the tip's z is vertical already."""
    swing = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "wire_swing")
    parent = int(model.body_parentid[model.jnt_bodyid[swing]])
    mujoco.mj_kinematics(model, data)
    up = data.xmat[parent].reshape(3, 3)[2].copy()  # the world's z in the tip body's axes
    if up[2] < 1.0 - 1e-12:
        quat = np.zeros(4)
        mujoco.mju_quatZ2Vec(quat, up)
        adr = model.jnt_qposadr[swing]
        data.qpos[adr:adr + 4] = quat


def place_payload(model: mujoco.MjModel, data: mujoco.MjData, p: LiftParameters,
                  vertical_loads: np.ndarray | None = None) -> None:
    """Put the lift in static equilibrium on the vessel: the crane at its initial angles,
    each servo deflected by the moment it carries, the wire plumb from the tip; every
    elastic segment stretched and the slings stretched until their forces are the weights
    they carry (payload, hook and the links below, less the loads' upward forces); the
    payload at rest under the hook.

    The stretches start from the springs' k (the weight below over k); MuJoCo's soft limits
    give the force of a spring of exactly k only at their reference inertia (A0), so the
    stretches are then corrected by the forces MuJoCo computes (mj_forward) until they agree
    with the static ones to EQUILIBRIUM_TOLERANCE: without it the lift started 2 % short of
    its weight and bounced (a 60 t payload: 524 kN against 611 kN). vertical_loads (nbody,):
    the loads' upward forces on each body (buoyancy: ``LiftLoads.settle``), taken off the
    weights; default none (in air)."""
    servos = []
    for joint, angle in zip(p.crane_joints, (p.slew, p.luff, p.knuckle), strict=False):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
        act = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{joint}_servo")
        data.qpos[model.jnt_qposadr[jid]] = angle
        data.ctrl[act] = angle
        servos.append((int(model.jnt_qposadr[jid]), int(model.jnt_dofadr[jid]),
                       float(model.actuator_gainprm[act][0]), angle))
    set_sling_compliance(model, p)
    hook = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "hook")
    payload = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "payload")
    length = -float(model.body_pos[hook][2]) * p.segments
    set_wire_compliance(model, p, length)
    slides = resolve_slides(model)
    g = -model.opt.gravity[2]
    up = np.zeros(model.nbody) if vertical_loads is None else vertical_loads
    hanging = p.payload_mass * g - up[payload]  # what the slings carry, vertically
    if p.deck_origin is not None:
        hanging = 0.0  # the deck carries it
    links = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"wire_{i}")
             for i in range(p.segments)]
    stiffness = len(slides) * p.wire_ea / length
    bar = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "spreader")
    spreader = model.body_mass[bar] * g if bar >= 0 else 0.0
    tensions = np.array([hanging + spreader + model.body_mass[hook] * g - up[hook] + sum(
        model.body_mass[b] * g - up[b] for b in links[link:])
        for link in wire.slide_links(p.segments, len(slides))])
    handles = resolve(model, p)
    addresses, segment_sensors = handles.slide_qpos, handles.segment_sensors
    sling_sensors = list(handles.sling_sensors) + list(handles.spreader_sensors)
    data.qpos[addresses] = tensions / stiffness
    q = model.jnt_qposadr[model.body_jntadr[payload]]
    if p.deck_origin is not None:  # on the deck: the slings carry nothing, the wire its own
        vessel = int(model.body_rootid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY,
                                                         "crane_slew")])
        hang = _OnDeck(p, data, vessel)
    elif p.rigging is None:
        hang = _EqualSlings(p, max(hanging, 0.0))
    elif p.spreader:
        bar = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "spreader")
        hang = _SpreaderHang(p, max(hanging, 0.0), data,
                             int(model.jnt_qposadr[model.body_jntadr[bar]]), g)
    else:
        hang = RiggingStatics(p, max(hanging, 0.0))

    def hang_payload():
        hang.place(data.qpos[q:q + 7], data.xpos[hook])

    # the vessel held still (as its hydrostatics holds it at rest): its free joint, if the
    # crane stands on one, given an inertia that no rope force moves
    base = int(model.body_rootid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "crane_slew")])
    held = [int(model.jnt_dofadr[j]) + k for j in range(model.njnt)
            if model.jnt_bodyid[j] == base and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
            for k in range(6)]
    armature = model.dof_armature[held].copy()
    model.dof_armature[held] = 1e15
    balance = np.empty(model.nv)
    data.qvel[:] = 0.0
    # a luffed boom or a jib tilts the tip: the wire hung plumb from it, again as the servos
    # deflect (a level boom's tip tilts only with the vessel: seamujoco.plant.plant plumbs
    # it on the vessel's start)
    tilted = p.luff != 0.0 or p.knuckle != 0.0
    for _ in range(20):
        if tilted:
            hang_plumb(model, data)
        mujoco.mj_forward(model, data)
        hang_payload()
        mujoco.mj_forward(model, data)
        segment_force = data.sensordata[segment_sensors]
        errors = [np.max(np.abs(segment_force - tensions) / tensions)]
        # each stretch scaled by its force's shortfall: the soft limit is nearly linear
        data.qpos[addresses] *= tensions / np.maximum(segment_force, 1e-9 * tensions)
        errors.append(hang.correct(data.sensordata[sling_sensors]))
        # each crane servo deflected by the torque it must hold for its joint to stay at
        # rest: its torque now less the joint's row of M qacc
        mujoco.mj_mulM(model, data, balance, data.qacc)
        for adr, dof, kp, angle in servos:
            holding = data.qfrc_actuator[dof] - balance[dof]
            errors.append(abs(balance[dof]) / max(abs(holding), 1e-9 * kp))
            data.qpos[adr] = angle - holding / kp
        if max(errors) < EQUILIBRIUM_TOLERANCE:
            break
    model.dof_armature[held] = armature
    mujoco.mj_forward(model, data)
    hang_payload()
    mujoco.mj_forward(model, data)


def resolve(model: mujoco.MjModel, p: LiftParameters) -> LiftHandles:
    def bid(name):
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)

    payload = bid("payload")
    slides = resolve_slides(model)
    dofs = np.array([model.jnt_dofadr[j] for j in slides], dtype=np.int64)
    first = int(model.jnt_bodyid[slides[0]])
    wire_ids = np.array([bid(f"wire_{i}") for i in range(p.segments)], dtype=np.int64)
    return LiftHandles(
        tip_site=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "crane_tip"),
        wire_bodies=tuple(int(b) for b in wire_ids), hook=bid("hook"),
        payload=payload, payload_dof=int(model.jnt_dofadr[model.body_jntadr[payload]]),
        slings=tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"sling_{i}")
                     for i in range(p.sling_count)),
        sling_sensors=tuple(int(model.sensor_adr[mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_SENSOR, f"sling_tension_{i}")]) for i in range(p.sling_count)),
        spreader_sensors=tuple(int(model.sensor_adr[mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_SENSOR, f"spreader_tension_{end}")])
            for end in ((0, 1) if p.spreader else ())),
        wire_ids=wire_ids, slide_joints=np.array(slides, dtype=np.int64), slide_dofs=dofs,
        slide_qpos=np.array([model.jnt_qposadr[j] for j in slides], dtype=np.int64),
        slide_inverse_weight=np.array(model.dof_invweight0[dofs], dtype=float),
        segment_sensors=np.array([model.sensor_adr[mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_SENSOR, f"wire_tension_{k}")] for k in range(len(slides))],
            dtype=np.int64),
        top_links=wire_ids[:list(wire_ids).index(first)],
        material_lag=np.array([1.0 - sum(1 for j in wire.slide_links(p.segments, len(slides))
                                         if j <= i) / len(slides) for i in range(p.segments)]),
        top_weight=np.zeros(1))


def wire_length_arguments(model: mujoco.MjModel, data: mujoco.MjData, handles: LiftHandles,
                          p: LiftParameters) -> tuple:
    """What ``set_wire_length_kernel`` takes after the length: the wire's data and the
    model's and data's arrays it changes (the same objects for the model's lifetime)."""
    return (p.segments, p.wire_mass_per_length, p.wire_diameter / 2, handles.wire_ids,
            handles.hook, handles.slide_qpos, model.body_pos, model.body_mass,
            model.body_ipos, model.body_inertia, data.qpos)


def wire_length(model: mujoco.MjModel, handles: LiftHandles, p: LiftParameters) -> float:
    """The current unstretched wire length (m)."""
    return -float(model.body_pos[handles.hook][2]) * p.segments


def wire_tension(data: mujoco.MjData, handles: LiftHandles) -> float:
    """Tension (N) at the crane tip after a step (``wire_tension_kernel``)."""
    return float(wire_tension_kernel(data.sensordata, handles.segment_sensors[0],
                                     data.qfrc_applied, handles.slide_dofs[0],
                                     handles.top_weight[0]))


def segment_tensions(data: mujoco.MjData, handles: LiftHandles) -> np.ndarray:
    """Tension (N) of each elastic segment after a step, top first: its limit's force as the
    step solved it, less the winch's share of its damper (``wire_payout_kernel``)."""
    return data.sensordata[handles.segment_sensors] - data.qfrc_applied[handles.slide_dofs]

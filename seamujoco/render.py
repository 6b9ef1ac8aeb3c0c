"""Off-screen MP4 renders of a recorded run (``seamujoco render RUN_DIR --out FILE.mp4``).

A render replays the states a run recorded (replay.npz: qpos and wire length at the record
period, interpolated to the frame times) in the run's own model, rebuilt from scenario.json,
so rendering never slows a simulation down and can be redone with other cameras. The sea
surface is a mesh whose vertices are the shared Environment's elevation (environment.json)
at each frame's time: the physics' waves, drawn. The water is translucent, so the wire and
the payload stay visible below it; the payload turns red while it is wet (its submerged
fraction in payload.csv > 0, paper Fig. 5).

Back ends: MUJOCO_GL=osmesa (Debian package libosmesa6) by default, egl where asked for with
MUJOCO_GL=egl. Frames are drawn in worker processes (each with its own GL context) and
encoded in order to H.264 / yuv420p with imageio-ffmpeg.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from seamujoco.errors import InputError
from seamujoco.io.files import preparing_out, read_csv
from seamujoco.io.safe_files import check_archive

CAMERAS = ("overview", "follow", "underwater")
SEA_SIZE = 160.0  # m, side of the drawn sea around the vessel
SEA_POINTS = 97  # vertices per side (1.67 m apart)
WET = (0.8, 0.05, 0.05, 1.0)  # the paper's colours (Fig. 5): red while wet,
DRY = (0.95, 0.8, 0.1, 1.0)  # yellow in air; both apart from the grey hull
HULL = (0.72, 0.74, 0.77, 1.0)  # marine grey
CRANE = (0.98, 0.76, 0.05, 1.0)  # safety yellow
HOOK = (0.25, 0.25, 0.27, 1.0)
TUGGER = (0.1, 0.75, 0.3, 1.0)  # green: the tugger lines, apart from the orange slings
JET = (0.85, 0.95, 1.0, 0.35)  # the propulsors' jets: pale, see-through plumes
JET_DRAWN_SPEED = 0.25  # m/s: a jet is drawn as far as its centreline is this fast
JET_DRAWN_LENGTH = 60.0  # m: and no further
WATER = (0.06, 0.34, 0.42)  # open-sea blue-green seen under water near the surface
WATER_VISIBILITY = 35.0  # m, where an object has faded into the water colour
DAYLIGHT_E_FOLD = 30.0  # m, depth over which the daylight under water falls by 1/e
DARKEST = 0.35  # the least light drawn, so that a landing at 100 m still reads


@dataclass(frozen=True)
class RenderOptions:
    width: int = 640
    height: int = 480
    fps: float = 30.0
    start: float | None = None
    end: float | None = None
    camera: str = "overview"
    speedup: float = 1.0
    workers: int = 2


def gl_backend() -> str:
    """The off-screen back end: MUJOCO_GL if set, else osmesa (set before mujoco is imported
    in this process)."""
    return os.environ.setdefault("MUJOCO_GL", "osmesa")


def check_gl() -> None:
    """Open a tiny off-screen context; a clear InputError (exit code 2) naming the package to
    install when none can be made."""
    backend = gl_backend()
    try:
        import mujoco

        model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1'/>"
                                               "</worldbody></mujoco>")
        renderer = mujoco.Renderer(model, 16, 16)
        renderer.close()
    except Exception as exc:  # the GL libraries fail in many ways (None, OSError, ...)
        reason = f"{type(exc).__name__}: {exc}".splitlines()[0]
        raise InputError(f"render: no off-screen OpenGL back end with MUJOCO_GL={backend} "
                         f"({reason}); install the Debian package libosmesa6 (apt-get install "
                         f"libosmesa6) and use MUJOCO_GL=osmesa, or libegl1 and libegl-mesa0 "
                         f"with MUJOCO_GL=egl") from None


def sea_grid(centre: tuple[float, float], size: float = SEA_SIZE
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, y (P,) of the drawn sea's vertices, a square of side ``size`` (m) around
    ``centre``, and its faces (F, 3)."""
    n = SEA_POINTS
    xs = np.linspace(-size / 2, size / 2, n)
    gx, gy = np.meshgrid(xs + centre[0], xs + centre[1], indexing="ij")
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a = (i * n + j).ravel()
    faces = np.concatenate([np.column_stack([a, a + n, a + 1]),
                            np.column_stack([a + 1, a + n, a + n + 1])])
    return gx.ravel(), gy.ravel(), faces


class Scene:
    """The run's model with the sea surface and a sky, posed frame by frame."""

    def __init__(self, run_dir: Path, options: RenderOptions) -> None:
        import mujoco

        from seamujoco.environment import Environment
        from seamujoco.plant.from_scenario import build_plant, vessel_for
        from seamujoco.plant.plant import geom_box_corners
        from seamujoco.scenario.load import scenario_from_dict

        self.mujoco = mujoco
        run_dir = Path(run_dir)
        sc = scenario_from_dict(json.loads((run_dir / "scenario.json").read_text()),
                                "scenario.json")
        self.scenario = sc
        self.env = Environment.from_dict(json.loads((run_dir / "environment.json").read_text()))
        replay = np.load(run_dir / "replay.npz")
        self.times, self.qpos = replay["time_s"], replay["qpos"]
        self.lengths = replay["wire_length_m"]
        payload = read_csv(run_dir / "payload.csv")
        crane = read_csv(run_dir / "crane.csv")
        self.record_times = payload["time_s"]
        self.wet = payload["submerged_fraction"] > 0.0
        self.depth = payload["payload_depth_m"]
        self.tension = crane["wire_tension_N"]
        # the tugger lines: drawn from their vessel points to their pad-eyes while they pull
        self.tugger_tensions = [payload[f"tugger_{t.name}_tension_N"] for t in sc.tuggers]
        # level 4: each thruster's jet as the DP recorded it, drawn from its disc
        self.jets = None
        if sc.dp.jets:
            dp = read_csv(run_dir / "dp.csv")
            self.jets = (dp["time_s"], [(t, dp[f"{t.name}_jet_direction_deg"],
                                         dp[f"{t.name}_jet_efflux_m_s"])
                                        for t in sc.vessel.thrusters])
        # the inset graph: tension and depth over the rendered window
        start = self.record_times[0] if options.start is None else options.start
        end = self.record_times[-1] if options.end is None else options.end
        window = (self.record_times >= start - 1e-9) & (self.record_times <= end + 1e-9)
        self.inset_series = (self.record_times[window], self.tension[window] / 1e3,
                             self.depth[window])
        x0, y0 = sc.vessel.initial_position_m
        vessel = vessel_for(sc, self.env)
        # the drawn sea: the paper's 160 m, or three lengths of a longer vessel
        self.sea_size = max(SEA_SIZE, 3.0 * vessel.geometry.length)
        self.sea_x, self.sea_y, faces = sea_grid((x0, y0), self.sea_size)

        def decorate(spec):
            spec.visual.global_.offwidth = max(options.width, 640)
            spec.visual.global_.offheight = max(options.height, 480)
            spec.visual.quality.shadowsize = 0
            # no multisampling from 1280x720 up: software GL's 4x samples nearly double the
            # drawing time, and at that size the wire's stair-steps are a pixel wide
            if options.width * options.height >= 1280 * 720:
                spec.visual.quality.offsamples = 0
            spec.visual.map.fogstart = 3.0  # in model extents: the sea's far edge fades out
            spec.visual.map.fogend = 8.0
            spec.visual.rgba.fog = [0.62, 0.72, 0.82, 1.0]
            spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
            spec.visual.headlight.diffuse = [0.5, 0.5, 0.5]
            spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                             builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                             rgb1=[0.55, 0.7, 0.88], rgb2=[0.1, 0.2, 0.35], width=256,
                             height=256)
            spec.worldbody.add_light(pos=[0, 0, 100], dir=[0.3, 0.2, -1],
                                     type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
                                     diffuse=[0.5, 0.5, 0.5])
            # a low sun ahead of the cameras, for the sea's glints (its material below)
            spec.worldbody.add_light(pos=[0, 0, 100], dir=[-0.6, -0.5, -0.45],
                                     type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
                                     diffuse=[0.3, 0.3, 0.3], specular=[0.6, 0.6, 0.6])
            verts = np.column_stack([self.sea_x, self.sea_y, np.zeros_like(self.sea_x)])
            mesh = spec.add_mesh(name="sea", uservert=verts.ravel().tolist(),
                                 userface=faces.ravel().tolist())
            mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
            # glossy: the low sun's highlights on the wave slopes make the waves read
            spec.add_material(name="sea", specular=1.0, shininess=0.6, rgba=[1, 1, 1, 1])
            spec.worldbody.add_geom(name="sea", type=mujoco.mjtGeom.mjGEOM_MESH,
                                    meshname="sea", contype=0, conaffinity=0, mass=0.0,
                                    material="sea",
                                    rgba=[0.1, 0.35, 0.55, 0.3])  # more hides the payload
            # the same surface seen from below (faces wound the other way)
            under = spec.add_mesh(name="sea_below", uservert=verts.ravel().tolist(),
                                  userface=faces[:, ::-1].ravel().tolist())
            under.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
            spec.worldbody.add_geom(name="sea_below", type=mujoco.mjtGeom.mjGEOM_MESH,
                                    meshname="sea_below", contype=0, conaffinity=0, mass=0.0,
                                    rgba=[0.2, 0.45, 0.6, 0.3])

        sim = build_plant(sc, self.env, vessel=vessel, decorate=decorate)
        self.model, self.data, self.lift = sim.model, sim.data, sim.lift
        if self.qpos.shape[1] != self.model.nq:
            raise InputError(f"render: {run_dir}: replay.npz holds poses of {self.qpos.shape[1]} "
                             f"numbers, the scenario's model has {self.model.nq}")
        self.vessel_body = sim.handles.body
        self.vessel_draft = sim.vessel.geometry.draft
        self.overview_distance = max(36.0, sim.vessel.geometry.length)
        self.line_radius = 0.04 * self.overview_distance / 36.0  # a tugger line's, drawn
        m = self.model
        self.sea_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "sea")
        self.sea_below_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "sea_below")
        self.surfaces = []  # (mesh id, rotation, position, normal sign) of both sides
        for name, sign in (("sea", 1.0), ("sea_below", -1.0)):
            g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)
            rot = np.zeros(9)
            mujoco.mju_quat2Mat(rot, m.geom_quat[g])
            self.surfaces.append((int(m.geom_dataid[g]), rot.reshape(3, 3),
                                  m.geom_pos[g].copy(), sign))
        self.box = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "payload_box")
        # the cameras that look at the payload frame its geoms' middle, from further off for a
        # payload larger than the paper's box
        local = []
        for g in np.flatnonzero(m.geom_bodyid == self.lift.handles.payload):
            rot = np.zeros(9)
            mujoco.mju_quat2Mat(rot, m.geom_quat[g])
            local.append(m.geom_pos[g] + geom_box_corners(m, g) @ rot.reshape(3, 3).T)
        local = np.vstack(local)
        self.payload_middle = (local.min(axis=0) + local.max(axis=0)) / 2
        self.camera_scale = max(1.0, float(np.linalg.norm(np.ptp(local, axis=0))) / 3.0)
        # a payload of parts: each part's geom, coloured wet where it reaches under the
        # surface over it
        self.parts = [] if self.box >= 0 else [
            int(g) for g in np.flatnonzero(m.geom_bodyid == self.lift.handles.payload)]
        # drawn larger than life so that a 0.03 m wire shows: links 0.06 m, slings 0.04 m
        for body in self.lift.handles.wire_ids:
            for g in range(m.body_geomadr[body], m.body_geomadr[body] + m.body_geomnum[body]):
                m.geom_size[g, 0] = max(m.geom_size[g, 0], 0.06)
                m.geom_rgba[g] = [0.15, 0.15, 0.15, 1.0]
        m.tendon_width[:] = 0.04
        m.tendon_rgba[:] = [0.9, 0.5, 0.1, 1.0]
        for body, colour in (("vessel", HULL), ("crane_slew", CRANE), ("crane_boom", CRANE),
                             ("crane_jib", CRANE), ("hook", HOOK), ("spreader", HOOK)):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
            if b >= 0:
                m.geom_rgba[m.body_geomadr[b]:m.body_geomadr[b] + m.body_geomnum[b]] = colour
        self.seabed = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "seabed")
        if self.seabed >= 0:  # finite where drawn: the infinite plane would hide the horizon
            m.geom_size[self.seabed, :2] = self.sea_size / 2
        # quaternion blocks of qpos, normalised after interpolation
        self.quats = [int(m.jnt_qposadr[j]) + (3 if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
                                                else 0)
                      for j in range(m.njnt) if m.jnt_type[j] in (mujoco.mjtJoint.mjJNT_FREE,
                                                                  mujoco.mjtJoint.mjJNT_BALL)]
        self.options = options
        self.renderer = mujoco.Renderer(m, options.height, options.width)
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_FOG] = True
        self.camera = mujoco.MjvCamera()
        context, headlight = self.renderer._mjr_context, m.vis.headlight
        lights = [(owner, name, np.array(getattr(owner, name)))
                  for owner, names in ((headlight, ("ambient", "diffuse", "specular")),
                                       (m, ("light_ambient", "light_diffuse", "light_specular")))
                  for name in names]
        self.air_look = (context.fogStart, context.fogEnd, np.array(context.fogRGBA), lights)
        self.sea_z = np.zeros_like(self.sea_x)

    def close(self) -> None:
        self.renderer.close()

    def _record_index(self, t: float) -> int:
        """The last record at or before t."""
        return int(np.clip(np.searchsorted(self.record_times, t + 1e-9) - 1, 0,
                           len(self.record_times) - 1))

    def pose(self, t: float) -> None:
        """Model and data at time t: the recorded states interpolated, the sea surface."""
        mujoco, m, d = self.mujoco, self.model, self.data
        k = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2))
        f = float(np.clip((t - self.times[k]) / (self.times[k + 1] - self.times[k]), 0.0, 1.0))
        length = (1 - f) * self.lengths[k] + f * self.lengths[k + 1]
        self.lift.set_length(length)
        p, h = self.lift.parameters, self.lift.handles
        q = (1 - f) * self.qpos[k] + f * self.qpos[k + 1]
        for a in self.quats:
            q[a:a + 4] /= np.linalg.norm(q[a:a + 4])
        d.qpos[:] = q
        d.time = t
        mujoco.mj_fwdPosition(m, d)
        # the drawn links follow the wire's length (the geoms were built for the first one)
        seg = length / p.segments
        for body in h.wire_ids:
            g = m.body_geomadr[body]
            m.geom_size[g, 1] = seg / 2
            m.geom_pos[g] = [0.0, 0.0, -seg / 2]
        self.sea_z = self.env.elevation(self.sea_x, self.sea_y, t)
        world = np.column_stack([self.sea_x, self.sea_y, self.sea_z])
        n = SEA_POINTS
        step = self.sea_size / (n - 1)
        dzdx, dzdy = np.gradient(self.sea_z.reshape(n, n), step, step)
        normal = np.column_stack([-dzdx.ravel(), -dzdy.ravel(), np.ones(n * n)])
        normal /= np.linalg.norm(normal, axis=1)[:, None]
        for mesh, rot, pos, sign in self.surfaces:
            start = m.mesh_vertadr[mesh]
            m.mesh_vert[start:start + n * n] = (world - pos) @ rot
            adr = m.mesh_normaladr[mesh]
            m.mesh_normal[adr:adr + n * n] = sign * normal @ rot
        wet = bool(self.wet[self._record_index(t)])
        if self.box >= 0:
            m.geom_rgba[self.box] = WET if wet else DRY
        from seamujoco.plant.plant import geom_world_corners

        for g in self.parts:  # the geoms placed by mj_fwdPosition above
            world = geom_world_corners(m, d, g)
            centre = d.geom_xpos[g]
            surface = float(self.env.elevation(centre[:1], centre[1:2], t)[0])
            m.geom_rgba[g] = WET if world[:, 2].min() < surface else DRY
        return wet

    def _aim(self) -> bool:
        """Point the camera; True where it is above the sea surface."""
        d, h, cam = self.data, self.lift.handles, self.camera
        payload = d.xpos[h.payload] + d.xmat[h.payload].reshape(3, 3) @ self.payload_middle
        vessel = d.xpos[self.vessel_body]
        far = self.camera_scale
        name = self.options.camera
        if name == "overview":
            cam.lookat[:] = 0.3 * vessel + 0.7 * payload
            # from starboard, as far as the paper's barge is long (a longer vessel's length)
            cam.distance, cam.azimuth, cam.elevation = self.overview_distance, 60.0, -18.0
        elif name == "follow":
            # close on the payload (large in the frame), from 3 m above the mean surface so
            # that the surface stays in view with the payload seen through it
            cam.lookat[:] = payload
            cam.distance, cam.azimuth = 8.0 * far, 70.0
            cam.elevation = -math.degrees(math.asin(min(max((3.0 * far - payload[2])
                                                            / (8.0 * far), 0.2), 0.95)))
        else:  # under water, from beside and below the payload, aimed above it so that the
            # wire shows going up towards the surface
            cam.lookat[:] = payload
            cam.lookat[2] = min(payload[2] + min(-0.25 * payload[2], 2.5), -2.0)
            cam.distance, cam.azimuth, cam.elevation = 10.0 * far, 70.0, 10.0
        # draw the side of the surface the camera sees (a transparent layer costs a frame's
        # worth of blending): the top from above, the underside from below
        az, el = math.radians(cam.azimuth), math.radians(cam.elevation)
        eye = np.asarray(cam.lookat) - cam.distance * np.array(
            [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        self.eye = eye
        above = eye[2] > float(self.env.elevation(eye[0], eye[1], d.time))
        m = self.model
        m.geom_rgba[self.sea_geom, 3] = 0.3 if above else 0.0
        m.geom_rgba[self.sea_below_geom, 3] = 0.0 if above else 0.3
        if self.seabed >= 0:  # seen from above through the sea, its edge is a grey wedge
            m.geom_rgba[self.seabed, 3] = 0.0 if above else 1.0
        self._water_look(None if above else eye[2])
        return above

    def _water_look(self, camera_z: float | None) -> None:
        """Under the surface, the water's own look: objects fade into the water colour over
        WATER_VISIBILITY metres, and that colour and the light on the objects dim with the
        camera's depth as the daylight does (`daylight`): the depth cue. Above it, the air's
        haze and full light."""
        context = self.renderer._mjr_context
        fog_start, fog_end, fog_rgba, lights = self.air_look
        light = 1.0 if camera_z is None else daylight(camera_z)
        if camera_z is None:
            context.fogStart, context.fogEnd = fog_start, fog_end
            context.fogRGBA[:] = fog_rgba
        else:
            context.fogStart, context.fogEnd = 0.5, WATER_VISIBILITY
            context.fogRGBA[:] = [*(light * np.asarray(WATER)), 1.0]
        for owner, name, value in lights:
            getattr(owner, name)[:] = light * value

    def frame(self, t: float) -> np.ndarray:
        wet = self.pose(t)
        above = self._aim()
        # the GL copy of the sea's vertices and normals, for the side that is drawn
        mesh = self.surfaces[0 if above else 1][0]
        self.mujoco.mjr_uploadMesh(self.model, self.renderer._mjr_context, mesh)
        self.renderer.update_scene(self.data, self.camera)
        self._draw_tuggers(t)
        self._draw_jets(t)
        image = self.renderer.render()
        return inset(overlay(image, self._caption(t, wet)), *self.inset_series, t)

    def _draw_tuggers(self, t: float) -> None:
        """Each tugger line that pulls at t as a line from its vessel point to its pad-eye
        (they are forces, not bodies: the scene gets them as extra geoms)."""
        mujoco, d, scene = self.mujoco, self.data, self.renderer.scene
        i = self._record_index(t)
        vessel, payload = self.vessel_body, self.lift.handles.payload
        for (point, eye, *_), tension in zip(self.lift.parameters.tuggers,
                                             self.tugger_tensions, strict=True):
            if tension[i] <= 0.0 or scene.ngeom >= scene.maxgeom:
                continue
            start = d.xpos[vessel] + d.xmat[vessel].reshape(3, 3) @ np.asarray(point)
            end = d.xpos[payload] + d.xmat[payload].reshape(3, 3) @ np.asarray(eye)
            geom = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3),
                                np.zeros(9), np.array(TUGGER, np.float32))
            mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, self.line_radius, start,
                                 end)
            scene.ngeom += 1

    def _draw_jets(self, t: float) -> None:
        """Each thruster's jet at the DP's last control instant before t (dp.csv) as a pale
        plume from its disc along the jet: an ellipsoid as long as the jet runs until its
        centreline slows to JET_DRAWN_SPEED (at most JET_DRAWN_LENGTH), as wide as its
        half-width half-way (seamujoco.environment.jets), and no higher than the calm
        surface."""
        if self.jets is None:
            return
        from seamujoco.environment._jets_kernel import DECAY, SPREADING

        mujoco, d, scene = self.mujoco, self.data, self.renderer.scene
        times, thrusters = self.jets
        i = max(int(np.searchsorted(times, t + 1e-9)) - 1, 0)
        rot, origin = d.xmat[self.vessel_body].reshape(3, 3), d.xpos[self.vessel_body]
        draft = self.vessel_draft
        for thruster, direction, efflux in thrusters:
            u0, d0 = efflux[i], thruster.disc_diameter() / math.sqrt(2.0)
            reach = min(DECAY * u0 * d0 / JET_DRAWN_SPEED - DECAY * d0, JET_DRAWN_LENGTH)
            if not reach > 0.0 or scene.ngeom >= scene.maxgeom:
                continue
            disc = origin + rot @ np.array([thruster.x_m, thruster.y_m, thruster.height(draft)])
            heading = math.radians(direction[i])
            axis = np.array([math.cos(heading), math.sin(heading), 0.0])
            side = np.array([-axis[1], axis[0], 0.0])
            frame = np.column_stack([side, np.cross(axis, side), axis])  # z along the jet
            # its half-width at mid-length (the ellipsoid's widest), kept under the surface
            width = min(SPREADING * (0.5 * reach + DECAY * d0), max(-disc[2], 0.1))
            geom = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_ELLIPSOID,
                                np.array([width, width, 0.5 * reach]), disc + 0.5 * reach * axis,
                                frame.ravel(), np.array(JET, np.float32))
            scene.ngeom += 1

    def _caption(self, t: float, wet: bool) -> str:
        i = self._record_index(t)
        sea = self.scenario.sea
        state = (f"Hs {sea.hs_m:g} m  Tp {sea.tp_s:g} s" if sea.hs_m else
                 f"H {sea.wave_height_m:g} m  T {sea.wave_period_s:g} s" if sea.wave_height_m
                 else "calm")
        return (f"t = {t:7.1f} s   {state}   wire {self.tension[i] / 1e3:6.1f} kN   "
                f"payload depth {self.depth[i]:6.2f} m{'   WET' if wet else ''}")


def daylight(z: float) -> float:
    """The fraction of the surface's light drawn at height z (m, < 0 under water):
    exp(z / DAYLIGHT_E_FOLD), the open sea's fall-off, but never below DARKEST."""
    return max(math.exp(min(z, 0.0) / DAYLIGHT_E_FOLD), DARKEST)


def inset(image: np.ndarray, times: np.ndarray, tension: np.ndarray, depth: np.ndarray,
          t: float) -> np.ndarray:
    """A graph in the bottom-left corner: wire tension (kN, orange) and payload depth (m,
    cyan, down) against time over the rendered window, each scaled to its range (given in
    the labels), and a cursor at the frame's time t."""
    from PIL import Image, ImageDraw

    if len(times) < 2:
        return image
    height, width = image.shape[:2]
    w, h = int(0.4 * width), int(0.24 * height)
    x0, y0 = 8, height - h - 8
    pil = Image.fromarray(image)
    layer = Image.new("RGBA", pil.size, (0, 0, 0, 0))
    draw = ImageDraw.Draw(layer)
    draw.rectangle([x0, y0, x0 + w, y0 + h], fill=(0, 0, 0, 150))
    size = max(10, height // 48)
    font = _font(size)
    top, bottom = y0 + 2 * size + 8, y0 + h - 6
    span = max(times[-1] - times[0], 1e-9)

    def x_of(time):
        return x0 + 6 + (w - 12) * (time - times[0]) / span

    for values, colour, label, row in ((tension, (255, 160, 40), "wire tension", 0),
                                       (-depth, (80, 220, 255), "payload depth", 1)):
        low, high = float(np.min(values)), float(np.max(values))
        scale = (bottom - top) / max(high - low, 1e-9)
        points = [(x_of(a), bottom - (v - low) * scale) for a, v in zip(times, values,
                                                                         strict=True)]
        draw.line(points, fill=(*colour, 255), width=2)
        shown = (low, high) if row == 0 else (-high + 0.0, -low + 0.0)  # + 0.0: no "-0.0"
        unit = "kN" if row == 0 else "m"
        # decimals enough that the range's two ends differ (12.08 to 12.13, 40.1 to 53.9)
        decimals = int(np.clip(2 - math.floor(math.log10(max(high - low, 1e-3))), 0, 3))
        draw.text((x0 + 6, y0 + 4 + row * (size + 2)),
                  f"{label} {shown[0]:.{decimals}f} to {shown[1]:.{decimals}f} {unit}",
                  fill=(*colour, 255), font=font)
    cursor = x_of(min(max(t, times[0]), times[-1]))
    draw.line([(cursor, top), (cursor, bottom)], fill=(255, 255, 255, 230), width=1)
    return np.asarray(Image.alpha_composite(pil.convert("RGBA"), layer).convert("RGB"))


def _font(size: int):
    """Pillow's default font at ``size`` pixels (its bitmap font on an older Pillow)."""
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # older Pillow
        return ImageFont.load_default()


def overlay(image: np.ndarray, text: str) -> np.ndarray:
    """The caption in a dark band at the top of the frame."""
    from PIL import Image, ImageDraw

    pil = Image.fromarray(image)
    draw = ImageDraw.Draw(pil)
    size = max(12, image.shape[0] // 32)
    font = _font(size)
    draw.rectangle([0, 0, image.shape[1], size + 10], fill=(0, 0, 0))
    draw.text((8, 4), text, fill=(255, 255, 255), font=font)
    return np.asarray(pil)


STILL_INSET_S = 60.0
"""The inset graph of a still spans this many seconds either side of its frame."""

RENDERED_PAYLOAD = ("time_s", "submerged_fraction", "payload_depth_m")
RENDERED_CRANE = ("time_s", "wire_tension_N")
"""The recorded columns a render draws (the payload's colour, the inset graph)."""

REPLAY_COLUMNS = 2048
"""The most numbers a replay row holds (qpos of the largest model: 200 links of four, the
vessel's and the payload's seven, the slides)."""

MAX_FRAMES = 36_000
"""The most frames one render draws (20 minutes of 30 fps video, half an hour of drawing at
this machine's 20 frames/s)."""

MAX_SIDE = 4096
"""The largest frame width or height drawn (4K; an off-screen buffer of 100 000 px fails)."""


def _check_options(options: RenderOptions, out: Path) -> None:
    if options.camera not in CAMERAS:
        raise InputError(f"--camera: {options.camera!r} is not one of {', '.join(CAMERAS)}")
    video = out.suffix.lower() != ".png"  # H.264 wants sides in macroblocks; a PNG does not
    for key in ("width", "height"):
        value = getattr(options, key)
        if not 16 <= value <= MAX_SIDE or (video and value % 16):
            rule = "a multiple of 16 (H.264) from 16" if video else "from 16"
            raise InputError(f"--{key} = {value}: must be {rule} to {MAX_SIDE}")
    if not (math.isfinite(options.fps) and 1 <= options.fps <= 240):
        raise InputError(f"--fps = {options.fps}: must be within [1, 240] frames per second")
    if not (math.isfinite(options.speedup) and 0 < options.speedup <= 1000):
        raise InputError(f"--speedup = {options.speedup}: must be within (0, 1000]")
    for key in ("start", "end"):
        value = getattr(options, key)
        if value is not None and not math.isfinite(value):
            raise InputError(f"--{key} = {value}: must be a time in seconds")
    if out.is_dir() or out.suffix.lower() not in (".mp4", ".png"):
        raise InputError(f"--out {out}: must name an .mp4 file, or a .png for the one frame at "
                         "--start (not a folder)")


def check_recorded_run(run_dir: Path) -> np.ndarray:
    """The recorded times (s) of a run folder, after checking that what the renderer reads
    is there and whole: scenario.json valid, environment.json matching its fingerprint,
    replay.npz a plain (no pickle) archive whose arrays agree in length with finite poses,
    and the CSVs readable. One-line InputError otherwise."""
    from seamujoco.environment import Environment
    from seamujoco.scenario.load import scenario_from_dict

    for name in ("scenario.json", "environment.json", "replay.npz", "payload.csv", "crane.csv"):
        if not (run_dir / name).is_file():
            raise InputError(f"render: {run_dir} holds no recorded run ({name} missing)")
    try:
        scenario_from_dict(json.loads((run_dir / "scenario.json").read_text()), "scenario.json")
        Environment.from_dict(json.loads((run_dir / "environment.json").read_text()))
    except InputError as exc:
        raise InputError(f"render: {run_dir}: {exc}") from None
    except (ValueError, KeyError, TypeError, UnicodeDecodeError) as exc:
        raise InputError(f"render: {run_dir}: scenario.json or environment.json is not as the "
                         f"run wrote it ({type(exc).__name__}: {exc})") from None
    try:
        payload, crane = read_csv(run_dir / "payload.csv"), read_csv(run_dir / "crane.csv")
        # each array of the replay holds at most a row per recorded instant of at most
        # REPLAY_COLUMNS numbers: a larger member is not a run's (a decompression bomb)
        rows = len(payload["time_s"])
        check_archive(run_dir / "replay.npz", "replay archive",
                      max_total=3 * (8 * rows * REPLAY_COLUMNS + 4096)).close()
        with np.load(run_dir / "replay.npz", allow_pickle=False) as replay:
            times, qpos = replay["time_s"], replay["qpos"]
            lengths = replay["wire_length_m"]
    except InputError as exc:
        raise InputError(f"render: {exc}") from None
    except Exception as exc:  # numpy and zipfile raise many kinds on a damaged archive
        raise InputError(f"render: {run_dir}: replay.npz or a CSV is damaged "
                         f"({type(exc).__name__}: {exc})") from None
    for table, name, columns in ((payload, "payload.csv", RENDERED_PAYLOAD),
                                 (crane, "crane.csv", RENDERED_CRANE)):
        missing = [c for c in columns if c not in table]
        if missing:
            raise InputError(f"render: {run_dir}: {name} lacks the column "
                             f"{', '.join(missing)}")
    rows = {len(times), len(qpos), len(lengths), len(payload["time_s"]), len(crane["time_s"])}
    if (len(rows) != 1 or len(times) < 2 or qpos.ndim != 2 or not np.isfinite(qpos).all()
            or not np.isfinite(times).all() or not np.all(np.diff(times) > 0)
            or not np.isfinite(lengths).all() or not np.all(lengths > 0)):
        raise InputError(f"render: {run_dir}: replay.npz does not hold a recorded run "
                         "(rows of unequal length, non-finite poses, times or wire lengths, or "
                         "times out of order)")
    return times


def frame_times(start: float, end: float, fps: float, speedup: float) -> np.ndarray:
    """Simulated times of the frames: (end - start) x fps / speedup frames from start."""
    count = round(float((end - start) * fps / speedup))
    return start + np.arange(count) * speedup / fps


# ---- worker processes: each opens its own GL context and scene -------------------------
_WORKER: dict = {}


def _worker_init(run_dir: str, options: RenderOptions) -> None:
    gl_backend()
    _WORKER["scene"] = Scene(Path(run_dir), options)


def _worker_frames(times: np.ndarray) -> np.ndarray:
    scene = _WORKER["scene"]
    return np.stack([scene.frame(float(t)) for t in times])


def _still(run_dir: Path, out: Path, options: RenderOptions, t: float) -> dict:
    """The one frame at simulated time t as a PNG (for a report), written whole or not."""
    import time

    from PIL import Image

    t0 = time.perf_counter()
    scene = Scene(run_dir, options)
    try:
        image = scene.frame(t)
    finally:
        scene.close()
    from seamujoco.io.files import replacing

    with replacing(out, f".{os.getpid()}.part.png") as tmp:  # one name per process
        Image.fromarray(image).save(tmp, format="PNG")
    seconds = time.perf_counter() - t0
    return {"frames": 1, "time_s": t, "seconds": seconds, "fps_drawn": 1 / seconds,
            "fps_after_startup": math.nan}


def _has_index(path: Path) -> bool:
    """Whether an MP4 file holds its index (the moov box) among its top-level boxes."""
    try:
        with path.open("rb") as fh:
            while True:
                header = fh.read(8)
                if len(header) < 8:
                    return False
                size, kind = int.from_bytes(header[:4], "big"), header[4:]
                if kind == b"moov":
                    return True
                if size == 1:  # a 64-bit size follows
                    size = int.from_bytes(fh.read(8), "big") - 8
                if size < 8:
                    return False
                fh.seek(size - 8, os.SEEK_CUR)
    except OSError:
        return False


def _draw(writer, chunks: list, run_dir: Path, options: RenderOptions, bar):
    """Every chunk's frames drawn (in options.workers processes, at most one a chunk) and
    appended to ``writer`` in order; returns (time, frames) when the first chunk was out."""
    import multiprocessing
    import time

    first, done = None, 0
    workers = min(options.workers, len(chunks))  # no process without frames to draw
    if workers > 1:
        # one llvmpipe thread per drawing process: the processes share out the cores
        os.environ.setdefault("LP_NUM_THREADS", "1")
        ctx = multiprocessing.get_context("spawn")
        with ctx.Pool(workers, _worker_init, (str(run_dir), options)) as pool:
            for frames in pool.imap(_worker_frames, chunks):
                if first is None:
                    first = (time.perf_counter(), len(frames))
                for image in frames:
                    writer.append_data(image)
                done += len(frames)
                bar.advance_to(done)
        return first
    _worker_init(str(run_dir), options)
    try:
        for chunk in chunks:
            for image in _worker_frames(chunk):
                writer.append_data(image)
            if first is None:
                first = (time.perf_counter(), len(chunk))
            done += len(chunk)
            bar.advance_to(done)
    finally:
        _WORKER.pop("scene").close()
    return first


def render(run_dir, out, options: RenderOptions | None = None, progress: bool | None = None
           ) -> dict:
    """Render a recorded run into an MP4, or its frame at options.start into a PNG; returns
    {"frames", "seconds", "fps_drawn", "fps_after_startup"} (frames per second overall, and
    once the first frames are out)."""
    import time

    import imageio.v2 as imageio

    options = options or RenderOptions()
    run_dir, out = Path(run_dir), Path(out)
    _check_options(options, out)
    recorded = check_recorded_run(run_dir)
    check_gl()
    start = recorded[0] if options.start is None else options.start
    end = recorded[-1] if options.end is None else options.end
    if not recorded[0] <= start < end <= recorded[-1] + 1e-9:
        raise InputError(f"--start/--end: the window [{start:g}, {end:g}] s must lie within "
                         f"the recorded [{recorded[0]:g}, {recorded[-1]:g}] s")
    frames = (end - start) * options.fps / options.speedup
    if frames > MAX_FRAMES:
        raise InputError(f"--speedup {options.speedup:g}: {frames:.3g} frames at --fps "
                         f"{options.fps:g}, more than {MAX_FRAMES} (about "
                         f"{frames / 20 / 3600:.3g} h of drawing); raise --speedup or shorten "
                         "--start/--end")
    times = frame_times(start, end, options.fps, options.speedup)
    if not len(times):
        raise InputError(f"--start/--end: the window [{start:g}, {end:g}] s holds no frame at "
                         f"--fps {options.fps:g} and --speedup {options.speedup:g}")
    with preparing_out(out):
        out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix.lower() == ".png":  # the inset then spans a minute either side of it
        window = replace(options, start=max(start - STILL_INSET_S, recorded[0]),
                         end=options.end if options.end is not None
                         else min(start + STILL_INSET_S, recorded[-1]))
        return _still(run_dir, out, window, start)
    chunks = [times[i:i + 15] for i in range(0, len(times), 15)]
    from seamujoco.io.files import replacing
    from seamujoco.progress import progress_bar

    with replacing(out, f".{os.getpid()}.part.mp4") as tmp:  # one name per process
        tmp.touch()  # a folder ffmpeg cannot write: one line of ours, not ffmpeg's four
        writer = imageio.get_writer(tmp, fps=options.fps, codec="libx264",
                                    pixelformat="yuv420p", macro_block_size=16,
                                    ffmpeg_log_level="error",
                                    output_params=["-preset", "veryfast", "-crf", "23"])
        bar = progress_bar(len(times), progress, f"rendering {out.name}", "frames",
                           unit="frame")
        t0 = time.perf_counter()
        try:
            first = _draw(writer, chunks, run_dir, options, bar)
            writer.close()
            # ffmpeg writes the index (moov) last: a full disk leaves a video without one,
            # and ffmpeg's writer does not always say so
            if not _has_index(tmp):
                raise InputError(f"--out {out}: the video could not be written whole (is the "
                                 "disk full?); nothing was replaced")
        finally:
            writer.close()
            bar.close()
    end_time = time.perf_counter()
    seconds = end_time - t0
    steady = (len(times) - first[1]) / (end_time - first[0]) if first and len(chunks) > 1 \
        else math.nan
    return {"frames": len(times), "seconds": seconds,
            "fps_drawn": len(times) / seconds if seconds > 0 else math.inf,
            "fps_after_startup": steady}

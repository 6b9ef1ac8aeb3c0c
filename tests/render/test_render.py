"""Off-screen renders of a recorded quick run (issue 7): the MP4 decodes, has duration x fps
frames that change over time, the drawn sea is the Environment's, the payload is red exactly
while it is wet; no GL back end gives a one-line error naming the package."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from seamujoco import Environment
from seamujoco.cli import main
from seamujoco.render import RenderOptions, Scene, render

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "scenarios" / "quick.toml"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    assert main(["run", str(QUICK), "--out", str(out), "--no-plots"]) == 0
    return out


def test_video_decodes_with_the_frame_count_and_changes(run_dir, tmp_path):
    import imageio.v2 as imageio

    video = tmp_path / "quick.mp4"
    done = render(run_dir, video, RenderOptions(fps=10.0, start=2.0, end=5.0, workers=2))
    assert done["frames"] == 30
    reader = imageio.get_reader(video)
    meta = reader.get_meta_data()
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    frames = [np.asarray(f, float) for f in reader]
    assert len(frames) == 30 and frames[0].shape == (480, 640, 3)
    assert np.abs(frames[-1] - frames[0]).mean() > 1.0  # the sea and the lift moved


def test_a_png_out_is_the_one_frame_at_start(run_dir, tmp_path):
    """Issue 16, stills for a report: `--out F.png --start T` writes the frame the video
    shows at T (the same picture within H.264's loss) and nothing beside it."""
    import imageio.v2 as imageio

    still = tmp_path / "still.png"
    assert main(["render", str(run_dir), "--out", str(still), "--start", "5",
                 "--camera", "follow"]) == 0
    video = tmp_path / "clip.mp4"
    render(run_dir, video, RenderOptions(fps=10.0, start=5.0, end=6.0, camera="follow",
                                         workers=1))
    picture = imageio.imread(still).astype(float)
    first = np.asarray(imageio.get_reader(video).get_data(0), float)
    assert picture.shape == (480, 640, 3)
    assert np.abs(picture - first).mean() < 3.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4", "still.png"]


def test_the_drawn_sea_is_the_environment_s(run_dir):
    """Mesh vertices, back in world coordinates, lie on the Environment's elevation."""
    scene = Scene(run_dir, RenderOptions())
    try:
        env = Environment.from_dict(json.loads((run_dir / "environment.json").read_text()))
        m = scene.model
        for t in (3.0, 11.4):
            scene.pose(t)
            mesh, rot, pos, _ = scene.surfaces[0]
            start = m.mesh_vertadr[mesh]
            local = m.mesh_vert[start:start + m.mesh_vertnum[mesh]].astype(float)
            world = local @ rot.T + pos
            expected = env.elevation(world[:, 0], world[:, 1], t)
            assert np.abs(world[:, 2] - expected).max() < 1e-4  # float32 vertices
            assert np.ptp(world[:, 2]) > 0.5  # a real sea, not a flat one
    finally:
        scene.close()


def test_payload_is_red_exactly_while_wet(run_dir):
    """Frames at the record times with the camera on the payload: the payload's pixels are red
    in the frames whose recorded submerged fraction is > 0, yellow otherwise."""
    payload = np.genfromtxt(run_dir / "payload.csv", delimiter=",", names=True)
    options = RenderOptions(camera="follow")
    scene = Scene(run_dir, options)
    try:
        seen = set()
        for t in np.arange(2.0, 8.0, 0.1):
            i = int(np.argmin(np.abs(payload["time_s"] - t)))
            wet = payload["submerged_fraction"][i] > 0.0
            image = scene.frame(float(payload["time_s"][i]))
            # the box fills the centre of the frame: red there, or yellow (r ~ 1.2 g)
            r, g, _ = np.median(image[226:256, 305:336].reshape(-1, 3), axis=0)
            assert (r > 1.4 * g) == wet, (t, wet, r, g)
            seen.add(wet)
        assert seen == {True, False}  # the window crosses the surface
    finally:
        scene.close()


def test_no_gl_back_end_is_a_clear_error_with_exit_code_2(run_dir, tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["MUJOCO_GL"] = "glfw"  # needs a display: none here
    proc = subprocess.run([sys.executable, "-m", "seamujoco", "render", str(run_dir), "--out",
                           str(tmp_path / "x.mp4")], env=env, capture_output=True, text=True)
    assert proc.returncode == 2
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("seamujoco: error: render:") and "libosmesa6" in last
    assert "Traceback" not in proc.stderr


def test_run_with_render_writes_the_video(tmp_path):
    import imageio.v2 as imageio

    short = tmp_path / "short.toml"
    short.write_text(f'include = "{QUICK}"\nduration_s = 2.0\n')
    out = tmp_path / "out"
    assert main(["run", str(short), "--out", str(out), "--no-plots", "--render", "--width",
                 "320", "--height", "240", "--fps", "10", "--workers", "1"]) == 0
    assert imageio.get_reader(out / "render.mp4").count_frames() == 20


def _damaged(run_dir: Path, tmp_path: Path, damage: str) -> Path:
    """A copy of the recorded run with one file damaged."""
    import shutil

    copy = tmp_path / "run"
    shutil.copytree(run_dir, copy)
    replay = copy / "replay.npz"
    if damage == "truncated replay":
        replay.write_bytes(replay.read_bytes()[:1000])
    elif damage == "empty replay":
        replay.write_bytes(b"")
    elif damage == "object replay":  # a pickle inside: never loaded
        np.savez(replay, time_s=np.array([0.0, 0.1]), qpos=np.array([{"a": 1}, {"b": 2}]),
                 wire_length_m=np.array([1.0, 1.0]))
    elif damage == "tampered environment":
        env = json.loads((copy / "environment.json").read_text())
        env["constants"]["g"] = 9.8
        (copy / "environment.json").write_text(json.dumps(env))
    elif damage == "tampered scenario":
        (copy / "scenario.json").write_text("{not json")
    elif damage == "bomb replay":  # 128 MiB of zeros in a 128 kB archive
        np.savez_compressed(replay, time_s=np.arange(2.0), qpos=np.zeros((2, 1 << 23)),
                            wire_length_m=np.ones(2))
    elif damage == "nan wire length":
        with np.load(replay) as data:
            arrays = dict(data)
        arrays["wire_length_m"][3] = np.nan
        np.savez(replay, **arrays)
    elif damage == "environment without fingerprint":
        env = json.loads((copy / "environment.json").read_text())
        env.pop("fingerprint")
        (copy / "environment.json").write_text(json.dumps(env))
    return copy


def test_a_png_takes_any_size_a_video_sides_in_macroblocks(run_dir, tmp_path, capsys):
    """--height 540 is refused for H.264 (a multiple of 16), not for a PNG still."""
    import imageio.v2 as imageio

    still = tmp_path / "still.png"
    assert main(["render", str(run_dir), "--out", str(still), "--start", "5",
                 "--width", "960", "--height", "540"]) == 0
    assert imageio.imread(still).shape == (540, 960, 3)
    assert main(["render", str(run_dir), "--out", str(tmp_path / "x.mp4"),
                 "--height", "540"]) == 2
    assert "--height = 540: must be a multiple of 16 (H.264)" in capsys.readouterr().err


@pytest.mark.parametrize("args, expected", [
    (["--fps", "nan"], "--fps = nan"), (["--speedup", "inf"], "--speedup = inf"),
    (["--fps", "0"], "--fps = 0"), (["--width", "100000"], "--width = 100000"),
    (["--start", "3.0", "--end", "3.01"], "holds no frame"),
    (["--start", "nan"], "--start = nan"),
    # too many frames, with how long they would take (a number, not 300 digits of one)
    (["--speedup", "1e-4"], "more than 36000 (about 83.3 h of drawing)"),
    (["--speedup", "1e-300"], "(about 8.33e+297 h of drawing)"),
])
def test_bad_render_options_are_one_line_exit_2(run_dir, tmp_path, capsys, args, expected):
    out = tmp_path / "x.mp4"
    assert main(["render", str(run_dir), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err, err
    assert not list(tmp_path.iterdir())  # nothing written, no .part.mp4


@pytest.mark.parametrize("where", ["/", "folder"])
def test_an_out_that_is_a_folder_is_refused(run_dir, tmp_path, capsys, where):
    out = "/" if where == "/" else str(tmp_path)
    assert main(["render", str(run_dir), "--out", out]) == 2
    assert "must name an .mp4 file, or a .png" in capsys.readouterr().err
    assert not list(tmp_path.glob("*.part.mp4"))


@pytest.mark.parametrize("damage", ["truncated replay", "empty replay", "object replay",
                                    "tampered environment", "tampered scenario", "bomb replay",
                                    "nan wire length", "environment without fingerprint"])
def test_a_damaged_run_folder_is_one_line_exit_2(run_dir, tmp_path, capsys, damage):
    copy = _damaged(run_dir, tmp_path, damage)
    assert main(["render", str(copy), "--out", str(tmp_path / "x.mp4")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "render:" in err and "Traceback" not in err, err
    if damage == "tampered environment":
        assert "does not match its fingerprint" in err
    assert not (tmp_path / "x.mp4").exists()


def test_follow_camera_keeps_the_payload_large_and_apart_from_the_hull(run_dir, monkeypatch):
    """Issue 16: in the follow camera the payload covers at least 2 % of the frame (its
    footprint: the pixels that change when it is not drawn), in the air and under water; its
    colours stand apart from the hull's."""
    from seamujoco import render as rendering

    scene = Scene(run_dir, RenderOptions(camera="follow"))
    try:
        for t in (2.0, 12.0):  # above the water, then 3 m under it
            drawn = scene.frame(t).astype(int)
            monkeypatch.setattr(rendering, "WET", (*rendering.WET[:3], 0.0))
            monkeypatch.setattr(rendering, "DRY", (*rendering.DRY[:3], 0.0))
            hidden = scene.frame(t).astype(int)
            monkeypatch.undo()
            footprint = np.abs(drawn - hidden).max(axis=2) > 30
            assert footprint.mean() >= 0.02, (t, footprint.mean())
    finally:
        scene.close()
    for colour in (rendering.WET, rendering.DRY):
        assert np.linalg.norm(np.subtract(colour[:3], rendering.HULL[:3])) > 0.5


def test_the_inset_graph_draws_tension_and_depth_with_a_moving_cursor():
    """Issue 16: the inset (bottom left) carries the wire tension (orange) and the payload
    depth (cyan) over the window, and its cursor moves with the frame's time."""
    from seamujoco.render import inset

    times = np.linspace(0.0, 10.0, 101)
    blank = np.full((480, 640, 3), 128, np.uint8)
    early = inset(blank, times, 40.0 + np.sin(times), 0.3 * times, 2.0).astype(int)
    late = inset(blank, times, 40.0 + np.sin(times), 0.3 * times, 8.0).astype(int)
    box = early[480 - int(0.24 * 480) - 8:472, 8:8 + 256]
    orange = (box[..., 0] > 200) & (box[..., 1] > 120) & (box[..., 2] < 90)
    cyan = (box[..., 0] < 120) & (box[..., 1] > 180) & (box[..., 2] > 200)
    assert orange.sum() > 200 and cyan.sum() > 200
    moved = np.flatnonzero(np.abs(early - late).max(axis=(0, 2)) > 50)
    assert moved.size and moved.min() < 8 + 0.3 * 256 < 8 + 0.7 * 256 < moved.max()
    assert (early[:300] == blank[:300]).all()  # the rest of the frame is untouched


def test_the_sea_shows_the_waves(run_dir):
    """Issue 16: the sea's shading follows the wave field: in the overview, the open sea
    (right of the hull, clear of the inset) changes by more than 5 grey levels on average in
    2 s of waves of Tp 7 s (a flat-looking sea changed by 2)."""
    scene = Scene(run_dir, RenderOptions(camera="overview"))
    try:
        a, b = (scene.frame(t)[300:470, 300:620].astype(float) for t in (4.0, 6.0))
    finally:
        scene.close()
    assert np.abs(a - b).mean() > 5.0


def test_under_water_the_view_fades_into_a_water_colour_that_darkens_with_depth(run_dir):
    """Issue 16, the depth cue: seen from the underwater camera, the open water (the bottom
    right, rays that meet nothing within the visibility) is the water colour dimmed by the
    daylight's fall-off exp(z_camera / 30 m), to 2 grey levels; the camera is deeper than
    3.5 m there, so that colour is darker than at the surface by more than 10 %."""
    from seamujoco import render as rendering

    scene = Scene(run_dir, RenderOptions(camera="underwater"))
    try:
        drawn = scene.frame(12.0).astype(float)
        depth_m = -scene.eye[2]
    finally:
        scene.close()
    assert depth_m > 3.5
    water = 255 * np.asarray(rendering.WATER) * np.exp(-depth_m / rendering.DAYLIGHT_E_FOLD)
    assert rendering.daylight(-depth_m) == pytest.approx(water.sum() / 255 / sum(rendering.WATER))
    assert rendering.daylight(-200.0) == rendering.DARKEST
    corner = drawn[-40:, -60:].reshape(-1, 3)
    assert np.abs(corner.mean(axis=0) - water).max() < 2.0, (corner.mean(axis=0), water)
    assert np.abs(corner - water).max() < 4.0
    assert corner.mean(axis=0).sum() < 0.9 * 255 * sum(rendering.WATER)


def test_a_video_cut_short_is_told_from_a_whole_one(run_dir, tmp_path):
    """A full disk leaves an MP4 without its index (ffmpeg writes the moov box last), which
    render then refuses to move into place; a whole one has it."""
    from seamujoco.render import _has_index

    video = tmp_path / "clip.mp4"
    render(run_dir, video, RenderOptions(fps=10.0, start=5.0, end=6.0, workers=1))
    assert _has_index(video)
    data = video.read_bytes()
    cut = tmp_path / "cut.mp4"
    cut.write_bytes(data[: len(data) // 2])
    assert not _has_index(cut)


def test_the_render_draws_each_thrusters_jet_from_its_disc(tmp_path):
    """With [dp] jets (issue 33) each thruster's jet is drawn: a plume from its disc along the
    direction dp.csv records, as long as the jet runs until its centreline is 0.25 m/s
    (u_c = B u_0 d_0 / x', seamujoco.environment.jets); a run without jets draws none."""
    from seamujoco import load_scenario, run
    from seamujoco.environment._jets_kernel import DECAY
    from seamujoco.io.files import read_csv
    from seamujoco.render import JET_DRAWN_SPEED

    sc = load_scenario(ROOT / "scenarios" / "quick_jets.toml")
    sc = sc.model_copy(update={"duration_s": 3.0})
    assert run(sc, tmp_path / "run", progress=False, plots=False).status == "completed"
    scene = Scene(tmp_path / "run", RenderOptions())
    try:
        scene.pose(2.0)
        scene.renderer.update_scene(scene.data, scene.camera)
        before = scene.renderer.scene.ngeom
        scene._draw_jets(2.0)
        drawn = [scene.renderer.scene.geoms[i] for i in range(before,
                                                             scene.renderer.scene.ngeom)]
    finally:
        scene.close()
    dp = read_csv(tmp_path / "run" / "dp.csv")
    row = int(np.searchsorted(dp["time_s"], 2.0 + 1e-9)) - 1
    assert len(drawn) == len(sc.vessel.thrusters)
    for geom, thruster in zip(drawn, sc.vessel.thrusters, strict=True):
        u0, d0 = dp[f"{thruster.name}_jet_efflux_m_s"][row], thruster.disc_diameter() / 2**0.5
        reach = DECAY * u0 * d0 / JET_DRAWN_SPEED - DECAY * d0
        assert 2.0 * geom.size[2] == pytest.approx(min(reach, 60.0), rel=1e-6)
        heading = np.radians(dp[f"{thruster.name}_jet_direction_deg"][row])
        axis = geom.mat.reshape(3, 3)[:, 2]
        np.testing.assert_allclose(axis, [np.cos(heading), np.sin(heading), 0.0], atol=1e-6)


def test_a_run_without_jets_draws_none(run_dir):
    scene = Scene(run_dir, RenderOptions())
    try:
        assert scene.jets is None
    finally:
        scene.close()

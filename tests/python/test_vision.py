"""myoctl.vision: off-screen rendering, AprilTag detection and marker poses.

The renderer's GL backend is fixed per process (MuJoCo 2.2 loads its OpenGL
entry points from one library), so the test comparing EGL with OSMesa runs
each backend in a subprocess; everything else uses this process's backend.
"""
import os
import subprocess
import sys
import textwrap
import threading
import zlib

import numpy as np
import pytest

import myoctl
from myoctl import vision
from threads_util import in_threads  # noqa: E402  (tests/python is on sys.path under pytest)

W, H = 640, 480


def tag_scene(tmp_path, tags, fovy=45.0):
    """An MJCF scene: camera "cam" at the origin looking along world +y, and
    each tag (name, id, size, position in the camera's OpenCV frame, roll)
    as a static textured box whose front face lies on site marker_<name>."""
    layout = vision.tag_family_layout("tag36h11")
    assets, bodies, numerics = [], [], []
    for name, tag_id, size, (x, y, z), roll in tags:
        png = vision.tag_texture_name("tag36h11", tag_id)
        vision.make_tag_texture("tag36h11", tag_id, 320, str(tmp_path / png))
        half = layout.printed_size(size) / 2
        assets.append(f'<texture name="t{name}" type="2d" file="{png}"/>'
                      f'<material name="m{name}" texture="t{name}" specular="0" shininess="0"/>')
        numerics.append(f'<numeric name="tag:marker_{name}" data="{tag_id} {size}"/>')
        # OpenCV camera frame (x right, y down, z forward) -> world: x, z, -y.
        c, s = np.cos(roll), np.sin(roll)
        xa = (c, 0.0, s)  # tag x in world, rolled about the tag normal (-y)
        ya = (-s, 0.0, c)
        bodies.append(
            f'<body name="{name}" pos="{x} {z} {-y}" xyaxes="{xa[0]} {xa[1]} {xa[2]} {ya[0]} {ya[1]} {ya[2]}">'
            f'<geom type="box" size="{half} {half} 0.001" pos="0 0 -0.001" material="m{name}" rgba="1 1 1 1"/>'
            f'<site name="marker_{name}"/></body>')
    xml = f"""<mujoco model="tags">
      <visual><headlight ambient="0.6 0.6 0.6" diffuse="0.4 0.4 0.4" specular="0 0 0"/></visual>
      <statistic extent="2" center="0 1.5 0"/>
      <custom>{''.join(numerics)}</custom>
      <asset>{''.join(assets)}</asset>
      <worldbody>
        <camera name="cam" pos="0 0 0" xyaxes="1 0 0 0 0 1" fovy="{fovy}"/>
        {''.join(bodies)}
      </worldbody>
    </mujoco>"""
    path = tmp_path / "scene.xml"
    path.write_text(xml)
    return str(path)


@pytest.fixture(scope="module")
def manipulator():
    plant = myoctl.sim.Plant("manipulator6_markers")
    plant.home()
    return plant


@pytest.fixture(scope="module")
def manipulator_renderer(manipulator):
    return vision.OffscreenRenderer(manipulator, W, H)


def test_tag_texture_png_and_image(tmp_path):
    img = vision.make_tag_image("tag36h11", 3, 100)
    assert img.dtype == np.uint8 and img.shape == (100, 100)
    assert (img[:10] == 255).all() and (img[:, -10:] == 255).all()  # white border
    assert (img[10:20, 10:90] == 0).all()  # black square's top edge
    path = tmp_path / "t.png"
    vision.make_tag_texture("tag36h11", 3, 320, str(path))
    assert path.read_bytes()[1:4] == b"PNG"
    # Every chunk's CRC-32 holds (Pillow, below, does not check IDAT's).
    data, at, types = path.read_bytes(), 8, []
    while at < len(data):
        n = int.from_bytes(data[at:at + 4], "big")
        types.append(data[at + 4:at + 8])
        assert zlib.crc32(data[at + 4:at + 8 + n]) == int.from_bytes(data[at + 8 + n:at + 12 + n], "big")
        at += 12 + n
    assert types == [b"IHDR", b"IDAT", b"IEND"]
    # Decoded by another reader (matplotlib, through Pillow): the same pixels.
    mpl_image = pytest.importorskip("matplotlib.image")
    decoded = np.round(mpl_image.imread(str(path)) * 255).astype(np.uint8)
    assert np.array_equal(decoded, vision.make_tag_image("tag36h11", 3, 320))
    assert vision.tag_texture_name("tag36h11", 10) == "tag36h11_00010.png"
    with pytest.raises(ValueError, match="multiple of 10"):
        vision.make_tag_image("tag36h11", 0, 105)
    with pytest.raises(ValueError, match="id"):
        vision.make_tag_image("tag36h11", 587, 100)
    with pytest.raises(ValueError, match="tag36h11"):
        vision.make_tag_image("tag99h9", 0, 100)


def test_bundled_tag_textures_match_the_generator():
    """models/textures holds the PNGs the models load (golden data,
    regenerated on purpose by models/textures/make_textures.py): each equals
    make_tag_image at 320 px."""
    mpl_image = pytest.importorskip("matplotlib.image")
    textures = os.path.join(os.path.dirname(myoctl.sim.find_model("manipulator6_markers")), "textures")
    for tag_id in list(range(7)) + [10]:
        png = os.path.join(textures, vision.tag_texture_name("tag36h11", tag_id))
        assert os.path.isfile(png), png
        pixels = np.round(mpl_image.imread(png) * 255).astype(np.uint8)
        assert np.array_equal(pixels, vision.make_tag_image("tag36h11", tag_id, 320)), png


def test_renderer_image_depth_intrinsics_and_camera_pose(manipulator, manipulator_renderer):
    r = manipulator_renderer
    assert r.backend in ("egl", "osmesa") and r.backend == vision.process_gl_backend()
    assert r.camera_names == ["scene_camera"]
    img = r.render("scene_camera")
    assert img.dtype == np.uint8 and img.shape == (H, W, 3) and img.flags.c_contiguous
    assert np.array_equal(img, r.render(0))
    # The floor is in the lower part of the picture (rows top to bottom).
    assert img[-20:].mean() > img[:20].mean() + 50
    depth = r.render_depth("scene_camera")
    assert depth.dtype == np.float32 and depth.shape == (H, W)
    assert np.all(depth > 0) and np.all(depth <= r.zfar * 1.001)
    K = r.intrinsics("scene_camera")
    f = (H / 2) / np.tan(np.radians(38) / 2)
    np.testing.assert_allclose(K, [[f, 0, (W - 1) / 2], [0, f, (H - 1) / 2], [0, 0, 1]])
    pose = r.camera_pose("scene_camera")
    np.testing.assert_allclose(pose.position, [0.3, -2.0, 0.5], atol=1e-12)
    # OpenCV frame: z forward = world +y, y down = world -z.
    np.testing.assert_allclose(pose.rotation[:, 2], [0, 1, 0], atol=1e-9)
    np.testing.assert_allclose(pose["rotation"][:, 1], [0, 0, -1], atol=1e-9)
    # The base tag's centre (site) projects where its pixels' depth is the
    # site's distance along the optical axis.
    site = manipulator.ground_truth().marker_positions[0]
    p_cam = pose.inverse().apply(site)
    u, v, _ = K @ p_cam / p_cam[2]
    assert abs(depth[int(round(v)), int(round(u))] - p_cam[2]) < 2e-3


def test_renderer_bad_arguments(manipulator, manipulator_renderer):
    with pytest.raises(ValueError, match="scene_camera"):
        manipulator_renderer.render("no_camera")
    with pytest.raises(ValueError, match="camera"):
        manipulator_renderer.render(5)
    with pytest.raises(ValueError, match="camera"):
        manipulator_renderer.render(1.5)
    with pytest.raises(ValueError, match="width"):
        vision.OffscreenRenderer(manipulator, 0, 10)
    with pytest.raises(ValueError, match="backend"):
        vision.OffscreenRenderer(manipulator, 10, 10, backend="vulkan")


def test_renderer_is_safe_from_several_threads(manipulator_renderer):
    ref = manipulator_renderer.render(0)
    for img in in_threads(4, lambda i: manipulator_renderer.render(0)):
        assert np.array_equal(img, ref)


def test_tracker_round_trip_on_a_rendered_scene(tmp_path):
    tags = [("a", 0, 0.12, (-0.25, 0.1, 1.2), 0.3),
            ("b", 7, 0.16, (0.3, -0.15, 2.0), -1.0),
            ("c", 42, 0.2, (0.0, 0.0, 2.4), 2.5)]
    plant = myoctl.sim.Plant(tag_scene(tmp_path, tags))
    r = vision.OffscreenRenderer(plant, W, H)
    K = r.intrinsics("cam")
    tracker = vision.AprilTagTracker("tag36h11", tag_size=0.1, K=K)
    for _, tag_id, size, _, _ in tags:
        tracker.set_tag_size(tag_id, size)
    img = r.render("cam")
    cam = r.camera_pose("cam")
    truth = {m.tag_id: m for m in vision.tagged_markers(plant)}
    found = tracker.detect_world(img, cam)
    assert [d.id for d in found] == [0, 7, 42]
    gt = vision.MarkerObserver(plant, "cam", W, H).ground_truth()
    for d in found:
        site = truth[d.id].site
        assert np.linalg.norm(d.position - gt[site]["position"]) < 0.003
        assert np.degrees(vision.rotation_angle(d.rotation, gt[site]["rotation"])) < 1.0
        assert d.corners.shape == (4, 2) and d.center.shape == (2,)
        assert 1 <= len(d.candidates) <= 2
        for c in d.candidates:
            assert np.linalg.det(c.pose.rotation) == pytest.approx(1.0)
        assert d.reprojection_error == d.candidates[d.chosen].reprojection_error
    # Camera-frame poses compose with the camera pose to the world ones.
    for dc, dw in zip(tracker.detect(img), found):
        np.testing.assert_allclose((cam * dc.pose).position, dw.position, atol=1e-9)
    # Gray input and non-contiguous views give the same detections.
    gray = (0.299 * img[..., 0] + 0.587 * img[..., 1] + 0.114 * img[..., 2] + 0.5).astype(np.uint8)
    assert [d.id for d in tracker.detect(gray)] == [0, 7, 42]
    padded = np.zeros((H, W + 13, 3), np.uint8)
    padded[:, :W] = img
    view = padded[:, :W]  # row stride > width * 3: read in place
    assert not view.flags.c_contiguous
    np.testing.assert_allclose(tracker.detect(view)[0].corners, tracker.detect(img)[0].corners)
    bgr = img[..., ::-1]  # negative channel stride: copied first
    assert [d.id for d in tracker.detect(bgr)] == [0, 7, 42]
    # Previous poses (Pose, dict or tuple) are accepted.
    prev = {0: found[0].pose, 7: found[1].pose.as_dict(), 42: (found[2].rotation, found[2].position)}
    assert [d.id for d in tracker.detect_world(img, cam, previous=prev)] == [0, 7, 42]


def test_tracker_bad_input_is_a_value_error():
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    t = vision.AprilTagTracker(tag_size=0.1, K=K)
    assert t.family == "tag36h11" and t.settings.decimate == 1.0
    with pytest.raises(ValueError, match="dtype uint8"):
        t.detect(np.zeros((48, 64), np.float32))
    with pytest.raises(ValueError, match="channels"):
        t.detect(np.zeros((48, 64, 4), np.uint8))
    with pytest.raises(ValueError, match="shape"):
        t.detect(np.zeros(64, np.uint8))
    with pytest.raises(ValueError, match="at least 8"):
        t.detect(np.zeros((4, 64), np.uint8))
    with pytest.raises(ValueError, match="numpy array"):
        t.detect([[0, 1], [2, 3]])
    with pytest.raises(ValueError, match="tag_size"):
        vision.AprilTagTracker(tag_size=0.0, K=K)
    with pytest.raises(ValueError, match="tag_size"):
        vision.AprilTagTracker(tag_size=-1.0, K=K)
    with pytest.raises(ValueError, match="unknown tag family"):
        vision.AprilTagTracker("tag12x", tag_size=0.1, K=K)
    with pytest.raises(ValueError, match="K"):
        vision.AprilTagTracker(tag_size=0.1, K=np.eye(3) * -1)
    with pytest.raises(ValueError, match="dist"):
        vision.AprilTagTracker(tag_size=0.1, K=K, dist=np.zeros(3))
    with pytest.raises(ValueError, match="decimate"):
        vision.AprilTagTracker(tag_size=0.1, K=K, decimate=0.5)
    with pytest.raises(ValueError, match="camera_pose"):
        t.detect_world(np.zeros((48, 64), np.uint8), {"rotation": np.eye(3) * 2, "position": np.zeros(3)})
    with pytest.raises(ValueError, match="rotation"):
        vision.Pose(np.diag([1.0, 1.0, -1.0]), np.zeros(3))  # a reflection
    assert t.detect(np.full((48, 64), 128, np.uint8)) == []


def test_seven_manipulator_markers_from_the_default_camera(manipulator):
    obs = vision.MarkerObserver(manipulator, 0, W, H, keep_image=True)
    assert [m.site for m in obs.markers] == [f"marker_{n}" for n in
                                             ["base", "link1", "link2", "link3", "link4", "link5", "link6"]]
    frame = obs.observe()
    assert sorted(frame.poses) == sorted(m.site for m in obs.markers)
    assert sorted(frame.ground_truth) == sorted(frame.poses)
    assert frame.image.shape == (H, W, 3)
    for name, seen in frame.poses.items():
        gt = frame.ground_truth[name]
        assert seen["position"].shape == (3,) and seen["rotation"].shape == (3, 3)
        assert np.linalg.norm(seen["position"] - gt["position"]) < 0.015, name
        assert np.degrees(vision.rotation_angle(seen["rotation"], gt["rotation"])) < 10, name
    # Ground truth agrees with the plant's own (noise-free) marker positions.
    truth = manipulator.ground_truth()
    for k, name in enumerate(manipulator.marker_names):
        np.testing.assert_allclose(frame.ground_truth[name]["position"], truth.marker_positions[k], atol=1e-9)


def test_observer_sees_moved_markers_and_never_invents_missing_ones(manipulator):
    obs = vision.MarkerObserver(manipulator, "scene_camera", W, H, markers=["marker_link5", "marker_link6"])
    assert [m.tag_id for m in obs.markers] == [5, 6]
    # Yaw the arm by 90 degrees: the tags on links 1..6 turn edge-on to the
    # camera and disappear; the base tag is not among these markers at all.
    q = np.array([1.571, 0.5, 1.0, 0.0, 0.6, 0.0])
    manipulator.set_joint_positions(q)
    frame = obs.observe()
    assert frame.poses == {}
    assert sorted(frame.ground_truth) == ["marker_link5", "marker_link6"]
    manipulator.set_joint_positions(np.array([0.2, 0.3, 0.8, 0.0, 0.4, 0.0]))
    frame = obs.observe()
    assert sorted(frame.poses) == ["marker_link5", "marker_link6"]
    for name, seen in frame.poses.items():
        assert np.linalg.norm(seen["position"] - frame.ground_truth[name]["position"]) < 0.015
    manipulator.home()
    custom = vision.MarkerObserver(manipulator, 0, W, H, markers={"marker_link3": (3, 0.06)})
    assert list(custom.observe().poses) == ["marker_link3"]
    with pytest.raises(ValueError, match="tag id 3 used by two markers"):
        vision.MarkerObserver(manipulator, 0, W, H, markers={"marker_link3": (3, 0.06), "marker_link4": (3, 0.06)})
    with pytest.raises(ValueError, match="no site"):
        vision.MarkerObserver(manipulator, 0, W, H, markers={"nope": (3, 0.06)})
    with pytest.raises(ValueError, match="camera"):
        vision.MarkerObserver(manipulator, "nope", W, H)


BACKEND_SNIPPET = textwrap.dedent("""
    import sys, numpy as np, myoctl
    from myoctl import vision
    plant = myoctl.sim.Plant("manipulator6_markers")
    plant.home()
    r = vision.OffscreenRenderer(plant, 320, 240, backend=sys.argv[1])
    assert r.backend == sys.argv[1], r.backend
    np.save(sys.argv[2], r.render(0))
""")


def test_egl_and_osmesa_give_the_same_image(tmp_path):
    images = {}
    for backend in ("egl", "osmesa"):
        out = tmp_path / f"{backend}.npy"
        subprocess.run([sys.executable, "-c", BACKEND_SNIPPET, backend, str(out)], check=True, env=os.environ.copy())
        images[backend] = np.load(out).astype(int)
    diff = np.abs(images["egl"] - images["osmesa"])
    assert images["egl"].shape == (240, 320, 3)
    assert diff.max() <= 16 and (diff > 8).mean() < 1e-3


def test_no_backend_error_names_what_was_tried():
    env = dict(os.environ, MYOCTL_EGL_LIBRARY="libEGL-missing.so.1", MYOCTL_OSMESA_LIBRARY="libOSMesa-missing.so.8")
    code = ("import myoctl\n"
            "from myoctl import vision\n"
            "p = myoctl.sim.Plant('manipulator6_markers')\n"
            "vision.OffscreenRenderer(p, 64, 48)\n")
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert res.returncode != 0
    assert "RuntimeError: no OpenGL backend could be opened" in res.stderr
    assert "egl: cannot load libEGL-missing.so.1" in res.stderr
    assert "osmesa: cannot load libOSMesa-missing.so.8" in res.stderr


def test_arm7_hand_tag_is_tracked_from_the_head_camera():
    """The hand's tag (id 10) seen by head_camera with the arm raised in front."""
    plant = myoctl.sim.Plant("arm7_pam17")
    plant.set_joint_positions(np.array([1.2, 0.3, 0.0, 0.8, 0.0, 0.0, 0.0]))
    obs = vision.MarkerObserver(plant, "head_camera", W, H)
    assert [(m.site, m.tag_id, m.tag_size) for m in obs.markers] == [("marker_hand", 10, 0.06)]
    frame = obs.observe()
    assert list(frame.poses) == ["marker_hand"]
    seen, gt = frame.poses["marker_hand"], frame.ground_truth["marker_hand"]
    assert seen["tag_id"] == 10
    assert np.linalg.norm(seen["position"] - gt["position"]) < 0.005
    assert np.degrees(vision.rotation_angle(seen["rotation"], gt["rotation"])) < 2.0


def test_auto_falls_back_to_osmesa_when_egl_cannot_open():
    env = dict(os.environ, MYOCTL_EGL_LIBRARY="libEGL-missing.so.1")
    code = ("import myoctl\n"
            "from myoctl import vision\n"
            "p = myoctl.sim.Plant('manipulator6_markers')\n"
            "o = vision.MarkerObserver(p, 0, 640, 480)\n"
            "print(o.renderer.backend, len(o.observe().poses))\n")
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert res.stdout.split() == ["osmesa", "7"]


def test_images_beyond_libapriltags_size_limit_are_a_value_error_not_an_abort():
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    with pytest.raises(ValueError, match=r"image: is 32768×8 pixels.*less than 32768"):
        vision.AprilTagTracker(tag_size=0.1, K=K).detect(np.zeros((8, 32768), np.uint8))
    with pytest.raises(ValueError, match=r"image: is 8×65536 pixels, 4×32768 after decimate = 2"):
        vision.AprilTagTracker(tag_size=0.1, K=K, decimate=2.0).detect(np.zeros((65536, 8), np.uint8))
    # Decimated below the limit, the same sizes are fine.
    assert vision.AprilTagTracker(tag_size=0.1, K=K, decimate=2.0).detect(np.zeros((8, 40000), np.uint8)) == []
    with pytest.raises(ValueError, match="decimate"):
        vision.AprilTagTracker(tag_size=0.1, K=K, decimate=1e10)


GL_SNIPPET = textwrap.dedent("""
    import sys
    import myoctl
    from myoctl import vision
    p = myoctl.sim.Plant("manipulator6_markers")
    print(vision.OffscreenRenderer(p, 32, 24, backend=sys.argv[1]).backend)
""")


def run_gl_snippet(backend, **env):
    full = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "GALLIUM_DRIVER")}
    full.update(env)
    return subprocess.run([sys.executable, "-c", GL_SNIPPET, backend], env=full, capture_output=True, text=True)


@pytest.mark.parametrize("name", ["egl", "osmesa"])
def test_mujoco_gl_chooses_the_backend_of_auto(name):
    res = run_gl_snippet("auto", MUJOCO_GL=name)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == [name]


@pytest.mark.parametrize("value", ["glfw", "bogus"])
def test_other_mujoco_gl_values_are_rejected_by_name(value):
    res = run_gl_snippet("auto", MUJOCO_GL=value)
    assert res.returncode == 1, res.stderr
    assert f"ValueError: MUJOCO_GL (environment): must be 'egl' or 'osmesa'" in res.stderr
    assert f"got '{value}'" in res.stderr


def test_a_bad_gallium_driver_is_an_error_for_osmesa_not_a_crash():
    res = run_gl_snippet("osmesa", GALLIUM_DRIVER="bogus")
    assert res.returncode == 1, res.stderr  # was a segfault inside OSMesaCreateContextExt
    assert "RuntimeError" in res.stderr and "GALLIUM_DRIVER='bogus'" in res.stderr
    res = run_gl_snippet("osmesa", GALLIUM_DRIVER="softpipe")
    assert res.returncode == 0, res.stderr


def test_rendering_and_observing_while_other_threads_step_the_plant():
    plant = myoctl.sim.Plant("manipulator6_markers")
    plant.home()
    renderer = vision.OffscreenRenderer(plant, 64, 48)
    observer = vision.MarkerObserver(plant, 0, 160, 120)
    errors = []

    def step():
        rng = np.random.default_rng(0)
        for _ in range(100):
            plant.step(rng.uniform(plant.command_min, plant.command_max) * 0.2)

    def look():
        try:
            for _ in range(10):
                assert renderer.render(0).shape == (48, 64, 3)
                renderer.camera_pose(0)
                observer.observe()
                observer.ground_truth()
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=f) for f in (step, step, look, look)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert plant.observe().time == pytest.approx(200 * plant.control_dt)
    # At rest again the frame matches a serial render of the same state.
    state = plant.observe().joint_positions.copy()
    plant.set_joint_positions(state)
    assert np.array_equal(renderer.render(0), vision.OffscreenRenderer(plant, 64, 48).render(0))



def test_constructors_take_their_config_structs_whose_defaults_are_the_keywords(manipulator):
    # Each settings struct is bound once; its defaults are the keywords' defaults.
    render, detector, observer = vision.RenderConfig(), vision.DetectorConfig(), vision.MarkerObserverConfig()
    assert (render.show_sites, render.shadows, render.reflections, render.samples) == (False, False, False, 0)
    assert detector.decimate == 1.0 and detector.max_hamming == 2 and detector.refine_corners
    assert observer.family == "tag36h11" and observer.backend == "auto" and observer.use_previous_pose
    # Nested configs are references: editing them edits the parent.
    observer.detector.decimate = 2.0
    observer.render.samples = 2
    observer.keep_image = True
    assert observer.detector.decimate == 2.0 and observer.render.samples == 2
    obs = vision.MarkerObserver(manipulator, 0, W // 2, H // 2, config=observer)
    assert obs.settings.detector.decimate == 2.0 and obs.settings.render.samples == 2 and obs.settings.keep_image
    assert obs.tracker.settings.decimate == 2.0 and obs.renderer.settings.samples == 2
    assert obs.observe().image.shape == (H // 2, W // 2, 3)
    # .settings is a copy: editing it cannot change a live object.
    copy = obs.tracker.settings
    copy.decimate = 8.0
    assert obs.tracker.settings.decimate == 2.0
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    detector.max_hamming = 1
    assert vision.AprilTagTracker(tag_size=0.1, K=K, config=detector).settings.max_hamming == 1
    render.samples = 1
    assert vision.OffscreenRenderer(manipulator, 32, 24, config=render).settings.samples == 1
    # A bad setting in a struct is refused by name, as through the keywords.
    detector.decimate = 0.5
    with pytest.raises(ValueError, match="decimate"):
        vision.AprilTagTracker(tag_size=0.1, K=K, config=detector)
    render.samples = 99
    with pytest.raises(ValueError, match="samples"):
        vision.OffscreenRenderer(manipulator, 32, 24, config=render)
    with pytest.raises(ValueError, match="backend"):
        observer.backend = "vulkan"


@pytest.mark.skipif("libasan" in os.environ.get("LD_PRELOAD", ""),
                    reason="AddressSanitizer's quarantine keeps freed memory resident (make test-sanitize: "
                           "+14 MB over 60 renderers); LeakSanitizer checks leaks there")
@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_creating_and_destroying_renderers_leaks_neither_memory_nor_descriptors(backend):
    # A fresh process per backend (one backend per process). After a warm-up,
    # two batches of 40 renderers made and dropped one by one: no file
    # descriptor (a DRM node, an EGL display) stays open, and the resident
    # set grows by less than 16 KB per renderer in at least one batch (a leak
    # grows in both). A leaked GL + MuJoCo context costs megabytes;
    # what remains is heap noise (measured 1-6 KB per renderer with EGL,
    # sublinear in the count, ~2 KB with OSMesa; once 17 KB with OSMesa while
    # the rest of the suite ran beside it, before the heap was trimmed).
    code = textwrap.dedent(f"""
        import ctypes, gc, os, myoctl
        from myoctl import vision
        p = myoctl.sim.Plant("arm2_muscle4")
        libc = ctypes.CDLL("libc.so.6")
        def rss_kb():
            # Freed heap returned first: the renderer's driver threads leave
            # glibc arenas behind whose free pages would count as growth.
            libc.malloc_trim(0)
            with open("/proc/self/statm") as f:
                return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024
        def make():
            r = vision.OffscreenRenderer(p, 64, 48, backend="{backend}")
            r.render(0)
            del r
            gc.collect()
        for _ in range(15):
            make()
        fds, rss = len(os.listdir("/proc/self/fd")), rss_kb()
        growth = []
        for _ in range(2):  # two batches: a leak grows in both, a burst of heap noise in one
            for _ in range(40):
                make()
            growth.append(rss_kb() - rss)
            rss += growth[-1]
        print(len(os.listdir("/proc/self/fd")) - fds, min(growth))
    """)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    if res.returncode != 0 and "could not open" in res.stderr.lower():
        pytest.skip(f"{backend} unavailable: {res.stderr.strip()[-200:]}")
    assert res.returncode == 0, res.stderr
    fd_growth, rss_growth_kb = map(int, res.stdout.split())
    assert fd_growth == 0
    assert rss_growth_kb < 40 * 16, f"{rss_growth_kb} KB more after 40 renderers (the smaller of two batches)"

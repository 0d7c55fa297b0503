"""Plots and pictures (robodyn.sim.plots, robodyn.sim.animate): real images a person reads at a glance.

Files are read back (matplotlib.image for PNG, PIL for the GIF): the documented
size in pixels, visible content. The properties that make a picture readable
are checked on the figures themselves, from Matplotlib's own geometry, not from
pixels pasted back:

- the arm's 3-D view: the screen image of the robot file's gravity vector
  (through the axes' projection matrix and data transform) points straight
  down; the three axes have one scale (the 2 x 3 screen matrix has orthogonal
  rows of equal length); a planar arm is seen along its joint axes; and the arm,
  simulated without torque, moves down the screen;
- legends: their window extents (renderer) overlap no axes and no drawn data;
- plots: one axes per joint with the unit its joint type calls for, titles
  without "(none)".

The GIF is kept to a few small frames: every frame costs ~0.05 s to draw.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
from mpl_toolkits.mplot3d import proj3d

import robodyn
from robodyn.sim import Kinematics, PDGravity, quintic, simulate
from robodyn.sim.animate import Scene, animate, scene, skeleton, still
from robodyn.sim.plots import (DPI, FIGSIZE, energy_figure, error_figure, positions_figure,
                               save_plots, torques_figure)

ROOT = Path(__file__).resolve().parents[1]
RR = ROOT / "examples" / "rr_planar.yaml"
RPP = ROOT / "examples" / "rpp_cylindrical.yaml"
G = 9.81                                   # the example files' value of g


def assert_picture(rgb, width, height):
    """An image of the given size that is not blank: several colours, dark and light pixels."""
    assert rgb.shape[0] == height and rgb.shape[1] == width
    rgb = np.asarray(rgb, dtype=float)
    if rgb.max() > 1.0:
        rgb = rgb / 255.0
    rgb = rgb[..., :3]
    codes = (rgb * 255).round().astype(np.int64) @ np.array([65536, 256, 1])
    colours = np.unique(codes)
    assert len(colours) > 20
    dark = (rgb.mean(axis=-1) < 0.5).mean()
    assert 0.002 < dark < 0.5                               # lines on a light background


def with_gravity(path: Path, gravity: str, tmp_path: Path):
    """The example robot file with another gravity entry (e.g. "[g, 0, 0]")."""
    text = path.read_text(encoding="utf-8")
    line = next(ln for ln in text.splitlines() if ln.startswith("gravity:"))
    out = tmp_path / f"{path.stem}_{abs(hash(gravity))}.yaml"
    text = text.replace(line, f"gravity: {gravity}")
    if "g" not in gravity:                  # a value for a name no longer used is refused
        text = "\n".join(ln for ln in text.splitlines() if not ln.strip().startswith("g:"))
    out.write_text(text, encoding="utf-8")
    return robodyn.load(out)


# -- the arm's picture: geometry of the view -----------------------------------------
def screen(ax, p):
    """Display coordinates (pixels) of the 3-D point p, through the axes' projection."""
    x, y, _ = proj3d.proj_transform(*np.asarray(p, dtype=float), ax.get_proj())
    return ax.transData.transform((x, y))


def screen_matrix(ax, centre):
    """The 2 x 3 matrix taking a 3-D displacement (m) to its screen displacement (pixels)."""
    base = screen(ax, centre)
    return np.column_stack([screen(ax, centre + e) - base for e in np.eye(3)])


GRAVITY_CASES = [               # robot, gravity entry (None: the file's), g in numbers, q
    (RR, None, [0, -G, 0], [0.4, 0.6]),
    (RPP, None, [0, 0, -G], [0.5, 0.3, 0.2]),
    ("rrp_scara", None, [0, 0, -G], [0.4, -0.7, 0.1]),
    ("puma560", None, [0, 0, -9.81], [0.3, -0.5, 0.8, 0.0, 0.6, 0.0]),
    (RR, "[g, 0, 0]", [G, 0, 0], [1.2, 0.3]),
    (RR, "[0, g, 0]", [0, G, 0], [0.4, 0.6]),
    (RR, "[0, 0, -g]", [0, 0, -G], [0.4, 0.6]),          # arm in the horizontal plane
    (RPP, "[0, 0, g]", [0, 0, G], [0.5, 0.3, 0.2]),       # hanging from the ceiling
    (RPP, "[g, g, -g]", [G, G, -G], [0.5, 0.3, 0.2]),
]


def load_case(robot, gravity, tmp_path):
    if gravity is None:
        return robodyn.load(robot)
    return with_gravity(robot, gravity, tmp_path)


@pytest.mark.parametrize("robot, gravity, g, q", GRAVITY_CASES,
                         ids=[f"{Path(str(c[0])).stem}-{c[1] or 'file'}" for c in GRAVITY_CASES])
def test_gravity_points_down_the_screen_at_one_scale(robot, gravity, g, q, tmp_path):
    sc = scene(load_case(robot, gravity, tmp_path), q)
    sc.fig.canvas.draw()
    A = screen_matrix(sc.ax, sc.mid)
    scale = np.linalg.norm(A[0])
    # one scale: the rows are orthogonal and of equal length (an orthographic, uniform view)
    np.testing.assert_allclose(A @ A.T, scale ** 2 * np.eye(2), atol=1e-9 * scale ** 2)
    down = A @ (np.asarray(g) / np.linalg.norm(g))
    assert abs(down[0]) <= 1e-9 * scale                  # straight down: no sideways part
    assert down[1] < -0.8 * scale                        # down, and mostly across the screen
    # the gravity arrow drawn is the same direction
    start, end = (screen(sc.ax, p) for p in sc.arrow.ends3d)
    drawn = end - start
    assert abs(drawn[0]) <= 1e-9 * np.linalg.norm(drawn) and drawn[1] < 0


def test_without_gravity_z_is_up_and_no_arrow(tmp_path):
    sc = scene(with_gravity(RPP, "[0, 0, 0]", tmp_path), [0.5, 0.3, 0.2])
    sc.fig.canvas.draw()
    up = screen_matrix(sc.ax, sc.mid) @ [0, 0, 1]
    assert abs(up[0]) <= 1e-9 * abs(up[1]) and up[1] > 0
    assert sc.arrow is None
    assert not any("gravity" in t.get_text() for t in sc.legend.get_texts())


@pytest.mark.parametrize("robot, gravity, q0", [(RR, None, [0.0, 0.0]),
                                                (RR, "[g, 0, 0]", [np.pi / 2, 0.0]),
                                                (RPP, None, [0.3, 0.4, 0.2]),
                                                (RPP, "[g, g, -g]", [0.3, 0.4, 0.2])])
def test_the_arm_falls_down_the_screen(robot, gravity, q0, tmp_path):
    """Free motion under the simulator's own dynamics: the tool moves down in the picture."""
    arm = load_case(robot, gravity, tmp_path)
    res = simulate(arm, None, duration=0.25, rate=20, q0=q0)
    sc = scene(arm, q0)
    sc.fig.canvas.draw()
    kin = Kinematics(arm)
    tool = kin.tool(res.q)[:, :3, 3]
    heights = np.array([screen(sc.ax, p)[1] for p in tool])
    # a free fall of 0.25 s drops at most ½ g t² ≈ 0.31 m; the tool drops a visible part of it
    drop_pixels = heights[0] - heights[-1]
    assert drop_pixels > 0.02 * np.linalg.norm(screen_matrix(sc.ax, sc.mid)[0])
    assert np.all(np.diff(heights) < 1e-9)               # and it never rises on the way


def test_a_planar_arm_is_seen_along_its_joint_axes():
    sc = scene(robodyn.load(RR), [0.4, 0.6])
    sc.fig.canvas.draw()
    A = screen_matrix(sc.ax, sc.mid)
    scale = np.linalg.norm(A[0])
    assert np.linalg.norm(A @ [0, 0, 1]) <= 1e-9 * scale      # z (both joint axes) is depth
    np.testing.assert_allclose(A @ [0, -1, 0], [0, -scale], atol=1e-9 * scale)
    np.testing.assert_allclose(A @ [1, 0, 0], [scale, 0], atol=1e-9 * scale)  # x to the right
    # a SCARA's axes are parallel too, but gravity runs along them: seen obliquely
    scara = scene(robodyn.load("rrp_scara"), [0.4, -0.7, 0.0])
    scara.fig.canvas.draw()
    B = screen_matrix(scara.ax, scara.mid)
    assert np.linalg.norm(B @ [0, 0, 1]) > 0.8 * np.linalg.norm(B[0])


def overlaps(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def drawn_points(ax):
    """Display coordinates of every vertex of every line drawn in the axes."""
    return np.vstack([ax.transData.transform(line.get_xydata()) for line in ax.lines
                      if len(line.get_xydata())])


def inside(points, box):
    return ((points[:, 0] > box.x0) & (points[:, 0] < box.x1)
            & (points[:, 1] > box.y0) & (points[:, 1] < box.y1))


@pytest.mark.parametrize("name, q", [("rr_planar", [0.4, 0.6]), ("rpp_cylindrical", [0.5, 0.3, 0.2]),
                                     ("rrp_scara", [0.4, -0.7, 0.1]),
                                     ("puma560", [0.3, -0.5, 0.8, 0.0, 0.6, 0.0])])
def test_legend_names_everything_and_covers_nothing(name, q):
    sc = scene(robodyn.load(name), q)
    fig = sc.fig
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    labels = [t.get_text() for t in sc.legend.get_texts()]
    for word in ("links", "joints", "centres of mass", "tool", "frame axes x, y, z", "gravity"):
        assert any(word in label for label in labels), (word, labels)
    legend = sc.legend.get_window_extent(renderer)
    assert not overlaps(legend, sc.ax.get_tightbbox(renderer))   # not the cube, ticks, labels
    assert not inside(drawn_points(sc.ax), legend).any()
    title = sc.title.get_window_extent(renderer)
    assert not overlaps(title, sc.ax.get_tightbbox(renderer))
    assert fig.bbox.x0 <= title.x0 and title.x1 <= fig.bbox.x1   # the title is not cut off
    assert name.split("_")[0].upper()[:3] in sc.title.get_text().upper()
    for joint in robodyn.load(name).joints:
        unit = "rad" if joint.type == "revolute" else "m"
        assert f"{joint.name} = " in sc.title.get_text()
        assert f" {unit}" in sc.title.get_text()
    # the gravity arrow stands clear of the arm
    arrow = sc.arrow.get_window_extent(renderer)
    arm = np.vstack([sc.ax.transData.transform(a.get_xydata())
                     for a in (sc.body, sc.joints, sc.com, sc.tool)])
    assert not inside(arm, arrow).any()


def test_every_animation_frame_keeps_the_legend_clear():
    robot = robodyn.load(RR)
    kin = Kinematics(robot)
    res = simulate(robot, None, duration=1.0, rate=10, q0=[0.0, 0.0])   # swings through
    pose = kin.pose(res.q)
    pts, frames, com = skeleton(kin, res.q)
    sc = Scene(kin, pose, title="RR\nt = 0.00 s")
    renderer = sc.fig.canvas.get_renderer()
    seen = 0
    for k in sc.frames(pts, frames, com, [f"RR\nt = {t:.2f} s" for t in res.t]):
        legend = sc.legend.get_window_extent(renderer)
        assert not inside(drawn_points(sc.ax), legend).any(), k
        assert sc.title.get_text().endswith(f"t = {res.t[k]:.2f} s")
        seen += 1
    assert seen == len(res.t)


# -- files --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tracking_result():
    robot = robodyn.load(RR)
    num = robot.compile()
    ref = quintic([0.0, 0.0], [0.9, -0.6], 1.0)
    ctl = PDGravity(num, kp=[60.0, 20.0], kd=[8.0, 2.0], reference=ref)
    return robot, simulate(num, ctl, duration=1.5, rate=50)


@pytest.fixture(scope="module")
def rpp_tracking():
    """R, P, P: positions in rad, m, m and efforts in N·m, N, N."""
    robot = robodyn.load(RPP)
    num = robot.compile()
    ref = quintic([0.0, 0.0, 0.0], [0.3, 0.2, 0.1], 0.5)
    ctl = PDGravity(num, kp=[200.0] * 3, kd=[20.0] * 3, reference=ref)
    return robot, simulate(num, ctl, duration=0.6, rate=25)


def test_plots_are_written_with_the_documented_size(tracking_result, tmp_path):
    robot, res = tracking_result
    paths = save_plots(res, tmp_path, robot=robot)
    assert [p.name for p in paths] == ["positions.png", "error.png", "torques.png", "energy.png"]
    # the module docstring: two joints, 8 x (1.3 + 2 x 1.55) inches; energy 8 x 4.8; 100 dpi
    sizes = [(800, 440)] * 3 + [(800, 480)]
    assert DPI == 100 and FIGSIZE == (8.0, 4.8)
    for p, (w, h) in zip(paths, sizes):
        assert p.stat().st_size > 5000
        assert_picture(mpimg.imread(p), w, h)


def test_without_a_reference_no_error_plot(tmp_path):
    res = simulate(robodyn.load(RR), None, duration=0.5, rate=20, q0=[0.3, 0.2])
    names = [p.name for p in save_plots(res, tmp_path)]
    assert names == ["positions.png", "torques.png", "energy.png"]


def test_one_axes_per_joint_with_its_unit(rpp_tracking):
    robot, res = rpp_tracking
    units = {"positions": ["rad", "m", "m"], "error": ["rad", "m", "m"],
             "torques": ["N·m", "N", "N"]}
    for what, make in (("positions", positions_figure), ("error", error_figure),
                       ("torques", torques_figure)):
        fig = make(res, robot)
        assert len(fig.axes) == 3
        for k, (ax, unit) in enumerate(zip(fig.axes, units[what])):
            label = ax.get_ylabel()
            assert res.joint_names[k] in label and label.endswith(f"[{unit}]"), label
            data = {"positions": res.q, "error": res.qref - res.q, "torques": res.tau}[what]
            curves = [ln.get_ydata() for ln in ax.lines if len(ln.get_ydata()) == len(res.t)]
            assert any(np.array_equal(c, data[:, k]) for c in curves)  # the joint's own curve
    six = simulate(robodyn.load("puma560"), None, duration=0.05, rate=20,
                   q0=[0.0, -0.5, 0.8, 0.0, 0.6, 0.0])
    fig = positions_figure(six, robodyn.load("puma560"))
    assert len(fig.axes) == 6 and all(ax.get_ylabel().endswith("[rad]") for ax in fig.axes)
    # without the robot the unit is honest about not knowing
    assert positions_figure(res).axes[1].get_ylabel().endswith("[rad or m]")


def test_legends_sit_outside_every_axes(tracking_result, rpp_tracking):
    free = simulate(robodyn.load(RR), None, duration=0.5, rate=20, q0=[0.3, 0.2])
    figures = []
    for robot, res in (tracking_result, rpp_tracking, (robodyn.load(RR), free)):
        figures += [make(res, robot) for make in (positions_figure, error_figure,
                                                  torques_figure, energy_figure)]
    legends_seen = 0
    for fig in filter(None, figures):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
        for legend in legends:
            box = legend.get_window_extent(renderer)
            for ax in fig.axes:
                assert not overlaps(box, ax.get_window_extent(renderer))
                assert not inside(drawn_points(ax), box).any()
            assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1 + 0.5
            legends_seen += 1
        title = fig._suptitle.get_window_extent(renderer)
        assert fig.bbox.x0 <= title.x0 and title.x1 <= fig.bbox.x1     # not cut off
    assert legends_seen >= 4            # energy (×3) and positions with a reference (×2)


def test_titles_say_what_and_which_controller(tracking_result):
    robot, res = tracking_result
    free = simulate(robot, None, duration=0.3, rate=20, q0=[0.3, 0.2])
    for make in (positions_figure, torques_figure, energy_figure):
        for r in (res, free):
            title = make(r, robot)._suptitle.get_text()
            assert "(none)" not in title and robot.name in title
    assert energy_figure(free, robot)._suptitle.get_text().endswith("energy, no controller")
    assert "PD + gravity control" in energy_figure(res, robot)._suptitle.get_text()


def test_still_image_of_the_arm(tmp_path):
    robot = robodyn.load("puma560")
    path = still(robot, [0.3, -0.5, 0.8, 0.0, 0.6, 0.0], tmp_path / "puma.png")
    assert_picture(mpimg.imread(path), 600, 600)
    small = still(robodyn.load(RR), [0.4, 0.6], tmp_path / "rr.png", size=(3, 2), frames=False)
    assert_picture(mpimg.imread(small), 300, 200)


def test_gif_of_the_arm_moving(tracking_result, tmp_path):
    from PIL import Image
    robot, res = tracking_result
    path = animate(robot, res.t, res.q, tmp_path / "rr.gif", max_frames=5, size=(4, 3))
    with Image.open(path) as im:
        assert im.format == "GIF" and im.size == (400, 300)
        assert im.n_frames == 6                      # every ceil(76/5)-th sample and the last
        frames = []
        for k in (0, im.n_frames - 1):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB")))
    for f in frames:
        assert_picture(f, 400, 300)
    assert np.abs(frames[0].astype(int) - frames[1].astype(int)).sum() > 0   # the arm moved


def test_skeleton_points_follow_the_chain():
    robot = robodyn.load(RR)
    pts, frames, com = skeleton(Kinematics(robot), np.array([0.0, 0.0]))
    # base, (joint 1, frame 1), (joint 2, frame 2), tool: along x at 0, 0, 0, 0.4, 0.4, 0.7
    np.testing.assert_allclose(pts[:, 0], [0, 0, 0, 0.4, 0.4, 0.7], atol=1e-15)
    assert frames.shape == (4, 4, 4)                 # frames 0, 1, 2 and the tool
    np.testing.assert_allclose(com[:, 0], [0.4, 0.7])

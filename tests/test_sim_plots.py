"""Plots and pictures (robodyn.sim.plots, robodyn.sim.animate) are produced and are real images.

Each file is read back (matplotlib.image for PNG, PIL for the GIF) and must have
the documented size in pixels and visible content (many distinct colours, and
not a blank canvas). The GIF is kept to a few small frames: every frame of a 3-D
figure costs ~0.1-0.2 s to draw and encode on this machine.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

import robodyn
from robodyn.sim import Kinematics, PDGravity, quintic, simulate
from robodyn.sim.animate import animate, skeleton, still
from robodyn.sim.plots import DPI, FIGSIZE, save_plots

ROOT = Path(__file__).resolve().parents[1]
RR = ROOT / "examples" / "rr_planar.yaml"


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


@pytest.fixture(scope="module")
def tracking_result():
    robot = robodyn.load(RR)
    num = robot.compile()
    ref = quintic([0.0, 0.0], [0.9, -0.6], 1.0)
    ctl = PDGravity(num, kp=[60.0, 20.0], kd=[8.0, 2.0], reference=ref)
    return robot, simulate(num, ctl, duration=1.5, rate=50)


def test_plots_are_written_with_the_documented_size(tracking_result, tmp_path):
    robot, res = tracking_result
    paths = save_plots(res, tmp_path)
    assert [p.name for p in paths] == ["positions.png", "error.png", "torques.png", "energy.png"]
    w, h = int(FIGSIZE[0] * DPI), int(FIGSIZE[1] * DPI)
    for p in paths:
        assert p.stat().st_size > 5000
        assert_picture(mpimg.imread(p), w, h)


def test_without_a_reference_no_error_plot(tmp_path):
    res = simulate(robodyn.load(RR), None, duration=0.5, rate=20, q0=[0.3, 0.2])
    names = [p.name for p in save_plots(res, tmp_path)]
    assert names == ["positions.png", "torques.png", "energy.png"]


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

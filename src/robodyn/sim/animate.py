"""Pictures of the arm: a 3-D stick figure with its link frames (Matplotlib, Agg).

The stick figure joins, in chain order, the base origin, every joint-frame
origin (a point on the joint's axis), every DH frame origin and the tool
point, so each DH offset a or d shows as a segment. Joints are orange dots
(on their axes), centres of mass white dots, the tool point a purple diamond.
At every DH frame (and the tool) a small triad is drawn: x red, y green,
z blue; joint axes are the blue z axes (modified DH: of frame i; standard DH:
of frame i-1). A legend below the drawing names all of these.

The view follows gravity: the camera's "up" is −g, so the arm falls down the
screen whatever the robot file's gravity vector is, and an arrow marked g
shows it. A planar arm (parallel joint axes, every point in one plane) whose
plane holds the gravity direction (within 45°) is seen face-on, along the
plane's normal; any other arm obliquely, `elev` degrees above the horizontal
(the plane normal to g) and `azim` degrees around the vertical, measured from
the base x axis (25° and −60°: Matplotlib's usual view when g is along −z).
The projection is orthographic and the three axes have one scale, so lengths
and angles in the picture are true to the arm. Without gravity, up is +z.

- `still(robot, q, "arm.png")`: the arm at one configuration.
- `animate(robot, t, q, "arm.gif")`: a GIF of a motion (e.g. a simulation's
  result.t, result.q), written with Pillow (the axes drawn once, the arm redrawn over them);
  at most `max_frames` frames (default 60; each costs ~0.05 s to draw and
  encode), played at real time when that is between 5 and 30 frames per second.
- `scene(robot, q)`: the figure of `still` without writing it (a `Scene`:
  figure, axes, view, legend), for tests and for further drawing.

Both take a Robot or a `Kinematics`. Images are 6 x 6 inches at 100 dpi
(600 x 600 pixels) unless `size` says otherwise.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..robot.model import REVOLUTE
from .kinematics import Kinematics, as_kinematics

SIZE = (6.0, 6.0)
DPI = 100
ELEV, AZIM = 25.0, -60.0
AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")
LINK_COLOR, GRAVITY_COLOR = "0.25", "0.1"
JOINT_STYLE = dict(marker="o", color="tab:orange", mec="0.1", ms=9)
COM_STYLE = dict(marker="o", mfc="white", mec="0.1", ms=5)
TOOL_STYLE = dict(marker="D", color="tab:purple", mec="0.1", ms=8)
FACE_ON = 0.7           # |cos(gravity, plane normal)| below this: a planar arm is seen face-on
PLANAR_SPREAD = 0.02    # points within this fraction of the reach from one plane: planar


def _pose_skeleton(pose):
    pts = [np.zeros(pose.tool.shape[:-2] + (3,))]
    for i in range(pose.joint_frames.shape[-3]):
        pts.append(pose.joint_frames[..., i, :3, 3])
        pts.append(pose.frames[..., i + 1, :3, 3])
    pts.append(pose.tool[..., :3, 3])
    frames = np.concatenate((pose.frames, pose.tool[..., None, :, :]), axis=-3)
    return np.stack(pts, axis=-2), frames, pose.com


def skeleton(kin: Kinematics, q):
    """(points of the stick figure (..., m, 3), frames to draw (..., n + 2, 4, 4), COMs).

    Points: base, then (joint i's origin, frame i's origin) for every joint, then the tool.
    """
    return _pose_skeleton(kin.pose(q))


def _unit(v):
    v = np.asarray(v, dtype=float)
    norm = np.linalg.norm(v)
    return v / norm if norm > 0 else v


@dataclass
class View:
    """The camera: `eye` points from the scene to the viewer, `up` is the screen's up."""
    eye: np.ndarray
    up: np.ndarray
    face_on: bool = False

    @property
    def right(self) -> np.ndarray:
        return np.cross(self.up, self.eye)

    def angles(self) -> tuple[float, float, float]:
        """Matplotlib's (elev, azim, roll) in degrees for this camera (vertical axis z)."""
        w, v = self.eye, self.up
        elev = np.arcsin(np.clip(w[2], -1.0, 1.0))
        azim = np.arctan2(w[1], w[0]) if np.hypot(w[0], w[1]) > 1e-12 else -np.pi / 2
        # screen up with roll 0 is z projected onto the screen; roll turns it onto `up`
        up0 = np.array([-np.sin(elev) * np.cos(azim), -np.sin(elev) * np.sin(azim), np.cos(elev)])
        turn = np.arctan2(w @ np.cross(up0, v), up0 @ v)
        return float(np.degrees(elev)), float(np.degrees(azim)), float(-np.degrees(turn))


def gravity_direction(kin: Kinematics) -> np.ndarray | None:
    """g / |g| in base coordinates, None without gravity."""
    g = np.asarray(kin.gravity_vector, dtype=float)
    norm = np.linalg.norm(g)
    return g / norm if norm > 0 else None


def plane_normal(axes, points) -> np.ndarray | None:
    """The normal of a planar arm (all joint axes parallel, all points in one plane)."""
    axes = axes.reshape(-1, 3)
    normal = _unit(axes[0])
    if np.abs(np.cross(axes, normal)).max() > 1e-6:
        return None
    pts = points.reshape(-1, 3)
    along = pts @ normal
    reach = max(float(np.ptp(pts, axis=0).max()), 1e-9)
    return normal if np.ptp(along) <= PLANAR_SPREAD * reach else None


def choose_view(g_dir, normal=None, elev: float | None = None,
                azim: float | None = None) -> View:
    """A camera whose screen-up is −g: face-on for a planar arm in a vertical plane."""
    up = np.array([0.0, 0.0, 1.0]) if g_dir is None else -g_dir
    if normal is not None and elev is None and azim is None and abs(up @ normal) < FACE_ON:
        # look along the normal, from the side where its largest component is positive
        eye = normal * np.sign(normal[np.argmax(np.abs(normal) + [0, 1e-9, 2e-9])])
        return View(eye=eye, up=_unit(up - (up @ eye) * eye), face_on=True)
    elev = np.radians(np.clip(ELEV if elev is None else elev, -89.0, 89.0))
    azim = np.radians(AZIM if azim is None else azim)
    # horizontal directions: the base x axis (or y) flattened, and up × that
    h1 = next(_unit(e - (e @ up) * up) for e in np.eye(3) if np.linalg.norm(np.cross(e, up)) > 0.3)
    h2 = np.cross(up, h1)
    eye = np.cos(elev) * (np.cos(azim) * h1 + np.sin(azim) * h2) + np.sin(elev) * up
    return View(eye=eye, up=_unit(up - (up @ eye) * eye))


@functools.lru_cache(maxsize=None)
def _arrow_class():
    from matplotlib.patches import FancyArrowPatch
    from mpl_toolkits.mplot3d import proj3d

    class Arrow3D(FancyArrowPatch):
        """A 2-D arrow between the screen images of two 3-D points, reprojected at each draw."""

        def __init__(self, start, end, **kwargs):
            super().__init__((0, 0), (0, 0), **kwargs)
            self.ends3d = np.array([start, end], dtype=float)

        def do_3d_projection(self, renderer=None):
            xs, ys, zs = proj3d.proj_transform(*self.ends3d.T, self.axes.get_proj())
            self.set_positions((xs[0], ys[0]), (xs[1], ys[1]))
            return float(np.min(zs))

    return Arrow3D


def _Arrow3D(start, end, **kwargs):
    return _arrow_class()(start, end, **kwargs)


class Scene:
    """Figure, 3-D axes, camera and artists of the arm; `update` moves the arm in place."""

    def __init__(self, kin: Kinematics, poses, size=SIZE, frames: bool = True,
                 elev: float | None = None, azim: float | None = None, legend: bool = True,
                 title: str = ""):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        self.kin = kin
        pts, frs, com = _pose_skeleton(poses)
        every = np.concatenate((pts, com), axis=-2).reshape(-1, 3)
        self.gravity = gravity_direction(kin)
        self.view = choose_view(self.gravity, plane_normal(poses.axes, every), elev, azim)
        self.fig = fig = Figure(figsize=size, dpi=DPI)
        FigureCanvasAgg(fig)
        self.title = fig.suptitle(title, fontsize=10, y=0.99, va="top")
        self.ax = ax = fig.add_subplot(projection="3d", proj_type="ortho")
        self.mid, self.half = self._limits(every)
        ax.view_init(*self.view.angles())
        self._hide_depth_axis()
        self.frame_len = 0.2 * self.half
        (self.body,) = ax.plot([], [], [], "-", color=LINK_COLOR, lw=3, solid_capstyle="round",
                               zorder=1)
        (self.tool,) = ax.plot([], [], [], **TOOL_STYLE, ls="none", zorder=3)
        (self.joints,) = ax.plot([], [], [], **JOINT_STYLE, ls="none", zorder=4)
        (self.com,) = ax.plot([], [], [], **COM_STYLE, ls="none", zorder=5)
        self.triads = []
        if frames:
            for _ in range(frs.shape[-3]):
                self.triads.append([ax.plot([], [], [], color=c, lw=1.4, zorder=2)[0]
                                    for c in AXIS_COLORS])
        self.arrow = self._gravity_arrow(every)
        self.legend = self._legend(frames) if legend else None
        self._fit()

    def _limits(self, pts):
        """A cube that holds the base and every point of every configuration shown."""
        pts = np.vstack((pts, np.zeros((1, 3))))
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        mid = (lo + hi) / 2
        half = max(float((hi - lo).max()) / 2, 1e-3) * 1.15
        ax = self.ax
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        # with equal limits: one scale on x, y and z; zoomed in as far as the labels allow
        ax.set_box_aspect((1, 1, 1), zoom=1.4 if self.view.face_on else 1.05)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        return mid, half

    def _hide_depth_axis(self):
        """Seen face-on, the axis along the line of sight carries no information."""
        k = int(np.argmax(np.abs(self.view.eye)))
        if abs(self.view.eye[k]) > 0.98:
            axis = (self.ax.xaxis, self.ax.yaxis, self.ax.zaxis)[k]
            axis.set_ticks([])
            axis.set_label_text("")

    def _gravity_arrow(self, points):
        """An arrow along g in the screen corner farthest from the arm, marked g."""
        if self.gravity is None:
            return None
        v, r, h = self.view.up, self.view.right, self.half
        screen = np.column_stack(((points - self.mid) @ r, (points - self.mid) @ v))
        length = 0.35 * h
        best, where = -1.0, None
        for sx in (-0.8, 0.8):
            for sy in (0.55, -0.55):
                # the arrow's screen segment runs from (sx, sy + l/2) down to (sx, sy - l/2)
                top = np.array([sx * h, sy * h + length / 2])
                bottom = np.array([sx * h, sy * h - length / 2])
                along = np.clip((screen[:, 1] - bottom[1]) / length, 0, 1)
                nearest = bottom + along[:, None] * (top - bottom)
                gap = float(np.linalg.norm(screen - nearest, axis=1).min())
                if gap > best + 1e-9:
                    best, where = gap, (sx, sy)
        centre = self.mid + where[0] * h * r + where[1] * h * v
        # a 3-D segment along g whose screen length is `length`
        drop = self.gravity * length / max(-(self.gravity @ v), 1e-6)
        start = centre - drop / 2
        arrow = _Arrow3D(start, start + drop, color=GRAVITY_COLOR, lw=2, arrowstyle="-|>",
                         mutation_scale=18, zorder=6)
        self.ax.add_artist(arrow)
        side = 1 if where[0] < 0 else -1
        self.ax.text(*(centre + 0.08 * h * side * r), "g", color=GRAVITY_COLOR, fontsize=12,
                     fontstyle="italic", ha="left" if side > 0 else "right", va="center")
        return arrow

    def _legend(self, frames: bool):
        from matplotlib.legend_handler import HandlerTuple
        from matplotlib.lines import Line2D
        handles = [Line2D([], [], color=LINK_COLOR, lw=3),
                   Line2D([], [], **JOINT_STYLE, ls="none"),
                   Line2D([], [], **COM_STYLE, ls="none"),
                   Line2D([], [], **TOOL_STYLE, ls="none")]
        labels = ["links", "joints (on their axes)", "centres of mass", "tool point"]
        if frames:
            handles.append(tuple(Line2D([], [], color=c, lw=1.6) for c in AXIS_COLORS))
            labels.append("frame axes x, y, z")
        if self.gravity is not None:
            handles.append(Line2D([], [], marker="v", color=GRAVITY_COLOR, ls="none", ms=7))
            labels.append("gravity g (down)")
        return self.fig.legend(handles, labels, loc="lower center", ncol=3, fontsize="small",
                               frameon=False, handler_map={tuple: HandlerTuple(ndivide=None)},
                               borderaxespad=0.3, columnspacing=1.2, handlelength=2.2)

    def _fit(self):
        """The axes, with their tick labels, fill the space between the title and the legend."""
        fig, ax = self.fig, self.ax
        renderer = fig.canvas.get_renderer()
        height, width = fig.bbox.height, fig.bbox.width
        top = self.title.get_window_extent(renderer).y0 - 4 if self.title.get_text() else height
        bottom = self.legend.get_window_extent(renderer).y1 + 4 if self.legend else 0.0
        ax.set_position([0.0, bottom / height, 1.0, (top - bottom) / height])
        # then shrink by what the labels stick out of the axes box (the cube itself is square)
        box, tight = ax.get_window_extent(renderer), ax.get_tightbbox(renderer)
        below, above = max(box.y0 - tight.y0, 0), max(tight.y1 - box.y1, 0)
        left, right = max(box.x0 - tight.x0, 0), max(tight.x1 - box.x1, 0)
        ax.set_position([left / width, (bottom + below) / height,
                         max(width - left - right, 10) / width,
                         max(top - bottom - below - above, 10) / height])

    def update(self, pts, frames, com):
        """Draw the arm at one configuration: the stick points, frames and COMs of `skeleton`."""
        n = self.kin.n
        self.body.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        joints = pts[1:2 * n:2]
        self.joints.set_data_3d(joints[:, 0], joints[:, 1], joints[:, 2])
        self.com.set_data_3d(com[:, 0], com[:, 1], com[:, 2])
        self.tool.set_data_3d(pts[-1:, 0], pts[-1:, 1], pts[-1:, 2])
        for triad, T in zip(self.triads, frames):
            o = T[:3, 3]
            for axis, line in enumerate(triad):
                e = o + self.frame_len * T[:3, axis]
                line.set_data_3d([o[0], e[0]], [o[1], e[1]], [o[2], e[2]])

    def set_title(self, text: str):
        self.title.set_text(text)

    def frames(self, pts, frames, com, titles):
        """Draw the arm at each configuration in turn; yields after each is on the canvas.

        Blitted: the axes, grid, legend and gravity arrow are drawn once; each frame
        only restores that background and draws the arm and the title over it.
        """
        canvas, ax = self.fig.canvas, self.ax
        moving = [self.body, *(line for triad in self.triads for line in triad),
                  self.tool, self.joints, self.com]
        for artist in moving + [self.title]:
            artist.set_animated(True)
        canvas.draw()
        background = canvas.copy_from_bbox(self.fig.bbox)
        for k, text in enumerate(titles):
            canvas.restore_region(background)
            self.update(pts[k], frames[k], com[k])
            self.set_title(text)
            for artist in moving:
                ax.draw_artist(artist)
            self.fig.draw_artist(self.title)
            yield k


def _joint_text(kin: Kinematics, q, width_inches: float) -> str:
    """"name = value unit" for every joint, wrapped between joints to the figure's width."""
    parts = [f"{nm} = {v:.3g} {'rad' if j.type == REVOLUTE else 'm'}"
             for nm, v, j in zip(kin.names, q, kin.robot.joints)]
    limit = max(int(width_inches * 72 / 6.0), 20)      # characters of 10 pt text per line
    lines = [parts[0]]
    for part in parts[1:]:
        if len(lines[-1]) + 2 + len(part) > limit:
            lines.append(part)
        else:
            lines[-1] += ", " + part
    return "\n".join(lines)


def _Image():
    from PIL import Image          # Pillow: a dependency of Matplotlib
    return Image


def scene(robot_or_kinematics, q, values=None, frames: bool = True, title: str | None = None,
          size=SIZE, elev: float | None = None, azim: float | None = None) -> Scene:
    """The arm at configuration q, drawn (not written): see `still`."""
    kin = as_kinematics(robot_or_kinematics, values)
    q = np.asarray(q, dtype=float)
    pose = kin.pose(q)
    text = title or f"{kin.robot.name}\n{_joint_text(kin, q, size[0])}"
    sc = Scene(kin, pose, size=size, frames=frames, elev=elev, azim=azim, title=text)
    sc.update(*_pose_skeleton(pose))
    return sc


def still(robot_or_kinematics, q, path, values=None, frames: bool = True, title: str | None = None,
          size=SIZE, elev: float | None = None, azim: float | None = None) -> Path:
    """The arm at configuration q, as a PNG (or any format Matplotlib writes).

    elev, azim: an oblique view at these angles (degrees) about the vertical −g instead
    of the automatic one.
    """
    sc = scene(robot_or_kinematics, q, values, frames, title, size, elev, azim)
    path = Path(path)
    sc.fig.savefig(path, dpi=DPI)
    return path


def animate(robot_or_kinematics, t, q, path, values=None, frames: bool = True,
            max_frames: int = 60, fps: float | None = None, title: str | None = None,
            size=SIZE, elev: float | None = None, azim: float | None = None) -> Path:
    """A GIF of the arm moving through q[k] at times t[k]."""
    kin = as_kinematics(robot_or_kinematics, values)
    t = np.asarray(t, dtype=float).reshape(-1)
    q = np.asarray(q, dtype=float).reshape(len(t), kin.n)
    step = max(1, int(np.ceil(len(t) / max_frames)))
    idx = np.arange(0, len(t), step)
    if idx[-1] != len(t) - 1:
        idx = np.append(idx, len(t) - 1)
    if fps is None:
        span = t[-1] - t[0]
        fps = float(np.clip((len(idx) - 1) / span, 5, 30)) if span > 0 else 10.0
    pose = kin.pose(q[idx])
    pts, fr, com = _pose_skeleton(pose)
    head = title or kin.robot.name
    sc = Scene(kin, pose, size=size, frames=frames, elev=elev, azim=azim,
               title=f"{head}\nt = {t[idx[0]]:.2f} s")
    path = Path(path)
    images = []
    for _ in sc.frames(pts, fr, com, [f"{head}\nt = {t[k]:.2f} s" for k in idx]):
        images.append(_Image().fromarray(np.asarray(sc.fig.canvas.buffer_rgba())).convert("RGB"))
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(1000 / fps), loop=0)
    return path


__all__ = ["still", "animate", "scene", "skeleton", "Scene", "View", "choose_view",
           "gravity_direction", "plane_normal", "SIZE", "DPI"]

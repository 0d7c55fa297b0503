"""Report plots of a simulation (Matplotlib, Agg: no display needed), written as PNG.

Each `plot_*` function takes a `SimulationResult`, a file name and, optionally,
the robot (a Robot, a `Kinematics` or a numeric model: it tells revolute from
prismatic joints, hence the units), and returns the path; each `*_figure`
function returns the Matplotlib figure instead:

- `plot_positions`: joint positions q(t), dashed references q_ref(t) when present
- `plot_error`: tracking error q_ref − q (absent without a reference)
- `plot_torques`: applied joint torques τ(t) (forces for prismatic joints)
- `plot_energy`: kinetic, potential and total energy, and the drift E − E(0)

Every joint has its own axes, with its unit on the y axis: rad or m for
positions and errors, N·m or N for torques and forces ("rad or m" when the
robot is not given). Up to three joints are stacked in one column, more go in
two. Legends sit outside the axes, so they never hide a curve.

`save_plots(result, folder, robot=None)` writes all that apply: positions.png,
error.png, torques.png, energy.png. Figures are made with
`matplotlib.figure.Figure` and the Agg canvas directly, so pyplot's global
state and backend are never touched. Sizes at 100 dpi: 8 inches wide; joint
plots 1.3 + 1.55 inches per row of axes tall (n = 2: 800 x 440 pixels), the
energy plot 4.8 inches (800 x 480).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..robot.model import PRISMATIC, REVOLUTE

WIDTH = 8.0
ROW_HEIGHT, HEADER_HEIGHT = 1.55, 1.3
FIGSIZE = (WIDTH, 4.8)           # the energy plot
DPI = 100
CONTROLLERS = {"none": "no controller", "pd": "PD control", "pd-gravity": "PD + gravity control",
               "pid": "PID control", "computed-torque": "computed-torque control",
               "computed-torque-wrong": "computed-torque control, wrong model"}
POSITION_UNITS = {REVOLUTE: "rad", PRISMATIC: "m", None: "rad or m"}
EFFORT_UNITS = {REVOLUTE: ("τ", "N·m"), PRISMATIC: ("f", "N"), None: ("τ", "N·m or N")}


def _robot_model(obj):
    """The Robot behind a Robot, a Kinematics or a numeric model (None if there is none)."""
    for _ in range(3):
        if obj is None or hasattr(obj, "joints"):
            return obj
        obj = getattr(obj, "robot", None) or getattr(obj, "kinematics", None)
    return None


def joint_kinds(result, robot=None) -> list:
    """REVOLUTE / PRISMATIC for each joint of the result (None when the robot is not known)."""
    kinds = {j.name: j.type for j in getattr(_robot_model(robot), "joints", ())}
    return [kinds.get(name) for name in result.joint_names]


def figure_size(n: int) -> tuple[float, float]:
    """(width, height) in inches of a figure with one axes per joint."""
    rows = n if n <= 3 else -(-n // 2)
    return WIDTH, HEADER_HEIGHT + ROW_HEIGHT * rows


def _figure(figsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _joint_axes(n: int):
    """A figure with one axes per joint (one column up to 3 joints, two beyond), x shared."""
    fig = _figure(figure_size(n))
    cols = 1 if n <= 3 else 2
    rows = -(-n // cols)
    grid = fig.subplots(rows, cols, sharex=True, squeeze=False)
    axes = list(grid.ravel(order="F" if cols > 1 else "C"))   # down the first column first
    for extra in axes[n:]:
        extra.remove()
    axes = axes[:n]
    for k, ax in enumerate(axes):
        ax.grid(True, alpha=0.3)
        last_in_column = (k % rows == rows - 1) or k == n - 1
        if last_in_column:
            ax.set_xlabel("t [s]")
            ax.xaxis.set_tick_params(labelbottom=True)
    return fig, axes


def _save(fig, path) -> Path:
    path = Path(path)
    fig.savefig(path, dpi=DPI)
    return path


def controller_text(result) -> str:
    name = result.controller
    return CONTROLLERS.get(name, f"controller {name}")


def _title(fig, result, what):
    fig.suptitle(f"{result.robot_name}\n{what}, {controller_text(result)}")


def _colors(n):
    return [f"C{k % 10}" for k in range(n)]


def positions_figure(result, robot=None):
    kinds = joint_kinds(result, robot)
    fig, axes = _joint_axes(result.n)
    colors = _colors(result.n)
    for k, (ax, name) in enumerate(zip(axes, result.joint_names)):
        ax.plot(result.t, result.q[:, k], color=colors[k])
        if result.qref is not None:
            ax.plot(result.t, result.qref[:, k], color="k", ls="--", lw=1.0)
        ax.set_ylabel(f"{name} [{POSITION_UNITS[kinds[k]]}]")
    if result.qref is not None:
        from matplotlib.legend_handler import HandlerTuple
        from matplotlib.lines import Line2D
        fig.legend([tuple(Line2D([], [], color=c) for c in colors),
                    Line2D([], [], color="k", ls="--", lw=1.0)],
                   ["simulated q", "reference q_ref"], loc="outside lower center", ncol=2,
                   fontsize="small", handler_map={tuple: HandlerTuple(ndivide=None)},
                   handlelength=4.0)
    _title(fig, result, "joint positions" + (" and reference" if result.qref is not None
                                             else ""))
    return fig


def error_figure(result, robot=None):
    if result.qref is None:
        return None
    kinds = joint_kinds(result, robot)
    err = result.error
    fig, axes = _joint_axes(result.n)
    colors = _colors(result.n)
    for k, (ax, name) in enumerate(zip(axes, result.joint_names)):
        unit = POSITION_UNITS[kinds[k]]
        ax.axhline(0.0, color="k", lw=0.6)
        ax.plot(result.t, err[:, k], color=colors[k])
        ax.set_ylabel(f"{name} [{unit}]")
        ax.set_title(f"max |e| = {np.abs(err[:, k]).max():.3g} {unit}", fontsize="small",
                     loc="right")
    _title(fig, result, "tracking error e = q_ref − q")
    return fig


def torques_figure(result, robot=None):
    kinds = joint_kinds(result, robot)
    fig, axes = _joint_axes(result.n)
    colors = _colors(result.n)
    for k, (ax, name) in enumerate(zip(axes, result.joint_names)):
        symbol, unit = EFFORT_UNITS[kinds[k]]
        ax.plot(result.t, result.tau[:, k], color=colors[k])
        ax.set_ylabel(f"{symbol} {name} [{unit}]")
    what = {frozenset([PRISMATIC]): "joint forces",
            frozenset([REVOLUTE]): "joint torques"}.get(frozenset(kinds),
                                                        "joint torques and forces")
    _title(fig, result, "applied " + what)
    return fig


def energy_figure(result, robot=None):
    fig = _figure(FIGSIZE)
    ax, ax2 = fig.subplots(2, 1, sharex=True)
    ax.plot(result.t, result.kinetic, label="kinetic ½ q̇ᵀDq̇")
    ax.plot(result.t, result.potential, label="potential −Σ mᵢ gᵀhᵢ")
    ax.plot(result.t, result.energy, color="k", label="total E")
    ax.set_ylabel("energy [J]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small",
              borderaxespad=0.0)
    ax2.plot(result.t, result.energy - result.energy[0], color="k")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("E − E(0) [J]")
    ax2.grid(True, alpha=0.3)
    _title(fig, result, "energy")
    return fig


def plot_positions(result, path, robot=None) -> Path:
    return _save(positions_figure(result, robot), path)


def plot_error(result, path, robot=None) -> Path | None:
    fig = error_figure(result, robot)
    return None if fig is None else _save(fig, path)


def plot_torques(result, path, robot=None) -> Path:
    return _save(torques_figure(result, robot), path)


def plot_energy(result, path, robot=None) -> Path:
    return _save(energy_figure(result, robot), path)


def save_plots(result, folder, robot=None) -> list[Path]:
    """positions.png, error.png (with a reference), torques.png, energy.png in `folder`."""
    folder = Path(folder)
    out = [plot_positions(result, folder / "positions.png", robot)]
    err = plot_error(result, folder / "error.png", robot)
    if err is not None:
        out.append(err)
    out.append(plot_torques(result, folder / "torques.png", robot))
    out.append(plot_energy(result, folder / "energy.png", robot))
    return out


__all__ = ["plot_positions", "plot_error", "plot_torques", "plot_energy", "save_plots",
           "positions_figure", "error_figure", "torques_figure", "energy_figure",
           "joint_kinds", "figure_size", "controller_text", "FIGSIZE", "DPI"]

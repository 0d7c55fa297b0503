"""What identification writes: identified.yaml, base_parameters.csv, report.md and plots.

Everything is staged (robodyn.outputs) and renamed into place
at the end, so a failure leaves nothing half-written.
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from ..outputs import staged_outputs
from ..robot.write import robot_to_yaml


def base_parameter_rows(result) -> list[dict]:
    base = result.base
    exprs = base.expressions()
    return [{"name": name, "expression": str(expr), "value": float(v), "std": float(s)}
            for name, expr, v, s in zip(base.names, exprs, result.base_values, result.base_std)]


def base_parameters_csv(rows) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=["name", "expression", "value", "std"],
                            lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({**row, "value": repr(row["value"]), "std": repr(row["std"])})
    return out.getvalue()


def report_markdown(result, source: str, joint_names) -> str:
    m = result.motion
    rms = result.rms_per_joint()
    peak = np.abs(result.tau_measured).max(axis=0)
    lines = [f"# Identification of {result.base.robot_name}", "",
             f"- data: {source}, {len(result.t)} samples used, t = {result.t[0]:g} .. "
             f"{result.t[-1]:g} s",
             "- velocities and accelerations: " + (
                 f"zero-phase Butterworth filter at {m.cutoff:g} Hz, central differences"
                 if m.differentiated else "from the data"),
             f"- method: {result.method}; {result.base.count} base parameters of "
             f"{len(result.base.standard_names)} standard ones",
             f"- relative torque error |τ − τ̂| / |τ|: {result.relative_error():.3g}",
             f"- time: {result.wall_time:.2f} s", ""]
    lines += [f"- {note}" for note in result.notes] + [""]
    lines += ["| joint | RMS residual | peak |τ| | RMS / peak |", "|---|---|---|---|"]
    for name, r, p in zip(joint_names, rms, peak):
        lines.append(f"| {name} | {r:.4g} | {p:.4g} | {r / p if p else float('nan'):.3g} |")
    lines += ["", "![measured and predicted torques](torques.png)", "",
              "![residuals](residuals.png)", ""]
    return "\n".join(lines)


def plot_torques(result, joint_names, folder: Path) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = result.tau_measured.shape[1]
    paths = []
    for what, fname in (("torques", "torques.png"), ("residuals", "residuals.png")):
        fig, axes = plt.subplots(n, 1, figsize=(8, 1.6 * n + 0.8), sharex=True, squeeze=False)
        for j, ax in enumerate(axes[:, 0]):
            if what == "torques":
                ax.plot(result.t, result.tau_measured[:, j], lw=1.2, label="measured")
                ax.plot(result.t, result.tau_predicted[:, j], lw=0.9, ls="--", label="predicted")
            else:
                ax.plot(result.t, result.residual[:, j], lw=0.8, color="tab:red")
            ax.set_ylabel(f"τ {joint_names[j]}", fontsize=8)
            ax.grid(alpha=0.3)
        axes[0, 0].set_title(f"{result.base.robot_name}: "
                             + ("measured vs predicted torques" if what == "torques"
                                else "residual τ − τ̂"))
        if what == "torques":
            axes[0, 0].legend(fontsize=8, loc="upper right")
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        path = folder / fname
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def write_identification(result, out_dir, source: str, joint_names,
                         header: str | None = None) -> list[Path]:
    """OUT/identified.yaml (method feasible), base_parameters.csv, report.md, torques.png,
    residuals.png; all or nothing."""
    out_dir = Path(out_dir)
    files = {"base_parameters.csv": base_parameters_csv(base_parameter_rows(result)),
             "report.md": report_markdown(result, source, joint_names)}
    if result.robot is not None:
        files["identified.yaml"] = robot_to_yaml(result.robot, header=header)
    outputs = staged_outputs(out_dir)
    with outputs as stage:
        for name, text in files.items():
            stage.path(name).write_text(text, encoding="utf-8")
        plot_torques(result, joint_names, stage.dir)
    return outputs.written


__all__ = ["write_identification", "base_parameter_rows", "base_parameters_csv"]

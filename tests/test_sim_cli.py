"""`robodyn simulate`, `robodyn animate`, `robodyn wrench`: outputs and every kind of bad input."""
from __future__ import annotations

import json
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

import robodyn
from robodyn.cli import main
from robodyn.sim.cartesian import joint_torques

ROOT = Path(__file__).resolve().parents[1]
RR = str(ROOT / "examples" / "rr_planar.yaml")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def read_csv(path):
    lines = Path(path).read_text().splitlines()
    return lines[0].split(","), np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


# -- simulate --------------------------------------------------------------------------------
def test_simulate_computed_torque_writes_csv_and_plots(capsys, tmp_path):
    out = tmp_path / "run"
    code, stdout, err = run(capsys, "simulate", RR, "--duration", 1.5, "--rate", 40,
                            "--controller", "computed-torque", "--trajectory", "quintic",
                            "--target", 1.0, -0.5, "--move-time", 1.0, "--rtol", 1e-9,
                            "--atol", 1e-11, "-o", out)
    assert code == 0, err
    header, table = read_csv(out / "trajectory.csv")
    assert header == ["t", "q_theta1", "q_theta2", "qd_theta1", "qd_theta2", "tau_theta1",
                      "tau_theta2", "energy", "qref_theta1", "qref_theta2"]
    assert table.shape == (61, 10)
    np.testing.assert_allclose(table[:, 0], np.arange(61) / 40, atol=1e-12)
    np.testing.assert_allclose(table[-1, 8:], [1.0, -0.5])
    np.testing.assert_allclose(table[:, 1:3], table[:, 8:10], atol=1e-6)      # tracked
    # one axes per joint (2 rows: 440 px tall), the energy plot 480 px (robodyn.sim.plots)
    for name, height in (("positions", 440), ("error", 440), ("torques", 440), ("energy", 480)):
        assert mpimg.imread(out / f"{name}.png").shape[:2] == (height, 800)
    assert "computed-torque" in stdout and "max |q_ref - q|" in stdout
    assert "wrote" in err and not (out / "animation.gif").exists()


def test_simulate_free_motion_pd_pid_and_wrong_model(capsys, tmp_path):
    # free fall: no reference columns; energy conserved
    code, _, err = run(capsys, "simulate", "rr_planar", "--duration", 0.5, "--rate", 20,
                       "--q0", "pi/4", 0, "--method", "DOP853", "--rtol", 1e-10, "--atol", 1e-12,
                       "-o", tmp_path / "free")
    assert code == 0, err
    header, table = read_csv(tmp_path / "free" / "trajectory.csv")
    assert header[-1] == "energy" and "qref_theta1" not in header
    assert np.ptp(table[:, header.index("energy")]) < 1e-8
    assert table[0, 1] == pytest.approx(np.pi / 4)
    for controller, extra in (("pd", ["--gains", "kp=80,30", "kd=10"]),
                              ("pd-gravity", []),
                              ("pid", ["--torque-limits", 30, "--anti-windup", "back-calculation"]),
                              ("computed-torque-wrong", ["--mass-scale", 1.3]),
                              ("computed-torque", ["--trajectory", "lspb", "--via", 0.5, 0.2])):
        out = tmp_path / controller
        code, stdout, err = run(capsys, "simulate", RR, "--duration", 1.0, "--rate", 20,
                                "--controller", controller, "--target", 0.6, -0.3, *extra,
                                "--no-plots", "-o", out)
        assert code == 0, (controller, err)
        header, table = read_csv(out / "trajectory.csv")
        assert header[-2:] == ["qref_theta1", "qref_theta2"]
        assert controller in stdout and not (out / "positions.png").exists()
    _, table = read_csv(tmp_path / "pid" / "trajectory.csv")
    assert np.abs(table[:, 5:7]).max() <= 30 + 1e-9


def test_simulate_joint_limits_constant_torque_and_animation(capsys, tmp_path):
    out = tmp_path / "lim"
    code, stdout, err = run(capsys, "simulate", RR, "--duration", 1.0, "--rate", 50,
                            "--q0", 0.3, 0.5, "--upper", "none", 1.2, "--torque", 0.5, 0,
                            "--animate", "--frames", 3, "-o", out)
    assert code == 0, err
    assert "joint limit" in stdout and "theta2" in stdout
    header, table = read_csv(out / "trajectory.csv")
    assert table[-1, 2] == pytest.approx(1.2, abs=1e-8) and table[-1, 0] < 1.0
    np.testing.assert_allclose(table[:, 5], 0.5)
    from PIL import Image
    with Image.open(out / "animation.gif") as im:
        assert im.n_frames >= 3 and im.size == (600, 600)
    code, stdout, err = run(capsys, "simulate", RR, "--duration", 1.0, "--rate", 50,
                            "--q0", 0.0, 0.0, "--lower", "none", -0.3, "--upper", "none", 0.3,
                            "--limit-mode", "clamp", "-o", tmp_path / "clamp")
    assert code == 0, err
    assert "hit (locked)" in stdout and "release" in stdout


@pytest.mark.parametrize("argv,message", [
    (["--controller", "pd", "--gains", "kq=3"], "takes gains kp, kd"),
    (["--controller", "pd", "--gains", "kp"], "expected NAME=VALUE"),
    (["--controller", "pd", "--gains", "kp=1,2,3"], "expected 1 or 2 values"),
    (["--controller", "pd", "--gains", "kp=-1"], "finite and not negative"),
    (["--controller", "none", "--target", 1, 1], "follows no reference"),
    (["--controller", "pd", "--trajectory", "cubic"], "needs --target"),
    (["--controller", "pd", "--target", 1, 1, "--via", 0, 0], "--via needs --trajectory"),
    (["--controller", "pd", "--target", 1], "--target: expected 2 values"),
    (["--q0", 1, "x"], "expected a number"),
    (["--duration", -1], "--duration must be a positive number"),
    (["--rate", 0], "--rate must be a positive number"),
    (["--lower", 0, 0, "--q0", -1, 0], "outside"),
    (["--lower", 1, 0, "--upper", 0, 1], "is not below"),
    (["--torque", 1, 2, "--controller", "pd"], "constant torque of --controller none"),
    (["--controller", "pid", "--anti-windup", "back-calculation"], "needs --torque-limits"),
    (["--controller", "computed-torque-wrong", "--mass-scale", 0], "--mass-scale"),
    (["--set", "l9=1"], "no parameter 'l9'"),
    (["--controller", "pd", "--trajectory", "lspb", "--target", 1, 1, "--via", 0, 0,
      "--via-times", 5], "--via-times must increase"),
])
def test_simulate_bad_input_exits_2_and_writes_nothing(capsys, tmp_path, argv, message):
    out = tmp_path / "never"
    code, _, err = run(capsys, "simulate", RR, "--duration", 0.2, *argv, "-o", out)
    assert code == 2
    assert message in err and "Traceback" not in err
    assert not out.exists()


def test_simulate_bad_robot_and_output(capsys, tmp_path):
    code, _, err = run(capsys, "simulate", "no_such_robot", "-o", tmp_path / "x")
    assert code == 2 and "no such file or shipped model" in err
    f = tmp_path / "file.txt"
    f.write_text("x")
    code, _, err = run(capsys, "simulate", RR, "-o", f)
    assert code == 2 and "is a file" in err


# -- wrench ----------------------------------------------------------------------------------
def test_wrench_json_and_text(capsys):
    q = [0.1, 0.4, -0.3, 0.2, 0.5, -0.1]
    F = [1.0, -2.0, 0.5, 10.0, 0.0, -20.0]
    code, out, err = run(capsys, "wrench", "puma560", "--q", *q, "--force", *F, "--json")
    assert code == 0, err
    data = json.loads(out)
    expected = joint_torques(robodyn.load("puma560"), q, F)
    np.testing.assert_allclose(data["tau"], expected, rtol=1e-12)
    assert data["order"] == "book" and np.array(data["jacobian"]).shape == (6, 6)
    # conventional order: the same wrench written [f; τ] gives the same torques
    Fc = F[3:] + F[:3]
    code, out, _ = run(capsys, "wrench", "puma560", "--q", *q, "--force", *Fc, "--order",
                       "conventional", "--json")
    np.testing.assert_allclose(json.loads(out)["tau"], expected, rtol=1e-12)
    # text, on the textbook's arm: a vertical tip force f gives τ2 = f l2 c12
    code, out, _ = run(capsys, "wrench", RR, "--q", 0.4, 0.9, "--force", 0, 0, 0, 0, 7, 0)
    assert code == 0 and "tau = J^T F" in out
    tau_line = next(line for line in out.splitlines() if line.strip().startswith("tau"))
    assert float(tau_line.split()[-1]) == pytest.approx(7 * 0.3 * np.cos(1.3), rel=1e-5)


@pytest.mark.parametrize("argv,message", [
    (["--q", 0.1, "--force", 1, 2, 3, 4, 5, 6], "--q: expected 2 values"),
    (["--q", 0.1, 0.2, "--force", 1, 2, 3], "--force: expected 6 values"),
    (["--q", 0.1, 0.2, "--force", 1, 2, 3, 4, 5, "f"], "expected a number"),
    (["--q", 0.1, 0.2, "--force", *[0] * 6, "--set", "m3=1"], "no parameter 'm3'"),
])
def test_wrench_bad_input(capsys, argv, message):
    code, _, err = run(capsys, "wrench", RR, *argv)
    assert code == 2 and message in err


# -- animate ---------------------------------------------------------------------------------
def test_animate_still_and_gifs(capsys, tmp_path):
    from PIL import Image
    code, _, err = run(capsys, "animate", RR, "--q", 0.3, 0.6, "-o", tmp_path / "rr.png")
    assert code == 0, err
    assert mpimg.imread(tmp_path / "rr.png").shape[:2] == (600, 600)
    code, _, err = run(capsys, "animate", RR, "--q", 0, 0, "--to", 1, -1, "--frames", 3,
                       "-o", tmp_path / "move.gif")
    assert code == 0, err
    with Image.open(tmp_path / "move.gif") as im:
        assert im.n_frames == 3
    # from a simulation's CSV
    run(capsys, "simulate", RR, "--duration", 0.4, "--rate", 10, "--q0", 0.2, 0.1,
        "-o", tmp_path / "sim")
    code, _, err = run(capsys, "animate", RR, "--csv", tmp_path / "sim" / "trajectory.csv",
                       "--frames", 2, "-o", tmp_path / "csv.gif")
    assert code == 0, err
    with Image.open(tmp_path / "csv.gif") as im:
        assert im.n_frames >= 2


@pytest.mark.parametrize("argv,message", [
    (["--q", 0, 0, "-o", "{tmp}/x.txt"], "give a .png"),
    (["-o", "{tmp}/x.png"], "needs --q"),
    (["--q", 0, 0, "--to", 1, 1, "-o", "{tmp}/x.png"], "make a GIF"),
    (["--q", 0, 0, "-o", "{tmp}/missing/x.png"], "does not exist"),
    (["--csv", "{tmp}/none.csv", "-o", "{tmp}/x.gif"], "no such file"),
    (["--q", 0, 0, "--frames", 1, "-o", "{tmp}/x.gif"], "at least 2"),
])
def test_animate_bad_input(capsys, tmp_path, argv, message):
    argv = [str(a).replace("{tmp}", str(tmp_path)) for a in argv]
    code, _, err = run(capsys, "animate", RR, *argv)
    assert code == 2 and message in err
    assert not list(tmp_path.glob("x.*"))


def test_simulating_a_singular_mass_matrix_is_a_clear_error(tmp_path):
    """The published UR5 (point masses): D66 = 0 everywhere; refuse instead of creeping."""
    from robodyn.cli import main
    code = main(["simulate", "ur5", "--q0", *["0.1"] * 6, "--duration", "0.1", "--no-plots",
                 "-o", str(tmp_path / "ur5")])
    assert code == 2


def test_simulate_checks_every_output_name_before_writing(tmp_path):
    from robodyn.cli import main
    out = tmp_path / "D"
    (out / "positions.png").mkdir(parents=True)
    code = main(["simulate", "rr_planar", "--duration", "0.1", "-o", str(out)])
    assert code == 2
    assert not (out / "trajectory.csv").exists()        # nothing half-written

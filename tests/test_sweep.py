"""robodyn.sweep and `robodyn sweep`: every run a Dask task, one reproducible table.

- The same sweep gives the same runs.csv, byte for byte, with one worker (a
  LocalCluster the sweep starts), with two (a LocalCluster this module starts,
  shared by its tests: cluster start-up is the slow part) and from the command
  line through --scheduler.
- A run that raises (q0 outside the joint limits) is a row with its error; the
  other rows are the metrics of that run's own simulation, recomputed here
  from `robodyn.simulate` and the definitions (max |e| at the end, RMS of e,
  max |τ|, max |E − E(0)|).
- Random draws follow the seed and stay in their ranges; Ctrl-C keeps the
  finished rows as a whole table; bad parameters are one clear error.
"""
from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.cli import main
from robodyn.sim.sweep import SweepError, combinations, write_outputs

distributed = pytest.importorskip("dask.distributed")

BASE = {"controller": "pd", "target": [1.0, -0.5], "duration": 1.0, "rate": 50,
        "joint_limits": [[-1.0, 1.0], [-1.0, 1.0]]}
PARAMS = {"kp": "20:80:3", "q0_theta1": "0,2"}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_the_table_is_the_same_with_one_and_two_workers_and_the_cli(client, tmp_path):
    one = robodyn.sweep("rr_planar", PARAMS, base=BASE, workers=1)
    two = robodyn.sweep("rr_planar", PARAMS, base=BASE, client=client)
    a, b = one.to_csv(tmp_path / "one.csv"), two.to_csv(tmp_path / "two.csv")
    assert a.read_bytes() == b.read_bytes()
    out = tmp_path / "cli"
    code = main(["sweep", "rr_planar", "--controller", "pd", "--target", "1", "-0.5",
                 "--duration", "1", "--rate", "50", "--lower", "-1", "-1", "--upper", "1", "1",
                 "--param", "kp=20:80:3", "--param", "q0_theta1=0,2",
                 "--scheduler", client.scheduler.address, "-o", str(out)])
    assert code == 0
    assert (out / "runs.csv").read_bytes() == a.read_bytes()
    assert (out / "sweep.png").stat().st_size > 1000
    # the rows: every combination in order, the failing ones with their error
    assert [(r["kp"], r["q0_theta1"]) for r in one.rows] == [
        (kp, q) for kp in (20.0, 50.0, 80.0) for q in (0.0, 2.0)]
    for row in one.rows:
        if row["q0_theta1"] == 2.0:
            assert row["status"] == "error" and "outside its limits" in row["error"]
            assert row["rms_error"] is None
            continue
        assert row["status"] == "done" and row["error"] is None
        ref = robodyn.simulate(robodyn.load("rr_planar"),
                               robodyn.sim.PD(row["kp"], _kd(), [1.0, -0.5]),
                               duration=1.0, rate=50, q0=[0.0, 0.0],
                               joint_limits=BASE["joint_limits"])
        e = ref.error
        assert row["final_error"] == pytest.approx(np.abs(e[-1]).max(), rel=1e-9)
        assert row["rms_error"] == pytest.approx(np.sqrt(np.mean(e ** 2)), rel=1e-9)
        assert row["peak_torque"] == pytest.approx(np.abs(ref.tau).max(), rel=1e-9)
        assert row["energy_drift"] == pytest.approx(np.abs(ref.energy - ref.energy[0]).max(),
                                                    rel=1e-9)


def _kd():
    """The default kd of a PD sweep: 2 ω diag D(q0), ω = 10 rad/s (as `robodyn simulate`)."""
    num = robodyn.load("rr_planar").compile()
    return 20.0 * np.diag(num.mass_matrix(np.zeros(2)))


def test_trajectories_and_random_draws(client, tmp_path):
    params = {"kp": "10:100:2", "kd": "1,2,3"}
    runs = combinations(params, samples=5, seed=4)
    assert runs == combinations(params, samples=5, seed=4) != combinations(params, 5, seed=5)
    assert all(10 <= r["kp"] <= 100 and r["kd"] in (1.0, 2.0, 3.0) for r in runs)
    table = robodyn.sweep("rr_planar", params, base=dict(BASE, joint_limits=None), samples=5,
                          seed=4, client=client, trajectories=True)
    assert [r["kp"] for r in table.rows] == [r["kp"] for r in runs]
    written = write_outputs(table, tmp_path, plots=False)
    files = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert files == [f"run_{k}.csv" for k in range(5)] and len(written) == 6
    header = (tmp_path / "runs" / "run_0.csv").read_text().splitlines()[0]
    assert header.startswith("t,q_theta1,q_theta2")


def test_ctrl_c_keeps_a_whole_partial_table(client, tmp_path, monkeypatch):
    real = distributed.as_completed

    def two_then_interrupt(futures):
        for k, fut in enumerate(real(futures)):
            if k == 2:
                raise KeyboardInterrupt
            yield fut
    monkeypatch.setattr(distributed, "as_completed", two_then_interrupt)
    table = robodyn.sweep("rr_planar", PARAMS, base=BASE, client=client)
    assert table.interrupted and len(table) == 2
    lines = table.to_csv(tmp_path / "runs.csv").read_text().splitlines()
    assert len(lines) == 3 and lines[0].startswith("run,kp,q0_theta1,status")


def test_bad_parameters(capsys, tmp_path):
    with pytest.raises(SweepError, match="not a gain"):
        robodyn.sweep("rr_planar", {"kq": "1,2"}, base=BASE)
    with pytest.raises(SweepError, match="controller pd has no gain ki"):
        robodyn.sweep("rr_planar", {"ki": "1,2"}, base=BASE)
    with pytest.raises(SweepError, match="START:STOP:COUNT"):
        robodyn.sweep("rr_planar", {"kp": "1:2"}, base=BASE)
    code = main(["sweep", "rr_planar", "--param", "m9=1,2", "-o", str(tmp_path / "x")])
    assert code == 2 and "parameter 'm9'" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
    code = main(["sweep", "rr_planar", "--param", "kp=a,b", "-o", str(tmp_path / "x")])
    assert code == 2 and "values must be numbers" in capsys.readouterr().err

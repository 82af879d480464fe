"""run_case and the lab tests from Python write the command line's run directory, byte for byte, and
return its summary; the lab tests also return the history as NumPy arrays."""
import json
import os

import numpy as np

import crushlab
from conftest import BALL_PLANE, SETTLE

# What differs between two runs of one case: the wall clock and the thread count.
CLOCK_KEYS = {"wall_time_s", "wall_seconds", "steps_per_second", "ball_steps_per_second", "threads", "profile"}


def same_files(a, b, names):
    for name in names:
        with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
            assert fa.read() == fb.read(), name


def without_clock(summary):
    return {k: v for k, v in summary.items() if k not in CLOCK_KEYS}


def test_run_case_writes_the_command_lines_run_directory(tmp_path, settle_cli):
    cli_out, cli_summary = settle_cli
    out = str(tmp_path / "run")
    summary = crushlab.run_case(SETTLE, out, threads=1)
    assert summary["status"] == "complete" and summary["steps"] == 3000
    assert without_clock(summary) == without_clock(cli_summary)
    same_files(out, cli_out, ["history.csv"] + ["vtk/balls_%06d.vtu" % k for k in range(4)] + ["vtk/balls.pvd"])
    run = crushlab.read_run(out)
    assert run.history["step"][-1] == 3000 and len(run.history["step"]) == summary["outputs"]["history_rows"]
    assert run.history["kinetic_energy_j"][-1] == summary["kinetic_energy_j"]
    # Again into the same directory: refused, then replaced on request.
    try:
        crushlab.run_case(SETTLE, out)
        raise AssertionError("an occupied run directory was accepted")
    except crushlab.CaseError:
        pass
    assert crushlab.run_case(SETTLE, out, existing="replace")["steps"] == 3000
    # Stopped at step 1,234 (a "stopped" summary and a checkpoint), then resumed to the end: the command
    # line's files.
    stopped = crushlab.run_case(SETTLE, out, threads=2, existing="replace", stop_at_step=1234)
    assert stopped["status"] == "stopped" and stopped["step"] == 1234
    assert os.path.exists(os.path.join(out, "checkpoint.clc"))
    assert without_clock(crushlab.run_case(SETTLE, out, threads=1, existing="resume")) == without_clock(cli_summary)
    same_files(out, cli_out, ["history.csv", "vtk/balls_000003.vtu"])


def test_the_ball_plane_test_returns_its_summary_and_history_as_arrays(tmp_path, ball_plane_cli, cache):
    cli_out, cli_summary = ball_plane_cli
    out = str(tmp_path / "bp")
    run = crushlab.ball_plane(out, case=BALL_PLANE, threads=1, cache=cache)
    assert run.summary["status"] == "complete" and run.summary["stop_reason"] == "split"
    physics = ("peak_force_n", "displacement_at_peak_m", "stiffness_n_per_m", "steps", "time_s", "cracks", "fragments")
    assert {k: run.summary[k] for k in physics} == {k: cli_summary[k] for k in physics}
    same_files(out, cli_out, ["history.csv", "cracks.csv", "fragments.csv", "vtk/balls_final.vtu", "vtk/joints_final.vtu"])
    h = run.history
    assert all(isinstance(v, np.ndarray) and v.dtype == np.float64 for v in h.values())
    assert list(h)[:5] == ["step", "time_s", "displacement_m", "axial_strain", "force_n"]
    # The test's own peak is the largest force of its curve; the curve is sampled every 20 steps.
    assert h["force_n"].max() == run.summary["peak_force_n"]
    assert (np.diff(h["step"]) == 20).all()
    assert len(run.cracks["step"]) == run.summary["cracks"]["tension"] + run.summary["cracks"]["shear"]


def test_ctrl_c_during_run_case_checkpoints_and_a_resume_ends_as_the_command_lines_run(tmp_path):
    import signal
    import threading
    from conftest import cli_run
    long_case = crushlab.read_case(SETTLE).with_values({"simulation.steps": 80_000, "output.vtk_every_steps": 0})
    path = tmp_path / "long.toml"
    path.write_text(long_case.text)
    out = str(tmp_path / "py")
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        crushlab.run_case(str(path), out, threads=1)
        raise AssertionError("the run was not interrupted")
    except KeyboardInterrupt:
        pass
    timer.join()
    with open(os.path.join(out, "summary.json")) as f:
        interrupted = json.load(f)
    assert interrupted["status"] == "interrupted" and interrupted["reason"] == "SIGINT"
    assert 0 < interrupted["step"] < 80_000 and os.path.exists(os.path.join(out, "checkpoint.clc"))
    resumed = crushlab.run_case(str(path), out, threads=2, existing="resume")
    assert resumed["status"] == "complete"
    cli_summary = cli_run(path, str(tmp_path / "cli"), "--threads", 1)
    assert without_clock(resumed) == without_clock(cli_summary)
    same_files(out, str(tmp_path / "cli"), ["history.csv", "vtk/balls_000001.vtu"])

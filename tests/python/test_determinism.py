"""A case stepped from Python in chunks, with the thread count changed between chunks, is bitwise the
command line's run of the same case: the balls of its VTK snapshots, the joints, the cracks, the summary."""
import os

import numpy as np

import crushlab
from conftest import BALL_PLANE, SETTLE, read_csv, read_vtu, same_bits

BALL_ARRAYS = (("positions", "points"), ("velocities", "velocity_m_per_s"), ("spins", "spin_rad_per_s"),
               ("forces", "force_n"), ("radii", "radius_m"))


def assert_balls_match(sim, vtu_path):
    vtu = read_vtu(vtu_path)
    assert same_bits(sim.ids.astype(np.int64), vtu["id"])
    for ours, theirs in BALL_ARRAYS:
        assert same_bits(getattr(sim, ours), vtu[theirs]), ours


def step_in_chunks(sim, to_step, chunks, threads):
    """Steps to to_step in chunks of the given sizes (cycled), switching the thread count each chunk."""
    k = 0
    while sim.step_count < to_step:
        crushlab.set_threads(threads[k % len(threads)])
        sim.step(min(chunks[k % len(chunks)], to_step - sim.step_count))
        k += 1


def test_a_plain_case_stepped_in_chunks_on_changing_threads_is_the_command_lines_run(settle_cli):
    out, summary = settle_cli
    sim = crushlab.Simulation(SETTLE)
    assert_balls_match(sim, os.path.join(out, "vtk", "balls_000000.vtu"))
    step_in_chunks(sim, 1000, [137, 400, 463], [1, 2])
    assert sim.step_count == 1000
    assert_balls_match(sim, os.path.join(out, "vtk", "balls_000001.vtu"))
    step_in_chunks(sim, summary["steps"], [100], [2, 1])
    assert_balls_match(sim, os.path.join(out, "vtk", "balls_000003.vtu"))
    assert sim.time_s == summary["time_s"]
    assert sim.kinetic_energy_j() == summary["kinetic_energy_j"]
    assert sim.elastic_energy_j() == summary["elastic_energy_j"]
    assert sim.touching_contacts() == summary["contacts"]
    for wall in sim.walls:
        assert wall.force_n.tolist() == summary["walls"][wall.name]["force_n"]
        assert wall.position_m.tolist() == summary["walls"][wall.name]["position_m"]


def test_a_lab_case_stepped_from_python_is_the_command_lines_lab_run(ball_plane_cli, cache):
    out, summary = ball_plane_cli
    snapshots = {s["label"]: s for s in summary["outputs"]["snapshots"]}
    failure = snapshots["failure"]["step"]
    sim = crushlab.Simulation(BALL_PLANE, cache=cache)
    assert (sim.ball_count, len(sim.joints()["active"])) == (summary["balls"], summary["joints"])
    step_in_chunks(sim, failure, [100, 250, 333], [1, 2])
    assert_balls_match(sim, os.path.join(out, "vtk", "balls_failure.vtu"))
    # The joints as the run's joint snapshot holds them (active joints only, in table order).
    joints, vtu = sim.joints(), read_vtu(os.path.join(out, "vtk", "joints_failure.vtu"))
    active = joints["active"]
    assert same_bits(joints["bonded_elements"][active], vtu["bonded_elements"])
    assert same_bits(joints["state"][active], vtu["state"])
    assert same_bits(joints["normal_force_n"][active], vtu["normal_force_n"])
    # Every crack of the run up to here, in order, with the log's 17 digits.
    log = read_csv(os.path.join(out, "cracks.csv"))
    before = log["step"] <= failure
    cracks = sim.cracks()
    assert len(cracks["step"]) == int(before.sum()) > 0
    assert np.array_equal(cracks["step"], log["step"][before])
    assert np.array_equal(cracks["ball1_id"], log["ball1_id"][before])
    assert np.array_equal(cracks["element"], log["element"][before])
    assert same_bits(cracks["position_m"][:, 0], log["x_m"][before])
    assert same_bits(cracks["sigma_pa"], log["sigma_pa"][before])
    assert same_bits(cracks["sigma_bending_pa"], log["sigma_bending_pa"][before])
    assert np.array_equal(cracks["mode"] == 1, np.array(log["mode"])[before] == "shear")
    later = sim.cracks(since_step=failure - 200)
    assert np.array_equal(later["step"], log["step"][before & (log["step"] >= failure - 200)])
    step_in_chunks(sim, summary["steps"], [7], [2])
    assert_balls_match(sim, os.path.join(out, "vtk", "balls_final.vtu"))
    assert sim.time_s == summary["time_s"]

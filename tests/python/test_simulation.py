"""The Simulation object: per-ball views without copies, walls, fixed components, callbacks, a callback's
exception, Ctrl-C at a step boundary, checkpoints."""
import os
import signal
import threading

import numpy as np
import pytest

import crushlab
from conftest import BALL_PLANE, SETTLE, read_vtu, same_bits


@pytest.fixture
def sim():
    crushlab.set_threads(1)
    return crushlab.Simulation(SETTLE)


def test_ball_arrays_are_views_of_the_engine_with_the_documented_shapes_and_dtypes(sim):
    n = sim.ball_count
    assert n == 300
    for name in ("positions", "velocities", "spins", "forces", "moments", "applied_forces", "applied_moments"):
        a = getattr(sim, name)
        assert (a.shape, a.dtype) == ((n, 3), np.float64), name
        assert np.shares_memory(a, getattr(sim, name)), name  # two reads see one buffer: no copy
    for name, dtype in (("radii", np.float64), ("masses", np.float64), ("ids", np.uint64), ("fixed", np.uint8)):
        a = getattr(sim, name)
        assert (a.shape, a.dtype) == ((n,), dtype), name
    # A view taken before stepping shows the state after it.
    positions = sim.positions
    before = positions.copy()
    sim.step(50)
    assert not np.array_equal(positions, before)
    assert same_bits(positions, sim.positions)
    # Read-only where a write would break an invariant; velocities and applied loads are writable.
    for name in ("positions", "radii", "masses", "forces", "moments", "ids", "fixed"):
        with pytest.raises(ValueError):
            getattr(sim, name)[0] = 1
    assert sim.velocities.flags.writeable and sim.applied_forces.flags.writeable
    # Masses are the solid spheres' of the case's density (2650 kg/m3).
    assert np.allclose(sim.masses, 2650.0 * 4.0 / 3.0 * np.pi * sim.radii**3, rtol=1e-14, atol=0)


def test_a_view_outlives_its_simulation_object_safely():
    positions = crushlab.Simulation(SETTLE).positions  # the view holds the simulation alive
    assert positions.shape == (300, 3) and np.isfinite(positions).all()


def test_the_arrays_equal_the_vtk_snapshot_of_the_run_at_that_step(settle_cli):
    out, _ = settle_cli
    sim = crushlab.Simulation(SETTLE)
    sim.step(2000)
    vtu = read_vtu(os.path.join(out, "vtk", "balls_000002.vtu"))
    assert same_bits(sim.positions, vtu["points"])
    assert same_bits(sim.velocities, vtu["velocity_m_per_s"])
    assert same_bits(sim.spins, vtu["spin_rad_per_s"])
    assert same_bits(sim.forces, vtu["force_n"])


def test_a_written_velocity_and_an_applied_force_act_on_the_next_steps(sim):
    # A ball alone in space under gravity (-9.81 m/s2 in z), damping 0.3 (local damping acts on the total
    # force: a prescribed component escapes it). Held vz: the ball moves at exactly the written speed.
    i = int(np.argmax(sim.positions[:, 2]))  # the highest ball, far from the floor
    sim.fix([i], ["vx", "vy", "vz"])
    assert sim.fixed[i] == 7
    sim.velocities[i] = [0.0, 0.0, 0.25]
    dt = sim.time_step_s
    z0 = sim.positions[i, 2]
    sim.step(1)
    assert sim.velocities[i].tolist() == [0.0, 0.0, 0.25]
    assert sim.positions[i, 2] == z0 + 0.25 * dt
    sim.fix([i], ["vx", "vy", "vz"], fix=False)
    assert sim.fixed[i] == 0
    with pytest.raises(crushlab.CaseError) as e:
        sim.fix([i], ["vq"])
    assert e.value.key == "components"
    # An applied force equal to its weight, upwards: the ball stops falling (gravity alone makes it fall).
    sim.velocities[i] = [0.0, 0.0, 0.0]
    sim.applied_forces[i] = [0.0, 0.0, 9.81 * sim.masses[i]]
    sim.step(20)
    assert abs(sim.velocities[i, 2]) < 1e-12
    sim.applied_forces[i] = [0.0, 0.0, 0.0]
    sim.step(20)
    assert sim.velocities[i, 2] < -1e-5


def test_walls_are_read_and_moved(sim):
    platen = sim.wall("platen")
    assert [w.name for w in sim.walls] == ["floor", "x_min", "x_max", "y_min", "y_max", "platen"]
    assert platen.velocity_m_per_s.tolist() == [0.0, 0.0, -0.35]  # the case's
    assert platen.normal.tolist() == [0.0, 0.0, -1.0]
    platen.velocity_m_per_s = [0.0, 0.0, -2.0]
    platen.position_m = [0.01, 0.01, 0.05]
    dt = sim.time_step_s
    sim.step(1)
    assert platen.position_m.tolist() == [0.01, 0.01, 0.05 + (-2.0) * dt]
    assert platen.normal_force_n == 0.0  # nothing under it yet
    with pytest.raises(KeyError):
        sim.wall("roof")


def test_a_callback_runs_every_n_steps_and_can_stop_the_run(sim):
    seen = []

    def every_100(s):
        seen.append(s.step_count)
        return s.step_count >= 400  # a custom stop rule

    assert sim.step(10_000, callback=every_100, every=100) == 400
    assert seen == [100, 200, 300, 400]
    assert sim.step_count == 400


def test_a_callbacks_exception_stops_the_run_and_reaches_the_caller(sim):
    def fails(s):
        if s.step_count == 300:
            raise RuntimeError("stop at 300")

    with pytest.raises(RuntimeError, match="stop at 300"):
        sim.step(1000, callback=fails, every=50)
    assert sim.step_count == 300
    assert sim.step(10) == 10  # still usable
    assert sim.step_count == 310


def test_ctrl_c_while_stepping_raises_keyboard_interrupt_at_a_step_boundary():
    crushlab.set_threads(1)
    sim = crushlab.Simulation(SETTLE)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**9)
    timer.join()
    stopped = sim.step_count
    assert 0 < stopped < 10**9
    # The state is that of a whole step: the same bits as a simulation stepped there without interruption,
    # and it steps on.
    straight = crushlab.Simulation(SETTLE)
    straight.step(stopped)
    assert same_bits(sim.positions, straight.positions)
    assert same_bits(sim.velocities, straight.velocities)
    sim.step(5)
    straight.step(5)
    assert same_bits(sim.positions, straight.positions)


def test_a_checkpoint_restores_the_state_bit_for_bit(tmp_path, cache):
    crushlab.set_threads(2)
    sim = crushlab.Simulation(BALL_PLANE, cache=cache)
    sim.step(3000)
    path = str(tmp_path / "at3000.clc")
    sim.save_checkpoint(path)
    cracks_at_save = len(sim.cracks()["step"])
    sim.step(2000)
    want_positions, want_cracks = sim.positions.copy(), sim.cracks()
    assert len(want_cracks["step"]) > cracks_at_save  # the sphere cracks on the way: the log is restored too
    sim.restore_checkpoint(path)
    assert sim.step_count == 3000
    assert len(sim.cracks()["step"]) == cracks_at_save
    sim.step(2000)
    assert same_bits(sim.positions, want_positions)
    assert np.array_equal(sim.cracks()["step"], want_cracks["step"])
    # Into a simulation of another case: refused, naming the file.
    other = crushlab.Simulation(SETTLE)
    with pytest.raises(crushlab.CaseError) as e:
        other.restore_checkpoint(path)
    assert e.value.file == path and "another text" in str(e.value)


def test_joint_arrays_have_one_row_per_joint(cache):
    sim = crushlab.Simulation(BALL_PLANE, cache=cache)
    j = sim.joints()
    n = len(j["ball1_id"])
    assert n == 523 and j["elements_per_joint"] == 3  # the 8 mm sphere's joints; N_r = 1, N_alpha = 3
    assert j["force_n"].shape == j["shear_force_n"].shape == j["normal"].shape == (n, 3)
    assert (j["ball1_id"] < j["ball2_id"]).all()
    assert (j["state"] == 0).all() and (j["bonded_elements"] == 3).all()  # every element bonded at the start
    assert np.allclose(np.linalg.norm(j["normal"], axis=1), 1.0, rtol=0, atol=1e-15)
    # The shear part is the force less its component along the normal.
    sim.step(1500)
    j = sim.joints()
    along = np.einsum("ij,ij->i", j["shear_force_n"], j["normal"])
    assert np.abs(along).max() <= 1e-12 * np.abs(j["force_n"]).max()


def test_every_without_a_callback_just_steps_and_a_negative_thread_count_is_refused(sim):
    assert sim.step(250, every=100) == 250 and sim.step_count == 250
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.set_threads(-1)
    assert e.value.key == "threads"
    with pytest.raises(crushlab.CaseError):
        sim.threads = -2

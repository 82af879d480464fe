"""Genesis from Python with a seed, a specimen saved, loaded and described as `crushlab info` does."""
import json

import numpy as np

import crushlab
from conftest import GENESIS, cli

TIMING_KEYS = {"wall_time_s", "stage_seconds", "stages"}


def test_genesis_with_a_seed_gives_the_command_lines_specimen(tmp_path):
    specimen = crushlab.genesis(GENESIS, seed=5, threads=1)
    assert (specimen.balls, specimen.joints) == (specimen.info()["balls"], specimen.info()["joints"])
    path = str(tmp_path / "py.clb")
    specimen.save(path)
    # The command line's genesis of the same case and seed, on 2 threads.
    r = cli("genesis", GENESIS, "--out", tmp_path / "cli.clb", "--seed", 5, "--threads", 2)
    assert r.returncode == 0, r.stderr
    theirs = crushlab.load_specimen(str(tmp_path / "cli.clb"))
    ours = crushlab.load_specimen(path)
    assert np.array_equal(ours.positions(), theirs.positions())
    assert np.array_equal(ours.radii(), theirs.radii()) and np.array_equal(ours.ids(), theirs.ids())
    # `crushlab info --json` of our file describes it as info() does.
    r = cli("info", path, "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["seed"] == 5
    strip = lambda d: {k: v for k, v in d.items() if k not in TIMING_KEYS}
    assert strip(info) == strip(ours.info()) == strip(theirs.info())
    # Another seed, another packing.
    other = crushlab.genesis(GENESIS, seed=6, threads=1)
    assert other.info()["seed"] == 6 and not np.array_equal(other.positions()[:10], ours.positions()[:10])


def test_a_specimen_file_steps_in_a_simulation(tmp_path):
    specimen = crushlab.genesis(GENESIS, threads=1)
    path = str(tmp_path / "s.clb")
    specimen.save(path)
    sim = crushlab.Simulation.from_specimen(path, damping=0.7)
    assert sim.ball_count == specimen.balls and len(sim.joints()["ball1_id"]) == specimen.joints
    assert sim.walls == []
    sim.step(200)
    assert sim.joint_counts()["bonded_elements"] == 3 * specimen.joints  # nothing loads it: nothing breaks


def test_a_damaged_specimen_file_raises_case_error(tmp_path):
    path = tmp_path / "bad.clb"
    path.write_bytes(b"CRUSHCLB" + b"\0" * 40)
    try:
        crushlab.load_specimen(str(path))
        raise AssertionError("a damaged file was read")
    except crushlab.CaseError as e:
        assert e.file == str(path)


def test_a_parallel_bonded_specimen_bonds_the_flat_jointed_ones_pairs_and_steps(tmp_path):
    # The suite's genesis case with the parallel bond in place of the flat joint (the same linear E*, kappa*,
    # mu and gap): the same packing, a bond on every pair a joint holds there.
    text = open(GENESIS).read()
    head = text[: text.index("[flat_joint]")]
    case = tmp_path / "pb.toml"
    case.write_text(head + "[linear]\neffective_modulus_pa = 8.0e9\nstiffness_ratio = 3.0\nfriction = 0.577\n"
                    "[parallel_bond]\nbond_effective_modulus_pa = 4.7e9\nbond_stiffness_ratio = 3.0\n"
                    "bond_tensile_strength_pa = 16e6\nbond_cohesion_pa = 16e6\nbond_friction_angle_deg = 30\n"
                    "installation_gap_m = 2.0e-4\n")
    flat = crushlab.genesis(GENESIS, threads=1)
    bonded = crushlab.genesis(str(case), threads=1)
    assert (flat.bonded_model, bonded.bonded_model) == ("flat_joint", "parallel_bond")
    assert bonded.joints == 0 and bonded.parallel_bonds == flat.joints > 0
    assert np.array_equal(bonded.radii(), flat.radii())  # the same packing (released differently)
    assert bonded.info()["bonded_model"] == "parallel_bond" and bonded.info()["joints"] == flat.joints
    path = str(tmp_path / "pb.clb")
    bonded.save(path)
    assert crushlab.load_specimen(path).parallel_bonds == bonded.parallel_bonds
    sim = crushlab.Simulation.from_specimen(path, damping=0.7)
    sim.step(200)
    counts = sim.joint_counts()
    assert counts["installed"] == bonded.parallel_bonds
    assert counts["bonded_elements"] == bonded.parallel_bonds  # nothing loads it: nothing breaks

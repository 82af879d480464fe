"""Case files from Python: read and validated as the command line does; bad input raises crushlab.CaseError
naming the file, line, key and what is allowed, before anything is written."""
import os

import pytest

import crushlab
from conftest import BALL_PLANE, SETTLE, cli


def test_cases_are_read_from_files_and_texts():
    plain = crushlab.read_case(SETTLE)
    assert (plain.kind, plain.path) == ("plain", SETTLE)
    assert plain.title == "300 balls settling in a box under a descending platen"
    assert crushlab.read_case(BALL_PLANE).kind == "ball_plane"
    with open(SETTLE) as f:
        assert crushlab.parse_case(f.read()).path == "<string>"
    assert crushlab.paper_case("ucs", quick=True).kind == "ucs"


@pytest.mark.parametrize("edit, line, key, allowed", [
    (("steps = 3000", "steps = -3"), 5, "simulation.steps", "must be an integer in [1,"),
    (("damping = 0.3", "damping = 1.5"), 6, "simulation.damping", "[0, 1)"),
    (("friction = 0.5", "friction = 0.5\nfrction = 0.2"), 14, "linear.frction", "friction"),
])
def test_a_bad_case_raises_case_error_naming_file_line_key_and_what_is_allowed(tmp_path, edit, line, key, allowed):
    with open(SETTLE) as f:
        text = f.read().replace(*edit)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.read_case(str(path))
    assert (e.value.file, e.value.line, e.value.key) == (str(path), line, key)
    assert allowed in str(e.value)
    # The command line says the same, with exit status 2.
    r = cli("run", path, "--out", tmp_path / "out")
    assert r.returncode == 2 and str(e.value) in r.stderr
    # A text gives the same error under the name it was given.
    with pytest.raises(crushlab.CaseError) as t:
        crushlab.parse_case(text, "mine.toml")
    assert (t.value.file, t.value.line, t.value.key) == ("mine.toml", line, key)
    assert isinstance(t.value, ValueError)


def test_nothing_is_written_for_a_bad_case_and_an_occupied_run_directory_is_refused(tmp_path):
    with pytest.raises(crushlab.CaseError):
        crushlab.run_case(crushlab.parse_case("[simulation]\nsteps = 10\n"), str(tmp_path / "never"))
    assert not os.path.exists(tmp_path / "never")
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.run_case(SETTLE, str(tmp_path / "busy"))
    assert "--force" in str(e.value) or "replace" in str(e.value)
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.run_case(SETTLE, str(tmp_path / "x"), existing="overwrite")
    assert e.value.key == "existing" and '"replace"' in str(e.value)


def test_with_values_edits_a_case_and_validates_it():
    small = crushlab.read_case(BALL_PLANE).with_values({"genesis.diameter_m": 0.007, "test.sample_every_steps": 10})
    assert small.kind == "ball_plane" and "diameter_m = 0.007" in small.text
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.read_case(SETTLE).with_values({"simulation.damping": -0.5})
    assert e.value.key == "simulation.damping"


def test_lab_test_helpers_refuse_a_case_of_another_test():
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.ucs("/nonexistent", case=BALL_PLANE)
    assert e.value.key == "test.kind"
    with pytest.raises(crushlab.CaseError):
        crushlab.lab_test(SETTLE, "/nonexistent")

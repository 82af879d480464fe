"""The calibration tools from Python: the designs, the ANOVA of a runs table, and calibrate, whose runs are
child processes of the crushlab executable (crushlab.executable())."""
import csv
import os

import numpy as np
import pytest

import crushlab
from conftest import EXE, cli

# Taguchi's L9, columns 1-3 (the standard table; crushlab's column 4 uses another of its level labellings).
L9_FIRST_THREE = [[1, 1, 1], [1, 2, 2], [1, 3, 3], [2, 1, 2], [2, 2, 3], [2, 3, 1], [3, 1, 3], [3, 2, 1], [3, 3, 2]]

# A small calibration: L9, two factors on 12 x 6.5 mm Brazilian disks (a few seconds a run), the C++ tests' own.
with open(os.path.join(os.path.dirname(__file__), "..", "support", "tiny_calibration.toml")) as f:
    TINY = f.read()


def test_the_designs_are_orthogonal_arrays():
    assert crushlab.design_names() == ["L9", "L18", "L27"]
    l9 = crushlab.design("L9")
    assert l9.shape == (9, 4)
    assert (l9[:, :3] + 1).tolist() == L9_FIRST_THREE
    for name, runs in (("L9", 9), ("L18", 18), ("L27", 27)):
        a = crushlab.design(name)
        assert a.shape[0] == runs
        for i in range(a.shape[1]):
            for j in range(i + 1, a.shape[1]):
                pairs = np.bincount(3 * a[:, i] + a[:, j], minlength=9)
                assert (pairs == runs // 9).all(), (name, i, j)
    with pytest.raises(ValueError):
        crushlab.design("L8")


def test_the_executable_is_found_beside_the_module_or_from_the_environment():
    assert os.path.samefile(crushlab.executable(), EXE)


def test_calibrate_runs_the_design_through_the_executable_and_anova_gives_the_command_lines_tables(tmp_path):
    f = tmp_path / "tiny.toml"
    f.write_text(TINY)
    out = tmp_path / "cal"
    result = crushlab.calibrate(str(f), str(out), jobs=2, cache=str(tmp_path / "cache"))
    assert result["failed"] == 0
    runs = result["runs"]
    assert runs["run"].tolist() == list(range(1, 10)) and runs["status"] == ["complete"] * 9
    assert (runs["tensile_strength_pa"] > 0).all()
    # The levels of the runs are the design's.
    design = crushlab.design("L9")
    assert (runs["flat_joint.effective_modulus_pa_level"] - 1).tolist() == design[:, 0].tolist()
    # The command line's ANOVA of the same table, and ours.
    r = cli("anova", out / "runs.csv", "--out", tmp_path / "anova", "--quiet")
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "anova" / "anova_tensile_strength_pa.csv", newline="") as fh:
        rows = {row["factor"]: row for row in csv.DictReader(fh)}
    (table,) = [t for t in result["anova"] if t["response"] == "tensile_strength_pa"]
    assert table["observations"] == 9
    for factor in table["factors"] + [table["error"]]:
        row = rows[factor["factor"]]
        assert float(row["ss"]) == pytest.approx(factor["ss"], rel=1e-12)
        assert float(row["df"]) == factor["df"]
    again = crushlab.anova(str(out / "runs.csv"), alpha=0.1)
    assert again[0]["alpha"] == 0.1


def test_anova_of_an_incomplete_table_raises_case_error(tmp_path):
    bad = tmp_path / "runs.csv"
    bad.write_text("run,seed,status,a,a_level,y\n1,1,complete,1,1,2.0\n")
    with pytest.raises(crushlab.CaseError) as e:
        crushlab.anova(str(bad))
    assert e.value.file == str(bad)

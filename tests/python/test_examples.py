"""Every example of examples/python/ runs on its small specimen (CRUSHLAB_EXAMPLE_SIZE=small) and writes
what its docstring says."""
import itertools
import json
import os
import struct
import subprocess
import sys

import numpy as np
import pytest

from conftest import SOURCE, read_vtu

EXAMPLES = os.path.join(SOURCE, "examples", "python")


def run_example(name, out, cache):
    env = dict(os.environ, CRUSHLAB_EXAMPLE_SIZE="small", CRUSHLAB_CACHE=cache, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), str(out)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[1:4] == b"PNG"
    return struct.unpack(">II", head[16:24])


def test_the_scripted_ball_plane_test_cycles_twice_then_fails(tmp_path, cache):
    run_example("ball_plane_cycles.py", tmp_path, cache)
    data = np.loadtxt(tmp_path / "cycles.csv", delimiter=",", skiprows=1)
    phases = [int(k) for k, _ in itertools.groupby(data[:, 3])]
    assert phases == [0, -1, 1, -2, 9]  # load, unload, load higher, unload, load to failure
    force = data[:, 2]
    # The levels: 30 % and 60 % of 210 N for the 8 mm sphere; each unloading ends at a tenth of its level.
    assert force[data[:, 3] == 0].max() >= 63.0 and force[data[:, 3] == 1].max() >= 126.0
    assert force[data[:, 3] == -1][-1] <= 6.3
    peak = force.max()
    assert force[-1] < 0.7 * peak and peak == force[data[:, 3] == 9].max()
    assert png_size(tmp_path / "cycles.png") == (600, 400)


def test_the_custom_stop_rule_stops_once_the_balls_have_settled(tmp_path, cache):
    run_example("custom_stop.py", tmp_path, cache)
    energy = np.loadtxt(tmp_path / "energy.csv", delimiter=",", skiprows=1)
    assert energy[-1, 2] < 0.01 * energy[:, 2].max() <= energy[-2, 2] * 100  # it stopped at the first settled sample
    assert (np.diff(energy[:, 0]) == 100).all()
    assert read_vtu(tmp_path / "settled.vtu")["points"].shape == (300, 3)
    assert os.path.getsize(tmp_path / "settled.clc") > 0


def test_a_finished_run_is_read_into_numpy_and_plotted(tmp_path, cache):
    out = run_example("plot_run.py", tmp_path, cache)
    with open(tmp_path / "ball_plane" / "summary.json") as f:
        summary = json.load(f)
    assert ("peak %.4g N" % summary["peak_force_n"]) in out
    assert png_size(tmp_path / "ball_plane" / "python_plot.png") == (650, 400)
    # Given the run directory, it plots that run without running anything.
    os.remove(tmp_path / "ball_plane" / "python_plot.png")
    run_example("plot_run.py", tmp_path / "ball_plane", cache)
    assert os.path.exists(tmp_path / "ball_plane" / "python_plot.png")


def test_the_sweep_writes_one_row_per_value_from_its_runs(tmp_path, cache):
    run_example("sweep.py", tmp_path, cache)
    table = np.loadtxt(tmp_path / "sweep.csv", delimiter=",", skiprows=1)
    assert table[:, 0].tolist() == [3e6, 4e6, 5e6]
    for sigma_c, strength, _, _ in table:
        with open(tmp_path / ("sigma_c_%g" % sigma_c) / "summary.json") as f:
            s = json.load(f)
        assert s["status"] == "complete" and s["tensile_strength_pa"] == pytest.approx(strength, rel=1e-15)
        assert s["specimen"]["diameter_m"] == 0.012

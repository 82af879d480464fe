"""Shared pieces of the Python module's tests (run by ctest, label default; docs/python.md): the cases, the
command line they compare against, and a VTK reader (VTK's own, Debian's python3-vtk9)."""
import json
import os
import subprocess

import numpy as np
import pytest

import crushlab

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "cases")
SOURCE = os.environ.get("CRUSHLAB_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
EXE = os.environ.get("CRUSHLAB_EXE") or crushlab.executable()
SETTLE = os.path.join(CASES, "settle_300.toml")
BALL_PLANE = os.path.join(CASES, "ball_plane_8mm.toml")
GENESIS = os.path.join(CASES, "sphere_8mm_genesis.toml")


def cli(*args):
    """Runs the crushlab executable; returns the CompletedProcess (stdout, stderr as text)."""
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)


def cli_run(case, out, *extra):
    r = cli("run", case, "--out", out, "--quiet", *extra)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def read_vtu(path):
    """A .vtu file as {"points": (n, 3), array name: values} through VTK's own reader."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    out = {"points": vtk_to_numpy(grid.GetPoints().GetData())}
    for data in (grid.GetPointData(), grid.GetCellData()):
        for k in range(data.GetNumberOfArrays()):
            out[data.GetArrayName(k)] = vtk_to_numpy(data.GetArray(k))
    return out


def same_bits(a, b):
    """True when two float arrays hold the same bits (NaN included)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@pytest.fixture(scope="session")
def cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("cache"))


@pytest.fixture(scope="session")
def ball_plane_cli(tmp_path_factory, cache):
    """The command line's run of the 8 mm ball-plane case on 2 threads: (run directory, summary)."""
    out = str(tmp_path_factory.mktemp("cli") / "bp")
    return out, cli_run(BALL_PLANE, out, "--threads", 2, "--cache", cache)


@pytest.fixture(scope="session")
def settle_cli(tmp_path_factory):
    """The command line's run of the 300-ball plain case on 2 threads: (run directory, summary)."""
    out = str(tmp_path_factory.mktemp("cli") / "settle")
    return out, cli_run(SETTLE, out, "--threads", 2)


def read_csv(path):
    """A CSV file's columns: numeric ones as float64 arrays (ids and steps stay exact below 2^53)."""
    return crushlab.read_csv_columns(path)

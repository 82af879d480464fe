"""crushlab: a 3D DEM engine for rock breakage with the flat-joint bonded model, scripted from Python.

The reference is docs/python.md. Everything here calls the library the `crushlab` command line uses:
the same cases, the same run directories, the same bits.
"""
import json
import os
import shutil

from ._crushlab import (  # noqa: F401  (the public names of the extension)
    __version__,
    Case,
    CaseError,
    PhysicsError,
    Simulation,
    Specimen,
    Wall,
    anova,
    design,
    design_names,
    genesis,
    load_specimen,
    paper_case,
    parse_case,
    read_case,
    run_case,
    set_threads,
    threads,
)
from . import _crushlab
from .runs import Run, read_csv_columns, read_run  # noqa: F401

_LAB_TESTS = ("ucs", "brazilian", "ball_plane")


def _case_error(message, file="", line=0, key=""):
    """A CaseError raised here, with the attributes the engine's carry."""
    error = CaseError(message)
    error.file, error.line, error.key = file, line, key
    return error


def executable():
    """The `crushlab` executable the calibration tools start for their runs: $CRUSHLAB_EXE, else
    bin/crushlab beside this package (the build tree's link), else PREFIX/bin/crushlab of an installed
    PREFIX/python/crushlab, else `crushlab` on PATH. Raises FileNotFoundError when there is none."""
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.environ.get("CRUSHLAB_EXE", ""),
                  os.path.join(here, "bin", "crushlab"),
                  os.path.join(here, os.pardir, os.pardir, "bin", "crushlab"),
                  shutil.which("crushlab") or ""]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.realpath(c)
    raise FileNotFoundError("crushlab: no crushlab executable found: set CRUSHLAB_EXE to it, or put it on PATH")


def lab_test(case, out, threads=0, progress=False, existing="refuse", cache=""):
    """Runs a lab-test case (Case or path) as `crushlab run` does and returns the Run: `summary` (dict) and
    `history` ({column: array}, history.csv), `cracks` (cracks.csv)."""
    if not isinstance(case, Case):
        case = read_case(os.fspath(case))
    if case.kind not in _LAB_TESTS:
        raise _case_error("%s: not a lab-test case (it has no [test] table)" % case.path, case.path, 0, "test")
    run_case(case, os.fspath(out), threads=threads, progress=progress, existing=existing, cache=cache)
    return read_run(out)


def _named_test(kind):
    def run(out, case=None, quick=False, seed=0, threads=0, progress=False, existing="refuse", cache=""):
        if case is None:
            case = paper_case(kind, quick=quick, seed=seed)
        elif not isinstance(case, Case):
            case = read_case(os.fspath(case))
        if case.kind != kind:
            raise _case_error("%s: key 'test.kind': a %s case, not a %s case" % (case.path, case.kind, kind),
                              case.path, 0, "test.kind")
        return lab_test(case, out, threads=threads, progress=progress, existing=existing, cache=cache)

    run.__name__ = kind
    run.__doc__ = ("The %s test: the case given, or the paper's (quick: its small specimen; seed: another "
                   "genesis seed). Returns the Run (summary and history arrays)." % kind)
    return run


ucs = _named_test("ucs")
brazilian = _named_test("brazilian")
ball_plane = _named_test("ball_plane")


def calibrate(file, out, jobs=0, existing="refuse", retry_failed=False, cache="", progress=False):
    """`crushlab calibrate FILE --out OUT`: the orthogonal design's runs as child processes of the crushlab
    executable (see executable()), runs.csv, the ANOVA. Returns {"failed": runs that failed, "runs": the
    runs table as columns, "anova": the ANOVA tables (when no run failed)}."""
    _crushlab._set_run_executable(executable())
    failed = _crushlab._calibrate(os.fspath(file), os.fspath(out), jobs, existing, retry_failed, cache, progress)
    runs_csv = os.path.join(os.fspath(out), "runs.csv")
    result = {"failed": failed, "runs": read_csv_columns(runs_csv)}
    if failed == 0:
        result["anova"] = anova(runs_csv)
    return result


def fit(file, out, design="", jobs=0, existing="refuse", cache="", progress=False):
    """`crushlab fit FILE --out OUT [--design DIR]`: the fit's runs as child processes of the crushlab
    executable. Returns fit.json as a dict, with "met": whether every target is within its tolerance."""
    _crushlab._set_run_executable(executable())
    code = _crushlab._fit(os.fspath(file), os.fspath(out), os.fspath(design), jobs, existing, cache, progress)
    with open(os.path.join(os.fspath(out), "fit.json")) as f:
        result = json.load(f)
    result["met"] = code == 0
    return result

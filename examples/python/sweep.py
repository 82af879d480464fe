#!/usr/bin/python3
"""A small parameter sweep: the Brazilian tensile strength of the paper's gypsum for three bond tensile
strengths, each a run directory, the results as one table (sweep.csv).

    examples/python/sweep.py [OUT_DIR] [--small]

Full size: the paper's quick 20 x 10 mm disk; --small: a 12 x 6.5 mm disk (a few seconds a run).
"""
import os

import numpy as np

import crushlab
from _common import out_dir, small

out = out_dir("sweep")
base = crushlab.paper_case("brazilian", quick=True).with_values({"output.plots": False, "output.vtk": False})
if small():
    base = base.with_values({"genesis.diameter_m": 0.012, "genesis.height_m": 0.0065})
rows = []
for sigma_c in (3e6, 4e6, 5e6):
    case = base.with_values({"flat_joint.bond_tensile_strength_pa": sigma_c})
    run = crushlab.brazilian(os.path.join(out, "sigma_c_%g" % sigma_c), case=case, existing="replace")
    rows.append((sigma_c, run.summary["tensile_strength_pa"], run.summary["peak_force_n"], run.summary["steps"]))
    print("bond tensile strength %.3g MPa: Brazilian tensile strength %.4g MPa (%d steps)"
          % (sigma_c * 1e-6, rows[-1][1] * 1e-6, rows[-1][3]))
np.savetxt(os.path.join(out, "sweep.csv"), np.array(rows), delimiter=",",
           header="bond_tensile_strength_pa,tensile_strength_pa,peak_force_n,steps", comments="")

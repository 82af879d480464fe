#!/usr/bin/python3
"""A custom stop rule: balls rain into a box (examples/demo/settle.toml) and the run stops once they have
settled — the kinetic energy has fallen below 1 % of its largest value — rather than after the case's
fixed duration. Writes energy.csv (step, time, kinetic energy), a checkpoint and the settled balls as VTK.

    examples/python/custom_stop.py [OUT_DIR] [--small]

Full size: the case's 2,000 balls; --small: 300.
"""
import os

import numpy as np

import crushlab
from _common import out_dir, small

out = out_dir("custom_stop")
here = os.path.dirname(os.path.abspath(__file__))
case = crushlab.read_case(os.path.join(here, os.pardir, "demo", "settle.toml"))
if small():
    case = case.with_values({"packing.balls": 300})
sim = crushlab.Simulation(case)
sim.wall("platen").velocity_m_per_s = [0.0, 0.0, 0.0]  # keep the platen out of it: the balls settle alone
rows = []
largest = [0.0]


def settled(s):
    e = s.kinetic_energy_j()
    rows.append((s.step_count, s.time_s, e))
    largest[0] = max(largest[0], e)
    return s.step_count > 1000 and e < 0.01 * largest[0]


steps = sim.step(10_000_000, callback=settled, every=100)
np.savetxt(os.path.join(out, "energy.csv"), np.array(rows), delimiter=",", header="step,time_s,kinetic_energy_j", comments="")
sim.save_checkpoint(os.path.join(out, "settled.clc"))
sim.write_vtk(os.path.join(out, "settled.vtu"))
print("settled after %d steps (t = %.4f s): kinetic energy %.3g J, %.2f %% of its largest; highest ball at z = %.4f m"
      % (steps, sim.time_s, rows[-1][2], 100 * rows[-1][2] / largest[0], (sim.positions[:, 2] + sim.radii).max()))

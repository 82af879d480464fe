#!/usr/bin/python3
"""The ball-plane test scripted by hand: the top plate loads the sphere to a force level, backs off until
the force has fallen to a tenth of it, and does so again at a higher level, then loads it to failure (the
force falls below 70 % of its peak). Writes cycles.csv (step, displacement, force, phase) and cycles.png.

    examples/python/ball_plane_cycles.py [OUT_DIR] [--small]

Full size: the paper's quick 20 mm sphere (about 2,300 balls; minutes). --small: an 8 mm sphere (144 balls).
"""
import os

import numpy as np

import crushlab
from _common import out_dir, small

out = out_dir("ball_plane_cycles")
case = crushlab.paper_case("ball_plane", quick=True)
if small():
    case = case.with_values({"genesis.diameter_m": 0.008, "genesis.seed": 3})
diameter_m = 0.008 if small() else 0.02
sim = crushlab.Simulation(case, progress=True)
top = sim.wall("top")
down = top.velocity_m_per_s.copy()  # the test's closing speed, towards the sphere
# Cycle levels: fractions of a peak estimated from the paper's material (about 210 N for 8 mm, scaling with d^2).
peak_estimate_n = 210.0 * (diameter_m / 0.008) ** 2
levels_n = [0.3 * peak_estimate_n, 0.6 * peak_estimate_n]

rows = []  # step, displacement [m], force [N], phase (0, 1, ...: loading k; -1, -2: unloading; 9: to failure)
state = {"level": 0, "unloading": False, "peak": 0.0}


def control(s):
    force = top.normal_force_n
    travel = float(top.displacement_m @ top.normal)  # the plate's travel towards the sphere [m]
    phase = 9 if state["level"] >= len(levels_n) else (-(state["level"] + 1) if state["unloading"] else state["level"])
    rows.append((s.step_count, travel, force, phase))
    if phase == 9:
        state["peak"] = max(state["peak"], force)
        return state["peak"] > 0 and force < 0.7 * state["peak"] and s.joint_counts()["cracks_tension"] > 0
    level = levels_n[state["level"]]
    if not state["unloading"] and force >= level:
        top.velocity_m_per_s = -down  # back off
        state["unloading"] = True
    elif state["unloading"] and force <= 0.1 * level:
        top.velocity_m_per_s = down  # load again
        state["unloading"] = False
        state["level"] += 1
    return travel > 0.1 * diameter_m  # a safety stop


sim.step(50_000_000, callback=control, every=20)
data = np.array(rows)
np.savetxt(os.path.join(out, "cycles.csv"), data, delimiter=",", header="step,displacement_m,force_n,phase", comments="")
print("%d steps; peak %.1f N; %d tension and %d shear cracks; %s" % (
    sim.step_count, state["peak"], sim.joint_counts()["cracks_tension"], sim.joint_counts()["cracks_shear"],
    os.path.join(out, "cycles.csv")))

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(data[:, 1] * 1e3, data[:, 2], lw=1)
ax.set_xlabel("plate displacement [mm]")
ax.set_ylabel("force [N]")
ax.set_title("ball-plane: load-unload cycles, then failure")
fig.tight_layout()
fig.savefig(os.path.join(out, "cycles.png"), dpi=100)

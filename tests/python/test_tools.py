"""The analysis scripts in tools/ that read benchmark reports (docs/performance.md) and run directories, and the studies' case editing."""
import json
import math
import os
import subprocess
import sys

from conftest import SOURCE

KERNEL_SPLIT = os.path.join(SOURCE, "tools", "kernel_split.py")


def lab_window(path, warmup, steps, intact, broken, intact_ns, broken_ns, other_s):
    """A `crushlab bench --lab` report whose joint stage took intact·intact_ns + broken·broken_ns."""
    joints_s = (intact * intact_ns + broken * broken_ns) * 1e-9
    report = {"threads": 1, "steps": steps, "warmup_steps": warmup, "wall_s": joints_s + other_s,
              "ball_steps_per_second": 2247 * steps / (joints_s + other_s),
              "stages_s": {"joints": joints_s, "gather": other_s},
              "window": {"joint_steps": {"all": intact + broken, "intact_kernel": intact,
                                         "unbonded_kernel": broken, "reference": 0}}}
    with open(path, "w") as f:
        json.dump(report, f)
    return str(path)


def test_kernel_split_recovers_each_kernels_cost_per_joint_step(tmp_path):
    pre = lab_window(tmp_path / "pre.json", 0, 33000, 319_038_535, 1_867_111, 33.0, 270.0, 4.0)
    post = lab_window(tmp_path / "post.json", 33000, 40000, 246_913_899, 30_921_043, 33.0, 270.0, 6.0)
    r = subprocess.run([sys.executable, KERNEL_SPLIT, pre, post], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    first = r.stdout.splitlines()[0]
    assert "intact 33.0 ns" in first and "broken-element 270.0 ns" in first and "(8.2 x)" in first
    # The second window's broken-element kernel: 30,921,043 joint-steps at 270 ns = 8.35 s.
    assert "broken-element kernel 8.35 s" in r.stdout.splitlines()[2]


def test_kernel_split_refuses_two_windows_of_the_same_mix(tmp_path):
    a = lab_window(tmp_path / "a.json", 0, 1000, 900, 100, 30.0, 250.0, 1.0)
    b = lab_window(tmp_path / "b.json", 1000, 2000, 1800, 200, 30.0, 250.0, 1.0)
    r = subprocess.run([sys.executable, KERNEL_SPLIT, a, b], capture_output=True, text=True)
    assert r.returncode == 2 and "same kernel mix" in r.stderr
    r = subprocess.run([sys.executable, KERNEL_SPLIT, a], capture_output=True, text=True)
    assert r.returncode == 2 and "usage" in r.stderr


def test_fidelity_study_changes_adds_and_removes_a_cases_keys():
    sys.path.insert(0, os.path.join(SOURCE, "tools"))
    try:
        import fidelity_study
    finally:
        sys.path.pop(0)
    text = "[genesis]\nbulk_density_kg_per_m3 = 2650.0\nseed = 1\n\n[flat_joint]\nfriction = 0.577\n"
    # The grain-density variant: one key out of [genesis], another in; [flat_joint] untouched.
    changed = text
    for (table, key), value in fidelity_study.VARIANTS["grain_density_2650"].items():
        changed = fidelity_study.set_key(changed, table, key, value)
    genesis, flat_joint = changed.split("[flat_joint]")
    assert "bulk_density_kg_per_m3" not in genesis
    assert "grain_density_kg_per_m3 = 2650.0" in genesis and "seed = 1" in genesis
    assert flat_joint == "\nfriction = 0.577\n"
    assert "seed = 7" in fidelity_study.set_key(text, "genesis", "seed", "7")


def test_plate_contacts_counts_the_balls_each_plate_touches_and_the_force_they_carry(tmp_path):
    run = tmp_path / "run"
    (run / "snapshots").mkdir(parents=True)
    json.dump({"test": "ball_plane", "choices": {"platen_modulus_pa": 8e9}}, open(run / "summary.json", "w"))
    header = "id,x_m,y_m,z_m,radius_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,mass_kg\n"

    def write(name, rows):
        with open(run / "snapshots" / name, "w") as f:
            f.write(header + "".join("%d,%r,%r,%r,%r,0,0,0,1\n" % ((k + 1,) + b) for k, b in enumerate(rows)))

    r = 0.5e-3
    # Plates at z = ±10 mm; a ball on each plate, one 0.02 mm below the top, one in the middle.
    write("balls_initial.csv", [(0.0, 0.0, 0.01 - r, r), (1e-3, 0.0, 0.01 - r - 2e-5, r),
                                (0.0, 0.0, 0.0, r), (0.0, 0.0, -0.01 + r, r)])
    # The top plate has moved down 0.05 mm; the balls have not moved: overlaps 0.05 and 0.03 mm at the top,
    # none at the bottom (the bottom ball only touches).
    write("balls_force_100.0_n.csv", [(0.0, 0.0, 0.01 - r, r), (1e-3, 0.0, 0.01 - r - 2e-5, r),
                                      (0.0, 0.0, 0.0, r), (0.0, 0.0, -0.01 + r + 1e-6, r)])
    with open(run / "history.csv", "w") as f:
        f.write("step,displacement_m,force_n\n0,0,0\n10,4e-5,80\n20,5e-5,100.5\n")
    out = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "plate_contacts.py"), str(run)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    row = out.stdout.splitlines()[2].split("|")
    assert row[3].strip() == "0.050 mm" and row[4].strip() == "2 / 0"
    carried = math.pi * r * 8e9 * (5e-5 + 3e-5)  # 1005 N
    assert row[5].strip() == "%.0f N" % carried
    assert row[6].strip() == "1.00 mm" and row[7].strip() == "0.050 / 0.000 mm"
    assert row[8].strip() == "0.000 mm (0 %)"


SCALING_TABLE = os.path.join(SOURCE, "tools", "scaling_table.py")


def scaling_run(start, threads, wall_s, run_dir="", balls=35112, steps=2000):
    """A `crushlab bench --lab` report of a window of `steps` steps at `start` that took wall_s seconds, half of
    it in the joint kernels and a fifth in the gather, as bench/scaling.sh tags it."""
    return {"case": "examples/gypsum/ball_plane.toml", "kernel_isa": "v4", "balls": balls, "threads": threads,
            "steps": steps, "start_step": start, "from_run_dir": run_dir, "wall_s": wall_s,
            "ball_steps_per_second": balls * steps / wall_s,
            "peak_force_n": {"before_window": 100.0, "after_window": 120.0},
            "window": {"wall_s": wall_s, "joints_per_step": 163300.0, "cracks": 7, "deletions": 2,
                       "seconds": {"joints": 0.5 * wall_s, "gather": 0.2 * wall_s}}}


def test_scaling_table_gives_each_windows_speed_up_over_one_thread_beside_the_triads(tmp_path):
    runs = [scaling_run(0, 1, 40.0), scaling_run(0, 2, 25.0), scaling_run(0, 4, 16.0),
            scaling_run(500000, 1, 80.0, "runs/post"), scaling_run(500000, 2, 64.0, "runs/post")]
    with open(tmp_path / "runs.jsonl", "w") as f:
        f.write("".join(json.dumps(r) + "\n" for r in runs))
    triad = {"benchmarks": [{"name": "BM_StreamTriad/1/min_time:1.000/real_time", "bytes_per_second": 20e9},
                            {"name": "BM_StreamTriad/2/min_time:1.000/real_time", "bytes_per_second": 30e9},
                            {"name": "BM_BondedStepIntactKernel/1/real_time", "joint_steps_per_second": 1e7}]}
    with open(tmp_path / "triad.json", "w") as f:
        json.dump(triad, f)
    r = subprocess.run([sys.executable, SCALING_TABLE, str(tmp_path / "runs.jsonl"), str(tmp_path / "triad.json"),
                        str(tmp_path / "out")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "out.md").read_text()
    assert md == r.stdout
    rows = [line for line in md.splitlines() if line.startswith("| ") and line[2].isdigit()]
    # From the beginning: 40 s on 1 thread, 25 s on 2 (1.60 x, 80 %), 16 s on 4 (2.50 x, 62 %); the triad's
    # 30/20 GB/s beside 2 threads and nothing beside 4. After the peak: 80 s and 64 s (1.25 x, 62 %).
    assert rows[1] == "| 2 | 25.00 s | 2.81e+06 | 1.60 × | 80% | 50% | 20% | 30.0 GB/s | 1.50 × |"
    assert rows[2].startswith("| 4 | 16.00 s | 4.39e+06 | 2.50 × | 62% |") and rows[2].endswith("| — | — |")
    assert rows[4].startswith("| 2 | 64.00 s | 1.1e+06 | 1.25 × | 62% |")
    assert "**Window at step 500,000** (from the checkpoint of `runs/post`" in md
    saved = json.load(open(tmp_path / "out.json"))
    assert len(saved["runs"]) == 5 and saved["triad_bytes_per_second"] == {"1": 20e9, "2": 30e9}
    r = subprocess.run([sys.executable, SCALING_TABLE], capture_output=True, text=True)
    assert r.returncode != 0 and "Usage" in r.stderr


SPEED_STUDY = os.path.join(SOURCE, "tools", "speed_study.py")


def ucs_run(path, speed, seed, ucs_mpa, imbalance=0.005, steps=1000):
    """A finished UCS run directory: its summary and a two-row load curve up to ucs_mpa."""
    path.mkdir()
    json.dump({"test": "ucs", "closing_speed_m_per_s": speed, "specimen": {"seed": seed}, "ucs_pa": ucs_mpa * 1e6,
               "force_imbalance_to_peak": imbalance, "steps": steps, "wall_seconds": 1.0},
              open(path / "summary.json", "w"))
    with open(path / "history.csv", "w") as f:
        f.write("step,axial_strain,stress_pa\n0,0,0\n%d,0.008,%r\n" % (steps, ucs_mpa * 1e6))
    return str(path)


def test_speed_study_gives_the_checks_verdicts_and_extrapolates_the_halvings(tmp_path):
    # U(v) = 40 MPa + 80 MPa·s/m · v: each halving moves the UCS by half the one before (p = 1), and its
    # slow limit is 40 MPa. Seeds 1 and 2 at 0.1 m/s differ by 0.3 MPa; seed 2's force balance fails.
    runs = [ucs_run(tmp_path / "a", 0.1, 1, 48.0), ucs_run(tmp_path / "b", 0.1, 2, 48.3, imbalance=0.03),
            ucs_run(tmp_path / "c", 0.05, 1, 44.0, steps=2000), ucs_run(tmp_path / "d", 0.025, 1, 42.0, steps=4000)]
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs"] + runs + ["--plot", str(tmp_path / "c.png")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[2].startswith("| 0.1 | 48, 48.3 | 48.15 | 0.3 | 3.00 % | fails |")
    assert lines[3].startswith("| 0.05 | 44 | 44 | — | 0.50 % | passes |")
    # Paired on seed 1: −4 MPa against the 0.3 MPa range at 0.1 m/s; one seed at 0.05 m/s: no yardstick.
    assert "halving 0.1 -> 0.05 m/s moves seed 1 by -4 MPa (-8.33 %) against 0.3 MPa (13.3 ×): check (2) fails for 0.1 m/s" in lines
    assert any(l.startswith("halving 0.05 -> 0.025 m/s moves seed 1 by -2 MPa") and "no yardstick" in l for l in lines)
    assert "U = U0 + c·v^1.00): slow limit 40 MPa" in r.stdout
    png = open(tmp_path / "c.png", "rb").read()
    assert png[1:4] == b"PNG" and int.from_bytes(png[16:20], "big") == 770 and int.from_bytes(png[20:24], "big") == 495
    # With a 0.3 MPa yardstick the halvings of 0.0125 and 0.00625 m/s move it by 1 and 0.5 MPa, that of
    # 0.003125 by 0.25: 0.00625 m/s is the fastest to pass, and checking it takes a run there and one at
    # half of it: 4,000 · 4 · (1 + 2) steps.
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs"] + runs + ["--scatter", "0.3", "--out", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "check (2) fails for 0.05 m/s" in r.stdout
    assert "the fastest speed the series puts through check (2): 0.00625 m/s (its halving -0.25 MPa)" in r.stdout
    assert "about 4.8e+04 steps" in r.stdout
    study = json.load(open(tmp_path / "out" / "study.json"))
    assert abs(study["analysis"]["extrapolation"]["limit"] - 40e6) < 1e-3


def elastic_ucs_run(path, speed, seed, young_gpa, poisson, peak_mpa):
    """A UCS run whose spheres read a linear-elastic response, σ = E·ε_a and ε_r = ν·ε_a, sampled every
    3 MPa up to its peak and one sample after it: every secant of it is E and ν."""
    ucs_run(path, speed, seed, peak_mpa)
    with open(path / "history.csv", "w") as f:
        f.write("step,axial_strain,stress_pa,axial_strain_spheres,radial_strain\n")
        stresses = [3e6 * k for k in range(int(peak_mpa // 3) + 1)] + [peak_mpa * 1e6, 0.9 * peak_mpa * 1e6]
        for k, sigma in enumerate(stresses):
            ea = sigma / (young_gpa * 1e9) if k + 1 < len(stresses) else 2 * peak_mpa * 1e6 / (young_gpa * 1e9)
            f.write("%d,%r,%r,%r,%r\n" % (k, 1.01 * ea, sigma, ea, poisson * ea))
    return str(path)


def test_speed_study_reads_the_pre_peak_secants_by_speed(tmp_path):
    # Seeds 1 and 2 at 0.1 m/s (E 7.0 and 7.2 GPa, ν 0.20 and 0.22: means 7.1 GPa, 0.21) and seed 1 at
    # 0.05 m/s (6.39 GPa, ν 0.24): the halving moves E by 6.39/7.1 − 1 = −10 % and ν by +0.03. 20 MPa falls
    # between two samples (18 and 21 MPa): the crossing is interpolated, exactly so on a straight line.
    runs = [elastic_ucs_run(tmp_path / "a", 0.1, 1, 7.0, 0.20, 40.0), elastic_ucs_run(tmp_path / "b", 0.1, 2, 7.2, 0.22, 41.0),
            elastic_ucs_run(tmp_path / "c", 0.05, 1, 6.39, 0.24, 38.0)]
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs"] + runs + ["--secant-at", "20", "half", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert "| secant at | 0.1 m/s | 0.05 m/s | shift 0.1 → 0.05 |" in lines
    assert "| 20 MPa: E, ν | 7.1 GPa, 0.210 (seed 1, 2) | 6.39 GPa, 0.240 (seed 1) | -10.0 %, +0.030 |" in lines
    assert "| half the peak: E, ν | 7.1 GPa, 0.210 (seed 1, 2) | 6.39 GPa, 0.240 (seed 1) | -10.0 %, +0.030 |" in lines
    study = json.load(open(tmp_path / "o" / "study.json"))
    cell = study["analysis"]["secants"]["levels"][0]["cells"][1]
    assert abs(cell["young_modulus_pa"] - 6.39e9) < 1e-3 and abs(cell["poisson_ratio"] - 0.24) < 1e-12
    # Only the UCS has the spheres' strains; a stress must be a positive number.
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs"] + runs + ["--secant-at", "x"], capture_output=True, text=True)
    assert r.returncode == 2 and "'x' is neither a stress in MPa nor 'half'" in r.stderr


def test_speed_study_refuses_runs_it_cannot_read(tmp_path):
    (tmp_path / "empty").mkdir()
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs", str(tmp_path / "empty")], capture_output=True, text=True)
    assert r.returncode == 2 and "summary.json" in r.stderr and "empty" in r.stderr
    a = ucs_run(tmp_path / "a", 0.1, 1, 48.0)
    b = tmp_path / "b"
    b.mkdir()
    json.dump({"test": "brazilian", "closing_speed_m_per_s": 0.025, "tensile_strength_pa": 2e6,
               "force_imbalance_to_peak": 0.002}, open(b / "summary.json", "w"))
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs", a, str(b)], capture_output=True, text=True)
    assert r.returncode == 2 and "different tests" in r.stderr
    json.dump({"test": "ucs", "closing_speed_m_per_s": 0.1}, open(b / "summary.json", "w"))
    r = subprocess.run([sys.executable, SPEED_STUDY, "--runs", str(b)], capture_output=True, text=True)
    assert r.returncode == 2 and '"force_imbalance_to_peak" is missing' in r.stderr


def test_wall_layer_profiles_the_joints_and_the_packing_by_depth_below_the_side(tmp_path):
    run = tmp_path / "run"
    (run / "snapshots").mkdir(parents=True)
    r = 0.25e-3
    # A cylinder of radius 10 mm (a ring of balls whose surfaces touch it, centres 0.25 mm below the side),
    # 30 mm high (two balls on the axis at the ends, left out by the 5 mm end slices), and a core of balls
    # within 3 mm of the axis. Joints: the ring's balls in pairs (1 each), the core's in a cycle (2 each).
    ring = [(9.75e-3 * math.cos(2 * math.pi * k / 40), 9.75e-3 * math.sin(2 * math.pi * k / 40), -8e-3 + 16e-3 * k / 39, r)
            for k in range(40)]
    core = [(3e-3 * math.cos(2 * math.pi * k / 30), 3e-3 * math.sin(2 * math.pi * k / 30), -8e-3 + 16e-3 * k / 29, r)
            for k in range(30)]
    ends = [(0.0, 0.0, -15e-3 + r, r), (0.0, 0.0, 15e-3 - r, r)]
    balls = ring + core + ends
    with open(run / "snapshots" / "balls_initial.csv", "w") as f:
        f.write("id,x_m,y_m,z_m,radius_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,mass_kg\n")
        f.write("".join("%d,%r,%r,%r,%r,0,0,0,1\n" % ((k + 1,) + b) for k, b in enumerate(balls)))
    pairs = [(1 + 2 * k, 2 + 2 * k) for k in range(20)]
    pairs += [(41 + k, 41 + (k + 1) % 30) for k in range(30)]
    with open(run / "snapshots" / "joints_final.csv", "w") as f:
        f.write("ball1_id,ball2_id,bonded_elements,elements,active\n")
        f.write("".join("%d,%d,3,3,1\n" % (min(p), max(p)) for p in pairs))
    out = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "wall_layer.py"), "--bin", "0.5", "--core", "5",
                          str(run)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "%s: radius 10.00 mm, slice 20.0 mm high" % run
    first = lines[4].split("|")
    core_row = [l for l in lines if l.startswith("| core")][0].split("|")
    assert first[1].strip() == "0.00–0.50 mm" and first[2].strip() == "40" and first[3].strip() == "1.00"
    assert core_row[2].strip() == "30" and core_row[3].strip() == "2.00"
    height, ball = 20e-3, 4.0 / 3.0 * math.pi * r ** 3
    outer_annulus = math.pi * (10e-3 ** 2 - 9.5e-3 ** 2) * height
    core_volume = math.pi * 5e-3 ** 2 * height
    assert first[4].strip() == "%.3f" % (40 * ball / outer_annulus)
    ratio = (20 / outer_annulus) / (30 / core_volume)  # joints per volume: 20 in the ring, 30 in the core
    assert first[5].strip() == "%.3f" % ratio
    # The nine empty bins between count zero; the core's share counts 1.
    share_ring = (10e-3 ** 2 - 9.5e-3 ** 2) / 10e-3 ** 2
    share_core = 5e-3 ** 2 / 10e-3 ** 2
    layer = 1.0 - share_core
    short = 1.0 - (share_ring * ratio + share_core)
    assert out.stdout.rstrip().splitlines()[-1] == ("layer within 5.0 mm of the side: %.1f %% of the cross-section; bonded cross-section %.1f %% "
                         "below a core-packed one" % (100 * layer, 100 * short))


def test_wall_layer_shares_the_axial_load_across_mid_height_by_the_joints_depth():
    import importlib.util
    spec = importlib.util.spec_from_file_location("wall_layer", os.path.join(SOURCE, "tools", "wall_layer.py"))
    wall_layer = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(wall_layer)
    r = 0.3e-3
    positions = [(9.7e-3, 0.0, -r, r), (9.7e-3, 0.0, r, r),  # a joint 0.3 mm below the side, across z = 0
                 (0.0, 0.0, r, r), (0.0, 0.0, -r, r),        # one on the axis, its first ball the upper one
                 (0.0, 5e-3, r, r), (0.0, 5e-3, 3 * r, r)]   # one above the plane
    joints = [(0, 1, (0.0, 0.0, 100.0)), (2, 3, (0.0, 0.0, -300.0)), (4, 5, (0.0, 0.0, 50.0))]
    rows, total = wall_layer.load_profile(positions, joints, 10e-3, 0.0, 0.5e-3, 5e-3)
    assert math.isclose(total, 400.0)
    assert math.isclose(rows[0][2], (10.0 ** 2 - 9.5 ** 2) / 10.0 ** 2) and math.isclose(rows[0][3], 0.25)
    assert rows[-1][1] is None and math.isclose(rows[-1][2], 0.25) and math.isclose(rows[-1][3], 0.75)
    assert all(row[3] == 0.0 for row in rows[1:-1])

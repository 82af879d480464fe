#include "session/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "session/run_lab.hpp"
#include "session/run_profile.hpp"
#include "core/kernel_isa.hpp"
#include "core/parallel.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"
#include "core/error.hpp"
#include "io/specimen_file.hpp"

namespace crushlab {

namespace {

using Clock = std::chrono::steady_clock;


// The paper's balls: diameters uniform in [1.0, 1.6] mm, packed densely in a box.
constexpr double kDiameterMin = 1.0e-3, kDiameterMax = 1.6e-3;

// A plain "x y z r" packing [m], one ball a line ('#' starts a comment), in space order.
std::vector<BallSpec> read_xyzr(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot be opened");
    std::vector<BallSpec> balls;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream fields(line);
        BallSpec b;
        if (!(fields >> b.position_m.x)) continue;  // blank or comment line
        std::string rest;
        if (!(fields >> b.position_m.y >> b.position_m.z >> b.radius_m) || (fields >> rest) || !(b.radius_m > 0.0))
            throw InputError(path, number, "", "expected four numbers 'x y z r' in metres with r > 0");
        b.density_kg_per_m3 = 2650.0;
        balls.push_back(b);
    }
    if (balls.size() < 2) throw InputError(path, 0, "", "holds fewer than two balls");
    sort_spatially(balls);
    return balls;
}

// The balls of a bench: the packing file's, or a dense random packing of the paper's balls in a box.
std::vector<BallSpec> bench_balls(const BenchOptions& o, Vec3& box_lo, Vec3& box_hi) {
    if (!o.packing.empty()) {
        std::vector<BallSpec> balls = read_xyzr(o.packing);
        box_lo = {1e300, 1e300, 1e300};
        box_hi = -box_lo;
        for (const BallSpec& b : balls)
            for (int a = 0; a < 3; ++a) {
                box_lo[a] = std::min(box_lo[a], b.position_m[a] - b.radius_m);
                box_hi[a] = std::max(box_hi[a], b.position_m[a] + b.radius_m);
            }
        return balls;
    }
    double side = 0.0;
    std::vector<BallSpec> balls = dense_packing(o.balls, kDiameterMin, kDiameterMax, 0.37, o.seed, side);
    box_lo = {};
    box_hi = {side, side, side};
    if (o.tile <= 1) return balls;
    // A tiling of the one packing: copies side by side in a tile³ grid, in space order again. Balls of
    // neighbouring copies face each other across the box faces (never overlapping), so a bonded tiling is
    // one block of the same material with slightly fewer joints across the seams.
    std::vector<BallSpec> tiled;
    tiled.reserve(balls.size() * static_cast<std::size_t>(o.tile * o.tile * o.tile));
    for (int a = 0; a < o.tile; ++a)
        for (int b = 0; b < o.tile; ++b)
            for (int c = 0; c < o.tile; ++c)
                for (BallSpec ball : balls) {
                    ball.position_m += Vec3{a * side, b * side, c * side};
                    tiled.push_back(ball);
                }
    sort_spatially(tiled);  // and new ids
    box_hi = {o.tile * side, o.tile * side, o.tile * side};
    return tiled;
}

// Writes the balls as "x y z r" lines [m] with every digit a double holds (read back bit for bit).
void write_xyzr(const std::string& path, const std::vector<BallSpec>& balls) {
    std::ofstream out(path);
    if (!out) throw InputError(path, 0, "--write-packing", "cannot be written");
    out << "# x y z r [m], " << balls.size() << " balls (crushlab bench)\n";
    char line[160];
    for (const BallSpec& b : balls) {
        std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g\n", b.position_m.x, b.position_m.y, b.position_m.z,
                      b.radius_m);
        out << line;
    }
    if (!out) throw InputError(path, 0, "--write-packing", "could not be written in full");
}

// bench_balls, and the packing written out when asked.
std::vector<BallSpec> bench_balls_written(const BenchOptions& o, Vec3& box_lo, Vec3& box_hi) {
    std::vector<BallSpec> balls = bench_balls(o, box_lo, box_hi);
    if (!o.write_packing.empty()) write_xyzr(o.write_packing, balls);
    return balls;
}

Simulation linear_bench(const BenchOptions& o) {
    Vec3 lo, hi;
    std::vector<BallSpec> packing = bench_balls_written(o, lo, hi);
    SimulationSettings settings;
    settings.linear = {5e9, 2.5, 0.5};  // k_n ≈ 5e6 N/m for a mean pair, as the LAMMPS reference deck
    settings.damping = 0.7;  // local damping as in every run (the reference deck damps its contacts viscously)
    settings.skin_m = 0.1e-3;
    for (BallSpec& b : packing) b.radius_m *= 1.005;  // compressed slightly so that it carries load, as the reference
    if (o.frozen_shell_m > 0.0) {
        // The reference deck's set-up: no walls; the balls whose centres lie within the shell of the packing's
        // bounding cylinder (axis z through the centre of its x–y extent; lateral surface, top and bottom)
        // take part in every contact but do not move, and hold the compressed interior in.
        settings.skin_m = 0.2e-3;
        const double cx = 0.5 * (lo.x + hi.x), cy = 0.5 * (lo.y + hi.y);
        double r_cyl = 0.0, z_lo = 1e300, z_hi = -1e300;
        for (const BallSpec& b : packing) {
            r_cyl = std::max(r_cyl, std::hypot(b.position_m.x - cx, b.position_m.y - cy) + b.radius_m);
            z_lo = std::min(z_lo, b.position_m.z - b.radius_m);
            z_hi = std::max(z_hi, b.position_m.z + b.radius_m);
        }
        const double s = o.frozen_shell_m;
        for (BallSpec& b : packing) {
            const bool inner = std::hypot(b.position_m.x - cx, b.position_m.y - cy) < r_cyl - s &&
                               b.position_m.z > z_lo + s && b.position_m.z < z_hi - s;
            if (!inner) b.fixed = kFixVelocityX | kFixVelocityY | kFixVelocityZ | kFixSpinX | kFixSpinY | kFixSpinZ;
        }
    }
    Simulation sim(settings);
    for (const BallSpec& b : packing) sim.balls().add(b);
    if (o.frozen_shell_m <= 0.0)
        for (const Wall& w : box_walls(lo, hi)) sim.add_wall(w);
    return sim;
}

// A bonded specimen (the file's, or the paper's gypsum bonded on a dense packing with g_i = 0.2 mm) under
// a uniform axial compression at 0.5 /s given as the balls' initial velocities, like the Yade reference:
// every joint works, none breaks, no walls.
Simulation bonded_bench(const BenchOptions& o) {
    std::vector<BallSpec> balls;
    FlatJointParams material;
    JointTable joints;
    if (!o.specimen.empty()) {
        Specimen s = read_specimen(o.specimen);
        balls = std::move(s.balls);
        material = s.material;
        joints = std::move(s.joints);
    } else {
        Vec3 lo, hi;
        balls = bench_balls_written(o, lo, hi);
        material.effective_modulus_pa = 8.0e9;  // the paper's Table 3 gypsum
        material.stiffness_ratio = 3.0;
        material.friction = 0.577;
        material.bond_friction_angle_deg = 30.0;
        material.installation_gap_m = o.installation_gap_m;
    }
    material.bond_tensile_strength_pa = material.bond_cohesion_pa = 1e12;  // elastic: nothing breaks
    for (std::size_t k = 0; k < joints.size(); ++k) joints.tensile_strength_pa[k] = joints.cohesion_pa[k] = 1e12;
    SimulationSettings settings;
    settings.linear = {material.effective_modulus_pa, material.stiffness_ratio, material.friction};
    settings.damping = 0.7;
    Simulation sim(settings);
    double z_lo = 1e300, z_hi = -1e300;
    for (const BallSpec& b : balls) z_lo = std::min(z_lo, b.position_m.z), z_hi = std::max(z_hi, b.position_m.z);
    const double z_mid = 0.5 * (z_lo + z_hi);
    for (BallSpec b : balls) {
        b.velocity_m_per_s = {0.0, 0.0, -0.5 * (b.position_m.z - z_mid)};
        sim.balls().add(b);
    }
    if (o.specimen.empty()) sim.install_flat_joints(material);
    else sim.adopt_flat_joints(std::move(joints), material);
    return sim;
}

}  // namespace

namespace {

/// The window [warm-up, warm-up + steps) of a lab case's run: what a lab run costs where joints break.
nlohmann::json run_lab_bench(const BenchOptions& o) {
    const LabCase c = load_lab_case(o.lab_case);
    const auto setup_start = Clock::now();
    LabRig rig(c, o.cache_dir, false);
    Simulation& sim = rig.sim;
    // A window of a long run (a full-size one after its peak) starts from that run's checkpoint, which holds
    // the state an uninterrupted warm-up would reach, to the bit.
    if (!o.from_run.empty()) restore_lab_checkpoint(c, o.from_run, rig);
    for (std::uint64_t s = 0; s < o.warmup_steps && !rig.test.done(); ++s) rig.test.step(sim);
    const double setup_s = std::chrono::duration<double>(Clock::now() - setup_start).count();
    const double peak_before = rig.test.peak_force_n();
    const std::uint64_t start_step = sim.step_count();
    const RunProfile before = engine_totals(sim);
    std::uint64_t joint_steps = 0, steps = 0;
    std::uint64_t active = 0;
    for (std::uint8_t a : sim.joints().active) active += a;
    const auto start = Clock::now();
    for (; steps < o.steps && !rig.test.done(); ++steps) {
        joint_steps += active - (sim.joint_counts().deleted - before.deletions);
        rig.test.step(sim);
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (steps < o.steps)
        throw InputError(o.lab_case, 0, "--steps", "the test ended at step " + std::to_string(sim.step_count()) +
                                                       ", inside the window: give fewer warm-up or timed steps");
    RunProfile window = engine_totals(sim) - before;
    window.wall_s = wall_s;
    window.ball_steps = steps * sim.balls().size();
    window.joint_steps = joint_steps;
    window.control_s = wall_s - window.engine.total();  // the test's own work, whatever the stages leave
    nlohmann::json j;
    j["model"] = "lab";
    j["case"] = o.lab_case;
    j["test"] = lab_test_name(c.test.kind);
    j["kernel_isa"] = isa_name(simd_kernel_isa());
    j["balls"] = sim.balls().size();
    j["joints"] = sim.joints().size();
    j["warmup_steps"] = o.warmup_steps;
    if (!o.from_run.empty()) j["from_run"] = o.from_run;
    j["start_step"] = start_step;
    j["steps"] = steps;
    j["threads"] = thread_count();
    j["wall_s"] = wall_s;
    j["setup_s"] = setup_s;
    j["ball_steps_per_second"] = static_cast<double>(window.ball_steps) / wall_s;
    j["joint_steps_per_second"] = static_cast<double>(joint_steps) / wall_s;
    j["joints_per_ball"] = static_cast<double>(joint_steps) / static_cast<double>(window.ball_steps);
    j["time_step_s"] = sim.time_step_s();
    j["stages_s"] = stage_times_json(window.engine);
    j["stages_s"]["test_control"] = window.control_s;
    j["window"] = profile_json(window);
    j["peak_force_n"] = {{"before_window", peak_before}, {"after_window", rig.test.peak_force_n()}};
    j["bytes_per_ball"] = static_cast<double>(sim.memory_bytes()) / static_cast<double>(sim.balls().size());
    return j;
}

}  // namespace

nlohmann::json run_bench(const BenchOptions& o) {
    set_thread_count(o.threads);
    const KernelIsa widest = simd_kernel_isa();
    if (!o.kernel_isa.empty()) {
        const KernelIsa isa = o.kernel_isa == "v4" ? KernelIsa::X86_64_V4
                              : o.kernel_isa == "v3" ? KernelIsa::X86_64_V3 : KernelIsa::Base;
        if (!set_simd_kernel_isa(isa))
            throw InputError(o.kernel_isa, 0, "--kernel-isa", "this CPU or build has no such kernel instance (base always runs)");
    }
    if (!o.lab_case.empty()) {
        nlohmann::json j = run_lab_bench(o);
        set_simd_kernel_isa(widest);
        return j;
    }
    const auto setup_start = Clock::now();
    Simulation sim = o.model == "flat_joint" ? bonded_bench(o) : linear_bench(o);
    sim.run(50);  // warm-up: contacts formed, caches warm
    const double setup_s = std::chrono::duration<double>(Clock::now() - setup_start).count();

    const StageTimes before = sim.stage_times();
    const auto start = Clock::now();
    std::uint64_t contact_steps = 0;
    for (std::uint64_t s = 0; s < o.steps; ++s) {
        sim.step();
        contact_steps += sim.touching_contacts();
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();

    std::size_t ball_pairs = 0;
    for (std::uint8_t t : sim.ball_contacts().touching) ball_pairs += t;
    const double n = static_cast<double>(sim.balls().size());
    nlohmann::json j;
    j["model"] = o.model;
    j["kernel_isa"] = isa_name(simd_kernel_isa());
    set_simd_kernel_isa(widest);
    j["balls"] = sim.balls().size();
    j["steps"] = o.steps;
    j["threads"] = thread_count();
    j["seed"] = o.seed;
    j["wall_s"] = wall_s;
    j["setup_s"] = setup_s;
    j["ball_steps_per_second"] = n * static_cast<double>(o.steps) / wall_s;
    j["contact_steps_per_second"] = static_cast<double>(contact_steps) / wall_s;
    j["contacts_per_ball"] = static_cast<double>(ball_pairs) / n;
    j["coordination"] = 2.0 * static_cast<double>(ball_pairs) / n;
    j["candidate_pairs_per_ball"] = static_cast<double>(sim.ball_contacts().size()) / n;
    std::size_t active_joints = 0;
    for (std::uint8_t a : sim.joints().active) active_joints += a;
    j["joints_per_ball"] = static_cast<double>(active_joints) / n;
    j["joint_steps_per_second"] = static_cast<double>(active_joints) * static_cast<double>(o.steps) / wall_s;
    if (!o.specimen.empty()) j["specimen"] = o.specimen;
    if (o.frozen_shell_m > 0.0) {
        std::size_t frozen = 0;
        for (std::uint8_t f : sim.balls().fixed) frozen += f != 0;
        j["frozen_shell_m"] = o.frozen_shell_m;
        j["frozen_balls"] = frozen;
    }
    if (!o.packing.empty()) j["packing"] = o.packing;
    if (o.model == "flat_joint" && o.specimen.empty()) j["installation_gap_m"] = o.installation_gap_m;
    j["bytes_per_ball"] = static_cast<double>(sim.memory_bytes()) / n;
    j["time_step_s"] = sim.time_step_s();
    j["neighbour_rebuilds"] = sim.neighbour_rebuilds();
    j["stages_s"] = stage_times_json(sim.stage_times() - before);
    return j;
}

}  // namespace crushlab

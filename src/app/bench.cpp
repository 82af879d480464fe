#include "app/bench.hpp"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/parallel.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"

namespace crushlab {

nlohmann::json run_bench(const BenchOptions& o) {
    using Clock = std::chrono::steady_clock;
    set_thread_count(o.threads);
    const auto setup_start = Clock::now();
    // The paper's balls: diameters uniform in [1.0, 1.6] mm, packed densely in a box.
    const double d_min = 1.0e-3, d_max = 1.6e-3;
    double side = 0.0;
    std::vector<BallSpec> packing = dense_packing(o.balls, d_min, d_max, 0.37, o.seed, side);

    SimulationSettings settings;
    settings.linear = {5e9, 2.5, 0.5};  // k_n ≈ 5e6 N/m for a mean pair, as the LAMMPS reference deck
    settings.damping = 0.0;
    settings.skin_m = 0.1e-3;
    Simulation sim(settings);
    for (BallSpec b : packing) {
        b.radius_m *= 1.005;  // compress the packing slightly so that it carries load, as the reference
        sim.balls().add(b);
    }
    for (const Wall& w : box_walls({}, {side, side, side})) sim.add_wall(w);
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
    const StageTimes after = sim.stage_times();

    std::size_t ball_pairs = 0;
    for (std::uint8_t t : sim.ball_contacts().touching) ball_pairs += t;
    const double n = static_cast<double>(sim.balls().size());
    nlohmann::json j;
    j["model"] = o.model;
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
    j["joints_per_ball"] = 0.0;
    j["bytes_per_ball"] = static_cast<double>(sim.memory_bytes()) / n;
    j["time_step_s"] = sim.time_step_s();
    j["neighbour_rebuilds"] = sim.neighbour_rebuilds();
    j["stages_s"] = {{"neighbours", after.neighbours - before.neighbours},
                     {"contact_forces", after.contacts - before.contacts},
                     {"walls", after.walls - before.walls},
                     {"gather", after.gather - before.gather},
                     {"integrate", after.integrate - before.integrate},
                     {"observers", 0.0}};
    return j;
}

}  // namespace crushlab

// Google Benchmark micro-benchmarks (bench/run.sh runs them; docs/performance.md): the memory bandwidth
// of this machine (a STREAM triad, the roofline's bandwidth) and the bonded step with the intact-joint
// kernel against the reference joint path on the same bonded packing; the closed-part integral of a
// broken element whose hinge line crosses it (the costly case of a cracked specimen's joints); and the
// contact table's update in a step that deletes joints, against rebuilding the same table.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/parallel.hpp"
#include "contact/flat_joint_geometry.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "model/contact_table.hpp"
#include "genesis/random_packing.hpp"

namespace {

using namespace crushlab;

// a[i] = b[i] + s·c[i] over arrays far larger than the caches; 24 bytes move per element (the write
// allocation not counted, as STREAM does).
void BM_StreamTriad(benchmark::State& state) {
    const std::size_t n = std::size_t{1} << 25;  // 32 Mi doubles, 256 MiB per array
    const int threads = static_cast<int>(state.range(0));
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * n * 3 * sizeof(double)));
    state.counters["threads"] = threads;
}
// Thread counts 1, 2, 4, ... up to this machine's cores, and the core count itself (bench/scaling.sh).
void triad_thread_counts(benchmark::internal::Benchmark* b) {
    const int cores = omp_get_num_procs();
    b->Arg(1);
    for (int t = 2; t < cores; t *= 2) b->Arg(t);
    b->Arg(std::max(cores, 2));
}
BENCHMARK(BM_StreamTriad)->Apply(triad_thread_counts)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// The paper's gypsum bonded on a dense random packing of 8,000 balls (g_i = 0.2 mm, about 4.5 joints
// per ball), nothing breaking, under random velocities and spins.
Simulation bonded(bool reference) {
    double side = 0.0;
    SimulationSettings s;
    s.damping = 0.7;
    s.reference_joint_kernel = reference;
    s.linear = {8e9, 3.0, 0.577};
    Simulation sim(s);
    Rng rng(3);
    for (BallSpec b : dense_packing(8000, 1.0e-3, 1.6e-3, 0.37, 1, side)) {
        b.velocity_m_per_s = {rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)};
        b.spin_rad_per_s = {rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)};
        sim.balls().add(b);
    }
    FlatJointParams p;
    p.effective_modulus_pa = 8e9;
    p.stiffness_ratio = 3.0;
    p.friction = 0.577;
    p.bond_tensile_strength_pa = p.bond_cohesion_pa = 1e12;
    p.bond_friction_angle_deg = 30;
    p.installation_gap_m = 0.2e-3;
    sim.install_flat_joints(p);
    sim.run(20);
    return sim;
}

void joint_step(benchmark::State& state, bool reference) {
    set_thread_count(static_cast<int>(state.range(0)));
    Simulation sim = bonded(reference);
    for (auto _ : state) sim.step();
    state.counters["joint_steps_per_second"] = benchmark::Counter(
        static_cast<double>(sim.joints().size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["ball_steps_per_second"] = benchmark::Counter(
        static_cast<double>(sim.balls().size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_BondedStepIntactKernel(benchmark::State& state) { joint_step(state, false); }
void BM_BondedStepReferenceKernel(benchmark::State& state) { joint_step(state, true); }
BENCHMARK(BM_BondedStepIntactKernel)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BondedStepReferenceKernel)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// closed_gap_integral on the paper's layout (1 ring, 3 sectors, unit radius) for gaps whose zero line
// crosses the disk (|g_s| < |∇g|), in every direction: the partly closed elements of a broken joint.
void BM_ClosedGapIntegralPartlyClosed(benchmark::State& state) {
    const std::vector<FlatJointElement> elements = flat_joint_elements(1.0, 1, 3);
    struct Case {
        double g_s, a, c;
    };
    std::vector<Case> cases(4096);
    Rng rng(3);
    for (Case& k : cases) {
        const double b = 1e-4, phi = rng.uniform(-3.14159, 3.14159);
        k = {b * rng.uniform(-0.95, 0.95), b * std::cos(phi), b * std::sin(phi)};
    }
    // As a joint's element loop does it: the hinge once for the ring, then each element.
    double sum = 0.0;
    for (auto _ : state)
        for (const Case& k : cases) {
            const GapHinge h = gap_hinge(k.g_s, k.a, k.c, elements[0].r_in_m, elements[0].r_out_m);
            for (const FlatJointElement& e : elements) sum += closed_gap_integral(h, e).gap_area_m3;
        }
    benchmark::DoNotOptimize(sum);
    state.counters["elements_per_second"] = benchmark::Counter(
        static_cast<double>(cases.size() * elements.size()) * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedGapIntegralPartlyClosed)->Unit(benchmark::kMicrosecond);

// A step that deletes four joints on the full-size cylinder's scale (105,456 balls on a lattice, 2 linear
// contacts per ball): Arg 0 the update such a step makes (BallContacts::insert and Adjacency::insert),
// Arg 1 a rebuild of the same table and adjacency (the order of work of the copy and rebuild it replaced).
void BM_DeletionContactUpdate(benchmark::State& state) {
    const std::uint32_t side = 48, balls = side * side * 46;
    std::vector<std::uint64_t> ids(balls);
    for (std::uint32_t i = 0; i < balls; ++i) ids[i] = i;
    std::vector<BallPair> pairs, freed;
    for (std::uint32_t i = 0; i + side < balls; ++i) {
        pairs.emplace_back(i, i + side);  // two lattice neighbours each; the third (i, i + 1) is freed now and then
        if (i + side * side < balls) pairs.emplace_back(i, i + side * side);
        if (i % 26347 == 1) freed.emplace_back(i, i + 1);
    }
    std::sort(pairs.begin(), pairs.end());
    BallContacts table;
    table.rebuild(pairs, ids);
    Adjacency adjacency;
    adjacency.build(table, balls);
    std::vector<BallPair> all = pairs;
    all.insert(all.end(), freed.begin(), freed.end());
    std::sort(all.begin(), all.end());
    const bool rebuild = state.range(0) == 1;
    // The copies keep their storage from one iteration to the next, as the engine's table does.
    BallContacts c;
    Adjacency a;
    for (auto _ : state) {
        state.PauseTiming();
        c = table;
        a = adjacency;
        state.ResumeTiming();
        if (rebuild) {
            c.rebuild(all, ids);
            a.build(c, balls);
        } else {
            a.insert(c, c.insert(freed, ids), balls);
        }
        benchmark::DoNotOptimize(a.entries.data());
    }
    state.counters["contacts"] = static_cast<double>(table.size());
}
BENCHMARK(BM_DeletionContactUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

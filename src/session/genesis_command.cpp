#include "session/genesis_command.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "session/checkpoint.hpp"
#include "session/progress.hpp"
#include "core/parallel.hpp"
#include "core/error.hpp"
#include "io/genesis_case.hpp"
#include "io/lab_case.hpp"
#include "io/specimen_cache.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_file.hpp"

namespace crushlab {
namespace {

void print_report(const Specimen& s) {
    const GenesisReport& r = s.report;
    auto list = [](const std::vector<double>& values) {
        std::string out;
        char buf[32];
        for (double p : values) {
            std::snprintf(buf, sizeof buf, out.empty() ? "%.3f" : " %.3f", p);
            out.append(buf);
        }
        return out;
    };
    const std::string shells = list(r.shell_porosity), layers = list(r.layer_porosity);
    std::fprintf(stderr,
                 "specimen: %zu balls, porosity %.4f (interior %.4f), L/d %.2f (median d %.4g m)\n"
                 "  coordination %.2f, bond coordination %.2f, bonded elements per ball %.2f\n"
                 "  %s %zu (bonded %zu, gapped %zu, slit %zu); ball density %.1f kg/m3\n"
                 "  packing pressure %.5g Pa (radius factor %.6f), residual pressure %.3g Pa\n"
                 "  interior porosity by shell [%s], by layer [%s]; fabric anisotropy %.4f\n"
                 "  balls with < 3 contacts %zu, outside the vessel %zu; kinetic energy %.3g J, unbalanced ratio %.2e\n"
                 "  seed %llu, %llu steps, %s\n",
                 r.balls, r.porosity, r.interior_porosity, r.l_over_d, r.median_diameter_m, r.coordination,
                 r.bond_coordination, r.bonded_elements_per_ball, s.model == BondedModel::FlatJoint ? "joints" : "parallel bonds",
                 r.joints, r.joints_bonded, r.joints_gapped,
                 r.joints_slit, r.ball_density_kg_per_m3, r.packing_pressure_pa, r.radius_scale,
                 r.residual_pressure_pa, shells.c_str(), layers.c_str(), r.fabric_anisotropy, r.floaters, r.escaped,
                 r.kinetic_energy_j, r.unbalanced_ratio, static_cast<unsigned long long>(r.seed),
                 static_cast<unsigned long long>(r.steps), format_duration(r.wall_time_s).c_str());
}

}  // namespace

void set_genesis_seed(GenesisSpec& spec, std::uint64_t seed) {
    spec.seed = seed;
    spec.flat_joint.seed = seed;
}

std::string genesis_checkpoint_beside(const std::string& specimen_path) {
    std::filesystem::path p(specimen_path);
    p.replace_extension(".genesis.clc");
    return p.string();
}

int genesis_command(const GenesisOptions& o) {
    // A lab-test case builds the specimen of its [genesis] (what `calibrate --executor slurm` submits).
    const std::string text = read_file(o.case_path);
    GenesisSpec spec;
    if (is_lab_case_text(text)) {
        const LabCase lc = parse_lab_case(text, o.case_path);  // InputError before any work
        if (!lc.genesis) throw InputError(o.case_path, 0, "test.specimen_file", "names a specimen: this case has no [genesis] to build");
        spec = *lc.genesis;
    } else {
        spec = parse_genesis_case(text, o.case_path);
    }
    if (o.seed) set_genesis_seed(spec, *o.seed);
    set_thread_count(o.threads);
    std::fprintf(stderr, "crushlab genesis %s: seed %llu, %d threads\n", o.case_path.c_str(),
                 static_cast<unsigned long long>(spec.seed), thread_count());
    const auto start = std::chrono::steady_clock::now();
    const GenesisProgress say = [&](const std::string& stage, const std::string& detail) {
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "  [%s] %-8s %s\n", format_duration(t).c_str(), stage.c_str(), detail.c_str());
    };
    bool from_cache = false;
    SignalGuard signals;
    GenesisCheckpoints checkpoints;
    checkpoints.stop = [&](std::uint64_t step) {
        return SignalGuard::pending() != 0 || (o.stop_at_step > 0 && step >= o.stop_at_step);
    };
    checkpoints.every_s = o.checkpoint_every_s;
    Specimen s;
    try {
        if (o.cache_dir.empty()) {
            s = build_specimen_file(spec, o.out_path, genesis_checkpoint_beside(o.out_path), say, checkpoints);
        } else {
            s = obtain_specimen(spec, o.cache_dir, say, from_cache, checkpoints);
            const std::filesystem::path out(o.out_path);
            if (out.has_parent_path()) make_run_directory(out.parent_path().string());
            write_specimen(o.out_path, s);
        }
    } catch (const GenesisInterrupted& e) {
        const int sig = SignalGuard::pending();
        std::fprintf(stderr, "\ncrushlab: %s (%s). The same command continues it:\n  crushlab genesis %s --out %s%s%s\n",
                     e.what(), sig == 0 ? "--stop-at-step" : sig == SIGINT ? "SIGINT" : "SIGTERM", o.case_path.c_str(),
                     o.out_path.c_str(), o.cache_dir.empty() ? "" : " --cache ", o.cache_dir.c_str());
        return sig == 0 ? 0 : 128 + sig;
    }
    if (from_cache) std::fprintf(stderr, "  from the specimen cache: %s\n", cached_specimen_path(spec, o.cache_dir).c_str());
    std::filesystem::path report(o.out_path);
    report.replace_extension(".genesis.json");
    write_file_atomic(report.string(), report_json(s).dump(2) + "\n");
    print_report(s);
    std::fprintf(stderr, "wrote %s and %s\n", o.out_path.c_str(), report.string().c_str());
    return 0;
}

void info_command(const std::string& path, bool json) {
    std::uint32_t version = 0;
    const Specimen s = read_specimen(path, &version);
    if (json) {
        std::cout << report_json(s).dump(2) << std::endl;
        return;
    }
    std::fprintf(stderr, "%s: crushlab specimen, format version %u, checksum verified\n", path.c_str(), version);
    print_report(s);
}

}  // namespace crushlab

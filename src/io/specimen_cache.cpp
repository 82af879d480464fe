#include "io/specimen_cache.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "core/binary_archive.hpp"
#include "core/error.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_file.hpp"

namespace crushlab {
namespace {

void put(std::string& out, const char* name, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s=%.17g\n", name, v);
    out += buf;
}

}  // namespace

std::string genesis_inputs_text(const GenesisSpec& s) {
    std::string t = "crushlab-genesis-inputs 1\n";  // bump when genesis itself changes what it builds
    put(t, "vessel.shape", static_cast<double>(static_cast<int>(s.vessel.shape)));
    for (int k = 0; k < 3; ++k) put(t, "vessel.box", s.vessel.box_size_m[k]);
    put(t, "vessel.diameter", s.vessel.diameter_m);
    put(t, "vessel.height", s.vessel.height_m);
    if (s.vessel.facets > 0) {  // (a round vessel's key stays as it was)
        put(t, "vessel.facets", s.vessel.facets);
        put(t, "vessel.facet_rotation", s.vessel.facet_rotation_deg);
    }
    if (s.vessel.carved) put(t, "vessel.carved", 1.0);  // (a vessel-packed key stays as it was)
    put(t, "d_min", s.ball_diameter_min_m);
    put(t, "d_max", s.ball_diameter_max_m);
    put(t, "bulk_density", s.bulk_density_kg_per_m3);
    if (s.grain_density_kg_per_m3 > 0.0) put(t, "grain_density", s.grain_density_kg_per_m3);  // (a bulk key stays as it was)
    put(t, "cloud_porosity", s.cloud_porosity);
    put(t, "material_pressure", s.material_pressure_pa);
    put(t, "pressure_tolerance", s.pressure_tolerance);
    put(t, "equilibrium_ratio", s.equilibrium_ratio);
    put(t, "seed", static_cast<double>(s.seed));
    const FlatJointParams& p = s.flat_joint;
    for (const auto& [name, v] : {std::pair<const char*, double>{"E*", p.effective_modulus_pa},
                                  {"kappa*", p.stiffness_ratio}, {"mu", p.friction},
                                  {"sigma_c", p.bond_tensile_strength_pa}, {"c", p.bond_cohesion_pa},
                                  {"phi", p.bond_friction_angle_deg}, {"sigma_c_std", p.bond_tensile_strength_std_pa},
                                  {"c_std", p.bond_cohesion_std_pa}, {"lambda", p.radius_multiplier},
                                  {"rings", static_cast<double>(p.rings)}, {"sectors", static_cast<double>(p.sectors)},
                                  {"g_i", p.installation_gap_m}, {"phi_B", p.bonded_fraction}, {"phi_G", p.gapped_fraction},
                                  {"gap_mean", p.gap_mean_m}, {"gap_std", p.gap_std_m}, {"deletion_gap", p.deletion_gap_m},
                                  {"fj_seed", static_cast<double>(p.seed)}})
        put(t, name, v);
    if (s.model == BondedModel::ParallelBond) {  // (a flat-joint key stays as it was before this model)
        const ParallelBondSetup& b = s.parallel_bond;
        const ParallelBondParams& l = b.law;
        for (const auto& [name, v] : {std::pair<const char*, double>{"model", 1.0}, {"pb.E*", l.effective_modulus_pa},
                                      {"pb.kappa*", l.stiffness_ratio}, {"pb.mu", l.friction}, {"pb.Ebar*", l.bond_effective_modulus_pa},
                                      {"pb.kappabar*", l.bond_stiffness_ratio}, {"pb.sigma_c", l.bond_tensile_strength_pa},
                                      {"pb.sigma_c_std", l.bond_tensile_strength_std_pa}, {"pb.c", l.bond_cohesion_pa},
                                      {"pb.c_std", l.bond_cohesion_std_pa}, {"pb.phi", l.bond_friction_angle_deg},
                                      {"pb.lambda", l.radius_multiplier}, {"pb.beta", l.moment_contribution},
                                      {"pb.g_i", b.installation_gap_m}, {"pb.seed", static_cast<double>(b.seed)}})
            put(t, name, v);
    }
    put(t, "imported", static_cast<double>(s.imported.size()));
    for (const auto& b : s.imported)
        for (double v : b) put(t, "b", v);
    return t;
}

std::string genesis_key(const GenesisSpec& spec) {
    const std::string text = genesis_inputs_text(spec);
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(text.data(), text.size())));
    return buf;
}

std::string cache_directory(const std::string& override_dir) {
    if (!override_dir.empty()) return override_dir;
    if (const char* c = std::getenv("CRUSHLAB_CACHE"); c && *c) return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (std::filesystem::path(x) / "crushlab").string();
    if (const char* h = std::getenv("HOME"); h && *h) return (std::filesystem::path(h) / ".cache" / "crushlab").string();
    return ".crushlab-cache";
}

std::string cached_specimen_path(const GenesisSpec& spec, const std::string& override_dir) {
    return (std::filesystem::path(cache_directory(override_dir)) / "specimens" / (genesis_key(spec) + ".clb")).string();
}

std::string genesis_checkpoint_path(const GenesisSpec& spec, const std::string& override_dir) {
    return (std::filesystem::path(cache_directory(override_dir)) / "specimens" / (genesis_key(spec) + ".genesis.clc")).string();
}

namespace {

constexpr char kGenesisMagic[8] = {'C', 'R', 'U', 'S', 'H', 'G', 'E', 'N'};
constexpr std::uint32_t kGenesisCheckpointVersion = 1;

std::uint64_t inputs_hash(const GenesisSpec& spec) {
    const std::string text = genesis_inputs_text(spec);
    return fnv1a(text.data(), text.size());
}

}  // namespace

Specimen build_specimen_file(const GenesisSpec& spec, const std::string& specimen_path, const std::string& checkpoint_path,
                             const GenesisProgress& progress, const GenesisCheckpoints& c) {
    namespace fs = std::filesystem;
    const std::uint64_t hash = inputs_hash(spec);
    auto say = [&](const std::string& stage, const std::string& detail) {
        if (progress) progress(stage, detail);
    };
    GenesisControl control;
    control.stop = c.stop;
    control.checkpoint_every_s = c.every_s;
    std::uint64_t saved_at = 0;
    control.save = [&](const BinaryWriter& state, std::uint64_t step) {
        BinaryWriter w;
        w.put(hash);
        w.bytes += state.bytes;
        if (fs::path(checkpoint_path).has_parent_path()) make_run_directory(fs::path(checkpoint_path).parent_path().string());
        write_file_atomic(checkpoint_path, seal(kGenesisMagic, kGenesisCheckpointVersion, w.bytes));
        saved_at = step;
    };
    // A checkpoint of this genesis: continue from it; anything else there is set aside for a fresh start.
    std::string bytes;
    std::optional<BinaryReader> reader;
    if (fs::exists(checkpoint_path)) {
        try {
            bytes = read_file(checkpoint_path);
            std::uint32_t version = 0;
            reader.emplace(open_sealed(bytes, kGenesisMagic, kGenesisCheckpointVersion, kGenesisCheckpointVersion,
                                       checkpoint_path, "is not a valid genesis checkpoint", version));
            if (reader->get<std::uint64_t>() != hash) reader->fail("it holds the genesis of another specimen");
            // The simulation state in it is this build's own (Simulation::save_state): the current format.
            reader->set_format_version(0);
            control.resume = &*reader;
        } catch (const InputError& e) {
            say("restart", std::string("genesis checkpoint not used, the genesis starts afresh: ") + e.what());
            reader.reset();
        }
    }
    std::optional<Specimen> s;
    try {
        s = run_genesis(spec, progress, control);
    } catch (const InputError& e) {
        if (!control.resume) throw;
        // The checkpoint fitted the spec's key but not its genesis (its simulation state): start afresh.
        say("restart", std::string("genesis checkpoint not used, the genesis starts afresh: ") + e.what());
        control.resume = nullptr;
        s = run_genesis(spec, progress, control);
    }
    if (!s) throw GenesisInterrupted(saved_at, checkpoint_path);
    if (fs::path(specimen_path).has_parent_path()) make_run_directory(fs::path(specimen_path).parent_path().string());
    write_specimen(specimen_path, *s);
    std::error_code ec;
    fs::remove(checkpoint_path, ec);  // the specimen is written: the checkpoint has done its work
    return std::move(*s);
}

Specimen obtain_specimen(const GenesisSpec& spec, const std::string& override_dir, const GenesisProgress& progress,
                         bool& from_cache, const GenesisCheckpoints& checkpoints) {
    const std::string path = cached_specimen_path(spec, override_dir);
    from_cache = false;
    if (std::filesystem::exists(path)) {
        try {
            Specimen s = read_specimen(path);
            from_cache = true;
            return s;
        } catch (const InputError& e) {
            if (progress) progress("cache", std::string("damaged entry rebuilt: ") + e.what());
        }
    }
    return build_specimen_file(spec, path, genesis_checkpoint_path(spec, override_dir), progress, checkpoints);
}

}  // namespace crushlab

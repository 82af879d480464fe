#include "app/run_lab.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "analysis/fragments.hpp"
#include "app/checkpoint.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/binary_archive.hpp"
#include "io/crack_log.hpp"
#include "io/csv_writer.hpp"
#include "io/specimen_cache.hpp"
#include "io/specimen_file.hpp"
#include "io/vtk_writer.hpp"

namespace crushlab {

Specimen lab_specimen(const LabCase& c, const std::string& cache_dir, bool progress, std::string& source) {
    if (!c.specimen_file.empty()) {
        Specimen s = read_specimen(c.specimen_file);
        if (s.vessel.shape != lab_test_vessel(c.test.kind))
            throw InputError(c.path, 0, "test.specimen_file",
                             c.specimen_file + " is not a " + lab_test_vessel_name(c.test.kind) +
                                 " specimen, which the " + lab_test_name(c.test.kind) + " test needs");
        source = c.specimen_file;
        return s;
    }
    const std::string path = cached_specimen_path(*c.genesis, cache_dir);
    const auto start = std::chrono::steady_clock::now();
    bool from_cache = false;
    if (progress && !std::filesystem::exists(path))
        std::fprintf(stderr, "building the specimen (genesis; cached afterwards as %s)\n", path.c_str());
    Specimen s = obtain_specimen(*c.genesis, cache_dir, [&](const std::string& stage, const std::string& detail) {
        if (!progress) return;
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "  [%s] %-8s %s\n", format_duration(t).c_str(), stage.c_str(), detail.c_str());
    }, from_cache);
    if (progress)
        std::fprintf(stderr, "specimen %s: %zu balls, %zu joints, L/d %.2f (%s)\n", path.c_str(), s.balls.size(),
                     s.joints.size(), s.report.l_over_d, from_cache ? "from the cache" : "built now");
    source = path;
    return s;
}

nlohmann::json run_lab(const LabCase& c, const LabRunOptions& o) {
    namespace fs = std::filesystem;
    const fs::path dir(o.out_dir);
    const fs::path checkpoint_path = dir / kCheckpointFile;
    // Refuse an occupied directory before any work; on --resume, continue from its checkpoint.
    bool resuming = false;
    if (o.existing != ExistingRun::Replace && fs::exists(dir) && !fs::is_empty(dir)) {
        if (prepare_run_directory(o.out_dir, o.existing)) {
            if (o.progress) std::fprintf(stderr, "%s: complete already (--resume), nothing to do\n", o.out_dir.c_str());
            return nlohmann::json::parse(read_file((dir / "summary.json").string()));
        }
        resuming = fs::exists(checkpoint_path);
        if (!resuming && o.progress)
            std::fprintf(stderr, "%s: incomplete and without a checkpoint, so the run restarts from the beginning\n",
                         o.out_dir.c_str());
    }
    set_thread_count(o.threads);
    std::string source;
    Specimen specimen = lab_specimen(c, o.cache_dir, o.progress, source);
    nlohmann::json material_override;
    if (c.material.any()) {
        // The case's [flat_joint] replaces the stored material; the packing and the joints stay (and say so).
        const FlatJointParams to = c.material.applied_to(specimen.material);
        reassign_joint_material(specimen.joints, specimen.material, to);
        const std::pair<const char*, double FlatJointParams::*> fields[] = {
            {"effective_modulus_pa", &FlatJointParams::effective_modulus_pa}, {"stiffness_ratio", &FlatJointParams::stiffness_ratio},
            {"friction", &FlatJointParams::friction}, {"bond_tensile_strength_pa", &FlatJointParams::bond_tensile_strength_pa},
            {"bond_cohesion_pa", &FlatJointParams::bond_cohesion_pa}, {"bond_friction_angle_deg", &FlatJointParams::bond_friction_angle_deg}};
        std::string said;
        for (const auto& [key, field] : fields) {
            if (specimen.material.*field == to.*field) continue;
            material_override[key] = {{"stored", specimen.material.*field}, {"used", to.*field}};
            char b[160];
            std::snprintf(b, sizeof b, "%s%s %.6g -> %.6g", said.empty() ? "" : ", ", key, specimen.material.*field, to.*field);
            said += b;
        }
        if (o.progress)
            std::fprintf(stderr, "the case's [flat_joint] overrides the specimen's stored material%s%s (the linear contacts "
                                 "follow the new E*, kappa*, mu)\n", said.empty() ? " (same values)" : ": ", said.c_str());
        specimen.material = to;
    }

    SimulationSettings settings = c.settings;
    settings.linear = {specimen.material.effective_modulus_pa, specimen.material.stiffness_ratio, specimen.material.friction};
    Simulation sim(settings);
    for (const BallSpec& b : specimen.balls) sim.balls().add(b);
    sim.adopt_flat_joints(specimen.joints, specimen.material);
    LabTest test(c.test, specimen.vessel);
    test.setup(sim);

    // A checkpoint: the streams' positions, the snapshots so far, the engine and the test.
    nlohmann::json snapshots = nlohmann::json::array();
    StreamPosition history_at, cracks_at;
    std::vector<std::pair<double, std::string>> series;
    double wall_before_s = 0.0;
    if (resuming) {
        try {
            const std::string bytes = read_file(checkpoint_path.string());
            BinaryReader r = open_checkpoint(bytes, checkpoint_path.string(), c.text_hash, "lab", c.path);
            history_at = r.get<StreamPosition>();
            cracks_at = r.get<StreamPosition>();
            wall_before_s = r.get<double>();
            snapshots = nlohmann::json::parse(r.string());
            series.resize(r.get<std::uint64_t>() & 0xffff);
            for (auto& [t, f] : series) t = r.get<double>(), f = r.string();
            sim.load_state(r);
            test.load_state(r);
            if (!r.done()) r.fail("it has data after its last section");
        } catch (const std::exception& e) {
            throw InputError(checkpoint_path.string(), 0, "", std::string("cannot resume: ") + e.what() +
                                                                 "; give --force to start the run again");
        }
        if (o.progress)
            std::fprintf(stderr, "%s: resuming from its checkpoint at step %llu\n", o.out_dir.c_str(),
                         static_cast<unsigned long long>(sim.step_count()));
    } else {
        prepare_run_directory(o.out_dir, o.existing == ExistingRun::Resume ? ExistingRun::Replace : o.existing);
    }
    fs::create_directories(dir / "vtk");
    fs::create_directories(dir / "snapshots");
    CsvWriter history((dir / "history.csv").string(), test.columns(), resuming ? &history_at : nullptr);
    CrackLogWriter cracks((dir / "cracks.csv").string(), resuming ? &cracks_at : nullptr);
    PvdSeries pvd((dir / "vtk" / "balls.pvd").string());
    pvd.restore(series);
    // A snapshot: the balls as VTK for ParaView and as CSV for the plotting tools (the cross-sections).
    auto snapshot = [&](const std::string& label, const std::vector<std::int32_t>* fragment = nullptr) {
        if (!c.vtk) return;
        const std::string name = "balls_" + label + ".vtu";
        write_balls_vtu((dir / "vtk" / name).string(), sim.balls(), fragment);
        write_balls_csv((dir / "snapshots" / ("balls_" + label + ".csv")).string(), sim.balls(), fragment);
        pvd.add(sim.time_s(), name);
        const auto [force, travel] = test.current_load(sim);
        snapshots.push_back({{"label", label}, {"file", "vtk/" + name}, {"csv", "snapshots/balls_" + label + ".csv"},
                             {"step", sim.step_count()}, {"force_n", force}, {"displacement_m", travel},
                             {"cracks", {{"tension", sim.joint_counts().cracks_tension}, {"shear", sim.joint_counts().cracks_shear}}}});
    };

    const char* name = lab_test_name(c.test.kind);
    if (o.progress)
        std::fprintf(stderr, "crushlab %s test %s: %zu balls, %zu joints, closing speed %.4g m/s, %d threads\n", name,
                     c.path.c_str(), sim.balls().size(), sim.joints().size(), test.closing_speed_m_per_s(), thread_count());
    const auto start = std::chrono::steady_clock::now();
    auto elapsed_s = [&] { return wall_before_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    auto write_checkpoint = [&] {
        BinaryWriter w;
        w.put(history.position());
        w.put(cracks.position());
        w.put(elapsed_s());
        w.put_string(snapshots.dump());
        w.put(static_cast<std::uint64_t>(pvd.entries().size()));
        for (const auto& [t, f] : pvd.entries()) w.put(t), w.put_string(f);
        sim.save_state(w);
        test.save_state(w);
        write_checkpoint_file(checkpoint_path.string(), c.text_hash, "lab", w);
    };
    auto write_status = [&](const std::string& status, const std::string& reason) {
        nlohmann::json j = {{"status", status}, {"reason", reason}, {"test", name}, {"case", c.path},
                            {"step", sim.step_count()}, {"time_s", sim.time_s()}, {"wall_seconds", elapsed_s()},
                            {"crushlab_version", CRUSHLAB_VERSION}};
        if (fs::exists(checkpoint_path)) j["checkpoint"] = kCheckpointFile;
        write_file_atomic((dir / "summary.json").string(), j.dump(2) + "\n");
    };
    Progress progress(o.progress);
    if (!resuming) {
        snapshot("initial");
        history.row(test.sample());
    }
    SignalGuard signals;
    CheckpointSchedule schedule(c.checkpoint_every_s, c.checkpoint_every_steps);
    try {
        while (!test.done()) {
            test.step(sim);
            if (!sim.step_cracks().empty()) {
                const auto [force, travel] = test.current_load(sim);
                cracks.write(sim.step_cracks(), CrackLoad{force, travel});
            }
            if (test.sampled()) history.row(test.sample());
            if (const auto label = test.snapshot_request(); label && *label != "final") snapshot(*label);
            progress.update(-1.0, sim.step_count(), false, test.describe());
            if (const int sig = SignalGuard::pending(); sig != 0) {
                write_checkpoint();
                write_status("interrupted", sig == SIGINT ? "SIGINT" : "SIGTERM");
                throw RunInterrupted(sig, sim.step_count());
            }
            if (schedule.due(sim.step_count())) {
                write_checkpoint();
                schedule.written();
            }
        }
    } catch (const RunInterrupted&) {
        throw;
    } catch (const std::exception& e) {
        write_status("failed", e.what());
        throw;
    }
    if (test.fault()) {
        // The last good checkpoint (if any) is kept; the streamed files hold the run up to the fault.
        history.flush();
        cracks.flush();
        write_status("failed", *test.fault());
        throw PhysicsFailure(*test.fault());
    }
    history.flush();
    cracks.flush();
    // Fragments of the final state; the final snapshot carries each ball's fragment.
    const FragmentAnalysis fragments = find_fragments(sim.balls(), sim.joints());
    snapshot("final", &fragments.ball_fragment);
    {
        std::string csv = "fragment,balls,mass_kg,centre_x_m,centre_y_m,centre_z_m,extent_x_m,extent_y_m,extent_z_m\n";
        char line[320];
        for (std::size_t k = 0; k < fragments.fragments.size(); ++k) {
            const Fragment& f = fragments.fragments[k];
            std::snprintf(line, sizeof line, "%zu,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k, f.balls, f.mass_kg,
                          f.centre_m.x, f.centre_m.y, f.centre_m.z, f.extent_m.x, f.extent_m.y, f.extent_m.z);
            csv += line;
        }
        write_file_atomic((dir / "fragments.csv").string(), csv);
    }
    const double wall_s = elapsed_s();

    nlohmann::json j;
    j["status"] = "complete";
    j["test"] = name;
    j["crushlab_version"] = CRUSHLAB_VERSION;
    j["case"] = c.path;
    j["title"] = c.title;
    j["stop_reason"] = test.stop_reason();
    j["balls"] = sim.balls().size();
    j["joints"] = sim.joints().size();
    j["steps"] = sim.step_count();
    j["time_s"] = sim.time_s();
    j["time_step_s"] = sim.time_step_s();
    j["damping"] = settings.damping;
    j["wall_seconds"] = wall_s;
    j["ball_steps_per_second"] = wall_s > 0 ? static_cast<double>(sim.step_count() * sim.balls().size()) / wall_s : 0.0;
    j["threads"] = thread_count();
    j["cracks"] = {{"tension", sim.joint_counts().cracks_tension}, {"shear", sim.joint_counts().cracks_shear}};
    for (const auto& [key, value] : test.results()) j[key] = value;
    constexpr double kFragmentThreshold = 0.01;  // a fragment counts with at least 1 % of the specimen's mass
    j["fragments"] = {{"count", fragments.count_above(kFragmentThreshold)},
                      {"threshold_mass_fraction", kFragmentThreshold},
                      {"components", fragments.fragments.size()},
                      {"largest_mass_fraction", fragments.mass_fraction(0)},
                      {"second_mass_fraction", fragments.mass_fraction(1)}};
    nlohmann::json stages = nlohmann::json::array();
    for (const LabStage& s : test.stages())
        stages.push_back({{"label", s.label}, {"force_n", s.level_n}, {"reached", s.reached}, {"step", s.step},
                          {"displacement_m", s.displacement_m},
                          {"cracks", {{"tension", s.cracks_tension}, {"shear", s.cracks_shear}}}});
    if (!stages.empty()) j["stages"] = stages;
    j["specimen"] = {{"source", source},
                     {"l_over_d", specimen.report.l_over_d},
                     {"porosity", specimen.report.porosity},
                     {"seed", specimen.report.seed},
                     {"diameter_m", specimen.vessel.diameter_m},
                     {"height_m", specimen.vessel.height_m}};
    if (!material_override.is_null()) j["specimen"]["material_override"] = material_override;
    j["outputs"] = {{"history", "history.csv"}, {"history_rows", history.rows()}, {"cracks", "cracks.csv"},
                    {"crack_rows", cracks.rows()}, {"fragments", "fragments.csv"}, {"vtk_series", c.vtk ? "vtk/balls.pvd" : ""},
                    {"snapshots", snapshots}};
    write_file_atomic((dir / "summary.json").string(), j.dump(2) + "\n");
    std::error_code ec;
    fs::remove(checkpoint_path, ec);  // the run is complete: its checkpoint has done its work
    if (o.progress)
        std::fprintf(stderr, "done (%s): %llu steps in %s, %.3g ball-steps/s; %zu tension and %zu shear cracks. "
                             "Results in %s\n",
                     test.stop_reason().c_str(), static_cast<unsigned long long>(sim.step_count()),
                     format_duration(wall_s).c_str(), j["ball_steps_per_second"].get<double>(),
                     sim.joint_counts().cracks_tension, sim.joint_counts().cracks_shear, o.out_dir.c_str());
    return j;
}

}  // namespace crushlab

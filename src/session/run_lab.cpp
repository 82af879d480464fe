#include "session/run_lab.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "session/checkpoint.hpp"
#include "session/run_analysis.hpp"
#include "session/run_session.hpp"
#include "session/run_streams.hpp"
#include "session/run_profile.hpp"
#include "session/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/binary_archive.hpp"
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
    // SIGINT and SIGTERM stop genesis at its next boundary, its checkpoint kept beside the cache entry: the
    // same case run again (or resumed) continues it (docs/genesis.md, "Interrupted genesis").
    SignalGuard signals;
    GenesisCheckpoints checkpoints;
    checkpoints.stop = [](std::uint64_t) { return SignalGuard::pending() != 0; };
    checkpoints.every_s = c.checkpoint_every_s;
    Specimen s;
    try {
        s = obtain_specimen(*c.genesis, cache_dir, [&](const std::string& stage, const std::string& detail) {
            if (!progress) return;
            const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::fprintf(stderr, "  [%s] %-8s %s\n", format_duration(t).c_str(), stage.c_str(), detail.c_str());
        }, from_cache, checkpoints);
    } catch (const GenesisInterrupted& e) {
        throw RunInterrupted(SignalGuard::pending(), e.step, "genesis interrupted at step " + std::to_string(e.step),
                             "its checkpoint written (" + e.path + ")");
    }
    // A signal after the packing's last boundary: the specimen is built and cached, the run not begun.
    if (const int sig = SignalGuard::pending(); sig != 0)
        throw RunInterrupted(sig, 0, "interrupted before the first step", "the specimen is in the cache (" + path + ")");
    if (progress)
        std::fprintf(stderr, "specimen %s: %zu balls, %zu joints, L/d %.2f (%s)\n", path.c_str(), s.balls.size(),
                     specimen_bond_count(s), s.report.l_over_d, from_cache ? "from the cache" : "built now");
    source = path;
    return s;
}

namespace {

/// The rows of a parameter table whose values differ between from and to, as changes and as a sentence.
template <class Rows, class Params>
std::string material_changes(const Rows& rows, const Params& from, const Params& to, std::vector<MaterialChange>& changes) {
    std::string said;
    for (const auto& q : rows) {
        if (!q.material || q.get(from) == q.get(to)) continue;
        changes.push_back({q.key, q.get(from), q.get(to)});
        char b[160];
        std::snprintf(b, sizeof b, "%s%s %.6g -> %.6g", said.empty() ? "" : ", ", q.key, q.get(from), q.get(to));
        said += b;
    }
    return said;
}

/// The specimen with the case's [flat_joint] or [parallel_bond] material (the packing and the bonds stay,
/// and say so) and the run's own joint choices (a specimen file does not store them).
Specimen prepared_specimen(const LabCase& c, const std::string& cache_dir, bool progress, std::string& source,
                           std::vector<MaterialChange>& changes) {
    Specimen specimen = lab_specimen(c, cache_dir, progress, source);
    const bool flat = specimen.model == BondedModel::FlatJoint;
    if (!c.material.values.empty() && !flat)
        throw InputError(c.path, 0, "flat_joint", "overrides a flat-joint material, and " + source + " is bonded by parallel bonds: "
                         "give its material as [parallel_bond]");
    if (!c.material.bond_values.empty() && flat)
        throw InputError(c.path, 0, "parallel_bond", "overrides a parallel-bond material, and " + source + " is bonded by flat joints: "
                         "give its material as [flat_joint]");
    if (!flat && c.material.any()) {
        const ParallelBondSetup to = c.material.applied_to(specimen.parallel_bond);
        reassign_parallel_bond_material(specimen.bonds, specimen.parallel_bond.law, to.law);
        const std::string said = material_changes(parallel_bond_parameters(), specimen.parallel_bond, to, changes);
        if (progress)
            std::fprintf(stderr, "the case's [parallel_bond] overrides the specimen's stored bond material%s%s\n",
                         said.empty() ? " (same values)" : ": ", said.c_str());
        specimen.parallel_bond = to;
    }
    if (!flat) return specimen;
    if (c.material.any()) {
        const FlatJointParams to = c.material.applied_to(specimen.material);
        reassign_joint_material(specimen.joints, specimen.material, to);
        const std::string said = material_changes(flat_joint_parameters(), specimen.material, to, changes);
        if (progress)
            std::fprintf(stderr, "the case's [flat_joint] overrides the specimen's stored material%s%s (the linear contacts "
                                 "follow the new E*, kappa*, mu)\n", said.empty() ? " (same values)" : ": ", said.c_str());
        specimen.material = to;
    }
    specimen.material.deletion_rule = c.deletion_rule;
    specimen.material.element_origin = c.element_origin;
    if (c.element_origin == ElementOrigin::Random && !randomise_element_origins(specimen.joints, specimen.material.seed))
        throw InputError(c.path, 0, "flat_joint.element_origin",
                         "\"random\" needs stress-free joints, and the specimen's joints hold shear forces");
    return specimen;
}

SimulationSettings lab_settings(const LabCase& c, const Specimen& specimen) {
    SimulationSettings settings = c.settings;
    settings.linear = specimen_linear(specimen);
    return settings;
}

}  // namespace

LabRig::LabRig(const LabCase& c, const std::string& cache_dir, bool progress)
    : specimen(prepared_specimen(c, cache_dir, progress, source, material_changes)),
      sim(lab_settings(c, specimen)),
      test(c.test, specimen.vessel) {
    for (const BallSpec& b : specimen.balls) sim.balls().add(b);
    adopt_specimen_bonds(sim, specimen);
    test.setup(sim);
}

namespace {

/// A lab run's checkpoint payload besides the engine and the test (which go into the rig), in the order
/// run_lab's `payload` writes it.
struct LabCheckpoint {
    RunStreams::Positions streams_at;
    double earlier_s = 0.0;
    nlohmann::json snapshots = nlohmann::json::array();  ///< the summary's list of snapshots so far
    std::vector<std::pair<double, std::string>> series;
    RunProfile profile_before, profile_at_peak;
};

LabCheckpoint read_lab_checkpoint(BinaryReader& r, LabRig& rig) {
    LabCheckpoint k;
    k.streams_at = RunStreams::load(r);
    k.earlier_s = r.get<double>();
    k.snapshots = nlohmann::json::parse(r.string());
    k.series = get_series(r);
    rig.sim.load_state(r);
    rig.test.load_state(r);
    k.profile_before = r.get<RunProfile>();
    k.profile_at_peak = r.get<RunProfile>();
    return k;
}

}  // namespace

void restore_lab_checkpoint(const LabCase& c, const std::string& run_dir, LabRig& rig) {
    read_checkpoint(run_dir, c.text_hash, "lab", c.path, [&](BinaryReader& r) { read_lab_checkpoint(r, rig); },
                    CheckpointUse::BenchWindow);
}

nlohmann::json run_lab(const LabCase& c, const LabRunOptions& o) {
    namespace fs = std::filesystem;
    // Refuse an occupied directory before any work; on --resume, continue from its checkpoint. One process
    // at a time: a second on the same directory waits (a calibration resumed while an old run finishes).
    RunSession session({o.out_dir, o.existing, o.progress, "lab", c.text_hash, c.path, c.checkpoint_every_s,
                        c.checkpoint_every_steps, {{"case", c.path}, {"test", lab_test_name(c.test.kind)}},
                        o.stop_at_step});
    const fs::path& dir = session.dir();
    if (session.complete()) return nlohmann::json::parse(read_file((dir / "summary.json").string()));
    const bool resuming = session.resuming();
    set_thread_count(o.threads);
    LabRig rig(c, o.cache_dir, o.progress);
    const Specimen& specimen = rig.specimen;
    const std::string& source = rig.source;
    Simulation& sim = rig.sim;
    LabTest& test = rig.test;
    nlohmann::json material_override;
    for (const MaterialChange& m : rig.material_changes) material_override[m.key] = {{"stored", m.stored}, {"used", m.used}};
    const BondedConeParams cone_params{c.test.cone_joint_fraction, c.test.cone_max_mass_share};

    // What a checkpoint restores besides the engine and the test (empty on a fresh run). Its profiles say
    // where the time went: the stretches before this process, and the totals when the load last rose to a
    // new peak (the split between the phases before and after the peak).
    LabCheckpoint restored;
    nlohmann::json& snapshots = restored.snapshots;
    const RunProfile& profile_before = restored.profile_before;
    RunProfile& profile_at_peak = restored.profile_at_peak;
    session.open([&](BinaryReader& r) {
        restored = read_lab_checkpoint(r, rig);
        return restored.earlier_s;
    }, {"vtk", "snapshots"});
    if (resuming && o.progress)
        std::fprintf(stderr, "%s: resuming from its checkpoint at step %llu\n", o.out_dir.c_str(),
                     static_cast<unsigned long long>(sim.step_count()));
    RunStreams streams(dir, test.columns(), true, resuming ? &restored.streams_at : nullptr);
    PvdSeries pvd((dir / "vtk" / "balls.pvd").string());
    pvd.restore(restored.series);
    // A snapshot: the balls, joints and cracks so far as VTK for ParaView, the balls as CSV for the plotting
    // tools, and an entry in the summary's list with the load and the plates. The joint and crack series
    // (.pvd) are rebuilt from that list, which the checkpoint holds.
    auto record_snapshot = [&](const std::string& label) {
        const auto [force, travel] = test.current_load(sim);
        nlohmann::json walls = nlohmann::json::object();
        for (const Wall& w : sim.walls())
            walls[w.name] = {{"point_m", {w.point_m.x, w.point_m.y, w.point_m.z}},
                             {"normal", {w.normal.x, w.normal.y, w.normal.z}},
                             {"velocity_m_per_s", {w.velocity_m_per_s.x, w.velocity_m_per_s.y, w.velocity_m_per_s.z}}};
        snapshots.push_back({{"label", label}, {"file", c.vtk ? "vtk/balls_" + label + ".vtu" : ""}, {"csv", "snapshots/balls_" + label + ".csv"},
                             {"step", sim.step_count()}, {"time_s", sim.time_s()}, {"force_n", force}, {"displacement_m", travel},
                             {"cracks", {{"tension", sim.joint_counts().cracks_tension}, {"shear", sim.joint_counts().cracks_shear}}},
                             {"walls", walls}});
    };
    // The balls as CSV (the plots, the analysis), and at failure and at the end the joints too.
    auto write_state_csv = [&](const std::string& label, const std::vector<std::int32_t>* fragment,
                               const std::vector<std::int32_t>* cone) {
        write_balls_csv((dir / "snapshots" / ("balls_" + label + ".csv")).string(), sim.balls(), fragment, cone);
        if (label != "failure" && label != "final") return;
        // Every installed joint or bond, deleted or broken ones with active 0 (the bonded cone counts a
        // ball's initial joints).
        std::string csv = "ball1_id,ball2_id,bonded_elements,elements,active\n";
        const BondedPairs t = sim.bonded_pairs();
        for (std::size_t k = 0; k < t.size(); ++k)
            csv += std::to_string(sim.balls().id[t.ball1[k]]) + "," + std::to_string(sim.balls().id[t.ball2[k]]) + "," +
                   std::to_string(t.bonded_elements[k]) + "," + std::to_string(t.elements) + "," +
                   (t.active[k] ? "1" : "0") + "\n";
        write_file_atomic((dir / "snapshots" / ("joints_" + label + ".csv")).string(), csv);
    };
    auto write_snapshot_files = [&](const std::string& label, const std::vector<std::int32_t>* fragment,
                                    const std::vector<std::int32_t>* cone) {
        const std::string name = "balls_" + label + ".vtu";
        write_balls_vtu((dir / "vtk" / name).string(), sim.balls(), fragment, cone);
        pvd.add(sim.time_s(), name);
        write_joints_vtu((dir / "vtk" / ("joints_" + label + ".vtu")).string(), sim.balls(), sim.bonded_pairs(true));
        write_walls_vtu((dir / "vtk" / ("walls_" + label + ".vtu")).string(), sim.walls(), 1.5 * specimen.vessel.smallest_dimension_m());
        streams.flush();
        std::vector<CrackPoint> points;
        for (const CrackRecord& r : read_crack_log((dir / "cracks.csv").string())) {
            int stage = 0;  // the snapshot it first appears in (1: the first after "initial")
            for (std::size_t k = 1; k < snapshots.size(); ++k)
                if (snapshots[k]["step"].get<std::uint64_t>() >= r.step) {
                    stage = static_cast<int>(k);
                    break;
                }
            points.push_back({r.position_m, r.normal, r.shear, stage, r.step, r.size_m, r.load_force_n});
        }
        if (!points.empty()) write_cracks_vtu((dir / "vtk" / ("cracks_" + label + ".vtu")).string(), points);
        std::vector<std::pair<double, std::string>> joint_series, crack_series, wall_series;
        for (const auto& e : snapshots) {
            const std::string l = e["label"].get<std::string>();
            joint_series.emplace_back(e["time_s"].get<double>(), "joints_" + l + ".vtu");
            wall_series.emplace_back(e["time_s"].get<double>(), "walls_" + l + ".vtu");
            if (e["cracks"]["tension"].get<std::size_t>() + e["cracks"]["shear"].get<std::size_t>() > 0)
                crack_series.emplace_back(e["time_s"].get<double>(), "cracks_" + l + ".vtu");
        }
        const auto write_series = [&](const char* series_name, std::vector<std::pair<double, std::string>> entries) {
            if (entries.empty()) return;
            PvdSeries p((dir / "vtk" / series_name).string());
            const auto last = entries.back();
            entries.pop_back();
            p.restore(std::move(entries));
            p.add(last.first, last.second);
        };
        write_series("joints.pvd", std::move(joint_series));
        write_series("cracks.pvd", std::move(crack_series));
        write_series("walls.pvd", std::move(wall_series));
    };
    auto snapshot = [&](const std::string& label) {
        if (!c.vtk && label != "failure") return;
        record_snapshot(label);
        write_state_csv(label, nullptr, nullptr);
        if (!c.vtk) return;
        if (label != "failure") {
            write_snapshot_files(label, nullptr, nullptr);
            return;
        }
        // Just after failure: the balls carry the cone-core flag (found from the files just written, as
        // `crushlab analyze` finds it).
        streams.flush();
        const std::vector<std::int32_t> flags = cone_flags(cone_regions_from_files(o.out_dir, snapshots.back(), cone_params));
        write_snapshot_files(label, nullptr, &flags);
    };

    const char* name = lab_test_name(c.test.kind);
    if (o.progress)
        std::fprintf(stderr, "crushlab %s test %s: %zu balls, %zu %s, closing speed %.4g m/s, %d threads\n", name,
                     c.path.c_str(), sim.balls().size(), specimen_bond_count(specimen),
                     specimen.model == BondedModel::FlatJoint ? "joints" : "parallel bonds", test.closing_speed_m_per_s(), thread_count());
    // This process's share of the profile: the engine's totals since it started and the runner's own times.
    const RunProfile engine_start = engine_totals(sim);
    const std::uint64_t active_start = [&] {
        std::uint64_t n = 0;
        for (std::uint8_t a : sim.bonded_pairs().active) n += a;
        return n;
    }();
    RunProfile runner;  // the runner's times, ball-steps and joint-steps of this process
    auto profile_now = [&] {
        RunProfile p = engine_totals(sim) - engine_start;
        p.control_s = runner.control_s, p.crack_log_s = runner.crack_log_s, p.history_s = runner.history_s;
        p.snapshots_s = runner.snapshots_s, p.checkpoints_s = runner.checkpoints_s;
        p.ball_steps = runner.ball_steps, p.joint_steps = runner.joint_steps;
        p.wall_s = session.elapsed_s() - session.earlier_s();
        p += profile_before;
        return p;
    };
    using ProfileClock = std::chrono::steady_clock;
    auto seconds_since = [](ProfileClock::time_point t0) { return std::chrono::duration<double>(ProfileClock::now() - t0).count(); };
    // The checkpoint's payload: the streams' positions, the wall time, the snapshots so far, the engine, the
    // test and the time profile.
    auto payload = [&](BinaryWriter& w) {
        streams.save(w);
        w.put(session.elapsed_s());
        w.put_string(snapshots.dump());
        put_series(w, pvd.entries());
        sim.save_state(w);
        test.save_state(w);
        w.put(profile_now());
        w.put(profile_at_peak);
    };
    auto write_status = [&](const std::string& status, const std::string& reason) {
        session.write_status(status, reason, sim.step_count(), sim.time_s());
    };
    Progress progress(o.progress, sim.step_count(), session.earlier_s());
    if (!resuming) {
        snapshot("initial");
        streams.sample(test.sample());
    }
    const std::uint64_t balls = sim.balls().size();
    double peak_seen = test.peak_force_n();
    session.stop_if_reached(sim.step_count(), sim.time_s(), payload);  // resumed at or past it: at once
    try {
        while (!test.done()) {
            const auto t0 = ProfileClock::now();
            const double engine0 = sim.stage_times().total();
            runner.joint_steps += active_start - (sim.joint_counts().deleted - engine_start.deletions);
            test.step(sim);
            runner.ball_steps += balls;
            auto t1 = ProfileClock::now();
            runner.control_s += std::chrono::duration<double>(t1 - t0).count() - (sim.stage_times().total() - engine0);
            if (streams.log_cracks(sim, [&] {
                    const auto [force, travel] = test.current_load(sim);
                    return CrackLoad{force, travel};
                }))
                runner.crack_log_s += seconds_since(t1);
            if (test.sampled()) {
                t1 = ProfileClock::now();
                streams.sample(test.sample());
                runner.history_s += seconds_since(t1);
                if (test.peak_force_n() > peak_seen) {
                    peak_seen = test.peak_force_n();
                    profile_at_peak = profile_now();
                }
            }
            if (const auto label = test.snapshot_request(); label && *label != "final") {
                t1 = ProfileClock::now();
                snapshot(*label);
                runner.snapshots_s += seconds_since(t1);
            }
            t1 = ProfileClock::now();
            progress.update(-1.0, sim.step_count(), false, test.describe());
            const double checkpoint_s = session.between_steps(sim.step_count(), sim.time_s(), payload);
            runner.control_s += seconds_since(t1) - checkpoint_s;
            runner.checkpoints_s += checkpoint_s;
        }
    } catch (const RunInterrupted&) {
        throw;
    } catch (const std::exception& e) {
        write_status("failed", e.what());
        throw;
    }
    if (test.fault()) {
        // The last good checkpoint (if any) is kept; the streamed files hold the run up to the fault.
        streams.flush();
        write_status("failed", *test.fault());
        throw PhysicsFailure(*test.fault());
    }
    streams.flush();
    // The final state: recorded always (the analysis reads it back), then analysed, then written with each
    // ball's fragment and cone-core flag.
    const RunProfile profile = profile_now();
    const auto finish_start = ProfileClock::now();
    record_snapshot("final");
    write_state_csv("final", nullptr, nullptr);
    const double wall_s = session.elapsed_s();

    nlohmann::json j;
    j["status"] = "complete";
    j["test"] = name;
    j["crushlab_version"] = CRUSHLAB_VERSION;
    j["case"] = c.path;
    j["title"] = c.title;
    j["stop_reason"] = test.stop_reason();
    j["balls"] = sim.balls().size();
    j["bonded_model"] = bonded_model_table(specimen.model);
    j["joints"] = specimen_bond_count(specimen);  // the parallel bonds of a parallel-bonded specimen
    j["steps"] = sim.step_count();
    j["time_s"] = sim.time_s();
    j["time_step_s"] = sim.time_step_s();
    j["damping"] = sim.settings().damping;
    // The modelling choices the paper does not state (docs/validation.md, the sensitivity study).
    j["choices"] = {{"platen_friction", c.test.platen_friction},
                    {"platen_modulus_pa", c.test.platen_modulus_pa > 0.0 ? c.test.platen_modulus_pa
                                                                        : specimen.material.effective_modulus_pa},
                    {"platen_modulus_source", c.test.platen_modulus_pa > 0.0 ? "case" : "material E*"},
                    {"deletion_rule", deletion_rule_name(c.deletion_rule)},
                    {"deletion_opening_m", deletion_opening_m(specimen.material)},
                    {"element_origin", element_origin_name(c.element_origin)}};
    j["wall_seconds"] = wall_s;
    j["ball_steps_per_second"] = wall_s > 0 ? static_cast<double>(sim.step_count() * sim.balls().size()) / wall_s : 0.0;
    j["threads"] = thread_count();
    j["cracks"] = {{"tension", sim.joint_counts().cracks_tension}, {"shear", sim.joint_counts().cracks_shear}};
    for (const auto& [key, value] : test.results()) j[key] = value;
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
    j["outputs"] = {{"history", "history.csv"}, {"history_rows", streams.history_rows()}, {"cracks", "cracks.csv"},
                    {"crack_rows", streams.crack_rows()}, {"fragments", "fragments.csv"}, {"vtk_series", c.vtk ? "vtk/balls.pvd" : ""},
                    {"snapshots", snapshots}};
    const RunAnalysis analysis = analyze_run_directory(o.out_dir, j, cone_params);
    // The final balls with their fragment; the cone core is marked in the failure snapshot it was found in.
    write_balls_csv((dir / "snapshots" / "balls_final.csv").string(), sim.balls(), &analysis.ball_fragment);
    if (c.vtk) write_snapshot_files("final", &analysis.ball_fragment, nullptr);
    // Where the time went: before the peak (to the last sample that raised it), after it, and the finish
    // (the final state, the breakage analysis and the final snapshot; the plots come after the summary).
    j["profile"] = {{"to_peak", profile_json(profile_at_peak)},
                    {"after_peak", profile_json(profile - profile_at_peak)},
                    {"whole", profile_json(profile)},
                    {"finish_s", seconds_since(finish_start)}};
    j["outputs"]["crack_history"] = "crack_history.csv";
    if (!analysis.cone_core.empty()) j["outputs"]["cone_core"] = "cone_core.csv";
    if (c.vtk) {
        j["outputs"]["vtk_joints"] = "vtk/joints.pvd";
        j["outputs"]["vtk_cracks"] = "vtk/cracks.pvd";
        j["outputs"]["vtk_walls"] = "vtk/walls.pvd";
    }
    session.finish(j);
    const bool plotted = c.plots && plot_lab_runs({o.out_dir}, o.progress);
    if (o.progress)
        std::fprintf(stderr, "done (%s): %llu steps in %s, %.3g ball-steps/s; %zu tension and %zu shear cracks. "
                             "Results in %s%s\n",
                     test.stop_reason().c_str(), static_cast<unsigned long long>(sim.step_count()),
                     format_duration(wall_s).c_str(), j["ball_steps_per_second"].get<double>(),
                     sim.joint_counts().cracks_tension, sim.joint_counts().cracks_shear, o.out_dir.c_str(),
                     plotted ? " (pictures in plots/)" : c.plots ? " (no pictures: tools/plot_lab.py or matplotlib missing)" : "");
    return j;
}

}  // namespace crushlab

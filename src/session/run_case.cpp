#include "session/run_case.hpp"

#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>

#include "session/run_session.hpp"
#include "session/run_streams.hpp"
#include "session/progress.hpp"
#include "core/parallel.hpp"
#include "io/case_build.hpp"
#include "core/error.hpp"
#include "io/crack_log.hpp"
#include "io/csv_writer.hpp"
#include "io/vtk_writer.hpp"

namespace crushlab {
namespace {

/// Resolves the case's history items to columns and to a function that samples them.
class History {
public:
    History(const CaseConfig& c, const Simulation& sim) {
        for (const HistoryItem& h : c.output.history) {
            switch (h.kind) {
                case HistoryItem::Kind::Step: add("step", [](const Simulation& s) { return static_cast<double>(s.step_count()); }); break;
                case HistoryItem::Kind::Time: add("time_s", [](const Simulation& s) { return s.time_s(); }); break;
                case HistoryItem::Kind::TimeStep: add("time_step_s", [](Simulation& s) { return s.time_step_s(); }); break;
                case HistoryItem::Kind::KineticEnergy: add("kinetic_energy_j", [](const Simulation& s) { return s.kinetic_energy_j(); }); break;
                case HistoryItem::Kind::ElasticEnergy: add("elastic_energy_j", [](const Simulation& s) { return s.elastic_energy_j(); }); break;
                case HistoryItem::Kind::Contacts: add("contacts", [](const Simulation& s) { return static_cast<double>(s.touching_contacts()); }); break;
                case HistoryItem::Kind::Cracks:
                    add("cracks_tension", [](const Simulation& s) { return static_cast<double>(s.joint_counts().cracks_tension); });
                    add("cracks_shear", [](const Simulation& s) { return static_cast<double>(s.joint_counts().cracks_shear); });
                    break;
                case HistoryItem::Kind::BondedElements: add("bonded_elements", [](const Simulation& s) { return static_cast<double>(s.joint_counts().bonded_elements); }); break;
                case HistoryItem::Kind::JointsDeleted: add("joints_deleted", [](const Simulation& s) { return static_cast<double>(s.joint_counts().deleted); }); break;
                case HistoryItem::Kind::WallForce:
                case HistoryItem::Kind::WallPosition: {
                    std::size_t w = 0;
                    while (sim.walls()[w].name != h.wall) ++w;
                    const bool force = h.kind == HistoryItem::Kind::WallForce;
                    if (force) add("wall_" + h.wall + "_force_n", [w](const Simulation& s) { return s.walls()[w].normal_force_n(); });
                    for (int k = 0; k < 3; ++k) {
                        const std::string axis(1, "xyz"[k]);
                        if (force)
                            add("wall_" + h.wall + "_force_" + axis + "_n", [w, k](const Simulation& s) { return s.walls()[w].force_n[k]; });
                        else
                            add("wall_" + h.wall + "_position_" + axis + "_m", [w, k](const Simulation& s) { return s.walls()[w].point_m[k]; });
                    }
                    break;
                }
                case HistoryItem::Kind::BallContactForce:
                case HistoryItem::Kind::BallContactMoment:
                case HistoryItem::Kind::BallPosition:
                case HistoryItem::Kind::BallVelocity: {
                    const std::size_t i = *sim.balls().index_of(h.ball);
                    const std::string base = "ball_" + std::to_string(h.ball) + "_";
                    for (int k = 0; k < 3; ++k) {
                        const std::string axis(1, "xyz"[k]);
                        if (h.kind == HistoryItem::Kind::BallContactForce)
                            add(base + "contact_force_" + axis + "_n", [i, k](const Simulation& s) { return s.balls().force[i][k]; });
                        else if (h.kind == HistoryItem::Kind::BallContactMoment)
                            add(base + "contact_moment_" + axis + "_n_m", [i, k](const Simulation& s) { return s.balls().moment[i][k]; });
                        else if (h.kind == HistoryItem::Kind::BallPosition)
                            add(base + "position_" + axis + "_m", [i, k](const Simulation& s) { return s.balls().position[i][k]; });
                        else
                            add(base + "velocity_" + axis + "_m_per_s", [i, k](const Simulation& s) { return s.balls().velocity[i][k]; });
                    }
                    break;
                }
            }
        }
    }
    const std::vector<std::string>& columns() const { return columns_; }
    std::vector<double> sample(Simulation& s) const {
        std::vector<double> v;
        v.reserve(samplers_.size());
        for (const auto& f : samplers_) v.push_back(f(s));
        return v;
    }

private:
    template <class F>
    void add(std::string name, F f) {
        columns_.push_back(std::move(name));
        samplers_.emplace_back(f);
    }
    std::vector<std::string> columns_;
    std::vector<std::function<double(Simulation&)>> samplers_;  // the time step may be computed on demand
};

std::string snapshot_name(std::size_t k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "balls_%06zu.vtu", k);
    return buf;
}

}  // namespace

void run_case(const CaseConfig& c, const RunOptions& o) {
    set_thread_count(o.threads);
    Simulation sim = build_simulation(c);  // may throw InputError: nothing is written yet
    const History history(c, sim);
    std::size_t load_wall = sim.walls().size();
    for (std::size_t w = 0; w < sim.walls().size(); ++w)
        if (sim.walls()[w].name == c.output.load_wall) load_wall = w;
    auto current_load = [&]() {
        if (load_wall == sim.walls().size()) return CrackLoad{};
        const Wall& w = sim.walls()[load_wall];
        return CrackLoad{w.normal_force_n(), dot(w.point_m - w.start_point_m, w.normal)};
    };

    // Refuse an occupied directory before any work; on --resume, continue from its checkpoint.
    RunSession session({o.out_dir, o.existing, true, "run", c.text_hash, c.path, c.output.checkpoint_every_s,
                        c.output.checkpoint_every_steps, {{"case", c.path}}, o.stop_at_step});
    if (session.complete()) return;
    const bool resuming = session.resuming();
    RunStreams::Positions streams_at;
    std::vector<std::pair<double, std::string>> series;
    std::uint64_t snapshots = 0;
    session.open([&](BinaryReader& r) {
        streams_at = RunStreams::load(r);
        const double earlier_s = r.get<double>();
        snapshots = r.get<std::uint64_t>();
        series = get_series(r);
        sim.load_state(r);
        return earlier_s;
    }, {"vtk"});
    if (resuming)
        std::fprintf(stderr, "%s: resuming from its checkpoint at step %llu\n", o.out_dir.c_str(),
                     static_cast<unsigned long long>(sim.step_count()));
    const std::filesystem::path& dir = session.dir();
    const bool crack_log = c.flat_joint || c.parallel_bond;
    RunStreams streams(dir, history.columns(), crack_log, resuming ? &streams_at : nullptr);
    PvdSeries pvd((dir / "vtk" / "balls.pvd").string());
    pvd.restore(series);
    auto snapshot = [&]() {
        if (!c.output.vtk) return;
        const std::string name = snapshot_name(snapshots++);
        write_balls_vtu((dir / "vtk" / name).string(), sim.balls());
        pvd.add(sim.time_s(), name);
    };
    // The checkpoint's payload: the streams' positions, the wall time, the snapshots so far and the engine.
    auto payload = [&](BinaryWriter& w) {
        streams.save(w);
        w.put(session.elapsed_s());
        w.put(snapshots);
        put_series(w, pvd.entries());
        sim.save_state(w);
    };
    Progress progress(o.progress, sim.step_count(), session.earlier_s());
    auto fraction = [&]() {
        return c.stop.steps ? static_cast<double>(sim.step_count()) / static_cast<double>(c.stop.steps)
                            : sim.time_s() / c.stop.duration_s;
    };
    auto done = [&]() {
        return c.stop.steps ? sim.step_count() >= c.stop.steps : sim.time_s() >= c.stop.duration_s;
    };
    if (c.flat_joint) {
        const JointCounts& jc = sim.joint_counts();
        std::fprintf(stderr, "flat joints: %zu installed (%zu bonded, %zu gapped, %zu slit), %zu bonded elements\n",
                     jc.installed, jc.bonded, jc.gapped, jc.slit, jc.bonded_elements);
    }
    if (c.parallel_bond) std::fprintf(stderr, "parallel bonds: %zu installed\n", sim.joint_counts().installed);
    std::fprintf(stderr, "crushlab run %s: %zu balls, %zu walls, %d threads\n", c.path.c_str(), sim.balls().size(),
                 sim.walls().size(), thread_count());
    if (!resuming) {
        snapshot();
        streams.sample(history.sample(sim));
    }
    session.stop_if_reached(sim.step_count(), sim.time_s(), payload);  // resumed at or past it: at once
    while (!done()) {
        sim.step();
        streams.log_cracks(sim, current_load);
        const std::uint64_t s = sim.step_count();
        if (s % c.output.history_every_steps == 0) streams.sample(history.sample(sim));
        if (c.output.vtk_every_steps && s % c.output.vtk_every_steps == 0) snapshot();
        progress.update(std::min(1.0, fraction()), s);
        session.between_steps(s, sim.time_s(), payload);
    }
    if (sim.step_count() % c.output.history_every_steps != 0) streams.sample(history.sample(sim));
    if (!c.output.vtk_every_steps || sim.step_count() % c.output.vtk_every_steps != 0) snapshot();
    streams.flush();
    const double wall_s = session.elapsed_s();

    nlohmann::json j;
    j["status"] = "complete";
    j["crushlab_version"] = CRUSHLAB_VERSION;
    j["case"] = c.path;
    j["title"] = c.title;
    j["threads"] = thread_count();
    j["balls"] = sim.balls().size();
    j["steps"] = sim.step_count();
    j["time_s"] = sim.time_s();
    j["time_step_s"] = sim.time_step_s();
    j["kinetic_energy_j"] = sim.kinetic_energy_j();
    j["elastic_energy_j"] = sim.elastic_energy_j();
    j["contacts"] = sim.touching_contacts();
    j["neighbour_rebuilds"] = sim.neighbour_rebuilds();
    j["wall_time_s"] = wall_s;
    j["steps_per_second"] = wall_s > 0 ? static_cast<double>(sim.step_count()) / wall_s : 0.0;
    j["ball_steps_per_second"] = wall_s > 0 ? static_cast<double>(sim.step_count() * sim.balls().size()) / wall_s : 0.0;
    nlohmann::json walls = nlohmann::json::object();
    for (const Wall& w : sim.walls())
        walls[w.name] = {{"normal_force_n", w.normal_force_n()},
                         {"force_n", {w.force_n.x, w.force_n.y, w.force_n.z}},
                         {"position_m", {w.point_m.x, w.point_m.y, w.point_m.z}}};
    j["walls"] = walls;
    if (c.flat_joint) {
        const JointCounts& jc = sim.joint_counts();
        j["cracks"] = {{"tension", jc.cracks_tension}, {"shear", jc.cracks_shear}};
        j["joints"] = {{"installed", jc.installed}, {"bonded", jc.bonded}, {"gapped", jc.gapped}, {"slit", jc.slit},
                       {"deleted", jc.deleted}, {"bonded_elements", jc.bonded_elements},
                       {"elements_per_joint", sim.joints().elements_per_joint}};
    }
    if (c.parallel_bond) {
        const JointCounts& jc = sim.joint_counts();
        j["cracks"] = {{"tension", jc.cracks_tension}, {"shear", jc.cracks_shear}};
        j["parallel_bonds"] = {{"installed", jc.installed}, {"broken", jc.deleted}, {"intact", jc.bonded_elements}};
    }
    j["outputs"] = {{"history", "history.csv"}, {"history_rows", streams.history_rows()},
                    {"vtk_series", c.output.vtk ? "vtk/balls.pvd" : ""}, {"vtk_snapshots", snapshots}};
    if (crack_log) {
        j["outputs"]["cracks"] = "cracks.csv";
        j["outputs"]["crack_rows"] = streams.crack_rows();
    }
    session.finish(j);

    std::fprintf(stderr,
                 "done: %llu steps to t = %.6g s (time step %.3g s) in %s on %d threads, %.3g ball-steps/s; "
                 "%zu contacts touching, kinetic energy %.4g J. Results in %s (summary.json, history.csv with %zu rows, "
                 "%zu VTK snapshots in vtk/balls.pvd).\n",
                 static_cast<unsigned long long>(sim.step_count()), sim.time_s(), sim.time_step_s(),
                 format_duration(wall_s).c_str(), thread_count(), j["ball_steps_per_second"].get<double>(),
                 sim.touching_contacts(), sim.kinetic_energy_j(), o.out_dir.c_str(), streams.history_rows(), snapshots);
}

}  // namespace crushlab

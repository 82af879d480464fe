#include "session/run_session.hpp"

#include <csignal>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace crushlab {

namespace fs = std::filesystem;

RunSession::RunSession(SessionSpec spec)
    : spec_(std::move(spec)),
      dir_(spec_.out_dir),
      lock_(spec_.out_dir),
      begin_(check_run_directory(spec_.out_dir, spec_.existing, spec_.progress)),
      schedule_(spec_.checkpoint_every_s, spec_.checkpoint_every_steps),
      start_(std::chrono::steady_clock::now()) {}

RunSession::~RunSession() = default;

void RunSession::open(const std::function<double(BinaryReader&)>& restore, const std::vector<std::string>& folders) {
    if (resuming()) {
        read_checkpoint(spec_.out_dir, spec_.text_hash, spec_.kind, spec_.case_path,
                        [&](BinaryReader& r) { earlier_s_ = restore(r); });
    } else {
        prepare_fresh_run(spec_.out_dir, spec_.existing);
    }
    for (const std::string& f : folders) fs::create_directories(dir_ / f);
    // A previous summary would describe another run (or the interruption): remove it before this one goes on.
    fs::remove(dir_ / "summary.json");
    start_ = std::chrono::steady_clock::now();
    signals_.emplace();
}

double RunSession::elapsed_s() const {
    return earlier_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunSession::write_checkpoint(const Payload& payload) {
    BinaryWriter w;
    payload(w);
    write_checkpoint_file((dir_ / kCheckpointFile).string(), spec_.text_hash, spec_.kind, w);
    schedule_.written();
}

double RunSession::between_steps(std::uint64_t step, double time_s, const Payload& payload) {
    if (const int sig = SignalGuard::pending(); sig != 0) {
        write_checkpoint(payload);
        write_status("interrupted", sig == SIGINT ? "SIGINT" : "SIGTERM", step, time_s);
        throw RunInterrupted(sig, step);
    }
    stop_if_reached(step, time_s, payload);
    if (!schedule_.due(step)) return 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    write_checkpoint(payload);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RunSession::stop_if_reached(std::uint64_t step, double time_s, const Payload& payload) {
    if (spec_.stop_at_step == 0 || step < spec_.stop_at_step) return;
    write_checkpoint(payload);
    write_status("stopped", "--stop-at-step " + std::to_string(spec_.stop_at_step), step, time_s);
    throw RunInterrupted(0, step);
}

void RunSession::write_status(const std::string& status, const std::string& reason, std::uint64_t step, double time_s) {
    nlohmann::json j = {{"status", status}, {"reason", reason}, {"step", step}, {"time_s", time_s},
                        {"wall_seconds", elapsed_s()}, {"crushlab_version", CRUSHLAB_VERSION}};
    for (const auto& [key, value] : spec_.identity) j[key] = value;
    if (fs::exists(dir_ / kCheckpointFile)) j["checkpoint"] = kCheckpointFile;
    write_file_atomic((dir_ / "summary.json").string(), j.dump(2) + "\n");
}

void RunSession::finish(const nlohmann::json& summary) {
    write_file_atomic((dir_ / "summary.json").string(), summary.dump(2) + "\n");
    std::error_code ec;
    fs::remove(dir_ / kCheckpointFile, ec);  // the run is complete: its checkpoint has done its work
}

}  // namespace crushlab

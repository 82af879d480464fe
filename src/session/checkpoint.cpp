#include "session/checkpoint.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "io/run_directory.hpp"

namespace crushlab {
namespace {

constexpr char kMagic[8] = {'C', 'R', 'U', 'S', 'H', 'C', 'L', 'C'};
constexpr std::uint32_t kVersion = 7;  // 2: a kind after the text hash; 3: no moment1, no element moments;
                                       // 4: contacts keep their normal force, not their energy;
                                       // 5: no element normal forces (they follow from the joint state);
                                       // 6: a lab run's time profile at the end;
                                       // 7: the parallel bonds after the joint counts

// A version-6 checkpoint (before the parallel bonds) still resumes: it has no bond section
// (Simulation::load_state reads one from version 7 on).
constexpr std::uint32_t kOldestVersion = 6;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void note_signal(int sig) { g_signal = sig; }

}  // namespace

void write_checkpoint_file(const std::string& path, std::uint64_t text_hash, const std::string& kind, const BinaryWriter& payload) {
    BinaryWriter w;
    w.put(text_hash);
    w.put_string(kind);
    w.bytes += payload.bytes;
    write_file_atomic(path, seal(kMagic, kVersion, w.bytes));
}

BinaryReader open_checkpoint(const std::string& bytes, const std::string& path, std::uint64_t text_hash,
                             const std::string& kind, const std::string& case_path) {
    std::uint32_t version = 0;
    BinaryReader r = open_sealed(bytes, kMagic, kOldestVersion, kVersion, path, "is not a valid checkpoint", version);
    if (r.get<std::uint64_t>() != text_hash) r.fail("it was written for another text of " + case_path);
    const std::string k = r.string();
    if (k != kind) r.fail("it is the checkpoint of a " + k + " case, not of a " + kind + " case");
    return r;
}

void put_series(BinaryWriter& w, const std::vector<std::pair<double, std::string>>& entries) {
    w.put(static_cast<std::uint64_t>(entries.size()));
    for (const auto& [t, f] : entries) w.put(t), w.put_string(f);
}

std::vector<std::pair<double, std::string>> get_series(BinaryReader& r) {
    const auto n = r.get<std::uint64_t>();
    r.expect_count(n, sizeof(double) + sizeof(std::uint64_t), "VTK series");  // a time and a name's length each
    std::vector<std::pair<double, std::string>> entries(n);
    for (auto& [t, f] : entries) t = r.get<double>(), f = r.string();
    return entries;
}

RunStart check_run_directory(const std::string& out_dir, ExistingRun existing, bool progress) {
    namespace fs = std::filesystem;
    if (existing == ExistingRun::Replace || !fs::exists(out_dir) || fs::is_empty(out_dir)) return RunStart::Fresh;
    if (prepare_run_directory(out_dir, existing)) {
        if (progress) std::fprintf(stderr, "%s: complete already (--resume), nothing to do\n", out_dir.c_str());
        return RunStart::Complete;
    }
    if (fs::exists(fs::path(out_dir) / kCheckpointFile)) return RunStart::Resume;
    if (progress)
        std::fprintf(stderr, "%s: incomplete and without a checkpoint, so the run restarts from the beginning\n", out_dir.c_str());
    return RunStart::Fresh;
}

void prepare_fresh_run(const std::string& out_dir, ExistingRun existing) {
    prepare_run_directory(out_dir, existing == ExistingRun::Resume ? ExistingRun::Replace : existing);
}

void read_checkpoint(const std::string& out_dir, std::uint64_t text_hash, const std::string& kind, const std::string& case_path,
                     const std::function<void(BinaryReader&)>& read, CheckpointUse use) {
    const std::string path = (std::filesystem::path(out_dir) / kCheckpointFile).string();
    try {
        const std::string bytes = read_file(path);  // the reader views these bytes
        BinaryReader r = open_checkpoint(bytes, path, text_hash, kind, case_path);
        read(r);
        if (!r.done()) r.fail("it has data after its last section");
    } catch (const std::exception& e) {
        if (use == CheckpointUse::BenchWindow)
            throw InputError(path, 0, "--from-run", std::string("cannot start the window from this checkpoint: ") + e.what() +
                                                        " (a checkpoint of `crushlab run` of the same case file is needed)");
        throw InputError(path, 0, "", std::string("cannot resume: ") + e.what() + "; give --force to start the run again");
    }
}

SignalGuard::SignalGuard() {
    g_signal = 0;
    old_int_ = std::signal(SIGINT, note_signal);
    old_term_ = std::signal(SIGTERM, note_signal);
}

SignalGuard::~SignalGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
}

int SignalGuard::pending() { return g_signal; }

}  // namespace crushlab

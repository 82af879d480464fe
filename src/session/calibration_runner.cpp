#include "session/calibration_runner.hpp"
#include "session/stop_signals.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "session/run_analysis.hpp"
#include "session/progress.hpp"
#include "session/run_lab.hpp"
#include "session/slurm_executor.hpp"
#include "core/error.hpp"
#include "io/genesis_case.hpp"
#include "io/lab_case.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_cache.hpp"
#include "io/specimen_file.hpp"

namespace crushlab::calibration_detail {
namespace fs = std::filesystem;

namespace {
// ---------------------------------------------------------------------------------------------------
// Running points: each (point, seed) runs the calibration's tests as child processes of this binary.

volatile std::sig_atomic_t g_calibration_signal = 0;
extern "C" void note_calibration_signal(int sig) { g_calibration_signal = sig; }
}  // namespace

class PointRunner::Impl {
public:
    Impl(const CalibrationSpec& c, const std::string& out_dir, const std::string& cache_dir, int jobs, bool progress,
         const ExecutorOptions& executor)
        : c_(c), out_(out_dir), cache_(cache_dir), progress_(progress), executor_(executor) {
        const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
        const int cores = online > 0 ? static_cast<int>(online) : 1;
        jobs_ = jobs > 0 ? jobs : cores;
        threads_ = std::max(1, cores / jobs_);
        reuse_ = c.reuse_specimens && c.packing_independent();
    }
    bool reuse() const { return reuse_; }
    int jobs() const { return jobs_; }

    /// The case text of one test of a task (validated by the caller through parse_lab_case).
    std::string case_text(const PointTask& t, const std::string& test) const {
        toml::table b = parse_toml(c_.base_text.at(test), c_.base_name.at(test));
        for (std::size_t j = 0; j < c_.factors.size(); ++j) set_number(b, c_.factors[j].key, t.values[j], c_.factors[j].integer);
        set_number(b, "genesis.seed", static_cast<double>(t.seed), true);
        if (!b.get_as<toml::table>("output")) b.insert("output", toml::table{});
        b.get_as<toml::table>("output")->insert_or_assign("vtk", false);
        b.get_as<toml::table>("output")->insert_or_assign("plots", false);
        if (reuse_) {
            // The seed's packed, bonded specimen, with this run's material.
            b.erase("genesis");
            toml::table material;
            // The material rows of the parameter table, and the base's run choices go along; a parallel bond's
            // linear part is the specimen's.
            if (toml::table* fj = b.get_as<toml::table>("flat_joint")) {
                for (const FlatJointParameter& q : flat_joint_parameters())
                    if (q.material || q.kind == FlatJointParameter::Kind::Choice)
                        if (const toml::node* n = fj->get(q.key)) material.insert(q.key, *n);
                b.insert_or_assign("flat_joint", material);
            } else if (toml::table* pb = b.get_as<toml::table>("parallel_bond")) {
                for (const ParallelBondParameter& q : parallel_bond_parameters())
                    if (q.material)
                        if (const toml::node* n = pb->get(q.key)) material.insert(q.key, *n);
                b.insert_or_assign("parallel_bond", material);
                b.erase("linear");
            }
            b.get_as<toml::table>("test")->insert_or_assign("specimen_file", fs::absolute(specimen_path(test, t.seed)).string());
        }
        std::ostringstream os;
        os << "# Written by crushlab calibrate (" << c_.path << "): " << t.label << ", " << test << ", seed " << t.seed << "\n"
           << b << "\n";
        return os.str();
    }

    /// Runs every task; done(i, outcome) as each finishes (in finishing order). Throws RunInterrupted
    /// after a signal, once every run has stopped (they checkpoint).
    void run(const std::vector<PointTask>& tasks, const std::function<void(std::size_t, const PointOutcome&)>& done) {
        if (tasks.empty()) return;
        std::vector<Job> queue;
        for (std::size_t i = 0; i < tasks.size(); ++i)
            for (const auto& test : c_.tests) queue.push_back({i, test});
        std::vector<PointOutcome> outcome(tasks.size());
        std::vector<int> left(tasks.size(), static_cast<int>(c_.tests.size()));
        for (auto& o : outcome) o.responses.assign(calibration_responses().size(), std::numeric_limits<double>::quiet_NaN());
        std::size_t finished_jobs = 0;
        const auto start = std::chrono::steady_clock::now();
        // One test of a task has ended with exit status code (-1: without one, for the cause given).
        const auto ended = [&](std::size_t q, int code, double wall, const std::string& cause) {
            const Job& job = queue[q];
            ++finished_jobs;
            PointOutcome& o = outcome[job.task];
            o.wall_seconds += wall;
            collect(tasks[job.task], job.test, code, cause, o);
            if (--left[job.task] > 0) return;
            done(job.task, o);
            if (progress_) {
                const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                const double eta = t / static_cast<double>(finished_jobs) * static_cast<double>(queue.size() - finished_jobs);
                std::fprintf(stderr, "[%s] %s seed %llu: %s%s | %zu of %zu tests done, ETA %s\n", format_duration(t).c_str(),
                             tasks[job.task].label.c_str(), static_cast<unsigned long long>(tasks[job.task].seed),
                             o.status.c_str(), describe(o).c_str(), finished_jobs, queue.size(), format_duration(eta).c_str());
            }
        };
        if (executor_.kind == "slurm") run_slurm(tasks, queue, ended);
        else run_local(tasks, queue, ended);
    }

    bool slurm() const { return executor_.kind == "slurm"; }
    const ExecutorOptions& executor() const { return executor_; }

private:
    struct Job { std::size_t task; std::string test; };
    using Ended = std::function<void(std::size_t, int, double, const std::string&)>;

    /// Child processes of this binary, jobs_ at a time.
    void run_local(const std::vector<PointTask>& tasks, const std::vector<Job>& queue, const Ended& ended) {
        std::set<std::uint64_t> seeds;
        for (const auto& t : tasks) seeds.insert(t.seed);
        if (reuse_)
            for (std::uint64_t s : seeds)
                for (const auto& test : c_.tests) ensure_specimen(test, s);
        std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
        std::size_t next = 0;
        g_calibration_signal = 0;
        StopSignals signals(note_calibration_signal);  // waitpid returns on a signal
        const auto restore = [&] { signals.restore(); };
        try {
            while (next < queue.size() || !running.empty()) {
                while (g_calibration_signal == 0 && next < queue.size() && static_cast<int>(running.size()) < jobs_) {
                    const Job& j = queue[next];
                    running[launch(tasks[j.task], j.test)] = {next++, std::chrono::steady_clock::now()};
                }
                if (g_calibration_signal != 0)
                    for (auto& [pid, job] : running) ::kill(pid, g_calibration_signal);
                int status = 0;
                const pid_t pid = ::waitpid(-1, &status, 0);
                if (pid < 0) continue;  // a signal: forward it above, then wait again
                const auto it = running.find(pid);
                if (it == running.end()) continue;
                const std::size_t q = it->second.first;
                const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
                running.erase(it);
                const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
                if (code == 130 || code == 143 || g_calibration_signal != 0) continue;  // interrupted: it resumes later
                ended(q, code, wall, "");
            }
        } catch (...) {
            restore();
            throw;
        }
        restore();
        if (g_calibration_signal != 0) throw RunInterrupted(g_calibration_signal, 0);
    }

    /// A genesis job array for the missing specimens, then one job array per test (slurm_executor.hpp).
    /// The runs' folders are written by their tasks only; a test already complete is taken as it is.
    void run_slurm(const std::vector<PointTask>& tasks, const std::vector<Job>& queue, const Ended& ended) {
        std::vector<SlurmItem> items;
        std::vector<std::size_t> job_of;  // per item: its queue entry, or npos for a specimen
        constexpr std::size_t kSpecimen = static_cast<std::size_t>(-1);
        if (reuse_) {
            std::set<std::uint64_t> seeds;
            for (const auto& t : tasks) seeds.insert(t.seed);
            for (std::uint64_t s : seeds)
                for (const auto& test : c_.tests) {
                    const fs::path p = specimen_path(test, s);
                    if (fs::exists(p)) {
                        try {
                            (void)read_specimen(p.string());
                            continue;
                        } catch (const std::exception&) {  // damaged: built again
                        }
                    }
                    items.push_back({"specimens/" + p.stem().string(), "genesis", base_case_text(test, s), true, balls_of(test), true});
                    job_of.push_back(kSpecimen);
                }
        }
        for (std::size_t q = 0; q < queue.size(); ++q) {
            const PointTask& t = tasks[queue[q].task];
            const std::string& test = queue[q].test;
            const fs::path summary = fs::path(out_) / "runs" / t.label / test / "summary.json";
            if (fs::exists(summary)) {
                try {
                    const nlohmann::json j = nlohmann::json::parse(read_file(summary.string()));
                    if (j.value("status", "") == "complete") {
                        ended(q, 0, j.value("wall_seconds", 0.0), "");  // finished earlier
                        continue;
                    }
                } catch (const std::exception&) {
                }
            }
            items.push_back({"runs/" + t.label + "/" + test, test, case_text(t, test), false, balls_of(test), !t.retry});
            job_of.push_back(q);
        }
        run_on_slurm(items, out_, cache_, executor_, progress_, [&](std::size_t i, const SlurmEnd& e) {
            if (job_of[i] != kSpecimen) ended(job_of[i], e.code, e.wall_seconds, e.cause);
            else if (e.code != 0 && progress_)
                std::fprintf(stderr, "slurm: the genesis of %s failed: %s\n", items[i].name.c_str(),
                             e.cause.empty() ? ("exit status " + std::to_string(e.code) + ", see " + items[i].name + ".log").c_str()
                                             : e.cause.c_str());
        });
    }

    /// The base case of a test with a genesis seed: what its shared specimen is built from.
    std::string base_case_text(const std::string& test, std::uint64_t seed) const {
        toml::table b = parse_toml(c_.base_text.at(test), c_.base_name.at(test));
        set_number(b, "genesis.seed", static_cast<double>(seed), true);
        std::ostringstream os;
        os << b;
        return os.str();
    }

    /// The estimated ball count of a test's specimen (the base case's vessel and ball sizes).
    double balls_of(const std::string& test) const {
        const LabCase lc = parse_lab_case(base_case_text(test, 1), c_.base_name.at(test));
        return lc.genesis ? estimated_ball_count(lc.genesis->vessel, lc.genesis->ball_diameter_min_m, lc.genesis->ball_diameter_max_m)
                          : 0.0;
    }

    fs::path specimen_path(const std::string& test, std::uint64_t seed) const {
        return fs::path(out_) / "specimens" / (test + "_seed" + std::to_string(seed) + ".clb");
    }

    /// Builds (or finds) the bonded specimen of a test and seed with the base material.
    void ensure_specimen(const std::string& test, std::uint64_t seed) {
        const fs::path p = specimen_path(test, seed);
        if (fs::exists(p)) {
            try {
                (void)read_specimen(p.string());
                return;
            } catch (const std::exception&) {  // damaged: build it again
            }
        }
        fs::create_directories(p.parent_path());
        const LabCase lc = parse_lab_case(base_case_text(test, seed), c_.base_name.at(test));
        if (progress_) std::fprintf(stderr, "specimen for %s, seed %llu (base material; each run then sets its own)...\n",
                                    test.c_str(), static_cast<unsigned long long>(seed));
        bool from_cache = false;
        const Specimen s = obtain_specimen(*lc.genesis, cache_, {}, from_cache);
        write_specimen(p.string(), s);
        if (progress_) std::fprintf(stderr, "  %s: %zu balls, %zu %s (%s)\n", p.string().c_str(), s.balls.size(), specimen_bond_count(s),
                                    s.model == BondedModel::FlatJoint ? "joints" : "parallel bonds", from_cache ? "from the cache" : "built now");
    }

    pid_t launch(const PointTask& t, const std::string& test) {
        const fs::path dir = fs::path(out_) / "runs" / t.label;
        fs::create_directories(dir);
        const std::string case_path = (dir / (test + ".toml")).string();
        write_file_atomic(case_path, case_text(t, test));
        const std::string run_dir = (dir / test).string(), log = (dir / (test + ".log")).string();
        std::vector<std::string> args{"crushlab", "run", case_path, "--out", run_dir, "--threads", std::to_string(threads_),
                                      "--resume", "--quiet"};
        if (!cache_.empty()) args.insert(args.end(), {"--cache", cache_});
        const pid_t parent = ::getpid();
        std::fflush(nullptr);
        const pid_t pid = ::fork();
        if (pid < 0) throw std::runtime_error("cannot start a run: fork failed");
        if (pid == 0) {
            // The inherited handlers would swallow a signal until exec: back to the defaults first, then
            // ask for SIGTERM when the calibration dies (its runs checkpoint and stop).
            ::signal(SIGINT, SIG_DFL);
            ::signal(SIGTERM, SIG_DFL);
            ::prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (::getppid() != parent) ::_exit(143);
            const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
            if (fd >= 0) {
                ::dup2(fd, 1);
                ::dup2(fd, 2);
            }
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execv(run_executable().c_str(), argv.data());
            ::_exit(127);
        }
        return pid;
    }

    void collect(const PointTask& t, const std::string& test, int code, const std::string& cause, PointOutcome& o) const {
        const fs::path summary = fs::path(out_) / "runs" / t.label / test / "summary.json";
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(read_file(summary.string()));
        } catch (const std::exception&) {
        }
        if (code == 0 && cause.empty() && j.value("status", "") == "complete") {
            const auto get = [&](const char* key) { return j.contains(key) ? j[key].get<double>() : std::numeric_limits<double>::quiet_NaN(); };
            const auto& names = calibration_responses();
            for (std::size_t k = 0; k < names.size(); ++k)
                if (test_of_response(names[k]) == test) o.responses[k] = get(names[k].c_str());
            return;
        }
        std::string why = !cause.empty() ? cause : j.contains("reason") && j["reason"].is_string() ? j["reason"].get<std::string>() : "";
        if (why.empty()) why = "exit status " + std::to_string(code) + ", see runs/" + t.label + "/" + test + ".log";
        const std::string s = std::string(code == 3 ? "failed" : code == 2 ? "refused" : "failed") + " (" + test + "): " + why;
        o.status = o.status == "complete" ? s : o.status + "; " + s;
    }

    static std::string describe(const PointOutcome& o) {
        std::string s;
        const auto& r = o.responses;
        if (std::isfinite(r[0])) s += fmt(" UCS %.2f MPa", r[0] * 1e-6);
        if (std::isfinite(r[1])) s += fmt(", E %.3g GPa", r[1] * 1e-9);
        if (std::isfinite(r[2])) s += fmt(", nu %.3f", r[2]);
        if (std::isfinite(r[3])) s += fmt(", sigma_t %.3g MPa", r[3] * 1e-6);
        return s;
    }

    const CalibrationSpec& c_;
    std::string out_, cache_;
    bool progress_ = true;
    ExecutorOptions executor_;
    int jobs_ = 1, threads_ = 1;
    bool reuse_ = false;
};

PointRunner::PointRunner(const CalibrationSpec& c, const std::string& out_dir, const std::string& cache_dir, int jobs, bool progress,
                         const ExecutorOptions& executor)
    : impl_(std::make_unique<Impl>(c, out_dir, cache_dir, jobs, progress, executor)) {}
PointRunner::~PointRunner() = default;
bool PointRunner::reuse() const { return impl_->reuse(); }
int PointRunner::jobs() const { return impl_->jobs(); }
std::string PointRunner::describe_executor() const {
    return impl_->slurm() ? std::string("through Slurm") : std::to_string(impl_->jobs()) + " parallel jobs";
}
void PointRunner::check_executor() const {
    if (impl_->slurm()) check_slurm(impl_->executor());
}
std::string PointRunner::case_text(const PointTask& t, const std::string& test) const { return impl_->case_text(t, test); }
void PointRunner::run(const std::vector<PointTask>& tasks, const std::function<void(std::size_t, const PointOutcome&)>& done) {
    impl_->run(tasks, done);
}

/// Prepares an output folder: refused when it has content (unless replace or resume); the calibration
/// file is stored there and a resumed one must be the same text.
void prepare_output(const std::string& dir, ExistingRun policy, const std::string& marker, const CalibrationSpec& c) {
    const fs::path d(dir);
    if (fs::exists(d) && !fs::is_empty(d)) {
        if (policy == ExistingRun::Refuse)
            throw InputError(dir, 0, "", "is not empty: give --resume to continue it or --force to replace it");
        if (!fs::exists(d / marker))
            throw InputError(dir, 0, "", "is not a crushlab " + marker.substr(10) + " folder (no " + marker + "): not touched");
        if (policy == ExistingRun::Replace) {
            fs::remove_all(d);
        } else {
            const std::string stored = fs::exists(d / "calibration.toml") ? read_file((d / "calibration.toml").string()) : "";
            if (stored != c.text)
                throw InputError(c.path, 0, "", "differs from the calibration file this folder was started with (" +
                                                   (d / "calibration.toml").string() + "): use --force to start again");
        }
    }
    fs::create_directories(d);
    write_file_atomic((d / marker).string(), "");
    write_file_atomic((d / "calibration.toml").string(), c.text);
}

void make_plots(const std::string& dir, bool progress) {
    if (!run_plot_script("plot_calibration.py", {dir}, progress) && progress)
        std::fprintf(stderr, "crushlab: no plots (tools/plot_calibration.py or matplotlib missing)\n");
}

RunsTable empty_table(const CalibrationSpec& c) {
    RunsTable t;
    for (const auto& f : c.factors) t.factors.push_back(f.key);
    t.responses = calibration_responses();
    return t;
}

void validate_cases(const PointRunner& runner, const CalibrationSpec& c, const std::vector<PointTask>& tasks) {
    for (const auto& t : tasks)
        for (const auto& test : c.tests) {
            try {
                (void)parse_lab_case(runner.case_text(t, test), c.path);
            } catch (const InputError& e) {
                throw InputError(c.path, 0, "", t.label + " (" + test + ") makes an invalid case: " + e.what());
            }
        }
}

void say_reuse(const PointRunner& runner, const CalibrationSpec& c, bool progress) {
    if (!progress) return;
    if (runner.reuse())
        std::fprintf(stderr, "one bonded specimen per test and seed, built with the base material; every run overrides its "
                             "stored material with the run's (the linear contacts follow E*, kappa*, mu)\n");
    else if (c.reuse_specimens)
        std::fprintf(stderr, "a factor changes the packing (not a flat-joint material key): every run builds its own "
                             "specimen (cached)\n");
}

}  // namespace crushlab::calibration_detail

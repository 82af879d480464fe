#include "app/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/analyze.hpp"
#include "app/embedded.hpp"
#include "app/paper.hpp"
#include "app/progress.hpp"
#include "app/run_lab.hpp"
#include "calibration/design.hpp"
#include "calibration/fit.hpp"
#include "calibration/runs_anova.hpp"
#include "calibration/runs_table.hpp"
#include "core/error.hpp"
#include "io/binary_archive.hpp"
#include "io/lab_case.hpp"
#include "io/specimen_cache.hpp"
#include "io/specimen_file.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {
namespace fs = std::filesystem;

namespace {

const char* const kMaterialKeys[] = {"effective_modulus_pa",     "stiffness_ratio",  "friction",
                                     "bond_tensile_strength_pa", "bond_cohesion_pa", "bond_friction_angle_deg"};

bool is_material_key(const std::string& key) {
    for (const char* k : kMaterialKeys)
        if (key == std::string("flat_joint.") + k) return true;
    return false;
}

/// The test whose summary carries a response.
std::string test_of_response(const std::string& r) { return r == "tensile_strength_pa" ? "brazilian" : "ucs"; }

std::vector<std::string> split_path(const std::string& key) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(key);
    while (std::getline(in, part, '.')) parts.push_back(part);
    return parts;
}

/// The table holding the last part of key in root (nullptr if a part is missing or not a table).
toml::table* parent_table(toml::table& root, const std::vector<std::string>& parts) {
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        t = t->get_as<toml::table>(parts[i]);
        if (!t) return nullptr;
    }
    return t;
}

void set_number(toml::table& root, const std::string& key, double value, bool integer) {
    const auto parts = split_path(key);
    toml::table* t = parent_table(root, parts);
    if (!t) throw std::logic_error("no table for " + key);
    if (integer) t->insert_or_assign(parts.back(), static_cast<std::int64_t>(std::llround(value)));
    else t->insert_or_assign(parts.back(), value);
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

bool CalibrationSpec::packing_independent() const {
    return std::all_of(factors.begin(), factors.end(), [](const CalibrationFactor& f) { return is_material_key(f.key); });
}

CalibrationSpec parse_calibration(const std::string& text, const std::string& path) {
    const toml::table root = parse_toml(text, path);
    TableReader top(root, path, "");
    CalibrationSpec c;
    c.path = path;
    c.text = text;
    c.title = top.string_or("title", "");

    if (const toml::table* d = top.table("design")) {
        TableReader r(*d, path, "design");
        c.design = r.string_or("array", "L27", orthogonal_array_names());
        c.alpha = r.number_or("alpha", 0.05, {0.0, 1.0, true, true});
        c.reuse_specimens = r.boolean_or("reuse_specimens", true);
        if (r.has("seeds")) {
            const auto seeds = r.numbers_or("seeds", {}, Range::non_negative());
            if (seeds.empty()) r.fail("seeds", r.node("seeds"), "must hold at least one seed");
            c.seeds.clear();
            for (double s : seeds) {
                if (s != std::floor(s) || s > 9e15) r.fail("seeds", r.node("seeds"), "must be whole numbers >= 0");
                if (std::find(c.seeds.begin(), c.seeds.end(), static_cast<std::uint64_t>(s)) != c.seeds.end())
                    r.fail("seeds", r.node("seeds"), "holds a seed twice");
                c.seeds.push_back(static_cast<std::uint64_t>(s));
            }
        }
        if (r.has("tests")) {
            c.tests = r.strings_or("tests");
            if (c.tests.empty()) r.fail("tests", r.node("tests"), "must name at least one of \"ucs\", \"brazilian\"");
            for (const auto& t : c.tests)
                if (t != "ucs" && t != "brazilian")
                    r.fail("tests", r.node("tests"), "may hold \"ucs\" and \"brazilian\" (got \"" + t + "\")");
        }
        r.finish();
    }

    // The base cases: the built-in paper cases unless a file is named (relative to the calibration file).
    std::map<std::string, std::string> base_file;
    const toml::table* base_material = nullptr;
    if (const toml::table* b = top.table("base")) {
        TableReader r(*b, path, "base");
        for (const char* t : {"ucs", "brazilian"}) {
            const std::string f = r.string_or(t, "");
            if (!f.empty()) base_file[t] = f;
        }
        base_material = r.table("flat_joint");
        r.finish();
        if (base_material) {
            TableReader m(*base_material, path, "base.flat_joint");
            for (const char* k : kMaterialKeys)
                if (m.has(k)) m.number(k, Range::non_negative());
            m.finish();
        }
    }
    std::map<std::string, double> sizes;
    if (const toml::table* s = top.table("specimen")) {
        TableReader r(*s, path, "specimen");
        for (const char* k : {"ucs_diameter_m", "ucs_height_m", "brazilian_diameter_m", "brazilian_height_m"})
            if (r.has(k)) sizes[k] = r.number(k, Range::positive());
        r.finish();
    }
    for (const std::string& t : {std::string("ucs"), std::string("brazilian")}) {
        std::string base;
        if (base_file.count(t)) {
            fs::path p(base_file[t]);
            if (p.is_relative()) p = fs::path(path).parent_path() / p;
            if (!fs::is_regular_file(p))
                throw InputError(path, 0, "base." + t, p.string() + " is not a case file (no such regular file)");
            base = read_file(p.string());
            c.base_name[t] = p.string();
        } else {
            base = paper_case_text(t, false);
            c.base_name[t] = "built-in examples/gypsum/" + t + ".toml";
        }
        // Apply [specimen] sizes and [base.flat_joint] now, so that every later check sees the real base.
        toml::table b = parse_toml(base, c.base_name[t]);
        if (!b.get_as<toml::table>("genesis") || !b.get_as<toml::table>("flat_joint"))
            throw InputError(path, 0, "base." + t, c.base_name[t] + " must build its specimen ([genesis] and [flat_joint])");
        for (const char* dim : {"diameter_m", "height_m"})
            if (const auto it = sizes.find(t + "_" + dim); it != sizes.end()) set_number(b, std::string("genesis.") + dim, it->second, false);
        if (base_material)
            for (auto&& [k, v] : *base_material) set_number(b, "flat_joint." + std::string(k.str()), *v.value<double>(), false);
        std::ostringstream os;
        os << b;
        c.base_text[t] = os.str();
        const LabCase lc = parse_lab_case(c.base_text[t], c.base_name[t]);  // refuses a bad base now
        if (lab_test_name(lc.test.kind) != t)
            throw InputError(path, 0, "base." + t, c.base_name[t] + " is not a " + t + " case");
    }

    const OrthogonalArray array = orthogonal_array(c.design);
    const auto factors = top.tables("factor");
    if (factors.empty()) top.fail("factor", nullptr, "is required: one [[factor]] table per factor (key, levels)");
    if (factors.size() > array.columns())
        top.fail("factor", top.node("factor"), "has " + std::to_string(factors.size()) + " factors, more than the " +
                                                   std::to_string(array.columns()) + " columns of design " + c.design +
                                                   (c.design == "L27" ? "" : " (L27 takes 6, L18 7, L9 4)"));
    const toml::table base_ucs = parse_toml(c.base_text["ucs"], c.base_name["ucs"]);
    for (std::size_t i = 0; i < factors.size(); ++i) {
        TableReader r(*factors[i], path, "factor[" + std::to_string(i) + "]");
        CalibrationFactor f;
        f.key = r.string("key");
        const toml::node* at = base_ucs.at_path(f.key).node();
        if (!at || !at->is_number())
            r.fail("key", r.node("key"), "'" + f.key + "' is not a number key of the base case (a factor is a case-file key path, "
                                         "e.g. flat_joint.effective_modulus_pa)");
        for (const auto& other : c.factors)
            if (other.key == f.key) r.fail("key", r.node("key"), "'" + f.key + "' is a factor twice");
        f.integer = at->is_integer();
        f.label = r.string_or("label", split_path(f.key).back());
        f.levels = r.numbers_or("levels", {}, Range::any());
        if (f.levels.size() != 3)
            r.fail("levels", r.node("levels"), "must hold 3 values (the design is three-level), got " + std::to_string(f.levels.size()));
        for (double v : f.levels)
            if (!(v > 0)) r.fail("levels", r.node("levels"), "must be > 0 (the fit works on logarithms)");
        const auto [lo, hi] = std::minmax_element(f.levels.begin(), f.levels.end());
        f.fit_min = r.number_or("fit_min", *lo / 2, Range::positive());
        f.fit_max = r.number_or("fit_max", f.key == "flat_joint.bond_friction_angle_deg" ? std::min(*hi * 2, 80.0) : *hi * 2,
                                Range::positive());
        if (f.fit_max <= f.fit_min) r.fail("fit_max", r.node("fit_max"), "must be > fit_min");
        r.finish();
        c.factors.push_back(f);
    }

    // Targets: those [targets] lists, or without it the paper's laboratory Table 1 for every response the
    // tests measure; tolerances 2 %, and ±0.01 for ν.
    const std::vector<double> lab{41.49e6, 7.17e9, 0.31, 2.84e6};
    const std::vector<double> tol{0.02, 0.02, 0.01, 0.02};
    const toml::table* tt = top.table("targets");
    std::optional<TableReader> tr;
    if (tt) tr.emplace(*tt, path, "targets");
    for (std::size_t k = 0; k < calibration_responses().size(); ++k) {
        const std::string& name = calibration_responses()[k];
        const std::string tk = name == "poisson_ratio" ? "poisson_ratio_tolerance" : name.substr(0, name.rfind('_')) + "_tolerance";
        if (tr && !tr->has(name)) {
            if (tr->has(tk)) tr->fail(tk, tr->node(tk), "is given without the target " + name);
            continue;
        }
        const bool measured = std::find(c.tests.begin(), c.tests.end(), test_of_response(name)) != c.tests.end();
        if (!measured) {
            if (tr) tr->fail(name, tr->node(name), "is not measured by the tests of [design] (" + test_of_response(name) + " is needed)");
            continue;
        }
        c.target_keys.push_back(name);
        c.absolute.push_back(name == "poisson_ratio");
        c.target_values.push_back(tr ? tr->number(name, Range::positive()) : lab[k]);
        c.tolerances.push_back(tr ? tr->number_or(tk, tol[k], Range::positive()) : tol[k]);
    }
    if (tr) tr->finish();
    if (const toml::table* f = top.table("fit")) {
        TableReader r(*f, path, "fit");
        c.fit_max_runs = static_cast<int>(r.integer_or("max_runs", 16, 1, 1000));
        for (const char* key : {"seeds", "confirm_seeds"}) {
            if (!r.has(key)) continue;
            auto& list = std::string(key) == "seeds" ? c.fit_seeds : c.confirm_seeds;
            list.clear();
            for (double s : r.numbers_or(key, {}, Range::non_negative())) {
                if (s != std::floor(s) || s > 9e15) r.fail(key, r.node(key), "must be whole numbers >= 0");
                list.push_back(static_cast<std::uint64_t>(s));
            }
            if (list.empty()) r.fail(key, r.node(key), "must hold at least one seed");
        }
        r.finish();
    }
    top.finish();
    return c;
}

namespace {

// ---------------------------------------------------------------------------------------------------
// Running points: each (point, seed) runs the calibration's tests as child processes of this binary.

volatile std::sig_atomic_t g_calibration_signal = 0;
extern "C" void note_calibration_signal(int sig) { g_calibration_signal = sig; }

struct PointTask {
    std::string label;              ///< its folder under runs/
    std::vector<double> values;     ///< per factor
    std::uint64_t seed = 1;
};

struct PointOutcome {
    std::string status = "complete";
    std::vector<double> responses;  ///< per calibration_responses(); NaN when not measured
    double wall_seconds = 0;
};

class PointRunner {
public:
    PointRunner(const CalibrationSpec& c, const std::string& out_dir, const std::string& cache_dir, int jobs, bool progress)
        : c_(c), out_(out_dir), cache_(cache_dir), progress_(progress) {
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
            toml::table* fj = b.get_as<toml::table>("flat_joint");
            toml::table material;
            for (const char* k : kMaterialKeys)
                if (const toml::node* n = fj->get(k)) material.insert(k, *n);
            b.insert_or_assign("flat_joint", material);
            b.get_as<toml::table>("test")->insert_or_assign("specimen_file", fs::absolute(specimen_path(test, t.seed)).string());
        }
        std::ostringstream os;
        os << "# Written by crushlab calibrate (" << c_.path << "): " << t.label << ", " << test << ", seed " << t.seed << "\n"
           << b << "\n";
        return os.str();
    }

    /// Runs every task; done(i, outcome) as each finishes (in finishing order). Throws RunInterrupted
    /// after a signal, once every child has stopped (they checkpoint).
    void run(const std::vector<PointTask>& tasks, const std::function<void(std::size_t, const PointOutcome&)>& done) {
        if (tasks.empty()) return;
        std::set<std::uint64_t> seeds;
        for (const auto& t : tasks) seeds.insert(t.seed);
        if (reuse_)
            for (std::uint64_t s : seeds)
                for (const auto& test : c_.tests) ensure_specimen(test, s);
        struct Job { std::size_t task; std::string test; };
        std::vector<Job> queue;
        for (std::size_t i = 0; i < tasks.size(); ++i)
            for (const auto& test : c_.tests) queue.push_back({i, test});
        std::vector<PointOutcome> outcome(tasks.size());
        std::vector<int> left(tasks.size(), static_cast<int>(c_.tests.size()));
        for (auto& o : outcome) o.responses.assign(calibration_responses().size(), std::numeric_limits<double>::quiet_NaN());
        std::map<pid_t, std::pair<Job, std::chrono::steady_clock::time_point>> running;
        std::size_t next = 0, finished_jobs = 0;
        const auto start = std::chrono::steady_clock::now();
        g_calibration_signal = 0;
        struct sigaction sa {}, old_int {}, old_term {};
        sa.sa_handler = note_calibration_signal;  // no SA_RESTART: waitpid returns on a signal
        sigemptyset(&sa.sa_mask);
        ::sigaction(SIGINT, &sa, &old_int);
        ::sigaction(SIGTERM, &sa, &old_term);
        const auto restore = [&] {
            ::sigaction(SIGINT, &old_int, nullptr);
            ::sigaction(SIGTERM, &old_term, nullptr);
        };
        try {
            while (next < queue.size() || !running.empty()) {
                while (g_calibration_signal == 0 && next < queue.size() && static_cast<int>(running.size()) < jobs_) {
                    const Job& j = queue[next++];
                    running[launch(tasks[j.task], j.test)] = {j, std::chrono::steady_clock::now()};
                }
                if (g_calibration_signal != 0)
                    for (auto& [pid, job] : running) ::kill(pid, g_calibration_signal);
                int status = 0;
                const pid_t pid = ::waitpid(-1, &status, 0);
                if (pid < 0) continue;  // a signal: forward it above, then wait again
                const auto it = running.find(pid);
                if (it == running.end()) continue;
                const Job job = it->second.first;
                const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
                running.erase(it);
                const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
                if (code == 130 || code == 143 || g_calibration_signal != 0) continue;  // interrupted: it resumes later
                ++finished_jobs;
                PointOutcome& o = outcome[job.task];
                o.wall_seconds += wall;
                collect(tasks[job.task], job.test, code, o);
                if (--left[job.task] == 0) {
                    done(job.task, o);
                    if (progress_) {
                        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                        const double eta = t / static_cast<double>(finished_jobs) * static_cast<double>(queue.size() - finished_jobs);
                        std::fprintf(stderr, "[%s] %s seed %llu: %s%s | %zu of %zu tests done, ETA %s\n", format_duration(t).c_str(),
                                     tasks[job.task].label.c_str(), static_cast<unsigned long long>(tasks[job.task].seed),
                                     o.status.c_str(), describe(o).c_str(), finished_jobs, queue.size(),
                                     format_duration(eta).c_str());
                    }
                }
            }
        } catch (...) {
            restore();
            throw;
        }
        restore();
        if (g_calibration_signal != 0) throw RunInterrupted(g_calibration_signal, 0);
    }

private:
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
        toml::table b = parse_toml(c_.base_text.at(test), c_.base_name.at(test));
        set_number(b, "genesis.seed", static_cast<double>(seed), true);
        std::ostringstream os;
        os << b;
        const LabCase lc = parse_lab_case(os.str(), c_.base_name.at(test));
        if (progress_) std::fprintf(stderr, "specimen for %s, seed %llu (base material; each run then sets its own)...\n",
                                    test.c_str(), static_cast<unsigned long long>(seed));
        bool from_cache = false;
        const Specimen s = obtain_specimen(*lc.genesis, cache_, {}, from_cache);
        write_specimen(p.string(), s);
        if (progress_) std::fprintf(stderr, "  %s: %zu balls, %zu joints (%s)\n", p.string().c_str(), s.balls.size(),
                                    s.joints.size(), from_cache ? "from the cache" : "built now");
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
            ::execv("/proc/self/exe", argv.data());
            ::_exit(127);
        }
        return pid;
    }

    void collect(const PointTask& t, const std::string& test, int code, PointOutcome& o) const {
        const fs::path summary = fs::path(out_) / "runs" / t.label / test / "summary.json";
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(read_file(summary.string()));
        } catch (const std::exception&) {
        }
        if (code == 0 && j.value("status", "") == "complete") {
            const auto get = [&](const char* key) { return j.contains(key) ? j[key].get<double>() : std::numeric_limits<double>::quiet_NaN(); };
            const auto& names = calibration_responses();
            for (std::size_t k = 0; k < names.size(); ++k)
                if (test_of_response(names[k]) == test) o.responses[k] = get(names[k].c_str());
            return;
        }
        std::string why = j.contains("reason") && j["reason"].is_string() ? j["reason"].get<std::string>() : "";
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
    int jobs_ = 1, threads_ = 1;
    bool reuse_ = false;
};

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

}  // namespace

int calibrate_command(const CalibrateOptions& o) {
    const CalibrationSpec c = parse_calibration(read_file(o.file), o.file);
    const OrthogonalArray array = orthogonal_array(c.design);
    std::vector<PointTask> all;
    std::vector<std::vector<int>> levels;
    for (std::size_t r = 0; r < array.runs(); ++r)
        for (std::uint64_t seed : c.seeds) {
            PointTask t;
            char label[32];
            std::snprintf(label, sizeof label, "run%02zu_seed%llu", r + 1, static_cast<unsigned long long>(seed));
            t.label = label;
            t.seed = seed;
            std::vector<int> l;
            for (std::size_t j = 0; j < c.factors.size(); ++j) {
                l.push_back(array.level[r][j] + 1);
                t.values.push_back(c.factors[j].levels[static_cast<std::size_t>(array.level[r][j])]);
            }
            all.push_back(t);
            levels.push_back(l);
        }
    PointRunner runner(c, o.out_dir, o.cache_dir, o.jobs, o.progress);
    validate_cases(runner, c, all);  // every case of the design is valid before anything is written
    prepare_output(o.out_dir, o.existing, ".crushlab-calibration", c);
    const std::string runs_path = (fs::path(o.out_dir) / "runs.csv").string();

    RunsTable table = empty_table(c);
    if (o.existing == ExistingRun::Resume && fs::exists(runs_path)) table = read_runs_csv(runs_path);
    const auto run_of = [&](std::size_t i) { return static_cast<int>(i / c.seeds.size()) + 1; };
    std::vector<PointTask> todo;
    std::vector<std::size_t> todo_index;
    for (std::size_t i = 0; i < all.size(); ++i) {
        const RunsRow* row = table.find(run_of(i), all[i].seed);
        if (row && (row->status == "complete" || !o.retry_failed)) continue;
        todo.push_back(all[i]);
        todo_index.push_back(i);
    }
    if (o.progress) {
        std::fprintf(stderr, "crushlab calibrate: design %s, %zu factors, %zu runs x %zu seed(s), tests:", c.design.c_str(),
                     c.factors.size(), array.runs(), c.seeds.size());
        for (const auto& t : c.tests) std::fprintf(stderr, " %s", t.c_str());
        std::fprintf(stderr, "; %zu to run (%zu done), %d parallel jobs\n", todo.size(), all.size() - todo.size(), runner.jobs());
    }
    say_reuse(runner, c, o.progress);
    const auto start = std::chrono::steady_clock::now();
    runner.run(todo, [&](std::size_t k, const PointOutcome& out) {
        const std::size_t i = todo_index[k];
        RunsRow row;
        row.run = run_of(i);
        row.seed = all[i].seed;
        row.status = out.status;
        row.factor_value = all[i].values;
        row.factor_level = levels[i];
        row.response = out.responses;
        row.wall_seconds = out.wall_seconds;
        table.rows.push_back(row);
        table.sort_and_deduplicate();
        write_file_atomic(runs_path, runs_csv_text(table));
    });
    table.sort_and_deduplicate();
    write_file_atomic(runs_path, runs_csv_text(table));
    std::size_t failed = 0;
    for (const auto& r : table.rows) failed += r.status != "complete";
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json s{{"status", failed ? "incomplete" : "complete"}, {"design", c.design}, {"runs", array.runs()},
                     {"seeds", c.seeds}, {"failed", failed}, {"wall_seconds_this_session", wall},
                     {"specimens_reused", runner.reuse()}, {"crushlab_version", CRUSHLAB_VERSION}};
    write_file_atomic((fs::path(o.out_dir) / "calibration.json").string(), s.dump(2) + "\n");
    if (failed) {
        std::fprintf(stderr, "crushlab calibrate: %zu of %zu runs failed (runs.csv keeps them with their status); the balanced "
                             "ANOVA needs them: fix the cause and run again with --resume --retry-failed\n", failed, all.size());
        return static_cast<int>(failed);
    }
    const RunsAnova a = analyse_runs(table, c.alpha, runs_path);
    write_anova_outputs(a, table, o.out_dir);
    make_plots(o.out_dir, o.progress);
    if (o.progress) std::fprintf(stderr, "crushlab calibrate: %zu runs in %s; runs.csv, anova.md and plots/ in %s\n", all.size(),
                                 format_duration(wall).c_str(), o.out_dir.c_str());
    return 0;
}

void anova_command(const std::string& runs_csv, const std::string& out_dir, double alpha, bool progress) {
    const RunsTable t = read_runs_csv(runs_csv);
    RunsTable sorted = t;
    sorted.sort_and_deduplicate();
    const RunsAnova a = analyse_runs(sorted, alpha, runs_csv);
    write_anova_outputs(a, sorted, out_dir);
    make_plots(out_dir, progress);
    if (progress) {
        for (const auto& tab : a.tables) {
            std::fprintf(stderr, "%s:", tab.response.c_str());
            for (const auto& f : tab.factors)
                if (f.significant) std::fprintf(stderr, " %s (F %.3g)", f.factor.c_str(), f.f);
            std::fprintf(stderr, "%s\n", std::none_of(tab.factors.begin(), tab.factors.end(), [](const AnovaRow& f) { return f.significant; })
                                             ? " no significant factor" : "");
        }
        std::fprintf(stderr, "crushlab anova: anova.md, anova_<response>.csv/.md and anova.json in %s\n", out_dir.c_str());
    }
}

int fit_command(const FitOptions& o) {
    const CalibrationSpec c = parse_calibration(read_file(o.file), o.file);
    std::vector<FitParameter> params;
    const toml::table base = parse_toml(c.base_text.at("ucs"), c.base_name.at("ucs"));
    for (const auto& f : c.factors) {
        const double start = *base.at_path(f.key).node()->value<double>();
        params.push_back({f.key, std::clamp(start, f.fit_min, f.fit_max), f.fit_min, f.fit_max});
    }
    std::vector<FitTarget> targets;
    for (std::size_t k = 0; k < c.target_keys.size(); ++k)
        targets.push_back({c.target_keys[k], c.target_values[k], c.tolerances[k], c.absolute[k]});
    // Design runs to start from: their regression gives the first Jacobian, their best row the start.
    std::vector<FitSample> design;
    // The seed scatter the design measured, per target: the mean over its runs of the standard deviation
    // across seeds (relative to the run's mean for relative targets). No tolerance is tighter than twice it.
    std::vector<double> design_scatter(targets.size(), 0.0);
    if (!o.design_dir.empty()) {
        const RunsTable t = read_runs_csv((fs::path(o.design_dir) / "runs.csv").string());
        for (std::size_t k = 0; k < targets.size(); ++k) {
            const auto it = std::find(t.responses.begin(), t.responses.end(), targets[k].response);
            if (it == t.responses.end()) continue;
            const std::size_t col = static_cast<std::size_t>(it - t.responses.begin());
            std::map<int, std::vector<double>> by_run;
            for (const auto& row : t.rows)
                if (row.status == "complete" && std::isfinite(row.response[col])) by_run[row.run].push_back(row.response[col]);
            double sum = 0;
            std::size_t runs = 0;
            for (const auto& [run, v] : by_run) {
                if (v.size() < 2) continue;
                double m = 0, s2 = 0;
                for (double x : v) m += x;
                m /= static_cast<double>(v.size());
                for (double x : v) s2 += (x - m) * (x - m);
                const double sd_run = std::sqrt(s2 / static_cast<double>(v.size() - 1));
                sum += targets[k].absolute ? sd_run : sd_run / std::abs(m);
                ++runs;
            }
            if (runs) design_scatter[k] = sum / static_cast<double>(runs);
        }
        // One sample per run: the mean over its complete seeds (as the fit's own points are seed means).
        std::map<int, std::pair<FitSample, int>> by_run;
        for (const auto& row : t.rows) {
            if (row.status != "complete") continue;
            auto& [s, count] = by_run[row.run];
            if (count == 0) {
                for (const auto& p : params) {
                    const auto it = std::find(t.factors.begin(), t.factors.end(), p.key);
                    if (it == t.factors.end())
                        throw InputError(o.design_dir + "/runs.csv", 0, p.key, "is a factor of the fit but not a column of the design runs");
                    s.parameters.push_back(row.factor_value[static_cast<std::size_t>(it - t.factors.begin())]);
                }
                s.responses.assign(targets.size(), 0.0);
            }
            for (std::size_t k = 0; k < targets.size(); ++k) {
                const auto it = std::find(t.responses.begin(), t.responses.end(), targets[k].response);
                s.responses[k] += it == t.responses.end() ? NAN : row.response[static_cast<std::size_t>(it - t.responses.begin())];
            }
            ++count;
        }
        for (auto& [run, entry] : by_run) {
            for (double& v : entry.first.responses) v /= entry.second;
            design.push_back(entry.first);
        }
    }
    PointRunner runner(c, o.out_dir, o.cache_dir, o.jobs, o.progress);
    {
        PointTask probe{"probe", {}, c.fit_seeds.front()};
        for (const auto& p : params) probe.values.push_back(p.start);
        validate_cases(runner, c, {probe});
    }
    prepare_output(o.out_dir, o.existing, ".crushlab-fit", c);
    say_reuse(runner, c, o.progress);

    // fit.csv: every point run, as it finishes.
    std::string csv = "evaluation,kind,seeds";
    for (const auto& p : params) csv += "," + p.key;
    for (const auto& t : targets) csv += "," + t.response;
    csv += ",worst_error_to_tolerance\n";
    const std::string csv_path = (fs::path(o.out_dir) / "fit.csv").string();
    int counter = 0;
    std::vector<std::uint64_t> seeds = c.fit_seeds;
    // Runs a batch of points over `seeds`, returning the seed means; every (point, seed) is its own folder,
    // so a resumed fit replays finished runs from their summaries.
    std::vector<std::vector<double>> scatter;  // per point of the last batch: sample std per target
    std::set<std::string> distinct;            // the (point, seed) runs, each counted once
    const auto evaluate = [&](const std::vector<std::vector<double>>& points) {
        std::vector<PointTask> tasks;
        for (const auto& p : points) {
            ++counter;
            // Folders named by the point itself: a point met again (the confirmation of a fitted seed, a
            // resumed fit) finds its finished runs and costs nothing.
            std::string key;
            for (double v : p) key += fmt("%.17g;", v);
            const std::uint64_t h = fnv1a(key.data(), key.size());
            for (std::uint64_t s : seeds) {
                char label[48];
                std::snprintf(label, sizeof label, "point_%012llx_seed%llu", static_cast<unsigned long long>(h & 0xffffffffffffull),
                              static_cast<unsigned long long>(s));
                tasks.push_back({label, p, s});
                distinct.insert(label);
            }
        }
        std::vector<PointOutcome> out(tasks.size());
        runner.run(tasks, [&](std::size_t i, const PointOutcome& r) { out[i] = r; });
        std::vector<std::vector<double>> means;
        scatter.clear();
        for (std::size_t p = 0; p < points.size(); ++p) {
            std::vector<double> m(targets.size(), 0.0), sd(targets.size(), 0.0);
            for (std::size_t t = 0; t < targets.size(); ++t) {
                const std::size_t k = static_cast<std::size_t>(std::find(calibration_responses().begin(), calibration_responses().end(),
                                                                         targets[t].response) - calibration_responses().begin());
                for (std::size_t s = 0; s < seeds.size(); ++s) m[t] += out[p * seeds.size() + s].responses[k];
                m[t] /= static_cast<double>(seeds.size());
                for (std::size_t s = 0; s < seeds.size(); ++s) {
                    const double d = out[p * seeds.size() + s].responses[k] - m[t];
                    sd[t] += d * d;
                }
                sd[t] = seeds.size() > 1 ? std::sqrt(sd[t] / static_cast<double>(seeds.size() - 1)) : 0.0;
            }
            means.push_back(m);
            scatter.push_back(sd);
        }
        return means;
    };
    std::string seeds_text;
    for (std::uint64_t s : seeds) seeds_text += (seeds_text.empty() ? "" : " ") + std::to_string(s);
    const auto observe = [&](const FitIteration& it) {
        csv += std::to_string(it.evaluation) + "," + it.kind + "," + seeds_text;
        for (double p : it.parameters) csv += fmt(",%.17g", p);
        for (double r : it.responses) csv += fmt(",%.17g", r);
        csv += fmt(",%.6g\n", it.worst);
        write_file_atomic(csv_path, csv);
        if (o.progress) {
            std::fprintf(stderr, "fit %s (%d runs):", it.kind.c_str(), it.evaluation);
            for (std::size_t j = 0; j < params.size(); ++j) std::fprintf(stderr, " %s %.4g", c.factors[j].label.c_str(), it.parameters[j]);
            std::fprintf(stderr, " -> worst error %.2f tolerances\n", it.worst);
        }
    };

    FitSettings settings;
    settings.max_evaluations = c.fit_max_runs;
    std::vector<std::vector<double>> jac = fit_regression_jacobian(params, targets, design);
    const FitSample* start = nullptr;
    FitSample best_design;
    if (!design.empty()) {
        double w = std::numeric_limits<double>::infinity();
        for (const auto& s : design)
            if (const double e = fit_worst(targets, s.responses); e < w) w = e, best_design = s;
        if (std::isfinite(w)) start = &best_design;
        if (o.progress) std::fprintf(stderr, "fit: starting from %zu design runs (%s Jacobian), best worst-error %.2f\n", design.size(),
                                     jac.empty() ? "finite-difference" : "regression", w);
    }
    std::vector<FitTarget> iteration_targets = targets;
    for (std::size_t t = 0; t < targets.size(); ++t)
        iteration_targets[t].tolerance = std::max(targets[t].tolerance, 2 * design_scatter[t]);
    if (o.progress && !o.design_dir.empty()) {
        std::fprintf(stderr, "fit: tolerances (the larger of the asked one and twice the design's seed scatter):");
        for (const auto& t : iteration_targets)
            std::fprintf(stderr, " %s %s%.3g%s", t.response.c_str(), t.absolute ? "±" : "", t.absolute ? t.tolerance : 100 * t.tolerance,
                         t.absolute ? "" : " %");
        std::fprintf(stderr, "\n");
    }
    FitResult r = fit_parameters(params, iteration_targets, evaluate, settings, jac, start, observe);

    // Confirmation over several seeds: the seed mean within the tolerance, widened to twice the scatter.
    std::vector<FitTarget> widened = targets;
    std::vector<double> mean, sd;
    bool confirmed = false;
    for (int round = 0; round < 2 && r.worst <= 1.0; ++round) {
        seeds = c.confirm_seeds;
        seeds_text.clear();
        for (std::uint64_t s : seeds) seeds_text += (seeds_text.empty() ? "" : " ") + std::to_string(s);
        mean = evaluate({r.parameters}).front();
        sd = scatter.front();
        for (std::size_t t = 0; t < targets.size(); ++t) {
            const double spread = targets[t].absolute ? 2 * sd[t] : 2 * sd[t] / std::abs(mean[t]);
            widened[t].tolerance = std::max({targets[t].tolerance, spread, 2 * design_scatter[t]});
        }
        FitIteration it{counter, "confirmation", r.parameters, mean, fit_worst(widened, mean)};
        observe(it);
        if (it.worst <= 1.0) {
            confirmed = true;
            break;
        }
        if (round == 1) break;
        // Continue on the seed means (the single-seed fit met a seed's scatter, not the material's).
        FitSample from{r.parameters, mean};
        settings.max_evaluations = std::max(2, c.fit_max_runs / 2);
        r = fit_parameters(params, widened, evaluate, settings, r.jacobian, &from, observe);
        if (r.worst <= 1.0) {
            mean = r.responses;
            confirmed = true;
            break;
        }
    }
    const int runs_used = static_cast<int>(distinct.size());
    nlohmann::json j;
    j["status"] = confirmed ? "fitted" : "not fitted";
    j["reason"] = confirmed ? "the seed mean meets every tolerance" : r.reason;
    j["simulations"] = runs_used;
    j["points"] = counter;
    j["confirm_seeds"] = c.confirm_seeds;
    for (std::size_t p = 0; p < params.size(); ++p)
        j["parameters"][params[p].key] = {{"fitted", r.parameters[p]}, {"start", params[p].start}};
    for (std::size_t t = 0; t < targets.size(); ++t) {
        j["responses"][targets[t].response] = {{"target", targets[t].value}, {"tolerance", widened[t].tolerance},
                                               {"tolerance_asked", targets[t].tolerance}, {"absolute", targets[t].absolute},
                                               {"design_seed_scatter", design_scatter[t]},
                                               {"last_seed_run", r.responses[t]}};
        if (!mean.empty()) {
            j["responses"][targets[t].response]["seed_mean"] = mean[t];
            j["responses"][targets[t].response]["seed_std"] = sd.empty() ? 0.0 : sd[t];
        }
    }
    write_file_atomic((fs::path(o.out_dir) / "fit.json").string(), j.dump(2) + "\n");
    if (o.progress)
        std::fprintf(stderr, "crushlab fit: %s after %d simulations (%d points); fit.csv and fit.json in %s\n",
                     confirmed ? "fitted" : "NOT fitted", runs_used, counter, o.out_dir.c_str());
    return confirmed ? 0 : 1;
}

}  // namespace crushlab

#include "calibration/runs_anova.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/run_directory.hpp"

namespace crushlab {
namespace {

std::string num(double v) {
    if (std::isnan(v)) return "";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

RunsAnova analyse_runs(const RunsTable& t, double alpha, const std::string& path) {
    RunsAnova a;
    int runs = 0;
    std::set<std::uint64_t> seeds;
    for (const auto& r : t.rows) {
        runs = std::max(runs, r.run);
        seeds.insert(r.seed);
    }
    if (runs == 0) throw InputError(path, 0, "", "holds no runs");
    a.runs = static_cast<std::size_t>(runs);
    a.seeds = seeds.size();
    // Every (run, seed) of the design must be there and complete, with the same levels for every seed.
    std::string missing;
    std::size_t missing_count = 0;
    std::map<int, const RunsRow*> first_of_run;
    for (int run = 1; run <= runs; ++run)
        for (std::uint64_t seed : seeds) {
            const RunsRow* r = t.find(run, seed);
            if (r && r->status == "complete") {
                auto [it, inserted] = first_of_run.emplace(run, r);
                if (!inserted && it->second->factor_level != r->factor_level)
                    throw InputError(path, 0, "", "run " + std::to_string(run) + " has different factor levels for seeds " +
                                                      std::to_string(it->second->seed) + " and " + std::to_string(seed));
                continue;
            }
            if (++missing_count <= 12)
                missing += (missing.empty() ? "" : "; ") + std::string("run ") + std::to_string(run) + " seed " +
                           std::to_string(seed) + (r ? " (" + r->status + ")" : " (absent)");
        }
    if (missing_count > 0)
        throw InputError(path, 0, "", "the balanced ANOVA needs every run of the design for every seed; " +
                                          std::to_string(missing_count) + " missing or not complete: " + missing +
                                          (missing_count > 12 ? "; ..." : "") + " (rerun them, e.g. crushlab calibrate --resume)");

    for (std::size_t k = 0; k < t.responses.size(); ++k) {
        std::vector<std::vector<int>> levels;
        std::vector<double> y;
        std::size_t measured = 0;
        for (const auto& r : t.rows) {
            if (r.status != "complete" || r.run > runs) continue;
            if (std::isfinite(r.response[k])) ++measured;
            std::vector<int> l;
            for (int v : r.factor_level) l.push_back(v - 1);
            levels.push_back(l);
            y.push_back(r.response[k]);
        }
        if (measured == 0) {
            a.skipped.push_back(t.responses[k]);
            continue;
        }
        if (measured != y.size())
            throw InputError(path, 0, t.responses[k], "is measured in " + std::to_string(measured) + " of " +
                                                          std::to_string(y.size()) + " complete rows (it must be in all or none)");
        try {
            a.tables.push_back(main_effects_anova(levels, y, t.factors, t.responses[k], alpha));
        } catch (const std::invalid_argument& e) {
            throw InputError(path, 0, t.responses[k], e.what());
        }
        // Seed scatter: per run, sample standard deviation over seeds divided by the mean's magnitude.
        double sum = 0, max = 0;
        std::size_t count = 0;
        if (seeds.size() > 1)
            for (int run = 1; run <= runs; ++run) {
                double m = 0, s2 = 0;
                for (std::uint64_t seed : seeds) m += t.find(run, seed)->response[k];
                m /= static_cast<double>(seeds.size());
                for (std::uint64_t seed : seeds) {
                    const double d = t.find(run, seed)->response[k] - m;
                    s2 += d * d;
                }
                const double cov = std::sqrt(s2 / static_cast<double>(seeds.size() - 1)) / std::abs(m);
                sum += cov;
                max = std::max(max, cov);
                ++count;
            }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        a.seed_cov_mean.push_back(count ? sum / static_cast<double>(count) : nan);
        a.seed_cov_max.push_back(count ? max : nan);
    }
    return a;
}

void write_anova_outputs(const RunsAnova& a, const RunsTable& t, const std::string& dir) {
    namespace fs = std::filesystem;
    fs::create_directories(dir);
    std::string all = "# ANOVA of the calibration runs\n\n" + std::to_string(a.runs) + " runs × " + std::to_string(a.seeds) +
                      " seed(s); factors: ";
    for (std::size_t j = 0; j < t.factors.size(); ++j) all += (j ? ", " : "") + t.factors[j];
    all += ".\n\n";
    nlohmann::json j;
    j["runs"] = a.runs;
    j["seeds"] = a.seeds;
    j["factors"] = t.factors;
    // The value of each level of each factor (from the first row that has it).
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t f = 0; f < t.factors.size(); ++f) {
        std::map<int, double> v;
        for (const auto& r : t.rows) v.emplace(r.factor_level[f], r.factor_value[f]);
        nlohmann::json list = nlohmann::json::array();
        for (auto [level, value] : v) list.push_back(value);
        values[t.factors[f]] = list;
    }
    j["level_values"] = values;
    j["skipped"] = a.skipped;
    j["responses"] = nlohmann::json::array();
    for (std::size_t k = 0; k < a.tables.size(); ++k) {
        const AnovaTable& tab = a.tables[k];
        std::string csv = "factor,ss,df,ms,f,p,contribution,range,significant\n";
        for (const AnovaRow& r : tab.factors)
            csv += r.factor + "," + num(r.ss) + "," + num(r.df) + "," + num(r.ms) + "," + num(r.f) + "," + num(r.p) + "," +
                   num(r.contribution) + "," + num(r.range) + "," + (r.significant ? "true" : "false") + "\n";
        csv += "error," + num(tab.error.ss) + "," + num(tab.error.df) + "," + num(tab.error.ms) + ",,," +
               num(tab.error.contribution) + ",,\n";
        write_file_atomic((fs::path(dir) / ("anova_" + tab.response + ".csv")).string(), csv);
        std::string md = anova_markdown(tab);
        char cov[160] = "";
        if (std::isfinite(a.seed_cov_mean[k]))
            std::snprintf(cov, sizeof cov, "\nSeed-to-seed coefficient of variation: mean %.2f %%, largest %.2f %% (over %zu runs, %zu seeds).\n",
                          100 * a.seed_cov_mean[k], 100 * a.seed_cov_max[k], a.runs, a.seeds);
        md += cov;
        write_file_atomic((fs::path(dir) / ("anova_" + tab.response + ".md")).string(), md);
        all += md + "\n";
        nlohmann::json r;
        r["response"] = tab.response;
        r["grand_mean"] = tab.grand_mean;
        r["alpha"] = tab.alpha;
        r["f_critical"] = finite_or_null(tab.f_critical);
        r["seed_cov_mean"] = finite_or_null(a.seed_cov_mean[k]);
        r["seed_cov_max"] = finite_or_null(a.seed_cov_max[k]);
        r["error"] = {{"ss", tab.error.ss}, {"df", tab.error.df}, {"ms", finite_or_null(tab.error.ms)}};
        r["factors"] = nlohmann::json::array();
        for (const AnovaRow& f : tab.factors)
            r["factors"].push_back({{"factor", f.factor}, {"ss", f.ss}, {"df", f.df}, {"ms", f.ms}, {"f", finite_or_null(f.f)},
                                    {"p", finite_or_null(f.p)}, {"contribution", f.contribution}, {"range", f.range},
                                    {"significant", f.significant}, {"level_means", f.level_means}});
        j["responses"].push_back(r);
    }
    for (const auto& s : a.skipped) all += "Not analysed: " + s + " (no measured value).\n";
    write_file_atomic((fs::path(dir) / "anova.md").string(), all);
    write_file_atomic((fs::path(dir) / "anova.json").string(), j.dump(2) + "\n");
}

}  // namespace crushlab

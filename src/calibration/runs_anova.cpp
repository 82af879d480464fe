#include "calibration/runs_anova.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "core/error.hpp"

namespace crushlab {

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

}  // namespace crushlab

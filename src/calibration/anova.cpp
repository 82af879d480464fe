#include "calibration/anova.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/fisher_f.hpp>

namespace crushlab {

double f_upper_tail(double f, double d1, double d2) {
    if (!(d1 > 0 && d2 > 0) || !std::isfinite(f)) return std::numeric_limits<double>::quiet_NaN();
    if (f <= 0) return 1.0;
    return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(d1, d2), f));
}

double f_critical_value(double alpha, double d1, double d2) {
    if (!(d1 > 0 && d2 > 0) || !(alpha > 0 && alpha < 1)) return std::numeric_limits<double>::quiet_NaN();
    return boost::math::quantile(boost::math::complement(boost::math::fisher_f_distribution<double>(d1, d2), alpha));
}

AnovaTable main_effects_anova(const std::vector<std::vector<int>>& levels, const std::vector<double>& y,
                              const std::vector<std::string>& factor_names, const std::string& response,
                              double alpha) {
    const std::size_t n = y.size(), m = factor_names.size();
    if (n < 2) throw std::invalid_argument("the ANOVA needs at least 2 observations");
    if (levels.size() != n) throw std::invalid_argument("levels and responses differ in length");
    for (const auto& r : levels)
        if (r.size() != m) throw std::invalid_argument("a row of levels has the wrong number of factors");
    for (double v : y)
        if (!std::isfinite(v)) throw std::invalid_argument("a response of " + response + " is not finite");

    // Levels per factor, and the balance each needs.
    std::vector<int> count_levels(m, 0);
    for (std::size_t j = 0; j < m; ++j) {
        for (const auto& r : levels) {
            if (r[j] < 0) throw std::invalid_argument("negative level index for " + factor_names[j]);
            count_levels[j] = std::max(count_levels[j], r[j] + 1);
        }
        std::vector<std::size_t> c(static_cast<std::size_t>(count_levels[j]), 0);
        for (const auto& r : levels) ++c[static_cast<std::size_t>(r[j])];
        for (std::size_t k = 0; k < c.size(); ++k)
            if (c[k] * c.size() != n)
                throw std::invalid_argument("unbalanced design: level " + std::to_string(k + 1) + " of " + factor_names[j] +
                                            " occurs " + std::to_string(c[k]) + " times in " + std::to_string(n) +
                                            " observations (each level must occur equally often)");
    }
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = i + 1; j < m; ++j) {
            const std::size_t li = static_cast<std::size_t>(count_levels[i]), lj = static_cast<std::size_t>(count_levels[j]);
            std::vector<std::size_t> c(li * lj, 0);
            for (const auto& r : levels) ++c[static_cast<std::size_t>(r[i]) * lj + static_cast<std::size_t>(r[j])];
            for (std::size_t v : c)
                if (v * li * lj != n)
                    throw std::invalid_argument("the design is not orthogonal: factors " + factor_names[i] + " and " +
                                                factor_names[j] + " do not hold every pair of levels equally often");
        }

    AnovaTable t;
    t.response = response;
    t.alpha = alpha;
    t.observations = n;
    double mean = 0;
    for (double v : y) mean += v;
    mean /= static_cast<double>(n);
    t.grand_mean = mean;
    for (double v : y) t.total_ss += (v - mean) * (v - mean);
    t.total_df = static_cast<double>(n - 1);

    double ss_factors = 0, df_factors = 0;
    for (std::size_t j = 0; j < m; ++j) {
        AnovaRow row;
        row.factor = factor_names[j];
        const std::size_t l = static_cast<std::size_t>(count_levels[j]);
        std::vector<double> sum(l, 0.0);
        for (std::size_t i = 0; i < n; ++i) sum[static_cast<std::size_t>(levels[i][j])] += y[i];
        const double per_level = static_cast<double>(n / l);
        for (std::size_t k = 0; k < l; ++k) {
            row.level_means.push_back(sum[k] / per_level);
            row.ss += per_level * (row.level_means[k] - mean) * (row.level_means[k] - mean);
        }
        row.df = static_cast<double>(l - 1);
        row.ms = row.df > 0 ? row.ss / row.df : 0.0;
        const auto [lo, hi] = std::minmax_element(row.level_means.begin(), row.level_means.end());
        row.range = *hi - *lo;
        ss_factors += row.ss;
        df_factors += row.df;
        t.factors.push_back(row);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    AnovaRow& e = t.error;
    e.factor = "error";
    e.df = t.total_df - df_factors;
    if (e.df < 0) throw std::invalid_argument("the design is too small for its factors: " + std::to_string(m) +
                                              " factors need more than " + std::to_string(n) + " observations");
    e.ss = std::max(0.0, t.total_ss - ss_factors);  // rounding can leave −1e-16·SS_T for a perfect fit
    e.ms = e.df > 0 ? e.ss / e.df : nan;
    e.f = e.p = nan;
    double contributions = 0;
    for (AnovaRow& row : t.factors) {
        if (e.df > 0 && e.ms > 0) {
            row.f = row.ms / e.ms;
            row.p = f_upper_tail(row.f, row.df, e.df);
        } else if (e.df > 0) {  // no scatter left at all: every effect is exact
            row.f = std::numeric_limits<double>::infinity();
            row.p = 0.0;
        } else {
            row.f = row.p = nan;
        }
        row.significant = std::isfinite(row.p) && row.p < alpha;
        row.contribution = t.total_ss > 0 ? (row.ss - row.df * (e.df > 0 ? e.ms : 0.0)) / t.total_ss : 0.0;
        contributions += row.contribution;
    }
    e.contribution = t.total_ss > 0 ? 1.0 - contributions : 0.0;
    const double df_effect = t.factors.empty() ? 2.0 : t.factors.front().df;
    t.f_critical = f_critical_value(alpha, df_effect, e.df);
    return t;
}

namespace {
std::string g(double v, const char* f = "%.6g") {
    if (std::isnan(v)) return "—";
    if (std::isinf(v)) return "∞";
    char b[48];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
}  // namespace

std::string anova_markdown(const AnovaTable& t) {
    std::string s = "### ANOVA of " + t.response + " (" + std::to_string(t.observations) + " observations, mean " +
                    g(t.grand_mean) + ", α = " + g(t.alpha) + ", critical F = " + g(t.f_critical, "%.4g") + ")\n\n";
    s += "| factor | SS | df | MS | F | p | contribution | range | significant |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const AnovaRow& r : t.factors)
        s += "| " + r.factor + " | " + g(r.ss) + " | " + g(r.df) + " | " + g(r.ms) + " | " + g(r.f, "%.4g") + " | " +
             g(r.p, "%.3g") + " | " + g(100 * r.contribution, "%.1f") + " % | " + g(r.range) + " | " +
             (r.significant ? "yes" : "no") + " |\n";
    const AnovaRow& e = t.error;
    s += "| error | " + g(e.ss) + " | " + g(e.df) + " | " + g(e.ms) + " | | | " + g(100 * e.contribution, "%.1f") +
         " % | | |\n";
    s += "| total | " + g(t.total_ss) + " | " + g(t.total_df) + " | | | | 100 % | | |\n";
    return s;
}

}  // namespace crushlab

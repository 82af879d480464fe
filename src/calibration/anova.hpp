#pragma once
/// \file Multifactor main-effects ANOVA of a balanced orthogonal design (docs/calibration.md §2):
/// sums of squares from level means, F against the error term, p from the F distribution (Boost.Math).
#include <string>
#include <vector>

namespace crushlab {

struct AnovaRow {
    std::string factor;
    double ss = 0, df = 0, ms = 0;
    double f = 0, p = 0;             ///< NaN for the error row, or when the error has no degrees of freedom
    double contribution = 0;         ///< ρ = (SS − df·MS_e)/SS_T; for the error row, 1 − Σρ of the factors
    double range = 0;                ///< max − min of the level means (0 for the error row)
    bool significant = false;        ///< p < α
    std::vector<double> level_means; ///< per level index (empty for the error row)
};

struct AnovaTable {
    std::string response;
    std::vector<AnovaRow> factors;
    AnovaRow error;
    double total_ss = 0, total_df = 0;
    double grand_mean = 0;
    double alpha = 0.05;
    double f_critical = 0;           ///< upper-α quantile of F(2, df_e) for three-level factors (NaN if df_e = 0)
    std::size_t observations = 0;
};

/// levels[i][j]: level index (0-based) of factor j in observation i; y[i] its response. The design must be
/// balanced and orthogonal: every factor's levels equally often, and every pair of factors with every
/// pair of levels equally often. Throws std::invalid_argument saying what is wrong otherwise, or when
/// there are fewer than 2 observations.
AnovaTable main_effects_anova(const std::vector<std::vector<int>>& levels, const std::vector<double>& y,
                              const std::vector<std::string>& factor_names, const std::string& response,
                              double alpha = 0.05);

/// Upper tail P(F > f) of the F(d1, d2) distribution.
double f_upper_tail(double f, double d1, double d2);
/// The F value whose upper tail is alpha.
double f_critical_value(double alpha, double d1, double d2);

/// The table as Markdown (a heading line, then the table).
std::string anova_markdown(const AnovaTable& t);

}  // namespace crushlab

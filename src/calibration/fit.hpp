#pragma once
/// \file The automatic fit of micro-parameters to macro-properties (docs/calibration.md §4): a damped
/// Gauss–Newton iteration on log-parameters, its Jacobian from a regression on design runs (or finite
/// differences), updated by Broyden's rule after every run. Pure: the runs are the caller's evaluator.
#include <functional>
#include <string>
#include <vector>

namespace crushlab {

struct FitParameter {
    std::string key;
    double start = 0, lo = 0, hi = 0;  ///< all > 0 (the fit works on log p)
};

struct FitTarget {
    std::string response;
    double value = 0;
    double tolerance = 0;   ///< relative (0.02 = 2 %) or, with absolute, in the response's units
    bool absolute = false;  ///< ν: an absolute tolerance, and the fit works on ν itself rather than log
};

/// A point and its measured responses (one per target, in target order).
struct FitSample {
    std::vector<double> parameters;
    std::vector<double> responses;
};

struct FitSettings {
    int max_evaluations = 16;      ///< points evaluated by the iteration (finite differences included)
    double max_step = 0.35;        ///< largest change of one log-parameter in a step (0.35: a factor 1.42)
    double damping = 0.1;          ///< Levenberg damping λ of the minimum-norm step, in tolerance units
};

struct FitIteration {
    int evaluation = 0;                 ///< 1-based count of points evaluated so far
    std::string kind;                   ///< "start", "difference", "step"
    std::vector<double> parameters, responses;
    double worst = 0;                   ///< max over targets of |error| / tolerance (≤ 1: within)
};

struct FitResult {
    bool converged = false;
    std::string reason;
    std::vector<double> parameters, responses;  ///< the best point
    double worst = 0;
    int evaluations = 0;
    std::vector<FitIteration> log;
    std::vector<std::vector<double>> jacobian;  ///< d(scaled response)/d(log p), for a continuation
};

/// Evaluates points (a batch, which the caller may run in parallel); returns one response vector each,
/// in target order (NaN in a vector marks a failed run).
using FitEvaluator = std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>& points)>;
using FitObserver = std::function<void(const FitIteration&)>;

/// Worst |error|/tolerance of responses against targets (∞ for a non-finite response).
double fit_worst(const std::vector<FitTarget>& targets, const std::vector<double>& responses);

/// The Jacobian of the scaled responses on log-parameters by least squares over samples (at least
/// parameters + 1 of them, spanning every parameter); empty when they do not.
std::vector<std::vector<double>> fit_regression_jacobian(const std::vector<FitParameter>& parameters,
                                                         const std::vector<FitTarget>& targets,
                                                         const std::vector<FitSample>& samples);

/// Iterates from the parameters' start (or from start_sample when it has responses: no run spent on it)
/// until every target is within its tolerance or max_evaluations is spent. jacobian: an initial
/// Jacobian (e.g. fit_regression_jacobian), else finite differences from the start.
FitResult fit_parameters(const std::vector<FitParameter>& parameters, const std::vector<FitTarget>& targets,
                         const FitEvaluator& evaluate, const FitSettings& settings,
                         std::vector<std::vector<double>> jacobian = {}, const FitSample* start_sample = nullptr,
                         const FitObserver& observe = {});

}  // namespace crushlab

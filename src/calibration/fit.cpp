#include "calibration/fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crushlab {
namespace {

using Matrix = std::vector<std::vector<double>>;

/// Solves A x = b (A square) by Gaussian elimination with partial pivoting; false when singular.
bool solve(Matrix a, std::vector<double> b, std::vector<double>& x) {
    const std::size_t n = b.size();
    for (std::size_t c = 0; c < n; ++c) {
        std::size_t p = c;
        for (std::size_t r = c + 1; r < n; ++r)
            if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
        if (!(std::abs(a[p][c]) > 1e-300)) return false;
        std::swap(a[p], a[c]);
        std::swap(b[p], b[c]);
        for (std::size_t r = c + 1; r < n; ++r) {
            const double f = a[r][c] / a[c][c];
            for (std::size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    x.assign(n, 0.0);
    for (std::size_t c = n; c-- > 0;) {
        double s = b[c];
        for (std::size_t k = c + 1; k < n; ++k) s -= a[c][k] * x[k];
        x[c] = s / a[c][c];
    }
    return true;
}

/// The scaled response: log(y/t)/log(1+tol) for relative targets, (y−t)/tol for absolute ones.
double scaled(const FitTarget& t, double y) {
    if (!std::isfinite(y)) return std::numeric_limits<double>::quiet_NaN();
    if (t.absolute) return (y - t.value) / t.tolerance;
    if (!(y > 0)) return std::numeric_limits<double>::quiet_NaN();
    return std::log(y / t.value) / std::log1p(t.tolerance);
}

std::vector<double> scaled_all(const std::vector<FitTarget>& t, const std::vector<double>& y) {
    std::vector<double> r(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) r[i] = scaled(t[i], y[i]);
    return r;
}

bool finite_all(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

double fit_worst(const std::vector<FitTarget>& targets, const std::vector<double>& responses) {
    double w = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
        const double y = i < responses.size() ? responses[i] : std::numeric_limits<double>::quiet_NaN();
        if (!std::isfinite(y)) return std::numeric_limits<double>::infinity();
        const double e = targets[i].absolute ? std::abs(y - targets[i].value) / targets[i].tolerance
                                             : std::abs(y - targets[i].value) / (targets[i].tolerance * std::abs(targets[i].value));
        w = std::max(w, e);
    }
    return w;
}

Matrix fit_regression_jacobian(const std::vector<FitParameter>& parameters, const std::vector<FitTarget>& targets,
                               const std::vector<FitSample>& samples) {
    const std::size_t k = parameters.size(), u = k + 1;
    std::vector<const FitSample*> usable;
    for (const FitSample& s : samples)
        if (s.parameters.size() == k && s.responses.size() == targets.size() && finite_all(scaled_all(targets, s.responses)))
            usable.push_back(&s);
    if (usable.size() < u) return {};
    // Normal equations of [1, log p] → scaled response, one right-hand side per target.
    Matrix ata(u, std::vector<double>(u, 0.0));
    Matrix atb(targets.size(), std::vector<double>(u, 0.0));
    for (const FitSample* s : usable) {
        std::vector<double> row{1.0};
        for (double p : s->parameters) row.push_back(std::log(p));
        const std::vector<double> r = scaled_all(targets, s->responses);
        for (std::size_t i = 0; i < u; ++i) {
            for (std::size_t j = 0; j < u; ++j) ata[i][j] += row[i] * row[j];
            for (std::size_t t = 0; t < targets.size(); ++t) atb[t][i] += row[i] * r[t];
        }
    }
    Matrix jac(targets.size(), std::vector<double>(k, 0.0));
    for (std::size_t t = 0; t < targets.size(); ++t) {
        std::vector<double> x;
        if (!solve(ata, atb[t], x)) return {};
        for (std::size_t j = 0; j < k; ++j) jac[t][j] = x[j + 1];
    }
    return jac;
}

FitResult fit_parameters(const std::vector<FitParameter>& parameters, const std::vector<FitTarget>& targets,
                         const FitEvaluator& evaluate, const FitSettings& settings, Matrix jacobian,
                         const FitSample* start_sample, const FitObserver& observe) {
    const std::size_t k = parameters.size(), m = targets.size();
    FitResult result;
    std::vector<double> lo(k), hi(k), x(k);
    for (std::size_t j = 0; j < k; ++j) {
        lo[j] = std::log(parameters[j].lo);
        hi[j] = std::log(parameters[j].hi);
        x[j] = std::clamp(std::log(parameters[j].start), lo[j], hi[j]);
    }
    const auto point = [&](const std::vector<double>& lx) {
        std::vector<double> p(k);
        for (std::size_t j = 0; j < k; ++j) {
            // Ten significant digits: readable case files, and exactly the start value when unchanged.
            const double v = std::exp(lx[j]);
            const double scale = std::pow(10.0, std::floor(std::log10(v)) - 9);
            p[j] = std::round(v / scale) * scale;
        }
        return p;
    };
    const auto record = [&](const std::string& kind, const std::vector<double>& lx, const std::vector<double>& y) {
        FitIteration it;
        it.evaluation = result.evaluations;
        it.kind = kind;
        it.parameters = point(lx);
        it.responses = y;
        it.worst = fit_worst(targets, y);
        result.log.push_back(it);
        if (observe) observe(it);
        return it.worst;
    };
    const auto run = [&](const std::vector<std::vector<double>>& xs) {
        std::vector<std::vector<double>> ps;
        for (const auto& lx : xs) ps.push_back(point(lx));
        result.evaluations += static_cast<int>(xs.size());
        return evaluate(ps);
    };

    std::vector<double> y;
    if (start_sample && start_sample->responses.size() == m) {
        for (std::size_t j = 0; j < k; ++j) x[j] = std::clamp(std::log(start_sample->parameters[j]), lo[j], hi[j]);
        y = start_sample->responses;
        record("start (design run)", x, y);
    } else {
        y = run({x}).front();
        record("start", x, y);
    }
    std::vector<double> r = scaled_all(targets, y);
    if (!finite_all(r)) {
        result.reason = "the start point's run failed";
        result.parameters = point(x);
        result.responses = y;
        result.worst = fit_worst(targets, y);
        return result;
    }
    std::vector<double> best_x = x, best_y = y, best_r = r;
    double best = fit_worst(targets, y);

    if (jacobian.size() != m && best > 1.0) {
        // Finite differences in log p, all in one batch (parallel runs).
        const double h = 0.1;
        std::vector<std::vector<double>> xs;
        std::vector<double> hs(k);
        for (std::size_t j = 0; j < k; ++j) {
            std::vector<double> xd = x;
            hs[j] = (x[j] + h <= hi[j]) ? h : -h;
            xd[j] += hs[j];
            xs.push_back(xd);
        }
        const auto ys = run(xs);
        jacobian.assign(m, std::vector<double>(k, 0.0));
        for (std::size_t j = 0; j < k; ++j) {
            record("difference", xs[j], ys[j]);
            const std::vector<double> rd = scaled_all(targets, ys[j]);
            for (std::size_t t = 0; t < m; ++t) jacobian[t][j] = std::isfinite(rd[t]) ? (rd[t] - r[t]) / hs[j] : 0.0;
        }
    }

    double max_step = settings.max_step;
    while (best > 1.0 && result.evaluations < settings.max_evaluations) {
        // Minimum-norm damped step from the best point, Δx = −Jᵀ (J Jᵀ + λ² I)⁻¹ r in log-parameter units, over
        // the parameters free to move: one at a bound that the step pushes outward is held there and the
        // step recomputed without it (the others then take its share).
        std::vector<bool> free(k, true);
        std::vector<double> dx(k, 0.0);
        bool singular = false;
        for (std::size_t pass = 0; pass <= k; ++pass) {
            Matrix a(m, std::vector<double>(m, 0.0));
            for (std::size_t i = 0; i < m; ++i)
                for (std::size_t l = 0; l < m; ++l) {
                    for (std::size_t j = 0; j < k; ++j)
                        if (free[j]) a[i][l] += jacobian[i][j] * jacobian[l][j];
                    if (i == l) a[i][l] += settings.damping * settings.damping;
                }
            std::vector<double> w, neg(m);
            for (std::size_t i = 0; i < m; ++i) neg[i] = -best_r[i];
            if (!solve(a, neg, w)) {
                singular = true;
                break;
            }
            bool held = false;
            for (std::size_t j = 0; j < k; ++j) {
                dx[j] = 0.0;
                if (!free[j]) continue;
                for (std::size_t i = 0; i < m; ++i) dx[j] += jacobian[i][j] * w[i];
                const bool at_lo = best_x[j] <= lo[j] + 1e-12 && dx[j] < 0, at_hi = best_x[j] >= hi[j] - 1e-12 && dx[j] > 0;
                if (at_lo || at_hi) free[j] = false, held = true;
            }
            if (!held) break;
        }
        if (singular) {
            result.reason = "the Jacobian is singular: no parameter moves some response";
            break;
        }
        double largest = 0;
        for (double d : dx) largest = std::max(largest, std::abs(d));
        if (largest > max_step)
            for (double& d : dx) d *= max_step / largest;
        std::vector<double> xn(k);
        double moved = 0;
        for (std::size_t j = 0; j < k; ++j) {
            xn[j] = std::clamp(best_x[j] + dx[j], lo[j], hi[j]);
            dx[j] = xn[j] - best_x[j];
            moved += dx[j] * dx[j];
        }
        if (moved < 1e-16) {
            result.reason = "the step is stopped by the parameter bounds";
            break;
        }
        const std::vector<double> yn = run({xn}).front();
        const double worst = record("step", xn, yn);
        const std::vector<double> rn = scaled_all(targets, yn);
        if (!finite_all(rn)) {
            max_step *= 0.5;
            continue;
        }
        // Broyden's update with the step actually taken.
        std::vector<double> predicted(m, 0.0);
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t j = 0; j < k; ++j) predicted[i] += jacobian[i][j] * dx[j];
        for (std::size_t i = 0; i < m; ++i) {
            const double miss = (rn[i] - best_r[i]) - predicted[i];
            for (std::size_t j = 0; j < k; ++j) jacobian[i][j] += miss * dx[j] / moved;
        }
        if (worst < best) {
            best = worst;
            best_x = xn;
            best_y = yn;
            best_r = rn;
            max_step = std::min(settings.max_step, 2.0 * max_step);
        } else {
            max_step *= 0.5;
        }
    }
    result.converged = best <= 1.0;
    if (result.converged) result.reason = "every target within its tolerance";
    else if (result.reason.empty()) result.reason = "the evaluation budget is spent";
    result.parameters = point(best_x);
    result.responses = best_y;
    result.worst = best;
    result.jacobian = jacobian;
    return result;
}

}  // namespace crushlab

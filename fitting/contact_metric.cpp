// Leave-one-out choice of the contact spline's metric and λ (see contact_metric.h).
#include "fitting/contact_metric.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fitting/linalg.h"

namespace blanch::fitting {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The columns `cols` of x.
std::vector<std::vector<double>> columns(const std::vector<std::vector<double>>& x,
                                         const std::vector<int>& cols) {
    std::vector<std::vector<double>> out(x.size());
    for (size_t i = 0; i < x.size(); ++i)
        for (int c : cols) out[i].push_back(x[i][size_t(c)]);
    return out;
}

double sum(const std::vector<double>& v) {
    double s = 0;
    for (double e : v) s += e;
    return s;
}

/// Σ LOO error, +inf where the system is singular or the residuals are not finite.
double loo_total(const std::vector<std::vector<double>>& x, const std::vector<Coefficients>& y,
                 const std::vector<double>& scales, double lambda, double gate_n,
                 int* evaluations) {
    ++*evaluations;
    try {
        double s = sum(contact_loo_errors(x, y, scales, lambda, gate_n));
        return std::isfinite(s) ? s : kInf;
    } catch (const std::runtime_error&) {
        return kInf;
    }
}

}  // namespace

std::vector<double> contact_loo_errors(const std::vector<std::vector<double>>& x,
                                       const std::vector<Coefficients>& y,
                                       const std::vector<double>& scales, double lambda,
                                       double gate_n) {
    const int n = int(x.size()), d = int(scales.size()), m = n + d + 1;
    const std::vector<double> centre = contact_centre(x);
    std::vector<std::vector<double>> z;
    for (const auto& xi : x) z.push_back(contact_metric_point(xi, scales, gate_n, centre));
    std::vector<double> inv = invert_matrix(contact_spline_system(z, lambda), m);
    int ref = 0;
    for (int i = 1; i < n; ++i)
        if (x[i][0] < x[ref][0]) ref = i;
    std::vector<double> out(n, 0.0);
    for (int i = 0; i < n; ++i) {
        if (i == ref) continue;
        const double* row = &inv[size_t(i) * m];
        double e2 = 0;
        for (int c = 0; c < kComponents; ++c) {
            double ci = 0;
            for (int j = 0; j < n; ++j) ci += row[j] * y[j][c];
            double e = ci / row[i];
            e2 += e * e;
        }
        out[i] = e2;
    }
    return out;
}

ContactMetric fit_contact_metric(const std::vector<ContactDim>& dims,
                                 const std::vector<std::vector<double>>& x,
                                 const std::vector<Coefficients>& y) {
    const int n = int(x.size()), d = int(dims.size());
    ContactMetric best;
    best.dims = dims;
    // Start: every dimension spans the force's range (force scale 1 N).
    std::vector<double> lo(d, kInf), hi(d, -kInf);
    for (const auto& xi : x)
        for (int k = 0; k < d; ++k) lo[k] = std::min(lo[k], xi[k]), hi[k] = std::max(hi[k], xi[k]);
    const double force_range = std::max(hi[0] - lo[0], 1e-9);
    std::vector<double> log_s(d, 0.0);
    for (int k = 1; k < d; ++k) log_s[k] = std::log10(std::max(hi[k] - lo[k], 1e-9) / force_range);
    // λ relative to the kernel's size over the examples: φ at the force range.
    const double phi_scale =
        std::max(std::abs(force_range * force_range * std::log(force_range)), 1e-12);
    double log_l = -kInf;  // λ = 0
    double log_g = -kInf;  // no force gate
    auto scales_of = [&](const std::vector<double>& ls) {
        std::vector<double> s(d);
        for (int k = 0; k < d; ++k) s[k] = std::pow(10.0, ls[k]);
        return s;
    };
    auto lambda_of = [&](double ll) {
        return std::isfinite(ll) ? phi_scale * std::pow(10.0, ll) : 0.0;
    };
    auto gate_of = [&](double lg) { return std::isfinite(lg) ? std::pow(10.0, lg) : 0.0; };
    auto eval = [&](const std::vector<double>& ls, double ll, double lg) {
        return loo_total(x, y, scales_of(ls), lambda_of(ll), gate_of(lg), &best.evaluations);
    };
    double f = eval(log_s, log_l, log_g);
    // Coordinate descent: a coarse sweep (0.25 decades over ±2 decades), then finer ones
    // around the current point. Parameters: the scales past the force's (which stays 1 N),
    // then the gate (none, or 0.1 N to 30 N), then λ (0, or 1e-12 to 1 of φ at the force
    // range).
    const double steps[3] = {0.25, 0.08, 0.025};
    const double spans[3] = {2.0, 0.5, 0.15};
    for (int pass = 0; pass < 3; ++pass) {
        for (int sweep = 0; sweep < 2; ++sweep) {
            bool moved = false;
            for (int k = 1; k <= d + 1; ++k) {
                if (k >= d) {  // d: the gate, d + 1: λ
                    double& cur = k == d ? log_g : log_l;
                    const double lo = k == d ? -1.0 : -12.0, hi = k == d ? 1.5 : 0.0;
                    std::vector<double> cand = {-kInf};
                    if (!std::isfinite(cur) || pass == 0) {
                        for (double t = lo; t <= hi + 1e-9; t += 0.25) cand.push_back(t);
                    } else {
                        for (double t = cur - spans[pass]; t <= cur + spans[pass] + 1e-9;
                             t += steps[pass])
                            cand.push_back(t);
                    }
                    for (double t : cand) {
                        double v = k == d ? eval(log_s, log_l, t) : eval(log_s, t, log_g);
                        if (v < f * (1 - 1e-12)) f = v, cur = t, moved = true;
                    }
                    continue;
                }
                const double centre = log_s[k];
                for (double t = centre - spans[pass]; t <= centre + spans[pass] + 1e-9;
                     t += steps[pass]) {
                    std::vector<double> ls = log_s;
                    ls[k] = t;
                    double v = eval(ls, log_l, log_g);
                    if (v < f * (1 - 1e-12)) f = v, log_s = ls, moved = true;
                }
            }
            if (!moved) break;
        }
    }
    best.scales = scales_of(log_s);
    best.lambda = lambda_of(log_l);
    best.gate_n = gate_of(log_g);
    best.loo = f;
    if (std::isfinite(f))
        best.loo_errors = contact_loo_errors(x, y, best.scales, best.lambda, best.gate_n);
    (void)n;
    return best;
}

ContactMetric choose_contact_metric(const std::vector<ContactDim>& dims,
                                    const std::vector<std::vector<double>>& x,
                                    const std::vector<Coefficients>& y) {
    const int n = int(x.size());
    if (dims.empty() || dims[0] != ContactDim::Force)
        throw std::invalid_argument("the first candidate dimension is the force");
    // Candidates that vary over the examples, as many as the examples allow.
    std::vector<int> cols = {0};
    for (size_t k = 1; k < dims.size(); ++k) {
        double lo = kInf, hi = -kInf;
        for (const auto& xi : x) lo = std::min(lo, xi[k]), hi = std::max(hi, xi[k]);
        if (hi - lo > 1e-9 * std::max(1.0, std::abs(hi)) && int(cols.size()) + 1 <= n - 3)
            cols.push_back(int(k));
    }
    auto fit_cols = [&](const std::vector<int>& c) {
        std::vector<ContactDim> ds;
        for (int k : c) ds.push_back(dims[size_t(k)]);
        return fit_contact_metric(ds, columns(x, c), y);
    };
    ContactMetric force_only;
    force_only.dims = {ContactDim::Force};
    force_only.scales = {1.0};
    force_only.loo_errors = contact_loo_errors(columns(x, {0}), y, {1.0}, 0.0);
    force_only.loo = sum(force_only.loo_errors);
    force_only.evaluations = 1;

    ContactMetric best = cols.size() > 1 ? fit_cols(cols) : force_only;
    int evaluations = best.evaluations;
    // Backward elimination: drop the dimension whose removal costs least, while that is ≤ 1 %.
    while (cols.size() > 1) {
        ContactMetric best_drop;
        std::vector<int> best_cols;
        double best_loo = kInf;
        for (size_t r = 1; r < cols.size(); ++r) {
            std::vector<int> c = cols;
            c.erase(c.begin() + long(r));
            ContactMetric m = c.size() > 1 ? fit_cols(c) : force_only;
            evaluations += m.evaluations;
            if (m.loo < best_loo) best_loo = m.loo, best_drop = m, best_cols = c;
        }
        if (!(best_loo <= best.loo * 1.01)) break;
        best = best_drop;
        cols = best_cols;
    }
    if (!(best.loo < force_only.loo)) best = force_only;
    best.force_only_loo = force_only.loo;
    best.force_only_loo_errors = force_only.loo_errors;
    best.evaluations = evaluations;
    return best;
}

}  // namespace blanch::fitting

// Levenberg–Marquardt fit of Jakob & Hanika 2019's sigmoid polynomial to a linear sRGB
// reflectance under D65, and the table over the RGB cube built from such fits. The paper
// measures the residual in CIELAB; here it is linear sRGB, the space the renderer's round trip
// is judged in (docs/spectral.md).
#include "core/rgb_to_spectrum_fit.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/reflectance_colour.h"

namespace blanch {

namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

/// Per observer sample: its colour weight under D65 (core/reflectance_colour.h) and its t.
struct FitQuadrature {
    const std::array<std::array<double, 3>, kCieSamples>& weight = d65_reflectance_weights();
    std::array<double, kCieSamples> t{};

    FitQuadrature() {
        for (int i = 0; i < kCieSamples; ++i) t[i] = sigmoid_polynomial_t(cie_grid_nm(i));
    }
};

const FitQuadrature& quadrature() {
    static const FitQuadrature q;
    return q;
}

/// Colour and Jacobian (∂rgb/∂c) of coefficients c.
void colour_and_jacobian(const std::array<double, 3>& c, std::array<double, 3>& rgb, Mat3& jac) {
    const FitQuadrature& q = quadrature();
    rgb = {};
    jac = {};
    for (int i = 0; i < kCieSamples; ++i) {
        double t = q.t[i];
        double x = (c[0] * t + c[1]) * t + c[2];
        double r = 1 / std::sqrt(1 + x * x);
        double s = 0.5 + 0.5 * x * r, ds = 0.5 * r * r * r;
        double dc[3] = {t * t, t, 1};
        for (int k = 0; k < 3; ++k) {
            rgb[k] += s * q.weight[i][k];
            for (int j = 0; j < 3; ++j) jac[k][j] += ds * dc[j] * q.weight[i][k];
        }
    }
}

/// Solves a 3×3 system by Gaussian elimination with partial pivoting; false if singular.
bool solve3(Mat3 a, std::array<double, 3> b, std::array<double, 3>& x) {
    for (int col = 0; col < 3; ++col) {
        int p = col;
        for (int r = col + 1; r < 3; ++r)
            if (std::abs(a[r][col]) > std::abs(a[p][col])) p = r;
        if (!(std::abs(a[p][col]) > 1e-300)) return false;
        std::swap(a[p], a[col]);
        std::swap(b[p], b[col]);
        for (int r = col + 1; r < 3; ++r) {
            double f = a[r][col] / a[col][col];
            for (int k = col; k < 3; ++k) a[r][k] -= f * a[col][k];
            b[r] -= f * b[col];
        }
    }
    for (int r = 2; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < 3; ++k) s -= a[r][k] * x[k];
        x[r] = s / a[r][r];
    }
    return true;
}

double largest(const std::array<double, 3>& v) {
    return std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
}

}  // namespace

Rgb sigmoid_polynomial_to_linear_srgb(const SigmoidPolynomial& p) {
    std::array<double, 3> rgb;
    Mat3 jac;
    colour_and_jacobian({p.c0, p.c1, p.c2}, rgb, jac);
    return {float(rgb[0]), float(rgb[1]), float(rgb[2])};
}

SpectrumFit fit_sigmoid_polynomial(Rgb target, SigmoidPolynomial start, int max_iterations) {
    const std::array<double, 3> goal = {target.x, target.y, target.z};
    std::array<double, 3> c = {start.c0, start.c1, start.c2}, rgb, r;
    Mat3 jac;
    auto residual_at = [&](const std::array<double, 3>& cc, std::array<double, 3>& res) {
        colour_and_jacobian(cc, rgb, jac);
        for (int k = 0; k < 3; ++k) res[k] = rgb[k] - goal[k];
        return res[0] * res[0] + res[1] * res[1] + res[2] * res[2];
    };
    double cost = residual_at(c, r), damping = 1e-3;
    int it = 0;
    for (; it < max_iterations && largest(r) > 1e-7; ++it) {
        // Normal equations (JᵀJ + μ diag JᵀJ) δ = −Jᵀ r.
        Mat3 a{};
        std::array<double, 3> g{};
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) a[i][j] += jac[k][i] * jac[k][j];
            for (int k = 0; k < 3; ++k) g[i] -= jac[k][i] * r[k];
        }
        bool improved = false;
        for (int tries = 0; tries < 30 && !improved; ++tries) {
            Mat3 damped = a;
            for (int i = 0; i < 3; ++i) damped[i][i] += damping * std::max(a[i][i], 1e-12);
            std::array<double, 3> delta, trial, trial_r;
            if (solve3(damped, g, delta)) {
                for (int i = 0; i < 3; ++i) trial[i] = c[i] + delta[i];
                double trial_cost = residual_at(trial, trial_r);
                if (std::isfinite(trial_cost) && trial_cost < cost) {
                    c = trial;
                    r = trial_r;
                    cost = trial_cost;
                    damping = std::max(damping / 3, 1e-9);
                    improved = true;
                    break;
                }
            }
            damping *= 4;
        }
        if (!improved) break;  // the accepted trial left its Jacobian in jac
    }
    return {{float(c[0]), float(c[1]), float(c[2])}, largest(r), it};
}

std::vector<float> rgb_to_spectrum_z_nodes(int res) {
    auto smoothstep = [](double x) { return x * x * (3 - 2 * x); };
    std::vector<float> z(res);
    for (int k = 0; k < res; ++k) z[k] = float(smoothstep(smoothstep(double(k) / (res - 1))));
    return z;
}

RgbToSpectrumTableData build_rgb_to_spectrum_table(int res) {
    RgbToSpectrumTableData t;
    t.resolution = res;
    t.z_nodes = rgb_to_spectrum_z_nodes(res);
    t.coefficients.assign(size_t(3) * res * res * res * 3, 0.0f);
    const int start = res / 5;
    for (int l = 0; l < 3; ++l)
        for (int yi = 0; yi < res; ++yi)
            for (int xi = 0; xi < res; ++xi) {
                double x = double(xi) / (res - 1), y = double(yi) / (res - 1);
                auto fit_at = [&](int zi, SigmoidPolynomial from) {
                    double z = t.z_nodes[zi];
                    Rgb target;
                    target[l] = float(z);
                    target[(l + 1) % 3] = float(x * z);
                    target[(l + 2) % 3] = float(y * z);
                    SpectrumFit f = fit_sigmoid_polynomial(target, from);
                    float* out = &t.coefficients[3 * rgb_to_spectrum_cell(res, l, zi, yi, xi)];
                    out[0] = f.poly.c0;
                    out[1] = f.poly.c1;
                    out[2] = f.poly.c2;
                    // z = 0 is black, which a sigmoid reaches only at x = −∞.
                    if (zi > 0) t.worst_residual = std::max(t.worst_residual, f.residual);
                    return f.poly;
                };
                SigmoidPolynomial mid = fit_at(start, {});
                SigmoidPolynomial p = mid;
                for (int zi = start + 1; zi < res; ++zi) p = fit_at(zi, p);
                p = mid;
                for (int zi = start - 1; zi >= 0; --zi) p = fit_at(zi, p);
            }
    return t;
}

}  // namespace blanch

// Inverse-compositional Lucas-Kanade affine registration with the per-channel bias projected
// out (Baker and Matthews' "project out" variant), coarse to fine (see registration.h).
#include "fitting/registration.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fitting/linalg.h"

namespace blanch::fitting {

Vec2 AffineWarp::apply(double x, double y) const {
    double dx = x - cx, dy = y - cy;
    return {float(a[0] * dx + a[1] * dy + cx + t[0]), float(a[2] * dx + a[3] * dy + cy + t[1])};
}

double AffineWarp::max_displacement(int width, int height) const {
    double m = 0;
    for (double y : {0.0, double(height)})
        for (double x : {0.0, double(width)}) {
            Vec2 p = apply(x, y);
            m = std::max(m, std::hypot(p.x - x, p.y - y));
        }
    return m;
}

Image registration_channels(const Image& linear, Rgb sigma_h) {
    // An orthonormal basis (e1, e2) of the plane orthogonal to σh.
    Vec3 s = normalize(sigma_h);
    Vec3 helper = std::abs(s.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    Vec3 e1 = normalize(cross(s, helper));
    Vec3 e2 = cross(s, e1);
    Image out(linear.width, linear.height, 2);
    for (int y = 0; y < linear.height; ++y)
        for (int x = 0; x < linear.width; ++x) {
            Rgb c = linear.rgb(x, y);
            Vec3 alpha(-std::log(std::max(c.x, 1e-6f)), -std::log(std::max(c.y, 1e-6f)),
                       -std::log(std::max(c.z, 1e-6f)));
            out.at(x, y, 0) = dot(alpha, e1);
            out.at(x, y, 1) = dot(alpha, e2);
        }
    return out;
}

namespace {

Image blur(const Image& img, double sigma) {
    int r = int(std::ceil(2.5 * sigma));
    std::vector<float> k(2 * r + 1);
    float sum = 0;
    for (int i = -r; i <= r; ++i) sum += k[i + r] = float(std::exp(-0.5 * i * i / (sigma * sigma)));
    for (float& v : k) v /= sum;
    Image tmp(img.width, img.height, img.channels), out(img.width, img.height, img.channels);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < img.channels; ++c) {
                float s = 0;
                for (int i = -r; i <= r; ++i)
                    s += k[i + r] * img.at(std::clamp(x + i, 0, img.width - 1), y, c);
                tmp.at(x, y, c) = s;
            }
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < img.channels; ++c) {
                float s = 0;
                for (int i = -r; i <= r; ++i)
                    s += k[i + r] * tmp.at(x, std::clamp(y + i, 0, img.height - 1), c);
                out.at(x, y, c) = s;
            }
    return out;
}

Image half(const Image& img, bool as_mask) {
    Image out(img.width / 2, img.height / 2, img.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < img.channels; ++c) {
                float a = img.at(2 * x, 2 * y, c), b = img.at(2 * x + 1, 2 * y, c);
                float d = img.at(2 * x, 2 * y + 1, c), e = img.at(2 * x + 1, 2 * y + 1, c);
                // A coarse mask pixel is used only if all its fine pixels are.
                out.at(x, y, c) =
                    as_mask ? std::min(std::min(a, b), std::min(d, e)) : 0.25f * (a + b + d + e);
            }
    return out;
}

// Bias-free residual RMS at one warp, and optionally the Gauss-Newton right-hand side.
struct Residual {
    double rms = 0;
    std::array<double, 6> b{};
};

// `e` is scratch space, reused across iterations: a fresh vector per call meant fresh pages
// from the kernel each time (a tenth of the fit's time went to page faults).
Residual residual(const RegistrationTemplate::Level& L, const Image& mov, const AffineWarp& w_level,
                  bool with_b, std::vector<double>& e) {
    Residual r;
    const int nc = L.ref.channels;
    const size_t n = L.pixels.size();
    e.resize(n * nc);
    std::vector<double> mean(nc, 0.0);
    const int mw = mov.width, mh = mov.height;
    const int xmax = std::max(mw - 2, 0), ymax = std::max(mh - 2, 0);
    for (size_t i = 0; i < n; ++i) {
        int x = L.pixels[i] % L.ref.width, y = L.pixels[i] / L.ref.width;
        Vec2 p = w_level.apply(x + 0.5, y + 0.5);
        // Bilinear at p (pixel centres at i + 0.5, edges clamped), weights shared by channels.
        double fx = std::clamp(double(p.x) - 0.5, 0.0, double(mw - 1));
        double fy = std::clamp(double(p.y) - 0.5, 0.0, double(mh - 1));
        int x0 = std::min(int(fx), xmax), y0 = std::min(int(fy), ymax);
        int x1 = std::min(x0 + 1, mw - 1), y1 = std::min(y0 + 1, mh - 1);
        double tx = fx - x0, ty = fy - y0;
        const float* r0 = &mov.pixels[(size_t(y0) * mw) * nc];
        const float* r1 = &mov.pixels[(size_t(y1) * mw) * nc];
        for (int c = 0; c < nc; ++c) {
            double top = r0[x0 * nc + c] * (1 - tx) + r0[x1 * nc + c] * tx;
            double bot = r1[x0 * nc + c] * (1 - tx) + r1[x1 * nc + c] * tx;
            double v = float(top * (1 - ty) + bot * ty) - L.ref.at(x, y, c);
            e[i * nc + c] = v;
            mean[c] += v;
        }
    }
    for (double& m : mean) m /= double(std::max<size_t>(1, n));
    double ss = 0;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < nc; ++c) {
            double v = e[i * nc + c] - mean[c];
            ss += v * v;
            if (with_b) {
                const auto& sd = L.sd[i * nc + c];
                for (int k = 0; k < 6; ++k) r.b[k] += sd[k] * v;
            }
        }
    r.rms = std::sqrt(ss / double(std::max<size_t>(1, n * nc)));
    return r;
}

AffineWarp at_level(const AffineWarp& w, double s) {
    AffineWarp l = w;
    l.t = {w.t[0] / s, w.t[1] / s};
    l.cx = w.cx / s;
    l.cy = w.cy / s;
    return l;
}

}  // namespace

RegistrationTemplate::RegistrationTemplate(const Image& reference, const Image& mask) {
    std::vector<Image> refs{reference}, masks{mask};
    while (refs.size() < 5 && std::min(refs.back().width, refs.back().height) / 2 >= 24) {
        refs.push_back(half(refs.back(), false));
        masks.push_back(half(masks.back(), true));
    }
    const int nc = reference.channels;
    for (size_t li = 0; li < refs.size(); ++li) {
        Level L;
        L.ref = blur(refs[li], 1.0);
        L.mask = masks[li];
        L.scale = double(1 << li);
        for (int y = 0; y < L.ref.height; ++y)
            for (int x = 0; x < L.ref.width; ++x)
                if (L.mask.at(x, y, 0) > 0.5f) L.pixels.push_back(y * L.ref.width + x);
        // Steepest-descent images ∇T ∂W/∂p about the image centre, with their mask means
        // removed (projecting out the per-channel bias), and the constant Hessian.
        const double cx = 0.5 * reference.width / L.scale, cy = 0.5 * reference.height / L.scale;
        L.sd.resize(L.pixels.size() * nc);
        std::vector<std::array<double, 6>> sd_mean(nc);
        for (auto& m : sd_mean) m.fill(0);
        for (size_t i = 0; i < L.pixels.size(); ++i) {
            int x = L.pixels[i] % L.ref.width, y = L.pixels[i] / L.ref.width;
            double xc = x + 0.5 - cx, yc = y + 0.5 - cy;
            for (int c = 0; c < nc; ++c) {
                double gx = 0.5 * (L.ref.at(std::min(x + 1, L.ref.width - 1), y, c) -
                                   L.ref.at(std::max(x - 1, 0), y, c));
                double gy = 0.5 * (L.ref.at(x, std::min(y + 1, L.ref.height - 1), c) -
                                   L.ref.at(x, std::max(y - 1, 0), c));
                std::array<double, 6> s{gx * xc, gx * yc, gy * xc, gy * yc, gx, gy};
                L.sd[i * nc + c] = s;
                for (int k = 0; k < 6; ++k) sd_mean[c][k] += s[k];
            }
        }
        for (auto& m : sd_mean)
            for (double& v : m) v /= double(std::max<size_t>(1, L.pixels.size()));
        L.hessian.assign(36, 0.0);
        for (size_t i = 0; i < L.pixels.size(); ++i)
            for (int c = 0; c < nc; ++c) {
                auto& s = L.sd[i * nc + c];
                for (int k = 0; k < 6; ++k) s[k] -= sd_mean[c][k];
                for (int r = 0; r < 6; ++r)
                    for (int k = 0; k < 6; ++k) L.hessian[r * 6 + k] += s[r] * s[k];
            }
        levels_.push_back(std::move(L));
    }
}

RegistrationResult register_affine(const RegistrationTemplate& tmpl, const Image& moving,
                                   const AffineWarp& initial, int coarsest) {
    RegistrationResult result;
    AffineWarp start = initial;
    start.cx = 0.5 * tmpl.width();  // the steepest-descent images are taken about the centre
    start.cy = 0.5 * tmpl.height();
    result.warp = start;
    const auto& levels = tmpl.levels();
    const int top = std::clamp(coarsest, 0, int(levels.size()) - 1);
    std::vector<Image> movs{moving};
    while (int(movs.size()) <= top) movs.push_back(half(movs.back(), false));
    for (Image& m : movs) m = blur(m, 1.0);

    std::vector<double> scratch;
    result.rms_before = residual(levels[0], movs[0], start, false, scratch).rms;
    AffineWarp w = start;
    bool all_converged = true;
    for (int li = top; li >= 0; --li) {
        const auto& L = levels[li];
        if (L.pixels.size() < 32) continue;
        bool converged = false;
        for (int it = 0; it < 50; ++it) {
            ++result.iterations;
            Residual r = residual(L, movs[li], at_level(w, L.scale), true, scratch);
            std::vector<double> dp;
            try {
                dp = solve_linear(L.hessian, 6, std::vector<double>(r.b.begin(), r.b.end()), 1);
            } catch (const std::exception&) {
                break;  // a textureless level: leave the warp to the finer ones
            }
            // W ← W ∘ W(Δp)⁻¹: A' = A A_Δ⁻¹, t' = t − A' t_Δ (translation in level pixels).
            double a0 = 1 + dp[0], a1 = dp[1], a2 = dp[2], a3 = 1 + dp[3];
            double det = a0 * a3 - a1 * a2;
            if (!(std::abs(det) > 1e-9)) break;
            double i0 = a3 / det, i1 = -a1 / det, i2 = -a2 / det, i3 = a0 / det;
            std::array<double, 4> A = w.a;
            w.a = {A[0] * i0 + A[1] * i2, A[0] * i1 + A[1] * i3, A[2] * i0 + A[3] * i2,
                   A[2] * i1 + A[3] * i3};
            double tdx = dp[4] * L.scale, tdy = dp[5] * L.scale;
            w.t[0] -= w.a[0] * tdx + w.a[1] * tdy;
            w.t[1] -= w.a[2] * tdx + w.a[3] * tdy;
            double step = std::hypot(dp[4], dp[5]) + 0.5 * L.ref.width *
                                                         (std::abs(dp[0]) + std::abs(dp[1]) +
                                                          std::abs(dp[2]) + std::abs(dp[3]));
            if (step < 1e-3) {
                converged = true;
                break;
            }
        }
        all_converged = all_converged && converged;
    }
    // A warp that runs away (a feature-poor region, a wrong mask) is worse than none.
    const double size = std::max(tmpl.width(), tmpl.height());
    bool sane = std::abs(w.t[0]) < 0.25 * size && std::abs(w.t[1]) < 0.25 * size;
    for (int k = 0; k < 4; ++k)
        sane = sane && std::abs(w.a[k] - (k == 0 || k == 3 ? 1.0 : 0.0)) < 0.2;
    result.rms_after =
        sane ? residual(levels[0], movs[0], w, false, scratch).rms : result.rms_before;
    if (!sane || result.rms_after > result.rms_before) {
        result.warp = start;
        result.rms_after = result.rms_before;
        result.converged = false;
    } else {
        result.warp = w;
        result.converged = all_converged;
    }
    return result;
}

Image warp_image(const Image& img, const AffineWarp& warp) {
    auto cubic = [](double t, std::array<double, 4>& wts) {
        // Catmull-Rom (Keys, a = −0.5).
        double t2 = t * t, t3 = t2 * t;
        wts = {-0.5 * t3 + t2 - 0.5 * t, 1.5 * t3 - 2.5 * t2 + 1, -1.5 * t3 + 2 * t2 + 0.5 * t,
               0.5 * t3 - 0.5 * t2};
    };
    const int nc = img.channels;
    Image out(img.width, img.height, nc);
    out.channel_names = img.channel_names;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            Vec2 p = warp.apply(x + 0.5, y + 0.5);
            double fx = p.x - 0.5, fy = p.y - 0.5;
            int ix = int(std::floor(fx)), iy = int(std::floor(fy));
            std::array<double, 4> wx, wy;
            cubic(fx - ix, wx);
            cubic(fy - iy, wy);
            // The 4×4 neighbourhood's offsets, edges clamped, once for all channels.
            size_t col[4], row[4];
            for (int i = 0; i < 4; ++i) {
                col[i] = size_t(std::clamp(ix - 1 + i, 0, img.width - 1)) * nc;
                row[i] = size_t(std::clamp(iy - 1 + i, 0, img.height - 1)) * img.width * nc;
            }
            for (int c = 0; c < nc; ++c) {
                double s = 0;
                for (int j = 0; j < 4; ++j)
                    for (int i = 0; i < 4; ++i)
                        s += wy[j] * wx[i] * img.pixels[row[j] + col[i] + size_t(c)];
                out.at(x, y, c) = float(s);
            }
        }
    return out;
}

}  // namespace blanch::fitting

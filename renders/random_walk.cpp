// Random-walk subsurface transport (see renders/random_walk.h). Estimator per flight, for channel
// probabilities p_c chosen before the flight and the strategies' densities q_c:
//   scatter at t:  weight *= σs · Tr(t) / Σ_c p_c q_c(t)
//   reach surface: weight *= Tr(s)      / Σ_c p_c Q_c(s)
// Classical sampling (isotropic direction, distance ∝ σt_c e^{−σt_c t}) has q_c = σt_c Tr_c(t),
// Q_c = Tr_c(s). After the first flight a direction is instead drawn, with probability
// the guided fraction (WalkSettings), from Dwivedi's distribution p(μ) = 1/((ν0 − μ) L) about the
// entry's outward normal n (μ = cos θ to n; or about −n, toward the far side the entry's thickness
// tells of, with a probability rising with depth), and its distance from the stretched extinction
// σt_c (1 ∓ μ/ν0). q_c and Q_c are then the mixture over the classical and both guided
// strategies, each weighted by its probability and its direction pdf over the isotropic one
// (Cycles' random walk after Křivánek and d'Eon 2014 and Meng et al. 2016). That is the
// one-sample balance heuristic over strategies and channels: unbiased for every channel with
// positive throughput. The guided walk drifts toward the surface, so it leaves in far fewer
// flights; the isotropic phase function and its pdf cancel.
#include "renders/random_walk.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"

namespace blanch {

namespace {

Rgb transmittance(Rgb sigma_t, float t) {
    return {std::exp(-sigma_t.x * t), std::exp(-sigma_t.y * t), std::exp(-sigma_t.z * t)};
}

// The transmittances of the three strategies over distance t: classical e^{−σt t} and the
// guided stretches e^{−σt (1 ∓ m) t}, m = μ/ν0. Written as e^{−σt t} · g^{±1} with
// g = e^{σt t m}, the stretched pair costs one exp per channel instead of two; where σt t is
// so large that e^{−σt t} or g could leave float range, each is taken directly.
struct Transmittances {
    Rgb classical, forward, backward;
};
Transmittances transmittances(Rgb sigma_t, float t, float m, bool with_backward) {
    Transmittances out;
    for (int c = 0; c < 3; ++c) {
        float x = sigma_t[c] * t, e = std::exp(-x);
        out.classical[c] = e;
        if (x < 60) {
            float g = std::exp(x * m);
            out.forward[c] = e * g;
            out.backward[c] = with_backward ? e / g : 0.0f;
        } else {
            out.forward[c] = std::exp(-x * (1 - m));
            out.backward[c] = with_backward ? std::exp(-x * (1 + m)) : 0.0f;
        }
    }
    return out;
}

// Channel probabilities ∝ throughput · weight, the weight the single-scattering albedo
// (Cycles' choice: channels that will still carry energy after the next scatter get the
// samples) times (mfp_c / mfp_max)^WalkSettings::channel_mfp_exponent (long channels need
// their own flights). Falls back to throughput alone when every channel's weight is zero,
// and returns false if nothing is left.
bool channel_pdf(Rgb throughput, Rgb albedo, Rgb* pdf) {
    Rgb w;
    for (int i = 0; i < 3; ++i) w[i] = std::abs(throughput[i] * albedo[i]);
    float sum = w.x + w.y + w.z;
    if (!(sum > 0)) {
        w = Rgb(std::abs(throughput.x), std::abs(throughput.y), std::abs(throughput.z));
        sum = w.x + w.y + w.z;
        if (!(sum > 0)) return false;
    }
    *pdf = w / sum;
    return true;
}

int pick_channel(Rgb pdf, float u) {
    if (u < pdf.x) return 0;
    if (u < pdf.x + pdf.y) return 1;
    // Rounding can leave u above the sum; never return a channel of probability zero.
    return pdf.z > 0 ? 2 : (pdf.y > 0 ? 1 : 0);
}

// Dwivedi's diffusion parameter ν0 > 1 for single-scattering albedo a, the root of
// a ν0 atanh(1/ν0) = 1, from Křivánek and d'Eon's fit (2014, eq. 67; within 1e-4 of the root
// for a in 0.1..0.9999, checked against Newton's method). Clamped to [1.001, 1e4]: any ν0 > 1 gives
// an unbiased walk, and the clamp keeps the guiding pdf finite for a → 0 and a → 1.
float dwivedi_nu0(float a) {
    if (!(a > 0.02f)) return 1.001f;
    float e = std::pow(std::min(a, 1.0f), 2.44294f - 0.0215813f * a + 0.578637f / a);
    float nu0 = 1 / std::sqrt(std::max(1 - e, 1e-8f));
    return std::min(1e4f, std::max(1.001f, nu0));
}

// The Dwivedi direction density about the guide axis, in μ = cos θ ∈ [−1, 1]:
//   p(μ) = 1 / ((ν0 − μ) L),  L = ln((ν0 + 1)/(ν0 − 1)),
// sampled by inverting its CDF (written with expm1 so ν0 ≫ 1 keeps its precision).
float sample_dwivedi_cosine(float nu0, float log_term, float u) {
    // μ = ν0 − (ν0 + 1) e^{−u L}; for ν0 ≫ 1 (L → 0) the difference cancels, and expm1 keeps
    // it; otherwise exp is exact enough and much cheaper.
    float mu = log_term > 0.05f ? nu0 - (nu0 + 1) * std::exp(-u * log_term)
                                : -(nu0 + 1) * std::expm1(-u * log_term) - 1;
    return std::min(1.0f, std::max(-1.0f, mu));
}

void count(WalkStats* stats, uint64_t WalkStats::*field) {
    if (stats) ++(stats->*field);
}

}  // namespace

std::optional<WalkResult> random_walk(const EmbreeScene& scene, const WalkEntry& entry, Rgb sigma_s,
                                      Rgb sigma_t, Pcg32& rng, int max_bounces, WalkStats* stats) {
    WalkSettings settings;
    settings.max_bounces = max_bounces;
    return random_walk(scene, entry, sigma_s, sigma_t, rng, settings, stats);
}

std::optional<WalkResult> random_walk(const EmbreeScene& scene, const WalkEntry& entry, Rgb sigma_s,
                                      Rgb sigma_t, Pcg32& rng, const WalkSettings& settings,
                                      WalkStats* stats) {
    WalkRandom rnd(0);
    rnd.pcg() = rng;
    auto r = random_walk(scene, entry, sigma_s, sigma_t, rnd, settings, stats);
    rng = rnd.pcg();
    return r;
}

std::optional<WalkResult> random_walk(const EmbreeScene& scene, const WalkEntry& entry, Rgb sigma_s,
                                      Rgb sigma_t, WalkRandom& rng, const WalkSettings& settings,
                                      WalkStats* stats) {
    const float guided_fraction = settings.guided_fraction;
    const float roulette_below = settings.roulette_below;
    const int max_bounces = settings.max_bounces;
    const Vec3 entry_p = entry.p, dir_inside = entry.dir_inside;
    if (!(dot(dir_inside, entry.ng_outward) < 0)) {
        count(stats, &WalkStats::rejected);
        return std::nullopt;
    }
    // The walk starts ON the surface, but rays must start a little below it
    // (offset_ray_origin's depth eps), and scattering points within float error of a surface
    // could round to its outside. Moving such points eps deep darkens the reflectance by about
    // σt·eps (1 % in blue for skin at 0.5 m from the origin, 10 % at 30 m). So the walk keeps
    // its true position x and, while x lies in the skin layer less than eps below a surface
    // plane (the entry itself; scattering points that land there, below the plane of the
    // surface their flight's ray saw), traces each flight from x pushed to depth eps along
    // the plane's inward normal and corrects the hit distance to the true ray's: for a hit on
    // a plane with normal m, s = t − Δ (l·m)/(w·m), l the layer's outward normal and
    // Δ = eps − depth (exact for flat triangles). Correcting only the first flight and
    // pushing points near exits eps deep (as before) left a bias growing with the distance
    // from the origin: RandomWalk.FiniteSlabFarFromOriginMatchesAnalogReference.
    Vec3 n = normalize(entry.ng_outward);
    float eps = length(offset_ray_origin(entry_p, n, dir_inside) - entry_p);
    Vec3 x = entry_p;
    bool in_layer = true;
    Vec3 layer_n = n;       // outward normal of the layer's plane while in_layer
    float layer_depth = 0;  // true depth of x below that plane while in_layer
    Vec3 w = dir_inside;
    Rgb throughput(1.0f);

    // Guiding (module comment): ν0 from the most scattering channel, the one whose walks are
    // long; one ν0 for all channels keeps the MIS sum exact.
    float alpha_max = 0, sigma_t_guide = max_component(sigma_t);
    for (int i = 0; i < 3; ++i)
        if (sigma_t[i] > 0 && sigma_s[i] / sigma_t[i] > alpha_max) {
            alpha_max = sigma_s[i] / sigma_t[i];
            sigma_t_guide = sigma_t[i];
        }
    const float nu0 = dwivedi_nu0(alpha_max);
    // Per channel, the single-scattering albedo weighted by (mfp_c / mfp_max)^exponent: the
    // channel probabilities' factor beside the throughput (WalkSettings::channel_mfp_exponent).
    Rgb albedo;
    float sigma_t_min = 0;  // of the channels with any extinction
    for (int i = 0; i < 3; ++i)
        if (sigma_t[i] > 0 && (sigma_t_min == 0 || sigma_t[i] < sigma_t_min))
            sigma_t_min = sigma_t[i];
    for (int i = 0; i < 3; ++i) {
        albedo[i] = sigma_t[i] > 0 ? sigma_s[i] / sigma_t[i] : 0.0f;
        if (sigma_t[i] > 0 && settings.channel_mfp_exponent != 0)
            albedo[i] *= std::pow(sigma_t_min / sigma_t[i], settings.channel_mfp_exponent);
    }
    const float log_term = std::log1p(2 / (nu0 - 1));
    const Frame guide = Frame::from_normal(n);
    // Per flight after the first: the sampling strategies' weights in the MIS sum (each
    // strategy's probability times its direction pdf over the isotropic one), the forward and
    // backward guided extinction stretches 1 ∓ μ/ν0, and the stretch this flight's distance
    // was sampled with (1 for the classical strategy).
    float w_forward = 0, w_backward = 0, stretch_f = 1, stretch_b = 1, stretch = 1;
    float mu_over_nu0 = 0;
    // The far side below the entry (a finger's back): backward guiding toward it, with a
    // probability growing as the walk nears it (diffusion length ν0/σt).
    const bool known = entry.prim < scene.mesh().triangle_count();
    const float opposite = known ? scene.thickness(entry.prim, n) : 0.0f;
    // +1 if the mesh is wound counter-clockwise seen from outside the medium, −1 if inside out,
    // 0 if unknown or inconsistent across the mesh: every hit is then an exit, and a start
    // outside a convex edge goes undetected.
    const float winding = !known || !scene.consistently_wound()
                              ? 0.0f
                              : (dot(scene.winding_normal(entry.prim), n) >= 0 ? 1.0f : -1.0f);
    const float diffusion_length = nu0 / sigma_t_guide;
    // A walk that leaves the mesh's bounds has found a hole: it would never come back.
    const Vec3 slack(0.01f * length(scene.bounds_max() - scene.bounds_min()));
    const Vec3 lo = scene.bounds_min() - slack, hi = scene.bounds_max() + slack;

    for (int bounces = 0;; ++bounces) {
        Rgb pdf;
        if (!channel_pdf(throughput, albedo, &pdf)) {
            count(stats, &WalkStats::absorbed);
            return std::nullopt;
        }
        int c = pick_channel(pdf, rng.next());
        // 1 − u ∈ (0, 1], so the log is finite; σt_c = 0 gives t = ∞, a certain exit.
        float t = -std::log(1.0f - rng.next()) / (sigma_t[c] * stretch);
        // Flights trace only as far as the sampled distance (plus a float-error margin): most
        // end inside it, and a short ray is far cheaper than a closest hit over the whole mesh.
        // From the skin layer the traced ray is displaced by Δ, so it is traced to the end.
        const float shift = in_layer ? eps - layer_depth : 0.0f;
        float margin = 4 * eps;
        SurfaceHit hit;
        if (stats) ++stats->flights;
        Ray ray{in_layer ? x - layer_n * shift : x, w};
        if (!in_layer) ray.tmax = t + margin;
        bool surface = scene.intersect(ray, &hit);
        float s_hit = surface ? hit.t : 0.0f;  // the true ray's distance to the hit
        if (surface && in_layer) {
            float wm = dot(w, hit.ng);
            s_hit = std::max(0.0f, hit.t - (wm != 0 ? shift * dot(layer_n, hit.ng) / wm : 0.0f));
        }

        if (surface && t >= s_hit) {
            // The flight reaches the surface: probability Tr_c(s) for channel c.
            float s = s_hit;
            Rgb tr, q;
            if (bounces > 0) {
                Transmittances ts = transmittances(sigma_t, s, mu_over_nu0, w_backward > 0);
                tr = ts.classical;
                q = tr * (1 - guided_fraction) + ts.forward * w_forward + ts.backward * w_backward;
            } else {
                tr = q = transmittance(sigma_t, s);
            }
            if (winding * dot(hit.ng, w) < 0) {
                count(stats, &WalkStats::leaked);
                return std::nullopt;
            }
            float p = dot(pdf, q);
            if (!(p > 0)) {
                count(stats, &WalkStats::absorbed);
                return std::nullopt;
            }
            throughput *= tr / p;
            WalkResult r;
            r.p = hit.p;
            // Inside a closed mesh every hit is an exit; orient by the ray, not the winding,
            // so flipped or inconsistently wound triangles still exit the right way.
            bool flip = dot(hit.ng, w) < 0;
            r.ng = flip ? -hit.ng : hit.ng;
            r.ns = flip ? -hit.ns : hit.ns;
            if (dot(r.ns, r.ng) <= 0) r.ns = r.ng;
            r.uv = hit.uv;
            r.prim = hit.prim;
            r.material = hit.material;
            r.weight = throughput;
            r.bounces = bounces;
            r.w_exit = w;
            count(stats, &WalkStats::exited);
            return r;
        }

        // Scatter at t: density Σ p_c σt_c Tr_c(t), contribution σs Tr(t).
        Rgb tr, q;
        if (bounces > 0) {
            Transmittances ts = transmittances(sigma_t, t, mu_over_nu0, w_backward > 0);
            tr = ts.classical;
            q = sigma_t * (tr * (1 - guided_fraction) + ts.forward * (w_forward * stretch_f) +
                           ts.backward * (w_backward * stretch_b));
        } else {
            tr = transmittance(sigma_t, t);
            q = sigma_t * tr;
        }
        float p = dot(pdf, q);
        if (!(p > 0)) {
            count(stats, &WalkStats::absorbed);
            return std::nullopt;
        }
        throughput *= sigma_s * tr / p;
        // Russian roulette on low throughput: survive with probability m / roulette_below and
        // carry the weight up by the same factor, so the estimate stays unbiased while walks
        // that have lost almost everything stop early instead of running into the cap.
        float m = max_component(throughput);
        if (m < roulette_below) {
            float survive = m / roulette_below;
            if (!(survive > 0) || rng.stream() >= survive) {
                count(stats, &WalkStats::absorbed);
                return std::nullopt;
            }
            throughput = throughput / survive;
        }
        if (bounces >= max_bounces) {
            count(stats, &WalkStats::max_bounces);
            return std::nullopt;
        }
        // The true scattering point. It is in a layer if it lies less than eps below the plane
        // of the surface this flight's ray saw beyond it, or, from a layer, below that
        // layer's plane.
        x = x + w * t;
        float below_hit = 0;
        Vec3 hit_out(0.0f);
        if (surface) {
            hit_out = dot(hit.ng, w) >= 0 ? hit.ng : -hit.ng;
            below_hit = (s_hit - t) * dot(w, hit_out);
        }
        if (surface && below_hit < eps) {
            in_layer = true;
            layer_n = hit_out;
            layer_depth = std::max(0.0f, below_hit);
        } else if (in_layer) {
            layer_depth = std::max(0.0f, layer_depth - dot(w, layer_n) * t);
            in_layer = layer_depth < eps;
        }
        if (!(x.x >= lo.x && x.y >= lo.y && x.z >= lo.z && x.x <= hi.x && x.y <= hi.y &&
              x.z <= hi.z)) {
            count(stats, &WalkStats::leaked);
            return std::nullopt;
        }
        // Next direction: one-sample MIS between the isotropic phase function and the Dwivedi
        // distribution about the entry's outward normal n (forward) or about −n (backward,
        // toward the opposite side); the guided strategies then also stretch the distance.
        float backward = 0;
        if (opposite > 0) {
            float depth = std::min(std::max(dot(x - entry_p, -n), 0.0f), opposite);
            backward = 1 / (1 + std::exp((opposite - 2 * depth) / diffusion_length));
        }
        // Every draw is taken whether used or not: a fixed order keeps each stratified
        // dimension (WalkRandom) to one role.
        bool guided = rng.next() < guided_fraction;
        bool to_back = rng.next() < backward && guided;
        float u0 = rng.next();
        Vec2 u(u0, rng.next());
        float mu;
        if (guided) {
            mu = sample_dwivedi_cosine(nu0, log_term, u.x);
            float st = std::sqrt(std::max(0.0f, 1 - mu * mu)), phi = 2 * kPi * u.y;
            if (to_back) mu = -mu;
            w = guide.to_world(Vec3(st * std::cos(phi), st * std::sin(phi), mu));
        } else {
            w = sample_uniform_sphere(u);
            mu = std::min(1.0f, std::max(-1.0f, dot(w, n)));
        }
        // p_dwivedi(ω) / p_iso(ω) = (1/(2π (ν0 ∓ μ) L)) / (1/(4π)).
        w_forward = guided_fraction * (1 - backward) * 2 / ((nu0 - mu) * log_term);
        w_backward = guided_fraction * backward * 2 / ((nu0 + mu) * log_term);
        mu_over_nu0 = mu / nu0;
        stretch_f = 1 - mu_over_nu0;
        stretch_b = 1 + mu_over_nu0;
        stretch = !guided ? 1.0f : (to_back ? stretch_b : stretch_f);
    }
}

}  // namespace blanch

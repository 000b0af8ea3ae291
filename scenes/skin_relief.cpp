// The skin's micro-relief (scenes/skin_relief.h): ridges, creases and pores as functions of the
// rest-pose point.
#include "scenes/skin_relief.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scenes/value_noise.h"

namespace blanch {

namespace {

float smoothstep(float e0, float e1, float x) {
    float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

// The nearest pad and the point's distance from its centre.
int nearest_pad(const ReliefLayout& l, Vec3 p, float* dist) {
    int best = -1;
    *dist = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < l.pads.size(); ++i) {
        float d = length(p - l.pads[i].centre);
        if (d < *dist) *dist = d, best = int(i);
    }
    return best;
}

int nearest_joint(const ReliefLayout& l, Vec3 p) {
    int best = -1;
    float bd = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < l.joints.size(); ++i) {
        float d = length(p - l.joints[i].centre);
        if (d < bd) bd = d, best = int(i);
    }
    return best;
}

// Distance from the pad centre along the skin, taking the pad as a cylinder of the finger's
// radius around the bone: the straight length along the axis, the arc across it.
float pad_distance_m(const ReliefPad& pad, Vec3 p) {
    Vec3 rel = p - pad.centre;
    float along = dot(rel, pad.axis);
    float chord = length(rel - pad.axis * along);
    float R = pad.radius_m;
    float across = R > 0 ? 2 * R * std::asin(std::min(1.0f, chord / (2 * R))) : chord;
    return std::sqrt(along * along + across * across);
}

struct JointPlace {
    float along_m = 0;  // signed distance past the joint centre along the bone
    float weight = 0;   // within the finger's cross-section there
    float side = 0;     // cosine of the normal with the joint's dorsal direction
};

JointPlace joint_place(const ReliefJoint& j, Vec3 p, Vec3 n) {
    JointPlace out;
    Vec3 rel = p - j.centre;
    out.along_m = dot(rel, j.axis);
    float radial = length(rel - j.axis * out.along_m);
    out.weight = (1 - smoothstep(1.3f * j.radius_m, 1.7f * j.radius_m, radial)) *
                 (1 - smoothstep(0.6f * j.radius_m, 0.9f * j.radius_m, std::abs(out.along_m)));
    out.side = dot(n, j.dorsal);
    return out;
}

float pad_weight(const ReliefPad& pad, float dist, Vec3 n) {
    return smoothstep(0.2f, 0.5f, dot(n, pad.palmar)) *
           (1 - smoothstep(0.75f * pad.reach_m, pad.reach_m, dist));
}

float pore_weight(const ReliefLayout& l, Vec3 n, float ridges, float nail) {
    return smoothstep(0.2f, 0.5f, dot(n, l.hand_dorsal)) * (1 - ridges) *
           (1 - std::clamp(nail, 0.0f, 1.0f));
}

float gauss(float x, float sigma) {
    return std::exp(-0.5f * x * x / (sigma * sigma));
}

// Sum of Gaussian dimples (depth 1) at one jittered point per cell (80 % of the cells), each
// measured across the surface (distance in the tangent plane of n) and faded with its height
// off the surface, so that the cells a surface cuts give it about one pore per cell area.
float pores(const ReliefOptions& o, Vec3 p_mm, Vec3 n) {
    const float S = o.pore_spacing_mm;
    Vec3 q = p_mm / S;
    int64_t ci = int64_t(std::floor(q.x)), cj = int64_t(std::floor(q.y)),
            ck = int64_t(std::floor(q.z));
    float sum = 0;
    for (int64_t i = ci - 1; i <= ci + 1; ++i)
        for (int64_t j = cj - 1; j <= cj + 1; ++j)
            for (int64_t k = ck - 1; k <= ck + 1; ++k) {
                if (lattice(41, i, j, k) > 0.6f) continue;
                Vec3 c(float(i) + 0.5f + 0.35f * lattice(42, i, j, k),
                       float(j) + 0.5f + 0.35f * lattice(43, i, j, k),
                       float(k) + 0.5f + 0.35f * lattice(44, i, j, k));
                Vec3 d = (q - c) * S;
                float off = dot(d, n);
                float across = length(d - n * off);
                if (across < 4 * o.pore_radius_mm)
                    sum += gauss(across, o.pore_radius_mm) * gauss(off, 0.3f * S);
            }
    return sum;
}

}  // namespace

ReliefWeights relief_weights(const ReliefLayout& l, Vec3 p, Vec3 n, float nail) {
    ReliefWeights w;
    float dist;
    w.pad = nearest_pad(l, p, &dist);
    if (w.pad >= 0) w.ridges = pad_weight(l.pads[size_t(w.pad)], dist, n);
    if (w.ridges <= 0) w.pad = -1;
    int j = nearest_joint(l, p);
    if (j >= 0) w.creases = joint_place(l.joints[size_t(j)], p, n).weight;
    w.pores = pore_weight(l, n, w.ridges, nail);
    return w;
}

float skin_relief_mm(const ReliefLayout& l, const ReliefOptions& o, Vec3 p, Vec3 n, float nail) {
    const Vec3 p_mm = p * 1000.0f;
    float h = 0, ridges = 0, dist;
    int pad = nearest_pad(l, p, &dist);
    if (pad >= 0) {
        const ReliefPad& P = l.pads[size_t(pad)];
        ridges = pad_weight(P, dist, n);
        if (ridges > 0) {
            // The warp bends the rings by under a third of a period over ~3 mm, so the local
            // period stays within a few per cent of the one asked for.
            float r_mm = 1000 * pad_distance_m(P, p) +
                         0.3f * o.ridge_period_mm * value_noise(31 + uint64_t(pad), p_mm / 3.0f);
            h += ridges * o.ridge_amplitude_mm * std::cos(2 * kPi * r_mm / o.ridge_period_mm);
        }
    }
    int j = nearest_joint(l, p);
    if (j >= 0) {
        JointPlace jp = joint_place(l.joints[size_t(j)], p, n);
        if (jp.weight > 0) {
            const float y = 1000 * jp.along_m, w = o.crease_width_mm;
            // Palmar flexion creases: two furrows 0.6 mm either side of the joint line.
            float palmar = gauss(y - 0.6f, w) + gauss(y + 0.6f, w);
            // Dorsal wrinkles: five shallow, slightly wavy furrows 1 mm apart.
            float yw = y + 0.3f * value_noise(51 + uint64_t(j), p_mm / 2.0f);
            float dorsal = 0;
            for (int k = -2; k <= 2; ++k) dorsal += gauss(yw - float(k), w);
            dorsal *= 0.5f * gauss(y, 2.5f);
            h -= jp.weight * o.crease_depth_mm *
                 (smoothstep(0.1f, 0.5f, -jp.side) * palmar +
                  smoothstep(0.2f, 0.5f, jp.side) * dorsal);
        }
    }
    float pw = pore_weight(l, n, ridges, nail);
    if (pw > 0) h -= pw * o.pore_depth_mm * pores(o, p_mm, n);
    return h;
}

}  // namespace blanch

// The skin's relief height map (scenes/skin_relief.h, baked by scenes/bake.h): the fingerprint
// ridges' period, measured by a Fourier transform of the baked map over each pad and converted
// to millimetres on the skin with the atlas's own texel size there, is the one asked for; the
// creases dip over the joints and the pores dot the back of the hand, and not the other way
// round.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry/gltf.h"
#include "geometry/skinning.h"
#include "scenes/bake.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;
using namespace blanch;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Hand {
    GltfAsset asset;
    ControlMesh mesh;
    ReliefLayout layout;
};

const Hand& hand() {
    static Hand* h = nullptr;
    if (!h) {
        h = new Hand;
        h->asset = load_gltf(source_dir() + "/scenes/assets/hand/right.glb");
        h->mesh = skin_mesh(h->asset);
        h->layout = relief_layout(h->asset, finger_frames(h->asset, BakeOptions{}));
    }
    return *h;
}

// The triangle of the control mesh (as the bake rasterises it) nearest to p: its uv centroid
// and the atlas's Jacobian there, millimetres per texel of an N x N map along u and v.
struct AtlasPatch {
    Vec2 uv;
    Vec3 dp_du_mm, dp_dv_mm;
};

AtlasPatch patch_at(const ControlMesh& m, Vec3 p, int N) {
    AtlasPatch best;
    float bd = std::numeric_limits<float>::infinity();
    size_t k = 0;
    for (size_t f = 0; f < m.face_count(); ++f) {
        int n = m.face_sizes[f];
        for (int c = 1; c + 1 < n; ++c) {
            uint32_t i[3] = {m.face_vertices[k], m.face_vertices[k + size_t(c)],
                             m.face_vertices[k + size_t(c) + 1]};
            Vec3 centroid = (m.positions[i[0]] + m.positions[i[1]] + m.positions[i[2]]) / 3.0f;
            float d = length(centroid - p);
            Vec2 d1 = m.uvs[i[1]] - m.uvs[i[0]], d2 = m.uvs[i[2]] - m.uvs[i[0]];
            float det = d1.x * d2.y - d1.y * d2.x;
            if (d < bd && std::abs(det) > 1e-12f) {
                bd = d;
                Vec3 e1 = m.positions[i[1]] - m.positions[i[0]],
                     e2 = m.positions[i[2]] - m.positions[i[0]];
                // Metres per unit uv, then millimetres per texel.
                float s = 1000.0f / (det * float(N));
                best.dp_du_mm = (e1 * d2.y - e2 * d1.y) * s;
                best.dp_dv_mm = (e2 * d1.x - e1 * d2.x) * s;
                best.uv = (m.uvs[i[0]] + m.uvs[i[1]] + m.uvs[i[2]]) * (1.0f / 3);
            }
        }
        k += size_t(n);
    }
    return best;
}

// The ridge period in mm over a W x W window of `height` centred on the patch: the peak of
// the Hann-windowed power spectrum (a DFT on a fine frequency grid), each texel frequency
// f = (fu, fv) converted to cycles per mm on the skin by |k| = sqrt(fᵀ (JᵀJ)⁻¹ f).
double ridge_period_mm(const Image& height, const AtlasPatch& patch, int W) {
    const int x0 = int(patch.uv.x * height.width) - W / 2,
              y0 = int(patch.uv.y * height.height) - W / 2;
    std::vector<double> v(size_t(W) * W);
    double mean = 0;
    for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x) mean += v[size_t(y) * W + x] = height.at(x0 + x, y0 + y, 0);
    mean /= double(W) * W;
    for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x) {
            double hann = std::sin(kPi * (x + 0.5) / W) * std::sin(kPi * (y + 0.5) / W);
            v[size_t(y) * W + x] = (v[size_t(y) * W + x] - mean) * hann * hann;
        }
    const Vec3 a = patch.dp_du_mm, b = patch.dp_dv_mm;
    const double g11 = dot(a, a), g12 = dot(a, b), g22 = dot(b, b), det = g11 * g22 - g12 * g12;
    const int F = 80;  // frequency grid over [-0.5, 0.5] cycles per texel
    // Separable: rows first (R(y, fu)), then columns, with a table of e^(-2πi f x).
    const int NF = 2 * F + 1;
    std::vector<double> c(size_t(NF) * W), s(size_t(NF) * W);
    for (int i = 0; i < NF; ++i)
        for (int x = 0; x < W; ++x) {
            double ph = -2 * kPi * (0.5 * (i - F) / F) * x;
            c[size_t(i) * W + x] = std::cos(ph);
            s[size_t(i) * W + x] = std::sin(ph);
        }
    std::vector<double> rr(size_t(NF) * W), ri(size_t(NF) * W);
    for (int y = 0; y < W; ++y)
        for (int i = 0; i < NF; ++i) {
            double re = 0, im = 0;
            for (int x = 0; x < W; ++x) {
                re += v[size_t(y) * W + x] * c[size_t(i) * W + x];
                im += v[size_t(y) * W + x] * s[size_t(i) * W + x];
            }
            rr[size_t(i) * W + y] = re;
            ri[size_t(i) * W + y] = im;
        }
    double best_power = -1, best_k = 0;
    for (int iv = 0; iv < NF; ++iv)
        for (int iu = 0; iu < NF; ++iu) {
            double fu = 0.5 * (iu - F) / F, fv = 0.5 * (iv - F) / F;
            double k2 = (g22 * fu * fu - 2 * g12 * fu * fv + g11 * fv * fv) / det;
            // Above a period of 2 mm: the slow shading of the pad and the window's edge.
            if (k2 < 0.25) continue;
            double re = 0, im = 0;
            for (int y = 0; y < W; ++y) {
                double a_re = rr[size_t(iu) * W + y], a_im = ri[size_t(iu) * W + y];
                double b_re = c[size_t(iv) * W + y], b_im = s[size_t(iv) * W + y];
                re += a_re * b_re - a_im * b_im;
                im += a_re * b_im + a_im * b_re;
            }
            double power = re * re + im * im;
            if (power > best_power) best_power = power, best_k = std::sqrt(k2);
        }
    return best_k > 0 ? 1 / best_k : 0;
}

Image bake(const ReliefOptions& o, int N) {
    const Hand& h = hand();
    return bake_height(h.asset, h.layout, o, N, 4, Image());
}

}  // namespace

// The period measured on the index, middle and ring pads (the thumb's and pinky's pads are
// split by the atlas's seams near their centres) at the default height map size for the default
// bake (2048), for the default period and a wider one: a bake that ignored the period asked
// for, or laid it out in texels or uv rather than millimetres, fails.
TEST(SkinRelief, RidgePeriodMeasuredByFftOfTheBakedMapIsTheOneAskedFor) {
    const int N = 2048;
    for (float period : {0.47f, 0.62f}) {
        ReliefOptions o;
        o.ridge_period_mm = period;
        Image height = bake(o, N);
        for (int f = 1; f <= 3; ++f) {
            const ReliefPad& pad = hand().layout.pads[size_t(f)];
            AtlasPatch patch = patch_at(hand().mesh, pad.centre, N);
            double texel_mm = std::sqrt(length(cross(patch.dp_du_mm, patch.dp_dv_mm)));
            double measured = ridge_period_mm(height, patch, 40);
            std::printf("finger %d: asked %.3f mm, measured %.3f mm (texel %.3f mm)\n", f, period,
                        measured, texel_mm);
            EXPECT_NEAR(measured / period, 1.0, 0.10) << "finger " << f;
        }
    }
}

// Creases: the palmar side of every interphalangeal joint dips by most of the crease depth;
// pores: the back of the hand holds dimples (most texels near 0, a few well below), and no
// ridge oscillation; ridges: only on the pads.
TEST(SkinRelief, CreasesAtTheJointsPoresOnTheBackRidgesOnlyOnThePads) {
    const Hand& h = hand();
    ReliefOptions o;
    // The distal joints' furrows lie at the edge of the pads' ridges: creases alone here.
    ReliefOptions creases = o;
    creases.ridge_amplitude_mm = 0;
    // At each joint's palmar furrow line (0.6 mm past the joint) on the palmar surface.
    for (size_t j = 0; j < h.layout.joints.size(); ++j) {
        const ReliefJoint& J = h.layout.joints[j];
        Vec3 n = -J.dorsal;
        Vec3 p = J.centre + J.axis * 0.0006f + n * J.radius_m;
        float depth = -skin_relief_mm(h.layout, creases, p, n, 0.0f);
        EXPECT_GT(depth, 0.6f * o.crease_depth_mm) << "joint " << j;
        // A millimetre and a half from the furrows the skin is flat again.
        Vec3 q = J.centre + J.axis * 0.0021f + n * J.radius_m;
        EXPECT_LT(std::abs(skin_relief_mm(h.layout, creases, q, n, 0.0f)), 0.2f * o.crease_depth_mm)
            << "joint " << j;
    }
    // Pores on the back of the hand: a 3 x 3 mm patch over the back of the middle metacarpal
    // at 0.03 mm steps.
    int mc = joint_index(h.asset, "middle-finger-metacarpal");
    ASSERT_GE(mc, 0);
    const Vec3 up = h.layout.hand_dorsal;
    Vec3 back = joint_world_transforms(h.asset)[size_t(mc)].translation_part() + up * 0.012f;
    Vec3 t1 = normalize(cross(up, std::abs(up.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
    Vec3 t2 = cross(up, t1);
    int dips = 0, flat = 0, samples = 0;
    for (int i = 0; i < 100; ++i)
        for (int k = 0; k < 100; ++k) {
            Vec3 p = back + t1 * (0.00003f * float(i)) + t2 * (0.00003f * float(k));
            ReliefWeights w = relief_weights(h.layout, p, up, 0.0f);
            EXPECT_EQ(w.ridges, 0.0f);
            float v = skin_relief_mm(h.layout, o, p, up, 0.0f);
            EXPECT_LE(v, 0.0f);
            dips += v < -0.5f * o.pore_depth_mm;
            flat += v > -0.05f * o.pore_depth_mm;
            ++samples;
        }
    std::printf("pores: %d of %d samples below half the depth, %d flat\n", dips, samples, flat);
    EXPECT_GT(dips, samples / 100) << "no pores";
    EXPECT_GT(flat, samples / 3) << "pores everywhere";
    // No pores on the nail plate.
    EXPECT_EQ(relief_weights(h.layout, back, h.layout.hand_dorsal, 1.0f).pores, 0.0f);
    // Each pad's centre is ridged, by its own pad; the back of the fingertip is not.
    for (size_t f = 0; f < h.layout.pads.size(); ++f) {
        const ReliefPad& pad = h.layout.pads[f];
        std::printf("pad %zu: centre (%.4f, %.4f, %.4f) m, palmar (%.3f, %.3f, %.3f)\n", f,
                    pad.centre.x, pad.centre.y, pad.centre.z, pad.palmar.x, pad.palmar.y,
                    pad.palmar.z);
        ReliefWeights w = relief_weights(h.layout, pad.centre, pad.palmar, 0.0f);
        EXPECT_EQ(w.pad, int(f));
        EXPECT_GT(w.ridges, 0.99f);
        ReliefWeights back_of_tip = relief_weights(h.layout, pad.centre, -pad.palmar, 0.0f);
        EXPECT_EQ(back_of_tip.ridges, 0.0f);
    }
}

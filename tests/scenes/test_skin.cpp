// The skin material on the real hand and model: the Figure 10 formula, zero force, whitening,
// and `blanch compare` end to end (the translucency of thin parts is rendered in
// tests/renders/test_skin_translucency.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bsdf/skin_material.h"
#include "core/color.h"
#include "scenes/bake.h"
#include "scenes/job.h"
#include "scenes/skin_resources.h"
#include "support/cli_run.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;

using namespace blanch;
namespace fs = std::filesystem;

namespace {

const std::string kModel = source_dir() + "/scenes/models/default";

struct Fixture {
    GltfAsset asset = load_gltf(source_dir() + "/scenes/assets/hand/right.glb");
    SkinResources resources;
    std::shared_ptr<const fitting::FingertipModel> model = resources.model(kModel);
    std::shared_ptr<const SkinTextures> tex = resources.textures(kModel, asset, 512, "", "");
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

SkinMaterial material_at(const FingerForces& forces, SkinMode mode = SkinMode::Shader) {
    SkinParams p;
    p.mode = mode;
    return SkinMaterial(fixture().tex, finger_coefficients(*fixture().model, forces), p);
}

/// Texel centres of the stia texture on a fingertip (alpha > 0.5) of `finger`.
std::vector<Vec2> fingertip_texels(int finger, float max_t = 1.0f) {
    const Image& stia = fixture().tex->stia.image();
    std::vector<Vec2> out;
    for (int y = 0; y < stia.height; ++y)
        for (int x = 0; x < stia.width; ++x)
            if (stia.at(x, y, 3) > 0.5f && std::lround(stia.at(x, y, 2)) == finger &&
                stia.at(x, y, 1) < max_t)
                out.push_back({(x + 0.5f) / stia.width, (y + 0.5f) / stia.height});
    return out;
}

}  // namespace

// At texel centres the bilinear lookups return the texels themselves, so the material's
// albedo must equal the paper's Figure 10 evaluated here in double precision.
TEST(Skin, ShaderAlbedoIsFigure10AtEveryFingertipTexel) {
    FingerForces forces{3.0, 8.0, 5.0, 0.0, 11.0};
    SkinMaterial m = material_at(forces);
    auto y = finger_coefficients(*fixture().model, forces);
    const SkinTextures& t = *fixture().tex;
    size_t checked = 0;
    for (int finger : {0, 1, 2, 4}) {
        for (Vec2 uv : fingertip_texels(finger)) {
            SkinSample s = m.evaluate(uv);
            Rgb base = t.base.sample_rgb(uv);
            float a = t.stia.sample(uv, 3);
            Vec2 st(t.stia.sample(uv, 0), t.stia.sample(uv, 1));
            double dq = 0;
            for (int k = 0; k < 4; ++k)
                dq += double(y[size_t(finger)][size_t(k)]) * t.eigen.sample(st, k);
            for (int c = 0; c < 3; ++c) {
                double b = std::clamp(double(base[c]), 0.0, 1.0);
                double alpha = -std::log(std::max(b, 1.0 / 4096)) + dq * double(t.sigma_h[c]);
                double expected = (1 - a) * b + a * std::clamp(std::exp(-alpha), 0.0, 1.0);
                ASSERT_NEAR(s.shader_albedo[c], expected, 2e-6) << "finger " << finger;
            }
            EXPECT_EQ(s.finger, finger);
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000u);
}

// No contact, no change: at 0 N the shader albedo is the base (the model's zero); and the
// change grows from there continuously, in proportion to the force (the model's slope at the
// reference), so a jump as the force leaves 0 N (a smoothed spline off its zero) fails it.
TEST(Skin, AlbedoLeavesTheNaiveOneContinuouslyWithForce) {
    auto largest_change = [](double force_n) {
        SkinMaterial m = material_at({0, force_n, 0, 0, 0});
        double worst = 0;
        for (Vec2 uv : fingertip_texels(1)) {
            SkinSample s = m.evaluate(uv);
            worst = std::max({worst, double(std::abs(s.shader_albedo.x - s.base.x)),
                              double(std::abs(s.shader_albedo.y - s.base.y)),
                              double(std::abs(s.shader_albedo.z - s.base.z))});
        }
        return worst;
    };
    const double at_0 = largest_change(0), at_small = largest_change(1e-4),
                 at_larger = largest_change(1e-2);
    EXPECT_EQ(at_0, 0.0);
    EXPECT_GT(at_larger, 0.0);
    EXPECT_LT(at_small, 0.03 * at_larger)
        << at_small << " at 1e-4 N, " << at_larger << " at 1e-2 N";
    SkinMaterial shader = material_at({0, 0, 0, 0, 0}),
                 naive = material_at({0, 0, 0, 0, 0}, SkinMode::Naive);
    for (Vec2 uv : fingertip_texels(1)) ASSERT_EQ(shader.albedo(uv), naive.albedo(uv));
}

// The model's whitening: blood leaves the distal nail (lower q), so its albedo brightens
// with force, monotonically, on the pressed finger only.
TEST(Skin, ForceWhitensTheDistalNailOfThePressedFingerOnly) {
    std::vector<Vec2> distal = fingertip_texels(1, 0.45f), other = fingertip_texels(3, 0.45f);
    ASSERT_GT(distal.size(), 50u);
    double previous = -1;
    for (double f : {0.0, 2.0, 5.0, 10.0}) {
        SkinMaterial m = material_at({0, f, 0, 0, 0});
        double lum = 0, lum_other = 0, dq = 0;
        for (Vec2 uv : distal) {
            lum += luminance(m.evaluate(uv).shader_albedo);
            dq += m.evaluate(uv).dq;
        }
        for (Vec2 uv : other) lum_other += luminance(m.evaluate(uv).shader_albedo);
        lum /= double(distal.size());
        EXPECT_GT(lum, previous) << f << " N";
        if (f > 0) {
            EXPECT_LT(dq, 0) << "quantity change must be negative (whitening) at " << f << " N";
        }
        previous = lum;
        SkinMaterial rest = material_at({0, 0, 0, 0, 0});
        double lum_rest = 0;
        for (Vec2 uv : other) lum_rest += luminance(rest.evaluate(uv).shader_albedo);
        EXPECT_EQ(lum_other, lum_rest);  // the ring finger is not pressed
    }
}

// No yellow blotch beside a nail: the model must change the skin only inside a finger's mask. For
// each finger pressed alone at a large force, every point of the atlas whose bilinear stia
// lookup can reach no texel of that finger's mask (its texel and the 8 around it, the atlas
// not wrapping) must have dq exactly 0 and exactly the naive albedo. Sampled at the texel's
// centre and near its four corners, where the lookups reach farthest.
TEST(Skin, DqIsZeroOutsideEachFingersMask) {
    const Image& stia = fixture().tex->stia.image();
    const int W = stia.width, H = stia.height;
    for (int finger = 0; finger < 5; ++finger) {
        FingerForces forces{0, 0, 0, 0, 0};
        forces[size_t(finger)] = 11.0;
        SkinMaterial m = material_at(forces);
        auto in_mask = [&](int x, int y) {
            return stia.at(x, y, 3) > 0 && std::lround(stia.at(x, y, 2)) == finger;
        };
        size_t outside = 0, inside_changed = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (in_mask(x, y)) {
                    if (m.evaluate({(x + 0.5f) / W, (y + 0.5f) / H}).dq != 0) ++inside_changed;
                    continue;
                }
                bool reach = false;
                for (int j = std::max(0, y - 1); j <= std::min(H - 1, y + 1); ++j)
                    for (int i = std::max(0, x - 1); i <= std::min(W - 1, x + 1); ++i)
                        reach = reach || in_mask(i, j);
                if (reach) continue;
                for (Vec2 o : {Vec2(0.5f, 0.5f), Vec2(0.01f, 0.01f), Vec2(0.99f, 0.01f),
                               Vec2(0.01f, 0.99f), Vec2(0.99f, 0.99f)}) {
                    Vec2 uv((float(x) + o.x) / float(W), (float(y) + o.y) / float(H));
                    SkinSample s = m.evaluate(uv);
                    ASSERT_EQ(s.dq, 0.0f) << "finger " << finger << " texel " << x << "," << y;
                    ASSERT_EQ(s.shader_albedo, s.base)
                        << "finger " << finger << " texel " << x << "," << y;
                }
                ++outside;
            }
        EXPECT_GT(outside, size_t(W) * size_t(H) / 2) << "finger " << finger;
        EXPECT_GT(inside_changed, 100u) << "finger " << finger << ": the force changes nothing";
    }
}

namespace {

/// Hand-made skin textures: a stia atlas and eigen textures, with the addressing given.
std::shared_ptr<SkinTextures> tiny_skin(const Image& stia, const Image& eigen, TextureWrap wrap) {
    auto tex = std::make_shared<SkinTextures>();
    Image base(stia.width, stia.height, 3);
    for (int y = 0; y < base.height; ++y)
        for (int x = 0; x < base.width; ++x) base.set_rgb(x, y, Rgb(0.6f, 0.4f, 0.3f));
    tex->base = Texture(std::make_shared<const Image>(base));
    tex->stia = Texture(std::make_shared<const Image>(stia), wrap);
    tex->eigen = Texture(std::make_shared<const Image>(eigen), wrap);
    return tex;
}

Image filled(int w, int h, std::vector<float> texel) {
    Image img(w, h, int(texel.size()));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (size_t c = 0; c < texel.size(); ++c) img.at(x, y, int(c)) = texel[c];
    return img;
}

}  // namespace

// A finger's chart on the atlas's right edge (column 7 of 8) must not reach the left edge,
// where another finger's region starts (columns 0-1, outside its mask): the atlas is a frame,
// not a tile. Repeat addressing (the code before the fix) blended the right edge's alpha into
// the left edge and changed the skin there with the left finger's coefficients.
TEST(Skin, AFingerChartAtTheAtlasEdgeDoesNotReachTheOppositeEdge) {
    Image stia = filled(8, 8, {0, 0, -1, 0});
    for (int y = 0; y < 8; ++y) {
        for (int c = 0; c < 4; ++c) stia.at(7, y, c) = std::vector<float>{0.5f, 0.5f, 1, 1}[c];
        stia.at(6, y, 2) = 1;  // a finger's region is wider than its alpha
        stia.at(0, y, 2) = stia.at(1, y, 2) = 3;
    }
    Image eigen = filled(4, 4, {0.1f, 0, 0, 0});
    FingerCoefficients y{};
    y[1][0] = y[3][0] = -5;
    SkinMaterial clamped(tiny_skin(stia, eigen, TextureWrap::ClampToEdge), y, SkinParams{});
    SkinMaterial wrapped(tiny_skin(stia, eigen, TextureWrap::Repeat), y, SkinParams{});
    EXPECT_NE(clamped.evaluate({7.5f / 8, 0.5f}).dq, 0.0f);  // inside the chart: whitened
    for (float v : {0.01f, 0.3f, 0.5f, 0.99f})
        for (float u : {0.001f, 0.02f, 0.06f, 0.2f}) {
            SkinSample s = clamped.evaluate({u, v});
            EXPECT_EQ(s.dq, 0.0f) << u << "," << v;
            EXPECT_EQ(s.shader_albedo, s.base) << u << "," << v;
        }
    // The fixture does exercise the edge: with wrapping, the left edge reads column 7.
    EXPECT_NE(wrapped.evaluate({0.001f, 0.5f}).dq, 0.0f);
}

// The eigen textures are the model's frame: the fingertip at the top row, the finger running
// off the bottom edge. A lookup in the top half-texel must hold the top row (0 here, beyond
// the tip) and not blend in the bottom row's change, as Repeat addressing did.
TEST(Skin, EigenLookupsHoldTheModelFramesEdge) {
    Image stia = filled(4, 4, {0.5f, 0.05f, 1, 1});  // t = 0.05: 0.2 texel into the top row
    Image eigen = filled(4, 4, {0, 0, 0, 0});
    for (int x = 0; x < 4; ++x) eigen.at(x, 3, 0) = 0.05f;  // the knuckle row changes
    FingerCoefficients y{};
    y[1][0] = -10;
    SkinMaterial clamped(tiny_skin(stia, eigen, TextureWrap::ClampToEdge), y, SkinParams{});
    SkinMaterial wrapped(tiny_skin(stia, eigen, TextureWrap::Repeat), y, SkinParams{});
    for (Vec2 uv : {Vec2(0.5f, 0.5f), Vec2(0.01f, 0.01f), Vec2(0.99f, 0.99f)}) {
        SkinSample s = clamped.evaluate(uv);
        EXPECT_EQ(s.finger, 1);
        EXPECT_EQ(s.dq, 0.0f);
        EXPECT_EQ(s.shader_albedo, s.base);
    }
    EXPECT_NE(wrapped.evaluate({0.5f, 0.5f}).dq, 0.0f);
}

TEST(Skin, CompareWritesImagesErrorsAndRelativeError) {
    fs::path dir = blanch::testing::scratch_root() / "compare";
    auto r = blanch::testing::run_blanch("compare -q --res 48x48 --spp 4 -o " + dir.string());
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"naive.exr", "shader.png", "subsurface.exr", "sheet.png",
                          "error_shader_vs_subsurface.png"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    std::ifstream in(dir / "compare.json");
    nlohmann::json j = nlohmann::json::parse(in);
    double rel = j["overall"]["relative_error"].get<double>();
    EXPECT_TRUE(std::isfinite(rel));
    EXPECT_GT(j["overall"]["pixels"].get<int>(), 100);
    EXPECT_GT(j["overall"]["rmse_naive_subsurface"].get<double>(), 0.0);
}

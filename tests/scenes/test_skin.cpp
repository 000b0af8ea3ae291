// The skin material on the real hand and model: the Figure 10 formula, zero force, whitening,
// translucency of thin parts in subsurface mode, and `blanch compare` end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bsdf/skin_material.h"
#include "core/color.h"
#include "core/rect_light.h"
#include "renders/render_image.h"
#include "scenes/bake.h"
#include "scenes/job.h"
#include "scenes/skin_resources.h"
#include "support/cli_run.h"
#include "support/scratch_dir.h"

using namespace blanch;
namespace fs = std::filesystem;

namespace {

const std::string kModel = std::string(BLANCH_SOURCE_DIR) + "/scenes/models/default";

struct Fixture {
    GltfAsset asset = load_gltf(std::string(BLANCH_SOURCE_DIR) + "/scenes/assets/hand/right.glb");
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

TEST(Skin, ZeroForceGivesExactlyTheNaiveAlbedo) {
    SkinMaterial shader = material_at({0, 0, 0, 0, 0}),
                 naive = material_at({0, 0, 0, 0, 0}, SkinMode::Naive);
    for (int finger = 0; finger < 5; ++finger)
        for (Vec2 uv : fingertip_texels(finger)) {
            SkinSample s = shader.evaluate(uv);
            ASSERT_EQ(s.shader_albedo, s.base);
            ASSERT_EQ(s.dq, 0.0f);
            ASSERT_EQ(shader.albedo(uv), naive.albedo(uv));
        }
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

// A thin sheet of skin lit only from behind: the side facing the camera receives no direct
// light, so in shader mode it is dark (only the dim environment), while subsurface transport
// carries the backlight through: translucency.
TEST(Skin, ThinBacklitSheetGlowsOnlyInSubsurfaceMode) {
    // A 2 mm thick, 10 cm square sheet in the z = 0 plane, closed box, outward winding.
    auto box = [](Vec3 lo, Vec3 hi) {
        TriangleMesh m;
        Vec3 c[8];
        for (int i = 0; i < 8; ++i)
            c[i] = Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        const uint32_t f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (auto& q : f) {
            uint32_t b = uint32_t(m.positions.size());
            Vec3 n = normalize(cross(c[q[1]] - c[q[0]], c[q[2]] - c[q[0]]));
            for (int k = 0; k < 4; ++k) {
                m.positions.push_back(c[q[k]]);
                m.normals.push_back(n);
                m.uvs.push_back({0.5f, 0.5f});
            }
            m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
        }
        m.material_ids.assign(m.indices.size() / 3, 0);
        return m;
    };
    auto tex = std::make_shared<SkinTextures>();
    Image base(1, 1, 3);
    base.set_rgb(0, 0, Rgb(0.8f, 0.5f, 0.4f));
    tex->base = Texture(std::make_shared<const Image>(base));
    double front[2];
    for (int mode = 0; mode < 2; ++mode) {
        Scene s;
        s.geometry =
            std::make_unique<EmbreeScene>(box({-0.05f, -0.05f, -0.001f}, {0.05f, 0.05f, 0.001f}));
        SkinParams p;
        p.mode = mode == 0 ? SkinMode::Shader : SkinMode::Subsurface;
        s.materials.push_back(std::make_unique<SkinMaterial>(tex, FingerCoefficients{}, p));
        s.lights = {std::make_shared<RectLight>(Vec3(0, 0, -0.1f), Vec3(0, 0, 1), Vec2(0.1f, 0.1f),
                                                Rgb(10))};
        s.center = Vec3(0);
        s.radius = 0.1f;
        CameraParams cam;
        cam.from = Vec3(0, 0, 0.2f);
        cam.at = Vec3(0);
        cam.fov_deg = 10;
        s.camera = Camera(cam, 16, 16);
        RenderSettings rs;
        rs.width = rs.height = 16;
        rs.spp = 64;
        RenderOptions o;
        o.quiet = true;
        RenderResult r = render_image(s, rs, o);
        double sum = 0;
        for (size_t px = 0; px < 256; ++px) sum += r.film.pixels[px * r.film.channels + 0];
        front[mode] = sum / 256;
        EXPECT_EQ(r.stats.invalid_samples, 0u);
    }
    EXPECT_LT(front[0], 1e-6);  // shader: opaque, no light reaches the front
    EXPECT_GT(front[1], 0.05);  // subsurface: red light through 2 mm of skin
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

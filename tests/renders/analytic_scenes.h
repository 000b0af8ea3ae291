// Small analytic scenes for integrator tests: an icosphere and a scene assembled directly
// from a mesh, one material and lights (no job file, no glTF), and the settings the tests
// render them with.
#pragma once
#include <map>
#include <memory>

#include "bsdf/diffuse_material.h"
#include "core/environment_light.h"
#include "core/rect_light.h"
#include "renders/render_image.h"
#include "scenes/scene.h"

namespace blanch::testing {

/// Unit icosphere (radius r, centre c) subdivided `levels` times, outward winding.
inline TriangleMesh icosphere(Vec3 c, float r, int levels) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                               4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                               6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    for (auto& p : v) p = normalize(p);
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back(normalize(v[a] + v[b]));
            return mid[key] = uint32_t(v.size() - 1);
        };
        std::vector<uint32_t> nf;
        for (size_t i = 0; i < f.size(); i += 3) {
            uint32_t a = f[i], b = f[i + 1], cc = f[i + 2];
            uint32_t ab = midpoint(a, b), bc = midpoint(b, cc), ca = midpoint(cc, a);
            nf.insert(nf.end(), {a, ab, ca, b, bc, ab, cc, ca, bc, ab, bc, ca});
        }
        f = nf;
    }
    TriangleMesh m;
    for (auto& p : v) {
        m.positions.push_back(c + p * r);
        m.normals.push_back(p);
    }
    m.indices = f;
    m.material_ids.assign(f.size() / 3, 0);
    return m;
}

/// Appends the quad a b c d (counter-clockwise seen from the side n points to) with normal n.
inline void add_quad(TriangleMesh& m, Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 n) {
    uint32_t i = uint32_t(m.positions.size());
    for (Vec3 p : {a, b, c, d}) {
        m.positions.push_back(p);
        m.normals.push_back(n);
    }
    m.indices.insert(m.indices.end(), {i, i + 1, i + 2, i, i + 2, i + 3});
}

/// A closed box, outward winding, with outward vertex normals per face.
inline TriangleMesh closed_box(Vec3 lo, Vec3 hi) {
    TriangleMesh m;
    Vec3 l = lo, h = hi;
    add_quad(m, {l.x, h.y, l.z}, {l.x, h.y, h.z}, {h.x, h.y, h.z}, {h.x, h.y, l.z}, {0, 1, 0});
    add_quad(m, {l.x, l.y, l.z}, {h.x, l.y, l.z}, {h.x, l.y, h.z}, {l.x, l.y, h.z}, {0, -1, 0});
    add_quad(m, {l.x, l.y, h.z}, {h.x, l.y, h.z}, {h.x, h.y, h.z}, {l.x, h.y, h.z}, {0, 0, 1});
    add_quad(m, {l.x, l.y, l.z}, {l.x, h.y, l.z}, {h.x, h.y, l.z}, {h.x, l.y, l.z}, {0, 0, -1});
    add_quad(m, {h.x, l.y, l.z}, {h.x, h.y, l.z}, {h.x, h.y, h.z}, {h.x, l.y, h.z}, {1, 0, 0});
    add_quad(m, {l.x, l.y, l.z}, {l.x, l.y, h.z}, {l.x, h.y, h.z}, {l.x, h.y, l.z}, {-1, 0, 0});
    m.material_ids.assign(m.indices.size() / 3, 0);
    return m;
}

/// A scene of one mesh with one diffuse material, lights, and a camera.
inline Scene make_scene(TriangleMesh mesh, Rgb albedo,
                        std::vector<std::shared_ptr<const Light>> lights, CameraParams cam,
                        int width, int height) {
    Scene s;
    s.geometry = std::make_unique<EmbreeScene>(std::move(mesh));
    s.materials.push_back(std::make_unique<DiffuseMaterial>(albedo));
    s.lights = std::move(lights);
    Vec3 lo = s.geometry->bounds_min(), hi = s.geometry->bounds_max();
    s.center = (lo + hi) * 0.5f;
    s.radius = 0.5f * length(hi - lo);
    for (size_t i = 0; i < s.lights.size(); ++i)
        if (s.lights[i]->is_infinite()) s.environment_index = int(i);
    s.camera = Camera(cam, width, height);
    return s;
}

/// A camera 4 units up +z looking at the origin, fov 20°: a unit sphere fills the frame's centre.
inline CameraParams looking_at_origin() {
    CameraParams c;
    c.from = Vec3(0, 0, 4);
    c.at = Vec3(0, 0, 0);
    c.up = Vec3(0, 1, 0);
    c.fov_deg = 20;
    return c;
}

/// Mean of channel c over the film's pixels where alpha == 1 (fully covered).
inline double mean_covered(const Image& film, int c) {
    double sum = 0;
    size_t n = 0;
    for (size_t p = 0; p < size_t(film.width) * film.height; ++p)
        if (film.pixels[p * film.channels + 3] == 1.0f) {
            sum += film.pixels[p * film.channels + c];
            ++n;
        }
    return n ? sum / double(n) : -1.0;
}

/// A unit icosphere under one rect light and a constant environment, seen from the front:
/// the adaptive-sampling and checkpoint tests' scene (a dim environment keeps the adaptive
/// brightness floor in play).
inline Scene lit_sphere_scene(int width, int height, float environment) {
    CameraParams cam;
    cam.from = Vec3(0.3f, 0.5f, 4);
    cam.fov_deg = 40;
    return make_scene(icosphere({0, 0, 0}, 1, 3), Rgb(0.7f),
                      {std::make_shared<RectLight>(Vec3(1, 2, 1), Vec3(-0.4f, -1, -0.4f),
                                                   Vec2(0.5f, 0.5f), Rgb(20)),
                       std::make_shared<EnvironmentLight>(Rgb(environment))},
                      cam, width, height);
}

/// A square `res`² render at `spp` samples a pixel and `depth` bounces.
inline RenderSettings square_settings(int res, int spp, int depth) {
    RenderSettings rs;
    rs.width = rs.height = res;
    rs.spp = spp;
    rs.max_depth = depth;
    return rs;
}

/// Render options that print nothing.
inline RenderOptions quiet_options() {
    RenderOptions o;
    o.quiet = true;
    return o;
}

}  // namespace blanch::testing

// The stia / base texture bake (paper section 5.1); see bake.h for the conventions and
// docs/bake.md for the method and its constants.
#include "scenes/bake.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/error.h"
#include "core/texture.h"
#include "geometry/skinning.h"
#include "geometry/subdivision.h"
#include "scenes/value_noise.h"

namespace blanch {

const std::array<const char*, kFingerCount> kFingerJointPrefix = {
    "thumb", "index-finger", "middle-finger", "ring-finger", "pinky-finger"};

namespace {

// How far from the bone a point may lie and still belong to the distal phalanx, and where
// alpha starts to fade with that distance, in units of the phalanx's measured surface radius.
// 1.5 reaches the whole surface (radii vary about ±20 % around the median) but not the
// neighbouring finger's, which is nearer to its own bone anyway.
constexpr float kRegionRadii = 1.5f, kFadeRadii = 1.25f;
// The bone is followed this many bone lengths past the distal joint when collecting the
// phalanx's vertices: the WebXR generic hand puts its tip joint halfway along the phalanx.
constexpr float kSearchBones = 2.2f;
// Mean procedural skin (linear): a light skin tone near the synthetic capture's skin.
constexpr Rgb kSkinTone(0.58f, 0.39f, 0.31f);

float smoothstep(float e0, float e1, float x) {
    float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

// The rest-pose mesh as the bake needs it: triangles over per-vertex UVs, with positions and
// smooth normals shared across UV seams (welded), so the 3D quantities are continuous where
// the atlas cuts the surface.
struct BakeMesh {
    std::vector<Vec3> positions;  // per file vertex
    std::vector<Vec3> normals;    // per file vertex, unit, from the welded mesh
    std::vector<Vec2> uvs;        // per file vertex
    std::vector<uint32_t> tris;   // 3 per triangle
    std::vector<int> tri_material;
};

BakeMesh bake_mesh(const GltfAsset& asset) {
    ControlMesh cm = skin_mesh(asset);
    if (cm.uvs.size() != cm.positions.size())
        throw InputError(asset.path, "the mesh has no TEXCOORD_0: nothing to bake the stia into");
    BakeMesh m;
    m.positions = cm.positions;
    m.uvs = cm.uvs;
    size_t k = 0;
    for (size_t f = 0; f < cm.face_count(); ++f) {
        int n = cm.face_sizes[f];
        for (int c = 1; c + 1 < n; ++c) {
            m.tris.insert(m.tris.end(), {cm.face_vertices[k], cm.face_vertices[k + c],
                                         cm.face_vertices[k + c + 1]});
            m.tri_material.push_back(cm.face_material_ids[f]);
        }
        k += size_t(n);
    }
    Weld w = weld_by_position(cm.positions);
    std::vector<Vec3> wn(w.positions.size());
    for (size_t t = 0; t < m.tris.size(); t += 3) {
        uint32_t a = w.ids[m.tris[t]], b = w.ids[m.tris[t + 1]], c = w.ids[m.tris[t + 2]];
        // Area-weighted: the cross product's length is twice the area.
        Vec3 n = cross(w.positions[b] - w.positions[a], w.positions[c] - w.positions[a]);
        wn[a] += n;
        wn[b] += n;
        wn[c] += n;
    }
    m.normals.resize(m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        Vec3 n = wn[w.ids[i]];
        float l = length(n);
        m.normals[i] = l > 0 ? n / l : Vec3(0, 0, 1);
    }
    return m;
}

float distance_to_segment(Vec3 p, Vec3 a, Vec3 dir, float len) {
    float t = std::clamp(dot(p - a, dir), 0.0f, len);
    return length(p - (a + dir * t));
}

// Where a 3D point of the surface falls in the fingertip frames.
struct StiaSample {
    int finger = -1;
    float s = 0, t = 0, alpha = 0;
    float nail = 0;
};

StiaSample classify(const std::array<FingerFrame, kFingerCount>& fingers, const BakeOptions& o,
                    const Texture& mask, Vec3 p, Vec3 n) {
    StiaSample out;
    // The nearest distal phalanx owns the point, if it is close enough to be on it: the
    // region is wider than where alpha > 0, so the finger index is constant under alpha.
    float best = std::numeric_limits<float>::infinity();
    int f = -1;
    for (int i = 0; i < kFingerCount; ++i) {
        const FingerFrame& F = fingers[i];
        float d = distance_to_segment(p, F.distal_joint, F.axis, F.tip_length);
        float y = dot(p - F.distal_joint, F.axis);
        if (d < kRegionRadii * F.radius && y > -F.radius && d < best) {
            best = d;
            f = i;
        }
    }
    if (f < 0) return out;
    const FingerFrame& F = fingers[f];
    Vec3 rel = p - F.distal_joint;
    float x = dot(rel, F.right) - F.lateral_offset, y = dot(rel, F.axis);
    // Orthographic projection onto the dorsal plane, as a dorsal photo sees the finger.
    float s = 0.5f + x / F.frame_size;
    float t = o.tip_t + (F.tip_length - y) / F.frame_size;
    out.finger = f;
    out.s = std::clamp(s, 0.0f, 1.0f);
    out.t = std::clamp(t, 0.0f, 1.0f);
    if (s <= 0 || s >= 1 || t <= 0 || t >= 1) return out;
    out.nail = nail_plate(o.nail, s, t, dot(n, F.dorsal));
    float a = smoothstep(o.normal_lo, o.normal_hi, dot(n, F.dorsal));
    a *= smoothstep(0.0f, o.feather, s) * smoothstep(0.0f, o.feather, 1 - s);
    a *= smoothstep(0.0f, o.feather, 1 - t);
    a *= 1 - smoothstep(kFadeRadii * F.radius, kRegionRadii * F.radius, best);
    if (a > 0 && mask.valid()) {
        // Clamp to the outer texel centres: the image wraps, the model frame does not.
        const Image& m = mask.image();
        Vec2 st(std::clamp(s, 0.5f / m.width, 1 - 0.5f / m.width),
                std::clamp(t, 0.5f / m.height, 1 - 0.5f / m.height));
        a *= std::clamp(mask.sample(st, 0), 0.0f, 1.0f);
    }
    out.alpha = std::clamp(a, 0.0f, 1.0f);
    return out;
}

// The base skin before the paste: the glTF texture when the material has one, else the
// procedural albedo.
Rgb skin_at(const BakeMesh& m, const std::vector<Texture>& textures,
            const std::vector<Rgb>& factors, int tri, Vec3 p, Vec2 uv) {
    int mat = m.tri_material[size_t(tri)];
    if (mat >= 0 && size_t(mat) < textures.size() && textures[size_t(mat)].valid())
        return textures[size_t(mat)].sample_rgb(uv) * factors[size_t(mat)];
    return procedural_skin_albedo(p);
}

// A texel's claim on the surface: the triangle and barycentrics of its nearest point.
struct TexelHit {
    float dist = std::numeric_limits<float>::infinity();  // in texels, 0 inside
    int tri = -1;
    float b1 = 0, b2 = 0;  // barycentrics of vertices 1 and 2
};

void closest_on_edge(Vec2 p, Vec2 a, Vec2 b, float& dist2, float& lambda) {
    Vec2 ab = b - a, ap = p - a;
    float l2 = ab.x * ab.x + ab.y * ab.y;
    float t = l2 > 0 ? std::clamp((ap.x * ab.x + ap.y * ab.y) / l2, 0.0f, 1.0f) : 0.0f;
    Vec2 d = p - (a + ab * t);
    dist2 = d.x * d.x + d.y * d.y;
    lambda = t;
}

// Rasterises every triangle in UV space (texel centres at (i + 0.5) / N) and claims the
// texels within `dilate` texels of it for its nearest point, so the charts grow a margin of
// correct values. Serial, in triangle order: the result does not depend on threads.
std::vector<TexelHit> rasterise(const BakeMesh& m, int N, int dilate) {
    std::vector<TexelHit> hits(size_t(N) * N);
    for (size_t t = 0; t < m.tris.size(); t += 3) {
        Vec2 q[3];
        for (int c = 0; c < 3; ++c) q[c] = m.uvs[m.tris[t + c]] * float(N);
        float area = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
        if (!(std::abs(area) > 1e-12f)) continue;  // degenerate in UV: nothing to cover
        float lo_x = std::min({q[0].x, q[1].x, q[2].x}) - dilate,
              hi_x = std::max({q[0].x, q[1].x, q[2].x}) + dilate,
              lo_y = std::min({q[0].y, q[1].y, q[2].y}) - dilate,
              hi_y = std::max({q[0].y, q[1].y, q[2].y}) + dilate;
        int x0 = std::max(0, int(std::floor(lo_x - 0.5f))),
            x1 = std::min(N - 1, int(std::ceil(hi_x)));
        int y0 = std::max(0, int(std::floor(lo_y - 0.5f))),
            y1 = std::min(N - 1, int(std::ceil(hi_y)));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                Vec2 p(x + 0.5f, y + 0.5f);
                float w1 =
                    ((p.x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (p.y - q[0].y)) /
                    area;
                float w2 =
                    ((q[1].x - q[0].x) * (p.y - q[0].y) - (p.x - q[0].x) * (q[1].y - q[0].y)) /
                    area;
                float w0 = 1 - w1 - w2;
                TexelHit h;
                h.tri = int(t / 3);
                if (w0 >= 0 && w1 >= 0 && w2 >= 0) {
                    h.dist = 0;
                    h.b1 = w1;
                    h.b2 = w2;
                } else {
                    float d01, l01, d12, l12, d20, l20;
                    closest_on_edge(p, q[0], q[1], d01, l01);
                    closest_on_edge(p, q[1], q[2], d12, l12);
                    closest_on_edge(p, q[2], q[0], d20, l20);
                    if (d01 <= d12 && d01 <= d20) {
                        h.dist = std::sqrt(d01), h.b1 = l01, h.b2 = 0;
                    } else if (d12 <= d20) {
                        h.dist = std::sqrt(d12), h.b1 = 1 - l12, h.b2 = l12;
                    } else {
                        h.dist = std::sqrt(d20), h.b1 = 0, h.b2 = 1 - l20;
                    }
                    if (h.dist > float(dilate)) continue;
                }
                TexelHit& cur = hits[size_t(y) * N + x];
                if (h.dist < cur.dist) cur = h;
            }
    }
    return hits;
}

// The 3D point and unit normal a texel claims (its triangle's barycentric blend).
void texel_point(const BakeMesh& m, const TexelHit& h, Vec3* p, Vec3* n) {
    const uint32_t* v = &m.tris[size_t(h.tri) * 3];
    float b0 = 1 - h.b1 - h.b2;
    *p = m.positions[v[0]] * b0 + m.positions[v[1]] * h.b1 + m.positions[v[2]] * h.b2;
    Vec3 s = m.normals[v[0]] * b0 + m.normals[v[1]] * h.b1 + m.normals[v[2]] * h.b2;
    float l = length(s);
    *n = l > 0 ? s / l : Vec3(0, 0, 1);
}

Image stia_image(int N) {
    Image img(N, N, 4);
    for (size_t i = 0; i < size_t(N) * N; ++i) img.pixels[i * 4 + 2] = -1.0f;
    return img;
}

// Separable Gaussian blur of a 1-channel image, edges clamped.
Image blur(const Image& in, float sigma_px) {
    int r = std::max(1, int(std::ceil(3 * sigma_px)));
    std::vector<float> k(size_t(2 * r + 1));
    float sum = 0;
    for (int i = -r; i <= r; ++i)
        sum += k[size_t(i + r)] = std::exp(-0.5f * i * i / (sigma_px * sigma_px));
    for (float& v : k) v /= sum;
    Image tmp(in.width, in.height, 1), out(in.width, in.height, 1);
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            float a = 0;
            for (int i = -r; i <= r; ++i)
                a += k[size_t(i + r)] * in.at(std::clamp(x + i, 0, in.width - 1), y, 0);
            tmp.at(x, y, 0) = a;
        }
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            float a = 0;
            for (int i = -r; i <= r; ++i)
                a += k[size_t(i + r)] * tmp.at(x, std::clamp(y + i, 0, in.height - 1), 0);
            out.at(x, y, 0) = a;
        }
    return out;
}

// Grey-level dilation (max) or erosion (min) over a square window of half-width r, edges
// clamped; separable.
Image morph(const Image& in, int r, bool dilate) {
    auto pick = [dilate](float a, float b) { return dilate ? std::max(a, b) : std::min(a, b); };
    Image tmp = in, out = in;
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            float v = in.at(x, y, 0);
            for (int i = -r; i <= r; ++i)
                v = pick(v, in.at(std::clamp(x + i, 0, in.width - 1), y, 0));
            tmp.at(x, y, 0) = v;
        }
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            float v = tmp.at(x, y, 0);
            for (int i = -r; i <= r; ++i)
                v = pick(v, tmp.at(x, std::clamp(y + i, 0, in.height - 1), 0));
            out.at(x, y, 0) = v;
        }
    return out;
}

}  // namespace

Image refine_mask(const fitting::FingertipModel& model, const BakeOptions& o) {
    if (model.mask.empty()) {
        Image ones(std::max(1, model.base.width), std::max(1, model.base.height), 1);
        std::fill(ones.pixels.begin(), ones.pixels.end(), 1.0f);
        return ones;
    }
    Image m(model.mask.width, model.mask.height, 1);
    for (size_t i = 0; i < m.pixels.size(); ++i)
        m.pixels[i] = model.mask.pixels[i * size_t(model.mask.channels)];
    if (o.mask_blur > 0) m = blur(m, o.mask_blur * float(m.width));
    std::vector<float> sorted = m.pixels;
    size_t q = size_t(std::clamp(o.mask_percentile, 0.0f, 1.0f) * float(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(q), sorted.end());
    float scale = sorted[q] > 0 ? 1 / sorted[q] : 0;
    for (float& v : m.pixels) v *= scale;
    // Closing fills the gaps between the eigen textures' patterns (e.g. between the nail bed
    // and the lunula), where the sum of |U_k| dips although the region plainly belongs in.
    int r = int(std::lround(o.mask_close * float(m.width)));
    if (r > 0) m = morph(morph(m, r, true), r, false);
    if (o.mask_blur > 0) m = blur(m, o.mask_blur * float(m.width));
    for (float& v : m.pixels) v = smoothstep(o.mask_lo, o.mask_hi, v);
    return m;
}

std::array<FingerFrame, kFingerCount> finger_frames(const GltfAsset& asset, const BakeOptions& o) {
    std::vector<Mat4> world = joint_world_transforms(asset);
    std::array<FingerFrame, kFingerCount> out;
    for (int f = 0; f < kFingerCount; ++f) {
        std::string prefix = kFingerJointPrefix[size_t(f)];
        int d = joint_index(asset, prefix + "-phalanx-distal"),
            t = joint_index(asset, prefix + "-tip");
        if (d < 0 || t < 0)
            throw InputError(asset.path, "no joints " + prefix + "-phalanx-distal and " + prefix +
                                             "-tip (WebXR names): cannot place the fingertip");
        FingerFrame& F = out[size_t(f)];
        F.distal_joint = world[size_t(d)].translation_part();
        Vec3 bone = world[size_t(t)].translation_part() - F.distal_joint;
        F.bone_length = length(bone);
        if (!(F.bone_length > 0))
            throw InputError(asset.path, prefix + ": zero-length distal bone");
        F.axis = bone / F.bone_length;
        Vec3 y = world[size_t(d)].column(1);
        Vec3 dorsal = y - F.axis * dot(y, F.axis);
        if (!(length(dorsal) > 0.5f * length(y)))
            throw InputError(asset.path, prefix +
                                             "-phalanx-distal: its +Y axis is not across the "
                                             "bone, so the joint frame is not WebXR's");
        F.dorsal = normalize(dorsal);
        F.right = cross(F.axis, F.dorsal);
        F.frame_size = o.frame_per_bone * F.bone_length;
    }

    // Measure each distal phalanx's surface: the vertices nearest to its bone (extended past
    // the tip joint, which may sit inside the finger) and beyond its distal joint.
    BakeMesh m = bake_mesh(asset);
    Weld w = weld_by_position(m.positions);
    std::array<std::vector<Vec3>, kFingerCount> verts;
    for (const Vec3& p : w.positions) {
        int best = -1;
        float bd = std::numeric_limits<float>::infinity();
        for (int f = 0; f < kFingerCount; ++f) {
            const FingerFrame& F = out[size_t(f)];
            if (dot(p - F.distal_joint, F.axis) < 0) continue;
            float dd = distance_to_segment(p, F.distal_joint, F.axis, kSearchBones * F.bone_length);
            if (dd < F.bone_length * 1.5f && dd < bd) bd = dd, best = f;
        }
        if (best >= 0) verts[size_t(best)].push_back(p);
    }
    for (int f = 0; f < kFingerCount; ++f) {
        FingerFrame& F = out[size_t(f)];
        std::vector<float> radii;
        for (const Vec3& p : verts[size_t(f)]) {
            Vec3 rel = p - F.distal_joint;
            float y = dot(rel, F.axis);
            if (y >= 0.2f * F.bone_length && y <= F.bone_length)
                radii.push_back(length(rel - F.axis * y));
        }
        if (radii.empty()) {
            // No surface found (a skeleton without its mesh): typical proportions.
            F.radius = 0.6f * F.bone_length;
            F.tip_length = 2.0f * F.bone_length;
            continue;
        }
        std::sort(radii.begin(), radii.end());
        F.radius = radii[radii.size() / 2];
        float tip = 0, lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (const Vec3& p : verts[size_t(f)]) {
            Vec3 rel = p - F.distal_joint;
            float y = dot(rel, F.axis);
            float r = length(rel - F.axis * y);
            if (r < 1.5f * F.radius) tip = std::max(tip, y);
            if (y >= 0.2f * F.bone_length && y <= F.bone_length && r < 1.5f * F.radius) {
                lo = std::min(lo, dot(rel, F.right));
                hi = std::max(hi, dot(rel, F.right));
            }
        }
        F.tip_length = std::max(tip, F.bone_length);
        F.lateral_offset = lo <= hi ? 0.5f * (lo + hi) : 0.0f;
    }
    return out;
}

ReliefLayout relief_layout(const GltfAsset& asset,
                           const std::array<FingerFrame, kFingerCount>& fingers) {
    ReliefLayout l;
    std::vector<Mat4> world = joint_world_transforms(asset);
    auto joint = [&](const std::string& name) { return joint_index(asset, name); };
    auto dorsal_of = [&](int j, Vec3 axis) {
        Vec3 y = world[size_t(j)].column(1);
        Vec3 d = y - axis * dot(y, axis);
        return length(d) > 0 ? normalize(d) : Vec3(0, 1, 0);
    };
    BakeMesh m = bake_mesh(asset);
    Weld w = weld_by_position(m.positions);
    for (int f = 0; f < kFingerCount; ++f) {
        const FingerFrame& F = fingers[size_t(f)];
        // The pad centre: the surface vertex nearest to the line leaving the bone toward the
        // palm at 55 % of the way from the distal joint to the tip.
        Vec3 base = F.distal_joint + F.axis * (0.55f * F.tip_length) + F.right * F.lateral_offset;
        Vec3 palmar = -F.dorsal;
        float best = std::numeric_limits<float>::infinity();
        Vec3 centre = base + palmar * F.radius;
        for (const Vec3& p : w.positions) {
            Vec3 rel = p - base;
            float h = dot(rel, palmar);
            if (h <= 0 || h > 2 * F.radius) continue;
            float off = length(rel - palmar * h);
            if (off < best) best = off, centre = p;
        }
        ReliefPad pad;
        pad.centre = centre;
        pad.palmar = palmar;
        pad.axis = F.axis;
        pad.radius_m = F.radius;
        pad.reach_m = 0.5f * F.tip_length;
        l.pads.push_back(pad);
        // The interphalangeal joints: for the fingers the distal (DIP) and intermediate (PIP)
        // phalanges' bases, for the thumb its distal phalanx's base (IP) and the MCP.
        const std::string prefix = kFingerJointPrefix[size_t(f)];
        const char* names[2][3] = {{"-phalanx-distal", "-tip", ""},
                                   {"-phalanx-intermediate", "-phalanx-distal", ""}};
        const char* thumb[2][3] = {{"-phalanx-distal", "-tip", ""},
                                   {"-phalanx-proximal", "-phalanx-distal", ""}};
        for (int k = 0; k < 2; ++k) {
            const char* const* n = f == 0 ? thumb[k] : names[k];
            int a = joint(prefix + n[0]), b = joint(prefix + n[1]);
            if (a < 0 || b < 0) continue;
            ReliefJoint j;
            j.centre = world[size_t(a)].translation_part();
            Vec3 bone = world[size_t(b)].translation_part() - j.centre;
            if (!(length(bone) > 0)) continue;
            j.axis = normalize(bone);
            j.dorsal = dorsal_of(a, j.axis);
            j.radius_m = F.radius * (k == 0 ? 1.0f : 1.15f);
            l.joints.push_back(j);
        }
    }
    int wrist = joint("wrist");
    l.hand_dorsal = wrist >= 0 ? normalize(world[size_t(wrist)].column(1)) : fingers[2].dorsal;
    return l;
}

Image bake_height(const GltfAsset& asset, const ReliefLayout& layout, const ReliefOptions& o, int N,
                  int dilate_texels, const Image& nail) {
    BakeMesh m = bake_mesh(asset);
    std::vector<TexelHit> hits = rasterise(m, N, dilate_texels);
    Texture nail_tex;
    if (!nail.empty()) nail_tex = Texture(std::make_shared<Image>(nail));
    Image out(N, N, 1);
    tbb::parallel_for(0, N, [&](int y) {
        for (int x = 0; x < N; ++x) {
            size_t i = size_t(y) * N + x;
            const TexelHit& h = hits[i];
            if (h.tri < 0) continue;
            Vec3 p, n;
            texel_point(m, h, &p, &n);
            float on_nail =
                nail_tex.valid() ? nail_tex.sample(Vec2((x + 0.5f) / N, (y + 0.5f) / N), 0) : 0.0f;
            out.pixels[i] = skin_relief_mm(layout, o, p, n, on_nail);
        }
    });
    return out;
}

Rgb procedural_skin_albedo(Vec3 p) {
    // Noise coordinates in millimetres: blotches of ~20 mm and ~7 mm, a fine mottle of ~2.5 mm.
    Vec3 q = p * 1000.0f;
    float mel = 0.6f * value_noise(11, q * (1 / 20.0f)) + 0.3f * value_noise(12, q * (1 / 7.0f)) +
                0.1f * value_noise(13, q * (1 / 2.5f));
    float blood = 0.7f * value_noise(21, q * (1 / 15.0f)) + 0.3f * value_noise(22, q * (1 / 5.0f));
    // Variations in absorption, along a melanin-like and a hemoglobin-like direction (paper
    // eq. 3), so the tone changes the way skin does rather than by grey noise.
    Vec3 absorb =
        Vec3(0.45f, 0.60f, 0.66f) * (0.10f * mel) + Vec3(0.19f, 0.77f, 0.61f) * (0.08f * blood);
    return kSkinTone * exp(-absorb);
}

BakedTextures bake_fingertips(const GltfAsset& asset, const fitting::FingertipModel& model,
                              const BakeOptions& o) {
    if (o.resolution < 8 || o.resolution > 16384)
        throw std::invalid_argument("bake resolution must be 8..16384");
    if (!(o.feather > 0 && o.feather <= 0.5f) || !(o.normal_hi > o.normal_lo) ||
        !(o.frame_per_bone > 0) || o.dilate_texels < 0 || !(o.mask_hi > o.mask_lo) ||
        !(o.mask_blur >= 0) || o.height_resolution < 0 || o.height_resolution > 16384 ||
        !(o.relief.ridge_period_mm > 0) || !(o.relief.crease_width_mm > 0) ||
        !(o.relief.pore_radius_mm > 0) || !(o.relief.pore_spacing_mm > 0))
        throw std::invalid_argument(
            "bad bake options (feather in (0, 0.5], normal_hi > "
            "normal_lo, frame_per_bone > 0, dilate_texels >= 0, mask_hi > mask_lo, "
            "mask_blur >= 0, height_resolution 0..16384, positive relief periods and widths)");
    if (model.base.empty() || model.base.channels < 3)
        throw std::invalid_argument("the model has no zero-force (base) image");
    const int N = o.resolution;
    BakedTextures out;
    out.fingers = finger_frames(asset, o);
    BakeMesh m = bake_mesh(asset);
    std::vector<TexelHit> hits = rasterise(m, N, o.dilate_texels);

    std::vector<Texture> textures;  // per material; invalid when it has none
    std::vector<Rgb> factors;
    for (const GltfMaterial& gm : asset.materials) {
        textures.emplace_back(gm.base_color_texture);
        factors.push_back(gm.base_color_factor);
    }
    std::shared_ptr<const Image> mask_img, base_img;
    mask_img = std::make_shared<Image>(refine_mask(model, o));
    base_img = std::make_shared<Image>(model.base);
    Texture mask(mask_img), example(base_img);
    const Image& bi = *base_img;
    auto example_at = [&](float s, float t) {
        Vec2 st(std::clamp(s, 0.5f / bi.width, 1 - 0.5f / bi.width),
                std::clamp(t, 0.5f / bi.height, 1 - 0.5f / bi.height));
        return example.sample_rgb(st);
    };

    out.stia = stia_image(N);
    out.base = Image(N, N, 3);
    out.coverage = Image(N, N, 1);
    out.nail = Image(N, N, 1);
    std::vector<Rgb> skin(size_t(N) * N, kSkinTone);
    // Per-row sums for the colour match, added in row order afterwards (deterministic).
    std::vector<std::array<double, 7>> row_sums(static_cast<size_t>(N));
    tbb::parallel_for(0, N, [&](int y) {
        std::array<double, 7> acc{};
        for (int x = 0; x < N; ++x) {
            size_t i = size_t(y) * N + x;
            const TexelHit& h = hits[i];
            if (h.tri < 0) continue;
            Vec3 p, n;
            texel_point(m, h, &p, &n);
            Vec2 uv((x + 0.5f) / N, (y + 0.5f) / N);
            StiaSample st = classify(out.fingers, o, mask, p, n);
            float* px = &out.stia.pixels[i * 4];
            px[0] = st.s;
            px[1] = st.t;
            px[2] = float(st.finger);
            px[3] = st.alpha;
            out.nail.pixels[i] = st.nail;
            out.coverage.pixels[i] = h.dist == 0 ? 1.0f : 0.5f;
            skin[i] = skin_at(m, textures, factors, h.tri, p, uv);
            if (h.dist == 0 && st.alpha > 0 && st.alpha < 1) {
                // Compare like with like where the two meet: the example and the skin under
                // the feathered edge, weighted toward alpha = 1/2.
                double wgt = double(st.alpha) * (1 - st.alpha);
                Rgb e = example_at(st.s, st.t);
                for (int c = 0; c < 3; ++c) {
                    acc[size_t(c)] += wgt * e[c];
                    acc[size_t(c) + 3] += wgt * skin[i][c];
                }
                acc[6] += wgt;
            }
        }
        row_sums[size_t(y)] = acc;
    });
    std::array<double, 7> total{};
    for (const auto& r : row_sums)
        for (size_t k = 0; k < total.size(); ++k) total[k] += r[k];
    if (o.color_match && total[6] > 0)
        for (int c = 0; c < 3; ++c)
            if (total[size_t(c) + 3] > 0)
                out.skin_gain[c] =
                    float(std::clamp(total[size_t(c)] / total[size_t(c) + 3], 0.5, 2.0));

    tbb::parallel_for(0, N, [&](int y) {
        for (int x = 0; x < N; ++x) {
            size_t i = size_t(y) * N + x;
            const float* st = &out.stia.pixels[i * 4];
            Rgb c = skin[i] * out.skin_gain;
            // Paper 5.1: the warped zero-force example replaces the base under the alpha.
            if (st[3] > 0) c = lerp(st[3], c, example_at(st[0], st[1]));
            out.base.set_rgb(x, y, c);
        }
    });
    out.stia.channel_names = {"R", "G", "B", "A"};
    out.relief = relief_layout(asset, out.fingers);
    const int H = o.height_resolution > 0 ? o.height_resolution : std::min(16384, 2 * N);
    out.height = bake_height(asset, out.relief, o.relief, H, o.dilate_texels, out.nail);
    return out;
}

Image dorsal_views(const GltfAsset& asset, const BakedTextures& baked, int size) {
    const int S = std::max(8, size), gap = std::max(1, S / 32);
    Image sheet(kFingerCount * S + (kFingerCount - 1) * gap, S, 3);
    std::fill(sheet.pixels.begin(), sheet.pixels.end(), 0.02f);
    BakeMesh m = bake_mesh(asset);
    Texture base(std::make_shared<Image>(baked.base));
    for (int f = 0; f < kFingerCount; ++f) {
        const FingerFrame& F = baked.fingers[size_t(f)];
        const float width = 1.3f * F.frame_size;
        const float xc = F.lateral_offset, yc = F.tip_length - (0.5f - 0.025f) * F.frame_size;
        std::vector<float> depth(size_t(S) * S, -std::numeric_limits<float>::infinity());
        auto to_px = [&](Vec3 p) {
            Vec3 r = p - F.distal_joint;
            return Vec3((dot(r, F.right) - xc) / width * S + 0.5f * S,
                        (yc - dot(r, F.axis)) / width * S + 0.5f * S, dot(r, F.dorsal));
        };
        for (size_t t = 0; t < m.tris.size(); t += 3) {
            Vec3 q[3];
            Vec2 uv[3];
            for (int c = 0; c < 3; ++c) {
                q[c] = to_px(m.positions[m.tris[t + size_t(c)]]);
                uv[c] = m.uvs[m.tris[t + size_t(c)]];
            }
            float area =
                (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
            if (!(std::abs(area) > 1e-9f)) continue;
            int x0 = std::max(0, int(std::floor(std::min({q[0].x, q[1].x, q[2].x})))),
                x1 = std::min(S - 1, int(std::ceil(std::max({q[0].x, q[1].x, q[2].x})))),
                y0 = std::max(0, int(std::floor(std::min({q[0].y, q[1].y, q[2].y})))),
                y1 = std::min(S - 1, int(std::ceil(std::max({q[0].y, q[1].y, q[2].y}))));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    float px = x + 0.5f, py = y + 0.5f;
                    float w1 =
                        ((px - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (py - q[0].y)) /
                        area;
                    float w2 =
                        ((q[1].x - q[0].x) * (py - q[0].y) - (px - q[0].x) * (q[1].y - q[0].y)) /
                        area;
                    float w0 = 1 - w1 - w2;
                    if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                    float z = w0 * q[0].z + w1 * q[1].z + w2 * q[2].z;
                    float& zb = depth[size_t(y) * S + x];
                    if (z <= zb) continue;
                    zb = z;
                    Vec2 u = uv[0] * w0 + uv[1] * w1 + uv[2] * w2;
                    sheet.set_rgb(f * (S + gap) + x, y, base.sample_rgb(u));
                }
        }
    }
    return sheet;
}

Image stia_preview(const Image& stia, const Image& coverage) {
    Image img(stia.width, stia.height, 3);
    // Five well separated hues, thumb to pinky: red, yellow, green, cyan-blue, magenta.
    const Rgb hue[kFingerCount] = {Rgb(1.0f, 0.25f, 0.2f), Rgb(1.0f, 0.9f, 0.2f),
                                   Rgb(0.3f, 1.0f, 0.3f), Rgb(0.25f, 0.6f, 1.0f),
                                   Rgb(0.9f, 0.3f, 1.0f)};
    for (int y = 0; y < stia.height; ++y)
        for (int x = 0; x < stia.width; ++x) {
            float s = stia.at(x, y, 0), t = stia.at(x, y, 1), a = stia.at(x, y, 3);
            long f = std::lround(stia.at(x, y, 2));
            Rgb c(0.0f);
            if (f >= 0 && f < kFingerCount)
                c = (Rgb(s, t, 0) * 0.6f + hue[f] * 0.4f) * (0.2f + 0.8f * a);
            else if (!coverage.empty() && coverage.at(x, y, 0) > 0)
                c = Rgb(0.08f);
            img.set_rgb(x, y, c);
        }
    return img;
}

}  // namespace blanch

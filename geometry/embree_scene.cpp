// Embree 3 scene of one triangle geometry (robust build quality: the hand is small and
// rebuilt per pose, so build time is negligible next to rendering).
#include "geometry/embree_scene.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/frame.h"
#include "core/hash.h"
#include "geometry/embree_ray.h"

namespace blanch {

static void embree_error(void*, RTCError code, const char* str) {
    (void)code;
    (void)str;  // errors are checked through rtcGetDeviceError where they matter
}

EmbreeScene::EmbreeScene(TriangleMesh mesh) : mesh_(std::move(mesh)) {
    if (mesh_.indices.empty() || mesh_.positions.empty())
        throw std::runtime_error("Embree scene: empty mesh");
    device_ = rtcNewDevice("threads=0");
    if (!device_) throw std::runtime_error("Embree: cannot create device");
    rtcSetDeviceErrorFunction(device_, embree_error, nullptr);
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh_.positions.size()));
    lo_ = Vec3(1e30f);
    hi_ = Vec3(-1e30f);
    for (size_t i = 0; i < mesh_.positions.size(); ++i) {
        Vec3 p = mesh_.positions[i];
        v[3 * i] = p.x;
        v[3 * i + 1] = p.y;
        v[3 * i + 2] = p.z;
        lo_ = min(lo_, p);
        hi_ = max(hi_, p);
    }
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh_.triangle_count()));
    for (size_t i = 0; i < mesh_.indices.size(); ++i) idx[i] = mesh_.indices[i];
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE)
        throw std::runtime_error("Embree: scene build failed");
    compute_faces();
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

void EmbreeScene::set_thread_flags() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// What Embree's ray.valid() asserts before it traverses (kernels/common/ray.h): every origin
// and direction component within FLT_LARGE (1.844e18) in magnitude, tnear and tfar not NaN.
// NaN fails every comparison, so the one test per component also catches it; & rather than &&
// keeps it branch-free on the hot path.
static inline bool embree_accepts(const Ray& r) {
    constexpr float kLarge = 1.844e18f;
    auto ok = [](float v) { return int(std::abs(v) <= kLarge); };
    return (ok(r.o.x) & ok(r.o.y) & ok(r.o.z) & ok(r.d.x) & ok(r.d.y) & ok(r.d.z) &
            int(!std::isnan(r.tmin)) & int(!std::isnan(r.tmax))) != 0;
}

bool EmbreeScene::intersect(const Ray& ray, SurfaceHit* hit) const {
    if (__builtin_expect(!embree_accepts(ray), 0)) {
        refused_rays_.fetch_add(1, std::memory_order_relaxed);
        return false;
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = to_rtc_rayhit(ray);
    rtcIntersect1(scene_, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

    fill_hit(rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar, hit);
    return true;
}

// Directed edges between welded vertices: a pair of triangles wound alike traverses their
// shared edge in the same direction, so the same directed edge appears twice.
static bool winding_agrees(const TriangleMesh& mesh) {
    std::unordered_map<uint64_t, uint32_t> weld;  // position bits -> welded id
    weld.reserve(mesh.positions.size());
    std::vector<uint32_t> id(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        Vec3 p = mesh.positions[v];
        uint32_t bits[3];
        std::memcpy(bits, &p, sizeof bits);
        uint64_t key = hash_ints(bits[0], bits[1], bits[2]);
        id[v] = weld.emplace(key, uint32_t(weld.size())).first->second;
    }
    std::unordered_set<uint64_t> directed;
    directed.reserve(mesh.indices.size());
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = id[mesh.indices[3 * t + k]], b = id[mesh.indices[3 * t + (k + 1) % 3]];
            if (a == b) continue;  // degenerate
            if (!directed.insert(uint64_t(a) << 32 | b).second) return false;
        }
    return true;
}

Vec3 EmbreeScene::face_centroid(size_t t) const {
    const uint32_t* v = &mesh_.indices[3 * t];
    return (mesh_.positions[v[0]] + mesh_.positions[v[1]] + mesh_.positions[v[2]]) / 3.0f;
}

void EmbreeScene::compute_faces() {
    consistently_wound_ = winding_agrees(mesh_);
    const size_t n = mesh_.triangle_count();
    faces_.assign(n, Face{});
    for (size_t t = 0; t < n; ++t) {
        const uint32_t* v = &mesh_.indices[3 * t];
        Vec3 p0 = mesh_.positions[v[0]];
        Vec3 ng = cross(mesh_.positions[v[1]] - p0, mesh_.positions[v[2]] - p0);
        float len = length(ng);
        faces_[t].normal = len > 0 ? ng / len : Vec3(0, 0, 1);
    }
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
            set_thread_flags();
            for (size_t t = r.begin(); t != r.end(); ++t) {
                const Vec3 centroid = face_centroid(t);
                for (int side = 0; side < 2; ++side) {
                    Vec3 d = side == 0 ? -faces_[t].normal : faces_[t].normal;
                    SurfaceHit hit;
                    if (!intersect(Ray{offset_ray_origin(centroid, d, d), d}, &hit)) continue;
                    (side == 0 ? faces_[t].depth_behind : faces_[t].depth_in_front) = hit.t;
                }
            }
        });
}

void EmbreeScene::compute_slab_thickness() {
    const size_t n = faces_.size();
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
            set_thread_flags();
            for (size_t t = r.begin(); t != r.end(); ++t) {
                const Vec3 centroid = face_centroid(t);
                for (int side = 0; side < 2; ++side) {
                    Vec3 d = side == 0 ? -faces_[t].normal : faces_[t].normal;
                    // E_cos[ℓ] = ∫ ℓ(μ) 2μ dμ, with μ stratified uniformly in [0, 1] (not
                    // cosine-distributed, whose grazing tail a few rays would miss: ℓ 2μ is
                    // smooth, and exactly 2d on a slab) and the azimuth stratified, turned per
                    // triangle by a hash so neighbours do not share a pattern. Deterministic
                    // whatever the thread count. A ray that finds nothing (an open mesh) is
                    // left out.
                    constexpr int kAzimuth = 4, kPolar = 3;
                    Frame frame = Frame::from_normal(d);
                    float turn = float(mix_bits(uint64_t(t) * 2 + uint64_t(side)) >> 40) * 0x1p-24f;
                    double sum = 0;
                    int found = 0;
                    for (int i = 0; i < kAzimuth; ++i)
                        for (int j = 0; j < kPolar; ++j) {
                            float phi = 2 * kPi * (float(i) + turn) / kAzimuth;
                            float mu = (float(j) + 0.5f) / kPolar;
                            float sin_theta = std::sqrt(1 - mu * mu);
                            Vec3 w = frame.to_world(
                                Vec3(sin_theta * std::cos(phi), sin_theta * std::sin(phi), mu));
                            SurfaceHit h;
                            if (!intersect(Ray{offset_ray_origin(centroid, d, w), w}, &h)) continue;
                            sum += double(h.t) * mu;
                            ++found;
                        }
                    // Half of E_cos[ℓ] ≈ mean of ℓ μ: d on a slab, Cauchy's 2V/S on a body.
                    if (found)
                        (side == 0 ? faces_[t].slab_behind : faces_[t].slab_in_front) =
                            float(sum / found);
                }
            }
        });
}

void EmbreeScene::fill_hit(uint32_t prim, float u, float v, float t, SurfaceHit* hit) const {
    uint32_t i0 = mesh_.indices[3 * prim], i1 = mesh_.indices[3 * prim + 1],
             i2 = mesh_.indices[3 * prim + 2];
    float b1 = u, b2 = v, b0 = 1 - b1 - b2;
    Vec3 p0 = mesh_.positions[i0], p1 = mesh_.positions[i1], p2 = mesh_.positions[i2];
    hit->t = t;
    hit->p = p0 * b0 + p1 * b1 + p2 * b2;
    Vec3 ng = cross(p1 - p0, p2 - p0);
    float len = length(ng);
    hit->ng = len > 0 ? ng / len : Vec3(0, 0, 1);
    if (!mesh_.normals.empty()) {
        Vec3 ns = mesh_.normals[i0] * b0 + mesh_.normals[i1] * b1 + mesh_.normals[i2] * b2;
        float l = length(ns);
        hit->ns = l > 0 ? ns / l : hit->ng;
        if (dot(hit->ns, hit->ng) < 0) hit->ns = hit->ng;  // inconsistent input: trust the winding
    } else {
        hit->ns = hit->ng;
    }
    hit->uv = mesh_.uvs.empty() ? Vec2(b1, b2)
                                : mesh_.uvs[i0] * b0 + mesh_.uvs[i1] * b1 + mesh_.uvs[i2] * b2;
    hit->prim = prim;
    hit->material = mesh_.material_ids.empty() ? 0 : mesh_.material_ids[prim];
}

void EmbreeScene::uv_derivatives(uint32_t prim, Vec3* dpdu, Vec3* dpdv) const {
    *dpdu = *dpdv = Vec3(0, 0, 0);
    if (mesh_.uvs.empty() || size_t(prim) * 3 + 2 >= mesh_.indices.size()) return;
    uint32_t i0 = mesh_.indices[3 * prim], i1 = mesh_.indices[3 * prim + 1],
             i2 = mesh_.indices[3 * prim + 2];
    // [p1 - p0, p2 - p0] = [dpdu, dpdv] [uv1 - uv0, uv2 - uv0], solved by the 2x2 inverse.
    Vec2 d1 = mesh_.uvs[i1] - mesh_.uvs[i0], d2 = mesh_.uvs[i2] - mesh_.uvs[i0];
    float det = d1.x * d2.y - d1.y * d2.x;
    if (!(std::abs(det) > 1e-12f)) return;
    Vec3 e1 = mesh_.positions[i1] - mesh_.positions[i0],
         e2 = mesh_.positions[i2] - mesh_.positions[i0];
    float inv = 1 / det;
    *dpdu = (e1 * d2.y - e2 * d1.y) * inv;
    *dpdv = (e2 * d1.x - e1 * d2.x) * inv;
}

void EmbreeScene::intersect16(const Ray* rays, int count, SurfaceHit* hits, bool* found) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int k = 0; k < 16; ++k) {
        const Ray& r = rays[k < count ? k : 0];
        valid[k] = k < count ? -1 : 0;
        if (__builtin_expect(k < count && !embree_accepts(r), 0)) {
            refused_rays_.fetch_add(1, std::memory_order_relaxed);
            valid[k] = 0;  // the lane is inactive: Embree neither checks nor traces it
        }
        set_rtc_lane(rh, k, r);
    }
    rtcIntersect16(valid, scene_, &ctx, &rh);
    for (int k = 0; k < count; ++k) {
        found[k] = valid[k] != 0 && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
        if (found[k])
            fill_hit(rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], rh.ray.tfar[k], &hits[k]);
    }
}

bool EmbreeScene::occluded(const Ray& ray) const {
    if (__builtin_expect(!embree_accepts(ray), 0)) {
        refused_rays_.fetch_add(1, std::memory_order_relaxed);
        return true;  // dropped: nothing is delivered along a ray that is not one
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = to_rtc_ray(ray);
    rtcOccluded1(scene_, &ctx, &r);
    return r.tfar < 0;  // Embree sets tfar = -inf on a hit
}

}  // namespace blanch

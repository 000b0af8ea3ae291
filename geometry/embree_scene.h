// The renderable mesh in an Embree 3 BVH: closest-hit and shadow queries, and the hit
// attributes (normals, UVs) interpolated from the mesh. Immutable after construction (but for
// a count of refused rays) and safe to query from many threads. A ray Embree would reject (a
// NaN or huge origin or direction, a NaN tmin or tmax: its ray.valid() assertion aborts the
// process) is never handed to it: the query answers without tracing and the ray is counted.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/ray.h"
#include "core/surface_hit.h"
#include "geometry/mesh.h"

// Embree's handles, opaque here: only geometry/*.cpp include Embree's API.
struct RTCDeviceTy;
struct RTCSceneTy;

namespace blanch {

struct RayRates;

class EmbreeScene {
  public:
    explicit EmbreeScene(TriangleMesh mesh);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Closest hit in (ray.tmin, ray.tmax); fills `hit` and returns true if any. A refused
    /// ray (see above) is a miss.
    bool intersect(const Ray& ray, SurfaceHit* hit) const;
    /// Any hit in (tmin, tmax)? A refused ray is occluded: it is dropped, so nothing (no
    /// light) is delivered along it.
    bool occluded(const Ray& ray) const;
    /// Closest hits of up to 16 rays as one Embree packet (coherent camera rays: several
    /// times the single-ray rate). found[k] tells whether hits[k] was filled (false for a
    /// refused ray).
    void intersect16(const Ray* rays, int count, SurfaceHit* hits, bool* found) const;
    /// Rays refused so far (by every thread): zero in a healthy render.
    uint64_t refused_rays() const { return refused_rays_.load(std::memory_order_relaxed); }

    const TriangleMesh& mesh() const { return mesh_; }
    /// Distance from triangle `prim`'s centroid to the next surface along −outward (the side
    /// of the triangle away from `outward`): the local thickness of a closed mesh, whichever
    /// way it is wound; 0 where that ray finds nothing. Two rays per triangle at construction;
    /// the random walk's guide toward the far side of thin parts.
    float thickness(uint32_t prim, Vec3 outward) const {
        if (prim >= faces_.size()) return 0;
        const Face& f = faces_[prim];
        return dot(f.normal, outward) >= 0 ? f.depth_behind : f.depth_in_front;
    }
    /// The thickness of the flat slab whose light paths are as long as the local body's: half
    /// the mean chord from triangle `prim`'s centroid over cosine-distributed directions into
    /// the side away from `outward` (12 rays per side, by compute_slab_thickness(); 0 before). By
    /// Cauchy's formula (and its diffusive form, Blanco and Fournier 2003) the mean chord under
    /// uniform diffuse incidence is 4V/S, which is 2d for a slab of thickness d and 2r for a long
    /// cylinder of radius r: this is d on a slab and about r, not the diameter, on a finger. 0
    /// where no chord was found. The walk's thin-part calibration (bsdf/slab_calibration.h) reads
    /// it.
    float slab_thickness(uint32_t prim, Vec3 outward) const {
        if (prim >= faces_.size()) return 0;
        const Face& f = faces_[prim];
        return dot(f.normal, outward) >= 0 ? f.slab_behind : f.slab_in_front;
    }
    /// Fills slab_thickness() for every triangle: 24 rays each, so only scenes with a
    /// subsurface material ask for it (scenes/scene.cpp).
    void compute_slab_thickness();
    /// Triangle `prim`'s position derivatives over its uv (dp/du, dp/dv, pbrt's construction
    /// from the vertices' positions and uvs), for bump mapping; zero vectors when the mesh has
    /// no uvs or the triangle's uvs are degenerate.
    void uv_derivatives(uint32_t prim, Vec3* dpdu, Vec3* dpdv) const;
    /// Unit normal of triangle `prim` from its winding (counter-clockwise: toward the viewer).
    Vec3 winding_normal(uint32_t prim) const { return faces_[prim].normal; }
    /// True if every edge shared by two triangles (vertices welded by position, so UV seams
    /// count as shared) is traversed in opposite directions by them: the winding agrees
    /// across the whole mesh, whichever way it faces.
    bool consistently_wound() const { return consistently_wound_; }
    Vec3 bounds_min() const { return lo_; }
    Vec3 bounds_max() const { return hi_; }

    /// Embree wants flush-to-zero / denormals-are-zero in every thread that traces.
    static void set_thread_flags();

  private:
    friend RayRates measure_raw_rays(const EmbreeScene& scene, uint64_t count, int threads);
    void fill_hit(uint32_t prim, float u, float v, float t, SurfaceHit* hit) const;
    void compute_faces();
    Vec3 face_centroid(size_t t) const;  // where the thickness rays start
    TriangleMesh mesh_;
    // Per triangle, one cache line for the walk's entry: winding normal, the depths of the
    // mesh behind it and in front of it, and the equivalent slab thicknesses on each side.
    struct Face {
        Vec3 normal;
        float depth_behind = 0, depth_in_front = 0;
        float slab_behind = 0, slab_in_front = 0;
    };
    std::vector<Face> faces_;
    bool consistently_wound_ = true;
    RTCDeviceTy* device_ = nullptr;
    RTCSceneTy* scene_ = nullptr;
    Vec3 lo_, hi_;
    mutable std::atomic<uint64_t> refused_rays_{0};
};

/// Origin offset for rays leaving a surface: along the geometric normal on the side of `w`,
/// scaled with the magnitude of p so it stays above float rounding at any scene size.
inline Vec3 offset_ray_origin(Vec3 p, Vec3 ng, Vec3 w) {
    float mag = std::max(std::abs(p.x), std::max(std::abs(p.y), std::abs(p.z)));
    float eps = 1e-6f + mag * 3e-6f;
    return p + ng * (dot(w, ng) > 0 ? eps : -eps);
}

}  // namespace blanch

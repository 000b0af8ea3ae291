// Volumetric random walk inside a closed mesh for the skin's subsurface mode and the generic
// medium: a homogeneous medium with isotropic or Henyey–Greenstein scattering, chromatic
// (per-RGB-channel) free-flight sampling combined with the balance heuristic (spectral MIS, as
// in Cycles' random-walk SSS after Chiang, Kutz and Burley 2016; docs/subsurface.md).
// Directions and distances after the first flight are Dwivedi-guided toward the entry surface
// (and toward the far side of thin parts), combined with phase-function sampling by one-sample
// MIS, and low-throughput walks end by Russian roulette: unbiased, and about a third of the
// flights.
//
// The boundary (WalkSettings::boundary): the fast walk is index-matched and ends at the first
// surface its flight reaches; the caller refracts in (picks dir_inside) and applies the exit
// lobe there. The exact walk treats the surface as a smooth or GGX-rough dielectric
// (WalkMedium::eta, roughness): at each hit from inside it reflects back into the medium or
// refracts out, with total internal reflection, so it exits only by refraction, anywhere.
//
// It lives in renders/ because it traces rays: it is light transport, not a BxDF (as pbrt-v4
// keeps its BSSRDF probe in the integrator and Mitsuba in volpath; docs/architecture.md).
#pragma once
#include <cstdint>
#include <optional>

#include "bsdf/subsurface_lobes.h"
#include "core/hash.h"
#include "core/sampler.h"
#include "core/vec.h"
#include "geometry/embree_scene.h"
#include "scenes/walk_settings.h"

namespace blanch {

/// Where the walk reached the surface from inside.
struct WalkResult {
    Vec3 p;   // exit point, on the surface
    Vec3 ng;  // geometric normal, unit, oriented OUT of the medium (along w_exit)
    Vec3 ns;  // shading normal, flipped to ng's side
    Vec2 uv;
    uint32_t prim = 0;
    int material = 0;
    Rgb weight;       // throughput: E[weight] per channel = the probability of leaving here
    int bounces = 0;  // scattering events inside (and internal reflections, exact walk)
    // Fast walk: the direction of the last flight as it crosses the surface (outward). Exact
    // walk: the direction it refracted out along (the refraction's weight is in `weight`),
    // sampled from RefractiveExitBxDF in the frame of ns with density pdf_out (specular_out:
    // a delta lobe), for the MIS of the light that direction may reach.
    Vec3 w_exit;
    float pdf_out = 0;
    bool specular_out = false;
};

class WalkRandom;

/// Next event estimation at the exact walk's surface hits from inside, which the integrator
/// provides: at every hit (normals out of the medium, `interface` in the frame of hit.ns, wo
/// the local direction back into the medium, `throughput` the walk's weight so far) it adds
/// the light arriving through the interface to its own sum. Lights are outside the medium, so
/// this is the only direct light a walk sees.
class WalkBoundaryLight {
  public:
    virtual void at_boundary(const SurfaceHit& hit, const RefractiveExitBxDF& interface, Vec3 wo,
                             Rgb throughput, WalkRandom& rnd) = 0;

  protected:
    ~WalkBoundaryLight() = default;
};

/// The medium filling the mesh, and its boundary for the exact walk.
struct WalkMedium {
    Rgb sigma_s, sigma_t;  // per metre, per channel
    float g = 0;           // Henyey–Greenstein mean cosine; 0 is isotropic
    float eta = 1.0f;      // the medium's index over the outside's (exact walk)
    float roughness = 0;   // the interface's GGX roughness; smooth at 0 (exact walk)
    // Its energy compensation (bsdf/interface_albedo.h; null: single scattering only).
    const InterfaceAlbedo* interface_albedo = nullptr;
};

/// Outcome counters for callers that want to know where energy went (tests, statistics).
struct WalkStats {
    uint64_t exited = 0;
    uint64_t absorbed = 0;     // ended by Russian roulette (throughput below 0.05) or none left
    uint64_t max_bounces = 0;  // gave up after max_bounces scattering events
    uint64_t leaked = 0;       // the walk left the mesh's bounds: the mesh is open
    uint64_t rejected = 0;     // dir_inside did not point below the entry surface
    uint64_t flights = 0;      // free flights traced (rays cast), over all walks
};

/// Where light enters the medium.
struct WalkEntry {
    Vec3 p;           // on the surface
    Vec3 ng_outward;  // geometric normal, pointing out of the medium
    Vec3 dir_inside;  // into the medium: dot(dir_inside, ng_outward) < 0
    /// The triangle hit, or kNoPrim. It gives the medium's depth below the entry
    /// (EmbreeScene::thickness), which guides walks toward the far side of thin parts, and the
    /// mesh's winding seen from the medium, which tells exits from re-entries after a leak.
    uint32_t prim = kNoPrim;
    static constexpr uint32_t kNoPrim = ~0u;
};

/// The walk's random numbers, in the fixed order it draws them: per flight the channel and the
/// distance; per scattering event the strategy (classical or guided), forward or backward, and
/// two for the direction, all drawn whether used or not; Russian roulette draws from the
/// stream only. The first kStratified come from the caller's stratified sampler (from_sampler:
/// the first three flights' channels and distances and the first two scattering directions, in
/// 2D pairs), the rest from a Pcg32 stream. Stratifying the first flight's channel and distance
/// across a pixel's samples is what matters: the walk's chromatic noise starts there
/// (docs/performance.md, "Subsurface skin against Cycles' random walk").
class WalkRandom {
  public:
    static constexpr int kStratified = 14;
    /// All draws from the stream.
    explicit WalkRandom(uint64_t seed) : rng_(seed) {}
    /// The first kStratified draws from the sampler's next kStratified / 2 2D dimensions (it
    /// always advances by as many), the rest from a stream seeded by its next dimension.
    static WalkRandom from_sampler(Sampler& sampler) {
        WalkRandom r(sampler.get_seed());
        for (int k = 0; k < kStratified; k += 2) {
            Vec2 u = sampler.get_2d();
            r.stratified_[k] = u.x;
            r.stratified_[k + 1] = u.y;
        }
        r.count_ = kStratified;
        return r;
    }
    float next() { return next_ < count_ ? stratified_[next_++] : rng_.next_float(); }
    float stream() { return rng_.next_float(); }
    Pcg32& pcg() { return rng_; }

  private:
    float stratified_[kStratified] = {};
    int count_ = 0, next_ = 0;
    Pcg32 rng_;
};

/// Walks from entry.p along entry.dir_inside through `medium`. A surface
/// reached from inside is an exit if it is wound as the entry triangle is, seen from the
/// medium (a mesh wound inside out walks the same); reaching one from outside means the walk
/// started outside (a convex edge under a grazing entry) or slipped through a hole, and ends
/// it as a leak. Returns nullopt when the walk is absorbed, runs out of bounces or leaks; all
/// randomness comes from rnd (two draws per flight, four per scattering event, one more when
/// Russian roulette applies, and three per surface hit of the exact walk: the branch and the
/// microfacet; `light`, if given, draws its own after them).
std::optional<WalkResult> random_walk(const EmbreeScene& scene, const WalkEntry& entry,
                                      const WalkMedium& medium, WalkRandom& rnd,
                                      const WalkSettings& settings, WalkStats* stats = nullptr,
                                      WalkBoundaryLight* light = nullptr);
/// The same drawing everything from rng (which it advances).
std::optional<WalkResult> random_walk(const EmbreeScene& scene, const WalkEntry& entry,
                                      const WalkMedium& medium, Pcg32& rng,
                                      const WalkSettings& settings, WalkStats* stats = nullptr);
/// The same for an isotropic medium of sigma_s, sigma_t per metre per channel, with default
/// settings but for the bounce cap.
std::optional<WalkResult> random_walk(const EmbreeScene& scene, const WalkEntry& entry, Rgb sigma_s,
                                      Rgb sigma_t, Pcg32& rng, int max_bounces = 1024,
                                      WalkStats* stats = nullptr);

}  // namespace blanch

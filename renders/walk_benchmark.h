// Random-walk throughput on a scene's subsurface materials: walks per second and flights
// (rays) per CPU-second, the figure to set beside raw Embree throughput (ray_benchmark.h)
// when judging what the subsurface mode costs per ray (docs/performance.md).
#pragma once
#include <cstdint>

#include "scenes/scene.h"

namespace blanch {

struct WalkRates {
    uint64_t walks = 0;    // walks started (entry points on subsurface materials)
    uint64_t exited = 0;   // walks that left the medium
    uint64_t leaked = 0;   // walks that found the mesh open (WalkStats::leaked)
    uint64_t flights = 0;  // free flights traced, one ray each
    double seconds = 0, cpu_seconds = 0;
    Rgb weight_sum{0.0f}, weight_sq_sum{0.0f};  // of the exit weights (0 for walks that end)
    /// Mean exit weight per channel (the probability of leaving) and its standard error.
    Rgb mean_weight() const { return walks ? weight_sum / float(walks) : Rgb(0.0f); }
    Rgb weight_error() const;
    /// Work-normalised variance: standard error² × CPU-seconds, summed over channels; lower
    /// is better. A change that saves flights but adds noise shows up here.
    double inefficiency() const;
    double flights_per_walk() const { return walks ? double(flights) / double(walks) : 0; }
    double mflights_cpu_s() const { return cpu_seconds > 0 ? flights / cpu_seconds * 1e-6 : 0; }
};

/// Runs `count` walks on `threads` threads from the first hits of incoherent rays (origins
/// on the bounding sphere, as measure_raw_rays) that land on a material with subsurface
/// transport, entering along a cosine-distributed direction about the inward normal, with the
/// medium the material gives there. Deterministic: walk i draws from its own seeded stream.
/// Returns walks = 0 if no material of the scene has subsurface transport.
WalkRates measure_walks(const Scene& scene, uint64_t count, int threads);

}  // namespace blanch

// Random-walk throughput (see walk_benchmark.h). Entry points are found first, then only the
// walks are timed, so the figure is the walk's own cost per flight.
#include "renders/walk_benchmark.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <mutex>
#include <variant>
#include <vector>

#include "bsdf/albedo_inversion.h"
#include "core/cpu_time.h"
#include "core/frame.h"
#include "core/hash.h"
#include "core/sampling.h"
#include "core/standard_error.h"
#include "renders/random_walk.h"

namespace blanch {

namespace {

struct Entry {
    WalkEntry at;
    Rgb sigma_s, sigma_t;
};

// The entry of walk i: the first hit of an incoherent ray on a subsurface material, or false.
bool find_entry(const Scene& scene, uint64_t i, Entry* e) {
    const EmbreeScene& g = *scene.geometry;
    Vec3 c = (g.bounds_min() + g.bounds_max()) * 0.5f;
    float r = 0.5f * length(g.bounds_max() - g.bounds_min());
    Pcg32 rng(hash_ints(i, 0x77a1u));
    Vec3 o = c + sample_uniform_sphere({rng.next_float(), rng.next_float()}) * r;
    Vec3 target = c + sample_uniform_sphere({rng.next_float(), rng.next_float()}) *
                          (r * std::cbrt(rng.next_float()));
    Ray ray{o, normalize(target - o)};
    SurfaceHit hit;
    if (!g.intersect(ray, &hit)) return false;
    if (dot(hit.ng, ray.d) > 0) {
        hit.ng = -hit.ng;
        hit.ns = -hit.ns;
    }
    const Material& m = *scene.materials[size_t(hit.material)];
    if (!m.has_subsurface()) return false;
    BxDF b = m.bxdf(hit);
    const auto* entry = std::get_if<SubsurfaceEntryBxDF>(&b);
    if (!entry) return false;
    Vec3 local = sample_cosine_hemisphere({rng.next_float(), rng.next_float()});
    e->at =
        WalkEntry{hit.p, hit.ng,
                  Frame::from_normal(hit.ng).to_world(Vec3(local.x, local.y, -local.z)), hit.prim};
    // Default integrator settings: the benchmark measures the walk the default job runs.
    SubsurfaceCoefficients medium = coefficients_from_albedo(entry->albedo, entry->mfp_mm);
    e->sigma_s = medium.sigma_s;
    e->sigma_t = medium.sigma_t;
    return true;
}

}  // namespace

WalkRates measure_walks(const Scene& scene, uint64_t count, int threads) {
    WalkRates out;
    bool any = false;
    for (const auto& m : scene.materials) any = any || m->has_subsurface();
    if (!any || count == 0) return out;
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));

    // Entry points: try rays in order until `count` land on subsurface materials (bounded,
    // for scenes where they are rare).
    std::vector<Entry> entries;
    entries.reserve(count);
    const uint64_t batch = 4096, max_tries = 64 * count + batch;
    for (uint64_t first = 0; entries.size() < count && first < max_tries; first += batch) {
        std::vector<Entry> found(batch);
        std::vector<char> ok(batch, 0);
        tbb::parallel_for(uint64_t(0), batch, [&](uint64_t k) {
            ok[k] = find_entry(scene, first + k, &found[k]) ? 1 : 0;
        });
        for (uint64_t k = 0; k < batch && entries.size() < count; ++k)
            if (ok[k]) entries.push_back(found[k]);
    }
    if (entries.empty()) return out;

    std::mutex mutex;
    auto t0 = std::chrono::steady_clock::now();
    double c0 = process_cpu_seconds();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, entries.size(), 1024),
                      [&](const tbb::blocked_range<size_t>& br) {
                          EmbreeScene::set_thread_flags();
                          WalkStats stats;
                          Vec3 sum(0.0f), sum2(0.0f);
                          for (size_t i = br.begin(); i != br.end(); ++i) {
                              const Entry& e = entries[i];
                              Pcg32 rng(hash_ints(i, 0x3b1du));
                              auto r = random_walk(*scene.geometry, e.at,
                                                   WalkMedium{e.sigma_s, e.sigma_t}, rng,
                                                   WalkSettings{}, &stats);
                              if (!r) continue;
                              sum += r->weight;
                              sum2 += r->weight * r->weight;
                          }
                          std::lock_guard<std::mutex> lock(mutex);
                          out.weight_sum += sum;
                          out.weight_sq_sum += sum2;
                          out.exited += stats.exited;
                          out.leaked += stats.leaked;
                          out.flights += stats.flights;
                      });
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.cpu_seconds = process_cpu_seconds() - c0;
    out.walks = entries.size();
    return out;
}

Rgb WalkRates::weight_error() const {
    return standard_error(weight_sum, weight_sq_sum, float(walks));
}

double WalkRates::inefficiency() const {
    Rgb e = weight_error();
    return double(e.x * e.x + e.y * e.y + e.z * e.z) * cpu_seconds;
}

}  // namespace blanch

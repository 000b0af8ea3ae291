// `blanch bench [JOB]`: renders a job and, in the same run, measures raw Embree throughput
// for incoherent rays on the same refined mesh; prints both rates and their ratio.
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/data_dir.h"
#include "cli/render_setup.h"
#include "core/atomic_file.h"
#include "geometry/ray_benchmark.h"
#include "renders/render_image.h"
#include "renders/walk_benchmark.h"

namespace blanch::cli {

int cmd_bench(const Args& args) {
    JobOverrides o;
    o.job_default = "jobs/diffuse.json of the data folder";
    ImageOutputArgs out;
    int raw_rays_m = 8;
    int walks_k = 200;
    std::string json_out;
    ArgParser p(
        "bench",
        "Renders JOB (default: the data folder's jobs/diffuse.json, the diffuse hand the README's\n"
        "headline figure was measured on; docs/performance.md) and measures raw Embree\n"
        "throughput on the same refined mesh in the same run; prints render rays/s, raw rays/s\n"
        "and their ratio. The image is written as by blanch render (default ./NAME.exr).");
    o.add_to(p);
    out.add_to(p, o);
    p.option("--raw-mrays", "M", "millions of raw incoherent rays to trace (default 8)",
             &raw_rays_m);
    p.option("--walks", "K",
             "thousands of random walks to time when the job has subsurface materials (--mode "
             "subsurface; default 200, 0 to skip)",
             &walks_k);
    p.option("--json", "OUT", "also write the figures as JSON", &json_out);
    if (!p.parse(args)) return 0;
    if (raw_rays_m < 1) throw UsageError("--raw-mrays must be >= 1");
    if (walks_k < 0) throw UsageError("--walks must be >= 0");
    if (o.job_path.empty()) o.job_path = data_path("jobs/diffuse.json");
    Job job = load_job_with_overrides(o);
    prepare_output("bench", job, out.settings, o.quiet);
    RenderedJob rendered = render_and_write(job, o, out.settings);
    const Scene& scene = rendered.scene;
    const RenderResult& r = rendered.result;
    RayRates raw =
        measure_raw_rays(*scene.geometry, uint64_t(raw_rays_m) * 1000000ull, r.stats.threads);
    double render_rate = double(r.stats.rays) / r.stats.seconds * 1e-6;
    double render_cpu_rate = double(r.stats.rays) / r.stats.cpu_seconds * 1e-6;
    char buf[2048];
    std::snprintf(buf, sizeof buf,
                  "mesh: %zu triangles; %dx%d, %d spp, %d threads\n"
                  "                      wall s   Mrays/s   Mrays per CPU-s\n"
                  "render:            %8.2f  %8.2f  %8.2f   (%.2f M samples/s)\n"
                  "raw rtcIntersect1:           %8.2f  %8.2f   (hit fraction %.2f)\n"
                  "raw rtcIntersect16:          %8.2f  %8.2f\n"
                  "render / raw single: %.2f wall, %.2f CPU   render / raw packet16: %.2f wall, "
                  "%.2f CPU\n"
                  "(per CPU-second figures are the ones to compare on a shared machine)\n",
                  scene.geometry->mesh().triangle_count(), job.render.width, job.render.height,
                  job.render.spp, r.stats.threads, r.stats.seconds, render_rate, render_cpu_rate,
                  double(r.stats.samples) / r.stats.seconds * 1e-6, raw.single_mrays_s,
                  raw.single_mrays_cpu_s, raw.hit_fraction, raw.packet16_mrays_s,
                  raw.packet16_mrays_cpu_s, render_rate / raw.single_mrays_s,
                  render_cpu_rate / raw.single_mrays_cpu_s, render_rate / raw.packet16_mrays_s,
                  render_cpu_rate / raw.packet16_mrays_cpu_s);
    std::cout << buf;
    if (!o.quiet)
        for (const std::string& f : rendered.written) std::cerr << "  wrote " << f << "\n";
    WalkRates walks = measure_walks(scene, uint64_t(walks_k) * 1000ull, r.stats.threads);
    if (walks.walks > 0) {
        std::snprintf(buf, sizeof buf,
                      "random walks:        %8.2f s for %llu walks, %.2f flights per walk, %.1f%% "
                      "exit, %.4f%% leak\n"
                      "walk flights:                %8.2f  %8.2f   (flight / raw single ray per "
                      "CPU-s: %.2f)\n",
                      walks.seconds, (unsigned long long)walks.walks, walks.flights_per_walk(),
                      100.0 * double(walks.exited) / double(walks.walks),
                      100.0 * double(walks.leaked) / double(walks.walks),
                      double(walks.flights) / walks.seconds * 1e-6, walks.mflights_cpu_s(),
                      walks.mflights_cpu_s() / raw.single_mrays_cpu_s);
        std::cout << buf;
        Rgb m = walks.mean_weight(), e = walks.weight_error();
        std::snprintf(buf, sizeof buf,
                      "walk exit weight:    %.4f %.4f %.4f (± %.6f %.6f %.6f); error² × CPU-s "
                      "%.3g (lower is more efficient)\n",
                      m.x, m.y, m.z, e.x, e.y, e.z, walks.inefficiency());
        std::cout << buf;
    }
    if (!json_out.empty()) {
        std::snprintf(buf, sizeof buf,
                      "{\"triangles\": %zu, \"threads\": %d, \"spp\": %d, \"render_s\": %.4f, "
                      "\"render_mrays_s\": %.3f, \"raw_single_mrays_s\": %.3f, "
                      "\"raw_packet16_mrays_s\": %.3f, "
                      "\"ratio_single\": %.4f, \"ratio_single_cpu\": %.4f, \"walks\": %llu, "
                      "\"flights_per_walk\": %.3f, \"walk_mflights_cpu_s\": %.3f}\n",
                      scene.geometry->mesh().triangle_count(), r.stats.threads, job.render.spp,
                      r.stats.seconds, render_rate, raw.single_mrays_s, raw.packet16_mrays_s,
                      render_rate / raw.single_mrays_s, render_cpu_rate / raw.single_mrays_cpu_s,
                      (unsigned long long)walks.walks, walks.flights_per_walk(),
                      walks.mflights_cpu_s());
        write_text_file(json_out, buf);
        if (!o.quiet) std::cerr << "  wrote " << json_out << "\n";
    }
    return 0;
}

}  // namespace blanch::cli

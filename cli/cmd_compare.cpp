// `blanch compare [JOB] -o DIR`: naive vs shader vs subsurface, with errors (renders/compare.h).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/output_folder.h"
#include "cli/render_setup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "renders/compare.h"
#include "report/plot.h"
#include "scenes/fingers.h"

namespace blanch::cli {

namespace {
std::vector<double> parse_force_list(const std::string& text) {
    std::vector<double> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        auto f = parse_force_n(item);
        if (!f)
            throw UsageError("--forces: expected comma-separated forces >= 0 in newtons, got '" +
                             item + "'");
        out.push_back(*f);
    }
    if (out.empty()) throw UsageError("--forces: empty list");
    return out;
}

void print_row(const char* label, const ModeErrors& e) {
    std::printf("  %-10s %8zu %12.5f %12.5f %12.5f %10.3f %10.5f %10.3f %10.5f %10.3f\n", label,
                e.pixels, e.rmse_naive_subsurface, e.rmse_shader_subsurface, e.rmse_naive_shader,
                e.relative, e.noise_subsurface, e.relative_denoised, e.rmse_fast_subsurface,
                e.relative_fast_denoised);
}

void print_diffs(const CompareResult& r) {
    std::printf("%-32s %10s %10s %10s %9s\n", "whole beauty (oiiotool --diff)", "mean err",
                "RMS err", "max err", "PSNR dB");
    for (const PairDiff& d : r.diffs) {
        std::string pair = "  " + d.a + " - " + d.b;
        std::printf("%-32s %10.5f %10.5f %10.5f %9.2f\n", pair.c_str(), d.diff.mean_error,
                    d.diff.rms_error, d.diff.max_error, d.diff.psnr_db);
    }
}

void warn_noise(const CompareResult& r, int spp, const std::string& where) {
    std::string w = noise_warning(r.overall, spp);
    if (!w.empty()) std::cerr << "blanch: warning: " << where << w << "\n";
}
}  // namespace

int cmd_compare(const Args& args) {
    JobOverrides o;
    std::string dir, forces_text;
    ArgParser p(
        "compare",
        "Renders the naive, shader and subsurface skin modes of JOB (default: the built-in\n"
        "job) with the same seed, and writes the three images, error maps (|a-b| x4), a\n"
        "contact sheet and compare.json with the RMSE of each pair over the skin pixels and\n"
        "the relative error RMSE(shader, subsurface) / RMSE(naive, subsurface), overall and\n"
        "per fingertip; and, like oiiotool --diff, the mean, RMS and max error and PSNR of\n"
        "each pair over the whole beauty, with diff_A_B.exr (A - B). 'sss noise' is the\n"
        "subsurface image's Monte Carlo noise (from a second seed); 'rel-denois' the relative\n"
        "error with that noise removed (see docs/rendering.md). The subsurface reference uses\n"
        "the exact walk boundary (docs/subsurface.md); the fast walk, the renders' default, is\n"
        "measured against it too: 'fast-sss' its RMSE, 'fast rel-d' its relative error with\n"
        "both walks' noise removed. --forces sweeps the force on\n"
        "the job's pressed fingers (all five if none is pressed) and plots the errors against\n"
        "force.");
    // It renders all three modes, and raw: its errors are the science (docs/rendering.md).
    o.add_to(p, JobOverrides::kAll & ~JobOverrides::kMode & ~JobOverrides::kDenoise);
    add_folder_output(p, &dir,
                      "the mode images, error maps, diff_A_B.exr, sheet.png, compare.json; with "
                      "--forces one force_*N/ folder per force, error_vs_force.png and "
                      "sweep.json");
    p.option("--forces", "LIST", "comma-separated forces in newtons to sweep, e.g. 0,2,5,10",
             &forces_text);
    if (!p.parse(args)) return 0;
    check_folder_output("compare", dir);
    const OutputFolder folder("compare", dir, {"compare.json", "sweep.json"}, FolderUse::Replace,
                              o.quiet);
    std::vector<double> forces;
    if (!forces_text.empty()) forces = parse_force_list(forces_text);  // before any output
    Job job = load_job_with_overrides(o);
    folder.prepare();
    RenderOptions ro = render_options(o);
    ro.label = "compare";

    std::printf("%-12s %8s %12s %12s %12s %10s %10s %10s %10s %10s\n", "", "pixels", "naive-sss",
                "shader-sss", "naive-shader", "relative", "sss noise", "rel-denois", "fast-sss",
                "fast rel-d");
    if (forces_text.empty()) {
        CompareResult r = compare_modes(job, dir, ro);
        print_row("overall", r.overall);
        for (size_t f = 0; f < 5; ++f)
            if (r.per_finger[f].pixels) print_row(kFingerNames[f], r.per_finger[f]);
        print_diffs(r);
        warn_noise(r, job.render.spp, "");
        std::cerr
            << "wrote " << dir
            << "/{naive,shader,subsurface,fast}.{exr,png}, error maps, diff_*.exr, sheet.png, "
               "compare.json\n";
        return 0;
    }
    std::vector<size_t> pressed;
    for (size_t f = 0; f < 5; ++f)
        if (job.forces_n[f] > 0) pressed.push_back(f);
    if (pressed.empty()) pressed = {0, 1, 2, 3, 4};
    PlotSpec plot;
    plot.title = "Skin mode error against force";
    plot.x_label = "force (N)";
    plot.y_label = "RMSE over skin pixels, noise removed (linear RGB)";
    PlotSeries naive{
        "RMSE(naive, subsurface)", {}, {}, {0.85f, 0.37f, 0.0f}, PlotSeries::Style::LinePoints};
    PlotSeries shader{
        "RMSE(shader, subsurface)", {}, {}, {0.0f, 0.45f, 0.7f}, PlotSeries::Style::LinePoints};
    PlotSeries fast{
        "RMSE(fast walk, subsurface)", {}, {}, {0.0f, 0.6f, 0.5f}, PlotSeries::Style::LinePoints};
    nlohmann::json sweep = nlohmann::json::array();
    for (size_t i = 0; i < forces.size(); ++i) {
        const double F = forces[i];
        // Six renders per force (naive, shader, the exact and the fast walk with two seeds).
        char counter[96];
        std::snprintf(counter, sizeof counter, "render %zu-%zu/%zu", 6 * i + 1, 6 * i + 6,
                      6 * forces.size());
        if (!o.quiet)
            std::cerr << "blanch compare: " << counter << ": force " << F << " N (" << i + 1
                      << " of " << forces.size() << ")\n";
        ro.label = std::string("compare ") + counter;
        Job jf = job;
        for (size_t f : pressed) jf.forces_n[f] = F;
        char sub[64];
        std::snprintf(sub, sizeof sub, "force_%06.2fN", F);
        CompareResult r = compare_modes(jf, (std::filesystem::path(dir) / sub).string(), ro);
        char label[32];
        std::snprintf(label, sizeof label, "%.2f N", F);
        print_row(label, r.overall);
        warn_noise(r, jf.render.spp, std::string(label) + ": ");
        naive.x.push_back(F);
        naive.y.push_back(r.overall.rmse_naive_subsurface_denoised);
        shader.x.push_back(F);
        shader.y.push_back(r.overall.rmse_shader_subsurface_denoised);
        fast.x.push_back(F);
        fast.y.push_back(r.overall.rmse_fast_subsurface_denoised);
        sweep.push_back({{"force_n", F},
                         {"folder", sub},
                         {"relative_error", r.overall.relative},
                         {"relative_error_denoised", r.overall.relative_denoised},
                         {"noise_subsurface", r.overall.noise_subsurface},
                         {"rmse_shader_subsurface", r.overall.rmse_shader_subsurface},
                         {"rmse_naive_subsurface", r.overall.rmse_naive_subsurface},
                         {"rmse_fast_subsurface_denoised", r.overall.rmse_fast_subsurface_denoised},
                         {"relative_error_fast_denoised", r.overall.relative_fast_denoised}});
    }
    plot.series = {naive, shader, fast};
    write_plot((std::filesystem::path(dir) / "error_vs_force.png").string(), plot);
    write_text_file((std::filesystem::path(dir) / "sweep.json").string(), sweep.dump(2) + "\n");
    std::cerr << "wrote " << dir << "/force_*/ and error_vs_force.{png,svg}, sweep.json\n";
    return 0;
}

}  // namespace blanch::cli

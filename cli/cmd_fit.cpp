// `blanch fit`: example set folder -> model folder + report (fitting/fit.h, fitting/report.h).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/output_folder.h"
#include "core/error.h"
#include "fitting/fit.h"
#include "fitting/fit_sanity.h"
#include "fitting/report.h"

namespace blanch::cli {

int cmd_fit(const Args& args) {
    auto t0 = std::chrono::steady_clock::now();
    std::string dir, out, report, forces_from = "auto";
    fitting::FitOptions o;
    bool no_register = false, no_exposure = false, no_report = false, quiet = false, strict = false;
    ArgParser p(
        "fit",
        "Fits the hemoglobin model (paper section 4) to an example set: sigma_h, eigen textures,\n"
        "force-to-coefficient splines, alpha mask. Writes MODEL/model.json, eigen.exr, mask.exr,\n"
        "base.exr and a report (MODEL/report/). See docs/fitting.md.");
    p.positional("DIR", "example set folder (images + forces.csv or pressure/)", &dir, true);
    p.option("-o,--output", "MODEL",
             "folder to write (created): the model (model.json, eigen.exr, mask.exr, base.exr) "
             "and its report/",
             &out);
    p.require("-o");
    p.option("--res,--resolution", "R",
             "longest side of the analysis images (default 256; --resolution: the old name)",
             &o.resolution);
    p.option("--components", "M", "eigen textures to keep, 1..4 (default 4)", &o.components);
    p.option("--forces-from", "SRC", "auto | csv | pressure (default auto: forces.csv if present)",
             &forces_from);
    p.flag("--no-register", "do not align the examples to the zero-force image", &no_register);
    p.flag("--no-exposure", "do not compensate exposure drift between shots", &no_exposure);
    p.option("--report", "DIR", "report folder (default MODEL/report)", &report);
    p.flag("--no-report", "skip the report pictures", &no_report);
    p.flag("-q,--quiet", "print nothing on success", &quiet);
    p.flag("--strict", "exit 2 (writing nothing) when the fit looks like junk", &strict);
    bool force_only = false;
    p.flag("--force-only",
           "the paper's spline over force alone, even when the set has contact state", &force_only);
    if (!p.parse(args)) return 0;
    if (o.resolution < 8) throw UsageError("--res must be at least 8");
    if (o.components < 1 || o.components > fitting::kMaxComponents)
        throw UsageError("--components must be 1..4");
    if (forces_from == "csv")
        o.force_source = fitting::ForceSource::Csv;
    else if (forces_from == "pressure")
        o.force_source = fitting::ForceSource::Pressure;
    else if (forces_from != "auto")
        throw UsageError("--forces-from must be auto, csv or pressure");
    o.register_examples = !no_register;
    o.compensate_exposure = !no_exposure;
    o.contact_state = !force_only;
    const OutputFolder folder("fit", out, {"model.json"}, FolderUse::Replace, quiet);

    // Stages on stderr (stdout keeps the summary), each with the time since the start.
    auto stage = [&](const std::string& what) {
        if (quiet) return;
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "blanch fit: [%5.2f s] %s\n", s, what.c_str());
    };
    stage("reading the example set " + dir);
    fitting::ExampleSet set = fitting::read_example_set(dir, o.force_source);
    stage("preparing " + std::to_string(set.examples.size()) +
          " examples (downsample, register, exposure)");
    fitting::PreparedSet prepared = fitting::prepare_examples(set, o);
    stage("fitting sigma_h, eigen textures and splines");
    fitting::FitResult fit = fitting::fit_model(prepared, o);
    stage("checking the fit");
    fitting::FitSanity sanity = fitting::check_fit(prepared, fit);
    std::string reasons;
    for (const auto& c : sanity.checks)
        if (!c.passed) {
            std::cerr << "blanch: warning: " << c.message << "\n";
            reasons += (reasons.empty() ? "" : "; ") + c.message;
        }
    if (strict && !sanity.passed()) throw InputError(dir, "fit rejected (--strict): " + reasons);
    stage("writing the model to " + out);
    fitting::save_model(fit.model, out);
    // The model's own files were replaced atomically as a set; the rest of an earlier fit
    // (its report, any other file) goes now.
    folder.prepare({"model.json", "eigen.exr", "mask.exr", "base.exr"});
    const std::string report_dir = report.empty() ? out + "/report" : report;
    if (!no_report) {
        stage("writing the report to " + report_dir);
        fitting::write_fit_report(prepared, fit, report_dir);
    }
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet) {
        std::cout << fitting::fit_summary(prepared, fit);
        std::printf("time: %.2f s (read+downsample %.2f s, register %.2f s); model written to %s",
                    seconds, prepared.read_seconds, prepared.register_seconds, out.c_str());
        if (!no_report) std::printf(", report to %s", report_dir.c_str());
        std::printf("\n");
    }
    return 0;
}

}  // namespace blanch::cli

// `blanch validate`: leave-one-out validation of the fit and cross-set comparison
// (fitting/validate.h).
#include <filesystem>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/output_folder.h"
#include "cli/render_setup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "fitting/validate.h"

namespace blanch::cli {

int cmd_validate(const Args& args) {
    std::vector<std::string> dirs;
    std::string json_path, out_dir = "validation";
    fitting::FitOptions o;
    bool no_register = false, no_exposure = false;
    ArgParser p(
        "validate",
        "Leave-one-out validation over every non-zero example of each set (paper Figure 11):\n"
        "relative error = MSE(synthesised, example) / MSE(zero-force image, example) over the\n"
        "mask. With several sets: the angle between their sigma_h and the Pearson correlation of\n"
        "their first eigen textures (paper section 6). With contact state (forces.csv's CoP,\n"
        "spread, DIP columns): the contact-state model against force alone on the same\n"
        "examples, each contact dimension alone and dropped, in validation_contact.png.");
    p.positional("DIR", "example set folders", &dirs, 1, -1);
    p.option("--json", "OUT", "JSON results (default OUTDIR/validation.json)", &json_path);
    add_folder_output(p, &out_dir,
                      "validation.png, validation.svg, validation.json (and "
                      "validation_contact.png with contact state)",
                      "validation");
    p.option("--res,--resolution", "R",
             "longest side of the analysis images (default 256; --resolution: the old name)",
             &o.resolution);
    p.option("--components", "M", "eigen textures, 1..4 (default 4)", &o.components);
    p.flag("--no-register", "do not align the examples", &no_register);
    p.flag("--no-exposure", "do not compensate exposure drift", &no_exposure);
    bool quiet = false;
    p.flag("-q,--quiet", "print nothing on success", &quiet);
    if (!p.parse(args)) return 0;
    check_folder_output("validate", out_dir);
    const OutputFolder folder("validate", out_dir, {"validation.json", "validation.png"},
                              FolderUse::Replace, quiet);
    if (o.resolution < 8) throw UsageError("--res must be at least 8");
    if (o.components < 1 || o.components > fitting::kMaxComponents)
        throw UsageError("--components must be 1..4");
    o.register_examples = !no_register;
    o.compensate_exposure = !no_exposure;

    std::vector<fitting::SetValidation> sets;
    for (const std::string& d : dirs) {
        fitting::PreparedSet ps = fitting::prepare_examples(fitting::read_example_set(d), o);
        sets.push_back(fitting::validate_set(ps, o));
    }
    auto pairs = fitting::compare_sets(sets);
    if (!quiet) std::cout << fitting::validation_table(sets, pairs);
    folder.prepare();
    const std::string plot = (std::filesystem::path(out_dir) / "validation.png").string();
    fitting::write_validation_plot(plot, sets);
    const std::string json = json_path.empty()
                                 ? (std::filesystem::path(out_dir) / "validation.json").string()
                                 : json_path;
    write_text_file(json, fitting::validation_json(sets, pairs));
    if (!quiet)
        std::cerr << "blanch validate: wrote " << plot << " (and .svg) and " << json << "\n";
    std::vector<PlotSpec> contact = fitting::contact_validation_panels(sets);
    if (!contact.empty()) {
        const std::string path =
            (std::filesystem::path(out_dir) / "validation_contact.png").string();
        write_figure(path, contact);
        if (!quiet)
            std::cerr << "blanch validate: wrote " << path
                      << " (and .svg): the contact-state model against force alone, per contact "
                         "dimension\n";
    }
    return 0;
}

}  // namespace blanch::cli

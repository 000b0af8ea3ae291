// Reading and checking an example set folder (see example_set.h).
#include "fitting/example_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/input_guard.h"
#include "core/path_checks.h"
#include "domain/contact_state.h"
#include "fitting/pressure.h"

namespace fs = std::filesystem;

namespace blanch::fitting {

bool looks_like_image(const std::string& filename) {
    std::string ext = fs::path(filename).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    for (const char* e :
         {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".hdr", ".bmp", ".tga", ".webp"})
        if (ext == e) return true;
    return false;
}

static std::string format_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

static std::string format_force(double f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g N", f);
    return buf;
}

static double parse_force(const std::string& text, const std::string& file, int line) {
    double v = 0;
    if (!try_parse_number(text, &v) || v < 0)
        throw InputError(file, line,
                         "force_n '" + text + "' is not a finite non-negative number (newtons)");
    // A fingertip presses tens of newtons; 1e300 N made the spline's system singular.
    if (v > 1e4)
        throw InputError(file, line,
                         "force_n " + text + " N is more than the 10000 N a fingertip can press");
    return v;
}

static std::vector<Example> read_forces_csv(const std::string& dir, const std::string& csv) {
    std::vector<CsvLine> lines = split_csv_lines(read_text_file(csv));
    if (lines.empty())
        throw InputError(csv, "empty: expected a header 'image,force_n[,cop_x,cop_y]'");
    const CsvLine& header = lines[0];
    int col_image = -1, col_force = -1, col_cx = -1, col_cy = -1, col_spread = -1, col_dip = -1;
    for (int i = 0; i < int(header.fields.size()); ++i) {
        const std::string& h = header.fields[i];
        int* col = h == "image"                      ? &col_image
                   : h == "force_n"                  ? &col_force
                   : h == "cop_x_mm" || h == "cop_x" ? &col_cx
                   : h == "cop_y_mm" || h == "cop_y" ? &col_cy
                   : h == "spread_mm"                ? &col_spread
                   : h == "dip_deg"                  ? &col_dip
                                                     : nullptr;
        if (!col) continue;  // other columns (notes, sensor ids) are the user's
        if (*col >= 0)
            throw InputError(csv, header.number,
                             "column '" + h + "' given twice (or as both " + "cop_x and cop_x_mm)");
        *col = i;
    }
    if (col_image < 0 || col_force < 0)
        throw InputError(csv, header.number, "header must name the columns 'image' and 'force_n'");
    if ((col_cx >= 0) != (col_cy >= 0))
        throw InputError(csv, header.number,
                         "the centre of pressure needs both columns cop_x_mm and cop_y_mm");
    // A contact-state value within the bounds every reader checks (domain/contact_state.h).
    auto contact_value = [&](const CsvLine& l, int col, const char* name, double lo, double hi,
                             const char* unit) {
        double v = parse_number(l.fields[col], csv, l.number, name);
        if (v < lo || v > hi)
            throw InputError(csv, l.number,
                             std::string(name) + " " + l.fields[col] + " " + unit +
                                 " is outside [" + format_number(lo) + ", " + format_number(hi) +
                                 "] " + unit);
        return v;
    };
    std::vector<Example> out;
    for (size_t r = 1; r < lines.size(); ++r) {
        const CsvLine& l = lines[r];
        if (l.fields.size() != header.fields.size())
            throw InputError(csv, l.number,
                             "expected " + std::to_string(header.fields.size()) +
                                 " fields, found " + std::to_string(l.fields.size()));
        Example e;
        e.image_name = l.fields[col_image];
        e.image_path = (fs::path(dir) / e.image_name).string();
        e.force_file = csv;
        e.force_line = l.number;
        if (e.image_name.empty()) throw InputError(csv, l.number, "empty image name");
        if (!is_regular_file_path(e.image_path))
            throw InputError(csv, l.number,
                             "image '" + e.image_name + "' does not exist in " + dir);
        e.force_n = parse_force(l.fields[col_force], csv, l.number);
        if (col_cx >= 0 && col_cy >= 0) {
            e.cop_x_mm =
                contact_value(l, col_cx, "cop_x_mm", -kMaxContactCopMm, kMaxContactCopMm, "mm");
            e.cop_y_mm =
                contact_value(l, col_cy, "cop_y_mm", -kMaxContactCopMm, kMaxContactCopMm, "mm");
            e.has_cop = true;
        }
        if (col_spread >= 0) {
            e.spread_mm = contact_value(l, col_spread, "spread_mm", 0, kMaxContactSpreadMm, "mm");
            e.has_spread = true;
        }
        if (col_dip >= 0) {
            e.dip_deg = contact_value(l, col_dip, "dip_deg", kMinContactDipDeg, kMaxContactDipDeg,
                                      "degrees");
            e.has_dip = true;
        }
        out.push_back(std::move(e));
    }
    return out;
}

static std::vector<Example> read_pressure_folder(const std::string& dir, const std::string& pdir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        std::string name = entry.path().filename().string();
        if (!looks_like_image(name) || entry.path().stem() == "mask" || name[0] == '.') continue;
        names.push_back(name);
    }
    std::sort(names.begin(), names.end());  // directory order is not deterministic
    std::vector<Example> out;
    for (const std::string& name : names) {
        Example e;
        e.image_name = name;
        e.image_path = (fs::path(dir) / name).string();
        e.force_file = (fs::path(pdir) / (fs::path(name).stem().string() + ".csv")).string();
        if (!is_regular_file_path(e.force_file))
            throw InputError(e.image_path,
                             "no pressure grid for this image (expected " + e.force_file + ")");
        ContactForce f = force_from_pressure(read_pressure_csv(e.force_file));
        e.force_n = f.force_n;
        e.cop_x_mm = f.cop_x_mm;
        e.cop_y_mm = -f.cop_y_mm;  // the pad frame's y runs toward the tip, the grid's row 0
        e.has_cop = true;
        e.spread_mm = f.spread_mm;
        e.has_spread = true;
        out.push_back(std::move(e));
    }
    return out;
}

static ExampleSet read_example_set_folder(const std::string& dir, ForceSource source) {
    if (!fs::is_directory(dir)) throw InputError(dir, "not a folder (expected an example set)");
    ExampleSet set;
    set.dir = dir;
    const std::string csv = (fs::path(dir) / "forces.csv").string();
    const std::string pdir = (fs::path(dir) / "pressure").string();
    bool use_csv = source == ForceSource::Csv || (source == ForceSource::Auto && path_exists(csv));
    if (use_csv) {
        if (!path_exists(csv)) throw InputError(csv, "no such file");
        set.examples = read_forces_csv(dir, csv);
        set.force_source = csv;
    } else {
        if (!fs::is_directory(pdir))
            throw InputError(dir, "no forces.csv and no pressure/ folder: cannot tell the forces");
        set.examples = read_pressure_folder(dir, pdir);
        set.force_source = pdir;
    }
    sort_and_check_examples(set);
    const std::string mask = (fs::path(dir) / "mask.png").string();
    if (path_exists(mask)) set.mask_path = mask;
    return set;
}

void sort_and_check_examples(ExampleSet& set) {
    // Repeats: the same image twice, or two examples at one force (the spline would be
    // singular, and averaging the photos behind the user's back would hide a capture error).
    std::map<std::string, const Example*> by_name;
    for (const Example& e : set.examples) {
        auto [it, fresh] = by_name.emplace(e.image_name, &e);
        if (!fresh)
            throw InputError(e.force_file, e.force_line,
                             "image '" + e.image_name + "' is listed twice (also line " +
                                 std::to_string(it->second->force_line) + ")");
    }
    std::stable_sort(set.examples.begin(), set.examples.end(),
                     [](const Example& a, const Example& b) { return a.force_n < b.force_n; });
    for (size_t i = 1; i < set.examples.size(); ++i) {
        const Example& a = set.examples[i - 1];
        const Example& b = set.examples[i];
        if (b.force_n == a.force_n)
            throw InputError(b.force_file, b.force_line,
                             "duplicate force " + format_force(b.force_n) + " (also " +
                                 a.image_name +
                                 "): forces must be distinct; remove one example or average them "
                                 "into one image");
    }
    if (set.examples.size() < 2)
        throw InputError(set.force_source,
                         "fewer than two examples (found " + std::to_string(set.examples.size()) +
                             "): the fit needs a zero-force image and at least one pressed one");
    const Example& ref = set.examples[0];
    if (ref.force_n > kMaxReferenceForceN)
        throw InputError(ref.force_file, ref.force_line,
                         "no zero-force example: the lowest force is " + format_force(ref.force_n) +
                             " (" + ref.image_name + "), the reference image must be at most " +
                             format_force(kMaxReferenceForceN));
}

ExampleSet read_example_set(const std::string& dir, ForceSource source) {
    return reading_input(dir, [&] { return read_example_set_folder(dir, source); });
}

}  // namespace blanch::fitting

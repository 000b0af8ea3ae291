// Model evaluation (paper Figure 10 / section 4.3 reconstruction) and the model folder format.
#include "fitting/model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_guard.h"
#include "core/json_text.h"
#include "core/path_checks.h"
#include "fitting/photo.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace blanch::fitting {

std::array<float, kMaxComponents> FingertipModel::coefficients(double force_n) const {
    std::array<float, kMaxComponents> y{};
    for (int k = 0; k < components && k < kMaxComponents; ++k) y[k] = float(splines[k](force_n));
    return y;
}

std::array<float, kMaxComponents> FingertipModel::coefficients(const ContactState& c) const {
    if (!contact) return coefficients(c.force_n);
    Coefficients y = contact->spline(c);
    std::array<float, kMaxComponents> out{};
    for (int k = 0; k < components && k < kMaxComponents; ++k) out[k] = float(y[k]);
    return out;
}

Image FingertipModel::synthesize_coefficients(const std::array<double, kMaxComponents>& y) const {
    Image out(base.width, base.height, 3);
    for (int py = 0; py < base.height; ++py)
        for (int px = 0; px < base.width; ++px) {
            double dq = 0;
            for (int k = 0; k < components; ++k) dq += y[k] * eigen.at(px, py, k);
            for (int c = 0; c < 3; ++c) {
                double alpha =
                    -std::log(std::max(base.at(px, py, c), kMinReflectance)) + dq * sigma_h[c];
                out.at(px, py, c) =
                    float(std::clamp(std::exp(-alpha), double(kMinReflectance), 1.0));
            }
        }
    return out;
}

Image FingertipModel::synthesize(double force_n) const {
    std::array<float, kMaxComponents> yf = coefficients(force_n);
    std::array<double, kMaxComponents> y{};
    for (int k = 0; k < kMaxComponents; ++k) y[k] = yf[k];
    return synthesize_coefficients(y);
}

namespace {

// Typed access to model.json: a missing key, a wrong type or a number that is not finite is an
// InputError naming the file and the key's path ("spline.weights[2]"), never a json exception.
struct ModelReader {
    const std::string& path;

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw InputError(path, where + ": " + what);
    }
    const json& at(const json& obj, const std::string& key, const std::string& where) const {
        if (!obj.is_object()) fail(where, "expected a JSON object");
        auto it = obj.find(key);
        if (it == obj.end()) fail(where.empty() ? key : where + "." + key, "missing");
        return *it;
    }
    static std::string join(const std::string& where, const std::string& key) {
        return where.empty() ? key : where + "." + key;
    }
    double number(const json& v, const std::string& where) const {
        if (!v.is_number()) fail(where, "expected a number, got " + v.dump());
        double x = v.get<double>();
        if (!std::isfinite(x)) fail(where, "not finite");
        return x;
    }
    double number(const json& obj, const std::string& key, const std::string& where) const {
        return number(at(obj, key, where), join(where, key));
    }
    double number_or(const json& obj, const std::string& key, double def,
                     const std::string& where) const {
        return obj.contains(key) ? number(obj, key, where) : def;
    }
    long long integer(const json& obj, const std::string& key, const std::string& where) const {
        const json& v = at(obj, key, where);
        if (!v.is_number_integer()) fail(join(where, key), "expected an integer, got " + v.dump());
        return v.get<long long>();
    }
    std::string string(const json& obj, const std::string& key, const std::string& where) const {
        const json& v = at(obj, key, where);
        if (!v.is_string()) fail(join(where, key), "expected a string, got " + v.dump());
        return v.get<std::string>();
    }
    std::vector<double> numbers(const json& v, const std::string& where, size_t size = 0) const {
        if (!v.is_array()) fail(where, "expected an array of numbers, got " + v.dump());
        if (size && v.size() != size)
            fail(where,
                 "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
        std::vector<double> out;
        for (size_t i = 0; i < v.size(); ++i)
            out.push_back(number(v[i], where + "[" + std::to_string(i) + "]"));
        return out;
    }
    std::vector<double> numbers(const json& obj, const std::string& key, const std::string& where,
                                size_t size = 0) const {
        return numbers(at(obj, key, where), join(where, key), size);
    }
    const json& element(const json& arr, size_t i, const std::string& where) const {
        if (!arr.is_array()) fail(where, "expected an array");
        if (i >= arr.size())
            fail(where, "has " + std::to_string(arr.size()) + " entries, expected " +
                            std::to_string(i + 1) + " or more");
        return arr[i];
    }
};

const char* const kImageKeys[3] = {"eigen", "mask", "base"};

// model.json's fields, each named once in a table below (example_fields, spline_fields,
// contact_fields, model_fields). save_model writes a table through FieldWriter and
// load_model reads the same table through FieldReader, so a field cannot be written under
// one name and read under another, or written and never read. A note describes the format
// to a reader of the file and is not read back.

// Writes the fields a table names into a JSON object.
struct FieldWriter {
    json& j;

    void number(const char* k, double v) { j[k] = v; }
    void number_or(const char* k, double v, double) { j[k] = v; }
    void count_or(const char* k, int v, int) { j[k] = v; }
    void count_in(const char* k, int v, int, int) { j[k] = v; }
    void string(const char* k, const std::string& v) { j[k] = v; }
    void optional_string(const char* k, const std::string& v) { j[k] = v; }
    template <class C>
    void numbers(const char* k, const C& v, size_t = 0) {
        j[k] = v;
    }
    void pair(const char* k, double a, double b) { j[k] = {a, b}; }
    void direction(const char* k, Rgb v) { j[k] = {v.x, v.y, v.z}; }
    void note(const char* k, json v) { j[k] = std::move(v); }
    void contact_dims(const char* k, const std::vector<ContactDim>& dims) {
        for (ContactDim d : dims) j[k].push_back(contact_dim_name(d));
    }
    template <class Row>
    void rows(const char* k, const std::vector<Row>& v, size_t) {
        j[k] = v;
    }
    template <class F>
    void object(const char* k, F&& fields) {
        FieldWriter w{j[k]};
        fields(w);
    }
    template <class F>
    void optional_object(const char* k, F&& fields) {
        object(k, fields);
    }
    template <class E, class F>
    void array(const char* k, const std::vector<E>& v, F&& fields) {
        for (const E& e : v) {
            json o;
            FieldWriter w{o};
            fields(w, e);
            j[k].push_back(std::move(o));
        }
    }
};

// Reads the fields a table names from a JSON object: a missing key, a wrong type or a number
// that is not finite is an InputError naming the key's path (ModelReader).
struct FieldReader {
    const ModelReader& R;
    const json& j;
    std::string where;

    std::string path_of(const char* k) const { return ModelReader::join(where, k); }
    void number(const char* k, double& v) const { v = R.number(j, k, where); }
    void number_or(const char* k, double& v, double def) const {
        v = R.number_or(j, k, def, where);
    }
    void count_or(const char* k, int& v, int def) const {
        v = int(R.number_or(j, k, double(def), where));
    }
    void count_in(const char* k, int& v, int lo, int hi) const {
        long long n = R.integer(j, k, where);
        if (n < lo || n > hi)
            throw InputError(R.path, path_of(k) + " must be " + std::to_string(lo) + " to " +
                                         std::to_string(hi));
        v = int(n);
    }
    void string(const char* k, std::string& v) const { v = R.string(j, k, where); }
    void optional_string(const char* k, std::string& v) const {
        if (j.contains(k)) v = R.string(j, k, where);
    }
    void numbers(const char* k, std::vector<double>& v, size_t size = 0) const {
        v = R.numbers(j, k, where, size);
    }
    template <size_t N>
    void numbers(const char* k, std::array<double, N>& v, size_t size = 0) const {
        auto x = R.numbers(j, k, where, size);
        for (size_t i = 0; i < x.size() && i < N; ++i) v[i] = x[i];
    }
    void pair(const char* k, double& a, double& b) const {
        auto x = R.numbers(j, k, where, 2);
        a = x[0];
        b = x[1];
    }
    void direction(const char* k, Rgb& v) const {
        auto s = R.numbers(j, k, where, 3);
        const Rgb d = Rgb(float(s[0]), float(s[1]), float(s[2]));
        if (!is_finite(d) || !(length(d) > 1e-6f))
            R.fail(path_of(k), "must be a non-zero direction (got " + j[k].dump() + ")");
        v = normalize(d);
    }
    void note(const char*, const json&) const {}
    void contact_dims(const char* k, std::vector<ContactDim>& out) const {
        const json& dims = R.at(j, k, where);
        if (!dims.is_array() || dims.empty() || dims.size() > size_t(kContactDims))
            R.fail(path_of(k),
                   "expected 1 to " + std::to_string(kContactDims) + " dimension names");
        for (size_t i = 0; i < dims.size(); ++i) {
            int d = dims[i].is_string() ? contact_dim_from_name(dims[i].get<std::string>()) : -1;
            if (d < 0 || (i == 0) != (d == int(ContactDim::Force)))
                R.fail(path_of(k) + "[" + std::to_string(i) + "]",
                       "expected force_n first, then cop_x_mm, cop_y_mm, spread_mm or dip_deg; "
                       "got " +
                           dims[i].dump());
            out.push_back(ContactDim(d));
        }
    }
    template <class Row>
    void rows(const char* k, std::vector<Row>& out, size_t row_size) const {
        const json& a = R.at(j, k, where);
        if (!a.is_array()) R.fail(path_of(k), "expected an array");
        for (size_t i = 0; i < a.size(); ++i) {
            auto x = R.numbers(a[i], path_of(k) + "[" + std::to_string(i) + "]", row_size);
            Row row{};
            if constexpr (std::is_same_v<Row, std::vector<double>>)
                row = x;
            else
                std::copy(x.begin(), x.end(), row.begin());
            out.push_back(row);
        }
    }
    template <class F>
    void object(const char* k, F&& fields) const {
        FieldReader r{R, R.at(j, k, where), path_of(k)};
        fields(r);
    }
    template <class F>
    void optional_object(const char* k, F&& fields) const {
        if (j.contains(k)) object(k, fields);
    }
    template <class E, class F>
    void array(const char* k, std::vector<E>& out, F&& fields) const {
        const json& a = R.at(j, k, where);
        if (!a.is_array()) R.fail(path_of(k), "expected an array");
        for (size_t i = 0; i < a.size(); ++i) {
            E e;
            FieldReader r{R, a[i], path_of(k) + "[" + std::to_string(i) + "]"};
            fields(r, e);
            out.push_back(std::move(e));
        }
    }
};

// model.json "examples[i]".
template <class Io, class E>
void example_fields(Io& io, E& e) {
    io.string("image", e.image);
    io.number("force_n", e.force_n);
    io.numbers("coefficients", e.coefficients);
    io.number_or("exposure_gain", e.exposure_gain, 1.0);
    io.optional_object("registration", [&](auto& g) {
        g.object("warp", [&](auto& w) {
            w.numbers("matrix", e.warp.a, 4);
            w.numbers("translation_px", e.warp.t, 2);
            w.pair("centre_px", e.warp.cx, e.warp.cy);
        });
        g.number_or("rms_before", e.registration_rms_before, 0.0);
        g.number_or("rms_after", e.registration_rms_after, 0.0);
        g.count_or("iterations", e.registration_iterations, 0);
    });
    io.number_or("reconstruction_rmse", e.reconstruction_rmse, 0.0);
}

// model.json "spline": one column per field, entry k for component k; the centres are shared.
template <class Io, class S>
void spline_component_fields(Io& io, S& s) {
    io.numbers("weights", s.weights);
    io.pair("affine", s.a, s.b);
    io.pair("end_values", s.value_lo, s.value_hi);
}

// Writes component k's entries of the spline's columns.
struct ColumnWriter {
    json& j;
    void numbers(const char* k, const std::vector<double>& v) { j[k].push_back(v); }
    void pair(const char* k, double a, double b) { j[k].push_back({a, b}); }
};

// Reads entry `index` of each column (`present` only checks that every column is there).
struct ColumnReader {
    const ModelReader& R;
    const json& j;
    std::string where;
    size_t index;
    bool present = false;

    std::vector<double> entry(const char* k, size_t size) const {
        const std::string w = ModelReader::join(where, k);
        const json& column = R.at(j, k, where);
        if (present) return {};
        return R.numbers(R.element(column, index, w), w + "[" + std::to_string(index) + "]", size);
    }
    void numbers(const char* k, std::vector<double>& v) const { v = entry(k, 0); }
    void pair(const char* k, double& a, double& b) const {
        auto x = entry(k, 2);
        if (present) return;
        a = x[0];
        b = x[1];
    }
};

template <class Io>
void spline_notes(Io& io) {
    io.note("kernel", "r^2 ln r");
    io.note("affine_term", true);
    io.note("outside_range", "hold end values");
}

// model.json "contact_spline".
template <class Io, class C>
void contact_fields(Io& io, C& cm) {
    auto& c = cm.spline;
    io.note("kernel", "r^2 ln r");
    io.note("affine_term", true);
    io.note("metric",
            "r = |z(x) - z(x_j)|, z_0 = F / s_0, z_k = (x_k - defaults_k) (1 - exp(-F / "
            "force_gate_n)) / s_k (gate 1 when force_gate_n = 0); scales, gate and lambda chosen "
            "by leave-one-out");
    io.note("outside_range", "clamp each dimension to [lo, hi]; zero at or below the lowest force");
    io.contact_dims("dims", c.dims);
    const size_t d = c.dims.size();
    io.numbers("scales", c.scales, d);
    io.number("lambda", c.lambda);
    io.number_or("force_gate_n", c.gate_n, 0.0);
    io.numbers("lo", c.lo, d);
    io.numbers("hi", c.hi, d);
    io.numbers("defaults", c.defaults, d);
    io.rows("centres", c.centres, d);
    io.rows("weights", c.weights, size_t(kComponents));
    io.rows("affine", c.affine, size_t(kComponents));
    io.number_or("loo", cm.loo, 0.0);
    io.number_or("force_only_loo", cm.force_only_loo, 0.0);
}

// The checks the contact spline's fields must pass together once read.
void check_contact_model(const ModelReader& R, const ContactModel& cm) {
    const std::string w = "contact_spline";
    const ContactSpline& c = cm.spline;
    const size_t d = c.dims.size();
    for (double s : c.scales)
        if (!(s > 0)) R.fail(w + ".scales", "must be positive");
    if (c.lambda < 0) R.fail(w + ".lambda", "must be >= 0");
    if (c.gate_n < 0) R.fail(w + ".force_gate_n", "must be >= 0");
    if (c.centres.size() < d + 2)
        R.fail(w + ".centres", "expected at least " + std::to_string(d + 2) + " centres");
    if (c.weights.size() != c.centres.size()) R.fail(w + ".weights", "one per centre");
    if (c.affine.size() != d + 1)
        R.fail(w + ".affine", "expected " + std::to_string(d + 1) + " rows");
}

// The model's own fields (the folder's images and their resolution are save_model's and
// load_model's).
template <class Io, class M>
void model_fields(Io& io, M& m) {
    io.direction("sigma_h", m.sigma_h);
    io.count_in("components", m.components, 1, kMaxComponents);
    io.numbers("variance_explained", m.variance_explained);
    io.array("examples", m.examples,
             [](auto& fields, auto& record) { example_fields(fields, record); });
    io.optional_string("source", m.source_dir);
}

// The file names a model.json in `dir` records for its images (empty when there is none or it
// cannot be read): the files a new save must not overwrite.
std::vector<std::string> recorded_files(const std::string& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    fs::path path = fs::path(dir) / "model.json";
    if (!fs::exists(path, ec)) return names;
    try {
        json j = json::parse(read_text_file(path.string()));
        const json& files = j.at("files");
        for (const char* key : kImageKeys)
            if (files.contains(key) && files[key].is_string())
                names.push_back(files[key].get<std::string>());
    } catch (const std::exception&) {
        // An unreadable model.json protects nothing but its defaults.
        for (const char* key : kImageKeys) names.push_back(std::string(key) + ".exr");
    }
    return names;
}

// model.json's contents: the header, the field tables and the folder's image names.
json model_json(const FingertipModel& m, const std::map<std::string, std::string>& names) {
    json j;
    j["format"] = kModelFormat;
    j["version"] = kModelVersion;
    j["log_base"] = "e";
    j["color_space"] = "linear sRGB/Rec.709 reflectance (8/16-bit inputs sRGB-decoded)";
    j["resolution"] = {{"width", m.base.width}, {"height", m.base.height}};
    FieldWriter w{j};
    model_fields(w, m);
    json& spline = j["spline"];
    FieldWriter sw{spline};
    spline_notes(sw);
    spline["centres_n"] = m.splines[0].centres;
    ColumnWriter columns{spline};
    for (int k = 0; k < kMaxComponents; ++k) spline_component_fields(columns, m.splines[k]);
    if (m.contact)
        w.object("contact_spline", [&](FieldWriter& c) { contact_fields(c, *m.contact); });
    j["files"] = {
        {"eigen", names.at("eigen")}, {"mask", names.at("mask")}, {"base", names.at("base")}};
    return j;
}

// Where the new images go: the plain names ("eigen.exr") unless the current model.json uses
// them, else "eigen.2.exr".
std::map<std::string, std::string> new_image_names(const std::vector<std::string>& old) {
    std::map<std::string, std::string> names;  // key -> new file name
    for (const char* key : kImageKeys) {
        std::string plain = std::string(key) + ".exr", second = std::string(key) + ".2.exr";
        names[key] = std::find(old.begin(), old.end(), plain) != old.end() ? second : plain;
    }
    return names;
}

// After the commit, back to the plain names where the new images went to "*.2.exr": each
// plain name is made a hard link to the new image (replacing the old one atomically),
// model.json is committed again naming them, and the "*.2.exr" names are removed. At every
// step model.json names a complete, consistent set. False (the ".2" names stay) without hard
// links.
bool relink_plain_names(const FingertipModel& m, const std::string& dir,
                        std::map<std::string, std::string>& names) {
    std::error_code ec;
    std::map<std::string, std::string> second;
    for (const char* key : kImageKeys)
        if (names[key] != std::string(key) + ".exr") second[key] = names[key];
    if (second.empty()) return false;
    for (const auto& [key, name] : second) {
        fs::path from = fs::path(dir) / name, to = fs::path(dir) / (key + ".exr");
        fs::path tmp = temporary_path_for(to.string());
        fs::create_hard_link(from, tmp, ec);
        if (!ec) fs::rename(tmp, to, ec);
        if (ec) {
            fs::remove(tmp, ec);
            return false;
        }
    }
    for (const char* key : kImageKeys) names[key] = std::string(key) + ".exr";
    try {
        write_text_file((fs::path(dir) / "model.json").string(),
                        model_json(m, names).dump(2) + "\n");
        for (const auto& [key, name] : second) fs::remove(fs::path(dir) / name, ec);
    } catch (const std::exception&) {
        // model.json still names the ".2" images, which are complete: nothing is lost.
    }
    return true;
}

// model.json "spline": the shared centres, then each component's column entries.
void read_splines(const ModelReader& R, const json& j, FingertipModel& m) {
    const json& sp = R.at(j, "spline", "");
    auto centres = R.numbers(sp, "centres_n", "spline");
    if (centres.empty()) throw InputError(R.path, "spline.centres_n: empty");
    for (size_t i = 1; i < centres.size(); ++i)
        if (!(centres[i] > centres[i - 1]))
            throw InputError(R.path, "spline centres_n must increase");
    PolyharmonicSpline unused;
    ColumnReader present{R, sp, "spline", 0, true};
    spline_component_fields(present, unused);
    for (int k = 0; k < kMaxComponents; ++k) {
        PolyharmonicSpline& p = m.splines[k];
        p.centres = centres;
        ColumnReader column{R, sp, "spline", size_t(k), false};
        spline_component_fields(column, p);
        if (p.weights.size() != centres.size())
            throw InputError(R.path, "spline weights of component " + std::to_string(k) +
                                         " do not match centres_n");
    }
}

// The folder's image `key`: a file name in the folder, with at least `channels` channels, at
// the model's resolution.
Image read_model_image(const ModelReader& R, const json& files, const std::string& dir,
                       const char* key, int channels, long long w, long long h) {
    std::string name = R.string(files, key, "files");
    if (name.empty() || fs::path(name).has_parent_path())
        throw InputError(R.path, std::string("files.") + key +
                                     ": expected a file name in the model folder, got '" + name +
                                     "'");
    std::string p = (fs::path(dir) / name).string();
    Image img = read_image(p, false);
    if (img.channels < channels)
        throw InputError(p, "has " + std::to_string(img.channels) + " channels, expected " +
                                std::to_string(channels));
    if (img.width != w || img.height != h)
        throw InputError(p, "is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                " but the model's resolution is " + std::to_string(w) + "x" +
                                std::to_string(h));
    return img;
}

}  // namespace

// The folder is replaced as a whole with model.json as the commit record: the images are
// written under names the current model.json does not use ("eigen.2.exr" when it uses
// "eigen.exr"), then model.json is replaced atomically, naming them, and only then are the
// previous images replaced. A failure at any file before the commit leaves the previous model
// byte-identical and loadable.
void save_model(const FingertipModel& m, const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error(dir + ": cannot create folder: " + ec.message());
    const std::vector<std::string> old = recorded_files(dir);
    std::map<std::string, std::string> names = new_image_names(old);
    std::vector<std::string> written;
    try {
        const Image* images[3] = {&m.eigen, &m.mask, &m.base};
        for (int i = 0; i < 3; ++i) {
            std::string path = (fs::path(dir) / names[kImageKeys[i]]).string();
            write_exr(path, *images[i]);
            written.push_back(path);
        }
        write_text_file((fs::path(dir) / "model.json").string(),
                        model_json(m, names).dump(2) + "\n");
    } catch (...) {
        for (const std::string& path : written) fs::remove(path, ec);
        throw;
    }
    if (relink_plain_names(m, dir, names)) return;
    // The previous images, unreferenced after the commit (only names this function writes are
    // removed).
    for (const char* key : kImageKeys)
        for (const std::string& name : {std::string(key) + ".exr", std::string(key) + ".2.exr"})
            if (name != names[key] && std::find(old.begin(), old.end(), name) != old.end())
                fs::remove(fs::path(dir) / name, ec);
}

static FingertipModel load_model_folder(const std::string& dir) {
    const std::string path = (fs::path(dir) / "model.json").string();
    if (!path_exists(path)) throw InputError(path, "no such file (is " + dir + " a model folder?)");
    FingertipModel m;
    json j = parse_json_text(read_text_file(path), path);
    const ModelReader R{path};
    if (!j.is_object()) throw InputError(path, "not a model file: expected a JSON object");
    if (j.value("format", json()).dump() != json(kModelFormat).dump())
        throw InputError(path,
                         std::string("not a model file: format must be \"") + kModelFormat + "\"");
    const long long version = R.integer(j, "version", "");
    if (version < kMinModelVersion || version > kModelVersion)
        throw InputError(path, "unsupported version " + j.at("version").dump() +
                                   " (this blanch reads " + std::to_string(kMinModelVersion) +
                                   " to " + std::to_string(kModelVersion) + ")");
    if (j.contains("log_base") && j["log_base"] != json("e"))
        throw InputError(path, "log_base must be \"e\" (natural log absorption)");
    FieldReader fields{R, j, ""};
    model_fields(fields, m);
    read_splines(R, j, m);
    if (version >= 2 && j.contains("contact_spline")) {
        ContactModel cm;
        fields.object("contact_spline", [&](FieldReader& c) { contact_fields(c, cm); });
        check_contact_model(R, cm);
        m.contact = std::move(cm);
    }
    const json& resolution = R.at(j, "resolution", "");
    long long w = R.integer(resolution, "width", "resolution"),
              h = R.integer(resolution, "height", "resolution");
    if (w < 1 || h < 1 || w > 65536 || h > 65536)
        throw InputError(path, "resolution: width and height must be 1..65536");
    const json& files = R.at(j, "files", "");
    m.eigen = read_model_image(R, files, dir, "eigen", kMaxComponents, w, h);
    m.mask = read_model_image(R, files, dir, "mask", 1, w, h);
    m.base = read_model_image(R, files, dir, "base", 3, w, h);
    return m;
}

FingertipModel load_model(const std::string& dir) {
    return reading_input(dir, [&] { return load_model_folder(dir); });
}

}  // namespace blanch::fitting

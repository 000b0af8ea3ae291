// Job-file parameter access with unknown-key detection.
#include "scenes/params.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/json_text.h"
#include "core/suggest.h"
#include "scenes/json_key_lines.h"

namespace blanch {

std::string short_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

int JsonSource::line_of(const std::string& path) const {
    std::string p = !path.empty() && path[0] == '.' ? path.substr(1) : path;
    JsonKeyLines lines = scan_json_key_lines(text);
    if (auto it = lines.line_of.find(p); it != lines.line_of.end()) return it->second;
    // Not a key path (e.g. an array element): fall back to the first key of that name.
    std::string key =
        p.substr(p.find_last_of('.') == std::string::npos ? 0 : p.find_last_of('.') + 1);
    size_t pos = text.find("\"" + key + "\"");
    if (pos == std::string::npos) return 0;
    return 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(pos), '\n'));
}

namespace {
std::string key_path(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
}
}  // namespace

nlohmann::json parse_json(const JsonSource& src) {
    nlohmann::json doc = parse_json_text(src.text, src.path);
    // nlohmann keeps the last of repeated keys; a job that says a thing twice is a mistake
    // (two "environment"s, two "spp"s), so it is refused where the repeat is.
    JsonKeyLines lines = scan_json_key_lines(src.text);
    if (!lines.duplicate.empty())
        throw InputError(src.path, lines.duplicate_line,
                         "'" + lines.duplicate + "' is given twice (line " +
                             std::to_string(lines.line_of.at(lines.duplicate)) + " and here)");
    return doc;
}

Params::Params(const nlohmann::json* obj, std::shared_ptr<const JsonSource> src, std::string where)
    : obj_(obj),
      src_(std::move(src)),
      where_(std::move(where)),
      used_(std::make_shared<std::set<std::string>>()),
      asked_(std::make_shared<std::set<std::string>>()) {
    if (!obj_->is_object())
        throw InputError(src_->path, src_->line_of(where_), where_ + ": expected a JSON object");
}

InputError Params::error(const std::string& key, const std::string& what) const {
    return InputError(src_->path, src_->line_of(key_path(where_, key)),
                      where_ + "." + key + ": " + what);
}

bool Params::has(const std::string& key) const {
    asked_->insert(key);
    return obj_->contains(key);
}

const nlohmann::json& Params::value(const std::string& key) const {
    used_->insert(key);
    return obj_->at(key);
}

const nlohmann::json& Params::raw(const std::string& key) const {
    if (!has(key)) throw error(key, "missing");
    return value(key);
}

float Params::get_float(const std::string& key, float def, float lo, float hi) const {
    if (!has(key)) return def;
    const auto& v = value(key);
    if (!v.is_number()) throw error(key, "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d) || d < lo || d > hi)
        throw error(key, "expected a number in [" + short_number(lo) + ", " + short_number(hi) +
                             "], got " + v.dump());
    return float(d);
}

int Params::get_int(const std::string& key, int def, int lo, int hi) const {
    if (!has(key)) return def;
    const auto& v = value(key);
    if (!v.is_number_integer()) throw error(key, "expected an integer, got " + v.dump());
    long long x = v.get<long long>();
    if (x < lo || x > hi)
        throw error(key, "expected an integer in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "], got " + v.dump());
    return int(x);
}

bool Params::get_bool(const std::string& key, bool def) const {
    if (!has(key)) return def;
    const auto& v = value(key);
    if (!v.is_boolean()) throw error(key, "expected true or false");
    return v.get<bool>();
}

std::string Params::get_string(const std::string& key, const std::string& def) const {
    if (!has(key)) return def;
    const auto& v = value(key);
    if (!v.is_string()) throw error(key, "expected a string");
    return v.get<std::string>();
}

Vec3 Params::get_vec3(const std::string& key, Vec3 def) const {
    if (!has(key)) return def;
    const auto& v = value(key);
    if (v.is_number()) {
        float s = v.get<float>();
        if (!std::isfinite(s)) throw error(key, "expected finite numbers");
        return Vec3(s);
    }
    if (!v.is_array() || v.size() != 3) throw error(key, "expected [x, y, z]");
    Vec3 r;
    for (int i = 0; i < 3; ++i) {
        if (!v[i].is_number()) throw error(key, "expected [x, y, z] of numbers");
        r[i] = v[i].get<float>();
        if (!std::isfinite(r[i])) throw error(key, "expected finite numbers");
    }
    return r;
}

Vec3 Params::get_vec3(const std::string& key, Vec3 def, float bound) const {
    Vec3 r = get_vec3(key, def);
    if (std::abs(r.x) > bound || std::abs(r.y) > bound || std::abs(r.z) > bound)
        throw error(key, "each number must be within +-" + short_number(bound));
    return r;
}

Vec2 Params::get_vec2(const std::string& key, Vec2 def) const {
    if (!has(key)) return def;
    const auto& v = value(key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        throw error(key, "expected [a, b] of numbers");
    Vec2 r{v[0].get<float>(), v[1].get<float>()};  // a double beyond float becomes inf
    if (!std::isfinite(r.x) || !std::isfinite(r.y)) throw error(key, "expected finite numbers");
    return r;
}

std::string Params::get_path(const std::string& key, const std::string& def) const {
    std::string p = get_string(key, def);
    if (p.empty()) return p;
    std::filesystem::path fp(p);
    if (fp.is_absolute() || src_->base_dir.empty()) return p;
    return (std::filesystem::path(src_->base_dir) / fp).lexically_normal().string();
}

Params Params::child(const std::string& key) const {
    if (!has(key)) throw error(key, "missing");
    const auto& v = value(key);
    if (!v.is_object()) throw error(key, "expected a JSON object");
    return Params(&v, src_, where_.empty() ? key : where_ + "." + key);
}

std::vector<Params> Params::array(const std::string& key) const {
    std::vector<Params> out;
    if (!has(key)) return out;
    const auto& v = value(key);
    if (!v.is_array()) throw error(key, "expected an array of objects");
    for (size_t i = 0; i < v.size(); ++i) {
        if (!v[i].is_object())
            throw error(key, "element " + std::to_string(i) + " is not a JSON object");
        out.emplace_back(&v[i], src_, where_ + "." + key + "[" + std::to_string(i) + "]");
    }
    return out;
}

std::vector<std::string> Params::keys() const {
    std::vector<std::string> k;
    for (auto it = obj_->begin(); it != obj_->end(); ++it) k.push_back(it.key());
    return k;
}

void Params::check_unused() const {
    for (auto it = obj_->begin(); it != obj_->end(); ++it)
        if (!used_->count(it.key()))
            throw InputError(
                src_->path, src_->line_of(key_path(where_, it.key())),
                "unknown key '" + it.key() + "' in " + (where_.empty() ? "the job" : where_) +
                    did_you_mean(it.key(),
                                 std::vector<std::string>(asked_->begin(), asked_->end())));
}

}  // namespace blanch

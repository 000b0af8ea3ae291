// Typed access to one JSON object of a job file, with defaults, range checks and the
// bookkeeping that makes unknown keys errors: every key read is marked used, and
// check_unused() reports the first key nobody read, with the file and its line.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/vec.h"

namespace blanch {

/// The job file a Params came from: its path and text (to find a key's line).
struct JsonSource {
    std::string path;  // as given by the user; "<built-in>" for built-in jobs
    std::string text;
    std::string base_dir;  // folder relative paths resolve against
    /// The line of the key at `path` ("render.spp", "lights[0].radiance"; a leading '.' is
    /// ignored), else of the first key named like its last part, else 0.
    int line_of(const std::string& path) const;
};

/// `x` in %g form, for messages ("1e+06", not "1000000.000000").
std::string short_number(double x);

/// Parses text as JSON, turning a syntax error or a number beyond double ("1e999") into an
/// InputError with the line.
nlohmann::json parse_json(const JsonSource& src);

class Params {
  public:
    Params(const nlohmann::json* obj, std::shared_ptr<const JsonSource> src, std::string where);

    bool has(const std::string& key) const;
    float get_float(const std::string& key, float def, float lo = -1e30f, float hi = 1e30f) const;
    int get_int(const std::string& key, int def, int lo = -2147483647, int hi = 2147483647) const;
    bool get_bool(const std::string& key, bool def) const;
    std::string get_string(const std::string& key, const std::string& def) const;
    Vec3 get_vec3(const std::string& key, Vec3 def) const;
    /// As above, each component within [-bound, bound] (positions: lengths stay finite).
    Vec3 get_vec3(const std::string& key, Vec3 def, float bound) const;
    Vec2 get_vec2(const std::string& key, Vec2 def) const;
    /// A path relative to the job file's folder (absolute paths are kept).
    std::string get_path(const std::string& key, const std::string& def) const;
    Params child(const std::string& key) const;  // object; error if missing or not an object
    std::vector<Params> array(const std::string& key) const;  // array of objects
    std::vector<std::string> keys() const;                    // all keys (marks none used)
    void mark_used(const std::string& key) const { used_->insert(key); }
    const nlohmann::json& raw(const std::string& key) const;

    /// Throws InputError for the first key not read: "unknown key 'k' in <where>", with the
    /// nearest key the reader asked for if it is a plausible typo ("did you mean 'spp'?").
    void check_unused() const;
    /// An InputError about `key`, at its line in the file.
    InputError error(const std::string& key, const std::string& what) const;
    const JsonSource& source() const { return *src_; }
    const std::string& where() const { return where_; }

  private:
    const nlohmann::json& value(const std::string& key) const;
    const nlohmann::json* obj_;
    std::shared_ptr<const JsonSource> src_;
    std::string where_;
    std::shared_ptr<std::set<std::string>> used_;
    // Every key the reader asked for, present or not: the candidates of "did you mean".
    std::shared_ptr<std::set<std::string>> asked_;
};

}  // namespace blanch

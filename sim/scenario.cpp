// Scenario JSON files; see scenario.h and docs/simulation.md for the format.
#include "sim/scenario.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/input_guard.h"
#include "core/json_text.h"
#include "scenes/fingers.h"

namespace blanch::sim {

namespace {

using nlohmann::json;

constexpr double kMaxGripN = 1000;      // a hand's grip is tens of newtons
constexpr double kMaxTimeS = 1e6;       // key times
constexpr double kMaxTimestepS = 0.01;  // MuJoCo's contacts diverge beyond ~10 ms

struct Reader {
    const std::string& path;

    void keys(const json& j, const std::string& where, const std::set<std::string>& allowed) const {
        if (!j.is_object())
            fail(where.empty() ? "the scenario must be a JSON object"
                               : "'" + where + "' must be an object");
        for (const auto& [k, v] : j.items())
            if (!allowed.count(k)) {
                std::string list;
                for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
                fail("unknown key '" + (where.empty() ? k : where + "." + k) + "' (known: " + list +
                     ")");
            }
    }
    [[noreturn]] void fail(const std::string& what) const { throw InputError(path, what); }
    double number(const json& j, const std::string& key) const {
        if (!j.is_number()) fail("'" + key + "' must be a number");
        double v = j.get<double>();
        if (!std::isfinite(v)) fail("'" + key + "' must be finite");
        return v;
    }
    double positive(const json& j, const std::string& key) const {
        double v = number(j, key);
        if (!(v > 0)) fail("'" + key + "' must be positive (got " + j.dump() + ")");
        return v;
    }
    // A number within a physical range [lo, hi] (the unit is in the key's name).
    double in_range(const json& j, const std::string& key, double lo, double hi) const {
        double v = number(j, key);
        if (!(v >= lo && v <= hi))
            fail("'" + key + "' must be in [" + short_number(lo) + ", " + short_number(hi) +
                 "] (got " + j.dump() + ")");
        return v;
    }
    static std::string short_number(double x) {
        char b[32];
        std::snprintf(b, sizeof b, "%g", x);
        return b;
    }
    std::vector<double> numbers(const json& j, const std::string& key, size_t n) const {
        if (!j.is_array() || j.size() != n)
            fail("'" + key + "' must be an array of " + std::to_string(n) + " numbers");
        std::vector<double> v;
        for (size_t i = 0; i < n; ++i)
            v.push_back(number(j[i], key + "[" + std::to_string(i) + "]"));
        return v;
    }
    Vec3 vec3(const json& j, const std::string& key, double bound) const {
        auto v = numbers(j, key, 3);
        for (double x : v)
            if (std::abs(x) > bound)
                fail("'" + key + "' entries must be within +-" + short_number(bound));
        return Vec3(float(v[0]), float(v[1]), float(v[2]));
    }
};

// The scenario's "object": its shape, size, mass, friction and pose.
void parse_object(const Reader& r, const json& o, ObjectSpec& ob) {
    r.keys(o, "object", {"type", "size_m", "mass_kg", "friction", "offset_m", "rotation_xyzw"});
    if (o.contains("type")) {
        if (!o["type"].is_string()) r.fail("'object.type' must be a string");
        static constexpr EnumName<ObjectSpec::Type> kTypes[] = {
            {"box", ObjectSpec::Type::Box}, {"cylinder", ObjectSpec::Type::Cylinder}};
        std::string t = o["type"];
        auto type = enum_value(kTypes, t);
        if (!type)
            r.fail("unknown object type '" + t + "' at 'object.type' (expected " +
                   enum_names(kTypes) + ")");
        ob.type = *type;
        if (ob.type == ObjectSpec::Type::Cylinder) ob.size_m = {0.04, 0.06};
    }
    if (o.contains("size_m")) {
        ob.size_m =
            r.numbers(o["size_m"], "object.size_m", ob.type == ObjectSpec::Type::Box ? 3 : 2);
        for (double v : ob.size_m)
            if (!(v > 0 && v <= 1)) r.fail("'object.size_m' entries must be in (0, 1] m");
    }
    if (o.contains("mass_kg")) {
        ob.mass_kg = r.positive(o["mass_kg"], "object.mass_kg");
        if (ob.mass_kg > 100) r.fail("'object.mass_kg' must be at most 100 kg");
    }
    if (o.contains("friction")) {
        ob.friction = r.positive(o["friction"], "object.friction");
        if (ob.friction > 100) r.fail("'object.friction' must be at most 100");
    }
    if (o.contains("offset_m")) ob.offset_m = r.vec3(o["offset_m"], "object.offset_m", 1.0);
    if (o.contains("rotation_xyzw")) {
        auto q = r.numbers(o["rotation_xyzw"], "object.rotation_xyzw", 4);
        double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        // 1e200 squares to inf: a quaternion is a rotation only near unit length.
        if (!(n > 0.5 && n < 2.0))
            r.fail("'object.rotation_xyzw' must be a unit quaternion [x, y, z, w] (length " +
                   Reader::short_number(n) + ")");
        for (int i = 0; i < 4; ++i) ob.rotation_xyzw[i] = q[i] / n;
    }
}

// "grip": a constant in newtons or [time_s, grip_n] pairs with increasing times.
std::vector<std::pair<double, double>> parse_grip(const Reader& r, const json& g) {
    std::vector<std::pair<double, double>> grip;
    if (g.is_number()) {
        grip.push_back({0.0, r.in_range(g, "grip", 0, kMaxGripN)});
    } else {
        if (!g.is_array() || g.empty())
            r.fail("'grip' must be a number or an array of [time_s, grip_n] pairs");
        for (size_t i = 0; i < g.size(); ++i) {
            auto p = r.numbers(g[i], "grip[" + std::to_string(i) + "]", 2);
            if (p[1] < 0 || p[1] > kMaxGripN)
                r.fail("'grip[" + std::to_string(i) + "]' grip must be in [0, " +
                       Reader::short_number(kMaxGripN) + "] N");
            if (p[0] < 0 || p[0] > kMaxTimeS)
                r.fail("'grip[" + std::to_string(i) + "]' time must be in [0, " +
                       Reader::short_number(kMaxTimeS) + "] s");
            if (!grip.empty() && !(p[0] > grip.back().first))
                r.fail("'grip' times must increase (at grip[" + std::to_string(i) + "])");
            grip.push_back({p[0], p[1]});
        }
    }
    if (grip.front().second < 0) r.fail("'grip' must be >= 0");
    return grip;
}

// "shares": each named finger's share of the grip; fingers not named carry none.
void parse_shares(const Reader& r, const json& sh, Scenario& s) {
    if (!sh.is_object()) r.fail("'shares' must be an object {finger: share of the grip}");
    s.shares = {0, 0, 0, 0, 0};
    for (auto it = sh.begin(); it != sh.end(); ++it) {
        int f = finger_index(it.key());
        if (f < 0)
            r.fail("unknown finger '" + it.key() + "' in 'shares' (expected " + finger_name_list() +
                   ")");
        s.shares[size_t(f)] = r.in_range(it.value(), "shares." + it.key(), 0, 10);
    }
}

// "spring": the pull on the object, its window in time and its attachment.
SpringSpec parse_spring(const Reader& r, const json& sp) {
    r.keys(
        sp, "spring",
        {"start_s", "end_s", "stiffness_n_per_m", "damping_ns_per_m", "attach_local_m", "pull_m"});
    SpringSpec spec;
    if (sp.contains("start_s"))
        spec.start_s = r.in_range(sp["start_s"], "spring.start_s", 0, kMaxTimeS);
    if (sp.contains("end_s")) spec.end_s = r.in_range(sp["end_s"], "spring.end_s", 0, kMaxTimeS);
    if (spec.end_s < spec.start_s) r.fail("'spring.end_s' must not be before 'spring.start_s'");
    if (sp.contains("stiffness_n_per_m"))
        spec.stiffness_n_per_m =
            r.in_range(sp["stiffness_n_per_m"], "spring.stiffness_n_per_m", -1, 1e7);
    if (sp.contains("damping_ns_per_m"))
        spec.damping_ns_per_m =
            r.in_range(sp["damping_ns_per_m"], "spring.damping_ns_per_m", -1, 1e6);
    if (spec.stiffness_n_per_m < 0 || spec.damping_ns_per_m < 0)
        r.fail("'spring' stiffness and damping must be >= 0");
    if (sp.contains("attach_local_m"))
        spec.attach_local_m = r.vec3(sp["attach_local_m"], "spring.attach_local_m", 1.0);
    if (sp.contains("pull_m")) spec.pull_m = r.vec3(sp["pull_m"], "spring.pull_m", 10.0);
    return spec;
}

// The simulation's clock and world: duration, output rate, time step, gravity, jitter, seed.
void parse_timing(const Reader& r, const json& j, Scenario& s) {
    // Durations and rates are bounded again by the step count when the simulation is
    // scheduled (simulation_schedule, --max-steps); the time step by what MuJoCo's contacts
    // can integrate.
    if (j.contains("duration_s")) s.duration_s = r.positive(j["duration_s"], "duration_s");
    if (j.contains("rate_hz")) s.rate_hz = r.positive(j["rate_hz"], "rate_hz");
    if (j.contains("timestep_s")) {
        s.timestep_s = r.positive(j["timestep_s"], "timestep_s");
        if (s.timestep_s > kMaxTimestepS)
            r.fail("'timestep_s' must be at most " + Reader::short_number(kMaxTimestepS) +
                   " s (contacts need small steps; got " + j["timestep_s"].dump() + ")");
    }
    if (j.contains("gravity_m_s2"))
        s.gravity_m_s2 = r.in_range(j["gravity_m_s2"], "gravity_m_s2", -1000, 1000);
    if (j.contains("jitter_m")) {
        s.jitter_m = r.in_range(j["jitter_m"], "jitter_m", 0, 0.01);
    }
    if (j.contains("seed")) {
        if (!j["seed"].is_number_integer() || j["seed"].get<long long>() < 0)
            r.fail("'seed' must be a non-negative integer");
        s.seed = unsigned(j["seed"].get<long long>());
    }
}

}  // namespace

double Scenario::grip_at(double t) const {
    if (grip.empty()) return 0;
    if (t <= grip.front().first) return grip.front().second;
    for (size_t i = 1; i < grip.size(); ++i)
        if (t < grip[i].first) {
            double u = (t - grip[i - 1].first) / (grip[i].first - grip[i - 1].first);
            return grip[i - 1].second + u * (grip[i].second - grip[i - 1].second);
        }
    return grip.back().second;
}

Scenario parse_scenario(const std::string& text, const std::string& path) {
    Reader r{path};
    json j = parse_json_text(text, path);
    Scenario s;
    s.path = path;
    r.keys(j, "",
           {"object", "grip", "spring", "duration_s", "rate_hz", "timestep_s", "gravity_m_s2",
            "seed", "jitter_m", "description", "shares", "force_tracking", "thumb_target",
            "tracking_until_s"});
    if (j.contains("description") && !j["description"].is_string())
        r.fail("'description' must be a string");
    if (j.contains("object")) parse_object(r, j["object"], s.object);
    if (j.contains("grip")) s.grip = parse_grip(r, j["grip"]);
    if (j.contains("shares")) parse_shares(r, j["shares"], s);
    if (j.contains("force_tracking")) {
        if (!j["force_tracking"].is_boolean()) r.fail("'force_tracking' must be true or false");
        s.force_tracking = j["force_tracking"].get<bool>();
    }
    if (j.contains("tracking_until_s")) {
        if (!s.force_tracking)
            r.fail("'tracking_until_s' needs \"force_tracking\": true (it ends the tracking)");
        s.tracking_until_s = r.in_range(j["tracking_until_s"], "tracking_until_s", 0, kMaxTimeS);
    }
    if (j.contains("thumb_target")) {
        static constexpr EnumName<ThumbTarget> kTargets[] = {{"share", ThumbTarget::Share},
                                                             {"balance", ThumbTarget::Balance}};
        const json& t = j["thumb_target"];
        auto target = t.is_string() ? enum_value(kTargets, t.get<std::string>()) : std::nullopt;
        if (!target) r.fail("'thumb_target' must be " + enum_names(kTargets, true));
        s.thumb_target = *target;
    }
    if (j.contains("spring")) s.spring = parse_spring(r, j["spring"]);
    parse_timing(r, j, s);
    return s;
}

static Scenario load_scenario_file(const std::string& path) {
    return parse_scenario(read_text_file(path), path);
}

Scenario load_scenario(const std::string& path) {
    return reading_input(path, [&] { return load_scenario_file(path); });
}

}  // namespace blanch::sim

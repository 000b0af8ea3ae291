// Force trace readers (CSV and JSON Lines) and their validation; see force_trace.h.
#include "scenes/force_trace.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/input_guard.h"
#include "core/json_text.h"
#include "scenes/contact_json.h"

namespace blanch {

namespace {

std::string finger_list() {
    std::string s;
    for (const char* f : kFingerNames) s += (s.empty() ? "" : ", ") + std::string(f);
    return s;
}

constexpr double kMaxForceN = 1e4;

class Checker {
  public:
    Checker(std::string path, const std::vector<std::string>& joints)
        : path_(std::move(path)), joints_(joints.begin(), joints.end()) {}

    const std::string& path() const { return path_; }
    InputError error(int line, const std::string& what) const {
        return InputError(path_, line, what);
    }
    double finite(double v, int line, const std::string& what) const {
        if (!std::isfinite(v)) throw error(line, what + " is not a finite number");
        return v;
    }
    double force(double v, int line, const std::string& finger) const {
        finite(v, line, "force on " + finger);
        if (v < 0) throw error(line, "force on " + finger + " is negative (" + fmt(v) + " N)");
        if (v > kMaxForceN)
            throw error(line, "force on " + finger + " is " + fmt(v) + " N, more than the " +
                                  fmt(kMaxForceN) + " N a fingertip can press");
        return v;
    }
    int finger(const std::string& name, int line) const {
        int i = finger_index(name);
        if (i < 0)
            throw error(line,
                        "unknown finger '" + name + "' (expected " + finger_name_list() + ")");
        return i;
    }
    void joint(const std::string& name, int line) const {
        if (joints_.count(name)) return;
        std::string hint = joints_.empty() ? "the hand has no joints"
                                           : "e.g. " + *joints_.begin() + "; see blanch info";
        throw error(line, "unknown joint '" + name + "' (" + hint + ")");
    }
    Quat quaternion(double x, double y, double z, double w, int line,
                    const std::string& joint) const {
        for (double v : {x, y, z, w}) finite(v, line, "rotation of " + joint);
        double n = std::sqrt(x * x + y * y + z * z + w * w);
        if (n < 1e-12) throw error(line, "rotation of " + joint + " is the zero quaternion");
        if (std::abs(n - 1) > 0.1)
            throw error(line, "rotation of " + joint + " is not a unit quaternion (length " +
                                  fmt(n) + "); expected [x, y, z, w]");
        return Quat(float(x / n), float(y / n), float(z / n), float(w / n));
    }
    static std::string fmt(double v) {
        std::ostringstream s;
        s << v;
        return s.str();
    }

  private:
    std::string path_;
    std::set<std::string> joints_;
};

/// Every finger's contact force equals its record force; `given` marks the fingers whose force
/// the record named (their kContactForce bit).
void sync_contact_forces(TraceRecord& r, const std::array<bool, kFingers>& given) {
    for (size_t i = 0; i < r.contacts.size(); ++i) {
        r.contacts[i].force_n = r.forces_n[i];
        if (given[i]) r.contacts[i].fields |= kContactForce;
    }
}

std::vector<TraceRecord> parse_csv(const std::vector<TextLine>& lines, const Checker& check) {
    std::vector<TraceRecord> out;
    size_t i = 0;
    while (i < lines.size() && csv_skipped(lines[i].text)) ++i;
    if (i == lines.size()) return out;
    const int header_line = lines[i].number;
    std::vector<std::string> columns = split_csv_fields(lines[i].text);
    int time_col = -1;
    std::vector<int> finger_of(columns.size(), -1);
    std::set<std::string> seen;
    for (size_t c = 0; c < columns.size(); ++c) {
        const std::string& name = columns[c];
        if (!seen.insert(name).second)
            throw check.error(header_line, "column '" + name + "' appears twice");
        if (name == "time_s") {
            time_col = int(c);
            continue;
        }
        if (finger_index(name) < 0)
            throw check.error(header_line,
                              "unknown column '" + name +
                                  "' (expected time_s and finger columns: " + finger_list() + ")");
        finger_of[c] = finger_index(name);
    }
    if (time_col < 0)
        throw check.error(header_line, "missing time column 'time_s' in the header (time_s," +
                                           finger_list() + ")");
    for (++i; i < lines.size(); ++i) {
        if (csv_skipped(lines[i].text)) continue;
        const int ln = lines[i].number;
        std::vector<std::string> fields = split_csv_fields(lines[i].text);
        if (fields.size() != columns.size())
            throw check.error(ln, "expected " + std::to_string(columns.size()) +
                                      " comma-separated values (as the header), got " +
                                      std::to_string(fields.size()));
        TraceRecord r;
        r.line = ln;
        for (size_t c = 0; c < fields.size(); ++c) {
            double v = 0;
            if (!parse_whole_number(fields[c], &v))
                throw check.error(ln,
                                  "column " + columns[c] + ": '" + fields[c] + "' is not a number");
            if (int(c) == time_col)
                r.time_s = check.finite(v, ln, "time_s");
            else
                r.forces_n[size_t(finger_of[c])] = check.force(v, ln, columns[c]);
        }
        std::array<bool, kFingers> given{};
        for (int f : finger_of)
            if (f >= 0) given[size_t(f)] = true;
        sync_contact_forces(r, given);
        out.push_back(r);
    }
    return out;
}

double json_number(const nlohmann::json& v, int line, const std::string& what,
                   const Checker& check) {
    if (!v.is_number()) throw check.error(line, what + " must be a number");
    return check.finite(v.get<double>(), line, what);
}

/// The record's "contact" object: per finger its contact state. A finger's force given here
/// and in "forces" too is an error (`forces_given` says which fingers "forces" named).
void parse_contact_record(const nlohmann::json& contact, int ln, const Checker& check,
                          const std::array<bool, kFingers>& forces_given, TraceRecord& r) {
    if (!contact.is_object())
        throw check.error(ln,
                          "\"contact\" must be an object {finger: {\"force_n\": N, "
                          "\"cop_mm\": [x, y], \"spread_mm\": s, \"dip_deg\": d}}");
    for (auto it = contact.begin(); it != contact.end(); ++it) {
        size_t i = size_t(check.finger(it.key(), ln));
        ContactState c =
            parse_contact_json(it.value(), it.key(), kMaxForceN,
                               [&](const std::string& what) { return check.error(ln, what); });
        if (c.has(kContactForce)) {
            if (forces_given[i])
                throw check.error(
                    ln, "force on " + it.key() + " given twice (in \"forces\" and in \"contact\")");
            r.forces_n[i] = c.force_n;
        }
        r.contacts[i] = c;
    }
}

constexpr double kMaxObjectMm = 1000, kMaxObjectPositionM = 1e3;

/// A size of the held object in millimetres: a number in (0, 1000].
float object_size_mm(const nlohmann::json& o, const char* key, int ln, const Checker& check) {
    if (!o.contains(key)) throw check.error(ln, std::string("\"object\" needs \"") + key + "\"");
    double v = json_number(o[key], ln, std::string("object ") + key, check);
    if (!(v > 0 && v <= kMaxObjectMm))
        throw check.error(
            ln, std::string("object ") + key + " must be in (0, 1000] mm, got " + Checker::fmt(v));
    return float(v);
}

/// The header record {"object": {"shape": ..., sizes}} (the held object of a simulated grasp).
ObjectShape parse_object_header(const nlohmann::json& j, int ln, const Checker& check) {
    for (auto it = j.begin(); it != j.end(); ++it)
        if (it.key() != "object")
            throw check.error(ln, "unknown key '" + it.key() +
                                      "' in the header record (expected only \"object\")");
    const nlohmann::json& o = j["object"];
    if (!o.is_object() || !o.contains("shape") || !o["shape"].is_string())
        throw check.error(ln,
                          "\"object\" must be {\"shape\": \"box\" | \"cylinder\" | "
                          "\"sphere\", sizes in mm}");
    ObjectShape s;
    const std::string shape = o["shape"];
    std::set<std::string> keys;
    if (shape == "box") {
        s.type = ObjectShape::Type::Box;
        keys = {"shape", "size_mm"};
        if (!o.contains("size_mm") || !o["size_mm"].is_array() || o["size_mm"].size() != 3)
            throw check.error(ln, "a box object needs \"size_mm\": [x, y, z] (full edges)");
        for (int k = 0; k < 3; ++k) {
            double v = json_number(o["size_mm"][size_t(k)], ln, "object size_mm", check);
            if (!(v > 0 && v <= kMaxObjectMm))
                throw check.error(ln,
                                  "object size_mm must be in (0, 1000] mm, got " + Checker::fmt(v));
            s.size_mm[k] = float(v);
        }
    } else if (shape == "cylinder") {
        s.type = ObjectShape::Type::Cylinder;
        keys = {"shape", "radius_mm", "height_mm"};
        s.radius_mm = object_size_mm(o, "radius_mm", ln, check);
        s.height_mm = object_size_mm(o, "height_mm", ln, check);
    } else if (shape == "sphere") {
        s.type = ObjectShape::Type::Sphere;
        keys = {"shape", "radius_mm"};
        s.radius_mm = object_size_mm(o, "radius_mm", ln, check);
    } else {
        throw check.error(ln, "unknown object shape '" + shape + "' (expected " +
                                  enum_names(kObjectShapes) + ")");
    }
    for (auto it = o.begin(); it != o.end(); ++it)
        if (!keys.count(it.key()))
            throw check.error(ln, "unknown key '" + it.key() + "' in the " + shape + " object");
    return s;
}

/// A record's "object_pose": {"position_m": [x, y, z], "rotation": [x, y, z, w]}.
ObjectPose parse_object_pose(const nlohmann::json& p, int ln, const Checker& check) {
    const char* form =
        "\"object_pose\" must be {\"position_m\": [x, y, z], \"rotation\": "
        "[x, y, z, w]}";
    if (!p.is_object() || !p.contains("position_m") || !p.contains("rotation"))
        throw check.error(ln, form);
    for (auto it = p.begin(); it != p.end(); ++it)
        if (it.key() != "position_m" && it.key() != "rotation")
            throw check.error(ln, "unknown key '" + it.key() + "' in \"object_pose\"");
    const auto &pos = p["position_m"], &rot = p["rotation"];
    if (!pos.is_array() || pos.size() != 3 || !rot.is_array() || rot.size() != 4)
        throw check.error(ln, form);
    ObjectPose out;
    for (int k = 0; k < 3; ++k) {
        double v = json_number(pos[size_t(k)], ln, "object position", check);
        if (std::abs(v) > kMaxObjectPositionM)
            throw check.error(ln, "object position " + Checker::fmt(v) + " m is beyond +-1000 m");
        out.position_m[k] = float(v);
    }
    double c[4];
    for (size_t k = 0; k < 4; ++k) c[k] = json_number(rot[k], ln, "object rotation", check);
    out.rotation = check.quaternion(c[0], c[1], c[2], c[3], ln, "the object");
    return out;
}

/// A record's {finger: newtons} object ("forces" or "targets"), each finger named once.
FingerForces parse_finger_forces(const nlohmann::json& f, const std::string& key, int ln,
                                 const Checker& check, std::array<bool, kFingers>* given) {
    if (!f.is_object())
        throw check.error(ln, "\"" + key + "\" must be an object {finger: newtons}");
    FingerForces out{};
    for (auto it = f.begin(); it != f.end(); ++it) {
        int i = check.finger(it.key(), ln);
        const std::string what = key == "forces" ? "force on " + it.key() : "target of " + it.key();
        double v = json_number(it.value(), ln, what, check);
        out[size_t(i)] = check.force(v, ln, key == "forces" ? it.key() : it.key() + " (target)");
        if (given) (*given)[size_t(i)] = true;
    }
    return out;
}

std::vector<TraceRecord> parse_json_lines(const std::vector<TextLine>& lines, const Checker& check,
                                          std::optional<ObjectShape>* object) {
    std::vector<TraceRecord> out;
    bool first = true;
    for (const TextLine& l : lines) {
        if (trim_blanks(l.text).empty()) continue;
        const int ln = l.number;
        nlohmann::json j = parse_json_text(l.text, check.path(), ln);
        if (!j.is_object())
            throw check.error(ln, "expected a JSON object {\"t\": s, \"forces\": {...}}");
        if (j.contains("object") && !j.contains("t")) {  // the header record
            if (!first)
                throw check.error(ln, "the \"object\" header record must be the first line");
            *object = parse_object_header(j, ln, check);
            first = false;
            continue;
        }
        first = false;
        TraceRecord r;
        r.line = ln;
        if (!j.contains("t")) throw check.error(ln, "missing time \"t\" (seconds)");
        for (auto it = j.begin(); it != j.end(); ++it)
            if (it.key() != "t" && it.key() != "forces" && it.key() != "joints" &&
                it.key() != "contact" && it.key() != "object_pose" && it.key() != "targets")
                throw check.error(ln, "unknown key '" + it.key() +
                                          "' (expected t, forces, contact, joints, object_pose, "
                                          "targets)");
        r.time_s = json_number(j["t"], ln, "time \"t\"", check);
        std::array<bool, kFingers> forces_given{};
        if (j.contains("forces"))
            r.forces_n = parse_finger_forces(j["forces"], "forces", ln, check, &forces_given);
        if (j.contains("targets"))
            r.targets_n = parse_finger_forces(j["targets"], "targets", ln, check, nullptr);
        if (j.contains("contact")) parse_contact_record(j["contact"], ln, check, forces_given, r);
        for (size_t i = 0; i < r.contacts.size(); ++i)
            if (r.contacts[i].has(kContactForce)) forces_given[i] = true;
        sync_contact_forces(r, forces_given);
        if (j.contains("joints")) {
            const auto& js = j["joints"];
            if (!js.is_object())
                throw check.error(ln, "\"joints\" must be an object {joint: [x, y, z, w]}");
            Pose pose;
            for (auto it = js.begin(); it != js.end(); ++it) {
                check.joint(it.key(), ln);
                const auto& q = it.value();
                if (!q.is_array() || q.size() != 4)
                    throw check.error(
                        ln, "rotation of " + it.key() + " must be a quaternion [x, y, z, w]");
                double c[4];
                for (size_t k = 0; k < 4; ++k)
                    c[k] = json_number(q[k], ln, "rotation of " + it.key(), check);
                pose[it.key()] = check.quaternion(c[0], c[1], c[2], c[3], ln, it.key());
            }
            r.pose = std::move(pose);
        }
        if (j.contains("object_pose"))
            r.object_pose = parse_object_pose(j["object_pose"], ln, check);
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace

std::optional<TraceFormat> trace_format_of_extension(const std::string& path) {
    std::string p = path;
    std::transform(p.begin(), p.end(), p.begin(), [](unsigned char c) { return std::tolower(c); });
    auto ends_with = [&](const std::string& e) {
        return p.size() >= e.size() && p.compare(p.size() - e.size(), e.size(), e) == 0;
    };
    if (ends_with(".csv")) return TraceFormat::Csv;
    if (ends_with(".jsonl") || ends_with(".ndjson") || ends_with(".json"))
        return TraceFormat::JsonLines;
    return std::nullopt;
}

TraceFormat detect_trace_format(const std::string& path, const std::string& text) {
    size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    size_t p = text.find_first_not_of(" \t\r\n", start);
    const TraceFormat content =
        p != std::string::npos && text[p] == '{' ? TraceFormat::JsonLines : TraceFormat::Csv;
    const std::optional<TraceFormat> named = trace_format_of_extension(path);
    if (named && *named != content) {
        const int line = p == std::string::npos
                             ? 0
                             : 1 + int(std::count(text.begin(), text.begin() + long(p), '\n'));
        throw InputError(path, line,
                         content == TraceFormat::JsonLines
                             ? "the content is JSON Lines (a line starts with '{') but the "
                               "extension says CSV: rename the file to .jsonl"
                             : "the content is CSV (no line starts with '{') but the extension "
                               "says JSON Lines: rename the file to .csv");
    }
    return content;
}

ForceTrace parse_trace(const std::string& text, const std::string& path,
                       const std::vector<std::string>& known_joints) {
    Checker check(path, known_joints);
    std::vector<TextLine> lines = text_lines(text);
    ForceTrace trace;
    trace.path = path;
    trace.records = detect_trace_format(path, text) == TraceFormat::Csv
                        ? parse_csv(lines, check)
                        : parse_json_lines(lines, check, &trace.object);
    if (trace.records.empty()) throw InputError(path, "the trace has no records");
    for (size_t i = 1; i < trace.records.size(); ++i) {
        const TraceRecord &a = trace.records[i - 1], &b = trace.records[i];
        if (!(b.time_s > a.time_s))
            throw check.error(b.line, "time " + Checker::fmt(b.time_s) +
                                          " s is not after the previous record's " +
                                          Checker::fmt(a.time_s) + " s (line " +
                                          std::to_string(a.line) +
                                          "); times must increase strictly");
    }
    return trace;
}

static ForceTrace read_trace_file(const std::string& path,
                                  const std::vector<std::string>& known_joints) {
    return parse_trace(read_text_file(path), path, known_joints);
}

ForceTrace read_trace(const std::string& path, const std::vector<std::string>& known_joints) {
    return reading_input(path, [&] { return read_trace_file(path, known_joints); });
}

}  // namespace blanch

// Force trace writers (JSON Lines and CSV); see log_writer.h.
#include "sim/log_writer.h"

#include <cstdio>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scenes/force_trace.h"

namespace blanch::sim {

namespace {

std::string num(double v, const char* f) {
    char b[40];
    std::snprintf(b, sizeof b, f, v == 0 ? 0.0 : v);  // no "-0"
    return b;
}

}  // namespace

std::string trace_line(const SimSample& s) {
    std::string l = "{\"t\": " + num(s.t_s, "%.6g") + ", \"forces\": {";
    for (size_t f = 0; f < kFingerNames.size(); ++f)
        l += std::string(f ? ", " : "") + "\"" + kFingerNames[f] +
             "\": " + num(s.forces_n[f], "%.6f");
    l += "}, \"targets\": {";
    for (size_t f = 0; f < kFingerNames.size(); ++f)
        l += std::string(f ? ", " : "") + "\"" + kFingerNames[f] +
             "\": " + num(s.targets_n[f], "%.6f");
    l += "}, \"contact\": {";
    for (size_t f = 0; f < kFingerNames.size(); ++f) {
        // The force is in "forces" (a finger's force given twice is an error): here where and
        // how it presses, and the DIP angle.
        const ContactState& c = s.contact[f];
        l += std::string(f ? ", " : "") + "\"" + kFingerNames[f] + "\": {";
        if (c.has(kContactCop))
            l += "\"cop_mm\": [" + num(c.cop_mm[0], "%.3f") + ", " + num(c.cop_mm[1], "%.3f") +
                 "], ";
        if (c.has(kContactSpread)) l += "\"spread_mm\": " + num(c.spread_mm, "%.3f") + ", ";
        l += "\"dip_deg\": " + num(c.dip_deg, "%.3f") + "}";
    }
    l += "}, \"joints\": {";
    bool first = true;
    for (const auto& [name, q] : s.pose) {
        l += std::string(first ? "" : ", ") + "\"" + name + "\": [" + num(q.x, "%.7f") + ", " +
             num(q.y, "%.7f") + ", " + num(q.z, "%.7f") + ", " + num(q.w, "%.7f") + "]";
        first = false;
    }
    l += "}, \"object_pose\": {\"position_m\": [" + num(s.object_m.x, "%.7f") + ", " +
         num(s.object_m.y, "%.7f") + ", " + num(s.object_m.z, "%.7f") + "], \"rotation\": [";
    const Quat& q = s.object_rotation;
    l += num(q.x, "%.7f") + ", " + num(q.y, "%.7f") + ", " + num(q.z, "%.7f") + ", " +
         num(q.w, "%.7f") + "]}";
    return l + "}";
}

std::string object_header_line(const ObjectShape& o) {
    std::string l = "{\"object\": {\"shape\": \"" + std::string(shape_name(o.type)) + "\"";
    if (o.type == ObjectShape::Type::Box)
        l += ", \"size_mm\": [" + num(o.size_mm.x, "%.4g") + ", " + num(o.size_mm.y, "%.4g") +
             ", " + num(o.size_mm.z, "%.4g") + "]";
    else
        l += ", \"radius_mm\": " + num(o.radius_mm, "%.4g");
    if (o.type == ObjectShape::Type::Cylinder) l += ", \"height_mm\": " + num(o.height_mm, "%.4g");
    return l + "}}";
}

std::string trace_text(const SimResult& r) {
    std::string t = object_header_line(r.object) + "\n";
    for (const SimSample& s : r.samples) t += trace_line(s) + "\n";
    return t;
}

std::string trace_csv_text(const SimResult& r) {
    std::string t =
        "# blanch simulate: forces only; the JSON Lines form (.jsonl) also has the pose, the "
        "contact state and the held object\ntime_s";
    for (const char* f : kFingerNames) t += std::string(",") + f;
    t += "\n";
    for (const SimSample& s : r.samples) {
        t += num(s.t_s, "%.6g");
        for (double f : s.forces_n) t += "," + num(f, "%.6f");
        t += "\n";
    }
    return t;
}

void write_trace(const std::string& path, const SimResult& r) {
    const std::optional<TraceFormat> format = trace_format_of_extension(path);
    if (!format)
        throw InputError(path,
                         "the extension names no trace format: use .jsonl (JSON Lines, "
                         "with poses and contacts) or .csv (forces only)");
    write_text_file(path, *format == TraceFormat::Csv ? trace_csv_text(r) : trace_text(r));
}

}  // namespace blanch::sim

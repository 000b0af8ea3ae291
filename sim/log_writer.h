// The simulation log in the force-trace formats of scenes/force_trace.h, chosen by the file's
// extension: CSV (.csv: time_s and the five forces, nothing else) or JSON Lines (.jsonl; the
// JSON Lines form (DESIGN.md "Contracts"; read by
// scenes/force_trace.h): one record per line, {"t": s, "forces": {finger: N}, "contact":
// {finger: {"cop_mm": [x, y], "spread_mm": s, "dip_deg": d}} (CoP and spread only while the
// phalanx presses; sim/contact_probe.h), "joints":
// {webxr-joint-name: [x, y, z, w]}, "object_pose": {"position_m": [x, y, z], "rotation":
// [x, y, z, w]}}, after a header line {"object": {"shape": ..., sizes in mm}} that names the
// held object (docs/traces.md). Fixed number formatting, joints in name order, so the
// same run gives the same bytes. Written atomically.
#pragma once
#include <string>

#include "sim/simulate.h"

namespace blanch::sim {

/// One record's line (without the newline).
std::string trace_line(const SimSample& s);
/// The header line naming the held object (without the newline).
std::string object_header_line(const ObjectShape& object);
/// The header, then all records, newline-terminated.
std::string trace_text(const SimResult& r);
/// The CSV form: a comment saying what it leaves out, the header
/// `time_s,thumb,index,middle,ring,pinky`, then one row of forces per record.
std::string trace_csv_text(const SimResult& r);
/// Writes the form `path`'s extension names (trace_format_of_extension); InputError for an
/// extension that names none.
void write_trace(const std::string& path, const SimResult& r);

}  // namespace blanch::sim

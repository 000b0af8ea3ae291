// A recorded force trace from a grasping simulation (DESIGN.md, "Contracts: force traces"):
// per record a time, the contact force on each finger in newtons, and optionally a pose of
// the hand (WebXR joint name -> local rotation quaternion). Two formats, read by one reader,
// told apart by content (an extension that names the other format is an error):
//   CSV:        header `time_s,thumb,index,middle,ring,pinky` (any subset and order of the
//               finger columns; a missing finger column means 0 N), one record per row;
//   JSON Lines: one object per line, {"t": s, "forces": {finger: N},
//               "joints": {webxr-joint-name: [x, y, z, w]}}, "forces" and "joints" optional;
//               "contact": {finger: {"force_n": N, "cop_mm": [x, y], "spread_mm": s,
//               "dip_deg": d}} gives a finger's contact state (scenes/contact_json.h) beside
//               or instead of "forces" (a finger's force given by both is an error).
//               a simulated grasp adds a header line {"object": {"shape": "box", "size_mm":
//               [x, y, z]}} (or cylinder radius_mm/height_mm, sphere radius_mm) before the
//               first record, and per record "object_pose": {"position_m": [x, y, z],
//               "rotation": [x, y, z, w]} (scenes/held_object.h, docs/traces.md).
// A UTF-8 byte order mark and CRLF line ends are accepted; blank lines (and CSV lines starting
// with '#') are skipped. Every problem is an InputError naming the file and the line.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "domain/contact_state.h"
#include "geometry/skinning.h"
#include "scenes/fingers.h"
#include "scenes/held_object.h"

namespace blanch {

struct TraceRecord {
    double time_s = 0;
    FingerForces forces_n{};   // 0 N for a finger the record does not name
    std::optional<Pose> pose;  // only the joints the record names (unit quaternions)
    // Per finger the contact state: force_n always equals forces_n; the CoP, spread and DIP
    // fields are present only where the record's "contact" form gave them.
    FingerContacts contacts{};
    std::optional<ObjectPose> object_pose;  // where the held object is, if the record says
    // A simulation's target normal force per digit ("targets", N; 0 for one not named), if
    // the record gives them: what the grip controller asked for beside what it got.
    std::optional<FingerForces> targets_n;
    int line = 0;  // 1-based line in the file, for errors
};

struct ForceTrace {
    std::string path;
    std::vector<TraceRecord> records;   // at least one, times strictly increasing
    std::optional<ObjectShape> object;  // the header record's held object, if any
};

enum class TraceFormat { Csv, JsonLines };

/// The format a file name's extension names: .csv CSV; .jsonl, .ndjson, .json JSON Lines;
/// none for any other extension (case-insensitive).
std::optional<TraceFormat> trace_format_of_extension(const std::string& path);

/// The format of a trace as its content shows (a first non-blank character '{' means JSON
/// Lines, anything else CSV). Throws InputError(path, line, what) naming both when the
/// extension names the other format (a JSON Lines log saved as .csv, say).
TraceFormat detect_trace_format(const std::string& path, const std::string& text);

/// Parses trace text as if it were the file `path`. `known_joints` are the joint names a
/// record may pose (the hand asset's joint_names()). Validation: times strictly increasing,
/// every number finite, forces >= 0, known finger and joint names, quaternions non-zero and
/// within 10 % of unit length (then normalised). Throws InputError(path, line, what).
ForceTrace parse_trace(const std::string& text, const std::string& path,
                       const std::vector<std::string>& known_joints);

/// Reads and parses a trace file (InputError naming the file if it cannot be read).
ForceTrace read_trace(const std::string& path, const std::vector<std::string>& known_joints);

}  // namespace blanch

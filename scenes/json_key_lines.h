// Where each key of a JSON text is: a scan of the text that records, for every object key, its
// full path ("render.spp", "lights[0].radiance", "materials.default.mode") and its line, so
// that an error names the line of the key it is about, not the first key of the same name
// anywhere in the file. It also finds keys repeated within one object, which nlohmann::json
// would silently collapse to the last one.
#pragma once
#include <map>
#include <string>

namespace blanch {

struct JsonKeyLines {
    std::map<std::string, int> line_of;  // full key path -> 1-based line of its first occurrence
    std::string duplicate;               // the first key path repeated within its object, if any
    int duplicate_line = 0;              // the line of its second occurrence
};

/// Scans JSON text (assumed to be valid JSON; on invalid text the result is partial).
JsonKeyLines scan_json_key_lines(const std::string& text);

}  // namespace blanch

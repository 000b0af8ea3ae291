// A single pass over JSON text keeping a stack of the open containers (scenes/json_key_lines.h).
#include "scenes/json_key_lines.h"

#include <vector>

namespace blanch {

JsonKeyLines scan_json_key_lines(const std::string& text) {
    struct Frame {
        bool object;
        std::string path;  // this container's own path
        std::string key;   // object: the current key
        int index = 0;     // array: the current element
        bool expect_key = true;
    };
    JsonKeyLines out;
    std::vector<Frame> stack;
    int line = 1;
    // The path a value opened now would have.
    auto child_path = [&]() -> std::string {
        if (stack.empty()) return "";
        const Frame& f = stack.back();
        if (f.object) return f.path.empty() ? f.key : f.path + "." + f.key;
        return f.path + "[" + std::to_string(f.index) + "]";
    };
    for (size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (c == '\n') {
            ++line;
        } else if (c == '"') {
            std::string s;
            int start_line = line;
            for (++i; i < text.size() && text[i] != '"'; ++i) {
                if (text[i] == '\\' && i + 1 < text.size()) {
                    s += text[i];
                    ++i;
                }
                if (text[i] == '\n') ++line;
                s += text[i];
            }
            if (!stack.empty() && stack.back().object && stack.back().expect_key) {
                Frame& f = stack.back();
                f.key = s;
                f.expect_key = false;
                std::string path = f.path.empty() ? s : f.path + "." + s;
                if (!out.line_of.emplace(path, start_line).second && out.duplicate.empty()) {
                    out.duplicate = path;
                    out.duplicate_line = start_line;
                }
            }
        } else if (c == '{' || c == '[') {
            Frame f;
            f.object = c == '{';
            f.path = child_path();
            stack.push_back(f);
        } else if (c == '}' || c == ']') {
            if (!stack.empty()) stack.pop_back();
        } else if (c == ',' && !stack.empty()) {
            if (stack.back().object)
                stack.back().expect_key = true;
            else
                ++stack.back().index;
        }
    }
    return out;
}

}  // namespace blanch

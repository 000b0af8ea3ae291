// The example sets' CSV dialect (see csv.h).
#include "fitting/csv.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace blanch::fitting {

static std::string trim(const std::string& s) {
    size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    size_t e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<CsvLine> split_csv_lines(const std::string& raw_text) {
    std::vector<CsvLine> out;
    // A UTF-8 byte order mark (spreadsheets write one) is not part of the header.
    std::istringstream in(raw_text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? raw_text.substr(3)
                                                                      : raw_text);
    std::string raw;
    int number = 0;
    while (std::getline(in, raw)) {
        ++number;
        std::string t = trim(raw);
        if (t.empty() || t[0] == '#') continue;
        CsvLine line;
        line.number = number;
        std::stringstream ss(t);
        std::string field;
        while (std::getline(ss, field, ',')) line.fields.push_back(trim(field));
        if (!t.empty() && t.back() == ',') line.fields.push_back("");
        out.push_back(std::move(line));
    }
    return out;
}

bool try_parse_number(const std::string& text, double* out) {
    size_t used = 0;
    try {
        *out = std::stod(text, &used);
    } catch (...) {
        return false;
    }
    return !text.empty() && used == text.size() && std::isfinite(*out);
}

double parse_number(const std::string& text, const std::string& file, int line,
                    const std::string& what) {
    double v = 0;
    if (!try_parse_number(text, &v))
        throw InputError(file, line, what + " '" + text + "' is not a finite number");
    return v;
}

}  // namespace blanch::fitting

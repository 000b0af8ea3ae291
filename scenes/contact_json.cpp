// Parsing and validation of a finger's contact object; see contact_json.h.
#include "scenes/contact_json.h"

#include <cmath>

#include "scenes/params.h"

namespace blanch {

namespace {

double number(const nlohmann::json& v, const std::string& what, double lo, double hi,
              const std::string& unit, const ContactErrorFn& error) {
    if (!v.is_number()) throw error(what + " must be a number");
    double x = v.get<double>();
    if (!std::isfinite(x)) throw error(what + " is not a finite number");
    if (x < lo || x > hi)
        throw error(what + " is " + short_number(x) + " " + unit + ", outside [" +
                    short_number(lo) + ", " + short_number(hi) + "] " + unit);
    return x;
}

}  // namespace

ContactState parse_contact_json(const nlohmann::json& value, const std::string& finger,
                                double max_force_n, const ContactErrorFn& error) {
    if (!value.is_object())
        throw error("contact of " + finger +
                    " must be an object {\"force_n\": N, \"cop_mm\": [x, y], \"spread_mm\": s, "
                    "\"dip_deg\": d}");
    ContactState c;
    for (auto it = value.begin(); it != value.end(); ++it) {
        const std::string& key = it.key();
        const nlohmann::json& v = it.value();
        const std::string what = key + " of " + finger;
        if (key == "force_n") {
            if (v.is_number() && v.get<double>() < 0 && std::isfinite(v.get<double>()))
                throw error("force on " + finger + " is negative (" +
                            short_number(v.get<double>()) + " N)");
            c.force_n = number(v, "force on " + finger, 0, max_force_n, "N", error);
            c.fields |= kContactForce;
        } else if (key == "cop_mm") {
            if (!v.is_array() || v.size() != 2)
                throw error(what + " must be [x, y] in millimetres (finger-pad frame)");
            for (size_t k = 0; k < 2; ++k)
                c.cop_mm[k] = number(v[k], what, -kMaxContactCopMm, kMaxContactCopMm, "mm", error);
            c.fields |= kContactCop;
        } else if (key == "spread_mm") {
            c.spread_mm = number(v, what, 0, kMaxContactSpreadMm, "mm", error);
            c.fields |= kContactSpread;
        } else if (key == "dip_deg") {
            c.dip_deg = number(v, what, kMinContactDipDeg, kMaxContactDipDeg, "degrees", error);
            c.fields |= kContactDip;
        } else {
            throw error("unknown key '" + key + "' in the contact of " + finger +
                        " (expected force_n, cop_mm, spread_mm, dip_deg)");
        }
    }
    return c;
}

}  // namespace blanch

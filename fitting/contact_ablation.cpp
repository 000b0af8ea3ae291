// The contact-dimension ablation (see contact_ablation.h).
#include "fitting/contact_ablation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fitting/contact_metric.h"

namespace blanch::fitting {

const char* contact_group_name(ContactGroup g) {
    switch (g) {
        case ContactGroup::Cop:
            return "cop";
        case ContactGroup::Spread:
            return "spread";
        case ContactGroup::Dip:
            return "dip";
    }
    return "?";
}

std::vector<ContactDim> contact_group_dims(ContactGroup g) {
    switch (g) {
        case ContactGroup::Cop:
            return {ContactDim::CopX, ContactDim::CopY};
        case ContactGroup::Spread:
            return {ContactDim::Spread};
        case ContactGroup::Dip:
            return {ContactDim::Dip};
    }
    return {};
}

namespace {

int column_of(const std::vector<ContactDim>& dims, ContactDim d) {
    auto it = std::find(dims.begin(), dims.end(), d);
    return it == dims.end() ? -1 : int(it - dims.begin());
}

ContactAblation variant(ContactAblation::Kind kind, const std::vector<ContactGroup>& groups,
                        const std::string& suffix) {
    ContactAblation a;
    a.kind = kind;
    a.groups = groups;
    a.name = "force";
    a.dims = {ContactDim::Force};
    for (ContactGroup g : groups) {
        a.name += std::string(" + ") + contact_group_name(g);
        for (ContactDim d : contact_group_dims(g)) a.dims.push_back(d);
    }
    a.name += suffix;
    return a;
}

}  // namespace

std::vector<ContactGroup> varying_contact_groups(const std::vector<ContactDim>& dims,
                                                 const std::vector<std::vector<double>>& x) {
    std::vector<ContactGroup> out;
    for (int g = 0; g < kContactGroups; ++g) {
        bool all = true;
        for (ContactDim d : contact_group_dims(ContactGroup(g))) {
            const int c = column_of(dims, d);
            if (c < 0) {
                all = false;
                break;
            }
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (const auto& xi : x)
                lo = std::min(lo, xi[size_t(c)]), hi = std::max(hi, xi[size_t(c)]);
            // The same test as choose_contact_metric's for a candidate that varies.
            if (!(hi - lo > 1e-9 * std::max(1.0, std::abs(hi)))) all = false;
        }
        if (all) out.push_back(ContactGroup(g));
    }
    return out;
}

std::vector<ContactAblation> contact_ablations(const std::vector<ContactGroup>& groups) {
    std::vector<ContactAblation> out;
    if (groups.size() < 2) return out;
    for (ContactGroup g : groups) out.push_back(variant(ContactAblation::Kind::Alone, {g}, ""));
    if (groups.size() >= 3)
        for (ContactGroup drop : groups) {
            std::vector<ContactGroup> rest;
            for (ContactGroup g : groups)
                if (g != drop) rest.push_back(g);
            out.push_back(variant(ContactAblation::Kind::Dropped, rest,
                                  std::string(" (without ") + contact_group_name(drop) + ")"));
        }
    out.push_back(variant(ContactAblation::Kind::All, groups, " (all)"));
    return out;
}

bool fit_contact_ablation(const ContactAblation& a, const std::vector<ContactDim>& dims,
                          const std::vector<std::vector<double>>& x,
                          const std::vector<Coefficients>& y, ContactSpline* out) {
    std::vector<int> cols;
    for (ContactDim d : a.dims) {
        const int c = column_of(dims, d);
        if (c < 0) return false;
        cols.push_back(c);
    }
    if (int(x.size()) < int(cols.size()) + 3) return false;  // as choose_contact_metric allows
    std::vector<std::vector<double>> xa(x.size());
    for (size_t i = 0; i < x.size(); ++i)
        for (int c : cols) xa[i].push_back(x[i][size_t(c)]);
    ContactMetric m = fit_contact_metric(a.dims, xa, y);
    if (!std::isfinite(m.loo)) return false;
    try {
        *out = ContactSpline::fit(a.dims, xa, y, m.scales, m.lambda, m.gate_n);
    } catch (const std::runtime_error&) {
        return false;
    }
    return true;
}

}  // namespace blanch::fitting

// Implementation of the shared command-line parser.
#include "cli/args.h"

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/suggest.h"

namespace blanch::cli {

ArgParser::ArgParser(std::string command, std::string about)
    : command_(std::move(command)), about_(std::move(about)) {
    flag("-h,--help", "show this help and exit", nullptr);
    flag("--list-options", "print the accepted option names, one per line, and exit", nullptr);
}

void ArgParser::add(const std::string& names, const std::string& metavar, const std::string& help,
                    bool takes_value, std::function<void(const std::string&)> set) {
    Opt o;
    std::stringstream ss(names);
    std::string n;
    while (std::getline(ss, n, ',')) o.names.push_back(n);
    o.metavar = metavar;
    o.help = help;
    o.takes_value = takes_value;
    o.set = std::move(set);
    opts_.push_back(std::move(o));
}

void ArgParser::option(const std::string& names, const std::string& metavar,
                       const std::string& help, std::string* out) {
    add(names, metavar, help, true, [out](const std::string& v) { *out = v; });
}

void ArgParser::option(const std::string& names, const std::string& metavar,
                       const std::string& help, int* out) {
    add(names, metavar, help, true, [out, names](const std::string& v) {
        size_t used = 0;
        long long x = 0;
        try {
            x = std::stoll(v, &used);
        } catch (...) {
            used = 0;
        }
        if (used != v.size() || x < -2147483647LL || x > 2147483647LL)
            throw UsageError(names + ": expected an integer, got '" + v + "'");
        *out = int(x);
    });
}

void ArgParser::option(const std::string& names, const std::string& metavar,
                       const std::string& help, double* out) {
    add(names, metavar, help, true, [out, names](const std::string& v) {
        size_t used = 0;
        double x = 0;
        try {
            x = std::stod(v, &used);
        } catch (...) {
            used = 0;
        }
        if (used != v.size() || !std::isfinite(x))
            throw UsageError(names + ": expected a number, got '" + v + "'");
        *out = x;
    });
}

void ArgParser::option(const std::string& names, const std::string& metavar,
                       const std::string& help, std::vector<std::string>* out) {
    add(names, metavar, help, true, [out](const std::string& v) { out->push_back(v); });
}

void ArgParser::flag(const std::string& names, const std::string& help, bool* out) {
    add(names, "", help, false, [out](const std::string&) {
        if (out) *out = true;
    });
}

void ArgParser::positional(const std::string& metavar, const std::string& help,
                           std::vector<std::string>* out, int min_count, int max_count) {
    pos_.push_back(
        {metavar, help, min_count, max_count, [out](const std::string& v) { out->push_back(v); }});
}

void ArgParser::positional(const std::string& metavar, const std::string& help, std::string* out,
                           bool required) {
    pos_.push_back({metavar, help, required ? 1 : 0, 1, [out](const std::string& v) { *out = v; }});
}

void ArgParser::require(const std::string& name) {
    Opt* o = find(name);
    if (!o) throw std::logic_error("ArgParser::require: no option " + name);
    o->required = true;
}

std::vector<std::string> ArgParser::option_names() const {
    std::vector<std::string> names;
    for (const auto& o : opts_) names.insert(names.end(), o.names.begin(), o.names.end());
    return names;
}

ArgParser::Opt* ArgParser::find(const std::string& name) {
    for (auto& o : opts_)
        for (auto& n : o.names)
            if (n == name) return &o;
    return nullptr;
}

bool ArgParser::given(const std::string& name) const {
    for (auto& o : opts_)
        for (auto& n : o.names)
            if (n == name) return o.seen;
    return false;
}

bool ArgParser::parse(const std::vector<std::string>& args) {
    std::vector<std::string> positionals;
    items_.clear();
    bool only_positional = false;
    for (size_t i = 0; i < args.size(); ++i) {
        std::string a = args[i];
        if (!only_positional && a == "--") {
            only_positional = true;
            continue;
        }
        if (!only_positional && a.size() > 1 && a[0] == '-' &&
            !(std::isdigit((unsigned char)a[1]) || a[1] == '.')) {
            std::string value;
            bool has_inline = false;
            if (auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
                value = a.substr(eq + 1);
                a = a.substr(0, eq);
                has_inline = true;
            }
            if (a == "-h" || a == "--help") {
                std::cout << help_text();
                return false;
            }
            if (a == "--list-options") {
                for (const std::string& n : option_names()) std::cout << n << "\n";
                return false;
            }
            Opt* o = find(a);
            if (!o)
                throw UsageError("unknown option '" + a + "'" + did_you_mean(a, option_names()) +
                                 " (see blanch " + command_ + " --help)");
            o->seen = true;
            if (o->takes_value) {
                if (!has_inline) {
                    if (i + 1 >= args.size()) throw UsageError(a + " needs a value " + o->metavar);
                    value = args[++i];
                }
                o->set(value);
                items_.push_back({o->names.back(), value, true});
            } else {
                if (has_inline) throw UsageError(a + " takes no value");
                o->set("");
                items_.push_back({o->names.back(), "", false});
            }
        } else {
            positionals.push_back(a);
            items_.push_back({"", a, true});
        }
    }
    size_t k = 0;
    for (auto& p : pos_) {
        int taken = 0;
        while (k < positionals.size() && (p.max_count < 0 || taken < p.max_count)) {
            p.add(positionals[k++]);
            ++taken;
        }
        if (taken < p.min_count)
            throw UsageError("missing " + p.metavar + " (see blanch " + command_ + " --help)");
    }
    if (k < positionals.size())
        throw UsageError("unexpected argument '" + positionals[k] + "' (see blanch " + command_ +
                         " --help)");
    for (const auto& o : opts_)
        if (o.required && !o.seen)
            throw UsageError("missing " + o.names.back() + " " + o.metavar + " (see blanch " +
                             command_ + " --help)");
    return true;
}

std::string ArgParser::usage_line() const {
    std::string u = "usage: blanch " + command_;
    for (const auto& p : pos_) {
        std::string m = p.metavar + (p.max_count < 0 || p.max_count > 1 ? "..." : "");
        u += " " + (p.min_count > 0 ? m : "[" + m + "]");
    }
    for (const auto& o : opts_)
        if (o.required) u += " " + o.names.front() + " " + o.metavar;
    return u + " [options]";
}

namespace {

// "  LEFT                  help text wrapped at 100 columns, continued under itself".
void help_row(std::ostringstream& o, const std::string& left, const std::string& help) {
    constexpr size_t kIndent = 24, kWidth = 100;
    o << "  " << left;
    size_t column = 2 + left.size();
    if (column + 2 > kIndent) {
        o << "\n";
        column = 0;
    }
    o << std::string(kIndent - column, ' ');
    column = kIndent;
    std::istringstream words(help);
    bool first = true;
    for (std::string w; words >> w; first = false) {
        if (!first && column + 1 + w.size() > kWidth) {
            o << "\n" << std::string(kIndent, ' ');
            column = kIndent;
        } else if (!first) {
            o << ' ';
            ++column;
        }
        o << w;
        column += w.size();
    }
    o << "\n";
}

}  // namespace

std::string ArgParser::help_text() const {
    std::ostringstream o;
    o << usage_line() << "\n\n" << about_ << "\n";
    if (!pos_.empty()) {
        o << "\narguments:\n";
        for (auto& p : pos_) help_row(o, p.metavar, p.help);
    }
    o << "\noptions:\n";
    for (auto& op : opts_) {
        std::string left;
        for (size_t i = 0; i < op.names.size(); ++i) left += (i ? ", " : "") + op.names[i];
        if (op.takes_value) left += " " + op.metavar;
        help_row(o, left, op.help + (op.required ? " (required)" : ""));
    }
    return o.str();
}

}  // namespace blanch::cli

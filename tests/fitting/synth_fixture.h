// Shared helpers for the fitting tests: synthetic example sets written once per test run into
// a temporary folder (synthesis is deterministic, so each configuration is made once), and
// running the `blanch` binary for end-to-end checks.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "fitting/synth.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

namespace blanch::fitting::fixture {

inline std::filesystem::path scratch_dir() {
    static const std::filesystem::path dir = blanch::testing::scratch_dir("fitting");
    return dir;
}

/// A synthetic set for `o` (out_dir ignored), made on first use under `name`.
inline std::string synth_set(const std::string& name, SynthOptions o) {
    static std::map<std::string, std::string> made;
    auto it = made.find(name);
    if (it != made.end()) return it->second;
    o.out_dir = (scratch_dir() / name).string();
    std::filesystem::remove_all(o.out_dir);
    write_synthetic_set(o);
    made[name] = o.out_dir;
    return o.out_dir;
}

inline SynthOptions small_synth(int subject, double noise, double jitter = 0, double drift = 0) {
    SynthOptions o;
    o.subject = subject;
    o.noise = noise;
    o.width = o.height = 128;
    o.jitter_px = jitter;
    o.drift = drift;
    o.seed = 7;
    return o;
}

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

/// Runs `blanch <args>` through the shell.
inline CommandResult run_blanch(const std::string& args) {
    CommandResult r;
    std::string cmd = std::string("\"") + blanch::testing::blanch_binary() + "\" " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace blanch::fitting::fixture

// The CPU budget of a refusal ("exits 2 naming the file, before doing the work"): a refused
// command may cost kRefusalStartups times what starting the program costs in the same build
// (`blanch --version`, the least of three runs, measured once per test binary). A refusal is a
// start, a parse and an error, about one start's CPU (measured 0.95-1.05x in the Release and
// the ASan + UBSan builds), so the budget follows the build (Release, Debug, sanitizers,
// valgrind) and the machine with no per-build factor, and still catches what it is for: a
// refusal that first does the work it refuses (allocates the huge image, simulates the huge
// duration, walks the huge trace) costs many starts.
#pragma once
#include <algorithm>
#include <limits>

#include "support/cli_run.h"

namespace blanch::testing {

inline constexpr double kRefusalStartups = 3.0;

/// CPU seconds of `blanch --version` in this build: the least of three runs.
inline double startup_cpu_seconds() {
    static const double seconds = [] {
        double least = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i) least = std::min(least, run_blanch("--version").cpu_seconds);
        return least;
    }();
    return seconds;
}

/// The CPU seconds a refused command may take.
inline double refusal_cpu_budget() {
    return kRefusalStartups * startup_cpu_seconds();
}

}  // namespace blanch::testing

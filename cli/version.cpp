// The version line; the numbers come from the generated blanch_version.h.
#include "cli/version.h"

#include "blanch_version.h"

namespace blanch::cli {

std::string version_text() {
    const std::string describe = BLANCH_GIT_DESCRIBE;
    return std::string("blanch ") + BLANCH_VERSION +
           (describe == "no git" ? " (built outside a git checkout)" : " (git " + describe + ")");
}

}  // namespace blanch::cli

// Fuzz target: scenes/job, the render job parser (JSON, then every key through Params and
// the light and material registries). Relative paths resolve in a scratch folder, so a job
// naming a file finds none.
#include "scenes/job.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string base = blanch::fuzz::scratch().path().string();
    return blanch::fuzz::run(
        [&] { blanch::parse_job(blanch::fuzz::as_text(data, size), "fuzz.json", base); });
}

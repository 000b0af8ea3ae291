// Fuzz target: sim/scenario, the grasp scenario parser (JSON; no MuJoCo runs).
#include "sim/scenario.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return blanch::fuzz::run(
        [&] { blanch::sim::parse_scenario(blanch::fuzz::as_text(data, size), "fuzz.json"); });
}

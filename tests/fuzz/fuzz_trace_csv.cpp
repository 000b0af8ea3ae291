// Fuzz target: scenes/force_trace, the force trace reader in its CSV format (parse_trace
// chooses the format by the .csv name). Records may pose a few WebXR joints.
#include "scenes/force_trace.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::vector<std::string> joints = {"wrist", "index-finger-phalanx-proximal",
                                                    "index-finger-phalanx-distal",
                                                    "thumb-phalanx-distal"};
    return blanch::fuzz::run(
        [&] { blanch::parse_trace(blanch::fuzz::as_text(data, size), "fuzz.csv", joints); });
}

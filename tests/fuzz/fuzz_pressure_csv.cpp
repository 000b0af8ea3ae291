// Fuzz target: fitting/pressure, a pressure grid CSV (4 rows of 4 kPa values), read and
// turned into a contact force and centre of pressure as the example set does.
#include "fitting/pressure.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = blanch::fuzz::scratch().write("ex00.csv", data, size);
    return blanch::fuzz::run(
        [&] { blanch::fitting::force_from_pressure(blanch::fitting::read_pressure_csv(path)); });
}

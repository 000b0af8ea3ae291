// The fuzz targets' replay driver for the normal build (docs/testing.md, "Fuzzing"): runs
// LLVMFuzzerTestOneInput on every file of the folders (or files) named on the command line,
// the committed seed corpus and the regression inputs of past findings, so that what the
// fuzzer once found stays fixed. A folder that does not exist holds nothing (a target with no
// findings has no regression folder), but there must be at least one input in all. A finding aborts
// (uncaught exception) or, in the sanitizer build, is reported by ASan/UBSan; each file's name is
// printed first to say which one.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    std::vector<fs::path> files;
    for (int i = 1; i < argc; ++i) {
        const fs::path arg = argv[i];
        if (fs::is_directory(arg)) {
            for (const auto& e : fs::recursive_directory_iterator(arg))
                if (e.is_regular_file() && e.path().filename().string()[0] != '.')
                    files.push_back(e.path());
        } else if (fs::is_regular_file(arg)) {
            files.push_back(arg);
        }
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        std::fprintf(stderr, "fuzz replay: no inputs\n");
        return 2;
    }
    for (const fs::path& f : files) {
        std::printf("%s\n", f.string().c_str());
        std::fflush(stdout);
        std::ifstream in(f, std::ios::binary);
        const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
        LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    }
    std::printf("fuzz replay: %zu inputs, no findings\n", files.size());
    return 0;
}

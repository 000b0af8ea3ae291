// What every fuzz target shares (docs/testing.md, "Fuzzing"): the verdict on one input and a
// scratch folder for the parsers that read files. An input a parser refuses with InputError
// or UsageError is handled (the user sees "blanch: error: ..."); any other exception escapes
// LLVMFuzzerTestOneInput, so libFuzzer (or the replay test) reports it as a finding, like a
// crash or a sanitizer report.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "core/error.h"

namespace blanch::fuzz {

/// Runs one parse; 0 whether it succeeded or refused the input with a blanch error.
template <typename Parse>
int run(Parse&& parse) {
    try {
        parse();
    } catch (const InputError&) {
    } catch (const UsageError&) {
    }
    return 0;
}

/// The input as text (bytes as they are, NULs included).
inline std::string as_text(const uint8_t* data, size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// A folder of this process's own under the system temporary folder, removed at exit.
class ScratchDir {
  public:
    ScratchDir() {
        std::string tmpl = (std::filesystem::temp_directory_path() / "blanch-fuzz-XXXXXX").string();
        if (!mkdtemp(tmpl.data())) std::abort();
        path_ = tmpl;
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

    /// Writes `size` bytes to the file `name` in the folder (replacing it); its path.
    std::string write(const std::string& name, const uint8_t* data, size_t size) const {
        const std::string p = (path_ / name).string();
        std::FILE* f = std::fopen(p.c_str(), "wb");
        if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
            std::abort();  // the machine, not the input: stop rather than report nonsense
        return p;
    }

  private:
    std::filesystem::path path_;
};

/// The process's scratch folder (a function-local static: made on first use).
inline const ScratchDir& scratch() {
    static const ScratchDir dir;
    return dir;
}

}  // namespace blanch::fuzz

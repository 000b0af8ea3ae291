// Atomic file replacement through a rename in the target folder (POSIX rename is atomic).
#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace blanch {
namespace fs = std::filesystem;

bool is_temporary_name(const std::string& filename) {
    return filename.size() > 1 && filename[0] == '.' && filename.find(".tmp-") != std::string::npos;
}

std::string temporary_path_for(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    // The host name as well as the pid: processes on two machines sharing the folder (a render
    // farm on shared storage) may have the same pid.
    char host[256] = "";
    if (::gethostname(host, sizeof host - 1) != 0) host[0] = 0;
    const std::string h = host;
    fs::path p(path);
    std::string name = "." + p.stem().string() + ".tmp-" + (h.empty() ? "" : h + "-") +
                       std::to_string(::getpid()) + "-" + std::to_string(counter++) +
                       p.extension().string();
    return (p.parent_path() / name).string();
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
    fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec)
        throw std::runtime_error(path + ": cannot create folder " + parent.string() + ": " +
                                 ec.message());
    std::string tmp = temporary_path_for(path);
    try {
        // Test hook: a write whose target path contains this text fails, so tests can break
        // one file of a multi-file output (the fit's model folder) and check what is left.
        if (const char* fail = std::getenv("BLANCH_TEST_FAIL_WRITE");
            fail && *fail && path.find(fail) != std::string::npos)
            throw std::runtime_error(path +
                                     ": cannot write: injected failure "
                                     "(BLANCH_TEST_FAIL_WRITE)");
        write(tmp);
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        const std::string why = ec.message();  // before remove() overwrites ec
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw std::runtime_error(path + ": cannot write: " + why);
    }
}

void write_text_file(const std::string& path, const std::string& text) {
    write_atomically(path, [&](const std::string& tmp) {
        errno = 0;
        std::ofstream f(tmp, std::ios::binary);
        f << text;
        f.close();
        const int err = errno;
        if (!f)
            throw std::runtime_error(path +
                                     ": cannot write: " + (err ? std::strerror(err) : "I/O error"));
    });
}

std::string read_text_file(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, expected a file");
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

}  // namespace blanch

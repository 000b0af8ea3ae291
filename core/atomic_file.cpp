// Atomic file replacement through a rename in the target folder (POSIX rename is atomic).
#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace blanch {
namespace fs = std::filesystem;

std::string temporary_path_for(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    fs::path p(path);
    std::string name = "." + p.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                       std::to_string(counter++) + p.extension().string();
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
        write(tmp);
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw std::runtime_error(path + ": cannot write: " + ec.message());
    }
}

void write_text_file(const std::string& path, const std::string& text) {
    write_atomically(path, [&](const std::string& tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f << text;
        f.close();
        if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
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

// Output folders claimed, replaced or resumed as a set; see output_folder.h.
#include "cli/output_folder.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace blanch::cli {

namespace {

// Shell-style match of `name` against `pattern`, whose only wildcard is '*'.
bool matches(const std::string& pattern, const std::string& name) {
    const size_t star = pattern.find('*');
    if (star == std::string::npos) return pattern == name;
    const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
    return name.size() >= head.size() + tail.size() && name.compare(0, head.size(), head) == 0 &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

OutputFolder::OutputFolder(std::string command, std::string dir,
                           std::vector<std::string> signatures, FolderUse use, bool quiet)
    : command_(std::move(command)), dir_(std::move(dir)), use_(use), quiet_(quiet) {
    std::error_code ec;
    const fs::file_status st = fs::status(dir_, ec);
    if (!fs::exists(st)) return;
    if (!fs::is_directory(st))
        throw UsageError("-o " + dir_ + ": exists and is not a folder; " + command_ +
                         " writes a folder of files");
    bool empty = true;
    for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
        const std::string name = e.path().filename().string();
        // Another run's file being written into a folder it has just made (two trace runs
        // started together, as a farm does): neither foreign nor an earlier output.
        if (is_temporary_name(name)) continue;
        empty = false;
        for (const std::string& s : signatures)
            if (matches(s, name)) earlier_ = true;
    }
    if (ec) throw UsageError("-o " + dir_ + ": cannot read the folder: " + ec.message());
    if (empty || earlier_) return;
    std::string names;
    for (const std::string& s : signatures) names += (names.empty() ? "" : " or ") + s;
    throw UsageError("-o " + dir_ + ": the folder holds files that are not an earlier " + command_ +
                     " output (it has no " + names + "), and " + command_ +
                     (use_ == FolderUse::Replace ? " replaces its folder as a whole"
                                                 : " adds its frames to the folder") +
                     "; give a new or empty folder, or remove this one");
}

void OutputFolder::prepare(const std::vector<std::string>& keep) const {
    if (earlier_ && use_ == FolderUse::Replace) {
        size_t files = 0;
        std::error_code ec;
        for (auto it = fs::recursive_directory_iterator(dir_, ec);
             !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
            if (!it->is_directory()) ++files;
        for (const fs::directory_entry& e : fs::directory_iterator(dir_)) {
            const std::string name = e.path().filename().string();
            if (std::find(keep.begin(), keep.end(), name) == keep.end()) fs::remove_all(e.path());
        }
        if (!quiet_)
            std::cerr << "blanch " << command_ << ": replacing " << dir_ << " (an earlier "
                      << command_ << " output of " << files << " files)\n";
    }
    fs::create_directories(dir_);
}

}  // namespace blanch::cli

// An exclusive advisory lock on a file (flock(2)), held for the lifetime of the object: how
// processes writing into one folder (two `blanch trace` runs, a farm's tasks) serialise the
// few renames that replace a set of files, so no reader is left with a set from two writers.
// The kernel drops the lock when the process dies, so a killed writer never blocks the others.
#pragma once
#include <string>

namespace blanch {

class FileLock {
  public:
    /// Opens (creating it if need be) `path` and waits until this process holds its lock.
    /// Throws InputError naming the file if it cannot be opened or locked.
    explicit FileLock(const std::string& path);
    ~FileLock();
    FileLock(const FileLock&) = delete;
    FileLock& operator=(const FileLock&) = delete;

  private:
    int fd_ = -1;
};

}  // namespace blanch

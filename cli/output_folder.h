// A command's claim on its output folder (-o DIR). A folder that is absent or empty is
// written; a folder holding an earlier output of the same command (recognised by a file only
// that command writes: synth's truth.json, fit's model.json) is either replaced as a set,
// emptied just before the new files are written so that nothing of the earlier run survives
// (synth --count 3 over a 10-example set once left ex03-ex09, pressure/ and truth/ behind), or,
// for the resumable sequences, resumed (renders/frame_sequence.h); a folder holding anything
// else is refused before any work, so a typo in -o never mixes outputs or deletes a user's
// files. Each outcome that touches existing files is said on stderr.
#pragma once
#include <string>
#include <vector>

namespace blanch::cli {

enum class FolderUse {
    Replace,  // an earlier output is removed as a whole, then the new one written
    Resume,   // an earlier output is kept: the command skips what is finished in it
};

class OutputFolder {
  public:
    /// Checks `dir` for `command`; `signatures` name the files (a '*' in a name matches any
    /// characters) of which one marks an earlier output of the command. Throws UsageError
    /// for a folder the command may not use (a file, or other contents).
    OutputFolder(std::string command, std::string dir, std::vector<std::string> signatures,
                 FolderUse use, bool quiet);
    /// Creates the folder, first emptying it if it holds an earlier output to replace (said
    /// on stderr unless quiet). Call it right before writing, after the work that may fail.
    /// `keep`: names left in place because their writer replaces them atomically itself (a
    /// model's files, fitting/model_io.h), so a failing write still leaves the earlier set.
    void prepare(const std::vector<std::string>& keep = {}) const;
    /// True if the folder held an earlier output of the command when claimed.
    bool had_earlier_output() const { return earlier_; }

  private:
    std::string command_, dir_;
    FolderUse use_;
    bool quiet_;
    bool earlier_ = false;
};

}  // namespace blanch::cli

// Slurm batch scripts for a render farm of blanch commands (docs/farm.md). A sequence is split
// into contiguous chunks of frames, one per task of a job array; each task runs the sequence
// command with `--frames A-B`, whose resume rules (renders/frame_sequence.h) make the array
// requeue-safe: a task killed mid-frame leaves no frame behind (frames are renamed into place
// whole), and its rerun renders only the frames that are missing. A gather script, submitted
// with an afterok dependency on the array, runs the same command over the whole sequence: with
// every frame finished it renders nothing and writes the contact sheet and the MP4. A still is
// split the same way into tiles (`blanch render --tile K/N`), and its gather merges them.
// The scripts are plain bash with #SBATCH lines, readable and runnable by hand
// (`sbatch render.sbatch`); every path in them is absolute, so they run from any folder of a
// cluster that shares the storage.
#pragma once
#include <string>
#include <vector>

#include "renders/frame_sequence.h"

namespace blanch {

/// `tasks` contiguous chunks of frames 1..frame_count in order, their sizes differing by at
/// most one (the larger first); fewer chunks when there are fewer frames than tasks. Throws
/// UsageError for tasks < 1 or frame_count < 1.
std::vector<FrameRange> split_frames(int frame_count, int tasks);

/// "A-B" ("A" for a one-frame range), as --frames takes it.
std::string frame_range_text(const FrameRange& r);

/// What every script of one farm shares: #SBATCH settings and where the logs go.
struct FarmSettings {
    std::string job_name;    // --job-name
    std::string log_dir;     // absolute; logs are <log_dir>/<stem>_<job>[_<task>].log
    std::string partition;   // --partition; "": the cluster's default
    std::string time_limit;  // --time (Slurm's formats, e.g. 30, 1:00:00); "": the default
    int cpus_per_task = 1;   // --cpus-per-task, and the command's --threads
};

/// A job array script: task k (0-based) runs `command` followed by per_task[k] and
/// `--threads <cpus_per_task>`. `stem` names the logs, `what` says in the script's comment
/// what it does.
std::string array_script(const FarmSettings& s, const std::string& stem, const std::string& what,
                         const std::vector<std::string>& command,
                         const std::vector<std::vector<std::string>>& per_task);

/// A one-task script running `command`, followed by `--threads <cpus_per_task>` if `threads`
/// (the gather; a merge takes no threads).
std::string single_script(const FarmSettings& s, const std::string& stem, const std::string& what,
                          const std::vector<std::string>& command, bool threads = true);

/// A word for a POSIX shell: quoted unless it is made of safe characters only.
std::string shell_word(const std::string& s);

/// Throws UsageError when `path` cannot be written into an #SBATCH line (whitespace, quotes,
/// '%', which sbatch reads as a pattern).
void check_sbatch_path(const std::string& path);

}  // namespace blanch

// Slurm job array and gather scripts; see farm_scripts.h.
#include "renders/farm_scripts.h"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace blanch {

std::vector<FrameRange> split_frames(int frame_count, int tasks) {
    if (tasks < 1) throw UsageError("--tasks must be at least 1");
    if (frame_count < 1) throw UsageError("the sequence has no frames");
    const int n = std::min(tasks, frame_count);
    std::vector<FrameRange> chunks;
    int first = 1;
    for (int k = 0; k < n; ++k) {
        const int size = frame_count / n + (k < frame_count % n ? 1 : 0);
        chunks.push_back({first, first + size - 1});
        first += size;
    }
    return chunks;
}

std::string frame_range_text(const FrameRange& r) {
    return r.first == r.last ? std::to_string(r.first)
                             : std::to_string(r.first) + "-" + std::to_string(r.last);
}

std::string shell_word(const std::string& s) {
    bool safe = !s.empty();
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) ||
              std::string("/._-+=:,@%").find(c) != std::string::npos))
            safe = false;
    if (safe) return s;
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

void check_sbatch_path(const std::string& path) {
    for (char c : path)
        if (std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'' || c == '%' ||
            c == '\\')
            throw UsageError("'" + path +
                             "': a farm folder's path may not hold spaces, quotes, backslashes "
                             "or '%' (sbatch reads #SBATCH lines word by word and '%' as a "
                             "pattern)");
}

namespace {

std::string words(const std::vector<std::string>& command) {
    std::string s;
    for (const std::string& w : command) s += (s.empty() ? "" : " ") + shell_word(w);
    return s;
}

// The #SBATCH lines both kinds of script share, after the job's own ones.
void common_header(std::ostringstream& o, const FarmSettings& s) {
    o << "#SBATCH --cpus-per-task=" << s.cpus_per_task << "\n";
    if (!s.partition.empty()) o << "#SBATCH --partition=" << s.partition << "\n";
    if (!s.time_limit.empty()) o << "#SBATCH --time=" << s.time_limit << "\n";
    // A requeued (preempted, failed node) task appends to its log instead of replacing it.
    o << "#SBATCH --open-mode=append\n";
}

void intro(std::ostringstream& o, const std::string& what) {
    o << "#!/bin/bash\n"
         "# "
      << what
      << "\n"
         "# Written by `blanch farm` (docs/farm.md); every path is absolute.\n";
}

}  // namespace

std::string array_script(const FarmSettings& s, const std::string& stem, const std::string& what,
                         const std::vector<std::string>& command,
                         const std::vector<std::vector<std::string>>& per_task) {
    if (per_task.empty()) throw std::invalid_argument("array_script: no tasks");
    std::ostringstream o;
    intro(o, what);
    o << "#SBATCH --job-name=" << s.job_name << "\n";
    o << "#SBATCH --array=0-" << per_task.size() - 1 << "\n";
    o << "#SBATCH --output=" << s.log_dir << "/" << stem << "_%A_%a.log\n";
    // Preemption or a node failure puts the task back in the queue; its rerun skips what is done.
    o << "#SBATCH --requeue\n";
    common_header(o, s);
    o << "set -euo pipefail\n"
         "case \"${SLURM_ARRAY_TASK_ID:?run this script with sbatch}\" in\n";
    for (size_t k = 0; k < per_task.size(); ++k)
        o << "  " << k << ") part=(" << words(per_task[k]) << ") ;;\n";
    o << "  *) echo \"" << stem
      << ".sbatch: no part for task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n"
         "esac\n";
    o << "echo \"blanch farm: " << stem
      << " task $SLURM_ARRAY_TASK_ID (run ${SLURM_RESTART_COUNT:-0}) on $(hostname): "
         "${part[*]}\"\n";
    o << "exec " << words(command) << " \"${part[@]}\" --threads " << s.cpus_per_task << "\n";
    return o.str();
}

std::string single_script(const FarmSettings& s, const std::string& stem, const std::string& what,
                          const std::vector<std::string>& command, bool threads) {
    std::ostringstream o;
    intro(o, what);
    o << "#SBATCH --job-name=" << s.job_name << "-" << stem << "\n";
    o << "#SBATCH --output=" << s.log_dir << "/" << stem << "_%j.log\n";
    common_header(o, s);
    o << "set -euo pipefail\n";
    o << "echo \"blanch farm: " << stem << " on $(hostname)\"\n";
    o << "exec " << words(command);
    if (threads) o << " --threads " << s.cpus_per_task;
    o << "\n";
    return o.str();
}

}  // namespace blanch

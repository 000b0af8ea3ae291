// Atomic replacement of a file: write to a temporary path beside the target, then rename.
#pragma once
#include <functional>
#include <string>

namespace blanch {

/// A temporary path in the target's folder that keeps its extension (image writers pick
/// the format from it): "dir/name.exr" -> "dir/.name.tmp-<host>-<pid>-<n>.exr", unique across
/// the machines of a farm that share the folder.
std::string temporary_path_for(const std::string& path);
/// Whether a file name is one temporary_path_for makes: a write in progress (or one a killed
/// process left), not a finished output.
bool is_temporary_name(const std::string& filename);

/// Calls write(tmp) and renames tmp over `path`; removes tmp and rethrows if write throws.
/// Creates missing parent folders.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

/// Writes text to a file atomically (JSON, CSV reports).
void write_text_file(const std::string& path, const std::string& text);

/// Reads a whole file; throws InputError naming the file if it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace blanch

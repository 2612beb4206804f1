#pragma once
// Writing an output file so that its name never points at a half-written or half-overwritten
// file: the content goes to a temporary file beside the target, is flushed to disk and renamed
// onto the target. Shared by every writer of results (HDF5, CSV, later checkpoints).
#include <filesystem>
#include <functional>
#include <string>

namespace shearbox
{
/// Throws ResultsFileError, before anything is written, if `path` is a directory, exists while
/// `overwrite` is false, or lies in a missing directory.
void check_target(const std::filesystem::path& path, bool overwrite);

/// Checks the target, runs `write_temp` on a new temporary path beside `path`, flushes that file
/// to disk and renames it onto `path`. Whatever fails, the temporary file is removed and
/// ResultsFileError("cannot write <path>: <reason>") is thrown; `write_temp` reports problems as
/// std::exception. Safe to call from several threads, also for the same `path`: each call has its
/// own temporary file (`<path>.partial-<pid>-<n>`) and the last rename wins.
void write_atomically(const std::filesystem::path& path,
                      bool overwrite,
                      const std::function<void(const std::filesystem::path&)>& write_temp);

/// Writes `text` to `file_path` as it is; throws std::runtime_error with the system's reason.
void write_text_file(const std::filesystem::path& file_path, const std::string& text);
} // namespace shearbox

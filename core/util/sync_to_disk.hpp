#pragma once
// Flushing a closed file to disk before it is renamed into place, and the directory after, so that
// after the rename the name never points at data that a power cut could still lose.
#include <filesystem>

namespace shearbox
{
/// Flushes a file or a directory. Throws std::runtime_error naming it and the reason if that fails.
void sync_to_disk(const std::filesystem::path& file_path);
} // namespace shearbox

#pragma once
// Flushing a closed file to disk before it is renamed into place, so that after the rename the
// name never points at data that a power cut could still lose.
#include <filesystem>

namespace shearbox
{
/// Throws std::runtime_error naming the file and the reason if the flush fails.
void sync_to_disk(const std::filesystem::path& file_path);
} // namespace shearbox

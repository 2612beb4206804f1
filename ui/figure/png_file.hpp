#pragma once
// Writing a picture as PNG without ever leaving a half-written or replacing an existing file
// unasked: temp file beside the target, then rename. An optional resolution goes in a pHYs chunk
// so that "300 dpi" survives into publishing tools.
#include <vtkImageData.h>

#include <filesystem>

namespace shearbox::figure
{
/// Throws FigureError if `path` exists and !overwrite, or if writing fails.
void write_png(vtkImageData* image, const std::filesystem::path& path, int dpi, bool overwrite);

/// Moves a finished temporary file into place (same overwrite rule); removes it on failure.
void move_into_place(const std::filesystem::path& temp, const std::filesystem::path& path, bool overwrite);
/// A temporary name beside `path` for writing it.
std::filesystem::path temporary_beside(const std::filesystem::path& path);
} // namespace shearbox::figure

#include "figure/png_file.hpp"

#include "figure/figure_request.hpp"
#include "util/sync_to_disk.hpp"

#include <vtkPNGWriter.h>
#include <vtkSmartPointer.h>
#include <zlib.h>

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <iterator>
#include <vector>

namespace shearbox::figure
{
namespace
{
namespace fs = std::filesystem;

void put_u32(std::vector<unsigned char>& out, std::uint32_t v)
{
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

/// Inserts a pHYs chunk (pixels per metre) right after the IHDR chunk of a PNG file.
void add_resolution(const fs::path& path, int dpi)
{
  std::vector<unsigned char> png;
  {
    std::ifstream in(path, std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  constexpr std::size_t ihdr_end = 8 + 4 + 4 + 13 + 4; // signature, length, type, data, CRC
  if (png.size() < ihdr_end)
    throw FigureFileError(fmt::format("'{}' is not a PNG file written by VTK", path.string()));
  const auto per_metre = static_cast<std::uint32_t>(dpi / 0.0254 + 0.5);
  std::vector<unsigned char> chunk;
  put_u32(chunk, 9);
  for (char c : {'p', 'H', 'Y', 's'})
    chunk.push_back(static_cast<unsigned char>(c));
  put_u32(chunk, per_metre);
  put_u32(chunk, per_metre);
  chunk.push_back(1); // unit: metre
  const auto crc = crc32(0L, chunk.data() + 4, static_cast<uInt>(chunk.size() - 4));
  put_u32(chunk, static_cast<std::uint32_t>(crc));
  png.insert(png.begin() + ihdr_end, chunk.begin(), chunk.end());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out)
    throw FigureFileError(fmt::format("cannot write '{}'", path.string()));
}
} // namespace

std::filesystem::path temporary_beside(const fs::path& path)
{
  const fs::path directory = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(directory))
    throw FigureFileError(fmt::format("directory '{}' does not exist", directory.string()));
  return directory / fmt::format(".{}.tmp-{}{}", path.stem().string(), getpid(), path.extension().string());
}

void move_into_place(const fs::path& temp, const fs::path& path, bool overwrite)
{
  std::error_code error;
  if (fs::exists(path) && !overwrite)
  {
    fs::remove(temp, error);
    throw FigureFileError(fmt::format("'{}' already exists; pass --overwrite to replace it", path.string()));
  }
  if (!fs::exists(temp) || fs::file_size(temp, error) == 0)
  {
    fs::remove(temp, error);
    throw FigureFileError(fmt::format("cannot write '{}' (disk full or no permission?)", path.string()));
  }
  try
  {
    sync_to_disk(temp);
  }
  catch (const std::runtime_error& e)
  {
    fs::remove(temp, error);
    throw FigureFileError(e.what());
  }
  fs::rename(temp, path, error);
  if (error)
  {
    fs::remove(temp, error);
    throw FigureFileError(fmt::format("cannot move the image into '{}'", path.string()));
  }
}

void write_png(vtkImageData* image, const fs::path& path, int dpi, bool overwrite)
{
  if (fs::exists(path) && !overwrite)
    throw FigureFileError(fmt::format("'{}' already exists; pass --overwrite to replace it",
                                  path.string()));
  const fs::path temp = temporary_beside(path);
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->SetInputData(image);
  writer->SetFileName(temp.c_str());
  writer->Write();
  std::error_code error;
  try
  {
    if (writer->GetErrorCode() != 0)
      throw FigureFileError(fmt::format("cannot write '{}' (disk full or no permission?)", path.string()));
    if (dpi > 0)
      add_resolution(temp, dpi);
  }
  catch (...)
  {
    fs::remove(temp, error);
    throw;
  }
  move_into_place(temp, path, overwrite);
}
} // namespace shearbox::figure

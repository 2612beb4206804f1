#include "io/atomic_file.hpp"

#include "util/error.hpp"
#include "util/sync_to_disk.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <system_error>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;

/// `<path>.partial-<pid>-<n>`: the pid keeps processes apart, the counter the writers of one
/// process (two threads may write the same target).
fs::path temporary_path(const fs::path& path)
{
  static std::atomic<std::uint64_t> next_number{ 0 };
  fs::path temp = path;
  temp += fmt::format(".partial-{}-{}", ::getpid(), next_number.fetch_add(1));
  return temp;
}
} // namespace

void check_target(const fs::path& path, bool overwrite)
{
  std::error_code ignored;
  const fs::file_status status = fs::symlink_status(path, ignored);
  if (fs::is_directory(status))
    throw ResultsFileError(fmt::format("{} is a directory, not a results file", path.string()));
  if (fs::exists(status) && !overwrite)
    throw ResultsFileError(
      fmt::format("{} already exists; pass --overwrite to replace it", path.string()));
  const fs::path directory = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(directory, ignored))
    throw ResultsFileError(fmt::format(
      "cannot write {}: directory {} does not exist", path.string(), directory.string()));
}

void write_atomically(const fs::path& path,
                      bool overwrite,
                      const std::function<void(const fs::path&)>& write_temp)
{
  check_target(path, overwrite);
  std::error_code ignored;
  const fs::path temp = temporary_path(path);
  const auto fail = [&](const std::string& reason)
  {
    fs::remove(temp, ignored);
    return ResultsFileError(fmt::format("cannot write {}: {}", path.string(), reason));
  };
  try
  {
    write_temp(temp);
    sync_to_disk(temp);
    fs::rename(temp, path);
    // The rename itself reaches the disk with the directory: after a power cut the name points
    // at the old file or the new one, never at nothing.
    sync_to_disk(path.has_parent_path() ? path.parent_path() : fs::path("."));
  }
  catch (const fs::filesystem_error& error)
  {
    throw fail(error.code().message());
  }
  catch (const std::exception& error)
  {
    throw fail(error.what());
  }
}

void write_text_file(const fs::path& file_path, const std::string& text)
{
  // The text of strerror, without its buffer shared between threads.
  const auto system_error = [](int number)
  { return std::runtime_error(std::generic_category().message(number)); };
  std::FILE* file = std::fopen(file_path.c_str(), "wb");
  if (file == nullptr)
    throw system_error(errno);
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int write_errno = errno;
  if (std::fclose(file) != 0 || !written)
    throw system_error(written ? errno : write_errno);
}
} // namespace shearbox

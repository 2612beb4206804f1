#include "util/sync_to_disk.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <stdexcept>
#include <string>

namespace shearbox
{
void sync_to_disk(const std::filesystem::path& file_path)
{
  const int fd = ::open(file_path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0)
  {
    // The text of strerror, without its buffer shared between threads.
    const std::string reason = std::generic_category().message(errno);
    if (fd >= 0)
      ::close(fd);
    throw std::runtime_error("cannot flush " + file_path.string() + " to disk: " + reason);
  }
  ::close(fd);
}
} // namespace shearbox

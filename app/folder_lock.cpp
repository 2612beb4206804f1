#include "folder_lock.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace shearbox::app
{
FolderLock::FolderLock(std::filesystem::path file, bool shared) : file_(std::move(file))
{
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
  {
    why_ = std::strerror(errno);
    return;
  }
  if (::flock(fd_, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) == 0)
    state_ = State::held;
  else if (errno == EWOULDBLOCK)
    state_ = State::busy;
  else
  {
    state_ = State::unsupported;
    why_ = std::strerror(errno);
  }
}

FolderLock::~FolderLock()
{
  if (remove_)
    ::unlink(file_.c_str());
  if (fd_ >= 0)
    ::close(fd_);
}
} // namespace shearbox::app

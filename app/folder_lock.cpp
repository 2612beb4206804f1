#include "folder_lock.hpp"

#include <fmt/format.h>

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

bool FolderLock::refuses(const std::filesystem::path& folder, const char* command) const
{
  switch (state_)
  {
  case State::cannot_open:
    fmt::print(stderr, "error: cannot write into {}: {}\n", folder.string(), why_);
    return true;
  case State::busy:
    fmt::print(stderr, "error: another shearbox {} is writing into {} (it holds {}); wait for it to end, or give "
                       "another --out\n", command, folder.string(), file_.string());
    return true;
  case State::unsupported:
    fmt::print(stderr, "warning: {} cannot be locked here ({}): nothing stops a second {} into it\n", file_.string(),
               why_, command);
    return false;
  case State::held:
    return false;
  }
  return true;
}

FolderLock::~FolderLock()
{
  if (remove_)
    ::unlink(file_.c_str());
  if (fd_ >= 0)
    ::close(fd_);
}
} // namespace shearbox::app

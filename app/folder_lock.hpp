#pragma once
// A lock on a folder a shearbox command writes into (an flock on a file in it), so that a second
// command into the same folder is refused instead of losing or pooling the first one's results.
#include <filesystem>
#include <string>

namespace shearbox::app
{
class FolderLock
{
public:
  enum class State
  {
    held,        ///< ours until the lock goes out of scope
    busy,        ///< another process holds it
    unsupported, ///< the file system takes no locks (some cluster mounts): nothing is held
    cannot_open, ///< the folder cannot be written into
  };
  /// Opens (creating) `file` and locks it, shared or alone, without waiting.
  FolderLock(std::filesystem::path file, bool shared);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  [[nodiscard]] State state() const { return state_; }
  /// Says on stderr what stands in the way of writing into `folder` (an error where it cannot be
  /// written or another `shearbox <command>` holds it, a warning where nothing can be locked) and
  /// whether the command must stop.
  [[nodiscard]] bool refuses(const std::filesystem::path& folder, const char* command) const;
  /// Removes the file when the lock goes, where no other process may hold it (held or
  /// unsupported): a folder that should keep only its results.
  void remove_at_end() { remove_ = state_ == State::held || state_ == State::unsupported; }

private:
  std::filesystem::path file_;
  int fd_ = -1;
  State state_ = State::cannot_open;
  std::string why_;
  bool remove_ = false;
};
} // namespace shearbox::app

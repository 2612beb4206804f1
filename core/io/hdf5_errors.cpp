#include "io/hdf5_errors.hpp"

#include <atomic>

namespace shearbox::hdf5
{
namespace
{
// Why every guard takes one process-wide lock. H5Eset_auto2(H5E_DEFAULT, ...) changes the handler
// of the "current" error stack. In a thread-safe build (H5_HAVE_THREADSAFE, as Debian's libhdf5)
// that stack is per thread (H5E_get_my_stack() reads a pthread key, see src/H5E.c and H5Epkg.h of
// HDF5 1.10), so a swap and its restore touch only their own thread, and a new thread starts
// with the printing handler. Without thread safety there is one stack for the whole process, and
// the library must not be entered by two threads at all. The lock is thus required there and
// costs nothing here: a thread-safe HDF5 lets one thread at a time into the library anyway, and
// its C++ wrapper, which we use, is not covered by HDF5's thread safety. Recursive, so a guarded
// function may call another one.
std::recursive_mutex& hdf5_lock()
{
  static std::recursive_mutex lock;
  return lock;
}

thread_local std::string innermost_reason; // of the last error in this thread's scope
std::atomic<bool> damaged_file_seen{false};

herr_t keep_innermost(unsigned depth, const H5E_error2_t* error, void* /*client*/)
{
  if (depth == 0 && error->desc != nullptr)
    innermost_reason = error->desc;
  return 0;
}

herr_t record_error(hid_t stack, void* /*client*/)
{
  innermost_reason.clear();
  H5Ewalk2(stack, H5E_WALK_UPWARD, keep_innermost, nullptr);
  // A metadata checksum error (a damaged file) is where HDF5 1.10 keeps blocks it cannot free.
  if (innermost_reason.find("checksum") != std::string::npos)
    damaged_file_seen = true;
  return 0;
}
} // namespace

QuietHdf5::QuietHdf5()
  : lock_(hdf5_lock())
{
  // Like H5::Exception::dontPrint(), but keeps the reason; the old handler is restored after.
  H5Eget_auto2(H5E_DEFAULT, &old_function_, &old_data_);
  H5Eset_auto2(H5E_DEFAULT, record_error, nullptr);
  innermost_reason.clear();
}

QuietHdf5::~QuietHdf5()
{
  // The reason is kept; the stack's entries go. A thread that ends with errors on its stack leaks
  // their text otherwise (HDF5 1.10 frees a thread's stack without its entries; LeakSanitizer
  // found it in the test that writes and reads from several threads).
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, old_function_, old_data_);
}

bool library_may_not_close() { return damaged_file_seen; }

std::string describe(const H5::Exception& error)
{
  if (!innermost_reason.empty())
    return innermost_reason;
  return error.getFuncName() + ": " + error.getDetailMsg();
}
} // namespace shearbox::hdf5

#pragma once
// HDF5 errors in shearbox's terms. The library prints its error stack to stderr by default and the
// C++ exception only says which call failed ("H5Fopen failed"), so shearbox uses HDF5 only inside
// a QuietHdf5 scope: it replaces the printing by keeping the innermost reason ("truncated file:
// eof = ...") for describe(), and lets one thread at a time in.
#include <H5Cpp.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace shearbox::hdf5
{
/// A problem with the content of a file being read; the reader adds the file name.
class FileProblem : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// While alive, this thread holds shearbox's process-wide HDF5 lock and HDF5 errors are recorded
/// instead of printed. Nestable; the previous error handler is restored at the end.
class QuietHdf5
{
public:
  QuietHdf5();
  ~QuietHdf5();
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

private:
  std::unique_lock<std::recursive_mutex> lock_; // first: taken before the swap, freed after
  H5E_auto2_t old_function_ = nullptr;
  void* old_data_ = nullptr;
};

/// True once a file failed with a metadata checksum error (a damaged file). HDF5 1.10 then keeps
/// blocks it cannot free, and its own closing at exit loops and prints "infinite loop closing
/// library" and a screenful of letters after the clear error shearbox gave: the command line ends
/// without that closing then (every file is closed by then anyway).
bool library_may_not_close();

/// The innermost reason HDF5 gave for `error` in this thread's QuietHdf5 scope, or else the
/// failed call and the exception's message.
std::string describe(const H5::Exception& error);
} // namespace shearbox::hdf5

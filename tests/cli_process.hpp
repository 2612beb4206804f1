#pragma once
// Running the real `shearbox` executable from a test: a fresh temporary directory, the command
// line quoted for /bin/sh, stdout, stderr and the exit code captured.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace shearbox::test_support
{
namespace fs = std::filesystem;

struct Outcome
{
  int exit_code = -1;
  std::string out; ///< stdout
  std::string err; ///< stderr
  double seconds = 0.0;
};

inline std::string read_file(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return { std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
}

/// Appends a space and `text` in single quotes for /bin/sh to `command`.
inline void append_quoted(std::string& command, const std::string& text)
{
  command += " '";
  for (char c : text)
    command += c == '\'' ? std::string("'\\''") : std::string(1, c);
  command += '\'';
}

/// Whether `text` contains every one of `parts`; names the missing one and shows the text if not.
inline ::testing::AssertionResult mentions(const std::string& text, const std::vector<std::string>& parts)
{
  for (const std::string& part : parts)
    if (text.find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "'" << part << "' not in:\n" << text;
  return ::testing::AssertionSuccess();
}

/// A fresh directory, removed with the object.
class TempDir
{
public:
  TempDir()
  {
    std::random_device random;
    path_ = fs::temp_directory_path() /
            ("shearbox_cli_" + std::to_string(random()) + "_" + std::to_string(random()));
    fs::create_directories(path_);
  }
  ~TempDir()
  {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] fs::path operator/(const std::string& name) const { return path_ / name; }

private:
  fs::path path_;
};

/// Runs `[environment] shearbox args...` in `dir` (environment e.g. "env -u DISPLAY") with stdout and stderr captured to files there.
inline Outcome run_shearbox(const fs::path& dir, const std::vector<std::string>& args,
                        const std::string& environment = "")
{
  const fs::path out = dir / ".stdout", err = dir / ".stderr";
  std::string command = "cd";
  append_quoted(command, dir.string());
  command += " && " + environment;
  append_quoted(command, SHEARBOX_BINARY);
  for (const std::string& a : args)
    append_quoted(command, a);
  command += " >";
  append_quoted(command, out.string());
  command += " 2>";
  append_quoted(command, err.string());
  command += " </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  Outcome o;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_file(out);
  o.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return o;
}

/// Shown after a failed expectation on an Outcome.
inline std::string shown(const Outcome& o)
{
  return "exit " + std::to_string(o.exit_code) + "\n--- stdout:\n" + o.out + "\n--- stderr:\n" +
         o.err;
}

} // namespace shearbox::test_support

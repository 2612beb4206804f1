#include "terminal_progress.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <unistd.h>

namespace shearbox::app
{
namespace
{
std::string clock_text(double seconds)
{
  if (seconds < 0)
    return "--:--";
  const auto s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}h{:02}m", s / 3600, (s / 60) % 60) : fmt::format("{:02}:{:02}", s / 60, s % 60);
}
} // namespace

TerminalProgress::TerminalProgress(bool quiet, const std::atomic<bool>* stop_flag)
  : quiet_(quiet), terminal_(isatty(STDERR_FILENO) != 0), stop_flag_(stop_flag)
{
}

TerminalProgress::~TerminalProgress() { end_line(); }

void TerminalProgress::end_line()
{
  if (line_open_)
    fmt::print(stderr, "\n");
  line_open_ = false;
}

void TerminalProgress::on_message(const std::string& text)
{
  end_line();
  fmt::print(stderr, "{}\n", text);
}

void TerminalProgress::on_progress(const Progress& p)
{
  if (quiet_)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (!terminal_ && now - last_line_ < std::chrono::seconds(10))
    return;
  last_line_ = now;
  std::string where = p.stage == "shear"
                        ? fmt::format("{:5.2f}/{:.2f} mm", p.shear_displacement * 1e3, p.target_displacement * 1e3)
                        : fmt::format("t {:.4f} s", p.time);
  if (p.escaped_grains > 0)
    where += fmt::format("  {} lost", p.escaped_grains);
  const std::string line = fmt::format(
    "[{:<13}] {}  sigma_n {:7.2f} kPa  tau {:7.2f} kPa  step {}  {:.0f} steps/s  ETA {}", p.stage,
    where, p.normal_stress / 1e3, p.shear_stress / 1e3, p.step, p.steps_per_second, clock_text(p.eta_seconds));
  if (terminal_)
  {
    fmt::print(stderr, "\r{:<110}", line);
    std::fflush(stderr);
    line_open_ = true;
  }
  else
    fmt::print(stderr, "{}\n", line);
}
} // namespace shearbox::app

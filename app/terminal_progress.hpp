#pragma once
// Prints a run's progress: one updating line on a terminal, a line every few seconds otherwise.
#include "protocol/run_observer.hpp"

#include <atomic>
#include <chrono>

namespace shearbox::app
{
class TerminalProgress : public RunObserver
{
public:
  explicit TerminalProgress(bool quiet, const std::atomic<bool>* stop_flag);
  ~TerminalProgress() override;
  void on_message(const std::string& text) override;
  void on_progress(const Progress& p) override;
  bool stop_requested() override { return stop_flag_ && stop_flag_->load(); }

private:
  void end_line();
  bool quiet_;
  bool terminal_;
  bool line_open_ = false;
  const std::atomic<bool>* stop_flag_;
  std::chrono::steady_clock::time_point last_line_{};
};
} // namespace shearbox::app

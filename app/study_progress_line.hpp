#pragma once
// How a running study reads on one line: cases done and failed, the running ones, the time
// spent and left (shared by `shearbox study` and `shearbox gap`).
#include "study/study_runner.hpp"

#include <string>

namespace shearbox::app
{
/// "45 s", "12 min", "2h05"; "?" for a negative (unknown) time.
std::string duration(double seconds);
std::string progress_line(const StudyProgress& p);
} // namespace shearbox::app

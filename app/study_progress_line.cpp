#include "study_progress_line.hpp"

#include <fmt/format.h>

#include <cmath>

namespace shearbox::app
{
std::string duration(double seconds)
{
  if (seconds < 0)
    return "?";
  const long s = std::lround(seconds);
  if (s < 120)
    return fmt::format("{} s", s);
  if (s < 7200)
    return fmt::format("{} min", (s + 30) / 60);
  const long minutes = (s + 30) / 60; // rounded once, so that 2 h 59 min 30 s reads 3h00, not 2h60
  return fmt::format("{}h{:02d}", minutes / 60, minutes % 60);
}

std::string progress_line(const StudyProgress& p)
{
  std::string running;
  for (const RunningCase& r : p.running)
    running += fmt::format("{}{} ({})", running.empty() ? "" : ", ", r.name,
                           r.stage == "shear" ? fmt::format("shear {:.0f} %", 100 * r.fraction)
                                              : (r.stage.empty() ? std::string("starting") : r.stage));
  return fmt::format("{}/{} complete, {} failed; {} running{}{}; {} elapsed, {} left", p.complete, p.total, p.failed,
                     p.running.size(), running.empty() ? "" : ": ", running, duration(p.elapsed_seconds),
                     duration(p.eta_seconds));
}

} // namespace shearbox::app

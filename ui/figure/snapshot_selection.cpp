#include "figure/snapshot_selection.hpp"

#include "figure/figure_request.hpp"

#include <fmt/format.h>

#include <cmath>

namespace shearbox::figure
{
std::vector<const Snapshot*> select_snapshots(const std::vector<Snapshot>& snapshots,
                                              const std::vector<double>& at,
                                              const std::string& file_name)
{
  std::vector<const Snapshot*> shear;
  for (const auto& s : snapshots)
    if (s.stage == "shear")
      shear.push_back(&s);
  if (shear.empty())
    throw FigureError(fmt::format("'{}' holds no snapshots of the shear stage (it was written "
                                  "with an empty test.snapshot_displacements, or the run stopped "
                                  "before shearing)",
                                  file_name));
  if (at.empty())
    return shear;

  std::string existing;
  for (const auto* s : shear)
    existing += fmt::format("{}{:.3g}", existing.empty() ? "" : ", ", 1e3 * s->shear_displacement);
  constexpr double tolerance = 0.05e-3; // m
  std::vector<const Snapshot*> chosen;
  for (double x : at)
  {
    const Snapshot* best = nullptr;
    for (const auto* s : shear)
      if (std::abs(s->shear_displacement - x) <= tolerance &&
          (!best || std::abs(s->shear_displacement - x) < std::abs(best->shear_displacement - x)))
        best = s;
    if (!best)
      throw FigureError(fmt::format("'{}' has no snapshot at {:g} mm; its snapshots are at {} mm "
                                    "of shear displacement",
                                    file_name, 1e3 * x, existing));
    chosen.push_back(best);
  }
  return chosen;
}
} // namespace shearbox::figure

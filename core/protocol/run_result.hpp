#pragma once
// What a direct shear test produces: its parameters, facts about the run, the recorded curve and
// the snapshots. Plain data, so the results file, the GUI and a study runner share it without
// depending on the engine.
#include "io/parameters.hpp"
#include "measure/curve_point.hpp"
#include "measure/snapshot.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace shearbox
{
/// Facts about the run that are not parameters.
struct RunInfo
{
  std::string shearbox_version;
  std::string status;  ///< "complete", "interrupted", "failed: <reason>"
  std::string created; ///< ISO 8601 UTC time of writing
  std::int64_t particle_count = 0;
  double time_step = 0.0;          ///< s
  double critical_time_step = 0.0; ///< s, estimate of the stability limit
  double density_scale = 1.0;      ///< inertial mass multiplier actually used (1 = none)
  std::int64_t threads = 1;
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  double specimen_height = 0.0; ///< m, cap height at the start of shear (h0)
  double solid_volume = 0.0;    ///< m^3
  /// Wall time and steps of generation, equilibration and consolidation: the run's clock and step
  /// count when shear began (0 until then, and in files written before they were kept).
  double preparation_seconds = 0.0;
  std::int64_t preparation_steps = 0;
  /// What the run warned of, one line each, without the "warning: " (empty: nothing): a specimen
  /// off its porosity target, a stage that gave up. Kept with the results, so that a curve whose
  /// specimen is not what its configuration asked for says so wherever it is read.
  std::string warnings;
};

/// Text of lines, such as RunInfo::warnings, split into them.
inline std::vector<std::string> split_lines(const std::string& text)
{
  std::vector<std::string> lines;
  for (std::size_t begin = 0; begin < text.size();)
  {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

/// Text of lines, such as RunInfo::warnings, on one line: "first; second" (for an index or a note).
inline std::string on_one_line(const std::string& text)
{
  std::string line;
  for (const std::string& part : split_lines(text))
    line += (line.empty() ? "" : "; ") + part;
  return line;
}

struct RunResult
{
  Parameters parameters;
  RunInfo info;
  std::vector<CurvePoint> curve;
  std::vector<Snapshot> snapshots;
};
} // namespace shearbox

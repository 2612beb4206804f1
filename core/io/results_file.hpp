#pragma once
// The HDF5 results file (layout in docs/results_format.md). Written to a temporary file beside the
// target and renamed into place only when complete, so an interrupted run never leaves a corrupt or
// half-overwritten result; an existing result is replaced only when asked to.
#include "io/parameters.hpp"
#include "measure/curve_point.hpp"
#include "measure/snapshot.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
/// Facts about the run that are not parameters.
struct RunInfo
{
  std::string shearbox_version;
  std::string status;          ///< "complete", "interrupted", "failed: <reason>"
  std::string created;         ///< ISO 8601 UTC time of writing
  std::int64_t particle_count = 0;
  double time_step = 0.0;      ///< s
  double critical_time_step = 0.0; ///< s, estimate of the stability limit
  double density_scale = 1.0;  ///< inertial mass multiplier actually used (1 = none)
  std::int64_t threads = 1;
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  double specimen_height = 0.0; ///< m, cap height at the start of shear (h0)
  double solid_volume = 0.0;    ///< m^3
};

struct RunResult
{
  Parameters parameters;
  RunInfo info;
  std::vector<CurvePoint> curve;
  std::vector<Snapshot> snapshots;
};

/// Writes `result` to `path` atomically (temp file + rename). Throws ResultsFileError if `path`
/// exists and `overwrite` is false, or if writing fails (the temp file is removed then).
void write_results(const std::filesystem::path& path, const RunResult& result, bool overwrite);

/// Reads a results file written by write_results. Throws ResultsFileError naming the file and the
/// problem (missing, not HDF5, not a shearbox file, missing dataset, inconsistent sizes).
RunResult read_results(const std::filesystem::path& path);

/// Writes the curve as CSV (same atomic rule). Columns start with
/// shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,vertical_displacement_mm.
void write_curves_csv(const std::filesystem::path& path, const std::vector<CurvePoint>& curve,
                      bool overwrite);
} // namespace shearbox

#pragma once
// The shear stage of the curve as CSV in laboratory units (mm, kPa), for spreadsheets and quick
// plots; the exact values are in the results file.
#include "measure/curve_point.hpp"

#include <filesystem>
#include <vector>

namespace shearbox
{
/// Writes the curve as CSV atomically, with the overwrite rule of write_results. Columns start
/// with shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,vertical_displacement_mm.
void write_curves_csv(const std::filesystem::path& path,
                      const std::vector<CurvePoint>& curve,
                      bool overwrite);

/// Reads a file written by write_curves_csv back into shear-stage points (SI units; columns it
/// does not have read as zero). Throws ResultsFileError naming the file and the line.
std::vector<CurvePoint> read_curves_csv(const std::filesystem::path& path);
} // namespace shearbox

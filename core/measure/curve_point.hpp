#pragma once
// One row of the recorded time series of a direct shear test.
#include "measure/stage.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace shearbox
{
struct CurvePoint
{
  std::int64_t step = 0;
  double time = 0.0;                  ///< s
  int stage = 0;                      ///< index into stage_names()
  double shear_displacement = 0.0;    ///< m, lower box displacement since start of shear
  double shear_stress = 0.0;          ///< Pa, eq. (2): F_s / (B (L - d)), on the upper box
  double normal_stress = 0.0;         ///< Pa, eq. (1): F_N / (B (L - d)), on the cap
  double vertical_displacement = 0.0; ///< m, cap rise since the start of shear (+ = dilation)
  double shear_strain = 0.0;          ///< -, d / h0 (h0 specimen height at start of shear)
  double volumetric_strain = 0.0;     ///< -, dh / h0 (+ = dilation)
  double porosity = 0.0;              ///< -, 1 - V_solid / (L B h)
  double coordination_number = 0.0;   ///< -, 2 x grain contacts / grains (clumps as one)
  double unbalanced_ratio = 0.0;      ///< -, mean |net force| / mean |contact force|
  double kinetic_energy = 0.0;        ///< J, translational + rotational
  double cap_height = 0.0;            ///< m, cap position above the box floor
  double lower_box_shear_stress = 0.0; ///< Pa, the same from the lower box reaction (a check)
  std::int64_t escaped_grains = 0;    ///< grains removed after leaving through the box gap
};

/// Column names and units of the series, in the order of curve_column().
struct CurveColumn
{
  const char* name;
  const char* unit;
  const char* doc;
  /// A column added after files were first written: a file without it reads as zeros.
  bool absent_reads_as_zero = false;
};
const std::vector<CurveColumn>& curve_columns();
/// Value of column `index` of `point` (same order as curve_columns()).
double curve_column(const CurvePoint& point, std::size_t index);
/// Sets column `index` of `point` (used when reading a results file).
void set_curve_column(CurvePoint& point, std::size_t index, double value);
} // namespace shearbox

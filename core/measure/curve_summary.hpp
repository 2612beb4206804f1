#pragma once
// The numbers a geotechnical engineer reads off a direct shear curve.
#include "measure/curve_point.hpp"

#include <vector>

namespace shearbox
{
struct CurveSummary
{
  bool has_shear = false;
  double initial_porosity = 0.0;    ///< at the first point of the shear stage
  double peak_shear_stress = 0.0;   ///< Pa
  double peak_displacement = 0.0;   ///< m, where the peak occurs
  double peak_stress_ratio = 0.0;   ///< tau / sigma_n at the peak
  double residual_shear_stress = 0.0; ///< Pa, mean over the last `residual_fraction` of the shear
  double residual_stress_ratio = 0.0;
  double mean_normal_stress = 0.0;  ///< Pa, over the shear stage
  /// Largest |sigma_n - mean| / mean over the recorded shear points: how steadily the servo held.
  double max_normal_stress_excursion = 0.0;
  double max_contraction = 0.0;     ///< m, largest cap descent (>= 0)
  double max_contraction_displacement = 0.0; ///< m
  double max_dilation = 0.0;        ///< m, largest cap rise above the start of shear (>= 0)
  /// The steepest rise of the cap against the shear displacement, dv/du (tan of the dilatancy
  /// angle psi), as the least-squares slope over a window of `rate_window` of the sheared distance;
  /// negative if the specimen only contracts.
  double max_dilation_rate = 0.0;
  double max_dilation_rate_displacement = 0.0; ///< m, the middle of that window
  double final_vertical_displacement = 0.0; ///< m
  double final_shear_displacement = 0.0;    ///< m
};

/// Summarizes the shear-stage points of `curve`. The residual is the mean over the last
/// `residual_fraction` of the sheared distance; the dilation rate is fitted over windows of
/// `rate_window` of it (wide enough to average out the grain-scale jitter of the cap).
CurveSummary summarize_curve(const std::vector<CurvePoint>& curve, double residual_fraction = 0.2,
                             double rate_window = 0.1);
} // namespace shearbox

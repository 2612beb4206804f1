#pragma once
// The speed check of a study: its "speed" cases (the calibration test at another shear velocity,
// on the calibration's packings) set beside the calibration cases (figure "5") of the same normal
// stress and packing seeds, so that a study that shears faster than the reference shows that the
// speed leaves its answer within the replicate scatter.
#include "study/claims.hpp"
#include "study/study_results.hpp"

#include <vector>

namespace shearbox
{
struct SpeedComparison
{
  double normal_stress = 0.0;                                   ///< Pa
  double grain_scale = 1.0;                                     ///< specimen.scale of both sides
  double check_velocity = 0.0, calibration_velocity = 0.0;      ///< m/s
  std::size_t check_cases = 0, calibration_cases = 0;
  /// Means of the check's cases minus means of the calibration's (tau / sigma_n, tau / sigma_n, m).
  double peak_difference = 0.0, residual_difference = 0.0, dilation_difference = 0.0;
  /// Two standard deviations of a difference of such means; 0 without replicate scatter.
  double peak_limit = 0.0, residual_limit = 0.0, dilation_limit = 0.0;

  /// Every difference within its limit (false where there is no scatter to judge by).
  [[nodiscard]] bool within() const;
};

/// One comparison per normal stress, grain scale and speed of the speed cases at which the
/// calibration has complete cases, lowest first. The calibration cases taken are those on the
/// check's packing seeds where there are any (a paired comparison), else all of that stress and
/// scale.
std::vector<SpeedComparison> compare_speeds(const std::vector<CaseResult>& cases, const Scatter& scatter);
} // namespace shearbox

#pragma once
// The ten claims of the reference study (resources/reference/claims.md), each judged from a
// study's results by a stated criterion: "holds", "does not hold" or "not run" (the study lacks the
// cases). Differences count only where they exceed the replicate scatter of the calibration cases.
#include "io/lab_reference.hpp"
#include "protocol/run_result.hpp"
#include "study/study_results.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace shearbox
{
struct ClaimVerdict
{
  int claim = 0;
  std::string statement; ///< the claim, shortly
  std::string verdict;   ///< "holds", "does not hold", "not run"
  std::string criterion; ///< how the verdict is decided, in words
  std::vector<std::pair<std::string, double>> evidence; ///< the numbers it came from
  std::vector<std::string> findings; ///< each part of the criterion and whether it held
};

/// The replicate scatter: the pooled standard deviation of each curve number over the packing
/// seeds of the calibration cases (figure "5") at each normal stress and grain scale; 0 where
/// there are none.
struct Scatter
{
  double peak = 0.0, residual = 0.0, softening = 0.0; ///< tau / sigma_n
  double peak_displacement = 0.0;                     ///< m
  double contraction = 0.0, dilation = 0.0;           ///< m (max contraction, final vertical displacement)
  double dilation_rate = 0.0;
  int replicate_groups = 0;  ///< normal stresses (and scales) with two or more complete seeds
  std::vector<double> scales; ///< the grain scales (specimen.scale) of those groups, ascending
};
/// With `scale`, only the calibration cases at that grain scale.
Scatter replicate_scatter(const std::vector<CaseResult>& cases, std::optional<double> scale = std::nullopt);

/// Grain scales as a reader writes them: "x1, x3".
std::string scales_text(const std::vector<double>& scales);

/// How much tau / sigma_n wanders about its own 1 mm running mean over the shear (its RMS): the
/// fluctuation the reference sees grow with larger grains.
double stress_ratio_fluctuation(const std::vector<CurvePoint>& curve);

/// Mohr-Coulomb fit tau = c + sigma tan(phi) to the (sigma_n, tau) points, least squares, with the
/// standard errors of c and phi from the scatter of the points about the line (0 when only two).
struct EnvelopeFit
{
  double cohesion = 0.0, cohesion_error = 0.0; ///< Pa
  double friction_angle = 0.0, friction_angle_error = 0.0; ///< degrees
  int points = 0;
};
EnvelopeFit fit_envelope(const std::vector<std::pair<double, double>>& sigma_tau);

/// Claim 9 (force chains) from the snapshots of 160 kPa calibration runs; judge_claims gives it
/// those its cases kept in results.h5.
ClaimVerdict judge_force_chains(const std::vector<const RunResult*>& runs);

/// The verdicts on claims 1 to 10. Claims 9 and 10 read the snapshots of the 160 kPa calibration
/// cases' results.h5.
std::vector<ClaimVerdict> judge_claims(const std::vector<CaseResult>& cases, const std::vector<LabPeak>& lab);
} // namespace shearbox

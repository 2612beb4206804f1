#pragma once
// The named features of a direct shear curve that a gap diagnosis compares between lab and model:
// computed the same way from both, on the curve smoothed over a short window, so that the
// sampling and the reading noise of either side do not decide the comparison.
#include <string>
#include <vector>

namespace shearbox
{
enum class FeatureCurve
{
  Stress,  ///< read off the stress-displacement curve
  Dilation ///< read off the vertical displacement
};

struct FeatureSpec
{
  std::string name;
  std::string unit;
  std::string doc;
  FeatureCurve curve;
  /// false: derived from other features (softening = peak - residual), shown but not fitted, so
  /// that no difference is counted twice.
  bool fitted;
};

/// In order; FeatureValues hold one value per spec.
const std::vector<FeatureSpec>& feature_specs();
/// The index of the feature called `name`; throws std::out_of_range.
std::size_t feature_index(const std::string& name);

/// Values in the specs' units (mm, kPa/mm, -); NaN where the data do not give it.
using FeatureValues = std::vector<double>;

/// One test's shear stage in SI units: displacement from the start of shear (m), shear stress
/// (Pa), vertical displacement (m, + = dilation), at its normal stress (Pa).
struct ShearCurve
{
  std::vector<double> shear_displacement, shear_stress, vertical_displacement;
  double normal_stress = 0.0;
};

/// The features of `curve` up to the shear displacement `up_to` (m; <= 0: all of it).
FeatureValues curve_features(const ShearCurve& curve, double up_to = 0.0);

/// The features an envelope point gives: the peak stress ratio, and the residual if known (Pa;
/// < 0: unknown); the rest NaN.
FeatureValues envelope_point_features(double normal_stress, double peak_shear_stress,
                                      double residual_shear_stress);
} // namespace shearbox

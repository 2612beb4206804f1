#include "gap/curve_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace shearbox
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t grid_points = 201;     // the smoothed curve's samples over the compared range
constexpr double smoothing_window = 0.04;     // of the compared range: 0.2 mm over 5 mm
constexpr double residual_fraction = 0.2;     // the residual is the mean over the last fifth
constexpr double rate_window = 0.1;           // dilation rate: least-squares slope over a tenth
constexpr double early_fraction = 0.2;        // the strength mobilised early on: at a fifth of the range

enum Feature : std::size_t
{
  InitialStiffness,
  PeakRatio,
  PeakDisplacement,
  Softening,
  ResidualRatio,
  MaxContraction,
  DilationRate,
  FinalVertical,
  EarlyRatio,
  LateDilationRate,
  Count
};

/// `y` at each grid displacement from a least-squares line through the raw points within half a
/// window of it (a local linear fit: unbiased on straight stretches and at the ends, unlike a
/// moving average); where fewer than three are that close, the line between the readings either
/// side (a coarsely sampled lab curve is read as a polyline, not as steps).
std::vector<double> smoothed(const std::vector<double>& u, const std::vector<double>& y,
                             const std::vector<double>& grid, double half_window)
{
  std::vector<double> out(grid.size());
  std::size_t first = 0;
  for (std::size_t g = 0; g < grid.size(); ++g)
  {
    while (first < u.size() && u[first] < grid[g] - half_window)
      ++first;
    double su = 0, sy = 0, suu = 0, suy = 0;
    std::size_t n = 0;
    for (std::size_t k = first; k < u.size() && u[k] <= grid[g] + half_window; ++k)
    {
      const double x = u[k] - grid[g];
      su += x;
      sy += y[k];
      suu += x * x;
      suy += x * y[k];
      ++n;
    }
    const double spread = double(n) * suu - su * su;
    if (n >= 3 && spread > 0.0)
      out[g] = (sy * suu - su * suy) / spread; // the line's value at x = 0
    else // readings sparser than the window: the straight line between the two either side
    {
      const std::size_t k = std::size_t(std::lower_bound(u.begin(), u.end(), grid[g]) - u.begin());
      if (k == 0)
        out[g] = y.front();
      else if (k == u.size())
        out[g] = y.back();
      else if (u[k] > u[k - 1])
        out[g] = y[k - 1] + (y[k] - y[k - 1]) * (grid[g] - u[k - 1]) / (u[k] - u[k - 1]);
      else
        out[g] = y[k];
    }
  }
  return out;
}
/// The least-squares slope of y against x over the samples first..last.
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first, std::size_t last)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = double(last - first + 1);
  for (std::size_t g = first; g <= last; ++g)
  {
    sx += x[g];
    sy += y[g];
    sxx += x[g] * x[g];
    sxy += x[g] * y[g];
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}
} // namespace

const std::vector<FeatureSpec>& feature_specs()
{
  static const std::vector<FeatureSpec> specs{
    {"initial_stiffness", "kPa/mm", "secant slope of the shear stress up to half the peak",
     FeatureCurve::Stress, true},
    {"peak_stress_ratio", "-", "largest shear stress over the normal stress", FeatureCurve::Stress, true},
    {"peak_displacement", "mm", "shear displacement at the peak", FeatureCurve::Stress, true},
    {"softening", "-", "peak minus residual stress ratio (post-peak loss of strength)",
     FeatureCurve::Stress, false},
    {"residual_stress_ratio", "-", "mean shear stress over the last fifth of the shear, over the normal stress",
     FeatureCurve::Stress, true},
    {"max_contraction", "mm", "largest descent of the cap below its height at the start of shear",
     FeatureCurve::Dilation, true},
    {"dilation_rate", "-", "steepest rise of the cap against the shear displacement, tan(psi)",
     FeatureCurve::Dilation, true},
    {"final_vertical_displacement", "mm", "cap rise at the end of the compared shear",
     FeatureCurve::Dilation, true},
    {"early_stress_ratio", "-", "shear over normal stress at a fifth of the compared shear (how fast strength is mobilised)",
     FeatureCurve::Stress, true},
    {"late_dilation_rate", "-", "least-squares slope of the cap over the last fifth of the shear (how far from a critical state)",
     FeatureCurve::Dilation, true},
  };
  return specs;
}

std::size_t feature_index(const std::string& name)
{
  const auto& specs = feature_specs();
  for (std::size_t k = 0; k < specs.size(); ++k)
    if (specs[k].name == name)
      return k;
  throw std::out_of_range("no curve feature '" + name + "'");
}

FeatureValues curve_features(const ShearCurve& curve, double up_to)
{
  FeatureValues f(Count, nan);
  const std::size_t n = curve.shear_displacement.size();
  if (n < 3 || curve.normal_stress <= 0.0)
    return f;
  std::vector<double> u(n), v(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    u[k] = curve.shear_displacement[k] - curve.shear_displacement.front();
    v[k] = curve.vertical_displacement.empty()
             ? 0.0
             : curve.vertical_displacement[k] - curve.vertical_displacement.front();
  }
  const double end = up_to > 0.0 ? std::min(up_to, u.back()) : u.back();
  if (end <= 0.0)
    return f;
  std::vector<double> grid(grid_points);
  for (std::size_t g = 0; g < grid_points; ++g)
    grid[g] = end * double(g) / double(grid_points - 1);
  const double half_window = 0.5 * smoothing_window * end;
  const std::vector<double> tau = smoothed(u, curve.shear_stress, grid, half_window);
  const std::vector<double> dz = smoothed(u, v, grid, half_window);
  const double sigma = curve.normal_stress;

  // The first sample is the smoothing window's average around zero, not the stress at rest.
  std::size_t peak = 0;
  for (std::size_t g = 1; g < grid_points; ++g)
    if (tau[g] > tau[peak])
      peak = g;
  f[PeakRatio] = tau[peak] / sigma;
  f[PeakDisplacement] = 1e3 * grid[peak];
  for (std::size_t g = 0; g <= peak; ++g)
    if (tau[g] >= 0.5 * tau[peak])
    {
      // Interpolated to the crossing, between the previous sample and this one.
      double u_half = grid[g];
      if (g > 0 && tau[g] > tau[g - 1])
        u_half = grid[g - 1] + (0.5 * tau[peak] - tau[g - 1]) / (tau[g] - tau[g - 1]) * (grid[g] - grid[g - 1]);
      if (u_half > 0.0)
        f[InitialStiffness] = 0.5 * tau[peak] / 1e3 / (1e3 * u_half);
      break;
    }
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t g = 0; g < grid_points; ++g)
    if (grid[g] >= (1.0 - residual_fraction) * end)
    {
      sum += tau[g];
      ++count;
    }
  f[ResidualRatio] = sum / double(count) / sigma;
  f[Softening] = f[PeakRatio] - f[ResidualRatio];
  f[EarlyRatio] = tau[std::size_t(std::lround(early_fraction * double(grid_points - 1)))] / sigma;

  if (!curve.vertical_displacement.empty())
  {
    f[MaxContraction] = 1e3 * std::max(0.0, -*std::min_element(dz.begin(), dz.end()));
    f[FinalVertical] = 1e3 * dz.back();
    const std::size_t span = std::max<std::size_t>(2, std::size_t(std::lround(rate_window * (grid_points - 1))));
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a + span < grid_points; ++a)
      best = std::max(best, slope(grid, dz, a, a + span));
    f[DilationRate] = best;
    // Over the same last fifth as the residual stress.
    f[LateDilationRate] = slope(grid, dz, grid_points - 1 - std::size_t(std::lround(residual_fraction * (grid_points - 1))),
                                grid_points - 1);
  }
  return f;
}

FeatureValues envelope_point_features(double normal_stress, double peak_shear_stress,
                                      double residual_shear_stress)
{
  FeatureValues f(Count, nan);
  f[PeakRatio] = peak_shear_stress / normal_stress;
  if (residual_shear_stress >= 0.0)
  {
    f[ResidualRatio] = residual_shear_stress / normal_stress;
    f[Softening] = f[PeakRatio] - f[ResidualRatio];
  }
  return f;
}
} // namespace shearbox

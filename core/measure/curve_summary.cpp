#include "measure/curve_summary.hpp"

#include <algorithm>
#include <cmath>

namespace shearbox
{
namespace
{
constexpr int shear_stage = 3;
}

CurveSummary summarize_curve(const std::vector<CurvePoint>& curve, double residual_fraction)
{
  CurveSummary s;
  std::vector<const CurvePoint*> shear;
  for (const CurvePoint& c : curve)
    if (c.stage == shear_stage)
      shear.push_back(&c);
  if (shear.empty())
    return s;
  s.has_shear = true;
  const CurvePoint* peak = shear.front();
  double normal_sum = 0.0;
  for (const CurvePoint* c : shear)
  {
    if (c->shear_stress > peak->shear_stress)
      peak = c;
    normal_sum += c->normal_stress;
    if (-c->vertical_displacement > s.max_contraction)
    {
      s.max_contraction = -c->vertical_displacement;
      s.max_contraction_displacement = c->shear_displacement;
    }
    s.max_dilation = std::max(s.max_dilation, c->vertical_displacement);
  }
  s.peak_shear_stress = peak->shear_stress;
  s.peak_displacement = peak->shear_displacement;
  s.peak_stress_ratio = peak->normal_stress > 0 ? peak->shear_stress / peak->normal_stress : 0.0;
  s.mean_normal_stress = normal_sum / double(shear.size());
  for (const CurvePoint* c : shear)
    s.max_normal_stress_excursion =
      std::max(s.max_normal_stress_excursion,
               std::abs(c->normal_stress - s.mean_normal_stress) / s.mean_normal_stress);
  s.final_shear_displacement = shear.back()->shear_displacement;
  s.final_vertical_displacement = shear.back()->vertical_displacement;

  const double from = s.final_shear_displacement * (1.0 - residual_fraction);
  double tau = 0.0, sigma = 0.0;
  int n = 0;
  for (const CurvePoint* c : shear)
    if (c->shear_displacement >= from)
    {
      tau += c->shear_stress;
      sigma += c->normal_stress;
      ++n;
    }
  s.residual_shear_stress = tau / n;
  s.residual_stress_ratio = sigma > 0 ? tau / sigma : 0.0;
  return s;
}
} // namespace shearbox

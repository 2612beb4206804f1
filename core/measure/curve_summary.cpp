#include "measure/curve_summary.hpp"

#include <algorithm>
#include <cmath>

namespace shearbox
{
namespace
{
constexpr int shear_stage = 3;
}

CurveSummary summarize_curve(const std::vector<CurvePoint>& curve, double residual_fraction,
                             double rate_window)
{
  CurveSummary s;
  std::vector<const CurvePoint*> shear;
  for (const CurvePoint& c : curve)
    if (c.stage == shear_stage)
      shear.push_back(&c);
  if (shear.empty())
    return s;
  s.has_shear = true;
  s.initial_porosity = shear.front()->porosity;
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

  // Least-squares slope of v(u) over each window [u_k, u_k + w] that the shear covers.
  const double width = rate_window * s.final_shear_displacement;
  bool have_rate = false;
  for (std::size_t k = 0; k < shear.size(); ++k)
  {
    const double u0 = shear[k]->shear_displacement;
    if (u0 + width > s.final_shear_displacement * (1.0 + 1e-9))
      break;
    double su = 0, sv = 0, suu = 0, suv = 0;
    int m = 0;
    for (std::size_t j = k; j < shear.size() && shear[j]->shear_displacement <= u0 + width; ++j)
    {
      const double u = shear[j]->shear_displacement - u0, v = shear[j]->vertical_displacement;
      su += u;
      sv += v;
      suu += u * u;
      suv += u * v;
      ++m;
    }
    const double spread = m * suu - su * su;
    if (m < 3 || spread <= 0.0)
      continue;
    const double slope = (m * suv - su * sv) / spread;
    if (!have_rate || slope > s.max_dilation_rate)
    {
      s.max_dilation_rate = slope;
      s.max_dilation_rate_displacement = u0 + 0.5 * width;
      have_rate = true;
    }
  }
  return s;
}
} // namespace shearbox

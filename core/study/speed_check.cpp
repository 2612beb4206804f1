#include "study/speed_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace shearbox
{
namespace
{
struct Means
{
  double peak = 0.0, residual = 0.0, dilation = 0.0, velocity = 0.0;
};

Means means(const std::vector<const CaseResult*>& group)
{
  Means m;
  for (const CaseResult* c : group)
  {
    const CurveSummary& s = c->record->summary;
    m.peak += s.peak_stress_ratio;
    m.residual += s.residual_stress_ratio;
    m.dilation += s.final_vertical_displacement;
    m.velocity += as_number(c->value("test.shear_velocity"));
  }
  const double n = double(group.size());
  return {m.peak / n, m.residual / n, m.dilation / n, m.velocity / n};
}
} // namespace

bool SpeedComparison::within() const
{
  return peak_limit > 0.0 && std::abs(peak_difference) <= peak_limit && std::abs(residual_difference) <= residual_limit &&
         std::abs(dilation_difference) <= dilation_limit;
}

std::vector<SpeedComparison> compare_speeds(const std::vector<CaseResult>& cases, const Scatter& scatter)
{
  // The speed cases by stress, grain scale and speed (a study may check several speeds), the
  // calibration's by stress and grain scale.
  std::map<std::tuple<double, double, double>, std::vector<const CaseResult*>> checks;
  std::map<std::pair<double, double>, std::vector<const CaseResult*>> calibrations;
  for (const CaseResult& c : cases)
  {
    const double stress = as_number(c.value("test.normal_stress")), scale = as_number(c.value("specimen.scale"));
    if (c.complete() && c.figure == "speed")
      checks[{stress, scale, as_number(c.value("test.shear_velocity"))}].push_back(&c);
    else if (c.complete() && c.figure == "5")
      calibrations[{stress, scale}].push_back(&c);
  }

  std::vector<SpeedComparison> out;
  for (const auto& [at, check] : checks)
  {
    const double stress = std::get<0>(at), scale = std::get<1>(at);
    const auto found = calibrations.find({stress, scale});
    if (found == calibrations.end())
      continue;
    std::vector<const CaseResult*> paired;
    for (const CaseResult* c : found->second)
      if (std::any_of(check.begin(), check.end(), [&](const CaseResult* k)
                      { return as_number(k->value("specimen.seed")) == as_number(c->value("specimen.seed")); }))
        paired.push_back(c);
    const std::vector<const CaseResult*>& calibration = paired.empty() ? found->second : paired;

    const Means a = means(check), b = means(calibration);
    SpeedComparison row;
    row.normal_stress = stress;
    row.grain_scale = scale;
    row.check_velocity = a.velocity;
    row.calibration_velocity = b.velocity;
    row.check_cases = check.size();
    row.calibration_cases = calibration.size();
    row.peak_difference = a.peak - b.peak;
    row.residual_difference = a.residual - b.residual;
    row.dilation_difference = a.dilation - b.dilation;
    // Two standard deviations of a difference of means of n1 and n2 runs.
    const double spread = 2.0 * std::sqrt(1.0 / double(check.size()) + 1.0 / double(calibration.size()));
    row.peak_limit = spread * scatter.peak;
    row.residual_limit = spread * scatter.residual;
    row.dilation_limit = spread * scatter.dilation;
    out.push_back(row);
  }
  return out;
}
} // namespace shearbox

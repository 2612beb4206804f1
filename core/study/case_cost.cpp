#include "study/case_cost.hpp"

#include <algorithm>
#include <cmath>

namespace shearbox
{
double relative_cost(const Parameters& p)
{
  const double d_min = p.real("specimen.scale") * p.real("specimen.diameter_min");
  const double spheres_per_grain =
    p.text("specimen.grain_shape") == "clump" ? double(p.integer("specimen.clump_spheres")) : 1.0;
  const double spheres = spheres_per_grain * expected_grains(p);
  double time_step = p.real("solver.time_step");
  if (time_step <= 0.0)
  {
    // The engine's single-contact critical step of the smallest sphere at a wall, undamped
    // (integrate/time_step.cpp): sqrt(m / k_n) = d sqrt(rho / 3 E*) for its sliding, and
    // sqrt(0.2 k_n / k_s) times that for its turning.
    const double sliding = d_min * std::sqrt(p.real("solver.density_scale") * p.real("material.density") /
                                             (3.0 * p.real("material.emod")));
    time_step = p.real("solver.safety_factor") * sliding *
                std::min(1.0, std::sqrt(0.2 * p.real("material.stiffness_ratio")));
  }
  const double steps = p.real("test.shear_displacement") / (p.real("test.shear_velocity") * time_step);
  return spheres * steps;
}

std::vector<std::size_t> costliest_first(std::vector<std::size_t> cases, const std::function<double(std::size_t)>& cost)
{
  std::vector<std::pair<double, std::size_t>> keyed;
  keyed.reserve(cases.size());
  for (std::size_t k : cases)
    keyed.emplace_back(cost(k), k);
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < keyed.size(); ++i)
    cases[i] = keyed[i].second;
  return cases;
}
} // namespace shearbox

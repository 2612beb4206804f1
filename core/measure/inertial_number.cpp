#include "measure/inertial_number.hpp"

#include <cmath>

namespace shearbox
{
double inertial_number(const Parameters& p, double height)
{
  const double h = height > 0.0 ? height : p.real("box.height");
  const double d = 0.5 * (p.real("specimen.diameter_min") + p.real("specimen.diameter_max")) *
                   p.real("specimen.scale");
  const double rho = p.real("material.density") * p.real("solver.density_scale");
  return p.real("test.shear_velocity") / h * d * std::sqrt(rho / p.real("test.normal_stress"));
}
} // namespace shearbox

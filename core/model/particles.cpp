#include "model/particles.hpp"

#include <numbers>

namespace shearbox
{
void Particles::add(const Vec3& x, double r, double density, double density_scale)
{
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  spin.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(0.0);
  mass.push_back(0.0);
  inv_inertial_mass.push_back(0.0);
  inv_inertial_moment.push_back(0.0);
  set_radius(size() - 1, r, density, density_scale);
}

void Particles::set_radius(std::size_t i, double r, double density, double density_scale)
{
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  radius[i] = r;
  mass[i] = m;
  inv_inertial_mass[i] = 1.0 / (m * density_scale);
  inv_inertial_moment[i] = 1.0 / (0.4 * m * r * r * density_scale);
}
} // namespace shearbox

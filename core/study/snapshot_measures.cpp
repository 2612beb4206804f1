#include "study/snapshot_measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shearbox
{
PlaneFabric force_fabric(const Snapshot& s)
{
  PlaneFabric fabric;
  double total = 0.0;
  for (std::size_t c = 0; c < s.contact_pair.size(); ++c)
  {
    const double f = s.normal_force[c];
    if (!(f > 0.0))
      continue;
    const Vec3& n = s.contact_normal[c];
    fabric.xx += f * n.x() * n.x();
    fabric.zz += f * n.z() * n.z();
    fabric.xz += f * n.x() * n.z();
    total += f;
  }
  if (total > 0.0)
    for (double* v : {&fabric.xx, &fabric.zz, &fabric.xz})
      *v /= total;
  return fabric;
}

double major_direction(const PlaneFabric& f)
{
  // The eigenvector of [[xx, xz], [xz, zz]] of the larger eigenvalue, as an angle from z towards x.
  return 0.5 * std::atan2(2.0 * f.xz, f.zz - f.xx) * 180.0 / std::numbers::pi;
}

double major_force_direction(const Snapshot& s) { return major_direction(force_fabric(s)); }

double strong_force(const Snapshot& s)
{
  std::vector<double> forces;
  for (double f : s.normal_force)
    if (f > 0.0)
      forces.push_back(f);
  if (forces.empty())
    return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(forces.size() - 1));
  std::nth_element(forces.begin(), forces.begin() + k, forces.end());
  return forces[static_cast<std::size_t>(k)];
}

std::size_t loaded_contacts(const Snapshot& s)
{
  return static_cast<std::size_t>(std::count_if(s.normal_force.begin(), s.normal_force.end(), [](double f) { return f > 0.0; }));
}

HalfMotion half_motion(const Snapshot& s, double shear_plane)
{
  HalfMotion m;
  if (s.displacement.size() != s.position.size() || s.position.empty())
    return m;
  double x_low = 1e300, x_high = -1e300;
  for (std::size_t i = 0; i < s.position.size(); ++i)
  {
    const double x0 = s.position[i].x() - s.displacement[i].x();
    x_low = std::min(x_low, x0);
    x_high = std::max(x_high, x0);
  }
  const double third = (x_high - x_low) / 3.0;
  std::size_t lower = 0, upper = 0, middle = 0, outer = 0;
  double middle_dz = 0.0, outer_dz = 0.0;
  for (std::size_t i = 0; i < s.position.size(); ++i)
  {
    const Vec3& d = s.displacement[i];
    const Vec3 start = s.position[i] - d;
    if (start.z() < shear_plane)
    {
      m.lower_dx += d.x(), m.lower_dz += d.z(), ++lower;
      continue;
    }
    m.upper_dx += d.x(), m.upper_dz += d.z(), ++upper;
    if (start.x() > x_low + third && start.x() < x_high - third)
      middle_dz += d.z(), ++middle;
    else
      outer_dz += d.z(), ++outer;
  }
  if (lower > 0)
    m.lower_dx /= double(lower), m.lower_dz /= double(lower);
  if (upper > 0)
    m.upper_dx /= double(upper), m.upper_dz /= double(upper);
  if (middle > 0 && outer > 0)
    m.upper_arch = middle_dz / double(middle) - outer_dz / double(outer);
  return m;
}
} // namespace shearbox

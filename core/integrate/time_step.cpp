#include "integrate/time_step.hpp"

#include <cmath>
#include <limits>

namespace shearbox
{
TimeStepEstimate estimate_time_step(const Particles& particles, const ContactStiffness& stiffness)
{
  TimeStepEstimate best;
  best.critical = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i)
  {
    const double r = particles.radius[i];
    const double kn = stiffness.normal_particle_wall(r);
    const double ks = stiffness.shear(kn);
    const double m = 1.0 / particles.inv_inertial_mass[i];
    const double inertia = 1.0 / particles.inv_inertial_moment[i];
    const double translation = std::sqrt(m / std::max(kn, ks));
    const double rotation = std::sqrt(inertia / (2.0 * ks * r * r));
    const double dt = std::min(translation, rotation);
    if (dt < best.critical)
      best = {dt, kn, m};
  }
  return best;
}
} // namespace shearbox

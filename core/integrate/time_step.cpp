#include "integrate/time_step.hpp"

#include <cmath>
#include <limits>

namespace shearbox
{
TimeStepEstimate estimate_time_step(const SimulationState& state, const ContactStiffness& stiffness)
{
  TimeStepEstimate best;
  best.critical = std::numeric_limits<double>::infinity();
  const Bodies& bodies = state.bodies;
  for (std::size_t i = 0; i < state.spheres.size(); ++i)
  {
    const double r = state.spheres.radius[i];
    const std::uint32_t b = state.spheres.body[i];
    const double kn = stiffness.normal_particle_wall(r);
    const double ks = stiffness.shear(kn);
    const double m = 1.0 / bodies.inv_inertial_mass[b];
    const double inertia = 1.0 / bodies.inv_inertial_moment[b].maxCoeff(); // smallest moment
    const double translation = std::sqrt(m / std::max(kn, ks));
    // A sphere turns under its shear springs only; a clump's member also turns its body by the
    // normal spring at the member's offset from the centre.
    const double arm2 = state.spheres.offset[i].squaredNorm();
    const double rotation = std::sqrt(inertia / (2.0 * (ks * r * r + kn * arm2)));
    const double dt = std::min(translation, rotation);
    if (dt < best.critical)
      best = {dt, kn, m};
  }
  return best;
}
} // namespace shearbox

#include "integrate/time_step.hpp"

#include <cmath>
#include <limits>

namespace shearbox
{
double damped_step_factor(double damping_ratio)
{
  return std::sqrt(1.0 + damping_ratio * damping_ratio) - damping_ratio;
}

TimeStepEstimate estimate_time_step(const SimulationState& state, const ContactStiffness& stiffness,
                                    const DashpotRatios& dashpots)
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
    // At a wall the effective mass is the grain's, so each translational dashpot damps its
    // spring at its own ratio.
    const double translation = std::sqrt(m / std::max(kn, ks)) *
                               damped_step_factor(std::max(dashpots.normal, dashpots.shear));
    // A sphere turns under its shear springs only; a clump's member also turns its body by the
    // normal spring at the member's offset from the centre.
    const double arm2 = state.spheres.offset[i].squaredNorm();
    const double turning_stiffness = 2.0 * (ks * r * r + kn * arm2);
    // The rotation's dashpots: the rolling one (c = 2 eta_r sqrt(I_r k_r), I_r = I + m r^2 as the
    // engine takes it) and the shear one acting at the lever r.
    const double rolling_dashpot =
      2.0 * dashpots.rolling * std::sqrt((inertia + m * r * r) * ks * r * r);
    const double shear_dashpot = 2.0 * dashpots.shear * std::sqrt(m * ks) * r * r;
    const double rotation_ratio =
      (rolling_dashpot + shear_dashpot) / (2.0 * std::sqrt(inertia * turning_stiffness));
    const double rotation =
      std::sqrt(inertia / turning_stiffness) * damped_step_factor(rotation_ratio);
    const double dt = std::min(translation, rotation);
    if (dt < best.critical)
      best = {dt, kn, m};
  }
  return best;
}
} // namespace shearbox

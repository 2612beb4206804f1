#pragma once
#include "contact/contact_geometry.hpp"
#include "contact/tangential_coulomb.hpp"

namespace shearbox
{
/// No rolling resistance.
struct NoRolling
{
  void update(const ContactGeometry&, double, Vec3&) const {}
};

/// PFC rolling resistance linear model, eqs. (4)-(8) of Benmebarek & Movahedi Rad (2023):
/// M_r <- M_r - k_r dtheta_b with k_r = k_s R^2 and dtheta_b the relative bend rotation
/// increment (relative spin without its twist component, times dt); then |M_r| <= mu_r R F_n.
struct RollingLinear
{
  double rolling_friction = 0.0; ///< mu_r

  void update(const ContactGeometry& g, double normal_force, Vec3& moment) const
  {
    TangentialCoulomb::follow_contact_frame(g, moment);
    const Vec3 bend_rate = g.relative_spin - g.relative_spin.dot(g.normal) * g.normal;
    const double rolling_stiffness = g.shear_stiffness * g.effective_radius * g.effective_radius;
    moment -= rolling_stiffness * g.dt * bend_rate;
    const double limit = rolling_friction * g.effective_radius * normal_force;
    const double magnitude2 = moment.squaredNorm();
    if (magnitude2 > limit * limit)
      moment *= limit / std::sqrt(magnitude2);
  }
};
} // namespace shearbox

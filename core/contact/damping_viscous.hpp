#pragma once
#include "contact/contact_geometry.hpp"

#include <cmath>

namespace shearbox
{
/// No dashpots.
struct NoDamping
{
  [[nodiscard]] Vec3 normal(const ContactGeometry&, double) const { return Vec3::Zero(); }
  [[nodiscard]] Vec3 shear(const ContactGeometry&, const Vec3&) const { return Vec3::Zero(); }
};

/// Viscous dashpots in parallel with the springs (PFC linear model F^d, full normal mode):
/// F_dn = -2 beta_n sqrt(m* k_n) v_n n,  F_ds = -2 beta_s sqrt(m* k_s) v_s (off while sliding).
/// For a free binary collision this gives the restitution e = exp(-pi beta / sqrt(1 - beta^2)).
struct ViscousDamping
{
  double normal_ratio = 0.0; ///< beta_n, fraction of critical damping
  double shear_ratio = 0.0;  ///< beta_s

  [[nodiscard]] Vec3 normal(const ContactGeometry& g, double normal_speed) const
  {
    const double c = 2.0 * normal_ratio * std::sqrt(g.effective_mass * g.normal_stiffness);
    return -c * normal_speed * g.normal;
  }
  [[nodiscard]] Vec3 shear(const ContactGeometry& g, const Vec3& tangential_velocity) const
  {
    const double c = 2.0 * shear_ratio * std::sqrt(g.effective_mass * g.shear_stiffness);
    return -c * tangential_velocity;
  }
};
} // namespace shearbox

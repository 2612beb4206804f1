#pragma once
#include "contact/contact_geometry.hpp"
#include "contact/tangential_coulomb.hpp"

namespace shearbox
{
/// No rolling resistance.
struct NoRolling
{
  static constexpr bool has_dashpot = false;
  bool update(const ContactGeometry&, double, Vec3&) const { return false; }
};

/// PFC rolling resistance linear model, eqs. (4)-(8) of Benmebarek & Movahedi Rad (2023):
/// M_r <- M_r - k_r dtheta_b with k_r = k_s R^2 and dtheta_b the relative bend rotation
/// increment (relative spin without its twist component, times dt); then |M_r| <= mu_r R F_n.
struct RollingLinear
{
  static constexpr bool has_dashpot = false;
  double rolling_friction = 0.0; ///< mu_r

  [[nodiscard]] static Vec3 bend_rate(const ContactGeometry& g)
  {
    return g.relative_spin - g.relative_spin.dot(g.normal) * g.normal;
  }
  [[nodiscard]] static double stiffness(const ContactGeometry& g)
  {
    return g.shear_stiffness * g.effective_radius * g.effective_radius;
  }

  /// Updates the spring moment in place; returns true while it is held at its limit.
  bool update(const ContactGeometry& g, double normal_force, Vec3& moment) const
  {
    // Without rolling resistance the limit holds the moment at zero: skip the spring, as
    // TangentialCoulomb::update does without friction.
    if (rolling_friction == 0.0)
    {
      moment.setZero();
      return true;
    }
    TangentialCoulomb::follow_contact_frame(g, moment);
    moment -= stiffness(g) * g.dt * bend_rate(g);
    const double limit = rolling_friction * g.effective_radius * normal_force;
    const double magnitude2 = moment.squaredNorm();
    if (magnitude2 > limit * limit)
    {
      moment *= limit / std::sqrt(magnitude2);
      return true;
    }
    return false;
  }
};

/// The rolling resistance linear model with viscous rolling damping, the "type C" model of Ai,
/// Chen, Rotter & Ooi (2011), Powder Technology 206:269, eqs. (17)-(23): beside the spring,
///   M_d = -eta_r 2 sqrt(I_r k_r) omega_r,   1 / I_r = 1 / (I_1 + m_1 r_1^2) + 1 / (I_2 + m_2 r_2^2)
/// (I_2 -> infinity at a wall), omega_r the relative bend spin; M_d is off while the spring moment
/// is at its limit (their f = 0), as the shear dashpot is off while sliding. It damps rolling
/// oscillations at the fraction eta_r of critical damping without changing the limit moment.
struct RollingLinearDamped
{
  static constexpr bool has_dashpot = true;
  RollingLinear spring;
  double damping_ratio = 0.0; ///< eta_r, fraction of critical rolling damping

  bool update(const ContactGeometry& g, double normal_force, Vec3& moment) const
  {
    return spring.update(g, normal_force, moment);
  }
  /// The damping moment on the first body, given whether the spring is at its limit.
  [[nodiscard]] Vec3 dashpot(const ContactGeometry& g, bool at_limit) const
  {
    if (at_limit)
      return Vec3::Zero();
    const double c = 2.0 * damping_ratio * std::sqrt(g.rolling_inertia * RollingLinear::stiffness(g));
    return -c * RollingLinear::bend_rate(g);
  }
};
} // namespace shearbox

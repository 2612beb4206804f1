#pragma once
// What a contact law needs to know about one contact, computed once per contact per step and
// passed by const& to each slot of the law, and what the law hands back.
#include "contact/contact_history.hpp"
#include "model/vec3.hpp"

namespace shearbox
{
struct ContactGeometry
{
  Vec3 normal = Vec3::Zero();            ///< unit, from j (or the wall) towards i
  double overlap = 0.0;                  ///< m, > 0 in contact
  Vec3 relative_velocity = Vec3::Zero(); ///< m/s, velocity of i relative to j at the contact point
  Vec3 relative_spin = Vec3::Zero();     ///< rad/s, spin of i minus spin of j (0 for a wall)
  /// rad/s, the mean spin of the two bodies about the normal, (w_i + w_j) . n / 2 (a wall does not
  /// spin): the contact frame turns at this rate, and the stored tangential vectors with it.
  double twist_spin = 0.0;
  double effective_radius = 0.0; ///< m, 1/R = 1/R1 + 1/R2 (R2 = infinity at a wall), eq. (6)
  double effective_mass = 0.0;   ///< kg, m1 m2 / (m1 + m2) (m1 at a wall), for dashpots
  /// kg m^2, 1 / (1 / (I1 + m1 r1^2) + 1 / (I2 + m2 r2^2)) (I1 + m1 r1^2 at a wall), for the
  /// rolling dashpot; 0 where the law has none
  double rolling_inertia = 0.0;
  double normal_stiffness = 0.0; ///< N/m, k_n
  double shear_stiffness = 0.0;  ///< N/m, k_s
  double dt = 0.0;               ///< s
};

/// Result of a contact law on particle i (particle j, or the wall, gets the opposite).
struct ContactResult
{
  Vec3 force = Vec3::Zero();  ///< N, total contact force on i (normal + shear + dashpots)
  Vec3 moment = Vec3::Zero(); ///< N m, extra moment on i besides arm x force (rolling)
  double normal_force = 0.0;  ///< N, linear normal force F_n^l (>= 0)
};
} // namespace shearbox

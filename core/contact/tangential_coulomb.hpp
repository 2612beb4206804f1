#pragma once
#include "contact/contact_geometry.hpp"

#include <cmath>

namespace shearbox
{
/// Incremental linear shear spring with a Coulomb limit (PFC linear model):
/// F_s is first rotated into the current tangent plane (keeping its magnitude), then
/// F_s <- F_s - k_s v_s dt, and if |F_s| > mu F_n it is scaled back to mu F_n (sliding).
struct TangentialCoulomb
{
  double friction = 0.0; ///< mu

  /// Updates `shear_force` in place; returns true while sliding.
  bool update(const ContactGeometry& g, const Vec3& tangential_velocity, double normal_force,
              Vec3& shear_force) const
  {
    rotate_into_plane(g.normal, shear_force);
    shear_force -= g.shear_stiffness * g.dt * tangential_velocity;
    const double limit = friction * normal_force;
    const double magnitude2 = shear_force.squaredNorm();
    if (magnitude2 > limit * limit)
    {
      shear_force *= limit / std::sqrt(magnitude2);
      return true;
    }
    return false;
  }

  /// Removes the normal component of a stored tangential vector and restores its length, so the
  /// spring follows the contact plane as the pair rolls over each other.
  static void rotate_into_plane(const Vec3& normal, Vec3& v)
  {
    const double before2 = v.squaredNorm();
    const double off_plane = v.dot(normal);
    v -= off_plane * normal;
    // Restoring the length changes it by (off_plane / |v|)^2 / 2; in a quasi-static step the plane
    // turns by micro-radians and that is below round-off, so the sqrt is only paid when it counts.
    const double removed2 = off_plane * off_plane;
    if (removed2 > 1e-10 * before2)
    {
      const double after2 = before2 - removed2;
      if (after2 > 0.0)
        v *= std::sqrt(before2 / after2);
    }
  }
};
} // namespace shearbox

#pragma once
#include "contact/contact_geometry.hpp"

#include <cmath>

namespace shearbox
{
/// Incremental linear shear spring with a Coulomb limit (PFC linear model):
/// F_s is first turned with the contact frame (into the current tangent plane keeping its
/// magnitude, and about the normal by the mean spin), then F_s <- F_s - k_s v_s dt, and if
/// |F_s| > mu F_n it is scaled back to mu F_n (sliding).
struct TangentialCoulomb
{
  double friction = 0.0; ///< mu

  /// Updates `shear_force` in place; returns true while sliding.
  bool update(const ContactGeometry& g, const Vec3& tangential_velocity, double normal_force,
              Vec3& shear_force) const
  {
    // A frictionless contact (the reference's smooth walls) carries no shear: the limit would
    // scale the spring to a zero vector, whose signed zeros the force sum drops, so skipping
    // the spring gives the same force to the bit (sweep_lanes.hpp does the same).
    if (friction == 0.0)
    {
      shear_force.setZero();
      return true;
    }
    follow_contact_frame(g, shear_force);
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

  /// Turns a stored tangential vector with the contact frame (Cundall & Strack 1979; PFC): into the
  /// new tangent plane as the pair rolls over each other, then about the normal by the pair's mean
  /// spin about it, so a pair spinning rigidly about its normal carries its springs along.
  static void follow_contact_frame(const ContactGeometry& g, Vec3& v)
  {
    rotate_into_plane(g.normal, v);
    turn_about_normal(g.normal, g.twist_spin * g.dt, v);
  }

  /// Rotates v (in the plane normal to `normal`) by `angle` about `normal`: v cos a + n x v sin a.
  static void turn_about_normal(const Vec3& normal, double angle, Vec3& v)
  {
    if (angle == 0.0)
      return;
    // A step turns the frame by micro-radians: the series are exact to round-off there.
    const double a2 = angle * angle;
    const double c = a2 < 1e-6 ? 1.0 - 0.5 * a2 * (1.0 - a2 / 12.0) : std::cos(angle);
    const double s = a2 < 1e-6 ? angle * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0)) : std::sin(angle);
    v = c * v + s * normal.cross(v);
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

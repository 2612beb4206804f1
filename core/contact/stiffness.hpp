#pragma once
// PFC deformability method ("emod / kratio"): a contact is a beam of area A = pi r^2 and length
// L, so k_n = A E* / L with r = min(R1, R2), L = R1 + R2; at a wall r = R1 and L = R1.
#include <algorithm>
#include <numbers>

namespace shearbox
{
struct ContactStiffness
{
  double emod = 0.0;            ///< E*, Pa
  double stiffness_ratio = 1.0; ///< k_n / k_s

  [[nodiscard]] double normal_particle_particle(double r1, double r2) const
  {
    return normal_particle_particle(r1, r2, 1.0 / (r1 + r2));
  }
  /// The same with 1 / (R1 + R2) given, since the force loop needs it for R_eff as well.
  [[nodiscard]] double normal_particle_particle(double r1, double r2, double inv_sum) const
  {
    const double r = std::min(r1, r2);
    return std::numbers::pi * r * r * emod * inv_sum;
  }
  [[nodiscard]] double normal_particle_wall(double r1) const
  {
    return std::numbers::pi * r1 * emod;
  }
  [[nodiscard]] double shear(double normal) const { return normal / stiffness_ratio; }
};
} // namespace shearbox

#pragma once
// Rigid bodies, as a structure of arrays so the integration sweep streams through memory. A body
// is made of member spheres (state/spheres.hpp); a lone grain is a body with one member at its
// centre. The body frame is the principal frame of inertia, so the inertia tensor is the diagonal
// `inertia` in that frame and I_world = R diag(inertia) R^T with R from `orientation`.
// Orientation only matters for bodies whose members sit off the centre (clumps); for a lone
// sphere nothing depends on it and it stays the identity.
#include "model/quaternion.hpp"
#include "model/vec3.hpp"

#include <cstdint>
#include <vector>

namespace shearbox
{
struct Bodies
{
  std::vector<Vec3> position;    ///< m, centre of mass
  std::vector<Quat> orientation; ///< body frame -> world frame
  std::vector<Vec3> velocity;    ///< m/s, at the half step of the central-difference scheme
  std::vector<Vec3> spin;        ///< rad/s, world frame
  /// kg m^2/s, world frame, at the half step, with the inertial (density-scaled) moments: what a
  /// clump's rotation integrates (integrate/rigid_rotation.hpp). Lone spheres turn by their spin
  /// alone and leave it zero.
  std::vector<Vec3> angular_momentum;
  std::vector<Vec3> force;       ///< N, contact + gravity of the last step (before local damping)
  std::vector<Vec3> torque;      ///< N m, contact moments of the last step
  std::vector<double> mass;      ///< kg, real mass (gravity, energies)
  std::vector<double> inv_inertial_mass; ///< 1/kg, includes density scaling
  std::vector<Vec3> inertia;             ///< kg m^2, principal moments, real mass
  std::vector<Vec3> inv_inertial_moment; ///< 1/(kg m^2), principal, includes density scaling

  [[nodiscard]] std::size_t size() const { return position.size(); }

  /// Calls f(name, unit, array) for every per-body array, so that reordering, saving and loading
  /// cannot forget one.
  template <class F>
  void for_each_field(F&& f)
  {
    f("position", "m", position);
    f("orientation", "-", orientation);
    f("velocity", "m/s", velocity);
    f("spin", "rad/s", spin);
    f("angular_momentum", "kg m^2/s", angular_momentum);
    f("force", "N", force);
    f("torque", "N m", torque);
    f("mass", "kg", mass);
    f("inv_inertial_mass", "1/kg", inv_inertial_mass);
    f("inertia", "kg m^2", inertia);
    f("inv_inertial_moment", "1/(kg m^2)", inv_inertial_moment);
  }
  template <class F>
  void for_each_field(F&& f) const
  {
    const_cast<Bodies*>(this)->for_each_field(
      [&](const char* name, const char* unit, const auto& array) { f(name, unit, array); });
  }
};
} // namespace shearbox

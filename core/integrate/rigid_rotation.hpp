#pragma once
// The rotation of a rigid body whose inertia is not isotropic (a clump, docs/effects.md `shape`),
// in step with the engine's central-difference scheme: the angular momentum L (world frame) lives
// at the half steps like the velocity, the orientation q (body -> world, unit quaternion) at the
// whole steps like the position. One step is the angular-momentum leapfrog of Fincham (1992,
// "Leapfrog rotational algorithms", Molecular Simulation 8:165) in quaternion form, as Yade's
// NewtonIntegrator turns its clumps:
//   L_n = L_{n-1/2} + T dt/2,  q_{n+1/2} = q_n + dt/2 qdot(q_n, I^-1 q_n^-1 L_n),
//   L_{n+1/2} = L_{n-1/2} + T dt,  q_{n+1} = q_n + dt qdot(q_{n+1/2}, I^-1 q_{n+1/2}^-1 L_{n+1/2}),
// q renormalised, qdot(q, w_body) = q (0, w_body) / 2. A sphere (equal moments) needs none of it.
#include "model/quaternion.hpp"
#include "model/vec3.hpp"

namespace shearbox
{
struct RotationStep
{
  Quat orientation;     ///< q_{n+1}
  Vec3 angular_momentum; ///< kg m^2/s, L_{n+1/2}, world frame
  Vec3 spin;            ///< rad/s, world frame, at the half step (what the contacts read)
};

/// dq/dt of an orientation turning at `body_spin` (rad/s, body frame).
inline Quat orientation_rate(const Quat& q, const Vec3& body_spin)
{
  const Quat w(0.0, body_spin.x(), body_spin.y(), body_spin.z());
  Quat rate = q * w;
  rate.coeffs() *= 0.5;
  return rate;
}

/// One step of length dt under the world-frame `torque`, for principal moments
/// `inv_principal_moments` (1 / (kg m^2), body frame).
inline RotationStep rotate_rigid_body(const Quat& orientation, const Vec3& angular_momentum,
                                      const Vec3& torque, const Vec3& inv_principal_moments,
                                      double dt)
{
  auto body_spin = [&](const Quat& q, const Vec3& l)
  { return Vec3((q.conjugate() * l).cwiseProduct(inv_principal_moments)); };
  const Vec3 l_now = angular_momentum + 0.5 * dt * torque;
  Quat half = orientation;
  half.coeffs() += 0.5 * dt * orientation_rate(orientation, body_spin(orientation, l_now)).coeffs();
  half.normalize();
  RotationStep out;
  out.angular_momentum = angular_momentum + dt * torque;
  const Vec3 spin_half = body_spin(half, out.angular_momentum);
  out.orientation = orientation;
  out.orientation.coeffs() += dt * orientation_rate(half, spin_half).coeffs();
  out.orientation.normalize();
  out.spin = half * spin_half;
  return out;
}
} // namespace shearbox

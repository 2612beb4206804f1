// The rotation of non-spherical rigid bodies (clumps) against closed forms: the torque-free
// symmetric top (its spin precesses in the body frame at (I3 - I1)/I1 w3 and its symmetry axis
// about L at |L|/I1, with the kinetic energy kept), second-order convergence of that phase, and
// a sphere spun up by a constant torque turning by T t^2 / (2 I).
#include "integrate/rigid_rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace shearbox;

namespace
{
struct TopRun
{
  double energy_drift;  ///< relative
  double w3_drift;      ///< relative
  double body_phase;    ///< rad, angle of the transverse body spin after the run
  double cone_angle_drift; ///< rad, change of the angle between the symmetry axis and L
  double space_phase;   ///< rad, azimuth of the symmetry axis about L after the run
};

/// A symmetric top I1 = I2 = 1, I3 = 2 kg m^2, body spin (0.3, 0, 1) rad/s at t = 0, run for
/// `seconds` in steps of dt.
TopRun run_top(double dt, double seconds)
{
  const Vec3 inertia(1.0, 1.0, 2.0);
  const Vec3 inv = inertia.cwiseInverse();
  Quat q = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized()));
  const Vec3 w0(0.3, 0.0, 1.0);
  const Vec3 l = q * Vec3(inertia.cwiseProduct(w0));
  auto energy = [&](const Quat& o) { const Vec3 lb = o.conjugate() * l; return 0.5 * lb.dot(lb.cwiseProduct(inv)); };
  const double e0 = energy(q);
  const Vec3 axis0 = q * Vec3::UnitZ();
  const double cone0 = std::acos(axis0.dot(l.normalized()));
  // A fixed frame around L to measure the symmetry axis's azimuth in.
  const Vec3 lz = l.normalized();
  const Vec3 lx = (axis0 - axis0.dot(lz) * lz).normalized();
  const Vec3 ly = lz.cross(lx);
  Vec3 angular_momentum = l;
  const long steps = std::lround(seconds / dt);
  double azimuth = 0.0, last = 0.0;
  for (long k = 0; k < steps; ++k)
  {
    const RotationStep s = rotate_rigid_body(q, angular_momentum, Vec3::Zero(), inv, dt);
    q = s.orientation;
    angular_momentum = s.angular_momentum;
    const Vec3 a = q * Vec3::UnitZ();
    const double now = std::atan2(a.dot(ly), a.dot(lx));
    double step = now - last;
    if (step > std::numbers::pi) step -= 2 * std::numbers::pi;
    if (step < -std::numbers::pi) step += 2 * std::numbers::pi;
    azimuth += step;
    last = now;
  }
  const Vec3 wb = (q.conjugate() * l).cwiseProduct(inv);
  TopRun r;
  r.energy_drift = std::abs(energy(q) - e0) / e0;
  r.w3_drift = std::abs(wb.z() - w0.z()) / w0.z();
  r.body_phase = std::atan2(wb.y(), wb.x());
  r.cone_angle_drift = std::abs(std::acos((q * Vec3::UnitZ()).dot(lz)) - cone0);
  r.space_phase = azimuth;
  return r;
}
} // namespace

TEST(RigidRotation, TheTorqueFreeSymmetricTopPrecessesAtItsClosedFormRates)
{
  // Body frame: the transverse spin turns at Omega = (I3 - I1)/I1 w3 = 1 rad/s, i.e. by 0.5 rad
  // in 0.5 s; space frame: the symmetry axis turns about L at |L|/I1 = sqrt(0.3^2 + 2^2).
  const TopRun r = run_top(1e-4, 0.5);
  EXPECT_LT(r.energy_drift, 1e-8);
  EXPECT_LT(r.w3_drift, 1e-8);
  EXPECT_LT(r.cone_angle_drift, 1e-8);
  // Euler's equations: dw1/dt = -Omega w2, dw2/dt = Omega w1, a turn by +Omega t.
  EXPECT_NEAR(r.body_phase, 0.5, 1e-6);
  EXPECT_NEAR(r.space_phase, std::sqrt(0.09 + 4.0) * 0.5, 1e-6);
}

TEST(RigidRotation, ThePhaseErrorFallsWithTheSquareOfTheStep)
{
  const double exact = std::sqrt(0.09 + 4.0) * 2.0;
  const double coarse = std::abs(run_top(4e-3, 2.0).space_phase - exact);
  const double fine = std::abs(run_top(2e-3, 2.0).space_phase - exact);
  ASSERT_GT(coarse, 1e-9);
  EXPECT_NEAR(coarse / fine, 4.0, 0.6);
}

TEST(RigidRotation, ASphereUnderAConstantTorqueTurnsByHalfAlphaTSquared)
{
  const double i = 2e-9; // kg m^2, a 2 mm sand grain is of this order
  const Vec3 torque(0.0, 0.0, 3e-9);
  Quat q = Quat::Identity();
  Vec3 l = Vec3::Zero();
  const double dt = 1e-4;
  const int steps = 1000;
  RotationStep s;
  for (int k = 0; k < steps; ++k)
  {
    s = rotate_rigid_body(q, l, torque, Vec3::Constant(1.0 / i), dt);
    q = s.orientation;
    l = s.angular_momentum;
  }
  const double t = steps * dt;
  EXPECT_NEAR(l.z(), torque.z() * t, 1e-12 * torque.z() * t);
  EXPECT_NEAR(s.spin.z(), torque.z() * t / i, 1e-9);
  const Eigen::AngleAxisd turned(q);
  EXPECT_NEAR(turned.angle() * turned.axis().z(), 0.5 * torque.z() / i * t * t, 1e-3);
}

#pragma once
// PFC-style servo on the cap, with integral action. The proportional part moves the cap at a
// velocity proportional to the stress error, with the gain chosen so one step would remove a
// fraction `relaxation` of the error if the cap's contacts were the only stiffness (the gain
// follows the contact stiffness under the cap, as PFC's does):
//   v_p = relaxation * A (sigma - sigma_target) / (sum k_n * dt).
// Alone it lags a cap that must keep rising (a dilating specimen): the error that drives the rise
// stays, 6 % of 40 kPa at 0.05 m/s. The integral part removes it: v_i grows by v_p / N each step
// (N = integral_steps), so in steady dilation v_i carries the rise and the error goes to zero.
//   v = clamp(v_p + v_i, +-max_velocity); positive v lifts the cap (too much stress).
// Without any contact the cap approaches at approach_velocity (no faster than max_velocity): the
// protocol sets both to specimen.deposition_velocity while it presses the grown cloud, and to
// test.servo_max_velocity after.
#include <algorithm>

namespace shearbox
{
struct StressServo
{
  double target = 0.0;       ///< Pa
  double relaxation = 0.5;   ///< -
  double max_velocity = 0.05; ///< m/s
  double approach_velocity = 0.05; ///< m/s
  double integral_steps = 0.0; ///< N; 0 = proportional only

  /// The cap velocity; `integral_velocity` (m/s) is the servo's memory, updated in place.
  [[nodiscard]] double velocity(double stress, double area, double stiffness_sum, double dt,
                                double& integral_velocity) const
  {
    if (stiffness_sum <= 0.0) // no contact yet: approach the specimen
      return -std::min(approach_velocity, max_velocity);
    const double proportional = relaxation * area * (stress - target) / (stiffness_sum * dt);
    if (integral_steps > 0.0)
      integral_velocity =
        std::clamp(integral_velocity + proportional / integral_steps, -max_velocity, max_velocity);
    return std::clamp(proportional + integral_velocity, -max_velocity, max_velocity);
  }
  /// Proportional only (no memory).
  [[nodiscard]] double velocity(double stress, double area, double stiffness_sum, double dt) const
  {
    double none = 0.0;
    return StressServo{target, relaxation, max_velocity, approach_velocity, 0.0}.velocity(
      stress, area, stiffness_sum, dt, none);
  }
};
} // namespace shearbox

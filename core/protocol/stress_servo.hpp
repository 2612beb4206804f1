#pragma once
// PFC-style servo on the cap: its velocity is proportional to the stress error, with the gain
// chosen so one step would remove a fraction `relaxation` of the error if the cap's contacts
// were the only stiffness:  v = relaxation * A (sigma - sigma_target) / (sum k_n * dt),
// clipped to +-max_velocity. Positive v lifts the cap (too much stress). Without any contact the
// cap approaches at approach_velocity, which stays small even when max_velocity is raised:
// a cap that loses contact must not come back at full speed and hammer the packing.
#include <algorithm>

namespace shearbox
{
struct StressServo
{
  double target = 0.0;       ///< Pa
  double relaxation = 0.5;   ///< -
  double max_velocity = 0.05; ///< m/s
  double approach_velocity = 0.05; ///< m/s

  [[nodiscard]] double velocity(double stress, double area, double stiffness_sum, double dt) const
  {
    if (stiffness_sum <= 0.0) // no contact yet: approach the specimen
      return -std::min(approach_velocity, max_velocity);
    const double v = relaxation * area * (stress - target) / (stiffness_sum * dt);
    return std::clamp(v, -max_velocity, max_velocity);
  }
};
} // namespace shearbox

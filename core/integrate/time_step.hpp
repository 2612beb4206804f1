#pragma once
// Stable time step of the explicit central-difference scheme. For each particle the stiffest
// single contact it can have is a wall contact (k_n = pi R E*); its rotation sees the shear spring
// (k_s R^2) and the rolling spring (k_r = k_s R^2) of that contact, and for a clump's member the
// normal spring at the member's offset too (k_n d^2). The critical step is the
// smallest sqrt(inertia / stiffness) over all particles and both motions; the automatic step is a
// safety factor times that.
//
// A dashpot in parallel with a spring lowers the limit: for damping ratio xi the scheme is stable
// while omega dt <= 2 (sqrt(1 + xi^2) - xi) (Belytschko & Hughes 1983, central difference), so
// each motion's step is multiplied by sqrt(1 + xi^2) - xi, with xi the ratio its dashpots give
// that motion at the same wall contact. The rolling dashpot weighs the rolling inertia about the
// contact point (I + m R^2, Ai et al. 2011), so on the grain's own moment I it damps more than
// its eta_r: xi = sqrt(7/4) eta_r = 1.32 eta_r for a sphere, and eta_r = 1 takes the step down to 0.34 of the undamped one.
#include "contact/stiffness.hpp"
#include "state/simulation_state.hpp"

namespace shearbox
{
/// The fractions of critical damping of the contact dashpots that are switched on (0 where off).
struct DashpotRatios
{
  double normal = 0.0;  ///< beta_n, viscous normal dashpot
  double shear = 0.0;   ///< beta_s, viscous shear dashpot
  double rolling = 0.0; ///< eta_r, rolling dashpot of the damped rolling law
};

struct TimeStepEstimate
{
  double critical = 0.0;          ///< s, min sqrt(m/k) over particles, translation and rotation
  double stiffest_normal = 0.0;   ///< N/m, k_n of the contact that sets it
  double lightest_mass = 0.0;     ///< kg (inertial) of the particle that sets it
};

/// The factor sqrt(1 + xi^2) - xi by which a dashpot of damping ratio xi lowers the stable step.
[[nodiscard]] double damped_step_factor(double damping_ratio);

/// The estimate for the spheres of `state` (their bodies' masses and smallest principal moment)
/// with the dashpots `dashpots`.
TimeStepEstimate estimate_time_step(const SimulationState& state, const ContactStiffness& stiffness,
                                    const DashpotRatios& dashpots = {});
} // namespace shearbox

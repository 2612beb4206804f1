#pragma once
// Stable time step of the explicit central-difference scheme. For each particle the stiffest
// single contact it can have is a wall contact (k_n = pi R E*); its rotation sees the shear spring
// (k_s R^2) and the rolling spring (k_r = k_s R^2) of that contact, and for a clump's member the
// normal spring at the member's offset too (k_n d^2). The critical step is the
// smallest sqrt(inertia / stiffness) over all particles and both motions; the automatic step is a
// safety factor times that.
#include "contact/stiffness.hpp"
#include "state/simulation_state.hpp"

namespace shearbox
{
struct TimeStepEstimate
{
  double critical = 0.0;          ///< s, min sqrt(m/k) over particles, translation and rotation
  double stiffest_normal = 0.0;   ///< N/m, k_n of the contact that sets it
  double lightest_mass = 0.0;     ///< kg (inertial) of the particle that sets it
};

/// The estimate for the spheres of `state` (their bodies' masses and smallest principal moment).
TimeStepEstimate estimate_time_step(const SimulationState& state, const ContactStiffness& stiffness);
} // namespace shearbox

#pragma once
// Small hand-built systems for closed-form engine tests.
#include "engine/simulation.hpp"

#include <cmath>
#include <numbers>

namespace shearbox::testing
{
constexpr double density = 2600.0;
constexpr double emod = 2e9;

inline double sphere_mass(double r) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

inline ContactLaw law(double mu, double mu_r, double beta_n = 0.0)
{
  ContactLaw::Damping damping = NoDamping{};
  if (beta_n > 0.0)
    damping = ViscousDamping{beta_n, 0.0};
  ContactLaw::Rolling rolling = NoRolling{};
  if (mu_r > 0.0)
    rolling = RollingLinear{mu_r};
  return ContactLaw{NormalLinear{}, damping, TangentialCoulomb{mu}, rolling};
}

inline SimulationSettings settings(double dt, double gravity = 0.0, unsigned threads = 1)
{
  SimulationSettings s;
  s.time_step = dt;
  s.gravity = Vec3(0, 0, -gravity);
  s.local_damping = 0.0;
  s.skin = 2e-4;
  s.stiffness = ContactStiffness{emod, 1.0};
  s.threads = threads;
  return s;
}

/// A horizontal floor z = 0 spanning [-L, L]^2.
inline Wall floor_wall(double half = 0.05)
{
  return Wall{"floor", WallAssembly::LowerBox, Vec3(-half, -half, 0), Vec3(2 * half, 0, 0),
              Vec3(0, 2 * half, 0)};
}
} // namespace shearbox::testing

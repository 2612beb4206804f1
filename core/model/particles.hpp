#pragma once
// The spheres, stored as a structure of arrays so the force and integration loops stream through
// memory. Index i is the particle id everywhere (snapshots, contacts, results files).
#include "model/vec3.hpp"

#include <cstddef>
#include <vector>

namespace shearbox
{
struct Particles
{
  std::vector<Vec3> position; ///< m
  std::vector<Vec3> velocity; ///< m/s (at the half step of the central-difference scheme)
  std::vector<Vec3> spin;     ///< rad/s
  std::vector<Vec3> force;    ///< N, contact + gravity of the current step (before local damping)
  std::vector<Vec3> torque;   ///< N m, contact moments of the current step
  std::vector<double> radius;          ///< m
  std::vector<double> mass;            ///< kg, real mass (gravity, energies)
  std::vector<double> inv_inertial_mass;   ///< 1/kg, includes density scaling
  std::vector<double> inv_inertial_moment; ///< 1/(kg m^2), sphere 2/5 m R^2, density scaled

  [[nodiscard]] std::size_t size() const { return position.size(); }

  /// Appends a particle at rest.
  void add(const Vec3& x, double r, double density, double density_scale);

  /// Changes a radius and the mass and inertia that follow from it.
  void set_radius(std::size_t i, double r, double density, double density_scale);
};
} // namespace shearbox

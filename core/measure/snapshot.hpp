#pragma once
// An immutable picture of the whole specimen at one instant: what the figures (force chains,
// displacement vectors) and the GUI render. Built by the engine, never shared with it.
#include "model/vec3.hpp"
#include "model/wall_geometry.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace shearbox
{
struct Snapshot
{
  std::string stage;            ///< "generation", "equilibration", "consolidation", "shear"
  std::int64_t step = 0;
  double time = 0.0;            ///< s
  double shear_displacement = 0.0; ///< m, lower box displacement since the start of shear

  // Particles (spheres), one row each; contacts refer to rows.
  std::vector<std::int64_t> id;   ///< stable sphere id of each row (follows a grain through reordering)
  std::vector<Vec3> position;     ///< m
  std::vector<double> radius;     ///< m
  std::vector<Vec3> velocity;     ///< m/s
  std::vector<Vec3> spin;         ///< rad/s
  std::vector<Vec3> displacement; ///< m, from the particle's position at the start of shear
  /// The grain each row belongs to, as the id of the grain's first sphere: rows of one clump share
  /// it. Empty when every sphere is a grain of its own.
  std::vector<std::int64_t> grain;

  // Particle-particle contacts in touch.
  std::vector<std::array<std::int32_t, 2>> contact_pair; ///< particle ids (i, j)
  std::vector<Vec3> contact_point;  ///< m
  std::vector<Vec3> contact_normal; ///< unit, from j to i
  std::vector<double> normal_force; ///< N, >= 0 (compression)
  std::vector<Vec3> shear_force;    ///< N, on particle i
  std::vector<Vec3> rolling_moment; ///< N m, on particle i
  /// N, >= 0: the pull of a liquid bridge on the pair (contact.cohesion; 0 for dry grains). A
  /// bridge across a gap is a contact with normal_force 0 and bridge_force > 0.
  std::vector<double> bridge_force;

  // Particle-wall contacts in touch.
  std::vector<std::array<std::int32_t, 2>> wall_contact; ///< (particle id, wall index)
  std::vector<double> wall_normal_force;                  ///< N

  std::vector<WallGeometry> walls;
};
} // namespace shearbox

#pragma once
// The direct shear box of Section 2.2: L x B x H, split at H/2. Lower box (floor + 4 sides, open
// at the top) moves in +x; upper box (4 sides, open at both ends) is fixed; the cap closes the top
// and is servo-controlled. Two horizontal walls at the shear plane close the gaps that open
// beside it: the left one moves with the lower box, the right one belongs to the upper box.
#include "state/wall.hpp"

#include <vector>

namespace shearbox
{
struct ShearBoxGeometry
{
  double length = 0.06;          ///< L, along x (shear direction)
  double width = 0.06;           ///< B, along y
  double height = 0.024;         ///< H
  double upper_extension = 0.006; ///< upper side walls reach H + this
  double gap_wall_length = 0.02;

  [[nodiscard]] double shear_plane() const { return 0.5 * height; }
};

struct ShearBox
{
  ShearBoxGeometry geometry;
  std::vector<Wall> walls;
  std::size_t cap = 0; ///< index of the cap in walls

  /// Sum of the forces of the particles on the walls of one assembly.
  [[nodiscard]] static Vec3 assembly_force(const std::vector<Wall>& walls, WallAssembly a);
  /// Sets the velocity of every wall of one assembly (the box halves move as rigid bodies).
  static void set_assembly_velocity(std::vector<Wall>& walls, WallAssembly a, const Vec3& v);
};

ShearBox make_shear_box(const ShearBoxGeometry& g);
} // namespace shearbox

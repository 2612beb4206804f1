#pragma once
// The mass properties of a clump, the non-spherical grain of docs/effects.md (`shape`): a rigid
// union of overlapping spheres. Volume, centre of mass and inertia tensor are those of the union
// (a point covered by two members counts once), integrated column by column: on a square grid
// over the clump's shadow in x-y, each column crosses the union in a set of intervals along z,
// found exactly and integrated in closed form, so only the grid in x and y approximates. The
// tensor is diagonalised into principal moments and the frame the engine integrates the clump in.
#include "model/quaternion.hpp"
#include "model/vec3.hpp"

#include <Eigen/Core>

#include <vector>

namespace shearbox
{
struct ClumpMassProperties
{
  double volume = 0.0;                               ///< m^3 of the union
  Vec3 centre = Vec3::Zero();                        ///< m, centre of mass, in the members' frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero(); ///< m^5 (per unit density), about the centre
  Vec3 principal_moments = Vec3::Zero();             ///< m^5 (per unit density), ascending
  /// Rotation from the principal (body) frame to the members' frame: its columns are the axes.
  Quat principal_frame = Quat::Identity();
  /// m, the member centres in the body frame (principal axes through the centre of mass).
  std::vector<Vec3> member_offsets;
};

/// Mass properties of the union of spheres (centres, radii), integrated on columns of a grid
/// `columns_per_diameter` columns across the smallest member's diameter. Throws
/// std::invalid_argument for no members, a radius that is not positive, or a member apart
/// from all others (a clump is one connected body).
ClumpMassProperties clump_mass_properties(const std::vector<Vec3>& centres,
                                          const std::vector<double>& radii,
                                          int columns_per_diameter = 100);
} // namespace shearbox

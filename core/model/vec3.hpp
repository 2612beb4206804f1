#pragma once
// Three-component vectors for positions, velocities, forces and moments (SI units throughout).
#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

namespace shearbox
{
using Vec3 = Eigen::Vector3d;
} // namespace shearbox

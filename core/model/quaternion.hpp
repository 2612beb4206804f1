#pragma once
// Orientations of rigid bodies: unit quaternions rotating the body frame into the world frame.
#include <Eigen/Geometry>

namespace shearbox
{
using Quat = Eigen::Quaterniond;
} // namespace shearbox

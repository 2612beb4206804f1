#pragma once
// The shape of a rigid rectangular wall, as snapshots and figures need it (no forces, no motion).
#include "model/vec3.hpp"

#include <string>

namespace shearbox
{
/// A rigid rectangle: corner `origin`, spanned by edges `edge_u` and `edge_v`.
struct WallGeometry
{
  std::string name;
  Vec3 origin = Vec3::Zero();
  Vec3 edge_u = Vec3::Zero();
  Vec3 edge_v = Vec3::Zero();
};
} // namespace shearbox

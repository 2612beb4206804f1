#pragma once
// A rigid, finite, planar wall: the rectangle origin + s edge_u + t edge_v, s, t in [0, 1]
// (edge_u perpendicular to edge_v). Walls translate with a prescribed velocity; the force the
// particles exert on them is summed each step for stresses and the servo.
#include "model/vec3.hpp"
#include "model/wall_geometry.hpp"

#include <algorithm>
#include <string>

namespace shearbox
{
/// Which rigid assembly a wall belongs to: the stresses of eqs. (1)-(2) sum forces by assembly.
enum class WallAssembly
{
  LowerBox,
  UpperBox,
  Cap
};

struct Wall
{
  std::string name;
  WallAssembly assembly = WallAssembly::LowerBox;
  Vec3 origin = Vec3::Zero();
  Vec3 edge_u = Vec3::Zero();
  Vec3 edge_v = Vec3::Zero();
  Vec3 velocity = Vec3::Zero(); ///< m/s, prescribed

  // Summed over this wall's contacts in the last step.
  Vec3 force = Vec3::Zero();   ///< N, exerted by the particles on the wall
  double stiffness_sum = 0.0;  ///< N/m, sum of normal stiffness of its contacts (servo gain)
  int contact_count = 0;

  /// Closest point of the rectangle to `x`: on a face, an edge or a corner.
  [[nodiscard]] Vec3 closest_point(const Vec3& x) const
  {
    bool on_face = false;
    return closest_point(x, on_face);
  }
  /// The same; `on_face` tells whether `x` projects onto the inside of the rectangle (else the
  /// point is on an edge or a corner).
  [[nodiscard]] Vec3 closest_point(const Vec3& x, bool& on_face) const
  {
    const Vec3 d = x - origin;
    const double su = d.dot(edge_u) / edge_u.squaredNorm();
    const double tv = d.dot(edge_v) / edge_v.squaredNorm();
    const double s = std::clamp(su, 0.0, 1.0);
    const double t = std::clamp(tv, 0.0, 1.0);
    on_face = s == su && t == tv;
    return origin + s * edge_u + t * edge_v;
  }

  [[nodiscard]] WallGeometry geometry() const { return {name, origin, edge_u, edge_v}; }
};
} // namespace shearbox

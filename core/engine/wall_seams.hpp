#pragma once
// Where two walls meet, a sphere near the line they share finds that line on both: the seam of
// the coplanar upper and lower halves of a side, or the edge a gap-closing wall shares with a side
// wall. There the box is one smooth boundary, and only the face a sphere rests on may push it:
// - an edge or corner contact whose point lies on another wall that the sphere touches face-on
//   is dropped (the flat face already holds the sphere there), and
// - of several contacts at the same point (the sphere on the shared line itself), one is kept.
// A real convex edge, such as the step the lower box's side makes with its gap wall when the box
// is sheared, is no face's neighbour point and keeps its one contact.
#include "state/wall.hpp"

#include <cstdint>
#include <vector>

namespace shearbox
{
/// One wall a sphere overlaps, before the seams are sorted out.
/// Without member initialisers: the engine keeps a fixed array of them per sphere and step, and
/// fills only the entries it uses.
struct WallTouch
{
  std::uint32_t wall;
  Vec3 point;   ///< closest point of the wall to the sphere's centre
  bool on_face; ///< the point is inside the rectangle, not on an edge
  bool keep;
};

/// Clears `keep` for the touches that are seams, as described above. `tolerance` (m) decides
/// whether a point lies on a wall or two points coincide.
inline void drop_seam_contacts(WallTouch* touches, int count, const std::vector<Wall>& walls,
                               double tolerance)
{
  const double tolerance2 = tolerance * tolerance;
  for (int k = 0; k < count; ++k)
  {
    WallTouch& edge = touches[k];
    if (edge.on_face)
      continue;
    for (int m = 0; m < count && edge.keep; ++m)
      if (m != k && touches[m].on_face &&
          (walls[touches[m].wall].closest_point(edge.point) - edge.point).squaredNorm() <= tolerance2)
        edge.keep = false;
  }
  for (int k = 0; k < count; ++k)
    for (int m = 0; m < k && touches[k].keep; ++m)
      if (touches[m].keep && (touches[m].point - touches[k].point).squaredNorm() <= tolerance2)
        touches[k].keep = false;
}
} // namespace shearbox

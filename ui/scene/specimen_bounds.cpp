#include "scene/specimen_bounds.hpp"

namespace shearbox::scene
{
SpecimenBounds specimen_bounds(const Snapshot& s)
{
  SpecimenBounds b;
  auto add = [&b](const Vec3& p)
  {
    b.low = b.low.cwiseMin(p);
    b.high = b.high.cwiseMax(p);
  };
  for (const auto& w : s.walls)
    if (!is_gap_plate(w) && !is_upper_box_wall(w))
    {
      add(w.origin);
      add(w.origin + w.edge_u + w.edge_v); // the walls are axis-aligned rectangles
    }
  for (std::size_t i = 0; i < s.position.size(); ++i)
  {
    add(s.position[i] - Vec3::Constant(s.radius[i]));
    add(s.position[i] + Vec3::Constant(s.radius[i]));
  }
  return b;
}
} // namespace shearbox::scene

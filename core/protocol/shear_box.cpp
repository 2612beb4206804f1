#include "protocol/shear_box.hpp"

namespace shearbox
{
ShearBox make_shear_box(const ShearBoxGeometry& g)
{
  const double L = g.length, B = g.width, H = g.height, h = g.shear_plane();
  const double top = H + g.upper_extension - h; // upper side wall height
  const Vec3 ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  ShearBox box{g, {}, 0};
  auto add = [&](const char* name, WallAssembly a, Vec3 o, Vec3 u, Vec3 v)
  { box.walls.push_back(Wall{name, a, o, u, v}); };
  // Edge order chosen so edge_u x edge_v points into the specimen (used when a centre lies on a
  // wall plane).
  add("lower_floor", WallAssembly::LowerBox, Vec3(0, 0, 0), L * ex, B * ey);
  add("lower_left", WallAssembly::LowerBox, Vec3(0, 0, 0), B * ey, h * ez);
  add("lower_right", WallAssembly::LowerBox, Vec3(L, 0, 0), h * ez, B * ey);
  add("lower_front", WallAssembly::LowerBox, Vec3(0, 0, 0), h * ez, L * ex);
  add("lower_back", WallAssembly::LowerBox, Vec3(0, B, 0), L * ex, h * ez);
  add("gap_left", WallAssembly::LowerBox, Vec3(-g.gap_wall_length, 0, h), g.gap_wall_length * ex,
      B * ey);
  add("upper_left", WallAssembly::UpperBox, Vec3(0, 0, h), B * ey, top * ez);
  add("upper_right", WallAssembly::UpperBox, Vec3(L, 0, h), top * ez, B * ey);
  add("upper_front", WallAssembly::UpperBox, Vec3(0, 0, h), top * ez, L * ex);
  add("upper_back", WallAssembly::UpperBox, Vec3(0, B, h), L * ex, top * ez);
  add("gap_right", WallAssembly::UpperBox, Vec3(L, 0, h), B * ey, g.gap_wall_length * ex);
  box.cap = box.walls.size();
  add("cap", WallAssembly::Cap, Vec3(0, 0, H), B * ey, L * ex);
  return box;
}

Vec3 ShearBox::assembly_force(const std::vector<Wall>& walls, WallAssembly a)
{
  Vec3 f = Vec3::Zero();
  for (const Wall& w : walls)
    if (w.assembly == a)
      f += w.force;
  return f;
}

void ShearBox::set_assembly_velocity(std::vector<Wall>& walls, WallAssembly a, const Vec3& v)
{
  for (Wall& w : walls)
    if (w.assembly == a)
      w.velocity = v;
}
} // namespace shearbox

#include "measure/contact_count.hpp"

namespace shearbox
{
ContactCounts contact_counts(const Snapshot& s)
{
  ContactCounts c;
  c.grains.assign(s.position.size(), 0);
  c.walls.assign(s.position.size(), 0);
  auto row_ok = [&](std::int32_t r) { return r >= 0 && std::size_t(r) < s.position.size(); };
  for (std::size_t k = 0; k < s.contact_pair.size(); ++k)
  {
    const auto& pair = s.contact_pair[k];
    const bool pressing = k >= s.normal_force.size() || s.normal_force[k] > 0.0;
    if (!pressing || !row_ok(pair[0]) || !row_ok(pair[1]))
      continue;
    ++c.grains[std::size_t(pair[0])];
    ++c.grains[std::size_t(pair[1])];
  }
  for (const auto& wall : s.wall_contact)
    if (row_ok(wall[0]))
      ++c.walls[std::size_t(wall[0])];
  return c;
}
} // namespace shearbox

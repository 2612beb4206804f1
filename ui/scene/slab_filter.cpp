#include "scene/slab_filter.hpp"

namespace shearbox::scene
{
namespace
{
bool inside(double y, const std::optional<Slab>& slab)
{
  return !slab || (y >= slab->y_min && y <= slab->y_max);
}
} // namespace

std::vector<std::size_t> particles_in_slab(const Snapshot& s, const std::optional<Slab>& slab)
{
  std::vector<std::size_t> kept;
  kept.reserve(s.position.size());
  for (std::size_t i = 0; i < s.position.size(); ++i)
    if (inside(s.position[i].y(), slab))
      kept.push_back(i);
  return kept;
}

std::vector<std::size_t> contacts_in_slab(const Snapshot& s, const std::optional<Slab>& slab)
{
  std::vector<std::size_t> kept;
  kept.reserve(s.contact_pair.size());
  for (std::size_t c = 0; c < s.contact_pair.size(); ++c)
  {
    const auto& pair = s.contact_pair[c];
    const double y = c < s.contact_point.size()
                       ? s.contact_point[c].y()
                       : 0.5 * (s.position[static_cast<std::size_t>(pair[0])].y() +
                                s.position[static_cast<std::size_t>(pair[1])].y());
    if (inside(y, slab))
      kept.push_back(c);
  }
  return kept;
}
} // namespace shearbox::scene

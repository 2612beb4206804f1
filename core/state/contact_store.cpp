#include "state/contact_store.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace shearbox
{
std::size_t ContactTable::touching_count() const
{
  return std::size_t(std::count(touching.begin(), touching.end(), std::uint8_t(1)));
}

std::vector<ContactEntry> ContactTable::entries_with_state() const
{
  std::vector<ContactEntry> out;
  for (std::uint32_t i = 0; i + 1 < begin.size(); ++i)
    for (std::uint32_t e = begin[i]; e < begin[i + 1]; ++e)
      if (touching[e] || !history[e].is_zero())
        out.push_back({i, other[e], history[e], touching[e] != 0});
  return out;
}

ContactTable ContactTable::from_entries(std::size_t sphere_count, std::vector<ContactEntry> entries)
{
  std::sort(entries.begin(), entries.end());
  ContactTable t;
  t.begin.assign(sphere_count + 1, 0);
  for (std::size_t k = 0; k < entries.size(); ++k)
  {
    const ContactEntry& e = entries[k];
    if (e.first >= sphere_count)
      throw std::invalid_argument("contact of sphere " + std::to_string(e.first) + " of " +
                                  std::to_string(sphere_count));
    if (k > 0 && !(entries[k - 1] < e))
      throw std::invalid_argument("contact (" + std::to_string(e.first) + ", " +
                                  std::to_string(e.second) + ") listed twice");
    ++t.begin[e.first + 1];
    t.other.push_back(e.second);
    t.history.push_back(e.history);
    t.touching.push_back(e.touching ? 1 : 0);
  }
  for (std::size_t i = 0; i < sphere_count; ++i)
    t.begin[i + 1] += t.begin[i];
  return t;
}
} // namespace shearbox

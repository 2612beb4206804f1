#pragma once
// Every contact's state: sphere-sphere pairs and sphere-wall contacts, each with the history its
// contact law keeps (contact/contact_history.hpp) and whether it touched at the last step.
//
// A table is laid out for the force sweep: in CSR form by first sphere (entries of sphere i are
// [begin[i], begin[i+1])), keys ascending within a sphere, a pair's partner always after its owner
// in sphere order. Keys are current sphere indices; the one reorder path (SimulationState::reorder)
// re-keys them, and the state file translates them to stable sphere ids.
//
// A table holds the touching contacts and any number of contacts that are apart (the candidates
// the neighbour search listed, all with zero history): which candidates are listed is a cache
// that changes no result.
#include "contact/contact_history.hpp"

#include <cstdint>
#include <vector>

namespace shearbox
{
/// One contact, keyed by its two members, for building or reordering a table.
struct ContactEntry
{
  std::uint32_t first = 0;  ///< owner sphere index
  std::uint32_t second = 0; ///< partner sphere index (> first) or wall index
  ContactHistory history;
  bool touching = false;

  [[nodiscard]] bool operator<(const ContactEntry& o) const
  {
    return first != o.first ? first < o.first : second < o.second;
  }
};

struct ContactTable
{
  std::vector<std::uint32_t> begin; ///< per sphere + 1; empty when the table was never laid out
  std::vector<std::uint32_t> other; ///< partner sphere index (> owner) or wall index
  std::vector<ContactHistory> history;
  std::vector<std::uint8_t> touching;

  [[nodiscard]] std::size_t size() const { return other.size(); }
  [[nodiscard]] std::size_t touching_count() const;

  /// The entries that carry state (touching, or with nonzero history), in table order.
  [[nodiscard]] std::vector<ContactEntry> entries_with_state() const;
  /// Lays out a table for `sphere_count` spheres from entries in any order (duplicates refused).
  static ContactTable from_entries(std::size_t sphere_count, std::vector<ContactEntry> entries);
};

struct ContactStore
{
  ContactTable pairs; ///< sphere-sphere, second = partner sphere index
  ContactTable walls; ///< sphere-wall, second = wall index
};
} // namespace shearbox

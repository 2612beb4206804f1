#pragma once
// How many contacts each particle of a snapshot has, with one meaning everywhere it is shown (the
// colour by contact count, the picked particle's label, the ParaView field): contacts with other
// grains that press on it (F_n > 0; a liquid bridge across a gap is not a contact, as in the
// coordination number) and contacts with walls, counted apart and summed.
#include "measure/snapshot.hpp"

#include <vector>

namespace shearbox
{
struct ContactCounts
{
  std::vector<int> grains; ///< per snapshot row
  std::vector<int> walls;  ///< per snapshot row

  [[nodiscard]] int total(std::size_t row) const { return grains[row] + walls[row]; }
};

ContactCounts contact_counts(const Snapshot& snapshot);
} // namespace shearbox

#pragma once
// Picks the snapshots of a results file that a figure asks for by shear displacement.
#include "measure/snapshot.hpp"

#include <string>
#include <vector>

namespace shearbox::figure
{
/// The shear-stage snapshots at the displacements `at` (m, matched within 0.05 mm); all of them
/// if `at` is empty. Throws FigureError if the file has none, or naming the displacements that
/// exist when one asked for is missing.
std::vector<const Snapshot*> select_snapshots(const std::vector<Snapshot>& snapshots,
                                              const std::vector<double>& at,
                                              const std::string& file_name);
} // namespace shearbox::figure

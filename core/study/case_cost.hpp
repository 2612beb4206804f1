#pragma once
// How long a case will take relative to the others of its study, from its configuration alone,
// so that a study on several cores starts its longest cases first and does not end with one of
// them running alone (the classic longest-first rule of scheduling).
#include "io/parameters.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace shearbox
{
/// The shear's sphere-steps, estimated: spheres in the box (grains of the scaled mean size at the
/// target porosity, times the spheres of a clump) times steps (the shear displacement over the
/// velocity and the time step: solver.time_step, or the automatic one from the smallest scaled
/// diameter). The preparation and the contacts per sphere are left out: they scale about the
/// same way. Good for ratios between cases, not for a run time.
[[nodiscard]] double relative_cost(const Parameters& p);

/// `cases` reordered costliest first; equal costs keep their order.
[[nodiscard]] std::vector<std::size_t> costliest_first(std::vector<std::size_t> cases,
                                                       const std::function<double(std::size_t)>& cost);
} // namespace shearbox

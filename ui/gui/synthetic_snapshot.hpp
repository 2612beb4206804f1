#pragma once
// A made-up specimen of realistic size for rendering benchmarks (no simulation needed): jittered
// spheres on a lattice in an L x B x H box and contacts between lattice neighbours.
#include "measure/snapshot.hpp"

#include <cstdint>

namespace shearbox::gui
{
struct SyntheticSpec
{
  std::size_t particles = 20000;
  std::size_t contacts = 50000;
  Vec3 box = Vec3(0.06, 0.06, 0.024); ///< m
  double radius_min = 0.6e-3;          ///< m
  double radius_max = 1.07e-3;         ///< m
  std::uint32_t seed = 1;
};

Snapshot synthetic_snapshot(const SyntheticSpec& spec = {});
} // namespace shearbox::gui

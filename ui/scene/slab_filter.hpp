#pragma once
// Which particles and contacts of a snapshot lie inside an optional slab along y.
#include "measure/snapshot.hpp"
#include "scene/scene_options.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace shearbox::scene
{
/// Indices of the particles whose centre lies in the slab (all of them without a slab).
std::vector<std::size_t> particles_in_slab(const Snapshot& snapshot, const std::optional<Slab>& slab);
/// Indices of the particle-particle contacts whose contact point lies in the slab.
std::vector<std::size_t> contacts_in_slab(const Snapshot& snapshot, const std::optional<Slab>& slab);
} // namespace shearbox::scene

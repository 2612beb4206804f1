#pragma once
// The per-particle quantities a specimen can be coloured by, their names and units, and their
// values taken from a snapshot. No VTK here: the GUI's combo box and the CLI's --colour share it.
#include "measure/snapshot.hpp"

#include <string>
#include <vector>

namespace shearbox::scene
{
enum class ParticleQuantity
{
  Radius,
  Displacement,
  VerticalDisplacement,
  Velocity,
  Spin,
  BoxHalf,
  ContactCount,
  Grain
};

struct ParticleQuantityInfo
{
  ParticleQuantity quantity;
  const char* name;  ///< command-line spelling, e.g. "displacement"
  const char* title; ///< colour-bar title with the display unit, e.g. "displacement (mm)"
};

const std::vector<ParticleQuantityInfo>& particle_quantities();
const ParticleQuantityInfo& info(ParticleQuantity quantity);
/// Parses a name from particle_quantities(); throws std::invalid_argument listing the names.
ParticleQuantity parse_particle_quantity(const std::string& name);

/// Height of the shear plane (top of the lower box walls), from the snapshot's walls.
double shear_plane_height(const Snapshot& snapshot);

/// One value per particle in the display unit of info(quantity).title (mm, mm/s, rad/s, ...).
/// BoxHalf is 1 for particles that started the shear above the shear plane, 0 below. Grain gives
/// the spheres of one clump one value and neighbouring grains values far apart (0 to 1).
std::vector<double> particle_values(const Snapshot& snapshot, ParticleQuantity quantity);
} // namespace shearbox::scene

#pragma once
// Specimen generation at a target porosity: enough spheres for the target solid volume, placed
// at random in the closed box, reproducible from a seed. Sizes are uniform by number or by mass.
// For radius expansion, centres are drawn so that the spheres shrunk to `initial_fraction` of their
// size do not overlap (random sequential addition); the protocol then grows them to full size and
// lets the packing relax. For PFC's "ball distribute" they are placed at full size regardless of
// overlap (avoid_overlap = false); near-coincident pairs then push hard, and the protocol calms the
// packing every step while the overlaps relax, so that nothing is launched through the walls.
// A grain may be a clump (a rigid row of equal overlapping spheres): its sampled diameter is that
// of the sphere of its volume, it is turned at random and placed where its members clear the
// members of the grains placed before it.
#include "state/simulation_state.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace shearbox
{
enum class SizeDistribution
{
  UniformByNumber, ///< D ~ U[d_min, d_max]
  UniformByMass    ///< equal mass in every size class: number density ~ D^-3
};

struct SpecimenSpec
{
  double porosity = 0.41;
  double diameter_min = 1.2e-3; ///< m, already multiplied by the scale factor
  double diameter_max = 2.15e-3;
  SizeDistribution distribution = SizeDistribution::UniformByNumber;
  std::uint64_t seed = 1;
  Vec3 lower = Vec3::Zero(); ///< box corners the specimen fills
  Vec3 upper = Vec3::Zero();
  /// false: centres uniformly at random regardless of overlap, as PFC's "ball distribute" does.
  bool avoid_overlap = true;
  /// Member spheres per grain: 1 is a sphere; more make a clump of that many equal spheres in a
  /// row, clump_aspect_ratio long per wide (at most 0.95 clump_spheres, so neighbours overlap).
  int clump_spheres = 1;
  double clump_aspect_ratio = 1.0;
};

/// The clump of a spec at unit volume-equivalent radius (a sphere of radius 1 has its volume):
/// member radius and offsets (body frame), volume and principal moments per unit density.
struct ClumpTemplate
{
  double member_radius = 1.0;
  std::vector<Vec3> offsets;
  double volume = 0.0;
  Vec3 moments = Vec3::Zero();
  double enclosing_radius = 1.0; ///< of the sphere about the centre that holds the clump
};
ClumpTemplate clump_template(const SpecimenSpec& spec);

/// A deterministic 64-bit generator (splitmix64) so the same seed gives the same specimen on every
/// platform and library version.
class SeededRandom
{
public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform(); ///< [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
  std::uint64_t state_;
};

/// Diameters whose total volume first reaches (1 - porosity) * box volume.
std::vector<double> sample_diameters(const SpecimenSpec& spec, SeededRandom& random);

/// Spheres of `initial_fraction` of their sampled size at random centres inside the box (centres
/// at least a full radius from each wall; with avoid_overlap, shrunk spheres not overlapping where
/// that can be found in a bounded number of tries), sorted by position so neighbours are close in memory; as a
/// state of lone spheres (or clumps) with ids 0, 1, ... in that order and no walls.
SimulationState generate_specimen(const SpecimenSpec& spec, double density, double density_scale,
                            double initial_fraction);
} // namespace shearbox

#pragma once
// Numbers read off snapshots for the claims about force chains and displacement vectors (the
// reference's Figs. 6 and 7): where the strong forces point, how large they get, how the grains of
// each half of the box have moved.
#include "measure/snapshot.hpp"

namespace shearbox
{
/// The x-z part of the force-weighted fabric sum f n (x) n / sum f over the grain contacts that
/// carry a compressive force. Fabrics of several packings are averaged as tensors: the direction
/// of a nearly isotropic one is noise, and averaging its angle would weigh that noise fully.
struct PlaneFabric
{
  double xx = 0.0, zz = 0.0, xz = 0.0;
};
PlaneFabric force_fabric(const Snapshot& snapshot);

/// Degrees from the vertical towards +x of the fabric's major principal direction in the x-z
/// plane: 0 = vertical chains, > 0 = chains from bottom-left to top-right (how a lower box moving
/// in +x loads the specimen).
double major_direction(const PlaneFabric& fabric);

/// major_direction(force_fabric(snapshot)).
double major_force_direction(const Snapshot& snapshot);

/// The force that 1 % of the grain contacts exceed (N): the strong chains, robust to one outlier.
double strong_force(const Snapshot& snapshot);

/// Grain-grain contacts that carry a compressive force.
std::size_t loaded_contacts(const Snapshot& snapshot);

struct HalfMotion
{
  double lower_dx = 0.0, lower_dz = 0.0; ///< m, mean displacement of the grains that started below the shear plane
  double upper_dx = 0.0, upper_dz = 0.0; ///< m, and of those above it
  /// m: mean vertical displacement of the upper grains in the middle third of the box in x minus
  /// that of the outer thirds (> 0: the convex, arched rise of the upper half).
  double upper_arch = 0.0;
};

/// Mean displacements since the start of shear (Snapshot::displacement) of the grains on either
/// side of the plane z = `shear_plane` (by where they were at the start of shear).
HalfMotion half_motion(const Snapshot& snapshot, double shear_plane);
} // namespace shearbox

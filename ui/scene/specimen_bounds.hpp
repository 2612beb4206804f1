#pragma once
// The region a picture of a snapshot is about: the lower box, the cap and the particles. The upper
// box walls reach far above the specimen and the gap plates far beside it, so they are left out.
// Frames the camera and places the force-chain legend.
#include "measure/snapshot.hpp"

namespace shearbox::scene
{
struct SpecimenBounds
{
  Vec3 low = Vec3::Constant(1e300);
  Vec3 high = Vec3::Constant(-1e300);
  /// False for a snapshot with neither walls nor particles.
  [[nodiscard]] bool valid() const { return high.x() >= low.x(); }
};

SpecimenBounds specimen_bounds(const Snapshot& snapshot);

/// Wall names of the shear box (core/protocol/shear_box.cpp).
inline bool is_gap_plate(const WallGeometry& wall) { return wall.name.starts_with("gap_"); }
inline bool is_upper_box_wall(const WallGeometry& wall) { return wall.name.starts_with("upper_"); }
} // namespace shearbox::scene

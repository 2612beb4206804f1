#pragma once
// The small confined packing the time-step tests use: a 12 x 12 x 12 mm box of real-size grains
// (about 400) pressed to 160 kPa, one solver thread, 2 mm of shear; `p` may set more (contact
// laws, the safety factor) and keeps what it sets outside these keys.
#include "io/parameters.hpp"

#include <cstdint>
#include <vector>

namespace shearbox::testing
{
inline Parameters packing_box_160kPa(Parameters p = {})
{
  p.set("box.length", 0.012);
  p.set("box.width", 0.012);
  p.set("box.height", 0.012);
  p.set("specimen.growth_steps", std::int64_t(2000));
  p.set("test.normal_stress", 160e3);
  p.set("test.shear_displacement", 0.002);
  p.set("test.snapshot_displacements", std::vector<double>{0.0});
  p.set("solver.threads", std::int64_t(1));
  return p;
}
} // namespace shearbox::testing

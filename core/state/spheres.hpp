#pragma once
// The spheres that bodies are made of: the surfaces contacts are found between. Each has a stable
// id that never changes and is never reused, so snapshots, contact history and results can follow
// a grain through reordering and removal.
#include "model/vec3.hpp"

#include <cstdint>
#include <numbers>
#include <vector>

namespace shearbox
{
using SphereId = std::uint32_t;

/// m^3 of a sphere of radius r (m).
inline double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

struct Spheres
{
  std::vector<SphereId> id;
  std::vector<std::uint32_t> body; ///< index into Bodies; members of one body are contiguous
  std::vector<Vec3> offset;        ///< m, centre in the body frame (zero for a lone sphere)
  std::vector<double> radius;      ///< m

  [[nodiscard]] std::size_t size() const { return radius.size(); }

  template <class F>
  void for_each_field(F&& f)
  {
    f("id", "-", id);
    f("body", "-", body);
    f("offset", "m", offset);
    f("radius", "m", radius);
  }
  template <class F>
  void for_each_field(F&& f) const
  {
    const_cast<Spheres*>(this)->for_each_field(
      [&](const char* name, const char* unit, const auto& array) { f(name, unit, array); });
  }
};
} // namespace shearbox

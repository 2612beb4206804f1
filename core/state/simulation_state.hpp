#pragma once
// Everything a simulation needs to continue: the bodies and their spheres, the walls, every
// contact's history, and the clock. The engine's other arrays (neighbour lists, per-step force
// results, thread ranges) are caches derived from this and rebuilt at will.
//
// Reordering and removal go through one path, reorder(), and saving and loading through one file
// (io/state_file), both visiting every field through the for_each_field lists, so neither can
// forget a field.
#include "state/bodies.hpp"
#include "state/contact_store.hpp"
#include "state/spheres.hpp"
#include "state/wall.hpp"

#include <cstdint>
#include <vector>

namespace shearbox
{
struct SimulationState
{
  Bodies bodies;
  Spheres spheres;
  std::vector<Wall> walls;
  ContactStore contacts;
  double time = 0.0;         ///< s, simulated
  std::int64_t step = 0;     ///< steps taken
  SphereId next_sphere_id = 0; ///< ids are never reused

  /// Appends a lone sphere at rest (a body with one member at its centre); returns its id.
  SphereId add_sphere(const Vec3& centre, double radius, double density, double density_scale);
  /// Changes the radius of a lone sphere and the mass and inertia that follow from it.
  void set_sphere_radius(std::size_t sphere, double radius, double density, double density_scale);
  /// Appends a rigid clump at rest: member spheres at `offsets` (m, body frame: principal axes
  /// through the centre of mass) with `radii`, the union's `volume` (m^3) and principal moments
  /// per unit density (m^5), turned by `orientation`; returns the first member's id.
  SphereId add_clump(const Vec3& centre, const Quat& orientation, const std::vector<Vec3>& offsets,
                     const std::vector<double>& radii, double volume, const Vec3& moments_per_density,
                     double density, double density_scale);
  /// Scales each body b by factor[b]: its members' radii and offsets, its mass (factor^3) and
  /// its moments (factor^5), keeping its velocity and spin, as the radius expansion grows clumps.
  void scale_bodies(const std::vector<double>& factor);
  /// Members of body b: spheres [first[b], first[b + 1]).
  [[nodiscard]] std::vector<std::uint32_t> first_sphere_of_body() const;
  /// Whether every body is one sphere at its centre, with body index = sphere index.
  [[nodiscard]] bool lone_spheres_only() const;

  /// Keeps the bodies listed in `order`, in that order (new body k = old body order[k]), with
  /// their member spheres and contacts; bodies not listed are removed with theirs. Contact keys
  /// follow the new sphere indices; a pair whose owner now comes after its partner swaps roles.
  void reorder(const std::vector<std::uint32_t>& order);
  /// Removes the bodies for which remove(body index) is true, keeping the order of the rest.
  template <class Predicate>
  void remove_bodies(Predicate&& remove)
  {
    std::vector<std::uint32_t> keep;
    for (std::uint32_t b = 0; b < bodies.size(); ++b)
      if (!remove(b))
        keep.push_back(b);
    reorder(keep);
  }

  /// Sphere index of each id (ids.size() = next_sphere_id; removed ids map to no_sphere).
  static constexpr std::uint32_t no_sphere = 0xffffffffu;
  [[nodiscard]] std::vector<std::uint32_t> sphere_index_by_id() const;
};
} // namespace shearbox

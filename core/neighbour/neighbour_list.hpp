#pragma once
// Verlet neighbour lists with a skin, built on a cell grid in O(N). The candidate pairs (j > i)
// and candidate walls of each sphere are the keys of the contact store's tables: a build re-lays
// the store onto the new candidates, carrying the state of every contact listed before and after.
// The list adds the transpose (the pairs in which a sphere is the partner) for the force sweep.
// A rebuild is due once any sphere may have moved half the skin (or a wall and a sphere together
// a full skin) since the last build; rebuilding more often changes no result.
#include "parallel/thread_pool.hpp"
#include "state/contact_store.hpp"
#include "state/wall.hpp"

#include <cstdint>
#include <vector>

namespace shearbox
{
class NeighbourList
{
public:
  /// Pairs in which sphere k is the partner, as entries of the store's pair table:
  /// incoming_pair[incoming_begin[k] ... incoming_begin[k+1]), ascending.
  std::vector<std::uint32_t> incoming_begin;
  std::vector<std::uint32_t> incoming_pair;

  /// Lists the sphere pairs closer than r_i + r_j + pair_range + skin (pair_range: how far beyond
  /// touching the contact law still acts) and the walls closer than r + skin, and re-lays the
  /// store's tables onto them. With `body` (the body of each sphere), members of one body
  /// (a clump's) are never paired.
  void build(const std::vector<Vec3>& position, const std::vector<double>& radius,
             const std::vector<Wall>& walls, double skin, double pair_range, ThreadPool& pool,
             ContactStore& store, const std::vector<std::uint32_t>* body = nullptr);

  /// Whether the lists may miss a contact, given the largest sphere displacement since build.
  [[nodiscard]] bool needs_rebuild(double max_sphere_displacement,
                                   const std::vector<Wall>& walls) const;
  /// Largest radius increase since the build (radii grow during specimen generation).
  [[nodiscard]] double max_radius_growth(const std::vector<double>& radius) const;
  /// Forces a rebuild at the next check (after radii, positions or the order changed).
  void invalidate() { valid_ = false; }
  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] std::int64_t build_count() const { return builds_; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] const Vec3& position_at_build(std::size_t i) const { return position_at_build_[i]; }
  [[nodiscard]] double radius_at_build(std::size_t i) const { return radius_at_build_[i]; }
  /// Contacts with state (touching or nonzero history) that the last build found out of reach
  /// and dropped. Zero unless a law acts further than it says.
  [[nodiscard]] std::size_t dropped_with_state() const { return dropped_with_state_; }
  [[nodiscard]] std::size_t memory_bytes() const;

private:
  double skin_ = 0.0;
  bool valid_ = false;
  std::int64_t builds_ = 0;
  std::size_t dropped_with_state_ = 0;
  std::vector<Vec3> position_at_build_;
  std::vector<double> radius_at_build_;
  std::vector<Vec3> wall_origin_at_build_;
};
} // namespace shearbox

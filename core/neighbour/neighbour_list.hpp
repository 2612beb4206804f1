#pragma once
// Verlet neighbour lists with a skin, built on a cell grid in O(N): a half list of particle pairs
// (j > i, in CSR form by i) and a list of candidate walls per particle. Contact history lives in
// the lists, in the same order, and is carried over to the new lists at each rebuild.
// A rebuild is due once any particle may have moved half the skin (or a wall and a particle
// together a full skin) since the last build.
#include "contact/contact_geometry.hpp"
#include "model/particles.hpp"
#include "model/wall.hpp"
#include "parallel/thread_pool.hpp"

#include <cstdint>
#include <vector>

namespace shearbox
{
class NeighbourList
{
public:
  /// Pairs of particle i are [pair_begin[i], pair_begin[i+1]); partner[p] > i.
  std::vector<std::uint32_t> pair_begin;
  std::vector<std::uint32_t> partner;
  std::vector<ContactHistory> pair_history;
  /// Pairs in which particle k is the partner: incoming_pair[incoming_begin[k] ...].
  std::vector<std::uint32_t> incoming_begin;
  std::vector<std::uint32_t> incoming_pair;
  /// Candidate walls of particle i: wall_index[wall_begin[i] ... wall_begin[i+1]).
  std::vector<std::uint32_t> wall_begin;
  std::vector<std::uint32_t> wall_index;
  std::vector<ContactHistory> wall_history;

  void build(const Particles& particles, const std::vector<Wall>& walls, double skin,
             ThreadPool& pool);

  /// Whether the lists may miss a contact, given the largest particle displacement since build.
  [[nodiscard]] bool needs_rebuild(double max_particle_displacement,
                                   const std::vector<Wall>& walls) const;
  /// Largest radius increase since the build (radii grow during specimen generation).
  [[nodiscard]] double max_radius_growth(const Particles& particles) const;
  /// Forces a rebuild at the next check (after radii or positions were changed from outside).
  void invalidate() { valid_ = false; }
  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] std::int64_t build_count() const { return builds_; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] const Vec3& position_at_build(std::size_t i) const { return position_at_build_[i]; }

private:
  void build_pairs(const Particles& particles, ThreadPool& pool);
  void build_walls(const Particles& particles, const std::vector<Wall>& walls, ThreadPool& pool);

  double skin_ = 0.0;
  bool valid_ = false;
  std::int64_t builds_ = 0;
  std::vector<Vec3> position_at_build_;
  std::vector<double> radius_at_build_;
  std::vector<Vec3> wall_origin_at_build_;
};
} // namespace shearbox

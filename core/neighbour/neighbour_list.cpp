#include "neighbour/neighbour_list.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

namespace shearbox
{
namespace
{
/// Particles binned into cubic cells of side >= the largest interaction distance, so every
/// neighbour of a particle lies in its own or one of the 26 adjacent cells.
struct CellGrid
{
  Vec3 lower;
  double inv_cell = 0.0;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_begin; // CSR over cells
  std::vector<std::uint32_t> members;
  std::vector<std::uint32_t> cell_of;

  [[nodiscard]] int clamp_index(double x, double lo, int n) const
  {
    return std::clamp(int((x - lo) * inv_cell), 0, n - 1);
  }
  [[nodiscard]] std::uint32_t cell_index(int ix, int iy, int iz) const
  {
    return std::uint32_t((iz * ny + iy) * nx + ix);
  }

  void build(const std::vector<Vec3>& x, double cell_size)
  {
    lower = x.empty() ? Vec3::Zero() : x[0];
    Vec3 upper = lower;
    for (const Vec3& p : x)
    {
      lower = lower.cwiseMin(p);
      upper = upper.cwiseMax(p);
    }
    inv_cell = 1.0 / cell_size;
    const Vec3 extent = upper - lower;
    // Cap the grid size: a few escaped particles must not make the grid huge.
    auto cells = [&](double e) { return std::clamp(int(e * inv_cell) + 1, 1, 1024); };
    nx = cells(extent.x());
    ny = cells(extent.y());
    nz = cells(extent.z());
    const std::size_t count = std::size_t(nx) * ny * nz;
    cell_begin.assign(count + 1, 0);
    cell_of.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      const std::uint32_t c =
        cell_index(clamp_index(x[i].x(), lower.x(), nx), clamp_index(x[i].y(), lower.y(), ny),
                   clamp_index(x[i].z(), lower.z(), nz));
      cell_of[i] = c;
      ++cell_begin[c + 1];
    }
    std::partial_sum(cell_begin.begin(), cell_begin.end(), cell_begin.begin());
    members.resize(x.size());
    std::vector<std::uint32_t> fill(cell_begin.begin(), cell_begin.end() - 1);
    for (std::size_t i = 0; i < x.size(); ++i)
      members[fill[cell_of[i]]++] = std::uint32_t(i);
  }

  /// Calls f(j) for every particle in the 27 cells around particle i's cell.
  template <class F>
  void for_each_near(std::uint32_t i, F&& f) const
  {
    const int c = int(cell_of[i]);
    const int ix = c % nx, iy = (c / nx) % ny, iz = c / (nx * ny);
    for (int z = std::max(iz - 1, 0); z <= std::min(iz + 1, nz - 1); ++z)
      for (int y = std::max(iy - 1, 0); y <= std::min(iy + 1, ny - 1); ++y)
      {
        const std::uint32_t row = cell_index(0, y, z);
        const std::uint32_t b = cell_begin[row + std::uint32_t(std::max(ix - 1, 0))];
        const std::uint32_t e = cell_begin[row + std::uint32_t(std::min(ix + 1, nx - 1)) + 1];
        for (std::uint32_t k = b; k < e; ++k)
          f(members[k]);
      }
  }
};

/// Carries the state of the contacts of one sphere that exist in both lists (both key lists
/// sorted); returns how many contacts with state the new list no longer has.
std::size_t carry_state(const ContactTable& old, std::uint32_t old_begin, std::uint32_t old_end,
                        const std::uint32_t* new_key, ContactHistory* new_history,
                        std::uint8_t* new_touching, std::uint32_t new_count)
{
  auto has_state = [&](std::uint32_t a) { return old.touching[a] || !old.history[a].is_zero(); };
  std::size_t dropped = 0;
  std::uint32_t a = old_begin;
  for (std::uint32_t b = 0; b < new_count; ++b)
  {
    for (; a < old_end && old.other[a] < new_key[b]; ++a)
      dropped += has_state(a);
    const bool kept = a < old_end && old.other[a] == new_key[b];
    new_history[b] = kept ? old.history[a] : ContactHistory{};
    new_touching[b] = kept ? old.touching[a] : 0;
    a += kept;
  }
  for (; a < old_end; ++a)
    dropped += has_state(a);
  return dropped;
}

/// Re-lays one contact table onto new keys: candidates(i, emit) emits the keys (partner sphere or
/// wall) of sphere i. Counted, then filled, in parallel over spheres; each sphere's keys are
/// sorted so the state of contacts present before and after is found by a merge.
template <class Candidates>
std::size_t relayout(std::size_t n, ThreadPool& pool, Candidates&& candidates, ContactTable& table)
{
  ContactTable next;
  next.begin.assign(n + 1, 0);
  pool.parallel_for(n,
                    [&](std::size_t b, std::size_t e, unsigned)
                    {
                      for (std::size_t i = b; i < e; ++i)
                      {
                        std::uint32_t count = 0;
                        candidates(i, [&](std::uint32_t) { ++count; });
                        next.begin[i + 1] = count;
                      }
                    });
  std::partial_sum(next.begin.begin(), next.begin.end(), next.begin.begin());
  next.other.resize(next.begin[n]);
  next.history.resize(next.begin[n]);
  next.touching.resize(next.begin[n]);
  const bool had_table = table.begin.size() == n + 1;
  std::atomic<std::size_t> dropped{0};
  pool.parallel_for(n,
                    [&](std::size_t b, std::size_t e, unsigned)
                    {
                      std::size_t lost = 0;
                      for (std::size_t i = b; i < e; ++i)
                      {
                        const std::uint32_t at = next.begin[i];
                        std::uint32_t* out = next.other.data() + at;
                        std::uint32_t k = 0;
                        candidates(i, [&](std::uint32_t j) { out[k++] = j; });
                        std::sort(out, out + k);
                        if (had_table)
                          lost += carry_state(table, table.begin[i], table.begin[i + 1], out,
                                              next.history.data() + at, next.touching.data() + at, k);
                      }
                      dropped += lost;
                    });
  if (!had_table)
    for (std::size_t a = 0; a < table.size(); ++a)
      dropped += table.touching[a] || !table.history[a].is_zero();
  table = std::move(next);
  return dropped;
}
} // namespace

void NeighbourList::build(const std::vector<Vec3>& x, const std::vector<double>& r,
                          const std::vector<Wall>& walls, double skin, double pair_range,
                          ThreadPool& pool, ContactStore& store,
                          const std::vector<std::uint32_t>* body)
{
  skin_ = skin;
  const std::size_t n = x.size();
  const double rmax = n ? *std::max_element(r.begin(), r.end()) : 0.0;
  CellGrid grid;
  grid.build(x, 2.0 * rmax + pair_range + skin_);
  auto near = [&](std::uint32_t i, std::uint32_t j)
  {
    const double reach = r[i] + r[j] + pair_range + skin_;
    return j > i && (x[i] - x[j]).squaredNorm() < reach * reach &&
           (!body || (*body)[i] != (*body)[j]);
  };
  dropped_with_state_ = relayout(
    n, pool,
    [&](std::size_t i, auto&& emit)
    {
      grid.for_each_near(std::uint32_t(i),
                         [&](std::uint32_t j)
                         {
                           if (near(std::uint32_t(i), j))
                             emit(j);
                         });
    },
    store.pairs);

  // Incoming pairs per sphere, in pair order so the force sums have a fixed order.
  const std::vector<std::uint32_t>& partner = store.pairs.other;
  incoming_begin.assign(n + 1, 0);
  for (std::uint32_t j : partner)
    ++incoming_begin[j + 1];
  std::partial_sum(incoming_begin.begin(), incoming_begin.end(), incoming_begin.begin());
  incoming_pair.resize(partner.size());
  std::vector<std::uint32_t> fill(incoming_begin.begin(), incoming_begin.end() - 1);
  for (std::uint32_t p = 0; p < partner.size(); ++p)
    incoming_pair[fill[partner[p]]++] = p;

  auto near_wall = [&](std::size_t i, const Wall& w)
  {
    const double reach = r[i] + skin_;
    return (x[i] - w.closest_point(x[i])).squaredNorm() < reach * reach;
  };
  dropped_with_state_ += relayout(
    n, pool,
    [&](std::size_t i, auto&& emit)
    {
      for (std::uint32_t w = 0; w < walls.size(); ++w)
        if (near_wall(i, walls[w]))
          emit(w);
    },
    store.walls);

  position_at_build_ = x;
  radius_at_build_ = r;
  wall_origin_at_build_.clear();
  for (const Wall& w : walls)
    wall_origin_at_build_.push_back(w.origin);
  valid_ = true;
  ++builds_;
}

double NeighbourList::max_radius_growth(const std::vector<double>& radius) const
{
  double g = 0.0;
  for (std::size_t i = 0; i < radius.size() && i < radius_at_build_.size(); ++i)
    g = std::max(g, radius[i] - radius_at_build_[i]);
  return g;
}

bool NeighbourList::needs_rebuild(double max_sphere_displacement,
                                  const std::vector<Wall>& walls) const
{
  if (!valid_ || walls.size() != wall_origin_at_build_.size())
    return true;
  if (2.0 * max_sphere_displacement >= skin_)
    return true;
  double wall_move = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w)
    wall_move = std::max(wall_move, (walls[w].origin - wall_origin_at_build_[w]).norm());
  return max_sphere_displacement + wall_move >= skin_;
}

std::size_t NeighbourList::memory_bytes() const
{
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(incoming_begin) + bytes(incoming_pair) + bytes(position_at_build_) +
         bytes(radius_at_build_) + bytes(wall_origin_at_build_);
}
} // namespace shearbox

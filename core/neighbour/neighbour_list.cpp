#include "neighbour/neighbour_list.hpp"

#include <algorithm>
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

/// Copies the history of entries that exist in both lists. Both key lists are sorted.
void carry_history(const std::uint32_t* old_key, const ContactHistory* old_history,
                   std::size_t old_count, const std::uint32_t* new_key,
                   ContactHistory* new_history, std::size_t new_count)
{
  std::size_t a = 0;
  for (std::size_t b = 0; b < new_count; ++b)
  {
    while (a < old_count && old_key[a] < new_key[b])
      ++a;
    new_history[b] = (a < old_count && old_key[a] == new_key[b]) ? old_history[a] : ContactHistory{};
  }
}

/// Rebuilds one CSR list with its contact history: candidates(i, emit) emits the keys (partner
/// particle or wall) of item i. Counted, then filled, in parallel over items; each item's keys
/// are sorted so the history of entries present before and after is found by a merge.
template <class Candidates>
void rebuild_with_history(std::size_t n, ThreadPool& pool, Candidates&& candidates,
                          std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& key,
                          std::vector<ContactHistory>& history)
{
  std::vector<std::uint32_t> new_begin(n + 1, 0);
  pool.parallel_for(n,
                    [&](std::size_t b, std::size_t e, unsigned)
                    {
                      for (std::size_t i = b; i < e; ++i)
                      {
                        std::uint32_t count = 0;
                        candidates(i, [&](std::uint32_t) { ++count; });
                        new_begin[i + 1] = count;
                      }
                    });
  std::partial_sum(new_begin.begin(), new_begin.end(), new_begin.begin());
  std::vector<std::uint32_t> new_key(new_begin[n]);
  std::vector<ContactHistory> new_history(new_begin[n]);
  const bool had_list = begin.size() == n + 1;
  pool.parallel_for(n,
                    [&](std::size_t b, std::size_t e, unsigned)
                    {
                      for (std::size_t i = b; i < e; ++i)
                      {
                        std::uint32_t* out = new_key.data() + new_begin[i];
                        std::uint32_t k = 0;
                        candidates(i, [&](std::uint32_t j) { out[k++] = j; });
                        std::sort(out, out + k);
                        if (had_list)
                          carry_history(key.data() + begin[i], history.data() + begin[i],
                                        begin[i + 1] - begin[i], out, new_history.data() + new_begin[i], k);
                      }
                    });
  begin = std::move(new_begin);
  key = std::move(new_key);
  history = std::move(new_history);
}
} // namespace

void NeighbourList::build(const Particles& particles, const std::vector<Wall>& walls, double skin,
                          ThreadPool& pool)
{
  skin_ = skin;
  build_pairs(particles, pool);
  build_walls(particles, walls, pool);
  position_at_build_ = particles.position;
  radius_at_build_ = particles.radius;
  wall_origin_at_build_.clear();
  for (const Wall& w : walls)
    wall_origin_at_build_.push_back(w.origin);
  valid_ = true;
  ++builds_;
}

void NeighbourList::build_pairs(const Particles& particles, ThreadPool& pool)
{
  const std::size_t n = particles.size();
  const auto& x = particles.position;
  const auto& r = particles.radius;
  const double rmax = n ? *std::max_element(r.begin(), r.end()) : 0.0;
  CellGrid grid;
  grid.build(x, 2.0 * rmax + skin_);

  auto near = [&](std::uint32_t i, std::uint32_t j)
  {
    const double reach = r[i] + r[j] + skin_;
    return j > i && (x[i] - x[j]).squaredNorm() < reach * reach;
  };

  rebuild_with_history(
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
    pair_begin, partner, pair_history);

  // Incoming pairs per particle, in pair order so the force sums have a fixed order.
  incoming_begin.assign(n + 1, 0);
  for (std::uint32_t j : partner)
    ++incoming_begin[j + 1];
  std::partial_sum(incoming_begin.begin(), incoming_begin.end(), incoming_begin.begin());
  incoming_pair.resize(partner.size());
  std::vector<std::uint32_t> fill(incoming_begin.begin(), incoming_begin.end() - 1);
  for (std::uint32_t p = 0; p < partner.size(); ++p)
    incoming_pair[fill[partner[p]]++] = p;
}

void NeighbourList::build_walls(const Particles& particles, const std::vector<Wall>& walls,
                                ThreadPool& pool)
{
  auto near = [&](std::size_t i, const Wall& w)
  {
    const double reach = particles.radius[i] + skin_;
    return (particles.position[i] - w.closest_point(particles.position[i])).squaredNorm() < reach * reach;
  };
  rebuild_with_history(
    particles.size(), pool,
    [&](std::size_t i, auto&& emit)
    {
      for (std::uint32_t w = 0; w < walls.size(); ++w)
        if (near(i, walls[w]))
          emit(w);
    },
    wall_begin, wall_index, wall_history);
}

double NeighbourList::max_radius_growth(const Particles& particles) const
{
  double g = 0.0;
  for (std::size_t i = 0; i < particles.size() && i < radius_at_build_.size(); ++i)
    g = std::max(g, particles.radius[i] - radius_at_build_[i]);
  return g;
}

bool NeighbourList::needs_rebuild(double max_particle_displacement,
                                  const std::vector<Wall>& walls) const
{
  if (!valid_ || walls.size() != wall_origin_at_build_.size())
    return true;
  if (2.0 * max_particle_displacement >= skin_)
    return true;
  double wall_move = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w)
    wall_move = std::max(wall_move, (walls[w].origin - wall_origin_at_build_[w]).norm());
  return max_particle_displacement + wall_move >= skin_;
}
} // namespace shearbox

#include "protocol/specimen_generator.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <numbers>
#include <numeric>

namespace shearbox
{
std::uint64_t SeededRandom::next()
{
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SeededRandom::uniform() { return double(next() >> 11) * 0x1.0p-53; }

std::vector<double> sample_diameters(const SpecimenSpec& spec, SeededRandom& random)
{
  const Vec3 size = spec.upper - spec.lower;
  const double target = (1.0 - spec.porosity) * size.prod();
  const double a = spec.diameter_min, b = spec.diameter_max;
  std::vector<double> d;
  double volume = 0.0;
  while (volume < target)
  {
    const double u = random.uniform();
    double di = a + (b - a) * u;
    if (spec.distribution == SizeDistribution::UniformByMass && b > a)
    {
      // Inverse CDF of p(D) ~ D^-3 on [a, b]: equal solid volume per diameter interval.
      const double ia2 = 1.0 / (a * a), ib2 = 1.0 / (b * b);
      di = 1.0 / std::sqrt(ia2 - u * (ia2 - ib2));
    }
    d.push_back(di);
    volume += std::numbers::pi / 6.0 * di * di * di;
  }
  return d;
}

SimulationState generate_specimen(const SpecimenSpec& spec, double density, double density_scale,
                            double initial_fraction)
{
  SeededRandom random(spec.seed);
  std::vector<double> diameters = sample_diameters(spec, random);
  // Largest first: big spheres are the hardest to fit.
  std::sort(diameters.begin(), diameters.end(), std::greater<>());
  const Vec3 size = spec.upper - spec.lower;
  const double cell = std::max(initial_fraction * spec.diameter_max, 1e-12);
  const auto nx = std::size_t(size.x() / cell) + 1, ny = std::size_t(size.y() / cell) + 1,
             nz = std::size_t(size.z() / cell) + 1;
  auto cell_of = [&](const Vec3& x)
  {
    const Vec3 c = (x - spec.lower) / cell;
    auto clampi = [](double v, std::size_t n) { return std::min(std::size_t(std::max(v, 0.0)), n - 1); };
    return std::array<std::size_t, 3>{clampi(c.x(), nx), clampi(c.y(), ny), clampi(c.z(), nz)};
  };
  std::vector<std::vector<std::uint32_t>> grid(nx * ny * nz);
  struct Placed
  {
    Vec3 x;
    double r;
  };
  std::vector<Placed> placed;
  placed.reserve(diameters.size());
  const int tries = spec.avoid_overlap ? 200 : 1;
  for (double d : diameters)
  {
    const double r = 0.5 * d;
    Vec3 x;
    for (int t = 0; t < tries; ++t)
    {
      x = Vec3(random.uniform(spec.lower.x() + r, spec.upper.x() - r),
               random.uniform(spec.lower.y() + r, spec.upper.y() - r),
               random.uniform(spec.lower.z() + r, spec.upper.z() - r));
      if (!spec.avoid_overlap)
        break;
      const auto c = cell_of(x);
      bool clash = false;
      for (std::size_t iz = c[2] ? c[2] - 1 : 0; iz <= std::min(c[2] + 1, nz - 1) && !clash; ++iz)
        for (std::size_t iy = c[1] ? c[1] - 1 : 0; iy <= std::min(c[1] + 1, ny - 1) && !clash; ++iy)
          for (std::size_t ix = c[0] ? c[0] - 1 : 0; ix <= std::min(c[0] + 1, nx - 1) && !clash; ++ix)
            for (std::uint32_t j : grid[(iz * ny + iy) * nx + ix])
            {
              const double reach = initial_fraction * (r + placed[j].r);
              if ((placed[j].x - x).squaredNorm() < reach * reach)
              {
                clash = true;
                break;
              }
            }
      if (!clash)
        break;
    }
    const auto c = cell_of(x);
    grid[(c[2] * ny + c[1]) * nx + c[0]].push_back(std::uint32_t(placed.size()));
    placed.push_back({x, r});
  }
  // Order by (z, y, x) cell of the full-size spheres so that neighbours are near in memory.
  const double sort_cell = spec.diameter_max;
  const auto sx = std::uint64_t(size.x() / sort_cell) + 1, sy = std::uint64_t(size.y() / sort_cell) + 1;
  auto key = [&](const Placed& p)
  {
    const Vec3 c = (p.x - spec.lower) / sort_cell;
    return (std::uint64_t(c.z()) * sy + std::uint64_t(c.y())) * sx + std::uint64_t(c.x());
  };
  std::stable_sort(placed.begin(), placed.end(),
                   [&](const Placed& p, const Placed& q) { return key(p) < key(q); });
  SimulationState state;
  for (const Placed& p : placed)
    state.add_sphere(p.x, initial_fraction * p.r, density, density_scale);
  return state;
}
} // namespace shearbox

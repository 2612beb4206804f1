#include "protocol/specimen_generator.hpp"

#include "model/clump_shape.hpp"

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

ClumpTemplate clump_template(const SpecimenSpec& spec)
{
  const int n = spec.clump_spheres;
  std::vector<Vec3> centres;
  const std::vector<double> radii(std::size_t(n), 1.0);
  // Members of radius 1 in a row along x, the outer surfaces 2 x aspect ratio apart.
  const double spacing = 2.0 * (spec.clump_aspect_ratio - 1.0) / double(n - 1);
  for (int k = 0; k < n; ++k)
    centres.emplace_back((double(k) - 0.5 * double(n - 1)) * spacing, 0.0, 0.0);
  const ClumpMassProperties unit = clump_mass_properties(centres, radii);
  // Scaled to the volume of the unit sphere: lengths by s, volume by s^3, moments by s^5.
  const double s = std::cbrt(sphere_volume(1.0) / unit.volume);
  ClumpTemplate t;
  t.member_radius = s;
  for (const Vec3& o : unit.member_offsets)
    t.offsets.push_back(s * o);
  t.volume = unit.volume * s * s * s;
  t.moments = unit.principal_moments * std::pow(s, 5);
  t.enclosing_radius = 0.0;
  for (const Vec3& o : t.offsets)
    t.enclosing_radius = std::max(t.enclosing_radius, o.norm() + t.member_radius);
  return t;
}

namespace
{
/// A rotation drawn uniformly (Shoemake 1992, "Uniform random rotations", Graphics Gems III).
Quat random_orientation(SeededRandom& random)
{
  const double u1 = random.uniform(), u2 = 2.0 * std::numbers::pi * random.uniform(),
               u3 = 2.0 * std::numbers::pi * random.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3));
}
} // namespace

SimulationState generate_specimen(const SpecimenSpec& spec, double density, double density_scale,
                            double initial_fraction)
{
  SeededRandom random(spec.seed);
  std::vector<double> diameters = sample_diameters(spec, random);
  const bool clumps = spec.clump_spheres > 1;
  const ClumpTemplate clump = clumps ? clump_template(spec) : ClumpTemplate{};
  // Largest first: big spheres are the hardest to fit.
  std::sort(diameters.begin(), diameters.end(), std::greater<>());
  const Vec3 size = spec.upper - spec.lower;
  const double cell = std::max(initial_fraction * spec.diameter_max * clump.enclosing_radius, 1e-12);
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
    double r; ///< of the enclosing sphere
    Quat orientation;
  };
  std::vector<Placed> placed;
  placed.reserve(diameters.size());
  const int tries = spec.avoid_overlap ? 200 : 1;
  // Whether grains (x, r, q) and p, shrunk to the initial fraction, overlap: sphere to sphere, or
  // member to member for clumps (their enclosing spheres overlap far more often than they do).
  auto overlap = [&](const Vec3& x, double r, const Quat& q, const Placed& p)
  {
    const double reach = initial_fraction * (r + p.r);
    if ((p.x - x).squaredNorm() >= reach * reach)
      return false;
    if (!clumps)
      return true;
    const double member_reach = 2.0 * initial_fraction * clump.member_radius;
    const double s = r / clump.enclosing_radius, sp = p.r / clump.enclosing_radius;
    for (const Vec3& a : clump.offsets)
      for (const Vec3& b : clump.offsets)
      {
        const Vec3 gap = (x + initial_fraction * s * (q * a)) - (p.x + initial_fraction * sp * (p.orientation * b));
        const double together = 0.5 * member_reach * (s + sp);
        if (gap.squaredNorm() < together * together)
          return true;
      }
    return false;
  };
  for (double d : diameters)
  {
    const double r = 0.5 * d * clump.enclosing_radius;
    Vec3 x;
    Quat q = Quat::Identity();
    for (int t = 0; t < tries; ++t)
    {
      x = Vec3(random.uniform(spec.lower.x() + r, spec.upper.x() - r),
               random.uniform(spec.lower.y() + r, spec.upper.y() - r),
               random.uniform(spec.lower.z() + r, spec.upper.z() - r));
      if (clumps)
        q = random_orientation(random);
      if (!spec.avoid_overlap)
        break;
      const auto c = cell_of(x);
      bool clash = false;
      for (std::size_t iz = c[2] ? c[2] - 1 : 0; iz <= std::min(c[2] + 1, nz - 1) && !clash; ++iz)
        for (std::size_t iy = c[1] ? c[1] - 1 : 0; iy <= std::min(c[1] + 1, ny - 1) && !clash; ++iy)
          for (std::size_t ix = c[0] ? c[0] - 1 : 0; ix <= std::min(c[0] + 1, nx - 1) && !clash; ++ix)
            for (std::uint32_t j : grid[(iz * ny + iy) * nx + ix])
              if (overlap(x, r, q, placed[j]))
              {
                clash = true;
                break;
              }
      if (!clash)
        break;
    }
    const auto c = cell_of(x);
    grid[(c[2] * ny + c[1]) * nx + c[0]].push_back(std::uint32_t(placed.size()));
    placed.push_back({x, r, q});
  }
  // Order by cell of the full-size spheres, so that neighbours are near in memory, in slabs across
  // the longer of y and z: the smaller a slab's face, the fewer spheres a sweep keeps in cache
  // and the fewer pairs a thread's range shares with the next (its boundary is such a face; in
  // the reference box 60 x 24 mm across y against 60 x 60 across z). Never across x: the shear
  // carries grains along x, and the order is made only here.
  const double sort_cell = spec.diameter_max;
  auto cells = [&](double extent) { return std::uint64_t(extent / sort_cell) + 1; };
  const bool slabs_across_y = size.y() >= size.z();
  const std::uint64_t sx = cells(size.x()), s_mid = cells(slabs_across_y ? size.z() : size.y());
  auto key = [&](const Placed& p)
  {
    const Vec3 c = (p.x - spec.lower) / sort_cell;
    const auto slab = std::uint64_t(slabs_across_y ? c.y() : c.z());
    const auto mid = std::uint64_t(slabs_across_y ? c.z() : c.y());
    return (slab * s_mid + mid) * sx + std::uint64_t(c.x());
  };
  std::stable_sort(placed.begin(), placed.end(),
                   [&](const Placed& p, const Placed& q) { return key(p) < key(q); });
  SimulationState state;
  for (const Placed& p : placed)
  {
    if (!clumps)
    {
      state.add_sphere(p.x, initial_fraction * p.r, density, density_scale);
      continue;
    }
    const double s = initial_fraction * p.r / clump.enclosing_radius; // the grain's size, shrunk
    std::vector<Vec3> offsets;
    for (const Vec3& o : clump.offsets)
      offsets.push_back(s * o);
    state.add_clump(p.x, p.orientation, offsets,
                    std::vector<double>(offsets.size(), s * clump.member_radius),
                    clump.volume * s * s * s, clump.moments * std::pow(s, 5), density, density_scale);
  }
  return state;
}
} // namespace shearbox

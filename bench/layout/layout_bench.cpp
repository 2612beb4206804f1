// Which array layout should hold particle positions, velocities and forces? Two candidates:
//   interleaved  x, y, z of a particle side by side (std::vector<Vec3>), what core/state uses;
//   split        one array per component (x[], y[], z[]), what wide SIMD loads prefer.
// The three kernels of a step are timed with each layout on the same packing:
//   pair sweep   the engine's inner loop: every listed pair (j > i) of particle i, its distance,
//                and for touching pairs a normal spring force summed on i and stored per pair;
//   pair filter  the same distance test as a branch-free loop over all listed pairs, the part a
//                compiler can vectorise (with AVX2 gathers when built for the host);
//   update       the particle update: v += dt F / m, x += dt v.
// Each runs on particles in spatial order (as after a sort along the grid) and shuffled (as after
// random insertion), since the gathers of the pair kernels depend on the order more than on the
// layout. The sums of both layouts must agree bit for bit (--check exits 1 if not).
#include "model/vec3.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

namespace
{
using shearbox::Vec3;

struct Packing
{
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<std::uint32_t> begin; // own pairs of i: other[begin[i] .. begin[i+1])
  std::vector<std::uint32_t> other;
};

// Real-size grains (D 1.2-2.15 mm) on a jittered cubic lattice whose spacing gives a
// coordination near that of a consolidated specimen, listed with a skin like the engine's.
Packing make_packing(std::size_t n, bool shuffled, unsigned seed)
{
  const double spacing = 1.43e-3;
  const double skin = 0.06e-3;
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> diameter(1.2e-3, 2.15e-3);
  std::uniform_real_distribution<double> jitter(-0.12e-3, 0.12e-3);
  Packing p;
  for (std::size_t k = 0; k < n; ++k)
  {
    const double i = static_cast<double>(k % side);
    const double j = static_cast<double>((k / side) % side);
    const double l = static_cast<double>(k / (side * side));
    p.position.emplace_back(i * spacing + jitter(rng), j * spacing + jitter(rng),
                            l * spacing + jitter(rng));
    p.radius.push_back(0.5 * diameter(rng));
  }
  if (shuffled)
  {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    Packing s;
    for (std::size_t k : order)
    {
      s.position.push_back(p.position[k]);
      s.radius.push_back(p.radius[k]);
    }
    p.position.swap(s.position);
    p.radius.swap(s.radius);
  }
  // Cell search on the lattice cell size; fine for a benchmark's one-off build.
  const double cell = 2.15e-3 + skin;
  std::vector<std::vector<std::uint32_t>> cells;
  const auto cells_per_side = static_cast<std::size_t>(std::ceil(static_cast<double>(side) * spacing / cell)) + 2;
  cells.resize(cells_per_side * cells_per_side * cells_per_side);
  auto cell_of = [&](const Vec3& x, int dx, int dy, int dz) -> long
  {
    const long cx = static_cast<long>(std::floor(x.x() / cell)) + 1 + dx;
    const long cy = static_cast<long>(std::floor(x.y() / cell)) + 1 + dy;
    const long cz = static_cast<long>(std::floor(x.z() / cell)) + 1 + dz;
    const long m = static_cast<long>(cells_per_side);
    if (cx < 0 || cy < 0 || cz < 0 || cx >= m || cy >= m || cz >= m)
      return -1;
    return (cz * m + cy) * m + cx;
  };
  for (std::size_t k = 0; k < n; ++k)
    cells[static_cast<std::size_t>(cell_of(p.position[k], 0, 0, 0))].push_back(
      static_cast<std::uint32_t>(k));
  p.begin.push_back(0);
  for (std::size_t k = 0; k < n; ++k)
  {
    std::vector<std::uint32_t> mine;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
        {
          const long c = cell_of(p.position[k], dx, dy, dz);
          if (c < 0)
            continue;
          for (std::uint32_t j : cells[static_cast<std::size_t>(c)])
          {
            const double reach = p.radius[k] + p.radius[j] + skin;
            if (j > k && (p.position[k] - p.position[j]).squaredNorm() < reach * reach)
              mine.push_back(j);
          }
        }
    std::sort(mine.begin(), mine.end());
    p.other.insert(p.other.end(), mine.begin(), mine.end());
    p.begin.push_back(static_cast<std::uint32_t>(p.other.size()));
  }
  return p;
}

constexpr double stiffness = 1.9e6; // N/m, the bench's linear spring
constexpr double dt = 2e-7;

double inverse_mass(double radius)
{
  return 1.0 / (2650.0 * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius);
}

struct Interleaved
{
  std::vector<Vec3> x, v, f;
  std::vector<Vec3> pair_force;
  std::vector<double> radius, inv_mass;
  std::vector<std::uint8_t> touching;
};

struct Split
{
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz;
  std::vector<double> pfx, pfy, pfz;
  std::vector<double> radius, inv_mass;
  std::vector<std::uint8_t> touching;
};

void pair_sweep(Interleaved& s, const Packing& p)
{
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec3 xi = s.x[i];
    const double ri = s.radius[i];
    Vec3 fi = Vec3::Zero();
    for (std::uint32_t q = p.begin[i]; q < p.begin[i + 1]; ++q)
    {
      const std::uint32_t j = p.other[q];
      const Vec3 d = xi - s.x[j];
      const double rsum = ri + s.radius[j];
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum)
        continue;
      const double dist = std::sqrt(dist2);
      const Vec3 force = (stiffness * (rsum - dist) / dist) * d;
      fi += force;
      s.pair_force[q] = force;
    }
    s.f[i] = fi;
  }
}

void pair_sweep(Split& s, const Packing& p)
{
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double xi = s.x[i], yi = s.y[i], zi = s.z[i];
    const double ri = s.radius[i];
    double fx = 0.0, fy = 0.0, fz = 0.0;
    for (std::uint32_t q = p.begin[i]; q < p.begin[i + 1]; ++q)
    {
      const std::uint32_t j = p.other[q];
      const double dx = xi - s.x[j], dy = yi - s.y[j], dz = zi - s.z[j];
      const double rsum = ri + s.radius[j];
      const double dist2 = dx * dx + dy * dy + dz * dz;
      if (dist2 >= rsum * rsum)
        continue;
      const double dist = std::sqrt(dist2);
      const double scale = stiffness * (rsum - dist) / dist;
      fx += scale * dx;
      fy += scale * dy;
      fz += scale * dz;
      s.pfx[q] = scale * dx;
      s.pfy[q] = scale * dy;
      s.pfz[q] = scale * dz;
    }
    s.fx[i] = fx;
    s.fy[i] = fy;
    s.fz[i] = fz;
  }
}

// The distance test alone, over a flat list of (i, j): what a vectorised kernel would do first.
void pair_filter(Interleaved& s, const std::vector<std::uint32_t>& owner, const Packing& p)
{
  const std::size_t m = p.other.size();
  const Vec3* x = s.x.data();
  const double* r = s.radius.data();
  for (std::size_t q = 0; q < m; ++q)
  {
    const std::uint32_t i = owner[q], j = p.other[q];
    const double dx = x[i].x() - x[j].x(), dy = x[i].y() - x[j].y(), dz = x[i].z() - x[j].z();
    const double rsum = r[i] + r[j];
    s.touching[q] = dx * dx + dy * dy + dz * dz < rsum * rsum;
  }
}

void pair_filter(Split& s, const std::vector<std::uint32_t>& owner, const Packing& p)
{
  const std::size_t m = p.other.size();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *r = s.radius.data();
  for (std::size_t q = 0; q < m; ++q)
  {
    const std::uint32_t i = owner[q], j = p.other[q];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double rsum = r[i] + r[j];
    s.touching[q] = dx * dx + dy * dy + dz * dz < rsum * rsum;
  }
}

// A tiny step, so positions stay where the pair lists were built over many repetitions.
void update(Interleaved& s)
{
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    s.v[i] += (dt * s.inv_mass[i]) * s.f[i];
    s.x[i] += 1e-12 * s.v[i];
  }
}

void update(Split& s)
{
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double a = dt * s.inv_mass[i];
    s.vx[i] += a * s.fx[i];
    s.vy[i] += a * s.fy[i];
    s.vz[i] += a * s.fz[i];
    s.x[i] += 1e-12 * s.vx[i];
    s.y[i] += 1e-12 * s.vy[i];
    s.z[i] += 1e-12 * s.vz[i];
  }
}

Interleaved interleaved_from(const Packing& p)
{
  Interleaved s;
  const std::size_t n = p.position.size();
  s.x = p.position;
  s.v.assign(n, Vec3::Zero());
  s.f.assign(n, Vec3::Zero());
  s.pair_force.assign(p.other.size(), Vec3::Zero());
  s.radius = p.radius;
  for (double r : p.radius)
    s.inv_mass.push_back(inverse_mass(r));
  s.touching.assign(p.other.size(), 0);
  return s;
}

Split split_from(const Packing& p)
{
  Split s;
  const std::size_t n = p.position.size(), m = p.other.size();
  for (const Vec3& x : p.position)
  {
    s.x.push_back(x.x());
    s.y.push_back(x.y());
    s.z.push_back(x.z());
  }
  for (auto* a : {&s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz})
    a->assign(n, 0.0);
  for (auto* a : {&s.pfx, &s.pfy, &s.pfz})
    a->assign(m, 0.0);
  s.radius = p.radius;
  for (double r : p.radius)
    s.inv_mass.push_back(inverse_mass(r));
  s.touching.assign(m, 0);
  return s;
}

// Fastest of several timed blocks of `reps` calls, in ns per item.
template <class F>
double time_ns(F&& f, int reps, int blocks, std::size_t items)
{
  double best = 1e300;
  f(); // warm the caches and the pages
  for (int b = 0; b < blocks; ++b)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
      f();
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
    best = std::min(best, ns / (reps * static_cast<double>(items)));
  }
  return best;
}

double sum_of(const Interleaved& s)
{
  double t = 0.0;
  for (std::size_t i = 0; i < s.x.size(); ++i)
    t += s.f[i].x() + 2.0 * s.f[i].y() + 3.0 * s.f[i].z() + s.x[i].sum();
  for (std::uint8_t b : s.touching)
    t += b;
  return t;
}

double sum_of(const Split& s)
{
  double t = 0.0;
  for (std::size_t i = 0; i < s.x.size(); ++i)
    t += s.fx[i] + 2.0 * s.fy[i] + 3.0 * s.fz[i] + ((s.x[i] + s.y[i]) + s.z[i]);
  for (std::uint8_t b : s.touching)
    t += b;
  return t;
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Times the pair and update kernels with interleaved and split x/y/z arrays"};
  std::size_t particles = 19300;
  int reps = 20;
  bool check = false;
  app.add_option("--particles", particles, "Number of spheres (default: real size)")->check(CLI::Range(8, 5000000));
  app.add_option("--reps", reps, "Kernel calls per timed block")->check(CLI::Range(1, 1000000));
  app.add_flag("--check", check, "Run each kernel a few times and compare the layouts' sums only");
  CLI11_PARSE(app, argc, argv);

  int mismatches = 0;
  for (bool shuffled : {false, true})
  {
    const Packing p = make_packing(particles, shuffled, 7);
    std::vector<std::uint32_t> owner(p.other.size());
    for (std::size_t i = 0; i + 1 < p.begin.size(); ++i)
      std::fill(owner.begin() + p.begin[i], owner.begin() + p.begin[i + 1], static_cast<std::uint32_t>(i));
    Interleaved a = interleaved_from(p);
    Split b = split_from(p);
    const std::size_t n = p.position.size(), m = p.other.size();
    const int r = check ? 1 : reps;
    const int blocks = check ? 1 : 7;
    const double sweep_a = time_ns([&] { pair_sweep(a, p); }, r, blocks, m);
    const double sweep_b = time_ns([&] { pair_sweep(b, p); }, r, blocks, m);
    const double filter_a = time_ns([&] { pair_filter(a, owner, p); }, r, blocks, m);
    const double filter_b = time_ns([&] { pair_filter(b, owner, p); }, r, blocks, m);
    const double update_a = time_ns([&] { update(a); }, r, blocks, n);
    const double update_b = time_ns([&] { update(b); }, r, blocks, n);
    std::size_t touching = 0;
    for (std::uint8_t t : a.touching)
      touching += t;
    const bool same = sum_of(a) == sum_of(b);
    mismatches += same ? 0 : 1;
    fmt::print("{} order: {} particles, {:.2f} listed pairs and {:.2f} contacts per particle (j > i); sums {}\n",
               shuffled ? "shuffled" : "spatial", n, double(m) / double(n), double(touching) / double(n),
               same ? "agree" : "DIFFER");
    if (check)
      continue;
    fmt::print("  {:<12} {:>12} {:>12} {:>8}\n", "kernel", "interleaved", "split", "ratio");
    fmt::print("  {:<12} {:>9.2f} ns {:>9.2f} ns {:>8.2f}   per listed pair\n", "pair sweep", sweep_a, sweep_b, sweep_b / sweep_a);
    fmt::print("  {:<12} {:>9.2f} ns {:>9.2f} ns {:>8.2f}   per listed pair\n", "pair filter", filter_a, filter_b, filter_b / filter_a);
    fmt::print("  {:<12} {:>9.2f} ns {:>9.2f} ns {:>8.2f}   per particle\n", "update", update_a, update_b, update_b / update_a);
  }
  return mismatches == 0 ? 0 : 1;
}

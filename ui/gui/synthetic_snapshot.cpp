#include "gui/synthetic_snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace shearbox::gui
{
Snapshot synthetic_snapshot(const SyntheticSpec& spec)
{
  Snapshot s;
  s.stage = "shear";
  s.step = 1;
  s.shear_displacement = 0.002;
  // The smallest lattice with enough sites and cells close to cubic.
  const double cell = std::cbrt(spec.box.prod() / double(spec.particles));
  const int nx = std::max(1, int(std::ceil(spec.box.x() / cell)));
  const int ny = std::max(1, int(std::ceil(spec.box.y() / cell)));
  const int nz = std::max(1, int(std::ceil(double(spec.particles) / double(nx * ny))));
  const Vec3 step(spec.box.x() / nx, spec.box.y() / ny, spec.box.z() / nz);
  std::mt19937 random(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto site = [&](int i, int j, int k) { return std::int32_t((k * ny + j) * nx + i); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        if (s.position.size() == spec.particles)
          break;
        const Vec3 jitter = 0.15 * Vec3(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
        s.position.push_back(Vec3((i + 0.5 + jitter.x()) * step.x(), (j + 0.5 + jitter.y()) * step.y(),
                                  (k + 0.5 + jitter.z()) * step.z()));
        s.id.push_back(std::int64_t(s.radius.size()));
        s.radius.push_back(spec.radius_min + (spec.radius_max - spec.radius_min) * unit(random));
        s.velocity.push_back(Vec3(0.05 * (k + 0.5) / nz, 0.0, 0.001 * (unit(random) - 0.5)));
        s.spin.push_back(Vec3(0.0, 10.0 * (unit(random) - 0.5), 0.0));
        s.displacement.push_back(Vec3(0.002 * (k + 0.5) / nz, 0.0, 0.0002 * (unit(random) - 0.5)));
      }
  // Lattice neighbours in +x, +y, +z, kept with the probability that gives the contact count.
  const auto n = std::int32_t(s.position.size());
  const double keep = std::min(1.0, double(spec.contacts) / (2.75 * double(n))); // ~2.75 in-box neighbours a site
  std::exponential_distribution<double> force(1.0); // N, the usual exponential tail of granular forces
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        const std::int32_t a = site(i, j, k);
        if (a >= n)
          continue;
        for (const std::int32_t b : {i + 1 < nx ? site(i + 1, j, k) : n, j + 1 < ny ? site(i, j + 1, k) : n,
                                     k + 1 < nz ? site(i, j, k + 1) : n})
        {
          if (b >= n || unit(random) > keep || s.contact_pair.size() >= spec.contacts)
            continue;
          const Vec3 pa = s.position[std::size_t(a)], pb = s.position[std::size_t(b)];
          s.contact_pair.push_back({a, b});
          s.contact_point.push_back(0.5 * (pa + pb));
          s.contact_normal.push_back((pa - pb).normalized());
          s.normal_force.push_back(force(random));
          s.shear_force.push_back(Vec3::Zero());
          s.rolling_moment.push_back(Vec3::Zero());
          s.bridge_force.push_back(0.0);
        }
      }
  // Floor and cap, so that the box frames the specimen as in a real snapshot.
  s.walls.push_back({"floor", Vec3::Zero(), Vec3(spec.box.x(), 0, 0), Vec3(0, spec.box.y(), 0)});
  s.walls.push_back({"cap", Vec3(0, 0, spec.box.z()), Vec3(spec.box.x(), 0, 0), Vec3(0, spec.box.y(), 0)});
  return s;
}
} // namespace shearbox::gui

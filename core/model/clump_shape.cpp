#include "model/clump_shape.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace shearbox
{
namespace
{
/// Whether every member touches or overlaps the others, transitively.
bool connected(const std::vector<Vec3>& centres, const std::vector<double>& radii)
{
  const std::size_t n = centres.size();
  std::vector<bool> reached(n, false);
  std::vector<std::size_t> frontier{0};
  reached[0] = true;
  while (!frontier.empty())
  {
    const std::size_t i = frontier.back();
    frontier.pop_back();
    for (std::size_t j = 0; j < n; ++j)
      if (!reached[j] && (centres[i] - centres[j]).norm() <= radii[i] + radii[j])
      {
        reached[j] = true;
        frontier.push_back(j);
      }
  }
  return std::all_of(reached.begin(), reached.end(), [](bool r) { return r; });
}
} // namespace

ClumpMassProperties clump_mass_properties(const std::vector<Vec3>& centres,
                                          const std::vector<double>& radii,
                                          int columns_per_diameter)
{
  if (centres.empty() || centres.size() != radii.size())
    throw std::invalid_argument(fmt::format("a clump needs members: {} centres for {} radii",
                                            centres.size(), radii.size()));
  for (double r : radii)
    if (!(r > 0.0 && std::isfinite(r)))
      throw std::invalid_argument(fmt::format("a clump member has the radius {}", r));
  if (!connected(centres, radii))
    throw std::invalid_argument("the clump's members do not form one body: a member touches none "
                                "of the others");
  if (columns_per_diameter < 4)
    throw std::invalid_argument("a clump needs at least 4 grid columns across a member");

  Vec3 low = centres[0], high = centres[0];
  double smallest = radii[0];
  for (std::size_t m = 0; m < centres.size(); ++m)
  {
    low = low.cwiseMin(centres[m] - Vec3::Constant(radii[m]));
    high = high.cwiseMax(centres[m] + Vec3::Constant(radii[m]));
    smallest = std::min(smallest, radii[m]);
  }
  const double h = 2.0 * smallest / columns_per_diameter;
  const auto nx = static_cast<long>(std::ceil((high.x() - low.x()) / h));
  const auto ny = static_cast<long>(std::ceil((high.y() - low.y()) / h));

  // Zeroth, first and second moments of the union over the columns (midpoint rule in x and y,
  // exact in z; a column's width adds h^2/12 of spread in x and y).
  double v = 0.0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  std::vector<std::pair<double, double>> spans;
  for (long a = 0; a < nx; ++a)
    for (long b = 0; b < ny; ++b)
    {
      const double x = low.x() + (double(a) + 0.5) * h;
      const double y = low.y() + (double(b) + 0.5) * h;
      spans.clear();
      for (std::size_t m = 0; m < centres.size(); ++m)
      {
        const double dx = x - centres[m].x(), dy = y - centres[m].y();
        const double rho2 = dx * dx + dy * dy;
        if (rho2 < radii[m] * radii[m])
        {
          const double half = std::sqrt(radii[m] * radii[m] - rho2);
          spans.emplace_back(centres[m].z() - half, centres[m].z() + half);
        }
      }
      if (spans.empty())
        continue;
      std::sort(spans.begin(), spans.end());
      double m0 = 0.0, m1 = 0.0, m2 = 0.0; // integrals of 1, z, z^2 along the column
      auto add = [&](double lo, double hi)
      {
        m0 += hi - lo;
        m1 += 0.5 * (hi * hi - lo * lo);
        m2 += (hi * hi * hi - lo * lo * lo) / 3.0;
      };
      double lo = spans[0].first, hi = spans[0].second;
      for (std::size_t k = 1; k < spans.size(); ++k)
        if (spans[k].first > hi)
        {
          add(lo, hi);
          lo = spans[k].first;
          hi = spans[k].second;
        }
        else
          hi = std::max(hi, spans[k].second);
      add(lo, hi);
      const double area = h * h;
      v += area * m0;
      first += area * Vec3(x * m0, y * m0, m1);
      second(0, 0) += area * (x * x + h * h / 12.0) * m0;
      second(1, 1) += area * (y * y + h * h / 12.0) * m0;
      second(2, 2) += area * m2;
      second(0, 1) += area * x * y * m0;
      second(0, 2) += area * x * m1;
      second(1, 2) += area * y * m1;
    }
  second(1, 0) = second(0, 1);
  second(2, 0) = second(0, 2);
  second(2, 1) = second(1, 2);

  ClumpMassProperties p;
  p.volume = v;
  p.centre = first / v;
  // Second moments about the centre, then the inertia tensor I = tr(J) 1 - J.
  const Eigen::Matrix3d j = second - v * p.centre * p.centre.transpose();
  p.inertia = j.trace() * Eigen::Matrix3d::Identity() - j;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(p.inertia);
  p.principal_moments = eigen.eigenvalues();
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) // a rotation, not a reflection
    axes.col(2) = -axes.col(2);
  p.principal_frame = Quat(axes).normalized();
  for (const Vec3& c : centres)
    p.member_offsets.push_back(axes.transpose() * (c - p.centre));
  return p;
}
} // namespace shearbox

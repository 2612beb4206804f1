#include "scene/particle_quantity.hpp"

#include "measure/contact_count.hpp"
#include "scene/specimen_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shearbox::scene
{
const std::vector<ParticleQuantityInfo>& particle_quantities()
{
  static const std::vector<ParticleQuantityInfo> table = {
    {ParticleQuantity::Radius, "radius", "radius (mm)"},
    {ParticleQuantity::Displacement, "displacement", "displacement since start of shear (mm)"},
    {ParticleQuantity::VerticalDisplacement, "vertical-displacement", "vertical displacement (mm)"},
    {ParticleQuantity::Velocity, "velocity", "speed (mm/s)"},
    {ParticleQuantity::Spin, "spin", "spin (rad/s)"},
    {ParticleQuantity::BoxHalf, "box-half", "box half (0 lower, 1 upper)"},
    {ParticleQuantity::ContactCount, "contact-count", "contacts per particle (grains + walls)"},
    {ParticleQuantity::Grain, "grain", "grain (the spheres of a clump share a colour)"},
  };
  return table;
}

const ParticleQuantityInfo& info(ParticleQuantity quantity)
{
  for (const auto& entry : particle_quantities())
    if (entry.quantity == quantity)
      return entry;
  throw std::logic_error("unknown particle quantity");
}

ParticleQuantity parse_particle_quantity(const std::string& name)
{
  std::string allowed;
  for (const auto& entry : particle_quantities())
  {
    if (name == entry.name)
      return entry.quantity;
    allowed += allowed.empty() ? entry.name : std::string(", ") + entry.name;
  }
  throw std::invalid_argument("unknown particle quantity '" + name + "' (allowed: " + allowed + ")");
}

double shear_plane_height(const Snapshot& snapshot)
{
  // The upper box walls start at the shear plane; without walls fall back to the mid-height.
  double plane = 1e300;
  for (const auto& wall : snapshot.walls)
    if (is_upper_box_wall(wall))
      plane = std::min(plane, wall.origin.z());
  if (plane < 1e300)
    return plane;
  double low = 1e300, high = -1e300;
  for (const auto& p : snapshot.position)
  {
    low = std::min(low, p.z());
    high = std::max(high, p.z());
  }
  return snapshot.position.empty() ? 0.0 : 0.5 * (low + high);
}

std::vector<double> particle_values(const Snapshot& s, ParticleQuantity quantity)
{
  const std::size_t n = s.position.size();
  std::vector<double> values(n, 0.0);
  auto vector_or_zero = [n](const std::vector<Vec3>& v, std::size_t i)
  { return v.size() == n ? v[i] : Vec3::Zero(); };
  switch (quantity)
  {
  case ParticleQuantity::Radius:
    for (std::size_t i = 0; i < n; ++i)
      values[i] = 1e3 * s.radius[i];
    break;
  case ParticleQuantity::Displacement:
    for (std::size_t i = 0; i < n; ++i)
      values[i] = 1e3 * vector_or_zero(s.displacement, i).norm();
    break;
  case ParticleQuantity::VerticalDisplacement:
    for (std::size_t i = 0; i < n; ++i)
      values[i] = 1e3 * vector_or_zero(s.displacement, i).z();
    break;
  case ParticleQuantity::Velocity:
    for (std::size_t i = 0; i < n; ++i)
      values[i] = 1e3 * vector_or_zero(s.velocity, i).norm();
    break;
  case ParticleQuantity::Spin:
    for (std::size_t i = 0; i < n; ++i)
      values[i] = vector_or_zero(s.spin, i).norm();
    break;
  case ParticleQuantity::BoxHalf:
  {
    const double plane = shear_plane_height(s);
    for (std::size_t i = 0; i < n; ++i)
      values[i] = (s.position[i] - vector_or_zero(s.displacement, i)).z() > plane ? 1.0 : 0.0;
    break;
  }
  case ParticleQuantity::ContactCount:
  {
    const ContactCounts counts = contact_counts(s);
    for (std::size_t i = 0; i < n; ++i)
      values[i] = counts.total(i);
    break;
  }
  case ParticleQuantity::Grain:
    // Golden-ratio steps: consecutive grain ids (neighbours, as generated) land far apart.
    for (std::size_t i = 0; i < n; ++i)
    {
      const double g = double(s.grain.size() == n ? s.grain[i] : s.id[i]);
      values[i] = g * 0.6180339887498949 - std::floor(g * 0.6180339887498949);
    }
    break;
  }
  return values;
}
} // namespace shearbox::scene

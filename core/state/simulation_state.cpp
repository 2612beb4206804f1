#include "state/simulation_state.hpp"

#include <fmt/format.h>

#include <numbers>
#include <stdexcept>

namespace shearbox
{
namespace
{
/// Gathers array[order[k]] into position k.
template <class T>
void gather(std::vector<T>& array, const std::vector<std::uint32_t>& order)
{
  std::vector<T> out;
  out.reserve(order.size());
  for (std::uint32_t k : order)
    out.push_back(array[k]);
  array = std::move(out);
}

/// Re-keys a table through the sphere map (old index -> new index or no_sphere). For pairs, the
/// owner must precede its partner, so a pair whose order flipped swaps roles.
ContactTable rekey(const ContactTable& table, const std::vector<std::uint32_t>& sphere_map,
                   std::size_t sphere_count, bool pairs)
{
  std::vector<ContactEntry> entries;
  entries.reserve(table.size());
  for (std::uint32_t i = 0; i + 1 < table.begin.size(); ++i)
    for (std::uint32_t e = table.begin[i]; e < table.begin[i + 1]; ++e)
    {
      ContactEntry c{sphere_map[i], table.other[e], table.history[e], table.touching[e] != 0};
      if (c.first == SimulationState::no_sphere)
        continue;
      if (pairs)
      {
        c.second = sphere_map[c.second];
        if (c.second == SimulationState::no_sphere)
          continue;
        if (c.second < c.first)
        {
          std::swap(c.first, c.second);
          c.history = with_roles_swapped(c.history);
        }
      }
      entries.push_back(c);
    }
  return ContactTable::from_entries(sphere_count, std::move(entries));
}
} // namespace

SphereId SimulationState::add_sphere(const Vec3& centre, double radius, double density,
                                     double density_scale)
{
  const auto b = std::uint32_t(bodies.size());
  bodies.position.push_back(centre);
  bodies.orientation.push_back(Quat::Identity());
  bodies.velocity.push_back(Vec3::Zero());
  bodies.spin.push_back(Vec3::Zero());
  bodies.angular_momentum.push_back(Vec3::Zero());
  bodies.force.push_back(Vec3::Zero());
  bodies.torque.push_back(Vec3::Zero());
  bodies.mass.push_back(0.0);
  bodies.inv_inertial_mass.push_back(0.0);
  bodies.inertia.push_back(Vec3::Zero());
  bodies.inv_inertial_moment.push_back(Vec3::Zero());
  const SphereId id = next_sphere_id++;
  spheres.id.push_back(id);
  spheres.body.push_back(b);
  spheres.offset.push_back(Vec3::Zero());
  spheres.radius.push_back(0.0);
  set_sphere_radius(spheres.size() - 1, radius, density, density_scale);
  // Contact tables hold one row start per sphere.
  for (ContactTable* t : {&contacts.pairs, &contacts.walls})
    if (!t->begin.empty())
      t->begin.push_back(t->begin.back());
  return id;
}

void SimulationState::set_sphere_radius(std::size_t s, double r, double density, double density_scale)
{
  const std::uint32_t b = spheres.body[s];
  if (!spheres.offset[s].isZero(0.0))
    throw std::logic_error("set_sphere_radius: sphere is a member of a clump");
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double moment = 0.4 * m * r * r;
  spheres.radius[s] = r;
  bodies.mass[b] = m;
  bodies.inv_inertial_mass[b] = 1.0 / (m * density_scale);
  bodies.inertia[b] = Vec3::Constant(moment);
  bodies.inv_inertial_moment[b] = Vec3::Constant(1.0 / (0.4 * m * r * r * density_scale));
}

SphereId SimulationState::add_clump(const Vec3& centre, const Quat& orientation,
                                    const std::vector<Vec3>& offsets, const std::vector<double>& radii,
                                    double volume, const Vec3& moments_per_density, double density,
                                    double density_scale)
{
  if (offsets.empty() || offsets.size() != radii.size())
    throw std::invalid_argument(fmt::format("add_clump: {} offsets for {} radii", offsets.size(), radii.size()));
  const auto b = std::uint32_t(bodies.size());
  const double m = density * volume;
  bodies.position.push_back(centre);
  bodies.orientation.push_back(orientation.normalized());
  bodies.velocity.push_back(Vec3::Zero());
  bodies.spin.push_back(Vec3::Zero());
  bodies.angular_momentum.push_back(Vec3::Zero());
  bodies.force.push_back(Vec3::Zero());
  bodies.torque.push_back(Vec3::Zero());
  bodies.mass.push_back(m);
  bodies.inv_inertial_mass.push_back(1.0 / (m * density_scale));
  bodies.inertia.push_back(density * moments_per_density);
  bodies.inv_inertial_moment.push_back(
    (density * density_scale * moments_per_density).cwiseInverse());
  const SphereId first = next_sphere_id;
  for (std::size_t k = 0; k < offsets.size(); ++k)
  {
    spheres.id.push_back(next_sphere_id++);
    spheres.body.push_back(b);
    spheres.offset.push_back(offsets[k]);
    spheres.radius.push_back(radii[k]);
    for (ContactTable* t : {&contacts.pairs, &contacts.walls})
      if (!t->begin.empty())
        t->begin.push_back(t->begin.back());
  }
  return first;
}

void SimulationState::scale_bodies(const std::vector<double>& factor)
{
  if (factor.size() != bodies.size())
    throw std::invalid_argument(fmt::format("scale_bodies: {} factors for {} bodies", factor.size(), bodies.size()));
  for (std::size_t b = 0; b < bodies.size(); ++b)
  {
    const double k3 = factor[b] * factor[b] * factor[b], k5 = k3 * factor[b] * factor[b];
    bodies.mass[b] *= k3;
    bodies.inv_inertial_mass[b] /= k3;
    bodies.inertia[b] *= k5;
    bodies.inv_inertial_moment[b] /= k5;
    bodies.angular_momentum[b] *= k5;
  }
  for (std::size_t s = 0; s < spheres.size(); ++s)
  {
    spheres.radius[s] *= factor[spheres.body[s]];
    spheres.offset[s] *= factor[spheres.body[s]];
  }
}

std::vector<std::uint32_t> SimulationState::first_sphere_of_body() const
{
  std::vector<std::uint32_t> first(bodies.size() + 1, 0);
  for (std::uint32_t b : spheres.body)
    ++first[b + 1];
  for (std::size_t b = 0; b < bodies.size(); ++b)
    first[b + 1] += first[b];
  return first;
}

bool SimulationState::lone_spheres_only() const
{
  if (spheres.size() != bodies.size())
    return false;
  for (std::size_t s = 0; s < spheres.size(); ++s)
    if (spheres.body[s] != s || !spheres.offset[s].isZero(0.0))
      return false;
  return true;
}

void SimulationState::reorder(const std::vector<std::uint32_t>& order)
{
  const std::size_t old_bodies = bodies.size();
  std::vector<std::uint8_t> seen(old_bodies, 0);
  for (std::uint32_t b : order)
  {
    if (b >= old_bodies || seen[b])
      throw std::invalid_argument(fmt::format("reorder: body {} is out of range or listed twice", b));
    seen[b] = 1;
  }
  const std::vector<std::uint32_t> first = first_sphere_of_body();
  std::vector<std::uint32_t> sphere_order;
  std::vector<std::uint32_t> new_body;
  for (std::uint32_t k = 0; k < order.size(); ++k)
    for (std::uint32_t s = first[order[k]]; s < first[order[k] + 1]; ++s)
    {
      sphere_order.push_back(s);
      new_body.push_back(k);
    }
  std::vector<std::uint32_t> sphere_map(spheres.size(), no_sphere);
  for (std::uint32_t k = 0; k < sphere_order.size(); ++k)
    sphere_map[sphere_order[k]] = k;

  bodies.for_each_field([&](const char*, const char*, auto& array) { gather(array, order); });
  spheres.for_each_field([&](const char*, const char*, auto& array) { gather(array, sphere_order); });
  spheres.body = std::move(new_body);
  if (!contacts.pairs.begin.empty())
    contacts.pairs = rekey(contacts.pairs, sphere_map, spheres.size(), true);
  if (!contacts.walls.begin.empty())
    contacts.walls = rekey(contacts.walls, sphere_map, spheres.size(), false);
}

std::vector<std::uint32_t> SimulationState::sphere_index_by_id() const
{
  std::vector<std::uint32_t> index(next_sphere_id, no_sphere);
  for (std::uint32_t s = 0; s < spheres.size(); ++s)
    index[spheres.id[s]] = s;
  return index;
}
} // namespace shearbox

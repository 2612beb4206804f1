#include "io/state_file.hpp"

#include "io/hdf5_arrays.hpp"
#include "io/hdf5_attributes.hpp"
#include "io/hdf5_errors.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

namespace shearbox
{
namespace
{
using namespace hdf5;

static_assert(sizeof(Quat) == 4 * sizeof(double)); // stored as its coefficients x, y, z, w

// One overload per element type of the state's arrays.
void write_field(H5::Group& g, const char* name, const char* unit, const std::vector<double>& v)
{
  write_real_array(g, name, v, unit);
}
void write_field(H5::Group& g, const char* name, const char* unit, const std::vector<Vec3>& v)
{
  write_vec3_array(g, name, v, unit);
}
void write_field(H5::Group& g, const char* name, const char* unit, const std::vector<Quat>& v)
{
  H5::DataSet dataset = write_array(g, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                                    v.empty() ? nullptr : v.front().coeffs().data(), v.size(), 4, unit);
  write_text_attr(dataset, "columns", "x, y, z, w");
}
void write_field(H5::Group& g, const char* name, const char* unit,
                 const std::vector<std::uint32_t>& v)
{
  write_array(g, name, H5::PredType::STD_U32LE, H5::PredType::NATIVE_UINT32, v.data(), v.size(), 0,
              unit, Compression::Large);
}
void write_field(H5::Group& g, const char* name, const char* unit,
                 const std::vector<std::uint8_t>& v)
{
  write_array(g, name, H5::PredType::STD_U8LE, H5::PredType::NATIVE_UINT8, v.data(), v.size(), 0,
              unit, Compression::Large);
}

template <class T>
std::vector<T> read_field(const H5::Group& g, const char* name)
{
  if constexpr (std::is_same_v<T, double>)
    return read_real_array(g, name);
  else if constexpr (std::is_same_v<T, Vec3>)
    return read_vec3_array(g, name);
  else if constexpr (std::is_same_v<T, Quat>)
    return read_rows<Quat>(g, name, 4, H5::PredType::NATIVE_DOUBLE);
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return read_rows<std::uint32_t>(g, name, 0, H5::PredType::NATIVE_UINT32);
  else
    return read_rows<std::uint8_t>(g, name, 0, H5::PredType::NATIVE_UINT8);
}

void check_finite(bool finite, const H5::Group& g, const char* name, std::size_t row)
{
  if (!finite)
    throw FileProblem(fmt::format("{}/{} row {} is not a finite number", g.getObjName(), name, row));
}

/// Whether a stored value is finite (and, for the physical sizes, positive).
template <class T>
bool valid_value(const T& x, bool positive)
{
  if constexpr (std::is_same_v<T, double>)
    return std::isfinite(x) && (!positive || x > 0.0);
  else if constexpr (std::is_same_v<T, Vec3>)
    return x.allFinite() && (!positive || (x.array() > 0.0).all());
  else if constexpr (std::is_same_v<T, Quat>)
    return x.coeffs().allFinite() && std::abs(x.norm() - 1.0) < 1e-9;
  else
    return true; // integers
}

/// Reads every array of `part` (Bodies or Spheres) from `g`; all must have `rows` rows.
template <class Part>
void read_part(const H5::Group& g, Part& part, std::size_t rows)
{
  part.for_each_field(
    [&](const char* name, const char*, auto& array)
    {
      using T = typename std::decay_t<decltype(array)>::value_type;
      // A file from before clumps holds lone spheres only, whose angular momentum stays zero.
      if constexpr (std::is_same_v<T, Vec3>)
        if (std::string_view(name) == "angular_momentum" && !g.nameExists(name))
        {
          array.assign(rows, Vec3::Zero());
          return;
        }
      array = read_field<T>(g, name);
      if (array.size() != rows)
        throw FileProblem(fmt::format("{}/{} has {} rows, expected {}", g.getObjName(), name,
                                      array.size(), rows));
      // Masses, inertias and radii are positive; every other number at least finite.
      const std::string field(name);
      const bool positive = field.find("mass") != std::string::npos ||
                            field.find("inertia") != std::string::npos || field == "radius";
      for (std::size_t i = 0; i < array.size(); ++i)
        if (!valid_value(array[i], positive))
          throw FileProblem(fmt::format("{}/{} row {} is not a {}", g.getObjName(), name, i,
                                        positive ? "finite positive value" : "finite value"));
    });
}

void write_walls(H5::Group& g, const std::vector<Wall>& walls)
{
  std::vector<std::string> names;
  std::vector<std::int64_t> assembly, contact_count;
  std::vector<double> stiffness_sum;
  std::vector<Vec3> origin, edge_u, edge_v, velocity, force;
  for (const Wall& w : walls)
  {
    names.push_back(w.name);
    assembly.push_back(int(w.assembly));
    origin.push_back(w.origin);
    edge_u.push_back(w.edge_u);
    edge_v.push_back(w.edge_v);
    velocity.push_back(w.velocity);
    force.push_back(w.force);
    stiffness_sum.push_back(w.stiffness_sum);
    contact_count.push_back(w.contact_count);
  }
  write_text_list_attr(g, "names", names);
  write_int_array(g, "assembly", assembly, "-");
  write_vec3_array(g, "origin", origin, "m");
  write_vec3_array(g, "edge_u", edge_u, "m");
  write_vec3_array(g, "edge_v", edge_v, "m");
  write_vec3_array(g, "velocity", velocity, "m/s");
  write_vec3_array(g, "force", force, "N");
  write_real_array(g, "stiffness_sum", stiffness_sum, "N/m");
  write_int_array(g, "contact_count", contact_count, "-");
}

std::vector<Wall> read_walls(const H5::Group& g)
{
  const std::vector<std::string> names = read_text_list_attr(g, "names");
  const auto assembly = read_rows<std::int64_t>(g, "assembly", 0, H5::PredType::NATIVE_INT64);
  const auto origin = read_vec3_array(g, "origin");
  const auto edge_u = read_vec3_array(g, "edge_u");
  const auto edge_v = read_vec3_array(g, "edge_v");
  const auto velocity = read_vec3_array(g, "velocity");
  const auto force = read_vec3_array(g, "force");
  const auto stiffness_sum = read_real_array(g, "stiffness_sum");
  const auto contact_count = read_rows<std::int64_t>(g, "contact_count", 0, H5::PredType::NATIVE_INT64);
  const std::size_t n = names.size();
  for (std::size_t size : {assembly.size(), origin.size(), edge_u.size(), edge_v.size(),
                           velocity.size(), force.size(), stiffness_sum.size(), contact_count.size()})
    if (size != n)
      throw FileProblem(fmt::format("{}: {} wall names but an array of {} rows", g.getObjName(), n, size));
  std::vector<Wall> walls(n);
  for (std::size_t w = 0; w < n; ++w)
  {
    if (assembly[w] < 0 || assembly[w] > int(WallAssembly::Cap))
      throw FileProblem(fmt::format("{}: wall {} has no assembly {}", g.getObjName(), w, assembly[w]));
    if (contact_count[w] < 0 || contact_count[w] > std::numeric_limits<int>::max())
      throw FileProblem(fmt::format("{}: wall {} has {} contacts", g.getObjName(), w, contact_count[w]));
    const double u = edge_u[w].norm(), v = edge_v[w].norm();
    if (!(origin[w].allFinite() && velocity[w].allFinite() && force[w].allFinite() &&
          std::isfinite(stiffness_sum[w]) && u > 0 && v > 0 && std::isfinite(u * v) &&
          std::abs(edge_u[w].dot(edge_v[w])) <= 1e-9 * u * v))
      throw FileProblem(fmt::format("{}: wall {} ({}) is not a finite rectangle with two "
                                    "perpendicular edges",
                                    g.getObjName(), w, names[w]));
    walls[w] = Wall{names[w], WallAssembly(assembly[w]), origin[w], edge_u[w], edge_v[w],
                    velocity[w], force[w], stiffness_sum[w], int(contact_count[w])};
  }
  return walls;
}

/// The contacts of a table that carry state, keyed by sphere ids (pairs) or sphere id and wall.
void write_contacts(H5::Group& g, const ContactTable& table, const std::vector<SphereId>& id, bool pairs)
{
  const std::vector<ContactEntry> entries = table.entries_with_state();
  std::vector<std::uint32_t> first, second;
  std::vector<std::uint8_t> touching;
  for (const ContactEntry& e : entries)
  {
    first.push_back(id[e.first]);
    second.push_back(pairs ? id[e.second] : e.second);
    touching.push_back(e.touching ? 1 : 0);
  }
  write_field(g, "first_id", "-", first);
  write_field(g, pairs ? "second_id" : "wall", "-", second);
  write_field(g, "touching", "-", touching);
  for (const ContactHistoryField& f : contact_history_fields())
    std::visit(
      [&](auto member)
      {
        using T = std::decay_t<decltype(ContactHistory{}.*member)>;
        std::vector<T> values;
        for (const ContactEntry& e : entries)
          values.push_back(e.history.*member);
        write_field(g, f.name, f.unit, values);
      },
      f.member);
}

ContactTable read_contacts(const H5::Group& g, const std::vector<std::uint32_t>& index_of_id,
                           std::size_t sphere_count, bool pairs)
{
  const auto first = read_field<std::uint32_t>(g, "first_id");
  const auto second = read_field<std::uint32_t>(g, pairs ? "second_id" : "wall");
  const auto touching = read_field<std::uint8_t>(g, "touching");
  const std::size_t n = first.size();
  if (second.size() != n || touching.size() != n)
    throw FileProblem(fmt::format("{}: contact arrays of different lengths", g.getObjName()));
  auto index = [&](std::uint32_t id)
  {
    if (id >= index_of_id.size() || index_of_id[id] == SimulationState::no_sphere)
      throw FileProblem(fmt::format("{}: a contact refers to sphere id {}, which the state does not hold",
                                    g.getObjName(), id));
    return index_of_id[id];
  };
  std::vector<ContactEntry> entries(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    entries[k].first = index(first[k]);
    entries[k].second = pairs ? index(second[k]) : second[k];
    entries[k].touching = touching[k] != 0;
    if (pairs && entries[k].second <= entries[k].first)
      throw FileProblem(fmt::format("{}: pair ({}, {}) is not stored owner first", g.getObjName(),
                                    first[k], second[k]));
  }
  for (const ContactHistoryField& f : contact_history_fields())
    std::visit(
      [&](auto member)
      {
        using T = std::decay_t<decltype(ContactHistory{}.*member)>;
        if (f.absent_reads_as_zero && !g.nameExists(f.name))
          return; // written before the field existed: the entries keep their zero
        const std::vector<T> values = read_field<T>(g, f.name);
        if (values.size() != n)
          throw FileProblem(fmt::format("{}/{} has {} rows, expected {}", g.getObjName(), f.name,
                                        values.size(), n));
        for (std::size_t k = 0; k < n; ++k)
        {
          check_finite(valid_value(values[k], false), g, f.name, k);
          entries[k].history.*member = values[k];
        }
      },
      f.member);
  try
  {
    return ContactTable::from_entries(sphere_count, std::move(entries));
  }
  catch (const std::invalid_argument& e)
  {
    throw FileProblem(fmt::format("{}: {}", g.getObjName(), e.what()));
  }
}
} // namespace

void write_state(H5::Group& group, const SimulationState& s)
{
  write_real_attr(group, "time", s.time);
  write_int_attr(group, "step", s.step);
  write_int_attr(group, "next_sphere_id", std::int64_t(s.next_sphere_id));
  H5::Group bodies = group.createGroup("bodies");
  s.bodies.for_each_field([&](const char* name, const char* unit, const auto& array)
                          { write_field(bodies, name, unit, array); });
  H5::Group spheres = group.createGroup("spheres");
  s.spheres.for_each_field([&](const char* name, const char* unit, const auto& array)
                           { write_field(spheres, name, unit, array); });
  H5::Group walls = group.createGroup("walls");
  write_walls(walls, s.walls);
  H5::Group contacts = group.createGroup("contacts");
  H5::Group pairs = contacts.createGroup("pairs");
  write_contacts(pairs, s.contacts.pairs, s.spheres.id, true);
  H5::Group wall_contacts = contacts.createGroup("walls");
  write_contacts(wall_contacts, s.contacts.walls, s.spheres.id, false);
}

SimulationState read_state(const H5::Group& group)
{
  SimulationState s;
  s.time = read_real_attr(group, "time");
  s.step = read_int_attr(group, "step");
  if (!(std::isfinite(s.time) && s.time >= 0.0) || s.step < 0)
    throw FileProblem(fmt::format("{}: time {} s at step {} is not a clock", group.getObjName(),
                                  s.time, s.step));
  const H5::Group bodies = open_group(group, "bodies");
  read_part(bodies, s.bodies, read_vec3_array(bodies, "position").size());
  const H5::Group spheres = open_group(group, "spheres");
  read_part(spheres, s.spheres, read_real_array(spheres, "radius").size());
  // Ids are never reused, so the next one may exceed the count; by this much it would only be a
  // damaged file (and the per-id tables would be absurdly large).
  const std::int64_t next_id = read_int_attr(group, "next_sphere_id");
  const auto id_limit = 16 * std::int64_t(s.spheres.size()) + 1024;
  if (next_id < std::int64_t(s.spheres.size()) || next_id > id_limit)
    throw FileProblem(fmt::format("{}: next_sphere_id {} does not fit {} spheres",
                                  group.getObjName(), next_id, s.spheres.size()));
  s.next_sphere_id = SphereId(next_id);
  std::vector<std::uint8_t> id_seen(s.next_sphere_id, 0);
  std::vector<std::uint8_t> body_seen(s.bodies.size(), 0);
  for (std::size_t i = 0; i < s.spheres.size(); ++i)
  {
    if (s.spheres.body[i] >= s.bodies.size() || (i > 0 && s.spheres.body[i] < s.spheres.body[i - 1]))
      throw FileProblem(fmt::format("{}: sphere {} belongs to body {} of {} (members must be "
                                    "contiguous and in body order)",
                                    spheres.getObjName(), i, s.spheres.body[i], s.bodies.size()));
    body_seen[s.spheres.body[i]] = 1;
    if (s.spheres.id[i] >= s.next_sphere_id || id_seen[s.spheres.id[i]])
      throw FileProblem(fmt::format("{}: sphere id {} is repeated or not below next_sphere_id {}",
                                    spheres.getObjName(), s.spheres.id[i], s.next_sphere_id));
    id_seen[s.spheres.id[i]] = 1;
  }
  for (std::size_t b = 0; b < body_seen.size(); ++b)
    if (!body_seen[b])
      throw FileProblem(fmt::format("{}: body {} has no sphere", bodies.getObjName(), b));
  s.walls = read_walls(open_group(group, "walls"));
  const std::vector<std::uint32_t> index_of_id = s.sphere_index_by_id();
  const H5::Group contacts = open_group(group, "contacts");
  s.contacts.pairs = read_contacts(open_group(contacts, "pairs"), index_of_id, s.spheres.size(), true);
  s.contacts.walls = read_contacts(open_group(contacts, "walls"), index_of_id, s.spheres.size(), false);
  for (std::uint32_t w : s.contacts.walls.other)
    if (w >= s.walls.size())
      throw FileProblem(fmt::format("{}: a wall contact refers to wall {} of {}",
                                    contacts.getObjName(), w, s.walls.size()));
  return s;
}
} // namespace shearbox

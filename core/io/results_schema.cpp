#include "io/results_schema.hpp"

#include <fmt/format.h>

#include <cmath>

namespace shearbox::results_schema
{
std::string snapshot_name(std::size_t index)
{
  return fmt::format("{:04d}", index);
}

bool is_integer_column(std::string_view name)
{
  return name == "step" || name == "stage" || name == "escaped_grains";
}

std::string snapshot_problem(const Snapshot& snapshot)
{
  // The first array of each group sets the count the others must match.
  const auto rows =
    [](const char* name, std::size_t actual, const char* reference, std::size_t expected)
  {
    return actual == expected
             ? std::string()
             : fmt::format("{} has {} rows but {} has {}", name, actual, reference, expected);
  };
  const std::size_t particles = snapshot.radius.size();
  const std::size_t contacts = snapshot.contact_pair.size();
  const std::size_t wall_contacts = snapshot.wall_contact.size();
  const char* radius = "particles/radius";
  const char* pair = "contacts/pair";
  for (const std::string& problem :
       { rows("particles/id", snapshot.id.size(), radius, particles),
         rows("particles/position", snapshot.position.size(), radius, particles),
         rows("particles/velocity", snapshot.velocity.size(), radius, particles),
         rows("particles/spin", snapshot.spin.size(), radius, particles),
         rows("particles/displacement", snapshot.displacement.size(), radius, particles),
         snapshot.grain.empty() ? std::string() : rows("particles/grain", snapshot.grain.size(), radius, particles),
         rows("contacts/point", snapshot.contact_point.size(), pair, contacts),
         rows("contacts/normal", snapshot.contact_normal.size(), pair, contacts),
         rows("contacts/normal_force", snapshot.normal_force.size(), pair, contacts),
         rows("contacts/shear_force", snapshot.shear_force.size(), pair, contacts),
         rows("contacts/rolling_moment", snapshot.rolling_moment.size(), pair, contacts),
         // empty: dry contacts (a snapshot made without the cohesion slot in mind)
         snapshot.bridge_force.empty()
           ? std::string()
           : rows("contacts/bridge_force", snapshot.bridge_force.size(), pair, contacts),
         rows("wall_contacts/normal_force",
              snapshot.wall_normal_force.size(),
              "wall_contacts/pair",
              wall_contacts) })
    if (!problem.empty())
      return problem;

  // Values a figure or a measure would draw from: a damaged file must not give a picture.
  if (snapshot.step < 0 || !(std::isfinite(snapshot.time) && snapshot.time >= 0.0) ||
      !std::isfinite(snapshot.shear_displacement))
    return fmt::format("its step ({}), time ({} s) or shear_displacement ({} m) is negative or not a finite number",
                       snapshot.step, snapshot.time, snapshot.shear_displacement);
  for (std::size_t i = 0; i < particles; ++i)
  {
    if (!(std::isfinite(snapshot.radius[i]) && snapshot.radius[i] > 0.0))
      return fmt::format("particles/radius[{}] = {} is not a positive number", i, snapshot.radius[i]);
    if (!snapshot.position[i].allFinite() || !snapshot.displacement[i].allFinite())
      return fmt::format("particles/position or displacement [{}] is not finite", i);
  }
  for (std::size_t c = 0; c < contacts; ++c)
    if (!std::isfinite(snapshot.normal_force[c]) || !snapshot.contact_point[c].allFinite() ||
        !snapshot.shear_force[c].allFinite())
      return fmt::format("contacts [{}]: a force or point is not finite", c);

  // Ids are checked too: the figures index the particle arrays with them.
  const auto in_range = [](std::int32_t id, std::size_t count)
  { return id >= 0 && static_cast<std::size_t>(id) < count; };
  for (std::size_t c = 0; c < contacts; ++c)
    for (std::int32_t id : snapshot.contact_pair[c])
      if (!in_range(id, particles))
        return fmt::format("contact {} refers to particle {} of {}", c, id, particles);
  for (std::size_t c = 0; c < wall_contacts; ++c)
  {
    const auto [particle, wall] = snapshot.wall_contact[c];
    if (!in_range(particle, particles) || !in_range(wall, snapshot.walls.size()))
      return fmt::format("wall contact {} refers to particle {} of {} and wall {} of {}",
                         c,
                         particle,
                         particles,
                         wall,
                         snapshot.walls.size());
  }
  return {};
}

std::string snapshot_order_problem(const Snapshot& earlier, std::size_t earlier_index, const Snapshot& later,
                                   std::size_t later_index)
{
  // The figures and the export number the snapshots in the order the run took them.
  if (later.step >= earlier.step && later.time >= earlier.time)
    return {};
  return fmt::format("/snapshots/{} (step {}, {} s) is earlier than /snapshots/{} (step {}, {} s), which is stored "
                     "before it: the snapshots are out of order",
                     snapshot_name(later_index), later.step, later.time, snapshot_name(earlier_index), earlier.step,
                     earlier.time);
}

std::string curve_problem(const std::vector<CurvePoint>& curve)
{
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].stage < 0 || static_cast<std::size_t>(curve[i].stage) >= stage_names().size())
      return fmt::format("curve point {} has stage index {}, not 0 to {}",
                         i,
                         curve[i].stage,
                         stage_names().size() - 1);
  return {};
}

const std::array<RunAttribute, 15>& run_attributes()
{
  static const std::array<RunAttribute, 15> attributes = { {
    { "shearbox_version", "-", &RunInfo::shearbox_version },
    { "status", "-", &RunInfo::status },
    { "created", "-", &RunInfo::created },
    { "particle_count", "-", &RunInfo::particle_count },
    { "time_step", "s", &RunInfo::time_step },
    { "critical_time_step", "s", &RunInfo::critical_time_step },
    { "density_scale", "-", &RunInfo::density_scale },
    { "threads", "-", &RunInfo::threads },
    { "wall_seconds", "s", &RunInfo::wall_seconds },
    { "steps", "-", &RunInfo::steps },
    { "specimen_height", "m", &RunInfo::specimen_height },
    { "solid_volume", "m^3", &RunInfo::solid_volume },
    { "preparation_seconds", "s", &RunInfo::preparation_seconds, true },
    { "preparation_steps", "-", &RunInfo::preparation_steps, true },
    { "warnings", "-", &RunInfo::warnings, true },
  } };
  return attributes;
}
} // namespace shearbox::results_schema

// write_results: RunResult -> HDF5 results file (layout in docs/results_format.md).
#include "io/results_file.hpp"

#include "io/atomic_file.hpp"
#include "io/hdf5_arrays.hpp"
#include "io/hdf5_attributes.hpp"
#include "io/hdf5_errors.hpp"
#include "io/results_content.hpp"
#include "io/results_schema.hpp"
#include "util/error.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <type_traits>
#include <variant>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;
using namespace hdf5;

void write_parameters(H5::Group& file, const Parameters& parameters)
{
  H5::Group values = file.createGroup("parameters");
  H5::Group units = file.createGroup("parameters_units");
  for (const auto& [key, value] : parameters.values())
  {
    std::visit(
      [&, &name = key](const auto& v)
      {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          write_real_attr(values, name, v);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          write_int_attr(values, name, v);
        else if constexpr (std::is_same_v<T, bool>)
          write_bool_attr(values, name, v);
        else if constexpr (std::is_same_v<T, std::string>)
          write_text_attr(values, name, v);
        else
          write_real_list_attr(values, name, v);
      },
      value);
    const ParameterSpec* spec = find_parameter(key);
    write_text_attr(units, key, spec != nullptr ? spec->unit : "");
  }
}

void write_run_info(H5::Group& file, const RunInfo& info)
{
  H5::Group run = file.createGroup("run");
  H5::Group units = file.createGroup("run_units");
  for (const results_schema::RunAttribute& attribute : results_schema::run_attributes())
  {
    std::visit(
      [&](auto member)
      {
        const auto& value = info.*member;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>)
          write_text_attr(run, attribute.name, value);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          write_int_attr(run, attribute.name, value);
        else
          write_real_attr(run, attribute.name, value);
      },
      attribute.field);
    write_text_attr(units, attribute.name, attribute.unit);
  }
}

void write_series(H5::Group& file, const std::vector<CurvePoint>& curve)
{
  H5::Group series = file.createGroup("series");
  write_text_list_attr(series, "stage_names", stage_names());
  const auto& columns = curve_columns();
  for (std::size_t c = 0; c < columns.size(); ++c)
  {
    std::vector<double> values;
    values.reserve(curve.size());
    for (const CurvePoint& point : curve)
      values.push_back(curve_column(point, c));
    H5::DataSet dataset;
    if (results_schema::is_integer_column(columns[c].name))
    {
      std::vector<std::int64_t> integers;
      std::transform(values.begin(),
                     values.end(),
                     std::back_inserter(integers),
                     [](double v) { return std::llround(v); });
      dataset = write_int_array(series, columns[c].name, integers, columns[c].unit);
    }
    else
      dataset = write_real_array(series, columns[c].name, values, columns[c].unit);
    write_text_attr(dataset, "doc", columns[c].doc);
  }
}

void write_snapshot(H5::Group& parent, const std::string& name, const Snapshot& snapshot)
{
  H5::Group group = parent.createGroup(name);
  write_text_attr(group, "stage", snapshot.stage);
  write_int_attr(group, "step", snapshot.step);
  write_real_attr(group, "time", snapshot.time);
  write_real_attr(group, "shear_displacement", snapshot.shear_displacement);

  H5::Group particles = group.createGroup("particles");
  write_int_array(particles, "id", snapshot.id, "-");
  write_vec3_array(particles, "position", snapshot.position, "m");
  write_real_array(particles, "radius", snapshot.radius, "m");
  write_vec3_array(particles, "velocity", snapshot.velocity, "m/s");
  write_vec3_array(particles, "spin", snapshot.spin, "rad/s");
  write_vec3_array(particles, "displacement", snapshot.displacement, "m");
  if (!snapshot.grain.empty())
    write_int_array(particles, "grain", snapshot.grain, "-");

  H5::Group contacts = group.createGroup("contacts");
  write_pair_array(contacts, "pair", snapshot.contact_pair);
  write_vec3_array(contacts, "point", snapshot.contact_point, "m");
  write_vec3_array(contacts, "normal", snapshot.contact_normal, "-");
  write_real_array(contacts, "normal_force", snapshot.normal_force, "N");
  write_vec3_array(contacts, "shear_force", snapshot.shear_force, "N");
  write_vec3_array(contacts, "rolling_moment", snapshot.rolling_moment, "N m");
  write_real_array(contacts, "bridge_force",
                   snapshot.bridge_force.empty() ? std::vector<double>(snapshot.contact_pair.size(), 0.0)
                                                 : snapshot.bridge_force,
                   "N");

  H5::Group wall_contacts = group.createGroup("wall_contacts");
  write_pair_array(wall_contacts, "pair", snapshot.wall_contact);
  write_real_array(wall_contacts, "normal_force", snapshot.wall_normal_force, "N");

  H5::Group walls = group.createGroup("walls");
  std::vector<std::string> names;
  std::vector<Vec3> origin, edge_u, edge_v;
  for (const WallGeometry& wall : snapshot.walls)
  {
    names.push_back(wall.name);
    origin.push_back(wall.origin);
    edge_u.push_back(wall.edge_u);
    edge_v.push_back(wall.edge_v);
  }
  write_text_list_attr(walls, "names", names);
  write_vec3_array(walls, "origin", origin, "m");
  write_vec3_array(walls, "edge_u", edge_u, "m");
  write_vec3_array(walls, "edge_v", edge_v, "m");
}

void write_file(const fs::path& file_path, const RunResult& result)
{
  // The 1.8 file format checksums its metadata (object headers, superblock), so most damage is
  // reported as an error rather than read as garbage; readable by HDF5 1.8 and later.
  H5::FileAccPropList access;
  access.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5::H5File file(file_path.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  write_text_attr(file, "format", results_schema::format_name);
  write_int_attr(file, "format_version", results_schema::format_version);
  results_content::write(file, result);
  file.close();
}

/// write_file as write_atomically wants it: HDF5's innermost reason as a std::runtime_error. The
/// file is closed before the guard ends, so no HDF5 work is left outside it.
void write_hdf5(const fs::path& file_path, const RunResult& result)
{
  const QuietHdf5 quiet;
  try
  {
    write_file(file_path, result);
  }
  catch (const H5::Exception& error)
  {
    throw std::runtime_error(describe(error));
  }
}
} // namespace

void results_content::write(H5::Group& root, const RunResult& result)
{
  write_parameters(root, result.parameters);
  write_run_info(root, result.info);
  write_series(root, result.curve);
  H5::Group snapshots = root.createGroup("snapshots");
  for (std::size_t i = 0; i < result.snapshots.size(); ++i)
    write_snapshot(snapshots, results_schema::snapshot_name(i), result.snapshots[i]);
}

std::string results_content::problem(const RunResult& result)
{
  std::string problem = results_schema::curve_problem(result.curve);
  for (std::size_t i = 0; i < result.snapshots.size() && problem.empty(); ++i)
    if (const std::string p = results_schema::snapshot_problem(result.snapshots[i]); !p.empty())
      problem = fmt::format("snapshot {}: {}", i, p);
    else if (i > 0)
      problem = results_schema::snapshot_order_problem(result.snapshots[i - 1], i - 1, result.snapshots[i], i);
  return problem;
}

void write_results(const std::filesystem::path& path, const RunResult& result, bool overwrite)
{
  check_target(path, overwrite);
  // A result that could not be read back is refused before anything is written.
  const std::string problem = results_content::problem(result);
  if (!problem.empty())
    throw ResultsFileError(fmt::format("cannot write {}: {}", path.string(), problem));
  // Only write_hdf5 holds the HDF5 lock: other threads' writers flush and rename meanwhile.
  write_atomically(path, overwrite, [&](const fs::path& temp) { write_hdf5(temp, result); });
}
} // namespace shearbox

// read_results: HDF5 results file -> RunResult, with a message naming the file and the problem
// for anything missing, damaged or not ours.
#include "io/results_file.hpp"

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
#include <new>
#include <string_view>
#include <type_traits>
#include <variant>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;
using namespace hdf5;

ParameterValue read_parameter(const H5::Group& group, const ParameterSpec& spec)
{
  switch (spec.type)
  {
    case ParameterType::Real:
      return read_real_attr(group, spec.key);
    case ParameterType::Integer:
      return read_int_attr(group, spec.key);
    case ParameterType::Boolean:
      return read_bool_attr(group, spec.key);
    case ParameterType::Text:
      return read_text_attr(group, spec.key);
    case ParameterType::RealList:
      return read_real_list_attr(group, spec.key);
  }
  throw FileProblem("parameter " + spec.key + " has an unknown type");
}

/// Known keys are set (and validated) one by one; unknown keys, e.g. from a newer shearbox, are
/// skipped and missing keys keep their defaults.
Parameters read_parameters(const H5::Group& root)
{
  const H5::Group group = open_group(root, "parameters");
  Parameters parameters;
  const int count = group.getNumAttrs();
  for (int i = 0; i < count; ++i)
  {
    const std::string key = group.openAttribute(static_cast<unsigned>(i)).getName();
    const ParameterSpec* spec = find_parameter(key);
    if (spec == nullptr)
      continue;
    try
    {
      parameters.set(key, read_parameter(group, *spec));
    }
    catch (const ConfigError& error)
    {
      throw FileProblem(fmt::format("parameter {}: {}", key, error.what()));
    }
  }
  return parameters;
}

RunInfo read_run_info(const H5::Group& root)
{
  const H5::Group run = open_group(root, "run");
  RunInfo info;
  for (const results_schema::RunAttribute& attribute : results_schema::run_attributes())
  {
    if (attribute.absent_reads_as_zero && !run.attrExists(attribute.name))
      continue;
    std::visit(
      [&](auto member)
      {
        auto& value = info.*member;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>)
          value = read_text_attr(run, attribute.name);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          value = read_int_attr(run, attribute.name);
        else
          value = read_real_attr(run, attribute.name);
      },
      attribute.field);
  }
  return info;
}

std::vector<CurvePoint> read_series(const H5::Group& root)
{
  const H5::Group series = open_group(root, "series");

  // Stage indices are translated through the names stored in the file, so a file stays readable
  // if stages are ever added or reordered.
  std::vector<double> stage_map;
  for (const std::string& name : read_text_list_attr(series, "stage_names"))
  {
    const auto& ours = stage_names();
    const auto found = std::find(ours.begin(), ours.end(), name);
    if (found == ours.end())
      throw FileProblem(fmt::format("unknown stage '{}' in /series stage_names", name));
    stage_map.push_back(static_cast<double>(found - ours.begin()));
  }

  const auto& columns = curve_columns();
  std::vector<CurvePoint> curve;
  for (std::size_t c = 0; c < columns.size(); ++c)
  {
    if (columns[c].absent_reads_as_zero && !series.nameExists(columns[c].name))
      continue; // written before the column existed
    const std::vector<double> values = read_real_array(series, columns[c].name);
    if (c == 0)
      curve.resize(values.size());
    else if (values.size() != curve.size())
      throw FileProblem(fmt::format("/series/{} has {} values but /series/{} has {}",
                                    columns[c].name,
                                    values.size(),
                                    columns[0].name,
                                    curve.size()));
    const bool is_stage = std::string_view(columns[c].name) == "stage";
    for (std::size_t i = 0; i < values.size(); ++i)
    {
      double value = values[i];
      if (!std::isfinite(value)) // the engine writes no such number: the file is damaged
        throw FileProblem(fmt::format("/series/{}[{}] = {} is not a finite number", columns[c].name, i, value));
      if (is_stage)
      {
        const double index = value;
        if (!(index >= 0 && index < static_cast<double>(stage_map.size())))
          throw FileProblem(fmt::format("/series/stage[{}] = {} is not an index into "
                                        "stage_names",
                                        i,
                                        value));
        value = stage_map[static_cast<std::size_t>(index)];
      }
      set_curve_column(curve[i], c, value);
    }
  }
  return curve;
}

std::vector<WallGeometry> read_walls(const H5::Group& snapshot)
{
  const H5::Group walls = open_group(snapshot, "walls");
  const std::vector<std::string> names = read_text_list_attr(walls, "names");
  const std::vector<Vec3> origin = read_vec3_array(walls, "origin");
  const std::vector<Vec3> edge_u = read_vec3_array(walls, "edge_u");
  const std::vector<Vec3> edge_v = read_vec3_array(walls, "edge_v");
  if (origin.size() != names.size() || edge_u.size() != names.size() ||
      edge_v.size() != names.size())
    throw FileProblem(fmt::format("{}: {} wall names but {}, {}, {} rows of origin, edge_u, edge_v",
                                  walls.getObjName(),
                                  names.size(),
                                  origin.size(),
                                  edge_u.size(),
                                  edge_v.size()));
  std::vector<WallGeometry> result(names.size());
  for (std::size_t w = 0; w < names.size(); ++w)
    result[w] = WallGeometry{ names[w], origin[w], edge_u[w], edge_v[w] };
  return result;
}

Snapshot read_snapshot(const H5::Group& group, std::int64_t version)
{
  Snapshot snapshot;
  snapshot.stage = read_text_attr(group, "stage");
  snapshot.step = read_int_attr(group, "step");
  snapshot.time = read_real_attr(group, "time");
  snapshot.shear_displacement = read_real_attr(group, "shear_displacement");

  const H5::Group particles = open_group(group, "particles");
  snapshot.position = read_vec3_array(particles, "position");
  snapshot.radius = read_real_array(particles, "radius");
  if (version >= 2)
    snapshot.id = read_rows<std::int64_t>(particles, "id", 0, H5::PredType::NATIVE_INT64);
  else // ids were the rows
    for (std::size_t i = 0; i < snapshot.radius.size(); ++i)
      snapshot.id.push_back(std::int64_t(i));
  snapshot.velocity = read_vec3_array(particles, "velocity");
  snapshot.spin = read_vec3_array(particles, "spin");
  snapshot.displacement = read_vec3_array(particles, "displacement");
  if (particles.nameExists("grain")) // written for clumps only
    snapshot.grain = read_rows<std::int64_t>(particles, "grain", 0, H5::PredType::NATIVE_INT64);

  const H5::Group contacts = open_group(group, "contacts");
  snapshot.contact_pair = read_pair_array(contacts, "pair");
  snapshot.contact_point = read_vec3_array(contacts, "point");
  snapshot.contact_normal = read_vec3_array(contacts, "normal");
  snapshot.normal_force = read_real_array(contacts, "normal_force");
  snapshot.shear_force = read_vec3_array(contacts, "shear_force");
  snapshot.rolling_moment = read_vec3_array(contacts, "rolling_moment");
  // Files from before the cohesion slot hold dry contacts only.
  if (contacts.nameExists("bridge_force"))
    snapshot.bridge_force = read_real_array(contacts, "bridge_force");
  else
    snapshot.bridge_force.assign(snapshot.contact_pair.size(), 0.0);

  const H5::Group wall_contacts = open_group(group, "wall_contacts");
  snapshot.wall_contact = read_pair_array(wall_contacts, "pair");
  snapshot.wall_normal_force = read_real_array(wall_contacts, "normal_force");

  snapshot.walls = read_walls(group);

  if (const std::string problem = results_schema::snapshot_problem(snapshot); !problem.empty())
    throw FileProblem(fmt::format("{}: {}", group.getObjName(), problem));
  return snapshot;
}

std::vector<Snapshot> read_snapshots(const H5::Group& root, std::int64_t version)
{
  const H5::Group group = open_group(root, "snapshots");
  std::vector<Snapshot> snapshots;
  const hsize_t count = group.getNumObjs();
  for (std::size_t i = 0; i < count; ++i)
  {
    snapshots.push_back(read_snapshot(open_group(group, results_schema::snapshot_name(i)), version));
    if (i > 0)
      if (const std::string p = results_schema::snapshot_order_problem(snapshots[i - 1], i - 1, snapshots[i], i); !p.empty())
        throw FileProblem(p);
  }
  return snapshots;
}

RunResult read_hdf5(const H5::H5File& file)
{
  if (!file.attrExists("format"))
    throw FileProblem("not a shearbox results file (no 'format' attribute on the root group)");
  const std::string format = read_text_attr(file, "format");
  if (format != results_schema::format_name)
    throw FileProblem(fmt::format("not a shearbox results file (format is '{}')", format));
  const std::int64_t version = read_int_attr(file, "format_version");
  if (version < 1 || version > results_schema::format_version)
    throw FileProblem(fmt::format("format_version {} is not supported; this shearbox reads "
                                  "version {} (a newer shearbox may have written the file)",
                                  version,
                                  results_schema::format_version));
  return results_content::read(file, version);
}
} // namespace

RunResult results_content::read(const H5::Group& root, std::int64_t format_version)
{
  RunResult result;
  result.parameters = read_parameters(root);
  result.info = read_run_info(root);
  result.curve = read_series(root);
  result.snapshots = read_snapshots(root, format_version);
  return result;
}

RunResult read_results(const std::filesystem::path& path)
{
  const QuietHdf5 quiet;
  const std::string name = path.string();
  std::error_code ignored;
  const fs::file_status status = fs::status(path, ignored);
  if (!fs::exists(status))
    throw ResultsFileError(fmt::format("{}: no such file", name));
  if (fs::is_directory(status))
    throw ResultsFileError(fmt::format("{} is a directory, not a results file", name));
  try
  {
    if (!H5::H5File::isHdf5(name))
      throw FileProblem("not an HDF5 file (shearbox results files are HDF5)");
    H5::H5File file;
    try
    {
      file.openFile(name, H5F_ACC_RDONLY);
    }
    catch (const H5::Exception& error)
    {
      throw FileProblem("damaged or truncated HDF5 file (" + describe(error) + ")");
    }
    return read_hdf5(file);
  }
  catch (const FileProblem& error)
  {
    throw ResultsFileError(fmt::format("{}: {}", name, error.what()));
  }
  catch (const H5::Exception& error)
  {
    throw ResultsFileError(
      fmt::format("{}: cannot read the HDF5 file ({})", name, describe(error)));
  }
  catch (const std::bad_alloc&) // sizes in a damaged file can be absurd
  {
    throw ResultsFileError(fmt::format("{}: damaged file (an array is too large to read)", name));
  }
}
} // namespace shearbox

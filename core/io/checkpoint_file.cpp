#include "io/checkpoint_file.hpp"

#include "engine_digest.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_arrays.hpp"
#include "io/hdf5_attributes.hpp"
#include "io/hdf5_errors.hpp"
#include "io/results_content.hpp"
#include "io/results_schema.hpp"
#include "io/state_file.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <type_traits>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;
using namespace hdf5;

constexpr const char* format_name = "shearbox-checkpoint";
constexpr std::int64_t format_version = 1;

void write_progress(H5::Group& g, const ProtocolProgress& progress)
{
  progress.for_each_field(
    [&](const char* name, const auto& value)
    {
      using T = std::decay_t<decltype(value)>;
      if constexpr (std::is_same_v<T, Stage>)
        write_text_attr(g, name, stage_name(value));
      else if constexpr (std::is_same_v<T, bool>)
        write_bool_attr(g, name, value);
      else if constexpr (std::is_integral_v<T>)
        write_int_attr(g, name, std::int64_t(value));
      else if constexpr (std::is_same_v<T, double>)
        write_real_attr(g, name, value);
      else if constexpr (std::is_same_v<T, std::vector<double>>)
        write_real_array(g, name, value, "m");
      else
        write_vec3_array(g, name, value, "m");
    });
}

ProtocolProgress read_progress(const H5::Group& g)
{
  ProtocolProgress progress;
  progress.for_each_field(
    [&](const char* name, auto& value)
    {
      using T = std::decay_t<decltype(value)>;
      if (ProtocolProgress::added_later(name) && !g.attrExists(name))
        return;
      if constexpr (std::is_same_v<T, Stage>)
      {
        const std::string text = read_text_attr(g, name);
        const auto& names = stage_names();
        const auto found = std::find(names.begin(), names.end(), text);
        if (found == names.end())
          throw FileProblem(fmt::format("unknown stage '{}' in {}", text, g.getObjName()));
        value = Stage(found - names.begin());
      }
      else if constexpr (std::is_same_v<T, bool>)
        value = read_bool_attr(g, name);
      else if constexpr (std::is_integral_v<T>)
        value = T(read_int_attr(g, name));
      else if constexpr (std::is_same_v<T, double>)
        value = read_real_attr(g, name);
      else if constexpr (std::is_same_v<T, std::vector<double>>)
        value = read_real_array(g, name);
      else
        value = read_vec3_array(g, name);
    });
  return progress;
}

void write_file(const fs::path& path, const RunCheckpoint& c)
{
  const QuietHdf5 quiet;
  try
  {
    H5::FileAccPropList access;
    access.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_V18);
    H5::H5File file(path.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
    write_text_attr(file, "format", format_name);
    write_int_attr(file, "format_version", format_version);
    write_text_attr(file, "shearbox_version", SHEARBOX_VERSION);
    write_text_attr(file, "engine_digest", SHEARBOX_ENGINE_DIGEST);
    H5::Group state = file.createGroup("state");
    write_state(state, c.state);
    H5::Group progress = file.createGroup("progress");
    write_progress(progress, c.progress);
    // What was recorded so far, in the results file's own layout.
    H5::Group result = file.createGroup("result");
    write_int_attr(result, "format_version", results_schema::format_version);
    RunResult recorded = c.result;
    recorded.parameters = c.parameters;
    results_content::write(result, recorded);
    file.close();
  }
  catch (const H5::Exception& error)
  {
    throw std::runtime_error(describe(error));
  }
}

/// Checks the format and its version; returns why this build cannot continue the file's run
/// (empty when it can).
std::string check_format(const H5::H5File& file)
{
  if (!file.attrExists("format") || read_text_attr(file, "format") != format_name)
    throw FileProblem("not a shearbox checkpoint");
  const std::int64_t version = read_int_attr(file, "format_version");
  if (version != format_version)
    throw FileProblem(fmt::format("checkpoint format version {} is not the {} this shearbox reads",
                                  version, format_version));
  const std::string digest = read_text_attr(file, "engine_digest");
  if (digest == SHEARBOX_ENGINE_DIGEST)
    return {};
  return fmt::format("written by another build of shearbox (version {}, engine digest {}; this build is {}, {}). "
                     "Only the build that started a run can continue it bit for bit; run it again from the "
                     "start, or continue it with that build",
                     read_text_attr(file, "shearbox_version"), digest.substr(0, 12), SHEARBOX_VERSION,
                     std::string(SHEARBOX_ENGINE_DIGEST).substr(0, 12));
}

RunResult read_recorded(const H5::H5File& file)
{
  const H5::Group result = open_group(file, "result");
  return results_content::read(result, read_int_attr(result, "format_version"));
}

RunCheckpoint read_file(const H5::H5File& file)
{
  if (const std::string other_build = check_format(file); !other_build.empty())
    throw FileProblem(other_build);
  RunCheckpoint c;
  c.state = read_state(open_group(file, "state"));
  c.progress = read_progress(open_group(file, "progress"));
  c.result = read_recorded(file);
  c.parameters = c.result.parameters;
  if (c.progress.full_radius_by_id.size() != c.state.next_sphere_id)
    throw FileProblem(fmt::format("progress holds {} full radii for {} sphere ids",
                                  c.progress.full_radius_by_id.size(), c.state.next_sphere_id));
  return c;
}

/// Opens `path` read-only and applies `read`, turning every failure into a ResultsFileError
/// that names the file and the problem.
template <class Read>
auto read_checkpoint_with(const fs::path& path, Read read)
{
  const QuietHdf5 quiet;
  const std::string name = path.string();
  std::error_code ignored;
  if (!fs::exists(path, ignored))
    throw ResultsFileError(fmt::format("{}: no such file", name));
  try
  {
    if (!H5::H5File::isHdf5(name))
      throw FileProblem("not an HDF5 file (shearbox checkpoints are HDF5)");
    H5::H5File file;
    try
    {
      file.openFile(name, H5F_ACC_RDONLY);
    }
    catch (const H5::Exception& error)
    {
      throw FileProblem("damaged or truncated HDF5 file (" + describe(error) + ")");
    }
    return read(file);
  }
  catch (const FileProblem& error)
  {
    throw ResultsFileError(fmt::format("{}: {}", name, error.what()));
  }
  catch (const ConfigError& error)
  {
    throw ResultsFileError(fmt::format("{}: {}", name, error.what()));
  }
  catch (const H5::Exception& error)
  {
    throw ResultsFileError(fmt::format("{}: cannot read the HDF5 file ({})", name, describe(error)));
  }
  catch (const std::bad_alloc&)
  {
    throw ResultsFileError(fmt::format("{}: damaged file (an array is too large to read)", name));
  }
}
} // namespace

const char* engine_digest() { return SHEARBOX_ENGINE_DIGEST; }

bool is_checkpoint_file(const fs::path& path)
{
  const QuietHdf5 quiet;
  try
  {
    std::error_code ignored;
    if (!fs::is_regular_file(path, ignored) || !H5::H5File::isHdf5(path.string()))
      return false;
    const H5::H5File file(path.string(), H5F_ACC_RDONLY);
    return file.attrExists("format") && read_text_attr(file, "format") == format_name;
  }
  catch (const H5::Exception&) // unreadable: not one of ours
  {
    return false;
  }
  catch (const std::exception&) // FileProblem: a format attribute that is not text
  {
    return false;
  }
}

void write_checkpoint(const fs::path& path, const RunCheckpoint& checkpoint)
{
  write_atomically(path, true, [&](const fs::path& temp) { write_file(temp, checkpoint); });
}

RunCheckpoint read_checkpoint(const fs::path& path)
{
  return read_checkpoint_with(path, [](const H5::H5File& file) { return read_file(file); });
}

CheckpointRecord read_checkpoint_record(const fs::path& path)
{
  return read_checkpoint_with(path, [](const H5::H5File& file) {
    CheckpointRecord r;
    r.other_build = check_format(file);
    r.progress = read_progress(open_group(file, "progress"));
    r.recorded = read_recorded(file);
    return r;
  });
}

std::vector<std::string> differing_parameters(const Parameters& a, const Parameters& b)
{
  std::vector<std::string> out;
  for (const ParameterSpec& spec : parameter_table())
  {
    if (spec.key == "solver.threads" || spec.key == "output.checkpoint_interval")
      continue;
    const ParameterValue& x = a.value(spec.key);
    const ParameterValue& y = b.value(spec.key);
    if (x != y)
      out.push_back(fmt::format("{}: {} -> {}", spec.key, format_value(x), format_value(y)));
  }
  return out;
}
} // namespace shearbox

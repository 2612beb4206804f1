// shearbox export RESULTS.h5 --vtk DIR: the snapshots as ParaView files (.vtp + .pvd).
#include "commands.hpp"

#include "io/results_file.hpp"
#include "paraview/paraview_export.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <memory>

namespace shearbox::app
{
namespace
{
struct ExportOptions
{
  std::string results;
  std::string directory;
  bool overwrite = false;
};

int run_export(const ExportOptions& options)
{
  try
  {
    const RunResult result = read_results(options.results);
    const auto report = paraview::export_snapshots(result.snapshots, options.directory, options.overwrite);
    fmt::print("wrote {} snapshots as {} files into {} (open particles.pvd, contacts.pvd and "
               "walls.pvd in ParaView; time = shear displacement in mm)\n",
               report.snapshots, report.files.size(), options.directory);
    return ok;
  }
  catch (const ResultsFileError& e)
  {
    fmt::print(stderr, "error: {}\n", e.what());
    return file_error;
  }
  catch (const paraview::ExportError& e)
  {
    fmt::print(stderr, "error: {}: {}\n", options.results, e.what());
    return file_error;
  }
  catch (const std::exception& e) // e.g. a directory that cannot be read
  {
    fmt::print(stderr, "error: exporting {} into {}: {}\n", options.results, options.directory, e.what());
    return file_error;
  }
}
} // namespace

void add_export_command(CLI::App& app, int& exit_code)
{
  auto options = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand("export", "Write the snapshots of a result as ParaView files");
  cmd->add_option("results", options->results, "results.h5")->required()->check(CLI::ExistingFile);
  cmd->add_option("--vtk", options->directory, "output directory (created if missing)")->required();
  cmd->add_flag("--overwrite", options->overwrite, "replace files of an earlier export");
  cmd->callback([options, &exit_code] { exit_code = run_export(*options); });
}
} // namespace shearbox::app

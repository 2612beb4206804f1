// shearbox: DEM simulation of the direct shear test of sand, from the command line.
#include "commands.hpp"
#include "io/hdf5_errors.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv)
{
  CLI::App app{fmt::format("shearbox {}: 3D DEM simulation of the direct shear test of sand",
                           SHEARBOX_VERSION)};
  app.require_subcommand(1);
  app.set_version_flag("--version", SHEARBOX_VERSION);
  int exit_code = 0;
  shearbox::app::add_run_command(app, exit_code);
  shearbox::app::add_info_command(app, exit_code);
  shearbox::app::add_bench_command(app, exit_code);
  shearbox::app::add_params_command(app, exit_code);
  shearbox::app::add_study_command(app, exit_code);
  shearbox::app::add_gap_command(app, exit_code);
#ifdef SHEARBOX_HAVE_UI
  shearbox::app::add_figure_command(app, exit_code);
  shearbox::app::add_export_command(app, exit_code);
  shearbox::app::add_report_command(app, exit_code);
  shearbox::app::add_gui_command(app, exit_code, argv[0]);
#endif
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    const int code = app.exit(e); // prints the message, or the help text (code 0)
    return code == 0 ? 0 : shearbox::app::config_error; // a wrong command line is bad input, exit 1
  }
  catch (const std::filesystem::filesystem_error& e) // a path the system refuses (too long, not a folder)
  {
    fmt::print(stderr, "error: {}\n", e.what());
    return shearbox::app::file_error;
  }
  catch (const std::exception& e) // a fault of shearbox's, not of its input: say so, do not abort
  {
    fmt::print(stderr, "error: {} (an internal error of shearbox; please report it with the command that "
                       "caused it)\n", e.what());
    return shearbox::app::internal_error;
  }
  if (shearbox::hdf5::library_may_not_close())
  {
    std::fflush(nullptr);
    std::_Exit(exit_code);
  }
  return exit_code;
}

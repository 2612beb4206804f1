#include "error_exit_code.hpp"

#include "util/error.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace shearbox::app
{
int error_exit_code()
{
  const auto print = [](const std::exception& e) { fmt::print(stderr, "error: {}\n", e.what()); };
  try
  {
    throw;
  }
  catch (const ConfigError& e)
  {
    print(e);
    return config_error;
  }
  catch (const ResultsFileError& e)
  {
    print(e);
    return file_error;
  }
  catch (const std::filesystem::filesystem_error& e)
  {
    print(e);
    return file_error;
  }
  catch (const SimulationError& e)
  {
    print(e);
    return simulation_error;
  }
}
} // namespace shearbox::app

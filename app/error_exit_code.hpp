#pragma once
// The subcommands' one way of turning shearbox's own errors into a message and an exit code.
#include "commands.hpp"

namespace shearbox::app
{
/// Call inside a `catch (...)`: prints the error in flight as "error: ..." and returns the exit
/// code of its kind (a bad configuration or input: config_error; a file: file_error; a simulation
/// that cannot go on: simulation_error). Anything else is rethrown.
int error_exit_code();
} // namespace shearbox::app

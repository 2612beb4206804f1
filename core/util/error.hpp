#pragma once
// Error types that carry a message meant for the user: they name the problem, the value and what
// is allowed, so the command line can print them as they are.
#include <stdexcept>
#include <string>

namespace shearbox
{
/// A configuration value, key or file that cannot be used.
class ConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A simulation that diverged or cannot go on (NaN, escaped particles, energy blow-up).
class SimulationError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A results file that is missing, not ours, corrupt or would be overwritten.
class ResultsFileError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace shearbox

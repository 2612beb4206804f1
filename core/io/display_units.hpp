#pragma once
// The units people think in. Configs, results and the engine stay SI; the parameter form shows
// and takes kPa for stresses, GPa for the modulus, mm for lengths and displacements and mm/s for
// speeds, and both the form and `--set` take a number with any unit of the parameter's dimension
// ("160 kPa", "1.2mm", "6 mm/min"). A unit of another dimension is refused naming those it takes.
#include "io/parameters.hpp"

#include <string>
#include <vector>

namespace shearbox
{
struct Unit
{
  std::string name;
  double to_si = 1.0; ///< SI value = value in this unit * to_si
};

/// The unit the form shows `spec` in (the SI unit itself where no other is more familiar).
Unit display_unit(const ParameterSpec& spec);

/// The units a value of `spec` may be written in, the SI one first.
std::vector<Unit> accepted_units(const ParameterSpec& spec);

/// The SI value of `text`: a number, optionally followed by a unit of `accepted_units(spec)`; a
/// bare number is in `bare` (the SI unit for files and --set, the display unit in the form).
/// Throws ConfigError naming the key, the text and the units it takes.
double parse_quantity(const ParameterSpec& spec, const std::string& text, const Unit& bare);

/// A number value in the display unit, without the unit ("160" for 160e3 Pa); lists as "0, 2, 4".
std::string format_in_display_unit(const ParameterSpec& spec, const ParameterValue& value);
} // namespace shearbox

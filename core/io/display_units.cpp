#include "io/display_units.hpp"

#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>

namespace shearbox
{
namespace
{
std::string unit_list(const std::vector<Unit>& units)
{
  std::string list;
  for (std::size_t k = 0; k < units.size(); ++k)
    list += (k == 0 ? "" : (k + 1 == units.size() ? " or " : ", ")) + units[k].name;
  return list;
}

std::string shown_number(double x) { return fmt::format("{:.12g}", x); }

/// k if `factor` is 10^k.
std::optional<int> decimal_exponent(double factor)
{
  for (int k = -12; k <= 12; ++k)
    if (factor == std::pow(10.0, k))
      return k;
  return std::nullopt;
}

/// The number written `number` times `factor`. A power of ten moves the exponent of the text
/// instead of multiplying, so "1.2" mm is the same double as "1.2e-3" in a config file.
double scaled(const std::string& number, double value, double factor)
{
  const std::optional<int> k = decimal_exponent(factor);
  if (!k)
    return value * factor;
  const auto e = number.find_first_of("eE");
  int exponent = 0;
  if (e != std::string::npos)
    std::from_chars(number.data() + e + 1, number.data() + number.size(), exponent);
  const std::string shifted = number.substr(0, e) + "e" + std::to_string(exponent + *k);
  double x = value * factor;
  std::from_chars(shifted.data(), shifted.data() + shifted.size(), x);
  return x;
}
} // namespace

std::vector<Unit> accepted_units(const ParameterSpec& spec)
{
  const std::string& u = spec.unit;
  if (u == "Pa")
    return {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}};
  if (u == "m")
    return {{"m", 1.0}, {"mm", 1e-3}, {"cm", 1e-2}, {"um", 1e-6}, {"µm", 1e-6}};
  if (u == "m/s") // lab machines are set in mm/min
    return {{"m/s", 1.0}, {"mm/s", 1e-3}, {"cm/s", 1e-2}, {"mm/min", 1e-3 / 60.0}};
  if (u == "kg")
    return {{"kg", 1.0}, {"g", 1e-3}};
  if (u == "s")
    return {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"µs", 1e-6}};
  if (u == "N/m")
    return {{"N/m", 1.0}, {"mN/m", 1e-3}};
  if (u == "rad")
    return {{"rad", 1.0}, {"deg", std::numbers::pi / 180.0}};
  if (u == "kg/m^3")
    return {{"kg/m^3", 1.0}, {"g/cm^3", 1e3}};
  if (u == "-" || u.empty())
    return {};
  return {{u, 1.0}};
}

Unit display_unit(const ParameterSpec& spec)
{
  if (spec.unit == "Pa")
    return spec.key == "material.emod" ? Unit{"GPa", 1e9} : Unit{"kPa", 1e3};
  if (spec.unit == "m")
    return {"mm", 1e-3};
  if (spec.unit == "m/s")
    return {"mm/s", 1e-3};
  return {spec.unit == "-" ? std::string() : spec.unit, 1.0};
}

double parse_quantity(const ParameterSpec& spec, const std::string& raw, const Unit& bare)
{
  const std::string text = trimmed(raw);
  double x = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, x);
  if (ec != std::errc() || ptr == begin)
    throw ConfigError(fmt::format("{} = {}: '{}' is not a number", spec.key, raw, text));
  const std::string number(begin, ptr);
  const std::string unit = trimmed(std::string(ptr, end));
  if (unit.empty())
    return scaled(number, x, bare.to_si);
  const std::vector<Unit> units = accepted_units(spec);
  for (const Unit& u : units)
    if (u.name == unit)
      return scaled(number, x, u.to_si);
  if (units.empty())
    throw ConfigError(fmt::format("{} = {}: the parameter has no unit; give a plain number", spec.key, raw));
  throw ConfigError(fmt::format("{} = {}: '{}' is not a unit of {}; give {} (a plain number is in {})",
                                spec.key, raw, unit, spec.unit, unit_list(units),
                                bare.name.empty() ? spec.unit : bare.name));
}

std::string format_in_display_unit(const ParameterSpec& spec, const ParameterValue& value)
{
  const Unit shown = display_unit(spec);
  if (const auto* d = std::get_if<double>(&value))
    return shown_number(*d / shown.to_si);
  if (const auto* list = std::get_if<std::vector<double>>(&value))
  {
    std::string out;
    for (std::size_t k = 0; k < list->size(); ++k)
      out += (k ? ", " : "") + shown_number((*list)[k] / shown.to_si);
    return out;
  }
  return format_value(value);
}
} // namespace shearbox

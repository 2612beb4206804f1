#pragma once
// Text to a finite number, all of it or nothing: "2.5" -> 2.5; "2.5mm", "", "nan" -> nullopt.
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace shearbox
{
inline std::optional<double> parse_finite_number(const std::string& text)
{
  std::size_t used = 0;
  double value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}
} // namespace shearbox

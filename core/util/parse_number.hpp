#pragma once
// Text to a finite number, all of it or nothing: "2.5", " 2.5 " -> 2.5; "2.5mm", "", "nan" -> nullopt.
// std::from_chars ignores the C locale (a GUI may set LC_NUMERIC to one with a decimal comma).
// With it, the two text helpers readers of numbers need: trimmed and lowercase.
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>

namespace shearbox
{
/// `text` in lower case (ASCII): "Shear_Stress_kPa" -> "shear_stress_kpa".
inline std::string lowercase(std::string text)
{
  for (char& c : text)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

/// `text` without its leading and trailing blanks (spaces, tabs).
inline std::string trimmed(const std::string& text)
{
  const auto b = text.find_first_not_of(" \t");
  const auto e = text.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : text.substr(b, e - b + 1);
}

inline std::optional<double> parse_finite_number(const std::string& text)
{
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  while (begin != end && (*begin == ' ' || *begin == '\t'))
    ++begin;
  while (end != begin && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r'))
    --end;
  if (begin != end && *begin == '+')
    ++begin; // from_chars does not take a leading plus
  double value = 0.0;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error != std::errc() || stop != end || begin == end || !std::isfinite(value))
    return std::nullopt;
  return value;
}
} // namespace shearbox

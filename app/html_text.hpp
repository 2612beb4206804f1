#pragma once
// Text for an HTML page: the characters HTML gives a meaning escaped (the reports of `shearbox
// report` and `shearbox gap`).
#include <string>

namespace shearbox::app
{
inline std::string html(const std::string& text)
{
  std::string out;
  for (char c : text)
    out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  return out;
}
} // namespace shearbox::app

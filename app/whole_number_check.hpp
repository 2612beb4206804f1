#pragma once
// A CLI11 check for options that take whole numbers >= 0 (case indices, packing seeds): CLI11
// would otherwise read "-1" into an unsigned as 18446744073709551615 and "" as 0.
#include <CLI/CLI.hpp>

#include <string>

namespace shearbox::app
{
inline CLI::Validator whole_number_check()
{
  return CLI::Validator(
    [](std::string& text)
    {
      return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos
               ? std::string()
               : "'" + text + "' is not a whole number >= 0";
    },
    "K >= 0");
}
} // namespace shearbox::app

#pragma once
// A TOML value as a parameter value: shared by run configs and study files, which both hold
// parameter values in TOML (a number, a flag, a text, a list of numbers).
#include "io/parameters.hpp"

#include <toml++/toml.h>

#include <string>

namespace shearbox
{
/// The node as a ParameterValue; throws ConfigError naming `key` for a table, a date or a list of
/// anything but numbers.
ParameterValue toml_to_value(const toml::node& node, const std::string& key);

/// The value as a TOML node (the inverse, for files shearbox writes).
void insert_value(toml::table& table, const std::string& key, const ParameterValue& value);
} // namespace shearbox

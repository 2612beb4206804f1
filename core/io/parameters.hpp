#pragma once
// The single declaration of every run parameter: key, type, default, unit, limits and doc string.
// This table drives config parsing, validation messages, `--set`, the HDF5 attributes, the
// generated documentation (`shearbox params`) and, later, the GUI form.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace shearbox
{
enum class ParameterType
{
  Real,
  Integer,
  Boolean,
  Text,
  RealList
};

using ParameterValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

/// A value as a number: a real, an integer, a boolean (0 or 1); NaN for text and lists.
double as_number(const ParameterValue& value);

struct ParameterSpec
{
  std::string key;  ///< "section.name", as in the TOML file
  ParameterType type;
  ParameterValue default_value;
  std::string unit; ///< SI unit, "-" for dimensionless
  std::string doc;
  double min = -1e300;           ///< hard lower limit (inclusive) for numbers and list items
  double max = 1e300;            ///< hard upper limit (inclusive)
  double typical_min = -1e300;   ///< outside [typical_min, typical_max] a unit warning is issued
  double typical_max = 1e300;
  std::vector<std::string> choices; ///< allowed values of a Text parameter
  std::string unit_hint;         ///< what a value outside the typical range probably means...
  bool hint_below = false;       ///< ... below it (kPa for Pa), not above it (mm for m)
};

/// The spec's unit hint where it explains `x` (on the side of the typical range it is written
/// for), else empty.
std::string unit_slip_hint(const ParameterSpec& spec, double x);

/// Every parameter shearbox knows, in documentation order.
const std::vector<ParameterSpec>& parameter_table();

/// The spec for `key`, or nullptr.
const ParameterSpec* find_parameter(const std::string& key);

/// Human-readable rendering of a value ("0.3", "[0, 0.002]", "mass").
std::string format_value(const ParameterValue& value);

/// A complete, validated set of values: starts from the defaults, every change is checked against
/// the table at once (type, limits, choices), and cross-parameter rules are checked by validate().
class Parameters
{
public:
  Parameters(); ///< all defaults

  /// Sets `key` from a typed value; throws ConfigError naming key, value and what is allowed.
  void set(const std::string& key, const ParameterValue& value);
  /// Sets `key` from text as given on the command line (`--set key=value`): a number may carry
  /// a unit of its dimension ("160 kPa", io/display_units.hpp); a bare number is multiplied by
  /// `bare_to_si` (1: SI, as in files; the parameter form passes its display unit's factor).
  void set_from_text(const std::string& key, const std::string& text, double bare_to_si = 1.0);

  [[nodiscard]] double real(const std::string& key) const;
  [[nodiscard]] std::int64_t integer(const std::string& key) const;
  [[nodiscard]] bool flag(const std::string& key) const;
  [[nodiscard]] const std::string& text(const std::string& key) const;
  [[nodiscard]] const std::vector<double>& real_list(const std::string& key) const;
  [[nodiscard]] const ParameterValue& value(const std::string& key) const;
  [[nodiscard]] const std::map<std::string, ParameterValue>& values() const { return values_; }

  /// Checks rules that involve several parameters (d_min <= d_max, box larger than a particle, ...).
  /// Throws ConfigError with the first violation.
  void validate() const;

  /// Values outside their typical range, each as a sentence ("test.normal_stress = 160 Pa is ..."),
  /// and usual values that make no sand test together (a box of a handful of grains, a cap too slow
  /// to follow the dilation).
  [[nodiscard]] std::vector<std::string> unit_warnings() const;

private:
  std::map<std::string, ParameterValue> values_;
};

/// The grains the box holds at the target porosity, estimated from the scaled diameters (uniform by
/// number) and the box's volume: for a memory bound and for ordering a study's cases by cost.
double expected_grains(const Parameters& p);
} // namespace shearbox

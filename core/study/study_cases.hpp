#pragma once
// A study expanded into its cases: one direct shear test each, with the values it runs at, a
// stable index K (for `--case K` and batch arrays) and a directory name that says what it is.
#include "study/study_spec.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shearbox
{
struct StudyCase
{
  std::size_t index = 0;  ///< K: its place in the whole study, from 0
  std::string study;      ///< the name of the study file it comes from
  std::string name;       ///< "<study>/<what varies>", its directory under DIR/cases
  std::filesystem::path base;
  Overrides overrides;    ///< applied to the base in order: [set], its [[case]], the grid, the seed
  Overrides varied;       ///< of those, the grid values and the seed: what tells it from its neighbours
  std::string case_name;  ///< its [[case]] name, "" if the study lists none
  KeptOutputs keep;
  std::string figure, panel_by, series_by; ///< copied from its study, for the report
};

/// Every case: for each [[case]] (or the base alone), each combination of the grid (the first key
/// varies slowest), each seed; gathered studies one after the other.
std::vector<StudyCase> expand_cases(const StudySpec& spec);

/// The case's configuration: the base file with the overrides, validated. Throws ConfigError.
Parameters case_parameters(const StudyCase& c);

/// A case's configuration, read and checked once: its parameters, or why it has none.
struct ResolvedCase
{
  std::optional<Parameters> parameters;
  std::string error;
};

/// case_parameters, with the reason it failed kept instead of thrown.
ResolvedCase resolve_case(const StudyCase& c);

/// A value as it appears in a case name and in tables ("40000", "0.3", "true", "[0, 2, 4]").
std::string format_case_value(const ParameterValue& value);
} // namespace shearbox

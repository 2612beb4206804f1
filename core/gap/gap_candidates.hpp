#pragma once
// The candidates a gap diagnosis weighs (resources/gap/candidates.toml): the null candidate
// `recalibration` (the model's own parameters re-fitted) and each effect of docs/effects.md
// with the parameters it fits and the probe values its signature is measured at.
#include "study/study_spec.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
/// Where a parameter stands with the effect off.
enum class OffValue
{
  Given,           ///< the value written in the file
  Model,           ///< the model's own value
  InitialPorosity  ///< the porosity the model's specimen has at the start of shear
};

struct CandidateParameter
{
  std::string key;
  OffValue off = OffValue::Given;
  double off_value = 0.0; ///< OffValue::Given
  std::vector<double> probes;
  double lower = 0.0, upper = 0.0;
};

struct Candidate
{
  std::string name;
  std::string description;
  Overrides set; ///< switches applied with every probe
  std::vector<CandidateParameter> parameters;
};

/// The identifiers a candidate may have: `recalibration` and the effects of docs/effects.md.
const std::vector<std::string>& candidate_identifiers();

/// Reads a candidates file. Throws ConfigError naming the file, the line and the problem (an
/// unknown identifier or key, probes that are not two distinct values inside [lower, upper], no
/// `recalibration`).
std::vector<Candidate> load_candidates(const std::filesystem::path& file);
std::filesystem::path default_candidates_path();
} // namespace shearbox

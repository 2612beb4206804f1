#pragma once
// The model's side of a gap diagnosis: the model run at each lab normal stress over replicate
// packings (the baseline and its scatter), and once at each probe of each candidate (the
// signature), as a study in a cache folder keyed by the model, the stresses, the candidates and
// the shearbox version, so that diagnoses of the same model share it. The study files written
// there can also be run on their own (`shearbox study DIR/study.toml --out DIR`, on a cluster).
#include "gap/curve_features.hpp"
#include "gap/gap_candidates.hpp"
#include "io/parameters.hpp"
#include "measure/curve_point.hpp"
#include "study/study_cases.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
struct SignatureRequest
{
  Parameters model;              ///< resolved: the lab's known values and the shear distance applied
  std::vector<double> stresses;  ///< Pa, ascending
  std::vector<std::int64_t> seeds{1, 2, 3}; ///< the baseline's packings
  /// The probes run on the first `probe_seeds` of them (0: all), each compared with the baseline of
  /// its own seed, so that most of the packing scatter cancels and the rest averages out.
  std::size_t probe_seeds = 0;
  std::vector<Candidate> candidates;
  [[nodiscard]] std::vector<std::int64_t> probe_seed_list() const;
};

/// A value as the study files shearbox writes hold it: TOML, numbers that read back exactly.
std::string study_value_text(const ParameterValue& value);

/// A short digest of everything the signature depends on, the build of the simulation included
/// (the cache folder's name).
std::string signature_key(const SignatureRequest& request);

/// Writes model.toml, baseline.toml, probes.toml and study.toml into `dir` and returns the
/// study's cases (baseline first). Throws ConfigError if a probe's configuration is invalid.
std::vector<StudyCase> prepare_signature_study(const SignatureRequest& request, const std::filesystem::path& dir);

/// One simulated test, read back: its shear-stage curve (empty if it did not complete).
struct SimulatedTest
{
  std::vector<CurvePoint> curve;
  double initial_porosity = 0.0;
  std::string error;    ///< why it failed, if it did
  std::string warnings; ///< what its run warned of (RunInfo::warnings), e.g. a porosity off its target
  [[nodiscard]] bool ok() const { return !curve.empty(); }
};

struct ProbeRuns
{
  std::size_t candidate = 0, parameter = 0; ///< indices into the request's candidates
  double value = 0.0;
  std::vector<std::vector<SimulatedTest>> tests; ///< [stress][probe seed]
};

struct SignatureRuns
{
  std::vector<std::vector<SimulatedTest>> baseline; ///< [stress][seed]
  std::vector<ProbeRuns> probes;
};

/// The completed runs of the signature study in `dir`.
SignatureRuns read_signature_runs(const SignatureRequest& request, const std::filesystem::path& dir);

/// A simulated test's curve in the features' terms.
ShearCurve shear_curve(const std::vector<CurvePoint>& curve);
} // namespace shearbox

#include "gap/gap_signature.hpp"

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "simulation_digest.hpp"
#include "study/study_cases.hpp"
#include "study/study_results.hpp"
#include "util/error.hpp"
#include "util/stable_digest.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

namespace shearbox
{
namespace fs = std::filesystem;

std::string study_value_text(const ParameterValue& v)
{
  struct Writer
  {
    std::string operator()(double x) const
    {
      const std::string text = fmt::format("{}", x); // shortest text that reads back as x
      return text.find_first_of(".eEn") == std::string::npos ? text + ".0" : text;
    }
    std::string operator()(std::int64_t x) const { return fmt::format("{}", x); }
    std::string operator()(bool x) const { return x ? "true" : "false"; }
    std::string operator()(const std::string& x) const { return fmt::format("\"{}\"", x); }
    std::string operator()(const std::vector<double>& x) const
    {
      std::vector<std::string> items;
      for (double d : x)
        items.push_back((*this)(d));
      return fmt::format("[{}]", fmt::join(items, ", "));
    }
  };
  return std::visit(Writer{}, v);
}

namespace
{

std::string stresses_text(const std::vector<double>& stresses)
{
  std::vector<std::string> items;
  for (double s : stresses)
    items.push_back(study_value_text(s));
  return fmt::format("[{}]", fmt::join(items, ", "));
}

std::string probe_case_name(const Candidate& c, const CandidateParameter& p, std::size_t i)
{
  const auto dot = p.key.rfind('.');
  return fmt::format("{}-{}-{}", c.name, p.key.substr(dot + 1), i + 1);
}

std::string seeds_text(const std::vector<std::int64_t>& seeds)
{
  return fmt::format("[{}]", fmt::join(seeds, ", "));
}

std::string baseline_study(const SignatureRequest& r)
{
  return fmt::format("# The model at each lab normal stress over replicate packings (shearbox gap).\n"
                     "[study]\nname = \"baseline\"\nbase = \"model.toml\"\nseeds = {}\nkeep = [\"curves\"]\n"
                     "[grid]\ntest.normal_stress = {}\n",
                     seeds_text(r.seeds), stresses_text(r.stresses));
}

std::string probes_study(const SignatureRequest& r)
{
  std::string text = fmt::format("# Each candidate's parameters moved one at a time to its probe values (shearbox gap).\n"
                                 "[study]\nname = \"probes\"\nbase = \"model.toml\"\nseeds = {}\n"
                                 "keep = [\"curves\"]\n[grid]\ntest.normal_stress = {}\n",
                                 seeds_text(r.probe_seed_list()), stresses_text(r.stresses));
  for (const Candidate& c : r.candidates)
    for (const CandidateParameter& p : c.parameters)
      for (std::size_t i = 0; i < p.probes.size(); ++i)
      {
        text += fmt::format("\n[[case]]\nname = \"{}\"\n", probe_case_name(c, p, i));
        for (const auto& [key, value] : c.set)
          text += fmt::format("{} = {}\n", key, study_value_text(value));
        text += fmt::format("{} = {}\n", p.key, study_value_text(p.probes[i]));
      }
  return text;
}

void write_study_file(const fs::path& path, const std::string& text)
{
  write_atomically(path, true, [&](const fs::path& temp) { write_text_file(temp, text); });
}
} // namespace

std::vector<std::int64_t> SignatureRequest::probe_seed_list() const
{
  const std::size_t n = probe_seeds == 0 ? seeds.size() : std::min(probe_seeds, seeds.size());
  return {seeds.begin(), seeds.begin() + std::ptrdiff_t(n)};
}

std::string signature_key(const SignatureRequest& r)
{
  // The engine that runs the signature is part of its identity: a cache made by another build of
  // the simulation (a fixed time step, a changed law) must not be reused.
  const std::string all = std::string(SHEARBOX_VERSION) + "\n" + SHEARBOX_SIMULATION_DIGEST + "\n" +
                          to_toml(r.model) + baseline_study(r) + probes_study(r);
  return fmt::format("{:016x}", fnv1a(all));
}

std::vector<StudyCase> prepare_signature_study(const SignatureRequest& r, const fs::path& dir)
{
  fs::create_directories(dir);
  write_study_file(dir / "model.toml", to_toml(r.model));
  write_study_file(dir / "baseline.toml", baseline_study(r));
  write_study_file(dir / "probes.toml", probes_study(r));
  write_study_file(dir / "study.toml",
                   "# The signature of a gap diagnosis: run it with `shearbox study study.toml --out .` "
                   "(or --case K on a cluster).\n[study]\nname = \"signature\"\ninclude = [\"baseline.toml\", \"probes.toml\"]\n");
  const std::vector<StudyCase> cases = expand_cases(load_study(dir / "study.toml"));
  for (const StudyCase& c : cases)
    (void)case_parameters(c); // every probe valid before anything runs
  return cases;
}

ShearCurve shear_curve(const std::vector<CurvePoint>& curve)
{
  ShearCurve s;
  double sigma = 0.0;
  for (const CurvePoint& p : curve)
  {
    s.shear_displacement.push_back(p.shear_displacement);
    s.shear_stress.push_back(p.shear_stress);
    s.vertical_displacement.push_back(p.vertical_displacement);
    sigma += p.normal_stress;
  }
  s.normal_stress = curve.empty() ? 0.0 : sigma / double(curve.size());
  return s;
}

SignatureRuns read_signature_runs(const SignatureRequest& r, const fs::path& dir)
{
  std::map<std::string, const CaseResult*> by_name;
  std::vector<CaseResult> results;
  try
  {
    results = load_study_results(dir);
  }
  catch (const ResultsFileError&)
  {
  }
  for (const CaseResult& c : results)
    by_name[c.name] = &c;
  const auto test_of = [&](const std::string& name) {
    SimulatedTest t;
    const auto found = by_name.find(name);
    if (found != by_name.end() && !found->second->problem.empty())
      t.error = found->second->problem;
    else if (found == by_name.end() || !found->second->record)
      t.error = "not run";
    else if (!found->second->complete())
      t.error = found->second->record->error.empty() ? found->second->record->status : found->second->record->error;
    else
    {
      t.curve = found->second->curve;
      t.initial_porosity = found->second->record->summary.initial_porosity;
      t.warnings = found->second->record->warnings;
      if (t.curve.empty())
        t.error = "its curves.csv is missing";
    }
    return t;
  };
  // Named as the study names its cases (1e+06 for 1000 kPa, not 1000000).
  const auto stress_name = [](double s) { return "normal_stress=" + format_case_value(s); };

  SignatureRuns runs;
  for (double s : r.stresses)
  {
    std::vector<SimulatedTest> seeds;
    for (std::int64_t seed : r.seeds)
      seeds.push_back(test_of(fmt::format("baseline/{}_seed={}", stress_name(s), seed)));
    runs.baseline.push_back(std::move(seeds));
  }
  for (std::size_t ci = 0; ci < r.candidates.size(); ++ci)
    for (std::size_t pi = 0; pi < r.candidates[ci].parameters.size(); ++pi)
    {
      const CandidateParameter& p = r.candidates[ci].parameters[pi];
      for (std::size_t i = 0; i < p.probes.size(); ++i)
      {
        ProbeRuns probe{ci, pi, p.probes[i], {}};
        for (double s : r.stresses)
        {
          std::vector<SimulatedTest> seeds;
          for (std::int64_t seed : r.probe_seed_list())
            seeds.push_back(test_of(fmt::format("probes/{}_{}_seed={}", probe_case_name(r.candidates[ci], p, i),
                                                stress_name(s), seed)));
          probe.tests.push_back(std::move(seeds));
        }
        runs.probes.push_back(std::move(probe));
      }
    }
  return runs;
}
} // namespace shearbox

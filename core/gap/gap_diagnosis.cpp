#include "gap/gap_diagnosis.hpp"

#include "gap/gap_signature.hpp"
#include "io/config.hpp"
#include "io/atomic_file.hpp"
#include "io/lab_reference.hpp"
#include "protocol/run_result.hpp"
#include "study/claims.hpp"
#include "study/study_results.hpp"
#include "util/error.hpp"
#include "util/stable_digest.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <optional>

namespace shearbox
{
namespace fs = std::filesystem;

namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double significance = 2.0;    // |difference| / sigma beyond which a gap is reported
constexpr double parsimony = 2.0;       // BIC difference a pair must win by over its effect alone
constexpr double envelope_shear = 0.005; // m: the shear an envelope-only diagnosis runs

/// The null candidate among ranked effects (rank_candidates always fits it).
const RankedEffect& null_candidate(const std::vector<RankedEffect>& ranked)
{
  return *std::find_if(ranked.begin(), ranked.end(), [](const RankedEffect& e) { return e.fit.name == "recalibration"; });
}

void say(const GapOptions& o, const std::string& text)
{
  if (o.on_message)
    o.on_message(text);
}

double mean_grain(const Parameters& p)
{
  return 0.5 * (p.real("specimen.diameter_min") + p.real("specimen.diameter_max")) * p.real("specimen.scale");
}

/// The smallest spread a feature is trusted to: below it two values count as the same.
double resolution(std::size_t feature)
{
  static const std::map<std::string, double> floor{
    {"initial_stiffness", 0.0},         {"peak_stress_ratio", 0.005}, {"peak_displacement", 0.05},
    {"softening", 0.005},               {"residual_stress_ratio", 0.005}, {"max_contraction", 0.005},
    {"dilation_rate", 0.005},           {"final_vertical_displacement", 0.01},
    {"early_stress_ratio", 0.005},      {"late_dilation_rate", 0.005}};
  return floor.at(feature_specs()[feature].name);
}

/// One standard deviation of a lab feature from the lab's reading uncertainty.
double lab_sigma(std::size_t feature, const FeatureValues& lab, double normal_stress, double shear_distance,
                 const LabUncertainty& u)
{
  const std::string& name = feature_specs()[feature].name;
  const double tau = u.shear_stress / normal_stress;
  const double v_mm = 1e3 * u.vertical_displacement;
  if (name == "peak_stress_ratio" || name == "residual_stress_ratio" || name == "early_stress_ratio")
    return tau;
  if (name == "softening")
    return std::sqrt(2.0) * tau;
  if (name == "initial_stiffness")
  {
    const double peak = lab[feature_index("peak_stress_ratio")];
    return std::isfinite(peak) && peak > 0 ? std::abs(lab[feature]) * tau / (0.5 * peak) : 0.0;
  }
  if (name == "max_contraction" || name == "final_vertical_displacement")
    return v_mm;
  if (name == "dilation_rate")
    return 2.0 * v_mm / (0.1 * 1e3 * shear_distance);
  if (name == "late_dilation_rate")
    return 2.0 * v_mm / (0.2 * 1e3 * shear_distance);
  return 0.0; // peak displacement: read off the displacement axis, taken as exact
}

FeatureValues mean_of(const std::vector<FeatureValues>& rows)
{
  FeatureValues m(feature_specs().size(), nan);
  for (std::size_t k = 0; k < m.size(); ++k)
  {
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& r : rows)
      if (std::isfinite(r[k]))
      {
        sum += r[k];
        ++n;
      }
    if (n)
      m[k] = sum / double(n);
  }
  return m;
}

/// Adds, feature by feature, the squared deviations of `rows` about `mean` to `sum` and their
/// degrees of freedom (the rows that give the feature, less one) to `dof`; returns how many rows
/// gave each feature.
FeatureValues add_spread(const std::vector<FeatureValues>& rows, const FeatureValues& mean, FeatureValues& sum,
                         FeatureValues& dof)
{
  FeatureValues counted(mean.size(), 0.0);
  for (std::size_t k = 0; k < mean.size(); ++k)
  {
    double n = 0.0, squares = 0.0;
    for (const FeatureValues& r : rows)
      if (std::isfinite(r[k]) && std::isfinite(mean[k]))
      {
        n += 1.0;
        squares += (r[k] - mean[k]) * (r[k] - mean[k]);
      }
    counted[k] = n;
    if (n > 1.0)
    {
      sum[k] += squares;
      dof[k] += n - 1.0;
    }
  }
  return counted;
}

/// The re-run's case name: the verdict and a digest of its values, so that a later fit with other
/// values gets a case of its own instead of meeting this one.
std::string rerun_case_name(std::string name, const Overrides& overrides)
{
  std::replace(name.begin(), name.end(), '+', '_');
  std::string values;
  for (const auto& [key, value] : overrides)
    values += key + "=" + format_case_value(value) + ";";
  return fmt::format("{}-{:08x}", name, fnv1a(values) & 0xffffffffu);
}

/// Runs (or finds done) the cases of a study the diagnosis wrote into `dir`.
void run_cases(const GapOptions& o, const fs::path& dir, const std::vector<StudyCase>& cases)
{
  StudyRunOptions run;
  run.out = dir;
  run.jobs = o.jobs;
  run.threads_per_case = o.threads;
  run.stop = o.stop;
  run.on_progress = o.on_progress;
  (void)run_study(cases, run);
}

/// The envelope through the per-stress values of a stress-ratio feature, by the report's own
/// Mohr-Coulomb fit; NaN without two stresses where the feature is known.
Envelope envelope_of(const std::vector<double>& stresses, const std::vector<FeatureValues>& table,
                     const std::string& feature)
{
  const std::size_t k = feature_index(feature);
  std::vector<std::pair<double, double>> points;
  for (std::size_t i = 0; i < stresses.size(); ++i)
    if (std::isfinite(table[i][k]))
      points.emplace_back(stresses[i], table[i][k] * stresses[i]);
  if (points.size() < 2)
    return {nan, nan};
  const auto [lowest, highest] = std::minmax_element(points.begin(), points.end());
  if (lowest->first == highest->first) // one stress only: no line
    return {nan, nan};
  const EnvelopeFit fit = fit_envelope(points);
  return {fit.cohesion, fit.friction_angle};
}

struct RerunCase
{
  std::string name;
  Overrides overrides;
};

/// The re-run's curve at each of the diagnosis' stresses (empty where it did not run or complete)
/// and what each run warned of.
struct RerunResult
{
  std::vector<std::vector<CurvePoint>> curves;
  std::vector<std::string> warnings;
  std::vector<std::string> errors; ///< why a re-run did not complete, where one did not
};

/// Writes and runs the study of the verdict at its fitted values.
RerunResult rerun(const GapOptions& o, const fs::path& signature_dir, const RerunCase& c,
                  const std::vector<double>& all_stresses, const std::vector<bool>& held_out, std::int64_t seed)
{
  std::vector<std::size_t> rerun_stress; // the re-run's stresses, as indices of all_stresses
  std::vector<double> stresses;
  for (std::size_t i = 0; i < all_stresses.size(); ++i)
    if (!o.rerun_held_out_only || held_out[i])
    {
      rerun_stress.push_back(i);
      stresses.push_back(all_stresses[i]);
    }
  const fs::path dir = o.out / "rerun";
  fs::create_directories(dir);
  fs::copy_file(signature_dir / "model.toml", dir / "model.toml", fs::copy_options::overwrite_existing);
  std::vector<std::string> s;
  for (double x : stresses)
    s.push_back(study_value_text(x));
  std::string text = fmt::format("# The model re-run with the diagnosed effect at its fitted values (shearbox gap).\n"
                                 "[study]\nname = \"rerun\"\nbase = \"model.toml\"\nseeds = [{}]\nkeep = [\"curves\"]\n"
                                 "[grid]\ntest.normal_stress = [{}]\n\n[[case]]\nname = \"{}\"\n",
                                 seed, fmt::join(s, ", "), rerun_case_name(c.name, c.overrides));
  for (const auto& [key, value] : c.overrides)
    text += fmt::format("{} = {}\n", key, study_value_text(value));
  write_atomically(dir / "rerun.toml", true, [&](const fs::path& t) { write_text_file(t, text); });
  const auto cases = expand_cases(load_study(dir / "rerun.toml"));
  run_cases(o, dir, cases);
  RerunResult result{std::vector<std::vector<CurvePoint>>(all_stresses.size()),
                     std::vector<std::string>(all_stresses.size()), std::vector<std::string>(all_stresses.size())};
  for (const CaseResult& r : load_study_results(dir))
    for (std::size_t j = 0; j < rerun_stress.size(); ++j)
      if (r.name == cases[j].name)
      {
        if (r.complete())
        {
          result.curves[rerun_stress[j]] = r.curve;
          result.warnings[rerun_stress[j]] = r.record->warnings;
        }
        else
          result.errors[rerun_stress[j]] = !r.problem.empty() ? r.problem : r.record ? r.record->error : "";
      }
  return result;
}

/// What a candidate parameter's probes are read against.
struct AxisInputs
{
  const std::vector<Candidate>& candidates;
  const Parameters& model;
  const SignatureRuns& runs;
  const std::vector<double>& range;                            ///< [stress]: the compared shear
  const std::vector<std::vector<FeatureValues>>& baseline_by_seed; ///< [stress][seed]
  const FeatureValues& scatter;                                ///< the baseline's replicate scatter
  const std::vector<std::int64_t>& seeds;
  double baseline_porosity = 0.0; ///< over the runs the probes are compared with
};

/// The signature axis of parameter `pi` of candidate `ci`, from its probes: at each probe value,
/// the mean over the probe seeds of each seed's change from its own baseline (common random
/// numbers), and its variance from the seeds' spread. None (and a note why) when no probe
/// completed.
std::optional<SignatureAxis> signature_axis(const AxisInputs& in, std::size_t ci, std::size_t pi, GapDiagnosis& g)
{
  const Candidate& c = in.candidates[ci];
  const CandidateParameter& p = c.parameters[pi];
  const std::size_t ns = g.stresses.size();
  const std::size_t nf = feature_specs().size();
  SignatureAxis axis;
  axis.candidate = c.name;
  axis.key = p.key;
  axis.lower = p.lower;
  axis.upper = p.upper;
  axis.off = p.off == OffValue::Given ? p.off_value : p.off == OffValue::Model ? in.model.real(p.key) : in.baseline_porosity;
  struct Point
  {
    double at = 0.0;
    std::vector<FeatureValues> change;
    std::vector<std::vector<double>> runs; // [stress][feature]: how many seeds gave the change
    FeatureValues scatter_excess;          // the packings' variance there less the baseline's
  };
  std::vector<Point> points{{axis.off, std::vector<FeatureValues>(ns, FeatureValues(nf, 0.0)), {}, FeatureValues(nf, 0.0)}};
  // The spread of single seeds' changes about their mean, pooled over this axis' probes and stresses.
  FeatureValues spread_sum(nf, 0.0), spread_dof(nf, 0.0);
  for (const ProbeRuns& probe : in.runs.probes)
  {
    if (probe.candidate != ci || probe.parameter != pi)
      continue;
    Point point{0.0, std::vector<FeatureValues>(ns, FeatureValues(nf, nan)),
                std::vector<std::vector<double>>(ns, std::vector<double>(nf, 0.0)), FeatureValues(nf, 0.0)};
    double porosity = 0.0;
    std::size_t completed = 0;
    // The probe runs' own replicate variance, pooled over the stresses as the baseline's is.
    FeatureValues level_sum(nf, 0.0), level_dof(nf, 0.0);
    for (std::size_t i = 0; i < ns; ++i)
    {
      std::vector<FeatureValues> changes, levels;
      for (std::size_t j = 0; j < probe.tests[i].size(); ++j)
      {
        const SimulatedTest& t = probe.tests[i][j];
        if (!t.ok())
        {
          g.notes.push_back(fmt::format("The probe {} = {} of `{}` did not complete at {} kPa on seed {} ({}); "
                                        "that run is left out of the probe's mean.", p.key, probe.value,
                                        c.name, g.stresses[i] / 1e3, in.seeds[j], t.error));
          continue;
        }
        if (!t.warnings.empty())
          g.notes.push_back(fmt::format("The probe {} = {} of `{}` at {} kPa on seed {} warned: {}.", p.key,
                                        probe.value, c.name, g.stresses[i] / 1e3, in.seeds[j],
                                        on_one_line(t.warnings)));
        const FeatureValues f = curve_features(shear_curve(t.curve), in.range[i]);
        FeatureValues d(nf, nan);
        for (std::size_t k = 0; k < nf; ++k)
          d[k] = f[k] - in.baseline_by_seed[i][j][k];
        changes.push_back(std::move(d));
        levels.push_back(f);
        porosity += t.initial_porosity;
        ++completed;
      }
      point.change[i] = mean_of(changes);
      point.runs[i] = add_spread(changes, point.change[i], spread_sum, spread_dof);
      add_spread(levels, mean_of(levels), level_sum, level_dof);
    }
    for (std::size_t k = 0; k < nf; ++k)
      if (level_dof[k] > 0.0)
        point.scatter_excess[k] = std::max(level_sum[k] / level_dof[k] - in.scatter[k] * in.scatter[k], 0.0);
    if (completed == 0)
      continue;
    // A porosity target is reached within a tolerance: the axis takes the porosity reached.
    point.at = p.off == OffValue::InitialPorosity ? porosity / double(completed) : probe.value;
    points.push_back(std::move(point));
  }
  std::stable_sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.at < b.at; });
  // A probe at the model's own value (a --model whose value is a probe's), or two probes that
  // reached one porosity, would make a segment of zero width: the first of them is kept, the
  // model's own value before a probe.
  const auto same_place = [&](const Point& a, const Point& b)
  {
    return std::abs(a.at - b.at) <= 1e-9 * std::max({std::abs(a.at), std::abs(b.at), 1e-12});
  };
  if (const auto last = std::unique(points.begin(), points.end(), same_place); last != points.end())
  {
    g.notes.push_back(fmt::format("`{}`: a probe of {} lies at the value of another point of its axis and is "
                                  "left out.", c.name, p.key));
    points.erase(last, points.end());
  }
  if (points.size() < 2)
  {
    g.notes.push_back(fmt::format("`{}` is left out: no probe of {} completed.", c.name, p.key));
    return std::nullopt;
  }
  axis.lower = std::min(axis.lower, points.front().at);
  axis.upper = std::max(axis.upper, points.back().at);
  // The model's own packing is the densest its preparation gives: a porosity is fitted above it.
  if (p.off == OffValue::InitialPorosity)
    axis.lower = axis.off;
  // One probe run's uncertainty: measured from the seeds' spread when there is one; else that of
  // two independent packings (no credit for what the shared seed cancels).
  FeatureValues noise(nf, 0.0);
  for (std::size_t k = 0; k < nf; ++k)
    noise[k] = std::max(spread_dof[k] > 0 ? std::sqrt(spread_sum[k] / spread_dof[k]) : std::sqrt(2.0) * in.scatter[k],
                        resolution(k));
  g.signature_noise_measured = g.signature_noise_measured || *std::max_element(spread_dof.begin(), spread_dof.end()) > 0;
  for (Point& point : points)
  {
    std::vector<FeatureValues> variance(ns, FeatureValues(nf, 0.0));
    if (!point.runs.empty()) // not the model's own value
      for (std::size_t i = 0; i < ns; ++i)
        for (std::size_t k = 0; k < nf; ++k)
          variance[i][k] = point.runs[i][k] > 0 ? noise[k] * noise[k] / point.runs[i][k] : nan;
    axis.values.push_back(point.at);
    axis.change.push_back(std::move(point.change));
    axis.change_variance.push_back(std::move(variance));
    axis.scatter_excess.push_back(std::move(point.scatter_excess));
  }
  axis.run_sd = std::move(noise);
  return axis;
}

} // namespace

fs::path default_gap_model()
{
  return fs::path(SHEARBOX_RESOURCE_DIR) / "configs" / "calibration_160kPa_x3.toml";
}

fs::path default_gap_cache()
{
  if (const char* c = std::getenv("SHEARBOX_CACHE"); c && *c)
    return fs::path(c) / "gap";
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return fs::path(x) / "shearbox" / "gap";
  if (const char* h = std::getenv("HOME"); h && *h)
    return fs::path(h) / ".cache" / "shearbox" / "gap";
  return fs::temp_directory_path() / "shearbox-gap";
}

std::string beyond_the_candidates(const CandidateFit& fit, std::size_t unexplained)
{
  const double per_feature = fit.chi2 / double(std::max<std::size_t>(fit.observations, 1));
  if (per_feature <= 4.0)
    return {};
  return fmt::format(" But no candidate explains the lab: the best fit still leaves chi2 = {:.0f} over {} features "
                     "({} of them beyond 2 sigma, listed as unexplained), where a lab the model and its candidates "
                     "can make leaves about one a feature. Read the verdict as the direction of the gap, not its "
                     "cause: the lab's material or preparation is beyond what the candidates cover.",
                     fit.chi2, fit.observations, unexplained);
}

std::vector<std::string> notes_on_range(const CandidateFit& fit, const std::vector<const SignatureAxis*>& axes)
{
  std::vector<std::string> notes;
  for (std::size_t a = 0; a < axes.size() && a < fit.values.size(); ++a)
  {
    const SignatureAxis& x = *axes[a];
    const double v = fit.values[a], tolerance = 1e-6 * (x.upper - x.lower);
    const bool at_lower = v <= x.lower + tolerance && std::abs(x.lower - x.off) > tolerance;
    const bool at_upper = v >= x.upper - tolerance && std::abs(x.upper - x.off) > tolerance;
    if (at_lower || at_upper)
      notes.push_back(fmt::format("The fitted {} = {:.4g} is at the end of the range its candidate allows ([{:.4g}, "
                                  "{:.4g}]): the lab lies beyond what the signature covers, so the value is a "
                                  "bound, not an estimate, and the fit's linear picture is stretched.",
                                  x.key, v, x.lower, x.upper));
    else if (x.values.size() >= 2 && (v > x.values.back() + tolerance || v < x.values.front() - tolerance))
      notes.push_back(fmt::format("The fitted {} = {:.4g} lies beyond the probes ({:.4g} to {:.4g}): there the "
                                  "signature is extrapolated linearly, so the value is rough and the fit may owe "
                                  "part of its lead to the extrapolation.",
                                  x.key, v, x.values.front(), x.values.back()));
  }
  return notes;
}

const RankedEffect* choose_verdict(const std::vector<RankedEffect>& ranked, const CandidateFit& recalibration,
                                   bool has_dilation, double margin)
{
  const auto stands_out = [&](const RankedEffect& e) {
    const bool clearly = e.delta_bic <= -margin;
    const bool both = e.fit.chi2_stress <= recalibration.chi2_stress + 2.0 &&
                      (!has_dilation || e.fit.chi2_dilation <= recalibration.chi2_dilation + 2.0);
    return e.fit.name != "recalibration" && clearly && both;
  };
  const auto best = std::find_if(ranked.begin(), ranked.end(), stands_out);
  if (best == ranked.end())
    return nullptr;
  // A pair is named only when it beats each of its effects alone by more than the 2 BIC units
  // below which two models are not told apart (Kass & Raftery 1995); else the effect alone.
  if (best->fit.members.size() > 1)
    for (const RankedEffect& e : ranked)
      if (e.fit.members.size() == 1 && stands_out(e) && e.fit.bic <= best->fit.bic + parsimony &&
          std::find(best->fit.members.begin(), best->fit.members.end(), e.fit.name) != best->fit.members.end())
        return &e;
  return &*best;
}

std::vector<Observation> own_packing_observations(const std::vector<std::vector<FeatureValues>>& by_seed,
                                                  std::size_t k, const FeatureValues& scatter,
                                                  const FeatureValues& factor)
{
  const auto& specs = feature_specs();
  std::vector<Observation> out;
  for (std::size_t i = 0; i < by_seed.size(); ++i)
  {
    if (k >= by_seed[i].size())
      continue;
    for (std::size_t f = 0; f < specs.size(); ++f)
    {
      const double lab = by_seed[i][k][f];
      double sum = 0.0;
      std::size_t others = 0;
      for (std::size_t j = 0; j < by_seed[i].size(); ++j)
        if (j != k && std::isfinite(by_seed[i][j][f]))
        {
          sum += by_seed[i][j][f];
          ++others;
        }
      if (!specs[f].fitted || !std::isfinite(lab) || others == 0 || !(scatter[f] > 0.0))
        continue;
      const double sigma = std::sqrt(factor[f] * scatter[f] * scatter[f] * (1.0 + 1.0 / double(others)));
      out.push_back({i, f, lab, sum / double(others), sigma, factor[f]});
    }
  }
  return out;
}

std::vector<Observation> only_where_the_lab_is(std::vector<Observation> draw, const std::vector<Observation>& lab)
{
  draw.erase(std::remove_if(draw.begin(), draw.end(),
                            [&](const Observation& d)
                            {
                              return std::none_of(lab.begin(), lab.end(), [&](const Observation& l)
                                                  { return l.stress == d.stress && l.feature == d.feature; });
                            }),
             draw.end());
  return draw;
}

LabGroups group_lab_tests(const LabDataset& lab, const std::vector<double>& stresses, double shear_distance)
{
  LabGroups out{std::vector<std::vector<const LabTest*>>(stresses.size()), std::vector<double>(stresses.size(), shear_distance)};
  if (stresses.empty())
    return out;
  for (const auto& group : lab_stress_groups(lab))
  {
    const double mean = mean_normal_stress(group);
    std::size_t nearest = 0;
    for (std::size_t i = 1; i < stresses.size(); ++i)
      if (std::abs(mean - stresses[i]) < std::abs(mean - stresses[nearest]))
        nearest = i;
    for (const LabTest* t : group)
    {
      out.tests[nearest].push_back(t);
      if (t->has_curve)
        out.range[nearest] = std::min(out.range[nearest], t->shear_displacement.back() - t->shear_displacement.front());
    }
  }
  return out;
}

double verdict_margin(const std::vector<OwnPackingDraw>& draws)
{
  double margin = strong_evidence;
  for (const OwnPackingDraw& d : draws)
    if (std::isfinite(d.delta_bic))
      margin = std::max(margin, -d.delta_bic);
  return margin;
}

double new_packing_variance_factor(std::size_t dof)
{
  return dof > 3 ? double(dof) / double(dof - 2) : 3.0;
}

std::vector<const SignatureAxis*> axes_of_members(const std::map<std::string, std::vector<SignatureAxis>>& axes,
                                                  const std::vector<std::string>& members)
{
  std::vector<const SignatureAxis*> a;
  for (const auto& m : members)
    for (const SignatureAxis& x : axes.at(m))
      a.push_back(&x);
  return a;
}

std::vector<const SignatureAxis*> axes_of_fitted(const std::map<std::string, std::vector<SignatureAxis>>& axes,
                                                 const CandidateFit& fit)
{
  std::vector<const SignatureAxis*> a;
  for (const SignatureAxis* x : axes_of_members(axes, fit.members))
    if (std::find(fit.keys.begin(), fit.keys.end(), x->key) != fit.keys.end())
      a.push_back(x);
  return a;
}

std::vector<RankedEffect> rank_candidates(const std::vector<std::string>& names,
                                          const std::map<std::string, std::vector<SignatureAxis>>& axes,
                                          const std::vector<Observation>& observations)
{
  // recalibration, alone or last in a pair, re-fits the best subset of its parameters.
  const auto fit_of = [&](const std::vector<std::string>& members) {
    const std::string name = fmt::format("{}", fmt::join(members, "+"));
    const std::vector<const SignatureAxis*> a = axes_of_members(axes, members);
    if (members.back() != "recalibration")
      return fit_candidate(name, members, a, observations);
    return fit_nested_candidate(name, members, a, observations, a.size() - axes.at("recalibration").size());
  };
  std::vector<CandidateFit> fits;
  for (const std::string& name : names)
    fits.push_back(fit_of({name}));
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = a + 1; b < names.size(); ++b)
    {
      // recalibration goes second in a pair's name: "cohesion+recalibration".
      if (names[a] == "recalibration")
        fits.push_back(fit_of({names[b], names[a]}));
      else
        fits.push_back(fit_of({names[a], names[b]}));
    }
  const auto null = std::find_if(fits.begin(), fits.end(), [](const CandidateFit& f) { return f.name == "recalibration"; });
  const double null_bic = null == fits.end() ? nan : null->bic;
  double chi2_model_stress = 0.0, chi2_model_dilation = 0.0;
  const double chi2_model = gap_chi2({}, {}, observations, &chi2_model_stress, &chi2_model_dilation);
  const auto explained = [](double after, double before) { return before > 0 ? 1.0 - after / before : nan; };
  std::vector<RankedEffect> ranked;
  for (const CandidateFit& f : fits)
  {
    RankedEffect e;
    e.fit = f;
    e.delta_bic = f.bic - null_bic;
    e.explained_fraction = explained(f.chi2, chi2_model);
    e.explained_stress = explained(f.chi2_stress, chi2_model_stress);
    e.explained_dilation = explained(f.chi2_dilation, chi2_model_dilation);
    ranked.push_back(e);
  }
  std::sort(ranked.begin(), ranked.end(), [](const RankedEffect& a, const RankedEffect& b) { return a.fit.bic < b.fit.bic; });
  return ranked;
}

GapDiagnosis diagnose_gap(const GapOptions& o)
{
  const auto started = std::chrono::steady_clock::now();
  GapDiagnosis g;
  g.lab = read_lab_dataset(o.lab);
  g.notes = g.lab.notes;
  std::vector<Candidate> candidates =
    load_candidates(o.candidates.empty() ? default_candidates_path() : o.candidates);
  g.model_file = (o.model.empty() ? default_gap_model() : o.model).string();
  Parameters model = load_config(g.model_file);

  const double default_grain = mean_grain(model);
  // The model takes what the lab knows of its test; a known porosity is prepared, not diagnosed.
  const auto drop_candidate = [&](const std::string& name) {
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(), [&](const Candidate& c) { return c.name == name; }),
                     candidates.end());
  };
  double lab_scale = 1.0;
  bool lab_grain_known = false; // its diameters or its scale of the model's gradation
  for (const auto& [key, value] : g.lab.known)
  {
    if (key == "specimen.scale")
    {
      lab_scale = std::get<double>(value);
      lab_grain_known = true;
      continue;
    }
    if (key == "test.shear_velocity")
    {
      const double speed = std::get<double>(value), own = model.real("test.shear_velocity");
      if (speed < own)
      {
        // A lab test is quasi-static and so is the model at its own speed; at the lab's (a
        // millimetre a minute is 600 times slower than 0.01 m/s) no simulation would end.
        g.notes.push_back(fmt::format("The lab sheared at {:g} m/s; the model shears at its own {:g} m/s, which is "
                                      "quasi-static too (`shearbox info` prints its inertial number).", speed, own));
        continue;
      }
      // Faster than the model's own speed the model follows the lab (a simulation's data); beyond
      // what a shear box runs (at most some 10 mm/min) a unit slip is the likelier reading.
      if (speed > own)
        g.notes.push_back(fmt::format("The lab sheared at {:g} m/s ({:.4g} mm/min), faster than the model's {:g} m/s: "
                                      "the model shears at the lab's speed{}.", speed, 6e4 * speed, own,
                                      speed > 1e-3 ? "; a lab's shear box runs at 10 mm/min at most, so if this is "
                                                     "in mm/s or mm/min, give it in m/s" : ""));
    }
    if (key == "specimen.porosity")
    {
      model.set("specimen.porosity_control", std::string("friction"));
      model.set("specimen.generation_friction", 0.3);
      model.set("specimen.generation_rolling_friction", 0.25);
      // The grains grow in a cloud looser than the specimen is to be (the model's own cloud where
      // it is, as for any porosity below about 0.48).
      const double porosity = std::get<double>(value);
      if (model.real("specimen.generation_porosity") < porosity + 0.02)
        model.set("specimen.generation_porosity", std::min(0.9, porosity + 0.1));
      drop_candidate("density");
      g.notes.push_back(fmt::format("The lab's porosity ({}) is known: the model is prepared at it and "
                                    "`density` is not a candidate.", format_case_value(value)));
    }
    if (key == "box.gap")
    {
      drop_candidate("box_gap");
      g.notes.push_back(fmt::format("The lab's box gap ({} m) is known: the model runs with it and `box_gap` is "
                                    "not a candidate.", format_case_value(value)));
    }
    lab_grain_known = lab_grain_known || key == "specimen.diameter_min" || key == "specimen.diameter_max";
    model.set(key, value);
  }
  // The model runs at its own grain size (what it affords) unless the lab's grains are coarser:
  // with the lab's gradation, scaled up to that size.
  if (lab_grain_known && o.scale <= 0.0)
  {
    const double base = 0.5 * (model.real("specimen.diameter_min") + model.real("specimen.diameter_max"));
    // Rounded to 1e-6 so that 3 * d / d is 3 and the same model is the same signature.
    double scale = std::round(1e6 * std::max(lab_scale, default_grain / base)) / 1e6;
    const double largest = find_parameter("specimen.scale")->max;
    if (scale > largest)
    {
      g.notes.push_back(fmt::format("The lab's grains ({:.3f} mm mean) are so fine that the model's own size would "
                                    "take an up-scaling of {:.1f}; the model runs at the largest, {:g}, with grains "
                                    "finer than its own (more of them, a longer run).",
                                    1e3 * base * lab_scale, scale, largest));
      scale = largest;
    }
    model.set("specimen.scale", scale);
  }
  if (o.scale > 0.0)
    model.set("specimen.scale", o.scale);
  {
    Parameters lab_grains = model;
    lab_grains.set("specimen.scale", lab_scale);
    g.lab_grain = lab_grain_known ? mean_grain(lab_grains) : nan; // not made up where the lab does not say
  }
  g.model_grain = mean_grain(model);
  if (!lab_grain_known)
    g.notes.push_back(fmt::format("The lab does not give its grain size (dataset.toml's specimen.diameter_min/max or "
                                  "scale): the model's grains ({:.2f} mm mean) are compared with it as they are.",
                                  1e3 * g.model_grain));
  else if (std::abs(g.model_grain / g.lab_grain - 1.0) > 0.05)
    g.notes.push_back(fmt::format(
      "The model's grains ({:.2f} mm mean) are {:.1f} times the lab's ({:.2f} mm): up-scaled grains make the "
      "model stiffer, stronger and more dilatant (docs/validation_runs.md), and the diagnosis does not separate "
      "that from the model's own parameters; read `recalibration` with this in mind.",
      1e3 * g.model_grain, g.model_grain / g.lab_grain, 1e3 * g.lab_grain));

  double lab_end = 0.0;
  for (const LabTest& t : g.lab.tests)
    if (t.has_curve)
      lab_end = std::max(lab_end, t.shear_displacement.back() - t.shear_displacement.front());
  // Whole half millimetres, a curve that ends a hair beyond one not rounded up to the next.
  g.shear_distance = g.lab.envelope_only ? std::min(envelope_shear, o.max_shear)
                                         : std::min(o.max_shear, std::ceil(lab_end / 5e-4 - 0.02) * 5e-4);
  if (!g.lab.envelope_only && lab_end > o.max_shear + 1e-6)
    g.notes.push_back(fmt::format("The lab's tests shear up to {:.3g} mm; the model is compared over the first "
                                  "{:.3g} mm (--max-shear).", 1e3 * lab_end, 1e3 * g.shear_distance));
  model.set("test.shear_displacement", g.shear_distance);
  model.set("test.snapshot_displacements", std::vector<double>{0.0, g.shear_distance});
  model.validate();
  if (std::none_of(candidates.begin(), candidates.end(), [](const Candidate& c) { return c.name == "shape"; }))
    g.notes.push_back("`shape` (grains that are not spheres) is not weighed: the candidates file leaves it "
                      "out; rolling resistance, re-fitted by `recalibration`, stands in for it.");

  // Each stress is its tests' mean to 0.1 kPa (three digits below 10 kPa: 6.25 kPa), so that labs
  // whose servo held 39.98 and 40.02 kPa share a signature and a low stress keeps its name.
  const auto stress_groups = lab_stress_groups(g.lab);
  for (const auto& group : stress_groups)
  {
    const double mean = mean_normal_stress(group);
    const double unit = std::min(100.0, std::pow(10.0, std::floor(std::log10(mean)) - 2.0));
    g.stresses.push_back(unit * std::round(mean / unit));
    const double low = group.front()->normal_stress, high = group.back()->normal_stress;
    if (high > (1.0 + lab_replicate_tolerance) * low) // replicates, each within 2 % of the next, spread wider than that
      g.notes.push_back(fmt::format("the {} tests at {:.4g} to {:.4g} kPa are read as replicates of one normal "
                                    "stress, {:.4g} kPa (each is within 2 % of the next)",
                                    group.size(), low / 1e3, high / 1e3, g.stresses.back() / 1e3));
  }
  const std::size_t ns = g.stresses.size();
  // Held out: every other interior stress (the middle one of three); the higher of two.
  g.held_out.assign(ns, false);
  if (ns == 2)
    g.held_out[1] = true;
  for (std::size_t i = 1; i + 1 < ns; i += 2)
    g.held_out[i] = true;

  std::vector<std::string> read_at; // what the diagnosis read, said before anything runs
  for (std::size_t i = 0; i < ns; ++i)
    read_at.push_back(fmt::format("{:g} kPa{}{}", g.stresses[i] / 1e3,
                                  stress_groups[i].size() > 1 ? fmt::format(" ({} tests)", stress_groups[i].size()) : "",
                                  g.held_out[i] ? " held out" : ""));
  say(o, fmt::format("lab: {} {} at {}; compared over {:g} mm", g.lab.tests.size(),
                     g.lab.envelope_only ? "envelope points" : "tests", fmt::join(read_at, ", "), 1e3 * g.shear_distance));
  SignatureRequest request{model, g.stresses, o.seeds, o.probe_seeds, candidates};
  g.signature_dir = o.cache / signature_key(request);
  g.seeds = o.seeds.size();
  g.probe_seeds = request.probe_seed_list().size();
  say(o, fmt::format("signature: {} in {}", g.lab.envelope_only ? "envelope points" : "curves", g.signature_dir.string()));
  const std::vector<StudyCase> cases = prepare_signature_study(request, g.signature_dir);
  if (o.prepare_only)
    return g;
  run_cases(o, g.signature_dir, cases);
  if (o.stop && o.stop->load())
    throw GapInterrupted("interrupted while the signature ran; run the same command again to continue");
  const SignatureRuns runs = read_signature_runs(request, g.signature_dir);

  // The compared range at each stress: the lab's own shear, at most the model's.
  const LabGroups groups = group_lab_tests(g.lab, g.stresses, g.shear_distance);
  std::vector<double> range = groups.range;
  const std::vector<std::vector<const LabTest*>>& lab_at = groups.tests;
  std::vector<FeatureValues> lab_features(ns), model_mean(ns);
  std::vector<std::vector<FeatureValues>> baseline_by_seed(ns); // every seed, NaN where it failed
  std::vector<std::size_t> seeds_run(ns, 0);                    // of them, the completed ones
  g.curves.resize(ns);
  for (std::size_t i = 0; i < ns; ++i)
  {
    g.curves[i].normal_stress = g.stresses[i];
    std::vector<FeatureValues> rows;
    for (const LabTest* t : lab_at[i])
    {
      if (t->has_curve)
      {
        ShearCurve c{t->shear_displacement, t->shear_stress, t->vertical_displacement, t->normal_stress};
        rows.push_back(curve_features(c, range[i]));
        g.curves[i].lab.push_back(std::move(c));
      }
      else
        rows.push_back(envelope_point_features(t->normal_stress, t->peak_shear_stress, t->residual_shear_stress));
    }
    lab_features[i] = mean_of(rows);
    std::vector<std::string> failed;
    for (std::size_t k = 0; k < runs.baseline[i].size(); ++k)
    {
      const SimulatedTest& t = runs.baseline[i][k];
      if (!t.ok())
      {
        failed.push_back(fmt::format("seed {}: {}", o.seeds[k], t.error));
        baseline_by_seed[i].emplace_back(feature_specs().size(), nan);
        continue;
      }
      baseline_by_seed[i].push_back(curve_features(shear_curve(t.curve), range[i]));
      ++seeds_run[i];
    }
    if (seeds_run[i] < std::min<std::size_t>(2, o.seeds.size()) || !runs.baseline[i].front().ok())
      throw SimulationError(fmt::format("the model as it is did not run at {} kPa ({}); see {}", g.stresses[i] / 1e3,
                                        fmt::join(failed, "; "), (g.signature_dir / "cases" / "baseline").string()));
    model_mean[i] = mean_of(baseline_by_seed[i]); // a failed seed's NaN row counts nowhere
    g.curves[i].before = runs.baseline[i].front().curve;
  }

  // The replicate scatter of each feature, pooled over the stresses.
  const auto& specs = feature_specs();
  const std::size_t nf = specs.size();
  FeatureValues scatter(nf, 0.0);
  FeatureValues packing_variance_factor(nf, new_packing_variance_factor(0));
  for (std::size_t k = 0; k < nf; ++k)
  {
    double sum = 0.0;
    std::size_t dof = 0;
    for (std::size_t i = 0; i < ns; ++i)
      for (const FeatureValues& r : baseline_by_seed[i])
        if (std::isfinite(r[k]) && std::isfinite(model_mean[i][k]))
        {
          sum += (r[k] - model_mean[i][k]) * (r[k] - model_mean[i][k]);
          ++dof;
        }
    dof = dof > ns ? dof - ns : 0;
    scatter[k] = dof ? std::sqrt(sum / double(dof)) : 0.0;
    packing_variance_factor[k] = new_packing_variance_factor(dof);
    if (specs[k].name == "initial_stiffness")
    {
      double level = 0.0;
      for (std::size_t i = 0; i < ns; ++i)
        level += std::isfinite(model_mean[i][k]) ? std::abs(model_mean[i][k]) / double(ns) : 0.0;
      scatter[k] = std::max(scatter[k], 0.05 * level);
    }
    scatter[k] = std::max(scatter[k], resolution(k));
  }
  const auto reading_variance_of = [&](std::size_t i, std::size_t k) {
    const double n_lab = double(std::max<std::size_t>(lab_at[i].size(), 1));
    const double lab_part = lab_sigma(k, lab_features[i], g.stresses[i], range[i], g.lab.uncertainty);
    return lab_part * lab_part / n_lab;
  };
  const auto sigma_of = [&](std::size_t i, std::size_t k, double model_runs) {
    const double n_lab = double(std::max<std::size_t>(lab_at[i].size(), 1));
    return std::sqrt(packing_variance_factor[k] * scatter[k] * scatter[k] * (1.0 / n_lab + 1.0 / model_runs) +
                     reading_variance_of(i, k));
  };
  // A packing's departures on the features at one stress go together (docs/gap.md).
  const auto correlation =
    std::make_shared<const PackingCorrelation>(packing_correlation(baseline_by_seed, model_mean, scatter));
  g.packing_correlation = *correlation;

  // The verdict is fitted to every stress (the more stresses, the better an effect's dependence on
  // the normal stress tells it from a re-fit); its magnitude is fitted again without the held-out
  // ones for the check of how far the gap shrinks.
  std::vector<Observation> observations, check_observations;
  bool any_gap = false;
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t k = 0; k < nf; ++k)
    {
      if (!std::isfinite(lab_features[i][k]) || !std::isfinite(model_mean[i][k]))
        continue;
      FeatureGap f{g.stresses[i], specs[k].name, lab_features[i][k], model_mean[i][k],
                   sigma_of(i, k, double(seeds_run[i])), !g.held_out[i], false};
      f.significant = std::abs(f.difference()) > significance * f.sigma;
      any_gap = any_gap || (f.significant && specs[k].fitted);
      g.features.push_back(f);
      if (!specs[k].fitted)
        continue;
      const double n_lab = double(std::max<std::size_t>(lab_at[i].size(), 1));
      observations.push_back({i, k, f.lab, f.sim, f.sigma, packing_variance_factor[k] / n_lab,
                              reading_variance_of(i, k), correlation});
      if (!g.held_out[i])
        check_observations.push_back(observations.back());
    }

  g.envelopes = {envelope_of(g.stresses, lab_features, "peak_stress_ratio"),
                 envelope_of(g.stresses, model_mean, "peak_stress_ratio"),
                 envelope_of(g.stresses, lab_features, "residual_stress_ratio"),
                 envelope_of(g.stresses, model_mean, "residual_stress_ratio")};

  // One axis per candidate parameter (signature_axis); a candidate with a parameter no probe
  // reached is left out whole.
  std::map<std::string, std::vector<SignatureAxis>> axes;
  double baseline_porosity = 0.0; // over the runs the probes are compared with
  {
    std::size_t n = 0;
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < g.probe_seeds; ++j)
        if (runs.baseline[i][j].ok())
        {
          baseline_porosity += runs.baseline[i][j].initial_porosity;
          ++n;
        }
    baseline_porosity /= double(n); // at least seed one at every stress ran (checked above)
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < runs.baseline[i].size(); ++j)
        if (!runs.baseline[i][j].warnings.empty())
          g.notes.push_back(fmt::format("The model's run at {} kPa on seed {} warned: {}.", g.stresses[i] / 1e3,
                                        o.seeds[j], on_one_line(runs.baseline[i][j].warnings)));
  }
  const AxisInputs inputs{candidates, model, runs, range, baseline_by_seed, scatter, o.seeds, baseline_porosity};
  for (std::size_t ci = 0; ci < candidates.size(); ++ci)
  {
    std::vector<SignatureAxis> list;
    for (std::size_t pi = 0; pi < candidates[ci].parameters.size(); ++pi)
    {
      std::optional<SignatureAxis> axis = signature_axis(inputs, ci, pi, g);
      if (!axis)
        break;
      list.push_back(std::move(*axis));
    }
    if (!list.empty() && list.size() == candidates[ci].parameters.size())
      axes[candidates[ci].name] = std::move(list);
  }
  for (const auto& [name, list] : axes)
    g.signature.insert(g.signature.end(), list.begin(), list.end());
  g.scatter = scatter;
  if (!axes.count("recalibration"))
    throw SimulationError("no probe of the null candidate `recalibration` completed; the diagnosis cannot weigh "
                          "an effect against a re-fit");

  // Fit every candidate, and every pair of them.
  double chi2_model_stress = 0.0, chi2_model_dilation = 0.0;
  (void)gap_chi2({}, {}, observations, &chi2_model_stress, &chi2_model_dilation);
  std::vector<std::string> names;
  for (const Candidate& c : candidates)
    if (axes.count(c.name))
      names.push_back(c.name);
  const auto axes_of = [&](const std::vector<std::string>& members) { return axes_of_members(axes, members); };
  const auto axes_of_fit = [&](const CandidateFit& f) { return axes_of_fitted(axes, f); };
  say(o, fmt::format("fitting {} candidates and their pairs to {} observations", names.size(), observations.size()));
  g.effects = rank_candidates(names, axes, observations);
  const CandidateFit recal = null_candidate(g.effects).fit;

  // The null calibration: each of the model's own seeds taken for the lab. A packing of the model
  // itself that one effect fits clearly better than a re-fit does says that the signature reads
  // packing scatter as that effect, so a lab's verdict must beat the re-fit by more than that.
  // (The seed is part of the scatter and of the signature it is judged by, so the draws are
  // milder than an unseen packing's: the margin is a lower bound of what would be needed.)
  if (baseline_by_seed.front().size() >= 2)
    for (std::size_t k = 0; k < baseline_by_seed.front().size(); ++k)
    {
      // Only what the lab has (peak points give one or two features a stress): the margin is for
      // the lab's own problem, not a richer one.
      std::vector<Observation> own = only_where_the_lab_is(
        own_packing_observations(baseline_by_seed, k, scatter, packing_variance_factor), observations);
      for (Observation& x : own) // a packing of the model, read without noise
        x.correlation = correlation;
      if (own.empty())
        continue;
      // What the verdict's rule would name at no margin at all, and by how much it leads.
      const std::vector<RankedEffect> ranked = rank_candidates(names, axes, own);
      double own_dilation = 0.0;
      (void)gap_chi2({}, {}, own, nullptr, &own_dilation);
      const RankedEffect* named = choose_verdict(ranked, null_candidate(ranked).fit, own_dilation > 0.0, 0.0);
      g.own_packing_draws.push_back(named ? OwnPackingDraw{o.seeds[k], named->fit.name, named->delta_bic}
                                          : OwnPackingDraw{o.seeds[k], "", nan});
    }
  g.verdict_margin = verdict_margin(g.own_packing_draws);

  // The verdict: an effect only when it beats the re-fit clearly, and on both curves.
  const bool has_dilation = chi2_model_dilation > 0.0;
  const RankedEffect* chosen = choose_verdict(g.effects, recal, has_dilation, g.verdict_margin);
  const RankedEffect* usual = choose_verdict(g.effects, recal, has_dilation, strong_evidence);
  g.verdict_at_usual_margin = !any_gap ? "none" : usual ? usual->fit.name : "recalibration";
  if (any_gap && usual != chosen)
  {
    std::vector<std::string> draws;
    for (const OwnPackingDraw& d : g.own_packing_draws)
      if (!d.best.empty())
        draws.push_back(fmt::format("seed {} favoured {} by {:.1f}", d.seed, d.best, -d.delta_bic));
    g.notes.push_back(fmt::format("At the usual margin of {} BIC units the verdict would have been {} ({:.1f}); but "
                                  "diagnosed as if it were the lab, the model's own packings ({}) show that packing "
                                  "scatter alone goes that far, so the margin was {:.1f}.",
                                  strong_evidence, usual->fit.name, usual->delta_bic, fmt::join(draws, ", "),
                                  g.verdict_margin));
  }
  if (!chosen)
    chosen = &null_candidate(g.effects);
  if (!any_gap)
  {
    g.verdict = "none";
    g.verdict_text = "No gap beyond the scatter: every fitted feature of the model is within two standard deviations "
                     "of the lab's at the fitted normal stresses.";
  }
  else
  {
    g.verdict = chosen->fit.name;
    for (std::string& note : notes_on_range(chosen->fit, axes_of_fit(chosen->fit)))
      g.notes.push_back(std::move(note));
    std::vector<std::string> values;
    for (std::size_t a = 0; a < chosen->fit.keys.size(); ++a)
      values.push_back(fmt::format("{} = {:.4g}", chosen->fit.keys[a], chosen->fit.values[a]));
    for (const SignatureAxis* x : axes_of(chosen->fit.members))
      if (std::find(chosen->fit.keys.begin(), chosen->fit.keys.end(), x->key) == chosen->fit.keys.end())
        values.push_back(fmt::format("{} kept at the model's {:.4g}", x->key, x->off));
    g.verdict_text =
      g.verdict == "recalibration"
        ? fmt::format("Re-calibration suffices: re-fitting the model's own parameters ({}) explains the gap as well "
                      "as any unmodelled effect (no effect wins by a BIC margin of {:.3g}, on both curves).",
                      fmt::join(values, ", "), g.verdict_margin)
        : fmt::format("The gap is attributed to {} ({}): it explains {:.0f} % of the gap, "
                      "{:.1f} BIC units better than re-fitting the model's own parameters.",
                      g.verdict, fmt::join(values, ", "), 100.0 * chosen->explained_fraction, -chosen->delta_bic);
  }
  // The verdict first, the rest by BIC.
  const RankedEffect verdict_effect = *chosen;
  g.effects.erase(std::remove_if(g.effects.begin(), g.effects.end(),
                                 [&](const RankedEffect& e) { return e.fit.name == verdict_effect.fit.name; }),
                  g.effects.end());
  g.effects.insert(g.effects.begin(), verdict_effect);

  // What the verdict leaves unexplained.
  {
    const std::vector<const SignatureAxis*> a = axes_of_fit(verdict_effect.fit);
    for (const Observation& ob : observations)
    {
      const double chi = gap_chi2(a, verdict_effect.fit.values, {ob});
      if (std::sqrt(chi) > significance)
        g.unexplained.push_back(fmt::format("{} at {} kPa ({:.1f} sigma after the fit)", specs[ob.feature].name,
                                            g.stresses[ob.stress] / 1e3, std::sqrt(chi)));
    }
  }

  if (g.verdict != "none")
  {
    const std::string beyond = beyond_the_candidates(verdict_effect.fit, g.unexplained.size());
    g.beyond_candidates = !beyond.empty();
    g.verdict_text += beyond;
  }

  // How far it shrinks: the held-out stresses, before and after, same packing seed.
  // Over the held-out stresses that `with` has a curve at (the same set before and after).
  const auto held_out_gap = [&](const std::vector<std::vector<CurvePoint>>& curves, std::vector<FeatureGap>& out,
                                const std::vector<std::vector<CurvePoint>>& with) {
    out.clear();
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < ns; ++i)
    {
      if (!g.held_out[i] || curves[i].empty() || with[i].empty())
        continue;
      const FeatureValues f = curve_features(shear_curve(curves[i]), range[i]);
      for (std::size_t k = 0; k < nf; ++k)
      {
        if (!specs[k].fitted || !std::isfinite(f[k]) || !std::isfinite(lab_features[i][k]))
          continue;
        FeatureGap x{g.stresses[i], specs[k].name, lab_features[i][k], f[k], sigma_of(i, k, 1.0), false, false};
        x.significant = std::abs(x.difference()) > significance * x.sigma;
        sum += (x.difference() / x.sigma) * (x.difference() / x.sigma);
        ++n;
        out.push_back(x);
      }
    }
    return n ? std::sqrt(sum / double(n)) : nan;
  };
  std::vector<std::vector<CurvePoint>> before(ns);
  for (std::size_t i = 0; i < ns; ++i)
    before[i] = g.curves[i].before;
  g.gap_before = held_out_gap(before, g.held_out_before, before);
  // The check: the verdict's parameters fitted again without the held-out stresses, and the model
  // re-run at those values, so that the held-out gap measures a prediction, not a fit.
  g.check_fit = fit_candidate(verdict_effect.fit.name, verdict_effect.fit.members, axes_of_fit(verdict_effect.fit),
                              check_observations);
  if (g.verdict != "none" && o.rerun)
  {
    RerunCase c{g.verdict, {}};
    for (const auto& m : verdict_effect.fit.members)
      for (const Candidate& cand : candidates)
        if (cand.name == m)
          c.overrides.insert(c.overrides.end(), cand.set.begin(), cand.set.end());
    for (std::size_t a = 0; a < g.check_fit.keys.size(); ++a)
      c.overrides.emplace_back(g.check_fit.keys[a], g.check_fit.values[a]);
    say(o, fmt::format("re-running the model with {} at the values fitted without the held-out stresses", g.verdict));
    const RerunResult rerun_result = rerun(o, g.signature_dir, c, g.stresses, g.held_out, o.seeds.front());
    const auto& after = rerun_result.curves;
    if (o.stop && o.stop->load())
      throw GapInterrupted("interrupted while the re-run ran; run the same command again to continue");
    for (std::size_t i = 0; i < ns; ++i)
    {
      g.curves[i].after = after[i];
      if (after[i].empty() && (!o.rerun_held_out_only || g.held_out[i]))
        g.notes.push_back(fmt::format("The re-run at {} kPa did not complete ({}; its case is in {}){}.",
                                      g.stresses[i] / 1e3,
                                      rerun_result.errors[i].empty() ? "it left no record" : rerun_result.errors[i],
                                      (o.out / "rerun").string(),
                                      g.held_out[i] ? ": the gap before and after leaves that stress out" : ""));
      if (!rerun_result.warnings[i].empty())
        g.notes.push_back(fmt::format("The re-run at {} kPa warned: {}.", g.stresses[i] / 1e3,
                                      on_one_line(rerun_result.warnings[i])));
    }
    g.gap_after = held_out_gap(after, g.held_out_after, after);
    if (std::isfinite(g.gap_after)) // before over the same stresses as after; else as it was
      g.gap_before = held_out_gap(before, g.held_out_before, after);
    g.reran = true;
  }
  g.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return g;
}
} // namespace shearbox

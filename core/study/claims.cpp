#include "study/claims.hpp"

#include "io/results_file.hpp"
#include "study/snapshot_measures.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>
#include <numeric>

namespace shearbox
{
namespace
{
std::vector<const CaseResult*> figure(const std::vector<CaseResult>& cases, const std::string& name)
{
  std::vector<const CaseResult*> out;
  for (const CaseResult& c : cases)
    if (c.figure == name && c.complete())
      out.push_back(&c);
  return out;
}

const CurveSummary& summary(const CaseResult* c) { return c->record->summary; }
double softening(const CaseResult* c) { return summary(c).peak_stress_ratio - summary(c).residual_stress_ratio; }

/// A difference between single runs counts beyond this (two standard deviations of a difference).
double single(double s) { return 2.0 * std::sqrt(2.0) * s; }
/// ... and between means of n1 and n2 runs.
double means(double s, std::size_t n1, std::size_t n2) { return 2.0 * s * std::sqrt(1.0 / double(n1) + 1.0 / double(n2)); }

double mean_of(const std::vector<const CaseResult*>& g, double (*metric)(const CaseResult*))
{
  double sum = 0.0;
  for (const CaseResult* c : g)
    sum += metric(c);
  return g.empty() ? std::nan("") : sum / double(g.size());
}

double peak(const CaseResult* c) { return summary(c).peak_stress_ratio; }
double residual(const CaseResult* c) { return summary(c).residual_stress_ratio; }
double contraction(const CaseResult* c) { return summary(c).max_contraction; }
double final_dilation(const CaseResult* c) { return summary(c).final_vertical_displacement; }
double peak_at(const CaseResult* c) { return summary(c).peak_displacement; }
double grain_scale(const CaseResult* c) { return as_number(c->value("specimen.scale")); }

/// A case whose curve numbers are the means over `runs` (the replicates of one setting: its packing
/// seeds), with the first run's settings; the run itself where there is one.
const CaseResult* mean_case(const std::vector<const CaseResult*>& runs, std::deque<CaseResult>& store)
{
  if (runs.size() == 1)
    return runs.front();
  CaseResult& m = store.emplace_back(*runs.front());
  m.curve.clear(); // a mean of curves is no curve: what needs one reads the runs
  CurveSummary& a = m.record->summary;
  a = {};
  a.has_shear = true;
  for (const CaseResult* c : runs)
  {
    const CurveSummary& x = summary(c);
    const double w = 1.0 / double(runs.size());
    a.peak_stress_ratio += w * x.peak_stress_ratio;
    a.peak_shear_stress += w * x.peak_shear_stress;
    a.peak_displacement += w * x.peak_displacement;
    a.residual_stress_ratio += w * x.residual_stress_ratio;
    a.residual_shear_stress += w * x.residual_shear_stress;
    a.final_vertical_displacement += w * x.final_vertical_displacement;
    a.max_contraction += w * x.max_contraction;
    a.max_dilation += w * x.max_dilation;
    a.max_dilation_rate += w * x.max_dilation_rate;
    a.initial_porosity += w * x.initial_porosity;
    a.mean_normal_stress += w * x.mean_normal_stress;
  }
  return &m;
}

/// The cases of a sweep, one per value of `key` in its order; replicates at one value (packing
/// seeds) as their mean, so that a trend is read across values, never between seeds of one. The
/// limits stay those of single runs, which for means is on the safe side.
struct Sweep : std::vector<std::pair<double, const CaseResult*>>
{
  std::vector<std::vector<const CaseResult*>> runs; ///< each value's replicates
  std::deque<CaseResult> means;                     ///< what the pairs point to where a value has several
  Sweep() = default;
  Sweep(const Sweep&) = delete; // the pairs point into `means`
  Sweep(Sweep&&) = default;
};

Sweep sweep(const std::vector<const CaseResult*>& g, const std::string& key)
{
  std::map<double, std::vector<const CaseResult*>> at;
  for (const CaseResult* c : g)
    at[as_number(c->value(key))].push_back(c);
  Sweep out;
  for (auto& [x, runs] : at)
  {
    out.emplace_back(x, mean_case(runs, out.means));
    out.runs.push_back(std::move(runs));
  }
  return out;
}

/// Rises from the first to the last value by more than `threshold`, never falling by more than it.
bool grows(const std::vector<double>& y, double threshold)
{
  if (y.size() < 2 || !(y.back() - y.front() > threshold))
    return false;
  for (std::size_t k = 1; k < y.size(); ++k)
    if (y[k] < y[k - 1] - threshold)
      return false;
  return true;
}

double spread(const std::vector<double>& y)
{
  return y.empty() ? 0.0 : *std::max_element(y.begin(), y.end()) - *std::min_element(y.begin(), y.end());
}

std::vector<double> values(const std::vector<std::pair<double, const CaseResult*>>& s, double (*metric)(const CaseResult*))
{
  std::vector<double> y;
  for (const auto& [x, c] : s)
    y.push_back(metric(c));
  return y;
}

struct Judge
{
  ClaimVerdict v;
  bool all = true;
  void part(bool held, const std::string& what)
  {
    v.findings.push_back(fmt::format("{}: {}", held ? "yes" : "no", what));
    all = all && held;
  }
  void evidence(const std::string& name, double value) { v.evidence.emplace_back(name, value); }
  /// A finding that is no part of the criterion (empty: none).
  void note(const std::string& text)
  {
    if (!text.empty())
      v.findings.push_back(text);
  }
  ClaimVerdict done()
  {
    v.verdict = all ? "holds" : "does not hold";
    return v;
  }
  ClaimVerdict not_run(const std::string& why)
  {
    v.verdict = "not run";
    v.findings.push_back(why);
    return v;
  }
};

std::map<double, std::vector<const CaseResult*>> by_stress(const std::vector<const CaseResult*>& g)
{
  std::map<double, std::vector<const CaseResult*>> out;
  for (const CaseResult* c : g)
    out[as_number(c->value("test.normal_stress"))].push_back(c);
  return out;
}

std::string kpa(double pa) { return fmt::format("{:g} kPa", pa / 1e3); }

/// The grain scales (specimen.scale) of the cases, ascending, each once.
std::vector<double> scales_of(const std::vector<const CaseResult*>& g)
{
  std::vector<double> out;
  for (const CaseResult* c : g)
    if (std::find(out.begin(), out.end(), grain_scale(c)) == out.end())
      out.push_back(grain_scale(c));
  std::sort(out.begin(), out.end());
  return out;
}

/// What a claim's criterion adds where its cases are all up-scaled (nothing where one is at real
/// size or there are none): their verdict is a proxy for the reference's, which the up-scaling
/// can turn.
std::string proxy_text(const std::vector<const CaseResult*>& g)
{
  const std::vector<double> scales = scales_of(g);
  if (scales.empty() || scales.front() <= 1.0)
    return {};
  return fmt::format(" Judged here on grains up-scaled {}, where the reference's are real size: a proxy, since "
                     "up-scaled grains are stiffer, stronger and scatter more, and can turn the verdict.",
                     scales_text(scales));
}

/// The limits a figure's cases are judged by: the replicate scatter of the calibration cases at
/// their grain scale, where there are such replicates; else that of every scale, with a note that
/// says so (the scatter, and so what counts as a trend, depends on the grain scale). Cases at two
/// scales in one figure make no trend: `mixed` says why.
struct ScaleLimits
{
  Scatter scatter;
  std::string note, mixed;
};

/// Why the calibration's means cannot be taken (cases at two or more grain scales); empty if they can.
std::string mixed_calibration(const std::vector<CaseResult>& cases)
{
  const std::vector<double> scales = scales_of(figure(cases, "5"));
  return scales.size() < 2 ? std::string()
                           : fmt::format("the calibration cases are at two or more grain scales ({}): their means would "
                                         "mix scales; run each scale's study into its own folder",
                                         scales_text(scales));
}

ScaleLimits scale_limits(const std::vector<CaseResult>& cases, const std::vector<const CaseResult*>& g, const Scatter& all,
                         const std::string& what)
{
  ScaleLimits out{all, {}, {}};
  const std::vector<double> judged = scales_of(g);
  if (judged.size() > 1)
    out.mixed = fmt::format("{} are at two or more grain scales ({}): a trend across them would mix scales; run each "
                            "scale's study into its own folder",
                            what, scales_text(judged));
  else if (judged.size() == 1 && judged != all.scales)
  {
    if (const Scatter own = replicate_scatter(cases, judged.front()); own.replicate_groups > 0)
      out.scatter = own;
    else if (all.replicate_groups > 0)
      out.note = fmt::format("note: no calibration replicates at {}: the limits come from the replicate scatter at {}, "
                             "which need not be that of {}",
                             scales_text(judged), scales_text(all.scales), scales_text(judged));
  }
  return out;
}
} // namespace

Scatter replicate_scatter(const std::vector<CaseResult>& cases, std::optional<double> scale)
{
  Scatter s;
  struct Sum
  {
    double variance = 0.0;
    int groups = 0;
  };
  std::map<std::string, Sum> sums;
  // Seeds are replicates only at one stress and one grain scale: up-scaled grains scatter more.
  std::map<std::pair<double, double>, std::vector<const CaseResult*>> groups;
  for (const CaseResult* c : figure(cases, "5"))
    if (!scale || grain_scale(c) == *scale)
      groups[{as_number(c->value("test.normal_stress")), grain_scale(c)}].push_back(c);
  for (const auto& [place, g] : groups)
  {
    if (g.size() < 2)
      continue;
    ++s.replicate_groups;
    if (std::find(s.scales.begin(), s.scales.end(), place.second) == s.scales.end())
      s.scales.push_back(place.second);
    const auto add = [&](const char* name, double (*metric)(const CaseResult*))
    {
      const double m = mean_of(g, metric);
      double v = 0.0;
      for (const CaseResult* c : g)
        v += (metric(c) - m) * (metric(c) - m);
      sums[name].variance += v / double(g.size() - 1);
      ++sums[name].groups;
    };
    add("peak", peak);
    add("residual", residual);
    add("softening", softening);
    add("peak_displacement", peak_at);
    add("contraction", contraction);
    add("dilation", final_dilation);
    add("dilation_rate", [](const CaseResult* c) { return summary(c).max_dilation_rate; });
  }
  const auto pooled = [&](const char* name) { return sums[name].groups > 0 ? std::sqrt(sums[name].variance / sums[name].groups) : 0.0; };
  s.peak = pooled("peak");
  s.residual = pooled("residual");
  s.softening = pooled("softening");
  s.peak_displacement = pooled("peak_displacement");
  s.contraction = pooled("contraction");
  s.dilation = pooled("dilation");
  s.dilation_rate = pooled("dilation_rate");
  std::sort(s.scales.begin(), s.scales.end());
  return s;
}

std::string scales_text(const std::vector<double>& scales)
{
  std::string out;
  for (const double x : scales)
    out += fmt::format("{}x{:g}", out.empty() ? "" : ", ", x);
  return out;
}

double stress_ratio_fluctuation(const std::vector<CurvePoint>& curve)
{
  // Over the shear beyond 0.5 mm (the elastic rise is a trend, not a fluctuation).
  std::vector<double> x, r;
  for (const CurvePoint& p : curve)
    if (p.shear_displacement > 0.5e-3 && p.normal_stress > 0)
      x.push_back(p.shear_displacement), r.push_back(p.shear_stress / p.normal_stress);
  if (x.size() < 5)
    return 0.0;
  double sum = 0.0;
  std::size_t lo = 0, hi = 0;
  double window = 0.0, squares = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
  {
    while (hi < x.size() && x[hi] <= x[k] + 0.5e-3)
      window += r[hi++];
    while (x[lo] < x[k] - 0.5e-3)
      window -= r[lo++];
    const double mean = window / double(hi - lo);
    squares += (r[k] - mean) * (r[k] - mean);
    sum += 1.0;
  }
  return std::sqrt(squares / sum);
}

EnvelopeFit fit_envelope(const std::vector<std::pair<double, double>>& points)
{
  EnvelopeFit f;
  f.points = static_cast<int>(points.size());
  if (points.size() < 2)
    return f;
  const double n = double(points.size());
  double sx = 0, sy = 0;
  for (const auto& [x, y] : points)
    sx += x, sy += y;
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (const auto& [x, y] : points)
    sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my);
  if (!(sxx > 0))
    return f;
  const double slope = sxy / sxx, intercept = my - slope * mx;
  f.cohesion = intercept;
  f.friction_angle = std::atan(slope) * 180.0 / std::numbers::pi;
  if (points.size() > 2)
  {
    double ss = 0;
    for (const auto& [x, y] : points)
      ss += (y - intercept - slope * x) * (y - intercept - slope * x);
    const double s2 = ss / (n - 2.0);
    const double slope_error = std::sqrt(s2 / sxx);
    f.cohesion_error = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
    f.friction_angle_error = slope_error / (1.0 + slope * slope) * 180.0 / std::numbers::pi;
  }
  return f;
}

namespace
{
ClaimVerdict claim_1_2(int claim, const std::vector<CaseResult>& cases, const std::vector<LabPeak>& lab, const Scatter& s)
{
  Judge j;
  j.v.claim = claim;
  const auto groups = by_stress(figure(cases, "5"));
  if (const std::string mixed = mixed_calibration(cases); !mixed.empty())
    return j.not_run(mixed);
  if (claim == 1)
  {
    j.v.statement = "The calibrated model (mu 0.3, mu_r 0.25, n 0.41) follows the 160 kPa lab peak and residual.";
    j.v.criterion = "The mean peak tau/sigma_n of the 160 kPa calibration cases lies within 0.05 (about 2 degrees of "
                    "friction angle) or two standard errors of the replicates, whichever is larger, of the lab peak "
                    "(8 kPa + sigma tan 35 deg = 120 kPa, 0.75). The lab's residual and its curve are not known as "
                    "numbers, so the path and the residual are not judged.";
    const auto it = groups.find(160e3);
    const auto anchor = lab_peak_at(lab, 160e3);
    if (it == groups.end() || !anchor)
      return j.not_run("no complete 160 kPa calibration case (figure 5), or no lab peak at 160 kPa");
    if (s.replicate_groups == 0)
      return j.not_run(fmt::format("no replicates: the 160 kPa peak is {:.3f} against the lab's {:.3f}, but without two "
                                   "packings at one stress the scatter is not known",
                                   mean_of(it->second, peak), anchor->peak_shear_stress / anchor->normal_stress));
    const double m = mean_of(it->second, peak), target = anchor->peak_shear_stress / anchor->normal_stress;
    const double tolerance = std::max(0.05, 2.0 * s.peak / std::sqrt(double(it->second.size())));
    j.evidence("model_peak_ratio_160kPa", m);
    j.evidence("lab_peak_ratio_160kPa", target);
    j.evidence("tolerance", tolerance);
    j.evidence("model_residual_ratio_160kPa", mean_of(it->second, residual));
    j.part(std::abs(m - target) <= tolerance, fmt::format("peak {:.3f} against the lab's {:.3f} (within {:.3f})", m, target, tolerance));
    return j.done();
  }
  j.v.statement = "At 40 and 80 kPa the model underestimates the lab peak; residuals are reproduced at all three stresses.";
  j.v.criterion = "At 40 and 80 kPa the mean peak tau/sigma_n of the calibration cases is below the lab peak (0.90, 0.80) "
                  "by more than two standard errors of the replicates. The residual part is not judged: the lab "
                  "residuals are not known as numbers.";
  if (s.replicate_groups == 0)
    return j.not_run("no replicates: without two packings at one stress the scatter is not known");
  int judged = 0;
  for (const double stress : {40e3, 80e3})
  {
    const auto it = groups.find(stress);
    const auto anchor = lab_peak_at(lab, stress);
    if (it == groups.end() || !anchor)
      continue;
    ++judged;
    const double m = mean_of(it->second, peak), target = anchor->peak_shear_stress / anchor->normal_stress;
    const double margin = 2.0 * s.peak / std::sqrt(double(it->second.size()));
    j.evidence(fmt::format("model_peak_ratio_{:g}kPa", stress / 1e3), m);
    j.evidence(fmt::format("lab_peak_ratio_{:g}kPa", stress / 1e3), target);
    j.part(m < target - margin, fmt::format("at {}: peak {:.3f} below the lab's {:.3f} by more than {:.3f}", kpa(stress), m, target, margin));
  }
  if (judged < 2)
    return j.not_run("no complete calibration cases at both 40 and 80 kPa");
  return j.done();
}

ClaimVerdict claim_3(const std::vector<CaseResult>& cases, const Scatter& s)
{
  Judge j;
  j.v.claim = 3;
  j.v.statement = "Contraction at small strain, then dilation; higher sigma_n: more contraction, less dilation.";
  j.v.criterion = "Every calibration case sinks by at least 10 um within its first 2 mm and ends above where it "
                  "started; the mean largest contraction at the highest stress exceeds that at the lowest, and the "
                  "mean final dilation at the lowest stress exceeds that at the highest, each by more than two "
                  "standard errors of the replicates. (The lab dilation curves are not known as numbers: whether "
                  "the model under-predicts it at low confinement is not judged.)";
  const auto groups = by_stress(figure(cases, "5"));
  if (const std::string mixed = mixed_calibration(cases); !mixed.empty())
    return j.not_run(mixed);
  if (groups.size() < 2 || s.replicate_groups == 0)
    return j.not_run("calibration cases at fewer than two normal stresses, or without replicates");
  bool every = true;
  for (const auto& [stress, g] : groups)
    for (const CaseResult* c : g)
    {
      const bool shape = summary(c).max_contraction >= 10e-6 && summary(c).max_contraction_displacement <= 2e-3 &&
                         summary(c).final_vertical_displacement > 0;
      every = every && shape;
      j.evidence(fmt::format("{}_contraction_mm", c->name), 1e3 * summary(c).max_contraction);
      j.evidence(fmt::format("{}_final_mm", c->name), 1e3 * summary(c).final_vertical_displacement);
    }
  j.part(every, "every case contracts first (>= 10 um within 2 mm) and ends dilated");
  const auto& low = groups.begin()->second;
  const auto& high = groups.rbegin()->second;
  const double c_low = mean_of(low, contraction), c_high = mean_of(high, contraction);
  const double d_low = mean_of(low, final_dilation), d_high = mean_of(high, final_dilation);
  j.part(c_high - c_low > means(s.contraction, low.size(), high.size()),
         fmt::format("contraction {:.3f} mm at {} against {:.3f} mm at {}", 1e3 * c_high, kpa(groups.rbegin()->first), 1e3 * c_low,
                     kpa(groups.begin()->first)));
  j.part(d_low - d_high > means(s.dilation, low.size(), high.size()),
         fmt::format("final dilation {:.3f} mm at {} against {:.3f} mm at {}", 1e3 * d_low, kpa(groups.begin()->first), 1e3 * d_high,
                     kpa(groups.rbegin()->first)));
  return j.done();
}

std::string sweep_text(const std::vector<std::pair<double, const CaseResult*>>& s, double (*metric)(const CaseResult*), double scale = 1.0)
{
  std::string out;
  for (const auto& [x, c] : s)
    out += fmt::format("{}{:g}: {:.3g}", out.empty() ? "" : ", ", x, scale * metric(c));
  return out;
}

ClaimVerdict claim_4(const std::vector<CaseResult>& cases, const Scatter& all)
{
  Judge j;
  j.v.claim = 4;
  j.v.statement = "mu 0.2, mu_r 0.2 to 0.9: no peak, tau rises to a plateau; for mu_r > mu the residuals are nearly "
                  "equal; dilation changes little.";
  j.v.criterion = "Figure 8a's cases: none softens (peak minus residual tau/sigma_n) by more than a replicate "
                  "difference (2 sqrt 2 standard deviations); the residuals of the cases with mu_r > mu span less "
                  "than a replicate difference; the final dilations span less than a replicate difference.";
  const ScaleLimits limits = scale_limits(cases, figure(cases, "8a"), all, "figure 8a's cases");
  if (!limits.mixed.empty())
    return j.not_run(limits.mixed);
  const Scatter& s = limits.scatter;
  const auto g = sweep(figure(cases, "8a"), "material.rolling_friction");
  if (g.size() < 2 || s.replicate_groups == 0)
    return j.not_run("figure 8a needs complete cases at two or more values and the calibration replicates");
  const double t_soft = single(s.softening), t_res = single(s.residual), t_dil = single(s.dilation);
  j.part(std::all_of(g.begin(), g.end(), [&](const auto& p) { return softening(p.second) <= t_soft; }),
         fmt::format("softening {} (limit {:.3f})", sweep_text(g, softening), t_soft));
  std::vector<double> res;
  for (const auto& [x, c] : g)
    if (x > as_number(c->value("material.friction")))
      res.push_back(residual(c));
  j.part(res.size() >= 2 && spread(res) <= t_res, fmt::format("residuals with mu_r > mu span {:.3f} (limit {:.3f})", spread(res), t_res));
  j.part(spread(values(g, final_dilation)) <= t_dil,
         fmt::format("final dilation {} mm (limit {:.3f} mm)", sweep_text(g, final_dilation, 1e3), 1e3 * t_dil));
  for (const auto& [x, c] : g)
  {
    j.evidence(fmt::format("mu_r={:g}_peak", x), peak(c));
    j.evidence(fmt::format("mu_r={:g}_residual", x), residual(c));
  }
  j.note(limits.note);
  return j.done();
}

ClaimVerdict claim_5(const std::vector<CaseResult>& cases, const Scatter& all)
{
  Judge j;
  j.v.claim = 5;
  j.v.statement = "mu 0.6, mu_r 0.1 to 0.9: the peak grows with mu_r, the large-strain stress converges, dilation "
                  "grows with mu_r.";
  j.v.criterion = "Figure 8b's cases, in order of mu_r: the peak tau/sigma_n rises from the first to the last by more "
                  "than a replicate difference (2 sqrt 2 standard deviations) and never falls by more; the residuals "
                  "span less than a replicate difference or half the span of the peaks; the final dilation rises the "
                  "same way.";
  const ScaleLimits limits = scale_limits(cases, figure(cases, "8b"), all, "figure 8b's cases");
  if (!limits.mixed.empty())
    return j.not_run(limits.mixed);
  const Scatter& s = limits.scatter;
  const auto g = sweep(figure(cases, "8b"), "material.rolling_friction");
  if (g.size() < 2 || s.replicate_groups == 0)
    return j.not_run("figure 8b needs complete cases at two or more values and the calibration replicates");
  const auto peaks = values(g, peak), residuals = values(g, residual);
  j.part(grows(peaks, single(s.peak)), fmt::format("peaks {} (step {:.3f})", sweep_text(g, peak), single(s.peak)));
  j.part(spread(residuals) <= std::max(single(s.residual), 0.5 * spread(peaks)),
         fmt::format("residuals {} span {:.3f}", sweep_text(g, residual), spread(residuals)));
  j.part(grows(values(g, final_dilation), single(s.dilation)),
         fmt::format("final dilation {} mm (step {:.3f} mm)", sweep_text(g, final_dilation, 1e3), 1e3 * single(s.dilation)));
  for (const auto& [x, c] : g)
    j.evidence(fmt::format("mu_r={:g}_peak", x), peak(c));
  j.note(limits.note);
  return j.done();
}

ClaimVerdict claim_6(const std::vector<CaseResult>& cases, const Scatter& all)
{
  Judge j;
  j.v.claim = 6;
  j.v.statement = "mu_r 0.2 and 0.6, mu varied: the peak grows with mu; mu far below mu_r lowers the residual; for mu >= "
                  "mu_r the residual plateaus; higher mu_r peaks sooner; higher mu dilates more.";
  j.v.criterion = "Figures 9a (mu_r 0.2) and 9b (mu_r 0.6), in order of mu: the peak rises by more than a replicate "
                  "difference and never falls by more (both); at mu_r 0.6 the residual of the smallest mu is below that "
                  "of the largest by more than a replicate difference; at mu_r 0.2 the residuals of mu >= mu_r span less "
                  "than one; the mean displacement at the peak is smaller at mu_r 0.6 by more than two standard errors; "
                  "the final dilation rises with mu (both).";
  std::vector<const CaseResult*> both = figure(cases, "9a");
  for (const CaseResult* c : figure(cases, "9b"))
    both.push_back(c);
  const ScaleLimits limits = scale_limits(cases, both, all, "figures 9a and 9b's cases");
  if (!limits.mixed.empty())
    return j.not_run(limits.mixed);
  const Scatter& s = limits.scatter;
  const auto a = sweep(figure(cases, "9a"), "material.friction");
  const auto b = sweep(figure(cases, "9b"), "material.friction");
  if (a.size() < 2 || b.size() < 2 || s.replicate_groups == 0)
    return j.not_run("figures 9a and 9b need complete cases at two or more values each and the calibration replicates");
  for (const auto* g : {&a, &b})
  {
    const std::string which = g == &a ? "mu_r 0.2" : "mu_r 0.6";
    j.part(grows(values(*g, peak), single(s.peak)), fmt::format("{}: peaks {}", which, sweep_text(*g, peak)));
    j.part(grows(values(*g, final_dilation), single(s.dilation)),
           fmt::format("{}: final dilation {} mm", which, sweep_text(*g, final_dilation, 1e3)));
  }
  j.part(residual(b.front().second) < residual(b.back().second) - single(s.residual),
         fmt::format("mu_r 0.6: residual {:.3f} at mu {:g} against {:.3f} at mu {:g}", residual(b.front().second), b.front().first,
                     residual(b.back().second), b.back().first));
  std::vector<double> plateau;
  for (const auto& [x, c] : a)
    if (x >= as_number(c->value("material.rolling_friction")) - 1e-12)
      plateau.push_back(residual(c));
  j.part(plateau.size() >= 2 && spread(plateau) <= single(s.residual),
         fmt::format("mu_r 0.2: residuals of mu >= mu_r span {:.3f} (limit {:.3f})", spread(plateau), single(s.residual)));
  std::vector<const CaseResult*> ga, gb;
  for (const auto& runs : a.runs)
    ga.insert(ga.end(), runs.begin(), runs.end());
  for (const auto& runs : b.runs)
    gb.insert(gb.end(), runs.begin(), runs.end());
  const double pa = mean_of(ga, peak_at), pb = mean_of(gb, peak_at);
  const double sooner = means(s.peak_displacement, ga.size(), gb.size());
  j.part(pa - pb > sooner,
         fmt::format("mean displacement at the peak {:.2f} mm at mu_r 0.6 against {:.2f} mm at mu_r 0.2 (sooner "
                     "by more than {:.2f} mm counts)",
                     1e3 * pb, 1e3 * pa, 1e3 * sooner));
  j.evidence("peak_displacement_mm_mu_r_0.2", 1e3 * pa);
  j.evidence("peak_displacement_mm_mu_r_0.6", 1e3 * pb);
  j.note(limits.note);
  return j.done();
}

ClaimVerdict claim_7(const std::vector<CaseResult>& cases, const Scatter& all)
{
  Judge j;
  j.v.claim = 7;
  j.v.statement = "Dense: peak then softening to the residual; loose: no peak, same residual; dense and medium dilate "
                  "from the start, loose only contracts; dilatancy falls as porosity rises.";
  j.v.criterion = "Figure 10's cases dense, medium, loose: dense softens by more than a replicate difference, loose by "
                  "less; their residuals differ by less than a replicate difference; dense and medium sink by less than "
                  "a quarter of their largest rise and end above the start; loose rises by less than a quarter of its "
                  "largest sinking and ends below the start; the steepest dilation rate falls from dense to medium to loose.";
  const auto g = figure(cases, "10");
  const ScaleLimits limits = scale_limits(cases, g, all, "figure 10's cases");
  if (!limits.mixed.empty())
    return j.not_run(limits.mixed);
  const Scatter& s = limits.scatter;
  std::deque<CaseResult> means;
  const auto find = [&](const char* name) -> const CaseResult* // the mean of its replicates
  {
    std::vector<const CaseResult*> runs;
    for (const CaseResult* c : g)
      if (c->case_name == name)
        runs.push_back(c);
    return runs.empty() ? nullptr : mean_case(runs, means);
  };
  const CaseResult *dense = find("dense"), *medium = find("medium"), *loose = find("loose");
  if (!dense || !medium || !loose || s.replicate_groups == 0)
    return j.not_run("figure 10 needs complete dense, medium and loose cases and the calibration replicates");
  for (const CaseResult* c : {dense, medium, loose})
  {
    j.evidence(c->case_name + "_initial_porosity", summary(c).initial_porosity);
    j.evidence(c->case_name + "_peak", peak(c));
    j.evidence(c->case_name + "_residual", residual(c));
    j.evidence(c->case_name + "_final_mm", 1e3 * final_dilation(c));
  }
  const double t_soft = single(s.softening);
  j.part(softening(dense) > t_soft, fmt::format("dense softens {:.3f} (more than {:.3f})", softening(dense), t_soft));
  j.part(softening(loose) <= t_soft, fmt::format("loose softens {:.3f} (at most {:.3f})", softening(loose), t_soft));
  j.part(std::abs(residual(dense) - residual(loose)) <= single(s.residual),
         fmt::format("residuals {:.3f} (dense) and {:.3f} (loose)", residual(dense), residual(loose)));
  for (const CaseResult* c : {dense, medium})
    j.part(summary(c).max_contraction < 0.25 * summary(c).max_dilation && final_dilation(c) > 0,
           fmt::format("{} sinks {:.3f} mm, rises {:.3f} mm, ends {:+.3f} mm", c->case_name, 1e3 * summary(c).max_contraction,
                       1e3 * summary(c).max_dilation, 1e3 * final_dilation(c)));
  j.part(summary(loose).max_dilation < 0.25 * summary(loose).max_contraction && final_dilation(loose) < 0,
         fmt::format("loose sinks {:.3f} mm, rises {:.3f} mm, ends {:+.3f} mm", 1e3 * summary(loose).max_contraction,
                     1e3 * summary(loose).max_dilation, 1e3 * final_dilation(loose)));
  j.part(summary(dense).max_dilation_rate > summary(medium).max_dilation_rate &&
           summary(medium).max_dilation_rate > summary(loose).max_dilation_rate,
         fmt::format("steepest dilation rate {:.3f}, {:.3f}, {:.3f}", summary(dense).max_dilation_rate,
                     summary(medium).max_dilation_rate, summary(loose).max_dilation_rate));
  j.note(limits.note);
  return j.done();
}

ClaimVerdict claim_8(const std::vector<CaseResult>& cases, const Scatter& s)
{
  Judge j;
  j.v.claim = 8;
  j.v.statement = "Up-scaled particles: tau fluctuates more; x2 dilation about as unscaled; x3 dilation rises sharply.";
  j.v.criterion = "Figure 11's cases, in order of scale: the fluctuation of tau/sigma_n about its 1 mm running mean grows "
                  "with every step of scale; the final dilation of the largest scale exceeds that of the next by more "
                  "than a replicate difference; where x1 and x2 both ran, their final dilations differ by less than one. "
                  "Without an x1 case this tests the direction of the claim at larger scales only (a proxy).";
  const auto g = sweep(figure(cases, "11"), "specimen.scale");
  if (g.size() < 2 || s.replicate_groups == 0)
    return j.not_run("figure 11 needs two or more complete scales and the calibration replicates");
  std::vector<double> unmeasured;
  for (const auto& [x, c] : g)
    if (std::find(s.scales.begin(), s.scales.end(), x) == s.scales.end())
      unmeasured.push_back(x);
  if (!unmeasured.empty())
    j.note(fmt::format("note: no calibration replicates at {}: the limits come from the replicate scatter at {}",
                       scales_text(unmeasured), scales_text(s.scales)));
  std::vector<double> fluctuation;
  for (std::size_t k = 0; k < g.size(); ++k)
  {
    double mean = 0.0;
    for (const CaseResult* run : g.runs[k])
      mean += stress_ratio_fluctuation(run->curve) / double(g.runs[k].size());
    fluctuation.push_back(mean);
    j.evidence(fmt::format("x{:g}_fluctuation", g[k].first), mean);
    j.evidence(fmt::format("x{:g}_final_mm", g[k].first), 1e3 * final_dilation(g[k].second));
  }
  bool rising = true;
  for (std::size_t k = 1; k < fluctuation.size(); ++k)
    rising = rising && fluctuation[k] > fluctuation[k - 1];
  j.part(rising, "fluctuation grows with scale");
  const double last = final_dilation(g.back().second), before = final_dilation(g[g.size() - 2].second);
  j.part(last - before > single(s.dilation),
         fmt::format("final dilation x{:g} {:.3f} mm against x{:g} {:.3f} mm (must exceed it by a replicate difference, {:.3f} mm)",
                     g.back().first, 1e3 * last, g[g.size() - 2].first, 1e3 * before, 1e3 * single(s.dilation)));
  if (g.front().first == 1.0 && g.size() >= 3 && g[1].first == 2.0)
    j.part(std::abs(final_dilation(g[0].second) - final_dilation(g[1].second)) <= single(s.dilation),
           fmt::format("final dilation x2 {:.3f} mm against x1 {:.3f} mm (within a replicate difference, {:.3f} mm)",
                       1e3 * final_dilation(g[1].second), 1e3 * final_dilation(g[0].second), 1e3 * single(s.dilation)));
  else
  {
    std::vector<double> scales;
    for (const auto& [x, c] : g)
      scales.push_back(x);
    j.v.findings.push_back("proxy: the scales run are " + scales_text(scales) +
                           "; the x2-as-unscaled part needs x1, x2 and x3 and is not tested");
  }
  return j.done();
}

/// Snapshots of the 160 kPa calibration cases that kept them, as (case, results).
std::vector<std::pair<const CaseResult*, RunResult>> calibration_snapshots(const std::vector<CaseResult>& cases)
{
  std::vector<std::pair<const CaseResult*, RunResult>> out;
  for (const CaseResult* c : figure(cases, "5"))
  {
    if (as_number(c->value("test.normal_stress")) != 160e3 || !std::filesystem::exists(c->results_file()))
      continue;
    try
    {
      RunResult r = read_results(c->results_file());
      if (r.snapshots.size() >= 3)
        out.emplace_back(c, std::move(r));
    }
    catch (const ResultsFileError&)
    {
    }
  }
  return out;
}

const Snapshot* at(const RunResult& r, double d)
{
  const Snapshot* best = nullptr;
  for (const Snapshot& s : r.snapshots)
    if (s.stage == "shear" && (!best || std::abs(s.shear_displacement - d) < std::abs(best->shear_displacement - d)))
      best = &s;
  return best && std::abs(best->shear_displacement - d) < 0.6e-3 ? best : nullptr;
}

} // namespace

ClaimVerdict judge_force_chains(const std::vector<const RunResult*>& runs)
{
  Judge j;
  j.v.claim = 9;
  j.v.statement = "Force chains at 160 kPa: vertical and uniform at x = 0; a diagonal band from bottom-left to top-right "
                  "while shearing; smaller forces at 8 mm than at 2-6 mm (fewer contacts).";
  j.v.criterion = "From the snapshots of the 160 kPa calibration cases: the major direction of the force-weighted "
                  "contact fabric, averaged as a tensor over the packings, is within 15 deg of vertical at 0 mm and "
                  "tilted towards +x by more than 15 deg at 2-6 mm; and, each as a change within a packing that must "
                  "exceed twice its standard error over the packings: the direction tilts from 0 mm to 2-6 mm, and "
                  "the strong force (99th percentile) and the number of loaded contacts fall from their largest values "
                  "at 2-6 mm to 8 mm.";
  if (runs.empty())
    return j.not_run("no 160 kPa calibration case with snapshots at 0, 2-6 and 8 mm");
  PlaneFabric fabric0, fabric_mid; // sums over the packings: their directions are the means'
  const auto add = [](PlaneFabric& sum, const PlaneFabric& f, double weight)
  {
    sum.xx += weight * f.xx, sum.zz += weight * f.zz, sum.xz += weight * f.xz;
  };
  // Per packing: the tilt from 0 mm to 2-6 mm, and the fall of the strong force and of the loaded
  // contacts from 2-6 mm to 8 mm.
  std::vector<double> tilt, strong_fall, contacts_fall;
  for (const RunResult* r : runs)
  {
    const Snapshot *s0 = at(*r, 0.0), *s8 = at(*r, 8e-3);
    std::vector<const Snapshot*> mid;
    for (double d : {2e-3, 4e-3, 6e-3})
      if (const Snapshot* s = at(*r, d))
        mid.push_back(s);
    if (!s0 || !s8 || mid.empty())
      continue;
    const PlaneFabric f0 = force_fabric(*s0);
    PlaneFabric fm;
    double strong_mid = 0, contacts_mid = 0;
    for (const Snapshot* s : mid)
    {
      add(fm, force_fabric(*s), 1.0 / double(mid.size()));
      strong_mid = std::max(strong_mid, strong_force(*s));
      contacts_mid = std::max(contacts_mid, double(loaded_contacts(*s)));
    }
    add(fabric0, f0, 1.0);
    add(fabric_mid, fm, 1.0);
    tilt.push_back(major_direction(fm) - major_direction(f0));
    strong_fall.push_back(strong_mid - strong_force(*s8));
    contacts_fall.push_back(contacts_mid - double(loaded_contacts(*s8)));
  }
  if (tilt.empty())
    return j.not_run("the 160 kPa calibration cases lack snapshots at 0, 2-6 and 8 mm");
  if (tilt.size() < 2)
    return j.not_run(fmt::format("one packing only (its direction {:.1f} deg at 0 mm, {:.1f} deg at 2-6 mm): the "
                                 "changes need two or more to be weighed against their scatter",
                                 major_direction(fabric0), major_direction(fabric_mid)));
  const double angle0 = major_direction(fabric0), angle_mid = major_direction(fabric_mid);
  j.evidence("packings", double(tilt.size()));
  j.evidence("direction_0mm_deg", angle0);
  j.evidence("direction_2to6mm_deg", angle_mid);
  j.part(std::abs(angle0) <= 15.0, fmt::format("{:.1f} deg from vertical at 0 mm", angle0));
  j.part(angle_mid > 15.0, fmt::format("{:.1f} deg towards +x at 2-6 mm", angle_mid));
  const auto change = [&](const std::vector<double>& per_packing, const std::string& key, const std::string& what,
                          const char* unit)
  {
    const std::size_t n = per_packing.size();
    double mean = 0, variance = 0;
    for (double v : per_packing)
      mean += v / double(n);
    for (double v : per_packing)
      variance += (v - mean) * (v - mean) / double(std::max<std::size_t>(n - 1, 1));
    const double error = n > 1 ? std::sqrt(variance / double(n)) : 0.0;
    j.evidence(key, mean);
    j.evidence(key + "_standard_error", error);
    j.part(mean > 2.0 * error, fmt::format("{} by {:.3g}{} (standard error {:.2g} over {} packings)", what, mean, unit,
                                           error, n));
  };
  change(tilt, "tilt_deg", "tilted from 0 mm to 2-6 mm", " deg");
  change(strong_fall, "strong_force_fall_N", "strong force fell from 2-6 mm to 8 mm", " N");
  change(contacts_fall, "loaded_contacts_fall", "loaded contacts fell from 2-6 mm to 8 mm", "");
  return j.done();
}

namespace
{
ClaimVerdict claim_10(const std::vector<std::pair<const CaseResult*, RunResult>>& runs)
{
  Judge j;
  j.v.claim = 10;
  j.v.statement = "Displacement vectors: lower-box grains move right strongly, the upper box shows a slight convex "
                  "thrust; 0-2 mm upper-box grains move down, beyond 2 mm up.";
  j.v.criterion = "From the snapshots of the 160 kPa calibration cases (mean over the packings), by where each grain was "
                  "at the start of shear: at 8 mm the lower grains have moved in +x by more than half the box's 8 mm and "
                  "the upper grains by less than a quarter of it; the upper grains in the middle third rose more than "
                  "those near the walls (convex); the upper grains' mean vertical displacement is negative at 2 mm and "
                  "rises from 2 to 8 mm.";
  double lower_dx = 0, upper_dx = 0, arch = 0, dz2 = 0, dz8 = 0, box = 0;
  int n = 0;
  for (const auto& [c, r] : runs)
  {
    const Snapshot *s2 = at(r, 2e-3), *s8 = at(r, 8e-3);
    if (!s2 || !s8)
      continue;
    double floor = 0.0;
    for (const WallGeometry& w : s8->walls)
      if (w.name == "floor")
        floor = w.origin.z();
    const double plane = floor + 0.5 * c->parameters.real("box.height");
    const HalfMotion m2 = half_motion(*s2, plane), m8 = half_motion(*s8, plane);
    ++n;
    lower_dx += m8.lower_dx, upper_dx += m8.upper_dx, arch += m8.upper_arch, dz2 += m2.upper_dz, dz8 += m8.upper_dz;
    box += s8->shear_displacement;
  }
  if (n == 0)
    return j.not_run("no 160 kPa calibration case with snapshots at 2 and 8 mm");
  for (double* v : {&lower_dx, &upper_dx, &arch, &dz2, &dz8, &box})
    *v /= n;
  j.evidence("lower_dx_8mm_mm", 1e3 * lower_dx);
  j.evidence("upper_dx_8mm_mm", 1e3 * upper_dx);
  j.evidence("upper_arch_8mm_mm", 1e3 * arch);
  j.evidence("upper_dz_2mm_mm", 1e3 * dz2);
  j.evidence("upper_dz_8mm_mm", 1e3 * dz8);
  j.part(lower_dx > 0.5 * box, fmt::format("lower grains moved {:.2f} mm in +x of the box's {:.2f}", 1e3 * lower_dx, 1e3 * box));
  j.part(std::abs(upper_dx) < 0.25 * box, fmt::format("upper grains moved {:.2f} mm in x", 1e3 * upper_dx));
  j.part(arch > 0, fmt::format("middle of the upper half rose {:.3f} mm more than its sides", 1e3 * arch));
  j.part(dz2 < 0, fmt::format("upper grains {:+.3f} mm vertically at 2 mm", 1e3 * dz2));
  j.part(dz8 > dz2, fmt::format("upper grains {:+.3f} mm at 8 mm", 1e3 * dz8));
  return j.done();
}
} // namespace

std::vector<ClaimVerdict> judge_claims(const std::vector<CaseResult>& cases, const std::vector<LabPeak>& lab)
{
  const Scatter s = replicate_scatter(cases);
  const auto snapshots = calibration_snapshots(cases);
  std::vector<const RunResult*> runs;
  std::vector<const CaseResult*> with_snapshots;
  for (const auto& [c, r] : snapshots)
    runs.push_back(&r), with_snapshots.push_back(c);
  std::vector<ClaimVerdict> verdicts = {
    claim_1_2(1, cases, lab, s), claim_1_2(2, cases, lab, s), claim_3(cases, s), claim_4(cases, s),
    claim_5(cases, s),           claim_6(cases, s),           claim_7(cases, s), claim_8(cases, s),
    judge_force_chains(runs),    claim_10(snapshots)};
  // The cases each claim is judged on, to say where they are a proxy (claim 8 is the up-scaling itself).
  std::vector<const CaseResult*> sweeps_9 = figure(cases, "9a");
  for (const CaseResult* c : figure(cases, "9b"))
    sweeps_9.push_back(c);
  const std::vector<const CaseResult*> calibration = figure(cases, "5");
  const std::map<int, std::vector<const CaseResult*>> judged_on = {
    {1, calibration},         {2, calibration}, {3, calibration},          {4, figure(cases, "8a")},
    {5, figure(cases, "8b")}, {6, sweeps_9},    {7, figure(cases, "10")}, {9, with_snapshots},
    {10, with_snapshots}};
  for (ClaimVerdict& v : verdicts)
    if (const auto it = judged_on.find(v.claim); it != judged_on.end() && v.verdict != "not run")
      v.criterion += proxy_text(it->second);
  return verdicts;
}
} // namespace shearbox

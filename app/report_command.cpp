// shearbox report DIR: a study's results as a self-contained HTML page with its figures beside it
// (DIR/report/), the claim verdicts in DIR/claims.json, and a table of every case. See
// docs/studies.md.
#include "commands.hpp"
#include "error_exit_code.hpp"
#include "html_text.hpp"

#include "figure/figure_renderer.hpp"
#include "io/atomic_file.hpp"
#include "io/lab_reference.hpp"
#include "protocol/run_result.hpp"
#include "study/claims.hpp"
#include "study/speed_check.hpp"
#include "study/study_results.hpp"
#include "util/error.hpp"
#include "util/iso_time.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

namespace shearbox::app
{
namespace
{
namespace fs = std::filesystem;

struct ReportOptions
{
  std::string dir;
  std::string lab;
};

/// "rolling_friction" for "material.rolling_friction".
std::string short_key(const std::string& key)
{
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string value_text(const std::string& key, const ParameterValue& v)
{
  if (key == "test.normal_stress")
    return fmt::format("{:g} kPa", as_number(v) / 1e3);
  if (key == "specimen.scale")
    return fmt::format("x{:g}", as_number(v));
  if (const std::string* s = std::get_if<std::string>(&v))
    return *s;
  return fmt::format("{:g}", as_number(v));
}

/// The series a case belongs to in its figure: its [[case]] name or the value of series_by.
std::string series_of(const CaseResult& c)
{
  if (c.series_by == "case" || (c.series_by.empty() && !c.case_name.empty()))
    return c.case_name;
  if (!c.series_by.empty())
    return fmt::format("{} = {}", short_key(c.series_by), value_text(c.series_by, c.value(c.series_by)));
  return "";
}

std::string panel_of(const CaseResult& c)
{
  if (c.panel_by == "case")
    return c.case_name;
  return c.panel_by.empty() ? std::string() : value_text(c.panel_by, c.value(c.panel_by));
}

std::string seed_text(const CaseResult& c)
{
  for (const auto& [k, v] : c.varied)
    if (k == "specimen.seed")
      return fmt::format("seed {}", std::get<std::int64_t>(v));
  return "";
}

struct Figure
{
  std::string file, caption;
};

/// A name made of study and panel names as a file name inside the report's folder: letters,
/// digits and _ - . + = kept, anything else (a space, a '/' of a hand-edited case.toml) an '_'.
std::string file_name_of(std::string name)
{
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && std::string_view("_-.+=").find(ch) == std::string_view::npos)
      ch = '_';
  return name.empty() || name.front() == '.' ? "_" + name : name;
}

/// A case's K for the reader: "?" for one whose case.toml could not say it.
std::string k_of(const CaseResult& c)
{
  return c.index == std::numeric_limits<std::size_t>::max() ? "?" : std::to_string(c.index);
}

/// One PNG per panel of each study: tau and the vertical displacement against the displacement,
/// one colour per series, a series' replicates as their mean and range in its colour.
std::vector<Figure> curve_figures(const std::vector<CaseResult>& cases, const fs::path& dir, std::vector<std::string>& problems)
{
  std::vector<Figure> figures;
  std::vector<std::string> studies;
  for (const CaseResult& c : cases)
    if (std::find(studies.begin(), studies.end(), c.study) == studies.end())
      studies.push_back(c.study);
  for (const std::string& study : studies)
  {
    std::map<std::string, std::vector<const CaseResult*>> panels;
    std::vector<std::string> panel_order;
    for (const CaseResult& c : cases)
      if (c.study == study && c.complete() && c.curve.size() >= 2)
      {
        const std::string p = panel_of(c);
        if (!panels.count(p))
          panel_order.push_back(p);
        panels[p].push_back(&c);
      }
    for (const std::string& p : panel_order)
    {
      figure::FigureRequest r;
      r.kind = figure::FigureKind::Curves;
      r.width = 1500;
      r.height = 560;
      r.overwrite = true;
      // One colour per series; its replicates (packing seeds) share it and one legend entry, and
      // are drawn as their mean over the band of their range.
      r.replicate_bands = true;
      std::vector<std::string> series;
      std::map<std::string, std::vector<std::string>> seeds;
      for (const CaseResult* c : panels[p])
      {
        const std::string s = series_of(*c);
        if (std::find(series.begin(), series.end(), s) == series.end())
          series.push_back(s);
        if (!seed_text(*c).empty())
          seeds[s].push_back(seed_text(*c).substr(5));
      }
      std::set<std::string> labelled;
      for (const CaseResult* c : panels[p])
      {
        const std::string s = series_of(*c);
        std::string label = s;
        if (seeds[s].size() > 1)
          label += fmt::format("{}mean and range of seeds {}", s.empty() ? "" : ", ", fmt::join(seeds[s], ", "));
        else if (seeds[s].size() == 1)
          label += (s.empty() ? "" : ", ") + seed_text(*c);
        r.runs.push_back({label.empty() ? c->name : label, c->curve, c->parameters.real("test.normal_stress"),
                          static_cast<int>(std::find(series.begin(), series.end(), s) - series.begin()),
                          labelled.insert(s).second});
      }
      const std::string figure_name = panels[p].front()->figure;
      const std::string title = figure_name.empty() || figure_name == "speed" ? study : "Fig. " + figure_name;
      r.stress_title = p.empty() ? title + ": shear stress" : title + ": shear stress, " + p;
      r.dilation_title = p.empty() ? title + ": dilation" : title + ": dilation, " + p;
      const std::string file = file_name_of(study + (p.empty() ? "" : "_" + p)) + ".png";
      r.out = dir / file;
      try
      {
        figure::render_figure(r);
        figures.push_back({file, r.stress_title});
      }
      catch (const std::exception& e)
      {
        problems.push_back(fmt::format("figure {}: {}", file, e.what()));
      }
    }
  }
  return figures;
}

/// The force chains at 0-8 mm and the displacement vectors at 8 mm of the first 160 kPa
/// calibration case that kept its snapshots (claims 9 and 10).
std::vector<Figure> snapshot_figures(const std::vector<CaseResult>& cases, const fs::path& dir, std::vector<std::string>& problems)
{
  for (const CaseResult& c : cases)
  {
    if (c.figure != "5" || !c.complete() || as_number(c.value("test.normal_stress")) != 160e3 || !fs::exists(c.results_file()))
      continue;
    std::vector<Figure> out;
    for (const auto kind : {figure::FigureKind::ForceChains, figure::FigureKind::Displacement})
    {
      figure::FigureRequest r;
      r.kind = kind;
      r.results = {c.results_file()};
      r.width = kind == figure::FigureKind::ForceChains ? 2000 : 1400;
      r.height = kind == figure::FigureKind::ForceChains ? 1100 : 900;
      r.overwrite = true;
      const std::string file = kind == figure::FigureKind::ForceChains ? "force_chains_160kPa.png" : "displacement_160kPa.png";
      r.out = dir / file;
      try
      {
        figure::render_figure(r);
        out.push_back({file, kind == figure::FigureKind::ForceChains
                               ? fmt::format("Fig. 6: normal contact forces at every snapshot, one scale ({})", c.name)
                               : fmt::format("Fig. 7: displacement vectors since the start of shear, at 8 mm ({})", c.name)});
      }
      catch (const std::exception& e)
      {
        problems.push_back(fmt::format("figure {}: {}", file, e.what()));
      }
    }
    return out;
  }
  return {};
}

/// What no sand gives: the report says so beside the numbers instead of passing over it.
std::vector<std::string> implausible(const std::vector<CaseResult>& cases)
{
  std::vector<std::string> out;
  for (const CaseResult& c : cases)
  {
    if (!c.complete())
      continue;
    const CurveSummary& s = c.record->summary;
    if (s.peak_stress_ratio > 1.5)
      out.push_back(fmt::format("{}: peak tau/sigma_n {:.2f} (a friction angle of {:.0f} deg; sands peak at 0.6-1.2)",
                                c.name, s.peak_stress_ratio, std::atan(s.peak_stress_ratio) * 180 / M_PI));
    if (s.max_normal_stress_excursion > 0.05 || std::abs(s.mean_normal_stress / c.parameters.real("test.normal_stress") - 1) > 0.01)
      out.push_back(fmt::format("{}: the servo held sigma_n at a mean of {:.1f} kPa (largest excursion {:.0f} %)", c.name,
                                s.mean_normal_stress / 1e3, 100 * s.max_normal_stress_excursion));
  }
  return out;
}

int report(const ReportOptions& o)
{
  const fs::path dir = o.dir;
  std::vector<CaseResult> cases;
  std::vector<LabPeak> lab;
  try
  {
    cases = load_study_results(dir);
    keep_to_the_index(cases, dir);
    lab = read_lab_envelope(o.lab.empty() ? default_lab_envelope_path() : fs::path(o.lab));
    fs::create_directories(dir / "report");
  }
  catch (...)
  {
    return error_exit_code();
  }
  const fs::path out = dir / "report";
  for (const CaseResult& c : cases)
    if (!c.problem.empty())
      fmt::print(stderr, "warning: case {} {}: {}; it is left out\n", k_of(c), c.name, c.problem);
  std::vector<std::string> problems;
  const std::vector<ClaimVerdict> claims = judge_claims(cases, lab);
  const Scatter scatter = replicate_scatter(cases);

  // claims.json
  toml::array list;
  for (const ClaimVerdict& v : claims)
  {
    toml::table evidence;
    for (const auto& [name, value] : v.evidence)
      if (std::isfinite(value)) // JSON has no NaN: a number the data do not give is left out, not made 0
        evidence.insert_or_assign(name, value);
    toml::array findings;
    for (const std::string& f : v.findings)
      findings.push_back(f);
    list.push_back(toml::table{{"claim", v.claim},        {"statement", v.statement}, {"verdict", v.verdict},
                               {"criterion", v.criterion}, {"evidence", std::move(evidence)},
                               {"findings", std::move(findings)}});
  }
  std::ostringstream json;
  json << toml::json_formatter{toml::table{{"claims", std::move(list)}}} << '\n';

  const std::vector<Figure> curves = curve_figures(cases, out, problems);
  const std::vector<Figure> snapshots = snapshot_figures(cases, out, problems);

  std::size_t complete = 0, failed = 0, left_out = 0;
  double wall = 0.0;
  for (const CaseResult& c : cases)
  {
    complete += c.complete();
    left_out += !c.problem.empty();
    failed += c.problem.empty() && c.record && c.record->status == "failed";
    wall += c.complete() ? c.record->wall_seconds : 0.0;
  }
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>shearbox study report</title><style>"
          "body{font-family:sans-serif;max-width:1500px;margin:2em auto;color:#222}"
          "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 7px;font-size:90%;"
          "text-align:right}th{background:#eee}td.l,th.l{text-align:left}.holds{color:#146c2e;font-weight:bold}"
          ".does{color:#a11;font-weight:bold}.not{color:#777;font-weight:bold}img{max-width:100%;border:1px solid #ddd}"
          "</style></head><body>\n";
  page << fmt::format("<h1>Study report: {}</h1>\n<p>{} cases: {} complete, {} failed, {} not run or unfinished{}; "
                      "{:.0f} core-minutes of simulation. Written {} by shearbox {}.</p>\n",
                      html(fs::absolute(dir).string()), cases.size() - left_out, complete, failed,
                      cases.size() - left_out - complete - failed,
                      left_out ? fmt::format(" ({} more found and left out: see the table of cases)", left_out) : "",
                      wall / 60.0, iso_time_now(), SHEARBOX_VERSION);
  if (const auto odd = implausible(cases); !odd.empty())
  {
    page << "<h2>Results no sand gives</h2><p>These numbers are outside what a sand shows in a direct shear test; "
            "read the curves they come from with that in mind (a box only a few grains high, as with up-scaled grains, "
            "is the usual cause).</p><ul>\n";
    for (const std::string& line : odd)
      page << "<li>" << html(line) << "</li>\n";
    page << "</ul>\n";
  }

  page << "<h2>Claims of the reference study</h2>\n";
  const std::string scales = scales_text(scatter.scales);
  page << fmt::format("<p>Replicate scatter (pooled standard deviation over the packing seeds of the calibration cases, "
                      "{} groups of one normal stress and grain scale, grains at {}): peak tau/sigma_n {:.3f}, "
                      "residual {:.3f}, displacement at the peak {:.2f} mm, contraction {:.3f} mm, final dilation "
                      "{:.3f} mm. A difference between two single runs counts beyond 2&radic;2 of these.</p>\n",
                      scatter.replicate_groups, scales.empty() ? "no scale: no replicates" : scales, scatter.peak,
                      scatter.residual, 1e3 * scatter.peak_displacement, 1e3 * scatter.contraction,
                      1e3 * scatter.dilation);
  page << "<table><tr><th>claim</th><th class=l>statement</th><th>verdict</th><th class=l>criterion and findings</th></tr>\n";
  for (const ClaimVerdict& v : claims)
  {
    const std::string css = v.verdict == "holds" ? "holds" : v.verdict == "not run" ? "not" : "does";
    std::string findings;
    for (const std::string& f : v.findings)
      findings += "<br>&bull; " + html(f);
    page << fmt::format("<tr><td>{}</td><td class=l>{}</td><td class={}>{}</td><td class=l>{}{}</td></tr>\n", v.claim,
                        html(v.statement), css, v.verdict, html(v.criterion), findings);
  }
  page << "</table>\n";

  // The Mohr-Coulomb envelopes of the calibration cases.
  std::vector<std::pair<double, double>> peaks, residuals;
  for (const CaseResult& c : cases)
    if (c.figure == "5" && c.complete())
    {
      const double sigma = c.parameters.real("test.normal_stress");
      peaks.emplace_back(sigma, c.record->summary.peak_shear_stress);
      residuals.emplace_back(sigma, c.record->summary.residual_shear_stress);
    }
  std::set<double> stresses_run;
  for (const auto& [sigma, tau] : peaks)
    stresses_run.insert(sigma);
  if (stresses_run.size() >= 2) // a line needs two stresses, not two packings at one
  {
    const EnvelopeFit p = fit_envelope(peaks), r = fit_envelope(residuals);
    std::vector<std::pair<double, double>> lab_points;
    for (const LabPeak& l : lab)
      lab_points.emplace_back(l.normal_stress, l.peak_shear_stress);
    const EnvelopeFit l = fit_envelope(lab_points);
    page << "<h2>Strength envelopes (calibration cases)</h2>\n<table><tr><th class=l></th><th>c (kPa)</th><th>&phi; (deg)</th>"
            "<th>points</th></tr>\n";
    page << fmt::format("<tr><td class=l>model, peak</td><td>{:.1f} &plusmn; {:.1f}</td><td>{:.1f} &plusmn; {:.1f}</td><td>{}</td></tr>\n",
                        p.cohesion / 1e3, p.cohesion_error / 1e3, p.friction_angle, p.friction_angle_error, p.points);
    page << fmt::format("<tr><td class=l>model, residual</td><td>{:.1f} &plusmn; {:.1f}</td><td>{:.1f} &plusmn; {:.1f}</td><td>{}</td></tr>\n",
                        r.cohesion / 1e3, r.cohesion_error / 1e3, r.friction_angle, r.friction_angle_error, r.points);
    page << fmt::format("<tr><td class=l>lab, peak (the reference's Table 1)</td><td>{:.1f}</td><td>{:.1f}</td><td>{}</td></tr>\n</table>\n",
                        l.cohesion / 1e3, l.friction_angle, l.points);
    page << "<p>&plusmn;: standard errors from the scatter of the points (every packing) about the fitted line.</p>\n";
  }

  // The speed check: a study sheared faster than the reference, beside its calibration cases.
  if (const std::vector<SpeedComparison> speeds = compare_speeds(cases, scatter); !speeds.empty())
  {
    page << "<h2>Shear speed</h2>\n<p>The speed-check cases minus the calibration cases of the same normal stress and "
            "packings. Within: every difference inside two standard deviations of a difference of means (the "
            "replicate scatter above); without replicates there is nothing to judge by.</p>\n<table><tr>"
            "<th>&sigma;n (kPa)</th><th>m/s</th><th>cases</th><th>peak &tau;/&sigma;n</th><th>limit</th>"
            "<th>residual &tau;/&sigma;n</th><th>limit</th><th>final dilation (mm)</th><th>limit</th><th>within</th></tr>\n";
    for (const SpeedComparison& s : speeds)
      page << fmt::format("<tr><td>{:g}{}</td><td>{:g} against {:g}</td><td>{} against {}</td><td>{:+.3f}</td><td>{:.3f}</td>"
                          "<td>{:+.3f}</td><td>{:.3f}</td><td>{:+.3f}</td><td>{:.3f}</td><td>{}</td></tr>\n",
                          s.normal_stress / 1e3, s.grain_scale == 1.0 ? "" : fmt::format(" (x{:g})", s.grain_scale),
                          s.check_velocity, s.calibration_velocity, s.check_cases, s.calibration_cases,
                          s.peak_difference, s.peak_limit, s.residual_difference, s.residual_limit,
                          1e3 * s.dilation_difference, 1e3 * s.dilation_limit,
                          s.peak_limit > 0.0 ? (s.within() ? "yes" : "no") : "no scatter yet");
    page << "</table>\n";
  }

  page << "<h2>Every case</h2>\n<table><tr><th>K</th><th class=l>case</th><th>status</th><th>n at shear</th><th>peak &tau;/&sigma;n</th>"
          "<th>peak (kPa)</th><th>at (mm)</th><th>residual &tau;/&sigma;n</th><th>contraction (mm)</th><th>final dilation (mm)</th>"
          "<th>&sigma;n mean (kPa)</th><th>wall (min)</th></tr>\n";
  for (const CaseResult& c : cases)
  {
    if (!c.complete())
    {
      page << fmt::format("<tr><td>{}</td><td class=l>{}</td><td>{}</td><td colspan=9 class=l>{}</td></tr>\n", k_of(c), html(c.name),
                          !c.problem.empty() ? "left out" : c.record ? c.record->status : "not run",
                          !c.problem.empty() ? html(c.problem) : c.record ? html(c.record->error) : "");
      continue;
    }
    const CurveSummary& s = c.record->summary;
    page << fmt::format("<tr><td>{}</td><td class=l>{}</td><td>{}</td><td>{:.3f}</td><td>{:.3f}</td><td>{:.1f}</td><td>{:.2f}</td>"
                        "<td>{:.3f}</td><td>{:.3f}</td><td>{:+.3f}</td><td>{:.2f}</td><td>{:.1f}</td></tr>\n",
                        c.index, html(c.name), c.record->warnings.empty() ? "complete" : "complete, warned",
                        s.initial_porosity, s.peak_stress_ratio, s.peak_shear_stress / 1e3,
                        1e3 * s.peak_displacement, s.residual_stress_ratio, 1e3 * s.max_contraction,
                        1e3 * s.final_vertical_displacement, s.mean_normal_stress / 1e3, c.record->wall_seconds / 60);
  }
  page << "</table>\n<p>Residual: the mean over the last fifth of the shear. Contraction: the cap's lowest point below "
          "where it started. Every number of every case is in its cases/&lt;name&gt;/summary.json and curves.csv.</p>\n";
  std::string warned; // a specimen off its porosity target, a stage that gave up: the reader should know
  for (const CaseResult& c : cases)
    if (c.record)
      for (const std::string& warning : split_lines(c.record->warnings))
        warned += fmt::format("<li>{} {}: {}</li>\n", k_of(c), html(c.name), html(warning));
  if (!warned.empty())
    page << "<h3>Warnings</h3>\n<ul>\n" << warned << "</ul>\n";

  page << "<h2>Figures</h2>\n";
  for (const Figure& f : curves)
    page << fmt::format("<h3>{}</h3><img src=\"{}\" alt=\"{}\">\n", html(f.caption), html(f.file), html(f.caption));
  for (const Figure& f : snapshots)
    page << fmt::format("<h3>{}</h3><img src=\"{}\" alt=\"{}\">\n", html(f.caption), html(f.file), html(f.caption));
  if (!problems.empty())
  {
    page << "<h2>What could not be drawn</h2><ul>\n";
    for (const std::string& p : problems)
      page << "<li>" << html(p) << "</li>\n";
    page << "</ul>\n";
  }
  page << "</body></html>\n";
  try
  {
    write_atomically(dir / "claims.json", true, [&](const fs::path& t) { write_text_file(t, json.str()); });
    write_atomically(out / "index.html", true, [&](const fs::path& t) { write_text_file(t, page.str()); });
  }
  catch (...)
  {
    return error_exit_code();
  }
  for (const ClaimVerdict& v : claims)
    fmt::print("claim {:2d}: {}\n", v.claim, v.verdict);
  for (const std::string& p : problems)
    fmt::print(stderr, "warning: {}\n", p);
  fmt::print("{} and {} ({} figures)\n", (out / "index.html").string(), (dir / "claims.json").string(),
             curves.size() + snapshots.size());
  return ok;
}
} // namespace

void add_report_command(CLI::App& app, int& exit_code)
{
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Write the HTML report and the claim verdicts of a study's output directory");
  cmd->add_option("DIR", o->dir, "Output directory of `shearbox study` (its cases/ directory)")->required();
  cmd->add_option("--lab", o->lab, "Lab peak envelope CSV (normal_stress_kPa,peak_shear_stress_kPa; default: the reference's)");
  cmd->footer("Writes DIR/report/index.html with its PNG figures beside it, and DIR/claims.json; both are rewritten "
              "each time (they are made from the cases, which are never touched).");
  cmd->callback([o, &exit_code] { exit_code = report(*o); });
}
} // namespace shearbox::app

// shearbox gap LAB --out DIR: the sim-to-real gap diagnosis (docs/gap.md). Writes DIR/gap.json,
// DIR/index.html with a picture of the gap and, with the UI built, one figure per normal stress
// (lab, the model as it is, the model with the diagnosed effect).
#include "commands.hpp"
#include "whole_number_check.hpp"
#include "error_exit_code.hpp"
#include "html_text.hpp"
#include "study_progress_line.hpp"

#include "gap/gap_diagnosis.hpp"
#include "gap/gap_json.hpp"
#include "io/atomic_file.hpp"
#include "util/error.hpp"

#ifdef SHEARBOX_HAVE_UI
#include "figure/figure_renderer.hpp"
#endif

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <sstream>
#include <regex>
#include <thread>
#include <unistd.h>

namespace shearbox::app
{
namespace
{
namespace fs = std::filesystem;
std::atomic<bool> stop_gap{false};
extern "C" void on_gap_interrupt(int) { stop_gap.store(true); }

struct GapCommandOptions
{
  std::string lab, model, out, candidates, cache;
  std::vector<std::int64_t> seeds{1, 2, 3, 4, 5, 6, 7, 8};
  std::size_t probe_seeds = 3;
  double scale = 0.0;
  double max_shear_mm = 8.0;
  int jobs = 0, threads = 0;
  bool no_rerun = false, rerun_held_out = false, prepare = false, overwrite = false, quiet = false;
};

std::string number(double v, int digits = 3)
{
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : "&ndash;";
}

/// The gap as a picture: for each normal stress a row of bars, one per feature, of
/// (lab - model) / sigma, shaded beyond two sigma; an inline SVG, no image file needed.
std::string gap_picture(const GapDiagnosis& g)
{
  const auto& specs = feature_specs();
  const int bar = 26, gap = 10, left = 210, row_height = 150, top = 30;
  const int width = left + int(g.stresses.size()) * (int(specs.size()) * bar + 40) + 20;
  const int height = top + row_height + 60;
  const double limit = 6.0; // sigma at the edge of the plot
  std::ostringstream svg;
  svg << fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"11\">\n",
                     width, height);
  const int mid = top + row_height / 2;
  const auto y_of = [&](double z) { return mid - int(std::lround(std::clamp(z, -limit, limit) / limit * (row_height / 2))); };
  svg << fmt::format("<text x=\"4\" y=\"{}\">lab above the model</text><text x=\"4\" y=\"{}\">lab below the model</text>\n",
                     top + 10, top + row_height - 2);
  for (double z : {-4.0, -2.0, 0.0, 2.0, 4.0})
    svg << fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-dasharray=\"{}\"/>"
                       "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:+.0f} &#963;</text>\n",
                       left - 5, width - 10, y_of(z), y_of(z), z == 0 ? "#000" : "#bbb", z == 0 ? "" : "3,3", left - 8,
                       y_of(z) + 4, z);
  for (std::size_t i = 0; i < g.stresses.size(); ++i)
  {
    const int x0 = left + int(i) * (int(specs.size()) * bar + 40);
    svg << fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">{:g} kPa{}</text>\n", x0, top - 10, g.stresses[i] / 1e3,
                       g.held_out[i] ? " (held out)" : "");
    for (std::size_t k = 0; k < specs.size(); ++k)
    {
      const int x = x0 + int(k) * bar;
      for (const FeatureGap& f : g.features)
        if (f.normal_stress == g.stresses[i] && f.name == specs[k].name && f.sigma > 0)
        {
          const double z = f.difference() / f.sigma;
          const int y = y_of(z);
          svg << fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{}: lab {} model {} ({:+.1f} sigma)</title></rect>\n",
                             x + 2, std::min(y, mid), bar - gap / 2, std::max(1, std::abs(y - mid)),
                             !f.significant ? "#c8c8c8" : z > 0 ? "#c0392b" : "#2e6fba", f.name, number(f.lab),
                             number(f.sim), z);
        }
      svg << fmt::format("<text transform=\"translate({},{}) rotate(45)\">{}</text>\n", x + 8, top + row_height + 4,
                         html(specs[k].name.substr(0, 14)));
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string feature_table(const GapDiagnosis& g, const std::vector<FeatureGap>& features)
{
  std::ostringstream t;
  t << "<table><tr><th>&sigma;n (kPa)</th><th class=l>feature</th><th>unit</th><th>lab</th><th>model</th>"
       "<th>difference</th><th>&sigma;</th><th>z</th><th></th></tr>\n";
  for (const FeatureGap& f : features)
    t << fmt::format("<tr{}><td>{:g}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:+.1f}</td><td class=l>{}</td></tr>\n",
                     f.significant ? " class=gap" : "", f.normal_stress / 1e3, html(f.name),
                     feature_specs()[feature_index(f.name)].unit, number(f.lab), number(f.sim), number(f.difference()),
                     number(f.sigma, 2), f.sigma > 0 ? f.difference() / f.sigma : 0.0,
                     f.significant ? "gap" : (feature_specs()[feature_index(f.name)].fitted ? "" : "(not fitted)"));
  (void)g;
  t << "</table>\n";
  return t.str();
}

struct Figure
{
  std::string file, caption;
};

std::vector<Figure> stress_figures(const GapDiagnosis& g, const fs::path& dir, std::vector<std::string>& problems)
{
  std::vector<Figure> figures;
#ifdef SHEARBOX_HAVE_UI
  const LabGroups groups = group_lab_tests(g.lab, g.stresses, g.shear_distance);
  for (std::size_t i = 0; i < g.curves.size() && i < groups.tests.size(); ++i)
  {
    const StressCurves& s = g.curves[i];
    figure::FigureRequest r;
    r.kind = figure::FigureKind::Curves;
    r.width = 1500;
    r.height = 560;
    r.overwrite = true;
    std::vector<LabPeak> peaks;
    for (const LabTest* t : groups.tests[i])
      if (t->has_curve)
        r.lab_curves.push_back(t->file);
      else
        peaks.push_back({s.normal_stress, t->peak_shear_stress}); // replicates: drawn at their mean
    r.lab_envelope = peaks;
    if (!s.before.empty())
      r.runs.push_back({"model as it is", s.before, s.normal_stress, 0, true});
    if (!s.after.empty())
      r.runs.push_back({"model with " + g.verdict, s.after, s.normal_stress, 1, true});
    if (r.runs.empty())
      continue;
    const std::string title = fmt::format("{:g} kPa{}", s.normal_stress / 1e3, g.held_out[i] ? " (held out)" : " (fitted)");
    r.stress_title = "shear stress, " + title;
    r.dilation_title = "dilation, " + title;
    const std::string file = fmt::format("gap_{:g}kPa.png", s.normal_stress / 1e3);
    r.out = dir / file;
    try
    {
      figure::render_figure(r);
      figures.push_back({file, title});
    }
    catch (const std::exception& e)
    {
      problems.push_back(fmt::format("figure {}: {}", file, e.what()));
    }
  }
#else
  (void)g;
  (void)dir;
  problems.push_back("this shearbox was built without the UI: no figures (the tables and gap.json are complete)");
#endif
  return figures;
}

std::string report_page(const GapDiagnosis& g, const std::vector<Figure>& figures, const std::vector<std::string>& problems)
{
  std::ostringstream p;
  p << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>shearbox gap diagnosis</title><style>"
       "body{font-family:sans-serif;max-width:1500px;margin:2em auto;color:#222}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}.l{text-align:left}tr.gap{background:#fde8e4}"
       ".verdict{font-size:1.2em;background:#eef4fb;padding:1em;border-left:5px solid #2e6fba}img{max-width:100%}</style></head><body>\n";
  p << "<h1>Sim-to-real gap diagnosis</h1>\n";
  p << fmt::format("<p class=verdict>{}</p>\n", html(g.verdict_text));
  if (std::isfinite(g.gap_before))
    p << fmt::format("<p>Normalised gap on the held-out normal stresses (RMS of (lab &minus; model)/&sigma; over their "
                     "features; about 1 is as close as the scatter allows): <b>{:.2f}</b> for the model as it is{}.</p>\n",
                     g.gap_before,
                     !g.reran ? std::string(", not re-run")
                     : std::isfinite(g.gap_after) ? fmt::format(", <b>{:.2f}</b> re-run with {}", g.gap_after, html(g.verdict))
                                                  : std::string("; the re-run did not complete (notes)"));
  p << "<h2>Inputs</h2><table>\n";
  const auto row = [&](const std::string& k, const std::string& v) {
    p << fmt::format("<tr><th class=l>{}</th><td class=l>{}</td></tr>\n", k, v);
  };
  row("lab data", html(g.lab.source.string()) + (g.lab.envelope_only ? " (peak points only)" : ""));
  std::string tests;
  for (const LabTest& t : g.lab.tests)
    tests += fmt::format("{}{} ({:g} kPa)", tests.empty() ? "" : ", ", html(t.label), t.normal_stress / 1e3);
  row("tests", tests);
  row("model", html(g.model_file));
  row("grains", std::isfinite(g.lab_grain) ? fmt::format("model {:.2f} mm mean, lab {:.2f} mm", 1e3 * g.model_grain, 1e3 * g.lab_grain)
                                           : fmt::format("model {:.2f} mm mean, lab not given", 1e3 * g.model_grain));
  row("shear compared", fmt::format("{:g} mm", 1e3 * g.shear_distance));
  row("packings' features", g.packing_correlation.shrinkage < 1.0
                              ? fmt::format("correlated at one stress, as measured on the model's own runs ({} of them; "
                                            "shrunk {:.0f} % towards independence)", g.packing_correlation.samples,
                                            100.0 * g.packing_correlation.shrinkage)
                              : std::string("taken as independent (too few packings to measure how they go together)"));
  row("replicates", fmt::format("{} packing seeds for the model as it is; each probe on the first {}, compared seed by "
                                "seed{}", g.seeds, g.probe_seeds,
                                g.signature_noise_measured ? "" : " (the probes' own scatter not measured: taken as two "
                                                                  "independent packings')"));
  std::string fitted, held;
  for (std::size_t i = 0; i < g.stresses.size(); ++i)
    (g.held_out[i] ? held : fitted) += fmt::format("{}{:g} kPa", (g.held_out[i] ? held : fitted).empty() ? "" : ", ", g.stresses[i] / 1e3);
  row("verdict fitted at", "every normal stress");
  row("check fitted at", fitted);
  row("checked at (held out of the check's fit)", held);
  row("signature", html(g.signature_dir.string()));
  row("wall time", duration(g.wall_seconds));
  p << "</table>\n";
  if (!g.notes.empty())
  {
    p << "<h2>Notes</h2><ul>\n";
    for (const auto& n : g.notes)
      p << "<li>" << html(n) << "</li>\n";
    p << "</ul>\n";
  }
  p << "<h2>Where the gap lies</h2>\n<p>Each bar is a feature's difference, lab minus model, in standard deviations "
       "of what the comparison can resolve (the model's replicate scatter and the lab's reading uncertainty); grey "
       "bars are within two.</p>\n"
    << gap_picture(g) << feature_table(g, g.features);
  const auto env = [](const Envelope& e) {
    return std::isfinite(e.cohesion) ? fmt::format("c = {:.1f} kPa, &phi; = {:.1f}&deg;", e.cohesion / 1e3, e.friction_angle)
                                     : std::string("&ndash;");
  };
  p << fmt::format("<table><tr><th>envelope</th><th>lab</th><th>model</th></tr><tr><td class=l>peak</td><td>{}</td><td>{}</td></tr>"
                   "<tr><td class=l>residual</td><td>{}</td><td>{}</td></tr></table>\n",
                   env(g.envelopes.lab_peak), env(g.envelopes.model_peak), env(g.envelopes.lab_residual),
                   env(g.envelopes.model_residual));
  p << "<h2>Which effect</h2>\n<p>Each candidate's parameters fitted to the features at every normal stress through its "
       "signature; ranked by BIC = &chi;&sup2; + k ln n (k parameters, n observations). An effect is diagnosed only "
       "when its BIC is at least the verdict's margin below that of <code>recalibration</code> (re-fitting the model's "
       "own parameters: the best by BIC of re-fitting one of them or all, so that a one-parameter effect meets a "
       "one-parameter re-fit on equal terms) and it fits neither curve worse. The verdict comes first.</p>\n";
  {
    std::vector<std::string> draws;
    for (const OwnPackingDraw& d : g.own_packing_draws)
      draws.push_back(d.best.empty() ? fmt::format("seed {}: none", d.seed)
                                     : fmt::format("seed {}: {} by {:.1f}", d.seed, html(d.best), -d.delta_bic));
    p << fmt::format("<p>The margin: {:.1f} BIC units, the strong-evidence {:g} or, if larger, the most by which an "
                     "effect beat the re-fit when each of the model's own packings was diagnosed as if it were the "
                     "lab against the others ({}).</p>\n",
                     g.verdict_margin, strong_evidence, draws.empty() ? std::string("one packing only: not measured") : fmt::format("{}", fmt::join(draws, "; ")));
  }
  p << "<table><tr><th class=l>candidate</th>"
       "<th class=l>fitted parameters (&plusmn; 1 sd)</th><th>explained</th><th>on &tau;</th><th>on dilation</th>"
       "<th>&chi;&sup2;</th><th>BIC</th><th>&Delta;BIC vs recalibration</th></tr>\n";
  for (const RankedEffect& e : g.effects)
  {
    std::string values;
    for (std::size_t a = 0; a < e.fit.keys.size(); ++a)
      values += fmt::format("{}{} = {} &plusmn; {}", values.empty() ? "" : "<br>", e.fit.keys[a], number(e.fit.values[a]),
                            number(e.fit.sd[a], 2));
    const auto pct = [](double f) { return std::isfinite(f) ? fmt::format("{:.0f} %", 100 * f) : std::string("&ndash;"); };
    p << fmt::format("<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1f}</td>"
                     "<td>{:.1f}</td><td>{:+.1f}</td></tr>\n",
                     html(e.fit.name), values, pct(e.explained_fraction), pct(e.explained_stress), pct(e.explained_dilation),
                     e.fit.chi2, e.fit.bic, e.delta_bic);
  }
  p << "</table>\n";
  // The evidence behind the fits: what each probe did to the features, in units of the scatter.
  p << "<h3>The measured signature</h3>\n<p>Each probe's change of the fitted features from the model's own runs on "
       "the same packing seeds (their mean), divided by its own standard deviation (what the probes' scatter leaves "
       "uncertain; |change/sd| &gt; 2 in bold: a change the probes resolve).</p>\n"
       "<table><tr><th class=l>candidate</th><th class=l>parameter</th><th>value (model's)</th><th>&sigma;n (kPa)</th>";
  const auto& specs = feature_specs();
  for (const auto& f : specs)
    if (f.fitted)
      p << "<th>" << html(f.name) << "</th>";
  p << "</tr>\n";
  for (const SignatureAxis& a : g.signature)
    for (std::size_t v = 0; v < a.values.size(); ++v)
    {
      if (a.values[v] == a.off)
        continue;
      for (std::size_t i = 0; i < g.stresses.size(); ++i)
      {
        p << fmt::format("<tr><td class=l>{}</td><td class=l>{}</td><td>{} ({})</td><td>{:g}</td>", html(a.candidate),
                         html(a.key), number(a.values[v]), number(a.off), g.stresses[i] / 1e3);
        for (std::size_t k = 0; k < specs.size(); ++k)
        {
          if (!specs[k].fitted)
            continue;
          const double sd = a.change_variance.empty() ? std::nan("") : std::sqrt(a.change_variance[v][i][k]);
          const double z = sd > 0 ? a.change[v][i][k] / sd : std::nan("");
          if (!std::isfinite(z))
            p << "<td>&ndash;</td>";
          else if (std::abs(z) > 2)
            p << fmt::format("<td><b>{:+.1f}</b></td>", z);
          else
            p << fmt::format("<td>{:+.1f}</td>", z);
        }
        p << "</tr>\n";
      }
    }
  p << "</table>\n<h3>What no candidate explains</h3>\n";
  if (g.unexplained.empty())
    p << "<p>Nothing: after the verdict's fit every fitted feature is within two standard deviations.</p>\n";
  else
  {
    p << "<ul>\n";
    for (const auto& u : g.unexplained)
      p << "<li>" << html(u) << "</li>\n";
    p << "</ul>\n";
  }
  std::string check_values;
  for (std::size_t a = 0; a < g.check_fit.keys.size(); ++a)
    check_values += fmt::format("{}{} = {} &plusmn; {}", check_values.empty() ? "" : ", ", g.check_fit.keys[a],
                                number(g.check_fit.values[a]), number(g.check_fit.sd[a], 2));
  p << "<h2>How far it shrinks</h2>\n<p>The verdict's parameters fitted again without the held-out stresses ("
    << (check_values.empty() ? std::string("none") : check_values)
    << "), and the model re-run at those values: the held-out stresses test a prediction. Before: the model as it "
       "is; after: the re-run; both on the same packing seed.</p>\n<h3>Before</h3>"
    << feature_table(g, g.held_out_before) << "<h3>After</h3>" << feature_table(g, g.held_out_after);
  p << "<h2>Curves</h2>\n";
  for (const Figure& f : figures)
    p << fmt::format("<h3>{}</h3><img src=\"{}\" alt=\"{}\">\n", html(f.caption), html(f.file), html(f.caption));
  if (!problems.empty())
  {
    p << "<h2>What could not be drawn</h2><ul>\n";
    for (const auto& x : problems)
      p << "<li>" << html(x) << "</li>\n";
    p << "</ul>\n";
  }
  p << "</body></html>\n";
  return p.str();
}

/// What `out` holds that no diagnosis writes (a few names): empty for a new or empty folder, one
/// with a gap.json, or what an interrupted or failed one leaves (its re-run, its figures, a
/// half-written file, the signature cache when it was put there; hidden files do not count).
std::vector<std::string> foreign_files(const fs::path& out, const fs::path& cache)
{
  std::vector<std::string> names;
  std::error_code error;
  if (!fs::is_directory(out, error) || fs::exists(out / "gap.json"))
    return names;
  static const std::regex own(R"(rerun|gap_[0-9.e+-]+kPa\.png|.*\.partial-.*)");
  const fs::path cache_path = fs::weakly_canonical(cache, error);
  for (const auto& entry : fs::directory_iterator(out, error))
  {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || std::regex_match(name, own) ||
        (!cache_path.empty() && fs::weakly_canonical(entry.path(), error) == cache_path))
      continue;
    if (names.size() < 4)
      names.push_back(name);
  }
  return names;
}

int gap(const GapCommandOptions& c)
{
  const fs::path out = c.out;
  // --prepare writes nothing into --out, but says now what the diagnosis after it would refuse,
  // rather than after the signature study has run on a cluster.
  const char* const level = c.prepare ? "warning" : "error";
  const char* const then = c.prepare ? "; the diagnosis after this preparation will refuse it:" : ";";
  if (fs::exists(out / "gap.json") && !c.overwrite)
  {
    fmt::print(stderr, "{}: {} already holds a diagnosis (gap.json){} give --overwrite to replace it (its "
                       "runs are kept and reused)\n", level, out.string(), then);
    if (!c.prepare)
      return file_error;
  }
  const fs::path cache = c.cache.empty() ? default_gap_cache() : fs::path(c.cache);
  if (const auto foreign = foreign_files(out, cache); !foreign.empty() && !c.overwrite)
  {
    fmt::print(stderr, "{}: {} holds files that are not a diagnosis ({}){} give a new or empty --out, or "
                       "--overwrite to write the diagnosis beside them (files of its names are replaced)\n",
               level, out.string(), fmt::join(foreign, ", "), then);
    if (!c.prepare)
      return file_error;
  }
  GapOptions o;
  o.lab = c.lab;
  o.model = c.model;
  o.candidates = c.candidates;
  o.cache = cache;
  o.out = out;
  o.seeds = c.seeds;
  o.probe_seeds = c.probe_seeds;
  o.scale = c.scale;
  o.max_shear = 1e-3 * c.max_shear_mm;
  o.rerun = !c.no_rerun;
  o.rerun_held_out_only = c.rerun_held_out;
  o.prepare_only = c.prepare;
  const int cores = std::max(1, int(std::thread::hardware_concurrency()));
  o.jobs = c.jobs > 0 ? c.jobs : cores;
  o.threads = c.threads > 0 ? c.threads : std::max(1, cores / o.jobs);
  o.stop = &stop_gap;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  bool line_open = false;
  auto last = std::chrono::steady_clock::now() - std::chrono::hours(1);
  o.on_message = [&](const std::string& m) {
    if (c.quiet)
      return;
    fmt::print(stderr, "{}[gap] {}\n", line_open ? "\n" : "", m);
    line_open = false;
  };
  o.on_progress = [&](const StudyProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (c.quiet || (!terminal && now - last < std::chrono::seconds(30)))
      return;
    last = now;
    if (terminal)
    {
      fmt::print(stderr, "\r\033[K[gap] {}", progress_line(p));
      line_open = true;
    }
    else
      fmt::print(stderr, "[gap] {}\n", progress_line(p));
  };
  std::signal(SIGINT, on_gap_interrupt);
  std::signal(SIGTERM, on_gap_interrupt);
  std::signal(SIGHUP, on_gap_interrupt);
  GapDiagnosis g;
  const bool out_is_new = !fs::exists(out);
  try
  {
    fs::create_directories(out); // before hours of work: an --out that cannot be made fails now
    g = diagnose_gap(o);
  }
  catch (const GapInterrupted& e)
  {
    fmt::print(stderr, "\n{}\n", e.what());
    return interrupted;
  }
  catch (...)
  {
    std::error_code error;
    if (out_is_new && fs::is_empty(out, error)) // a lab that cannot be used leaves no folder behind
      fs::remove(out, error);
    return error_exit_code();
  }
  if (line_open)
    fmt::print(stderr, "\n");
  if (c.prepare)
  {
    std::error_code error;
    if (out_is_new && fs::is_empty(out, error)) // made only to know it can be; the diagnosis writes it
      fs::remove(out, error);
    for (const auto& n : g.notes) // what the model takes of the lab, before anything runs
      fmt::print(stderr, "note: {}\n", n);
    fmt::print("{}\n", g.signature_dir.string());
    fmt::print(stderr, "signature study written; run it with\n  shearbox study {} --out {}\n(or one case per batch task "
                       "with --case K), then run this command again without --prepare\n",
               (g.signature_dir / "study.toml").string(), g.signature_dir.string());
    return ok;
  }
  std::vector<std::string> problems;
  const std::vector<Figure> figures = stress_figures(g, out, problems);
  try
  {
    const std::string json = gap_json(g);
    write_atomically(out / "gap.json", true, [&](const fs::path& t) { write_text_file(t, json); });
    const std::string page = report_page(g, figures, problems);
    write_atomically(out / "index.html", true, [&](const fs::path& t) { write_text_file(t, page); });
  }
  catch (...)
  {
    return error_exit_code();
  }
  fmt::print("{}\n", g.verdict_text);
  for (std::size_t i = 0; i < std::min<std::size_t>(g.effects.size(), 5); ++i)
    fmt::print("  {}. {:<28} explains {:>4.0f} %  dBIC {:+7.1f}\n", i + 1, g.effects[i].fit.name,
               100 * g.effects[i].explained_fraction, g.effects[i].delta_bic);
  for (const OwnPackingDraw& d : g.own_packing_draws)
    if (!d.best.empty())
      fmt::print("  the model's own seed {} as the lab: {} by {:.1f}\n", d.seed, d.best, -d.delta_bic);
  if (g.verdict_margin > strong_evidence)
    fmt::print("  so an effect had to win by {:.1f}, not {:g}\n", g.verdict_margin, strong_evidence);
  if (std::isfinite(g.gap_before) && std::isfinite(g.gap_after))
    fmt::print("held-out gap {:.2f} -> {:.2f}\n", g.gap_before, g.gap_after);
  else if (std::isfinite(g.gap_before))
    fmt::print("held-out gap {:.2f} ({})\n", g.gap_before, g.reran ? "the re-run did not complete" : "not re-run");
  for (const auto& n : g.notes)
    fmt::print(stderr, "note: {}\n", n);
  for (const auto& x : problems)
    fmt::print(stderr, "warning: {}\n", x);
  fmt::print("{} and {}\n", (out / "index.html").string(), (out / "gap.json").string());
  return ok;
}
} // namespace

void add_gap_command(CLI::App& app, int& exit_code)
{
  auto o = std::make_shared<GapCommandOptions>();
  CLI::App* cmd = app.add_subcommand("gap", "Diagnose the gap between a model and lab data: where, which unmodelled effect, how far it shrinks");
  cmd->add_option("LAB", o->lab, "Folder of lab test CSVs (shear_displacement_mm, shear_stress_kPa, vertical_displacement_mm, "
                                 "normal_stress_kPa; optional dataset.toml), or an envelope CSV")->required();
  cmd->add_option("--out", o->out, "Folder for gap.json, index.html, the figures and the re-run")->required();
  cmd->add_option("--model", o->model, "Model configuration (default: the reference calibration at x3 grains)");
  cmd->add_option("--candidates", o->candidates, "Candidates file (default: resources/gap/candidates.toml)");
  cmd->add_option("--cache", o->cache, "Where signatures are kept (default: $SHEARBOX_CACHE/gap or ~/.cache/shearbox/gap)");
  cmd->add_option("--seeds", o->seeds, "Packing seeds of the model's replicates (default: 1-8)")
    ->delimiter(',')
    ->check(whole_number_check());
  cmd->add_option("--probe-seeds", o->probe_seeds,
                  "The probes run on the first N of the seeds (default: 3; 1 is a third of the cost, and noisier)")
    ->check(CLI::PositiveNumber);
  cmd->add_option("--scale", o->scale, "Grain up-scaling factor of the model (default: the model's)")->check(CLI::Range(1.0, 10.0));
  cmd->add_option("--max-shear", o->max_shear_mm, "Longest shear the model runs, mm")->check(CLI::Range(0.5, 20.0));
  cmd->add_option("-j,--jobs", o->jobs, "Simulations at once (default: the cores)");
  cmd->add_option("--threads", o->threads, "Solver threads per simulation (default: cores / jobs)");
  cmd->add_flag("--no-rerun", o->no_rerun, "Do not re-run the model with the verdict (the held-out gap is then not re-measured)");
  cmd->add_flag("--rerun-held-out-only", o->rerun_held_out, "Re-run only at the held-out stresses (what the judgement needs)");
  cmd->add_flag("--prepare", o->prepare, "Write the signature study, print its folder and stop (to run its cases elsewhere)");
  cmd->add_flag("--overwrite", o->overwrite, "Replace the diagnosis in --out (its runs are reused)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress lines");
  cmd->footer("Interrupted (Ctrl-C), it continues where it stopped when run again. See docs/gap.md.");
  cmd->callback([o, &exit_code] { exit_code = gap(*o); });
}
} // namespace shearbox::app

// shearbox figure RESULTS.h5 --kind KIND ...: the paper's Figures 5-7 as PNG, with no display.
#include "commands.hpp"
#include "error_exit_code.hpp"

#include "figure/figure_renderer.hpp"
#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace shearbox::app
{
namespace
{
struct FigureOptions
{
  std::vector<std::string> results;
  std::string kind;
  std::string at;
  std::string from;
  std::string out;
  std::string size = "1600x1000";
  int dpi = 0;
  std::string view = "front";
  std::string slab;
  double scale = 0.0;
  double threshold = 0.0;
  bool chain_lines = false;
  std::string colour = "radius";
  std::vector<std::string> lab;
  std::string axis = "displacement";
  bool replicates = false;
  bool overwrite = false;
};

/// "0,2,4" (mm) -> metres.
std::vector<double> parse_millimetres(const std::string& text, const char* option)
{
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size() && !text.empty())
  {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto value = parse_finite_number(item);
    if (!value)
      throw figure::FigureError(fmt::format("{} {}: '{}' is not a number of millimetres", option,
                                            text, item));
    values.push_back(1e-3 * *value);
    if (comma == std::string::npos)
      break;
    start = comma + 1;
  }
  return values;
}

figure::FigureRequest request_from(const FigureOptions& o)
{
  figure::FigureRequest r;
  r.kind = figure::parse_figure_kind(o.kind);
  for (const auto& path : o.results)
    r.results.emplace_back(path);
  if (!o.at.empty())
    r.at = parse_millimetres(o.at, "--at");
  if (!o.from.empty())
  {
    const auto from = parse_millimetres(o.from, "--from");
    if (from.size() != 1)
      throw figure::FigureError(fmt::format("--from {}: expected one displacement in mm", o.from));
    r.from = from.front();
  }
  int width = 0, height = 0;
  char x = 0;
  if (std::sscanf(o.size.c_str(), "%d%c%d", &width, &x, &height) != 3 || (x != 'x' && x != 'X'))
    throw figure::FigureError(fmt::format("--size {}: expected WIDTHxHEIGHT in pixels, e.g. 1600x1000", o.size));
  r.width = width;
  r.height = height;
  r.dpi = o.dpi;
  try
  {
    r.view = scene::parse_view_direction(o.view);
    r.colour = scene::parse_particle_quantity(o.colour);
  }
  catch (const std::invalid_argument& e)
  {
    throw figure::FigureError(e.what());
  }
  if (!o.slab.empty())
  {
    const auto bounds = parse_millimetres(o.slab, "--slab");
    if (bounds.size() != 2)
      throw figure::FigureError(fmt::format("--slab {}: expected Y0,Y1 in mm", o.slab));
    r.slab = scene::Slab{bounds[0], bounds[1]};
  }
  r.scale = o.scale;
  r.force_threshold = o.threshold;
  r.chain_lines = o.chain_lines;
  for (const auto& path : o.lab)
    r.lab_curves.emplace_back(path);
  if (o.axis == "displacement")
    r.axis = scene::CurveAxis::Displacement;
  else if (o.axis == "strain")
    r.axis = scene::CurveAxis::Strain;
  else
    throw figure::FigureError(fmt::format("--axis {}: allowed are displacement, strain", o.axis));
  r.replicate_bands = o.replicates;
  r.out = o.out;
  r.overwrite = o.overwrite;
  return r;
}

int run_figure(const FigureOptions& options)
{
  try
  {
    const auto report = figure::render_figure(request_from(options));
    std::string at;
    for (double d : report.displacements)
      at += fmt::format("{}{:.3g}", at.empty() ? "" : ", ", 1e3 * d);
    fmt::print("wrote {} ({} panel{}{}{}), read {:.2f} s, render {:.2f} s, write {:.2f} s [{}]\n",
               report.written.string(), report.panels, report.panels == 1 ? "" : "s",
               at.empty() ? "" : " at " + at + " mm",
               report.force_scale > 0 ? fmt::format(", full chain width = {:.4g} N", report.force_scale) : "",
               report.read_seconds, report.render_seconds, report.write_seconds, report.backend);
    return ok;
  }
  catch (const figure::FigureFileError& e)
  {
    fmt::print(stderr, "error: {}\n", e.what());
    return file_error;
  }
  catch (const figure::FigureError& e)
  {
    fmt::print(stderr, "error: {}\n", e.what());
    return config_error;
  }
  catch (...)
  {
    try
    {
      return error_exit_code(); // shearbox's own: a configuration, a results file
    }
    catch (const std::runtime_error& e) // what else the rendering throws
    {
      fmt::print(stderr, "error: rendering failed: {}\n", e.what());
      return file_error;
    }
  }
}
} // namespace

void add_figure_command(CLI::App& app, int& exit_code)
{
  auto options = std::make_shared<FigureOptions>();
  auto* cmd = app.add_subcommand(
    "figure", "Render a figure from results, with no display needed (OSMesa): force chains "
              "(paper Fig. 6), displacement vectors (Fig. 7), the coloured specimen, or the "
              "stress and dilation curves (Fig. 5)");
  cmd->add_option("results", options->results, "results.h5 (several for --kind curves, which also reads a curves.csv: a study case that kept only its curves)")
    ->required()
    ->check(CLI::ExistingFile);
  cmd->add_option("--kind", options->kind, "force-chains | displacement | particles | curves")
    ->required();
  cmd->add_option("--at", options->at,
                  "shear displacements in mm, comma separated (default: every snapshot; the last "
                  "one for displacement)");
  cmd->add_option("--from", options->from,
                  "displacement: arrows start at the snapshot at this shear displacement (mm) "
                  "instead of at the start of shear");
  cmd->add_option("--out", options->out, "output PNG (default: <results dir>/<kind>.png)");
  cmd->add_option("--size", options->size, "image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--dpi", options->dpi,
                  "resolution written into the PNG; text is then 9 pt at that resolution")
    ->check(CLI::Range(0, 2400));
  cmd->add_option("--view", options->view, "front (orthographic, the paper's view) | iso")
    ->capture_default_str();
  cmd->add_option("--slab", options->slab, "Y0,Y1 in mm: only what lies in this slab along y");
  cmd->add_option("--scale", options->scale,
                  "force-chains: force in N drawn at full width (default: the largest force over "
                  "all panels); displacement: arrow length per displacement (default 1)");
  cmd->add_option("--threshold", options->threshold, "force-chains: hide contacts below this force (N)");
  cmd->add_flag("--lines", options->chain_lines,
                "force-chains: flat lines, 1-6 px wide by force, instead of cylinders (faster)");
  cmd->add_option("--colour", options->colour,
                  "particles: radius | displacement | vertical-displacement | velocity | spin | "
                  "box-half | contact-count | grain")
    ->capture_default_str();
  cmd->add_option("--lab", options->lab,
                  "curves: lab curve CSV (shear_displacement_mm, shear_stress_kPa[, "
                  "vertical_displacement_mm]); repeatable");
  cmd->add_option("--axis", options->axis, "curves: displacement | strain")->capture_default_str();
  cmd->add_flag("--replicates", options->replicates,
                "curves: the results are replicates of one test (packing seeds): draw their mean over a band of their range");
  cmd->add_flag("--overwrite", options->overwrite, "replace an existing output file");
  cmd->callback([options, &exit_code] { exit_code = run_figure(*options); });
}
} // namespace shearbox::app

#include "figure/figure_renderer.hpp"

#include "figure/png_file.hpp"
#include "figure/snapshot_selection.hpp"
#include "headless/offscreen_window.hpp"
#include "io/config.hpp"
#include "io/curves_csv.hpp"
#include "io/results_file.hpp"
#include "measure/curve_summary.hpp"
#include "scene/curve_plots.hpp"
#include "scene/force_chain_layer.hpp"
#include "scene/specimen_scene.hpp"

#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkGL2PSExporter.h>
#include <vtkRenderer.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace shearbox::figure
{
namespace
{
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Body text in pixels: 9 pt at the requested dpi, else a fraction of the panel height.
int body_font(const FigureRequest& request, int panel_height)
{
  if (request.dpi > 0)
    return std::max(8, static_cast<int>(std::lround(9.0 * request.dpi / 72.0)));
  return std::max(10, panel_height / 40);
}

fs::path output_path(const FigureRequest& request)
{
  if (!request.out.empty() || request.results.empty())
    return request.out;
  const fs::path first = request.results.front();
  return (first.has_parent_path() ? first.parent_path() : fs::path(".")) /
         (std::string(figure_kind_name(request.kind)) + ".png");
}

void check_request(const FigureRequest& request)
{
  if (request.results.empty() && !(request.kind == FigureKind::Curves && !request.runs.empty()))
    throw FigureError("no results file given");
  if (request.kind != FigureKind::Curves && request.results.size() != 1)
    throw FigureError(fmt::format("--kind {} draws one results file, {} were given (only curves "
                                  "overlays several)",
                                  figure_kind_name(request.kind), request.results.size()));
  if (request.width < 16 || request.height < 16 || request.width > 16384 || request.height > 16384)
    throw FigureError(fmt::format("--size {}x{} is outside 16..16384 pixels per side",
                                  request.width, request.height));
  if (request.dpi < 0 || request.dpi > 2400)
    throw FigureError(fmt::format("--dpi {} is outside 0..2400", request.dpi));
  if (request.slab && !(request.slab->y_max > request.slab->y_min))
    throw FigureError(fmt::format("--slab {:g},{:g}: the second value must be larger",
                                  1e3 * request.slab->y_min, 1e3 * request.slab->y_max));
  if (request.scale < 0 || !std::isfinite(request.scale))
    throw FigureError(fmt::format("--scale {:g} must be a positive number", request.scale));
  if (request.force_threshold < 0 || !std::isfinite(request.force_threshold))
    throw FigureError(fmt::format("--threshold {:g} must be a force of 0 N or more", request.force_threshold));
  const fs::path out = output_path(request);
  const std::string extension = out.extension().string();
  if (extension != ".png" && extension != ".svg" && extension != ".pdf")
    throw FigureError(fmt::format("--out {}: the file name must end in .png, or .svg/.pdf for "
                                  "--kind curves", out.string()));
  if (extension != ".png" && request.kind != FigureKind::Curves)
    throw FigureError(fmt::format("--out {}: vector output (.svg, .pdf) is only made for --kind "
                                  "curves; use .png", out.string()));
  if (fs::exists(out) && !request.overwrite)
    throw FigureFileError(fmt::format("'{}' already exists; pass --overwrite to replace it", out.string()));
}

scene::SceneOptions options_for(const FigureRequest& request)
{
  scene::SceneOptions options;
  options.slab = request.slab;
  switch (request.kind)
  {
  case FigureKind::ForceChains:
    options.particles = false;
    options.force_chains = true;
    options.force_threshold = request.force_threshold;
    options.chains_as_lines = request.chain_lines;
    break;
  case FigureKind::Displacement:
    options.particles = false;
    options.displacement_vectors = true;
    options.displacement_scale = request.scale > 0 ? request.scale : 1.0;
    break;
  case FigureKind::Particles:
    options.colour_by = request.colour;
    break;
  case FigureKind::Curves:
    break;
  }
  return options;
}

/// Columns and rows for `n` panels: one row up to three, 2 x 2 for four, then rows of three.
std::pair<int, int> grid_for(int n)
{
  if (n <= 3)
    return {n, 1};
  if (n == 4)
    return {2, 2};
  return {3, (n + 2) / 3};
}

/// The curve charts as SVG or PDF through GL2PS: lines and text stay vectors.
void write_vector(vtkRenderWindow* window, const fs::path& path, bool overwrite)
{
  const fs::path temp = temporary_beside(path);
  auto exporter = vtkSmartPointer<vtkGL2PSExporter>::New();
  exporter->SetRenderWindow(window);
  if (path.extension() == ".svg")
    exporter->SetFileFormatToSVG();
  else
    exporter->SetFileFormatToPDF();
  exporter->SetFilePrefix((temp.parent_path() / temp.stem()).c_str()); // the exporter adds the extension
  exporter->CompressOff();
  exporter->SetSortToSimple();
  exporter->DrawBackgroundOn();
  exporter->TextAsPathOff();
  exporter->SilentOn();
  exporter->Write();
  move_into_place(temp, path, overwrite);
}
/// The curves of a run that kept only its curves.csv (a study's `keep = ["curves"]`): its normal
/// stress from the config.toml beside it, else from the curve itself.
RunResult curves_only(const fs::path& path)
{
  RunResult r;
  r.curve = read_curves_csv(path);
  const fs::path config = path.parent_path() / "config.toml";
  if (fs::exists(config))
    r.parameters = load_config(config);
  else if (const CurveSummary s = summarize_curve(r.curve); s.has_shear) // the servo's target, near enough: to 0.1 kPa
    r.parameters.set("test.normal_stress", 100.0 * std::round(s.mean_normal_stress / 100.0));
  return r;
}
} // namespace

FigureReport render_figure(const FigureRequest& request)
{
  check_request(request);
  FigureReport report;
  report.written = output_path(request);

  auto clock = Clock::now();
  std::vector<RunResult> results;
  for (const auto& path : request.results)
    results.push_back(request.kind == FigureKind::Curves && path.extension() == ".csv" ? curves_only(path)
                                                                                       : read_results(path));
  report.read_seconds = seconds_since(clock);

  clock = Clock::now();
  headless::OffscreenWindow window(request.width, request.height);
  report.backend = window.description();

  // Scenes must outlive the render.
  std::vector<std::unique_ptr<scene::SpecimenScene>> scenes;
  std::unique_ptr<scene::CurvePlots> plots;
  // The whole image, white: it holds the curve charts, or lies under the panels (an empty grid
  // cell would otherwise stay black).
  auto backdrop = vtkSmartPointer<vtkRenderer>::New();
  backdrop->SetBackground(1, 1, 1);
  window.window()->AddRenderer(backdrop);

  if (request.kind == FigureKind::Curves)
  {
    std::vector<scene::PlotRun> runs = request.runs;
    for (std::size_t r = 0; r < results.size(); ++r)
    {
      const double sigma = results[r].parameters.real("test.normal_stress");
      // "runs/r160/results.h5" is labelled r160, "r160.h5" r160.
      std::string label = request.results[r].stem().string();
      if ((label == "results" || label == "curves") && request.results[r].has_parent_path())
        label = fs::absolute(request.results[r]).parent_path().filename().string();
      runs.push_back({fmt::format("{} ({:g} kPa)", label, 1e-3 * sigma), results[r].curve, sigma});
      if (scene::shear_stage(results[r].curve).empty())
        throw FigureError(fmt::format("'{}' has no recorded shear stage to plot",
                                      request.results[r].string()));
    }
    // Files given as replicates of one test: one series, one legend entry.
    if (request.replicate_bands && request.runs.empty() && runs.size() > 1)
    {
      for (const scene::PlotRun& run : runs)
        if (run.normal_stress != runs.front().normal_stress)
          throw FigureError("--replicates: the results are of different normal stresses, so not replicates of one test");
      const std::string label = fmt::format("mean and range of {} runs ({:g} kPa)", runs.size(), 1e-3 * runs.front().normal_stress);
      for (scene::PlotRun& run : runs)
      {
        run.label = label;
        run.colour = 0;
        run.in_legend = &run == &runs.front();
      }
    }
    std::vector<LabCurve> lab;
    for (const auto& path : request.lab_curves)
      lab.push_back(read_lab_curve(path));
    std::vector<LabPeak> envelope;
    if (request.lab_envelope)
      envelope = *request.lab_envelope;
    else if (fs::exists(default_lab_envelope_path()))
      envelope = read_lab_envelope(default_lab_envelope_path());
    plots = std::make_unique<scene::CurvePlots>();
    plots->set_replicate_bands(request.replicate_bands);
    plots->show(runs, lab, envelope, request.axis);
    if (!request.stress_title.empty())
      plots->set_titles(request.stress_title, request.dilation_title);
    plots->set_font_size(body_font(request, request.height));
    auto actor = vtkSmartPointer<vtkContextActor>::New();
    actor->GetScene()->AddItem(plots->item());
    backdrop->AddActor(actor);
    report.panels = 1;
  }
  else
  {
    auto chosen = select_snapshots(results.front().snapshots, request.at, request.results.front().string());
    if (request.kind == FigureKind::Displacement && request.at.empty())
      chosen = {chosen.back()}; // vectors over the whole shear by default
    scene::SceneOptions options = options_for(request);
    if (request.from)
    {
      if (request.kind != FigureKind::Displacement)
        throw FigureError("--from is for --kind displacement");
      const auto reference = select_snapshots(results.front().snapshots, {*request.from},
                                              request.results.front().string());
      options.displacement_reference = std::make_shared<const Snapshot>(*reference.front());
    }
    if (request.kind == FigureKind::ForceChains)
    {
      // One force scale for every panel so the pictures compare (as in the paper's Fig. 6).
      double largest = 0.0;
      for (const auto* s : chosen)
        largest = std::max(largest, scene::ForceChainLayer::largest_force(*s));
      options.force_scale = request.scale > 0 ? request.scale : largest;
      report.force_scale = options.force_scale;
    }
    const auto [columns, rows] = grid_for(static_cast<int>(chosen.size()));
    const int panel_height = request.height / rows;
    for (std::size_t p = 0; p < chosen.size(); ++p)
    {
      const int column = static_cast<int>(p) % columns;
      const int row = static_cast<int>(p) / columns;
      auto scene = std::make_unique<scene::SpecimenScene>();
      scene->renderer()->SetViewport(static_cast<double>(column) / columns,
                                     1.0 - static_cast<double>(row + 1) / rows,
                                     static_cast<double>(column + 1) / columns,
                                     1.0 - static_cast<double>(row) / rows);
      options.title = request.from ? fmt::format("x = {:.1f} -> {:.1f} mm", 1e3 * *request.from,
                                                 1e3 * chosen[p]->shear_displacement)
                                   : fmt::format("x = {:.1f} mm", 1e3 * chosen[p]->shear_displacement);
      scene->set_font_size(body_font(request, panel_height));
      window.window()->AddRenderer(scene->renderer());
      scene->show(*chosen[p], options);
      scene->reset_camera(request.view);
      report.displacements.push_back(chosen[p]->shear_displacement);
      scenes.push_back(std::move(scene));
    }
    report.panels = static_cast<int>(chosen.size());
  }
  auto image = window.render();
  report.render_seconds = seconds_since(clock);

  clock = Clock::now();
  if (report.written.extension() == ".png")
    write_png(image, report.written, request.dpi, request.overwrite);
  else
    write_vector(window.window(), report.written, request.overwrite);
  report.write_seconds = seconds_since(clock);
  return report;
}
} // namespace shearbox::figure

// shearbox info RESULTS.h5: what a finished (or interrupted) run found and how it was run. Given
// a checkpoint.h5 instead, it shows what the stopped run recorded so far and how to continue it.
#include "commands.hpp"
#include "error_exit_code.hpp"

#include "io/checkpoint_file.hpp"
#include "io/results_file.hpp"
#include "io/summary_json.hpp"
#include "measure/curve_summary.hpp"
#include "measure/inertial_number.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

namespace shearbox::app
{
namespace
{
int print_info(const std::string& path, bool all_parameters, bool json)
{
  RunResult r;
  std::optional<CheckpointRecord> checkpoint; // where a checkpoint's run stopped (its results moved to r)
  try
  {
    if (is_checkpoint_file(path))
    {
      checkpoint = read_checkpoint_record(path);
      r = std::move(checkpoint->recorded);
    }
    else
      r = read_results(path);
  }
  catch (...)
  {
    return error_exit_code();
  }
  if (json)
  {
    fmt::print("{}", summary_json(r));
    return ok;
  }
  const RunInfo& i = r.info;
  const Parameters& p = r.parameters;
  fmt::print("{}\n", path);
  if (checkpoint)
  {
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    const std::string next =
      checkpoint->other_build.empty()
        ? fmt::format("continue it with `shearbox run CONFIG --out {} --resume` (CONFIG: the configuration it "
                      "was started with)",
                      dir.empty() ? std::string(".") : dir.string())
        : "this build cannot continue it: " + checkpoint->other_build;
    fmt::print("  CHECKPOINT        of a stopped run, in its {} stage at step {}: what it recorded so far is "
               "below; {}\n",
               stage_name(checkpoint->progress.stage), i.steps, next);
  }
  else
    fmt::print("  status            {}\n", i.status);
  fmt::print("  written           {} by shearbox {}\n", i.created, i.shearbox_version);
  fmt::print("  particles         {} (solid volume {:.4g} mm^3)\n", i.particle_count, i.solid_volume * 1e9);
  fmt::print("  time step         {:.4g} s ({:.2f} x critical {:.4g} s), {} steps, {:.1f} s wall, {} threads\n",
             i.time_step, i.critical_time_step > 0 ? i.time_step / i.critical_time_step : 0.0,
             i.critical_time_step, i.steps, i.wall_seconds, i.threads);
  if (i.preparation_steps > 0)
    fmt::print("  wall time         preparation {:.1f} s ({} steps), shear {:.1f} s ({} steps, {:.0f} steps/s)\n",
               i.preparation_seconds, i.preparation_steps, i.wall_seconds - i.preparation_seconds,
               i.steps - i.preparation_steps,
               i.wall_seconds > i.preparation_seconds
                 ? double(i.steps - i.preparation_steps) / (i.wall_seconds - i.preparation_seconds)
                 : 0.0);
  if (i.density_scale != 1.0)
    fmt::print("  DENSITY SCALING   x{:g}\n", i.density_scale);
  for (const std::string& warning : split_lines(i.warnings))
    fmt::print("  WARNING           {}\n", warning);
  fmt::print("  test              sigma_n target {:.4g} kPa, shear {:.4g} mm at {:.4g} m/s\n",
             p.real("test.normal_stress") / 1e3, p.real("test.shear_displacement") * 1e3,
             p.real("test.shear_velocity"));
  fmt::print("  material          mu {:.3g}, mu_r {:.3g}, wall mu {:.3g}, E* {:.3g} Pa, kn/ks {:.3g}, "
             "density {:.4g} kg/m^3, damping {:.2g}\n",
             p.real("material.friction"), p.real("material.rolling_friction"), p.real("material.wall_friction"),
             p.real("material.emod"), p.real("material.stiffness_ratio"), p.real("material.density"),
             p.real("material.local_damping"));
  fmt::print("  specimen          porosity {:.3g}, D {:.4g}-{:.4g} mm x{:g} by {}, seed {}\n",
             p.real("specimen.porosity"), p.real("specimen.diameter_min") * 1e3,
             p.real("specimen.diameter_max") * 1e3, p.real("specimen.scale"),
             p.text("specimen.size_distribution"), p.integer("specimen.seed"));
  if (p.text("specimen.grain_shape") == "clump")
    fmt::print("  grain shape       clumps of {} spheres in a row, aspect ratio {:.3g} (D: the sphere of "
               "the same volume)\n",
               p.integer("specimen.clump_spheres"), p.real("specimen.clump_aspect_ratio"));
  const double inertial = inertial_number(p, i.specimen_height);
  fmt::print("  inertial number   I = {:.2g} ({})\n", inertial,
             inertial < quasi_static_inertial_number ? "quasi-static: below 1e-3"
                                                     : "ABOVE 1e-3: shearing too fast to be quasi-static");
  const CurveSummary s = summarize_curve(r.curve);
  if (s.has_shear)
  {
    fmt::print("  specimen height   {:.3f} mm, porosity {:.4f} at the start of shear\n",
               i.specimen_height * 1e3, s.initial_porosity);
    fmt::print("  peak              tau {:.2f} kPa at {:.2f} mm, tau/sigma_n {:.3f}\n",
               s.peak_shear_stress / 1e3, s.peak_displacement * 1e3, s.peak_stress_ratio);
    fmt::print("  residual          tau {:.2f} kPa, tau/sigma_n {:.3f} (last 20 % of the shear)\n",
               s.residual_shear_stress / 1e3, s.residual_stress_ratio);
    const double target = p.real("test.normal_stress");
    fmt::print("  mean sigma_n      {:.2f} kPa during shear ({:+.2f} % of the target), largest "
               "excursion {:.1f} % of the mean\n",
               s.mean_normal_stress / 1e3, 100.0 * (s.mean_normal_stress - target) / target,
               100.0 * s.max_normal_stress_excursion);
    fmt::print("  max contraction   {:.4f} mm (at {:.2f} mm)\n", s.max_contraction * 1e3,
               s.max_contraction_displacement * 1e3);
    fmt::print("  max dilation      {:.4f} mm; final vertical displacement {:+.4f} mm at {:.2f} mm\n",
               s.max_dilation * 1e3, s.final_vertical_displacement * 1e3, s.final_shear_displacement * 1e3);
    if (!r.curve.empty() && r.curve.back().escaped_grains > 0)
      fmt::print("  escaped grains    {} left the box through the {:.3g} mm gap (removed)\n",
                 r.curve.back().escaped_grains, p.real("box.gap") * 1e3);
    fmt::print("  dilation rate     dv/du {:+.3f} at most (dilatancy angle {:+.1f} deg, around {:.2f} mm)\n",
               s.max_dilation_rate, std::atan(s.max_dilation_rate) * 180.0 / std::numbers::pi,
               s.max_dilation_rate_displacement * 1e3);
  }
  else
    fmt::print("  (no shear stage recorded)\n");
  fmt::print("  curve points      {}\n", r.curve.size());
  fmt::print("  snapshots         {}:", r.snapshots.size());
  for (const Snapshot& snap : r.snapshots)
    fmt::print(" {:.2f} mm ({} contacts)", snap.shear_displacement * 1e3, snap.contact_pair.size());
  fmt::print("\n");
  if (all_parameters)
  {
    fmt::print("  parameters:\n");
    for (const ParameterSpec& spec : parameter_table())
      fmt::print("    {:<32} = {} {}\n", spec.key, format_value(p.value(spec.key)), spec.unit == "-" ? "" : spec.unit);
  }
  return ok;
}
} // namespace

void add_info_command(CLI::App& app, int& exit_code)
{
  auto path = std::make_shared<std::string>();
  auto all = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("info", "Summarize a results file: peak and residual stress, dilation, run parameters");
  cmd->add_option("RESULTS", *path, "results.h5 written by shearbox run (or its checkpoint.h5)")->required();
  cmd->add_flag("-a,--all", *all, "Also list every parameter");
  cmd->add_flag("--json", *json,
                "Print the status, every parameter and the curve features as one JSON object (SI units)");
  cmd->callback([path, all, json, &exit_code] { exit_code = print_info(*path, *all, *json); });
}
} // namespace shearbox::app

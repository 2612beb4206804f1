#include "io/summary_json.hpp"

#include "io/toml_value.hpp"
#include "measure/curve_summary.hpp"

#include <toml++/toml.h>

#include <sstream>

namespace shearbox
{
std::string summary_json(const RunResult& result)
{
  const RunInfo& i = result.info;
  toml::table parameters;
  for (const ParameterSpec& spec : parameter_table())
    insert_value(parameters, spec.key, result.parameters.value(spec.key));

  toml::array warnings;
  for (const std::string& line : split_lines(i.warnings))
    warnings.push_back(line);

  const CurveSummary s = summarize_curve(result.curve);
  toml::table summary{
    {"has_shear", s.has_shear},
    {"peak_shear_stress_Pa", s.peak_shear_stress},
    {"peak_displacement_m", s.peak_displacement},
    {"peak_stress_ratio", s.peak_stress_ratio},
    {"residual_shear_stress_Pa", s.residual_shear_stress},
    {"residual_stress_ratio", s.residual_stress_ratio},
    {"initial_porosity", s.initial_porosity},
    {"mean_normal_stress_Pa", s.mean_normal_stress},
    {"max_normal_stress_excursion", s.max_normal_stress_excursion},
    {"max_contraction_m", s.max_contraction},
    {"max_contraction_displacement_m", s.max_contraction_displacement},
    {"max_dilation_m", s.max_dilation},
    {"max_dilation_rate", s.max_dilation_rate},
    {"max_dilation_rate_displacement_m", s.max_dilation_rate_displacement},
    {"final_vertical_displacement_m", s.final_vertical_displacement},
    {"final_shear_displacement_m", s.final_shear_displacement},
    {"escaped_grains", result.curve.empty() ? std::int64_t(0) : result.curve.back().escaped_grains},
  };
  toml::table root{
    {"status", i.status},
    {"shearbox_version", i.shearbox_version},
    {"particles", i.particle_count},
    {"steps", i.steps},
    {"wall_seconds", i.wall_seconds},
    {"preparation_seconds", i.preparation_seconds},
    {"preparation_steps", i.preparation_steps},
    {"warnings", std::move(warnings)},
    {"threads", i.threads},
    {"time_step_s", i.time_step},
    {"specimen_height_m", i.specimen_height},
    {"parameters", std::move(parameters)},
    {"summary", std::move(summary)},
  };
  std::ostringstream out;
  out << toml::json_formatter{root} << "\n";
  return out.str();
}
} // namespace shearbox

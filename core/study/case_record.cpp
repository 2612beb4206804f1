#include "study/case_record.hpp"

#include "io/atomic_file.hpp"

#include <toml++/toml.h>

#include <sstream>

namespace shearbox
{
void write_case_record(const std::filesystem::path& path, const CaseRecord& r)
{
  const CurveSummary& s = r.summary;
  toml::table summary{
    {"has_shear", s.has_shear},
    {"initial_porosity", s.initial_porosity},
    {"peak_shear_stress_Pa", s.peak_shear_stress},
    {"peak_displacement_m", s.peak_displacement},
    {"peak_stress_ratio", s.peak_stress_ratio},
    {"residual_shear_stress_Pa", s.residual_shear_stress},
    {"residual_stress_ratio", s.residual_stress_ratio},
    {"mean_normal_stress_Pa", s.mean_normal_stress},
    {"max_normal_stress_excursion", s.max_normal_stress_excursion},
    {"max_contraction_m", s.max_contraction},
    {"max_contraction_displacement_m", s.max_contraction_displacement},
    {"max_dilation_m", s.max_dilation},
    {"max_dilation_rate", s.max_dilation_rate},
    {"max_dilation_rate_displacement_m", s.max_dilation_rate_displacement},
    {"final_vertical_displacement_m", s.final_vertical_displacement},
    {"final_shear_displacement_m", s.final_shear_displacement},
  };
  toml::table root{
    {"status", r.status},          {"error", r.error},       {"wall_seconds", r.wall_seconds},
    {"particles", r.particles},    {"steps", r.steps},       {"finished", r.finished},
    {"warnings", r.warnings},
    {"summary", std::move(summary)},
  };
  std::ostringstream text;
  text << "# How this case of a study ended (written by shearbox study; read when it resumes).\n"
       << root << "\n";
  write_atomically(path, true, [&](const std::filesystem::path& temp) { write_text_file(temp, text.str()); });
}

std::optional<CaseRecord> read_case_record(const std::filesystem::path& path)
{
  if (!std::filesystem::exists(path))
    return std::nullopt;
  toml::table root;
  try
  {
    root = toml::parse_file(path.string());
  }
  catch (const toml::parse_error&)
  {
    return std::nullopt;
  }
  CaseRecord r;
  r.status = root["status"].value_or(std::string());
  if (r.status.empty())
    return std::nullopt;
  r.error = root["error"].value_or(std::string());
  r.wall_seconds = root["wall_seconds"].value_or(0.0);
  r.particles = root["particles"].value_or(std::int64_t(0));
  r.steps = root["steps"].value_or(std::int64_t(0));
  r.finished = root["finished"].value_or(std::string());
  r.warnings = root["warnings"].value_or(std::string());
  const auto s = root["summary"];
  CurveSummary& c = r.summary;
  c.has_shear = s["has_shear"].value_or(false);
  c.initial_porosity = s["initial_porosity"].value_or(0.0);
  c.peak_shear_stress = s["peak_shear_stress_Pa"].value_or(0.0);
  c.peak_displacement = s["peak_displacement_m"].value_or(0.0);
  c.peak_stress_ratio = s["peak_stress_ratio"].value_or(0.0);
  c.residual_shear_stress = s["residual_shear_stress_Pa"].value_or(0.0);
  c.residual_stress_ratio = s["residual_stress_ratio"].value_or(0.0);
  c.mean_normal_stress = s["mean_normal_stress_Pa"].value_or(0.0);
  c.max_normal_stress_excursion = s["max_normal_stress_excursion"].value_or(0.0);
  c.max_contraction = s["max_contraction_m"].value_or(0.0);
  c.max_contraction_displacement = s["max_contraction_displacement_m"].value_or(0.0);
  c.max_dilation = s["max_dilation_m"].value_or(0.0);
  c.max_dilation_rate = s["max_dilation_rate"].value_or(0.0);
  c.max_dilation_rate_displacement = s["max_dilation_rate_displacement_m"].value_or(0.0);
  c.final_vertical_displacement = s["final_vertical_displacement_m"].value_or(0.0);
  c.final_shear_displacement = s["final_shear_displacement_m"].value_or(0.0);
  return r;
}
} // namespace shearbox

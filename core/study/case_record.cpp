#include "study/case_record.hpp"

#include "io/atomic_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <vector>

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

std::optional<CaseRecord> read_case_record(const std::filesystem::path& path, std::string* why)
{
  const auto damaged = [&](std::string reason) -> std::optional<CaseRecord> {
    if (why)
      *why = std::move(reason);
    return std::nullopt;
  };
  if (why)
    why->clear();
  if (!std::filesystem::exists(path))
    return std::nullopt;
  toml::table root;
  try
  {
    root = toml::parse_file(path.string());
  }
  catch (const toml::parse_error& e)
  {
    return damaged(fmt::format("{}:{}: {}", path.string(), e.source().begin.line, e.description()));
  }
  CaseRecord r;
  r.status = root["status"].value_or(std::string());
  if (r.status.empty())
    return damaged(fmt::format("{} has no status", path.string()));
  r.error = root["error"].value_or(std::string());
  r.wall_seconds = root["wall_seconds"].value_or(0.0);
  r.particles = root["particles"].value_or(std::int64_t(0));
  r.steps = root["steps"].value_or(std::int64_t(0));
  r.finished = root["finished"].value_or(std::string());
  r.warnings = root["warnings"].value_or(std::string());
  const auto s = root["summary"];
  CurveSummary& c = r.summary;
  c.has_shear = s["has_shear"].value_or(false);
  // A complete case's numbers are what the report judges by: one missing is a damaged file, not a 0.
  std::vector<std::string> missing;
  const auto number = [&](const char* key, double& to) {
    const std::optional<double> value = s[key].value<double>();
    if (!value) // absent, or not a number ("abc"); a NaN the run wrote is its number
      missing.push_back(key);
    to = value.value_or(0.0);
  };
  number("initial_porosity", c.initial_porosity);
  number("peak_shear_stress_Pa", c.peak_shear_stress);
  number("peak_displacement_m", c.peak_displacement);
  number("peak_stress_ratio", c.peak_stress_ratio);
  number("residual_shear_stress_Pa", c.residual_shear_stress);
  number("residual_stress_ratio", c.residual_stress_ratio);
  number("mean_normal_stress_Pa", c.mean_normal_stress);
  number("max_normal_stress_excursion", c.max_normal_stress_excursion);
  number("max_contraction_m", c.max_contraction);
  number("max_contraction_displacement_m", c.max_contraction_displacement);
  number("max_dilation_m", c.max_dilation);
  number("max_dilation_rate", c.max_dilation_rate);
  number("max_dilation_rate_displacement_m", c.max_dilation_rate_displacement);
  number("final_vertical_displacement_m", c.final_vertical_displacement);
  number("final_shear_displacement_m", c.final_shear_displacement);
  if (r.status == "complete" && !missing.empty())
    return damaged(fmt::format("{} says complete but lacks summary.{}", path.string(), fmt::join(missing, ", summary.")));
  return r;
}

std::optional<CaseRecord> read_case_outcome(const std::filesystem::path& path)
{
  std::string why;
  std::optional<CaseRecord> record = read_case_record(path, &why);
  if (record || why.empty())
    return record;
  CaseRecord damaged;
  damaged.status = "failed";
  damaged.error = fmt::format("{}; --retry-failed runs it again (over its files)", why);
  return damaged;
}
} // namespace shearbox

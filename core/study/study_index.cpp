#include "study/study_index.hpp"

#include "io/atomic_file.hpp"
#include "io/toml_value.hpp"
#include "protocol/run_result.hpp"
#include "study/case_runner.hpp"
#include "study/study_runner.hpp"
#include "util/error.hpp"
#include "util/iso_time.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <optional>
#include <set>
#include <sstream>

namespace shearbox
{
namespace
{
std::string csv_field(const std::string& text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
    return text;
  std::string quoted = "\"";
  for (char ch : text)
    quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}
} // namespace

StudyIndex::StudyIndex(std::filesystem::path out, std::string study_file, std::vector<StudyCase> cases)
  : out_(std::move(out)), study_file_(std::move(study_file)), cases_(std::move(cases)), checked_(cases_.size())
{
  // Resolved once, as the runner does: an edit of the base file while the study runs changes
  // neither what runs nor what the index expects.
  for (const StudyCase& c : cases_)
    wanted_.push_back(resolve_case(c));
}

const std::string& StudyIndex::mismatch(std::size_t i, const std::string& finished)
{
  auto& [when, why] = checked_[i];
  if (!when || *when != finished)
  {
    const CaseFiles files(case_directory(out_, cases_[i]));
    why = finished_case_mismatch(files, wanted_[i]);
    when = finished;
  }
  return why;
}

void StudyIndex::write()
{
  const std::filesystem::path& out = out_;
  const std::vector<StudyCase>& cases = cases_;
  // Every key varied anywhere is a column; a case that does not vary it leaves it empty.
  std::vector<std::string> varied;
  for (const StudyCase& c : cases)
    for (const auto& [key, value] : c.varied)
      if (std::find(varied.begin(), varied.end(), key) == varied.end())
        varied.push_back(key);

  toml::array rows;
  std::ostringstream csv;
  csv << "index,name,study,case";
  for (const std::string& key : varied)
    csv << ',' << key;
  csv << ",status,peak_shear_stress_kPa,peak_stress_ratio,peak_displacement_mm,residual_shear_stress_kPa,"
         "residual_stress_ratio,mean_normal_stress_kPa,max_normal_stress_excursion,initial_porosity,"
         "max_contraction_mm,max_dilation_mm,max_dilation_rate,final_vertical_displacement_mm,wall_seconds,warnings,error\n";
  for (std::size_t i = 0; i < cases.size(); ++i)
  {
    const StudyCase& c = cases[i];
    const CaseFiles files(case_directory(out, c));
    auto record = read_case_outcome(files.record);
    if (record && record->status == "complete") // of this study as it is now, not as it was
      if (const std::string& error = mismatch(i, record->finished); !error.empty())
      {
        record->status = "failed";
        record->error = error;
      }
    const std::string status = record ? record->status : (std::filesystem::exists(files.checkpoint) ? "started" : "pending");
    toml::table values;
    for (const auto& [key, value] : c.varied)
      insert_value(values, key, value);
    toml::table row{{"index", std::int64_t(c.index)}, {"name", c.name},   {"study", c.study},
                    {"case", c.case_name},            {"status", status}, {"varied", std::move(values)},
                    {"directory", std::filesystem::relative(files.dir, out).string()}};
    if (!c.figure.empty())
      row.insert("figure", c.figure);
    csv << c.index << ',' << csv_field(c.name) << ',' << csv_field(c.study) << ',' << csv_field(c.case_name);
    for (const std::string& key : varied)
    {
      auto it = std::find_if(c.varied.begin(), c.varied.end(), [&](const auto& kv) { return kv.first == key; });
      csv << ',' << (it == c.varied.end() ? std::string() : csv_field(format_case_value(it->second)));
    }
    csv << ',' << status;
    if (record && record->status == "complete")
    {
      const CurveSummary& s = record->summary;
      row.insert("summary", toml::table{{"peak_shear_stress_Pa", s.peak_shear_stress},
                                        {"peak_stress_ratio", s.peak_stress_ratio},
                                        {"peak_displacement_m", s.peak_displacement},
                                        {"residual_shear_stress_Pa", s.residual_shear_stress},
                                        {"residual_stress_ratio", s.residual_stress_ratio},
                                        {"mean_normal_stress_Pa", s.mean_normal_stress},
                                        {"max_normal_stress_excursion", s.max_normal_stress_excursion},
                                        {"initial_porosity", s.initial_porosity},
                                        {"max_contraction_m", s.max_contraction},
                                        {"max_dilation_m", s.max_dilation},
                                        {"max_dilation_rate", s.max_dilation_rate},
                                        {"final_vertical_displacement_m", s.final_vertical_displacement}});
      csv << fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}",
                         s.peak_shear_stress / 1e3, s.peak_stress_ratio, s.peak_displacement * 1e3,
                         s.residual_shear_stress / 1e3, s.residual_stress_ratio, s.mean_normal_stress / 1e3,
                         s.max_normal_stress_excursion, s.initial_porosity, s.max_contraction * 1e3,
                         s.max_dilation * 1e3, s.max_dilation_rate, s.final_vertical_displacement * 1e3);
    }
    else
      csv << ",,,,,,,,,,,,";
    if (record)
    {
      row.insert("wall_seconds", record->wall_seconds);
      if (!record->warnings.empty())
        row.insert("warnings", record->warnings);
      if (!record->error.empty())
        row.insert("error", record->error);
    }
    csv << ',' << (record ? fmt::format("{:.1f}", record->wall_seconds) : std::string()) << ','
        << csv_field(record ? on_one_line(record->warnings) : std::string()) << ',' << csv_field(record ? record->error : std::string()) << '\n';
    rows.push_back(std::move(row));
  }
  toml::table root{{"study_file", study_file_}, {"written", iso_time_now()}, {"cases", std::move(rows)}};
  std::ostringstream json;
  json << toml::json_formatter{root} << '\n';
  write_atomically(out / "study.json", true, [&](const std::filesystem::path& t) { write_text_file(t, json.str()); });
  write_atomically(out / "study.csv", true, [&](const std::filesystem::path& t) { write_text_file(t, csv.str()); });
}
} // namespace shearbox

#include "io/curves_csv.hpp"

#include "io/atomic_file.hpp"
#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace shearbox
{
void write_curves_csv(const std::filesystem::path& path,
                      const std::vector<CurvePoint>& curve,
                      bool overwrite)
{
  const auto& stages = stage_names();
  const auto shear =
    static_cast<std::size_t>(std::find(stages.begin(), stages.end(), "shear") - stages.begin());
  std::string text = "shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,"
                     "vertical_displacement_mm,shear_strain,volumetric_strain,porosity,"
                     "coordination_number,unbalanced_ratio,kinetic_energy_J,time_s,step,escaped_grains,stage\n";
  auto out = std::back_inserter(text);
  // 15 significant digits: all a double reliably carries, without the last-bit noise of the unit
  // conversion (0.3 mm, not 0.30000000000000004). Exact values are in the HDF5 file.
  for (const CurvePoint& p : curve)
  {
    if (p.stage < 0 || static_cast<std::size_t>(p.stage) != shear)
      continue;
    fmt::format_to(out,
                   "{:.15g},{:.15g},{:.15g},{:.15g},",
                   p.shear_displacement * 1e3,
                   p.shear_stress / 1e3,
                   p.normal_stress / 1e3,
                   p.vertical_displacement * 1e3);
    fmt::format_to(out,
                   "{:.15g},{:.15g},{:.15g},{:.15g},{:.15g},{:.15g},{:.15g},{},{},{}\n",
                   p.shear_strain,
                   p.volumetric_strain,
                   p.porosity,
                   p.coordination_number,
                   p.unbalanced_ratio,
                   p.kinetic_energy,
                   p.time,
                   p.step,
                   p.escaped_grains,
                   stages[shear]);
  }
  write_atomically(
    path, overwrite, [&](const std::filesystem::path& temp) { write_text_file(temp, text); });
}
std::vector<CurvePoint> read_curves_csv(const std::filesystem::path& path)
{
  std::ifstream in(path);
  if (!in)
    throw ResultsFileError(fmt::format("cannot open {}: {}", path.string(),
                                       std::filesystem::exists(path) ? "not readable" : "no such file"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream fields(line); std::getline(fields, line, ',');)
    header.push_back(trimmed(line));
  const auto column = [&](const char* name)
  {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int d = column("shear_displacement_mm"), tau = column("shear_stress_kPa"), sigma = column("normal_stress_kPa"),
            v = column("vertical_displacement_mm"), strain = column("shear_strain"),
            volumetric = column("volumetric_strain"), porosity = column("porosity"),
            coordination = column("coordination_number"), time = column("time_s"), step = column("step");
  if (d < 0 || tau < 0 || sigma < 0 || v < 0)
    throw ResultsFileError(fmt::format("{}: not a shearbox curves file (its first line lacks "
                                       "shear_displacement_mm, shear_stress_kPa, normal_stress_kPa or vertical_displacement_mm)",
                                       path.string()));
  const auto& stages = stage_names();
  const int shear = static_cast<int>(std::find(stages.begin(), stages.end(), "shear") - stages.begin());
  std::vector<CurvePoint> curve;
  for (int number = 2; std::getline(in, line); ++number)
  {
    if (trimmed(line).empty())
      continue;
    std::vector<double> values;
    for (std::stringstream fields(line); std::getline(fields, line, ',');)
      values.push_back(parse_finite_number(line).value_or(std::nan("")));
    const auto at = [&](int k) { return k >= 0 && k < static_cast<int>(values.size()) ? values[k] : 0.0; };
    if (static_cast<int>(values.size()) <= std::max({d, tau, sigma, v}) || std::isnan(at(d)) || std::isnan(at(tau)))
      throw ResultsFileError(fmt::format("{}:{}: a row with too few numbers", path.string(), number));
    CurvePoint p;
    p.stage = shear;
    p.shear_displacement = 1e-3 * at(d);
    p.shear_stress = 1e3 * at(tau);
    p.normal_stress = 1e3 * at(sigma);
    p.vertical_displacement = 1e-3 * at(v);
    p.shear_strain = at(strain);
    p.volumetric_strain = at(volumetric);
    p.porosity = at(porosity);
    p.coordination_number = at(coordination);
    p.time = at(time);
    p.step = static_cast<std::int64_t>(at(step));
    curve.push_back(p);
  }
  return curve;
}
} // namespace shearbox

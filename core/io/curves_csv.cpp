#include "io/curves_csv.hpp"

#include "io/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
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
} // namespace shearbox

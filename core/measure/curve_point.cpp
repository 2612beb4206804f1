#include "measure/curve_point.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

namespace shearbox
{
namespace
{
using Field = std::variant<std::int64_t CurvePoint::*, int CurvePoint::*, double CurvePoint::*>;

// Name, unit, doc and member in one row, so adding a CurvePoint field is a one-line change here.
struct ColumnAccess
{
  CurveColumn column;
  Field field;
};

const std::vector<ColumnAccess>& column_table()
{
  static const std::vector<ColumnAccess> table = {
    { { "step", "-", "time step number since the start of the run" }, &CurvePoint::step },
    { { "time", "s", "simulated time since the start of the run" }, &CurvePoint::time },
    { { "stage", "-", "stage index: 0 generation, 1 equilibration, 2 consolidation, 3 shear" },
      &CurvePoint::stage },
    { { "shear_displacement", "m", "lower box displacement since the start of shear" },
      &CurvePoint::shear_displacement },
    { { "shear_stress", "Pa", "shear force on the upper box / current area B (L - d)" },
      &CurvePoint::shear_stress },
    { { "normal_stress", "Pa", "normal force on the cap / current area B (L - d)" },
      &CurvePoint::normal_stress },
    { { "vertical_displacement", "m", "cap rise since the start of shear (+ = dilation)" },
      &CurvePoint::vertical_displacement },
    { { "shear_strain", "-", "shear displacement / specimen height h0 at the start of shear" },
      &CurvePoint::shear_strain },
    { { "volumetric_strain", "-", "cap rise / h0 (+ = dilation)" },
      &CurvePoint::volumetric_strain },
    { { "porosity", "-", "1 - solid volume / (L B h)" }, &CurvePoint::porosity },
    { { "coordination_number", "-", "2 x grain-grain contacts / grain count (a clump is one grain)" },
      &CurvePoint::coordination_number },
    { { "unbalanced_ratio", "-", "mean |net force| / mean |contact force| (0 = equilibrium)" },
      &CurvePoint::unbalanced_ratio },
    { { "kinetic_energy", "J", "translational + rotational kinetic energy of the particles" },
      &CurvePoint::kinetic_energy },
    { { "cap_height", "m", "cap position above the box floor" }, &CurvePoint::cap_height },
    { { "lower_box_shear_stress", "Pa", "shear stress from the lower box reaction (a check)" },
      &CurvePoint::lower_box_shear_stress },
    { { "escaped_grains", "-", "grains that left the box through the gap (box.gap), removed", true },
      &CurvePoint::escaped_grains },
  };
  return table;
}

const Field& field_at(std::size_t index)
{
  const auto& table = column_table();
  if (index >= table.size())
    throw std::out_of_range("curve column index " + std::to_string(index) + " out of range (" +
                            std::to_string(table.size()) + " columns)");
  return table[index].field;
}
} // namespace

const std::vector<CurveColumn>& curve_columns()
{
  static const std::vector<CurveColumn> columns = []
  {
    std::vector<CurveColumn> result;
    for (const auto& access : column_table())
      result.push_back(access.column);
    return result;
  }();
  return columns;
}

double curve_column(const CurvePoint& point, std::size_t index)
{
  return std::visit([&](auto member) { return static_cast<double>(point.*member); },
                    field_at(index));
}

void set_curve_column(CurvePoint& point, std::size_t index, double value)
{
  std::visit(
    [&](auto member)
    {
      using T = std::remove_reference_t<decltype(point.*member)>;
      if constexpr (std::is_same_v<T, double>)
        point.*member = value;
      else // step and stage: integers stored as doubles, exact below 2^53
        point.*member = static_cast<T>(std::llround(value));
    },
    field_at(index));
}
} // namespace shearbox

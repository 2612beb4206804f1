#pragma once
// The stages of a direct shear test, in the order they run: the one place that order is written.
#include <string>
#include <vector>

namespace shearbox
{
enum class Stage
{
  Generation,    ///< spheres grown in a loose cloud
  Equilibration, ///< pressed to the target stress, then cycled to equilibrium
  Consolidation, ///< the servo holds the normal stress
  Shear          ///< the lower box moves
};

/// Stage names in Stage order ("generation", "equilibration", "consolidation", "shear"), as
/// results files, CurvePoint::stage and snapshots use them.
const std::vector<std::string>& stage_names();
[[nodiscard]] inline const std::string& stage_name(Stage s) { return stage_names()[std::size_t(s)]; }
} // namespace shearbox

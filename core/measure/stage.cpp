#include "measure/stage.hpp"

namespace shearbox
{
const std::vector<std::string>& stage_names()
{
  static const std::vector<std::string> names = {"generation", "equilibration", "consolidation",
                                                  "shear"};
  return names;
}
} // namespace shearbox

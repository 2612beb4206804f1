#include "scene/colour_maps.hpp"

#include <vtkColorTransferFunction.h>

#include <array>
#include <vector>

namespace shearbox::scene
{
namespace
{
vtkSmartPointer<vtkLookupTable> table_from(const std::vector<std::array<double, 4>>& stops)
{
  auto ramp = vtkSmartPointer<vtkColorTransferFunction>::New();
  for (const auto& s : stops)
    ramp->AddRGBPoint(s[0], s[1], s[2], s[3]);
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  constexpr int colours = 256;
  table->SetNumberOfTableValues(colours);
  for (int i = 0; i < colours; ++i)
  {
    double rgb[3];
    ramp->GetColor(static_cast<double>(i) / (colours - 1), rgb);
    table->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  table->Build();
  return table;
}
} // namespace

vtkSmartPointer<vtkLookupTable> sequential_colour_map()
{
  // Control points of matplotlib's viridis.
  return table_from({{0.0, 0.267, 0.005, 0.329},
                     {0.25, 0.229, 0.322, 0.546},
                     {0.5, 0.128, 0.567, 0.551},
                     {0.75, 0.369, 0.789, 0.383},
                     {1.0, 0.993, 0.906, 0.144}});
}

vtkSmartPointer<vtkLookupTable> diverging_colour_map()
{
  return table_from({{0.0, 0.230, 0.299, 0.754}, {0.5, 0.865, 0.865, 0.865}, {1.0, 0.706, 0.016, 0.150}});
}
} // namespace shearbox::scene

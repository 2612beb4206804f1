#pragma once
// The colour maps every picture uses: a perceptually uniform sequential map (viridis-like) for
// magnitudes and a blue-white-red diverging map for signed values (contraction vs dilation).
#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

namespace shearbox::scene
{
vtkSmartPointer<vtkLookupTable> sequential_colour_map();
vtkSmartPointer<vtkLookupTable> diverging_colour_map();
} // namespace shearbox::scene

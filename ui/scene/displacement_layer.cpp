#include "scene/displacement_layer.hpp"

#include "scene/colour_maps.hpp"
#include "scene/slab_filter.hpp"

#include <vtkArrowSource.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTextProperty.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace shearbox::scene
{
DisplacementLayer::DisplacementLayer()
  : data_(vtkSmartPointer<vtkPolyData>::New()), actor_(vtkSmartPointer<vtkActor>::New()),
    colour_map_(diverging_colour_map()), legend_text_(vtkSmartPointer<vtkTextActor>::New())
{
  // Lower left, beside the colour bar and under the chain legend (which sits just below the box).
  legend_text_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  legend_text_->GetPositionCoordinate()->SetValue(0.02, 0.025);
  legend_text_->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  legend_text_->GetTextProperty()->SetVerticalJustificationToBottom();
  legend_text_->SetVisibility(false);
  auto arrow = vtkSmartPointer<vtkArrowSource>::New();
  arrow->SetTipResolution(8);
  arrow->SetShaftResolution(6);
  arrow->SetTipLength(0.3);
  arrow->SetTipRadius(0.12);
  arrow->SetShaftRadius(0.04);
  auto mapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
  mapper->SetInputData(data_);
  mapper->SetSourceConnection(arrow->GetOutputPort());
  mapper->SetOrientationArray("vector");
  mapper->SetOrientationModeToDirection();
  mapper->SetScaleArray("length");
  mapper->SetScaleModeToScaleByMagnitude();
  mapper->SetLookupTable(colour_map_);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("vertical_mm");
  mapper->SetColorModeToMapScalars();
  mapper->ScalarVisibilityOn();
  actor_->SetMapper(mapper);
}

void DisplacementLayer::update(const Snapshot& s, const SceneOptions& options)
{
  actor_->SetVisibility(options.displacement_vectors);
  legend_text_->SetVisibility(options.displacement_vectors && options.legend);
  if (!options.displacement_vectors)
    return;
  const auto kept = particles_in_slab(s, options.slab);
  const bool have = s.displacement.size() == s.position.size();
  const Snapshot* reference = options.displacement_reference.get();
  if (reference && (reference->displacement.size() != s.position.size() ||
                    reference->position.size() != s.position.size()))
    reference = nullptr; // another specimen: fall back to the start of shear
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto vector = vtkSmartPointer<vtkFloatArray>::New();
  vector->SetName("vector");
  vector->SetNumberOfComponents(3);
  auto length = vtkSmartPointer<vtkFloatArray>::New();
  length->SetName("length");
  auto vertical = vtkSmartPointer<vtkFloatArray>::New();
  vertical->SetName("vertical_mm");
  auto vertices = vtkSmartPointer<vtkCellArray>::New();
  double extent = 0.0;
  for (std::size_t i : kept)
  {
    // Both displacements count from the start of shear, so their difference is the motion
    // since the reference.
    const Vec3 d = !have ? Vec3::Zero()
                         : reference ? Vec3(s.displacement[i] - reference->displacement[i])
                                     : s.displacement[i];
    const double magnitude = d.norm();
    if (magnitude <= 0.0)
      continue;
    const Vec3 start = s.position[i] - d; // position at the reference
    const vtkIdType id = points->InsertNextPoint(start.data());
    vector->InsertNextTuple3(d.x(), d.y(), d.z());
    length->InsertNextValue(static_cast<float>(options.displacement_scale * magnitude));
    vertical->InsertNextValue(static_cast<float>(1e3 * d.z()));
    extent = std::max(extent, std::abs(1e3 * d.z()));
    vertices->InsertNextCell(1, &id);
  }
  data_->Initialize();
  data_->SetPoints(points);
  data_->SetVerts(vertices);
  data_->GetPointData()->AddArray(vector);
  data_->GetPointData()->AddArray(length);
  data_->GetPointData()->AddArray(vertical);
  legend_text_->SetInput(
    fmt::format("arrows: motion since {}, drawn x{:g}\ncolour: its vertical part (red up, blue down)",
                reference ? fmt::format("{:g} mm of shear", 1e3 * reference->shear_displacement)
                          : std::string("the start of shear"),
                options.displacement_scale)
      .c_str());
  if (extent <= 0.0)
    extent = 1e-6;
  colour_map_->SetTableRange(-extent, extent);
  actor_->GetMapper()->SetScalarRange(-extent, extent);
}
} // namespace shearbox::scene

#include "scene/particle_layer.hpp"

#include "scene/colour_maps.hpp"
#include "scene/slab_filter.hpp"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>

#include <algorithm>

namespace shearbox::scene
{
ParticleLayer::ParticleLayer()
  : data_(vtkSmartPointer<vtkPolyData>::New()), actor_(vtkSmartPointer<vtkActor>::New()),
    colour_map_(sequential_colour_map())
{
  auto mapper = vtkSmartPointer<vtkOpenGLSphereMapper>::New();
  mapper->SetInputData(data_);
  mapper->SetScaleArray("radius");
  mapper->SetLookupTable(colour_map_);
  mapper->SetScalarModeToUsePointData();
  mapper->SetColorModeToMapScalars();
  mapper->ScalarVisibilityOn();
  actor_->SetMapper(mapper);
  actor_->GetProperty()->SetSpecular(0.2);
}

void ParticleLayer::update(const Snapshot& snapshot, const SceneOptions& options)
{
  actor_->SetVisibility(options.particles);
  if (!options.particles)
    return;
  const auto kept = particles_in_slab(snapshot, options.slab);
  const auto values = particle_values(snapshot, options.colour_by);
  const auto n = static_cast<vtkIdType>(kept.size());

  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto radius = vtkSmartPointer<vtkFloatArray>::New();
  radius->SetName("radius");
  radius->SetNumberOfValues(n);
  auto colour = vtkSmartPointer<vtkFloatArray>::New();
  colour->SetName("colour");
  colour->SetNumberOfValues(n);
  auto vertices = vtkSmartPointer<vtkCellArray>::New();
  vertices->AllocateExact(n, n);
  double low = 1e300, high = -1e300;
  for (vtkIdType k = 0; k < n; ++k)
  {
    const std::size_t i = kept[static_cast<std::size_t>(k)];
    points->SetPoint(k, snapshot.position[i].data());
    radius->SetValue(k, static_cast<float>(snapshot.radius[i]));
    colour->SetValue(k, static_cast<float>(values[i]));
    low = std::min(low, values[i]);
    high = std::max(high, values[i]);
    vertices->InsertNextCell(1, &k);
  }
  data_->Initialize();
  data_->SetPoints(points);
  data_->SetVerts(vertices);
  data_->GetPointData()->AddArray(radius);
  data_->GetPointData()->SetScalars(colour);

  if (options.fixed_colour_range)
  {
    low = options.colour_min;
    high = options.colour_max;
  }
  if (n == 0)
    low = 0.0, high = 1.0;
  if (high <= low)
    high = low + 1e-12 + 1e-6 * std::abs(low);
  colour_map_ = options.colour_by == ParticleQuantity::VerticalDisplacement
                  ? diverging_colour_map()
                  : sequential_colour_map();
  if (options.colour_by == ParticleQuantity::VerticalDisplacement && !options.fixed_colour_range)
  {
    const double extent = std::max(std::abs(low), std::abs(high));
    low = -extent, high = extent; // white = no vertical motion
  }
  colour_map_->SetTableRange(low, high);
  auto* mapper = actor_->GetMapper();
  mapper->SetLookupTable(colour_map_);
  mapper->SetScalarRange(low, high);
  actor_->GetProperty()->SetOpacity(options.particle_opacity);
}
} // namespace shearbox::scene

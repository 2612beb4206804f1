#pragma once
// Particles as sphere imposters (vtkOpenGLSphereMapper: true radius and lighting at a fraction of
// the cost of tessellated glyphs), coloured by a chosen quantity.
#include "measure/snapshot.hpp"
#include "scene/scene_options.hpp"

#include <vtkActor.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace shearbox::scene
{
class ParticleLayer
{
public:
  ParticleLayer();
  void update(const Snapshot& snapshot, const SceneOptions& options);
  [[nodiscard]] vtkActor* actor() const { return actor_; }
  [[nodiscard]] vtkLookupTable* colour_map() const { return colour_map_; }
  [[nodiscard]] vtkIdType drawn() const { return data_->GetNumberOfPoints(); }

private:
  vtkSmartPointer<vtkPolyData> data_;
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkLookupTable> colour_map_;
};
} // namespace shearbox::scene

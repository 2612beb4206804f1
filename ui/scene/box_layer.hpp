#pragma once
// The shear box: dark outlines of its walls, and pale panels for the walls behind the specimen
// (the near ones are left out so that the specimen stays visible).
#include "measure/snapshot.hpp"
#include "scene/scene_options.hpp"

#include <vtkActor.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace shearbox::scene
{
class BoxLayer
{
public:
  BoxLayer();
  void update(const Snapshot& snapshot, const SceneOptions& options);
  [[nodiscard]] vtkActor* panels() const { return panels_; }
  [[nodiscard]] vtkActor* outline() const { return outline_; }

private:
  vtkSmartPointer<vtkPolyData> panel_data_;
  vtkSmartPointer<vtkPolyData> outline_data_;
  vtkSmartPointer<vtkActor> panels_;
  vtkSmartPointer<vtkActor> outline_;
};
} // namespace shearbox::scene

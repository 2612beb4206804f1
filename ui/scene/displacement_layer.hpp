#pragma once
// Displacement vectors (the paper's Fig. 7): one arrow per particle from its position at the
// reference (the start of shear, or a chosen earlier snapshot) to its current position, lengths multiplied by a common scale,
// coloured by the vertical component (blue = down/contraction, red = up/dilation).
#include "measure/snapshot.hpp"
#include "scene/scene_options.hpp"

#include <vtkActor.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

namespace shearbox::scene
{
class DisplacementLayer
{
public:
  DisplacementLayer();
  void update(const Snapshot& snapshot, const SceneOptions& options);
  [[nodiscard]] vtkActor* actor() const { return actor_; }
  [[nodiscard]] vtkLookupTable* colour_map() const { return colour_map_; }
  [[nodiscard]] vtkIdType drawn() const { return data_->GetNumberOfPoints(); }
  /// What the arrows mean (their reference, scale and colour), lower left.
  [[nodiscard]] vtkTextActor* legend_text() const { return legend_text_; }

private:
  vtkSmartPointer<vtkPolyData> data_;
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkLookupTable> colour_map_;
  vtkSmartPointer<vtkTextActor> legend_text_;
};
} // namespace shearbox::scene

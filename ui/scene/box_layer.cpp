#include "scene/box_layer.hpp"

#include "scene/specimen_bounds.hpp"

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include <algorithm>

namespace shearbox::scene
{
BoxLayer::BoxLayer()
  : panel_data_(vtkSmartPointer<vtkPolyData>::New()), outline_data_(vtkSmartPointer<vtkPolyData>::New()),
    panels_(vtkSmartPointer<vtkActor>::New()), outline_(vtkSmartPointer<vtkActor>::New())
{
  auto panel_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  panel_mapper->SetInputData(panel_data_);
  panels_->SetMapper(panel_mapper);
  // Opaque, and only the walls behind the specimen (each faces inwards; those facing away from the
  // camera are culled): translucent panels send every frame through VTK's order-independent
  // transparency pass, which on llvmpipe costs more than all the spheres.
  panels_->GetProperty()->SetColor(0.955, 0.965, 0.975); // what 10 % of (0.55, 0.65, 0.75) gave on white
  panels_->GetProperty()->LightingOff();
  panels_->GetProperty()->BackfaceCullingOn();
  auto outline_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  outline_mapper->SetInputData(outline_data_);
  outline_->SetMapper(outline_mapper);
  outline_->GetProperty()->SetColor(0.2, 0.2, 0.25);
  outline_->GetProperty()->SetLineWidth(1.5);
  outline_->GetProperty()->LightingOff();
}

void BoxLayer::update(const Snapshot& s, const SceneOptions& options)
{
  panels_->SetVisibility(options.walls);
  outline_->SetVisibility(options.walls);
  if (!options.walls)
    return;
  // The upper box walls reach far above the specimen; draw them up to a little above the cap.
  double cap = -1e300, floor = 1e300;
  for (const auto& w : s.walls)
  {
    if (w.name == "cap")
      cap = w.origin.z();
    floor = std::min(floor, w.origin.z());
  }
  Vec3 box_centre = Vec3::Zero();
  int counted = 0;
  for (const auto& w : s.walls)
    if (!is_gap_plate(w))
      box_centre += w.origin + 0.5 * (w.edge_u + w.edge_v), ++counted;
  box_centre /= std::max(counted, 1);
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto quads = vtkSmartPointer<vtkCellArray>::New();
  auto loops = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& w : s.walls)
  {
    if (is_gap_plate(w))
      continue; // the plates closing the gap reach far beyond the box: leave them out of pictures
    Vec3 u = w.edge_u, v = w.edge_v;
    if (is_upper_box_wall(w) && cap > floor)
    {
      const double top = cap + 0.08 * (cap - floor);
      for (Vec3* edge : {&u, &v})
        if (edge->z() > 0 && w.origin.z() + edge->z() > top)
          *edge *= (top - w.origin.z()) / edge->z();
    }
    if (u.cross(v).dot(box_centre - (w.origin + 0.5 * (u + v))) < 0)
      std::swap(u, v); // wind the quad so that its front face looks into the box
    const Vec3 corners[4] = {w.origin, w.origin + u, w.origin + u + v, w.origin + v};
    vtkIdType ids[5];
    for (int k = 0; k < 4; ++k)
      ids[k] = points->InsertNextPoint(corners[k].data());
    ids[4] = ids[0];
    quads->InsertNextCell(4, ids);
    loops->InsertNextCell(5, ids);
  }
  panel_data_->Initialize();
  panel_data_->SetPoints(points);
  panel_data_->SetPolys(quads);
  outline_data_->Initialize();
  outline_data_->SetPoints(points);
  outline_data_->SetLines(loops);
}
} // namespace shearbox::scene

#include "scene/force_chain_layer.hpp"

#include "scene/colour_maps.hpp"
#include "scene/specimen_bounds.hpp"
#include "scene/slab_filter.hpp"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkOpenGLStickMapper.h>
#include <vtkCellData.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkTextProperty.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace shearbox::scene
{
namespace
{
vtkSmartPointer<vtkActor> stick_actor(vtkPolyData* data, vtkLookupTable* colours)
{
  auto mapper = vtkSmartPointer<vtkOpenGLStickMapper>::New();
  mapper->SetInputData(data);
  mapper->SetScaleArray("scale");
  mapper->SetOrientationArray("orientation");
  mapper->SetSelectionIdArray("selection_id");
  mapper->SetLookupTable(colours);
  mapper->SetScalarModeToUsePointData();
  mapper->SetColorModeToMapScalars();
  mapper->ScalarVisibilityOn();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

/// Fills `data` with one stick per segment: centre point, unit orientation, (length, r, r) scale.
struct StickBuilder
{
  vtkSmartPointer<vtkPoints> points = vtkSmartPointer<vtkPoints>::New();
  vtkSmartPointer<vtkFloatArray> orientation = vtkSmartPointer<vtkFloatArray>::New();
  vtkSmartPointer<vtkFloatArray> scale = vtkSmartPointer<vtkFloatArray>::New();
  vtkSmartPointer<vtkFloatArray> force = vtkSmartPointer<vtkFloatArray>::New();
  vtkSmartPointer<vtkIdTypeArray> ids = vtkSmartPointer<vtkIdTypeArray>::New();
  vtkSmartPointer<vtkCellArray> vertices = vtkSmartPointer<vtkCellArray>::New();

  StickBuilder()
  {
    points->SetDataTypeToDouble();
    orientation->SetName("orientation");
    orientation->SetNumberOfComponents(3);
    scale->SetName("scale");
    scale->SetNumberOfComponents(3);
    force->SetName("normal_force");
    ids->SetName("selection_id");
  }
  void add(const Vec3& a, const Vec3& b, double radius, double f)
  {
    const Vec3 centre = 0.5 * (a + b);
    const Vec3 axis = b - a;
    const double length = axis.norm();
    const Vec3 unit = length > 0 ? Vec3(axis / length) : Vec3(1, 0, 0);
    const vtkIdType id = points->InsertNextPoint(centre.data());
    orientation->InsertNextTuple3(unit.x(), unit.y(), unit.z());
    scale->InsertNextTuple3(length, radius, radius);
    force->InsertNextValue(static_cast<float>(f));
    ids->InsertNextValue(id);
    vertices->InsertNextCell(1, &id);
  }
  void into(vtkPolyData* data) const
  {
    data->Initialize();
    data->SetPoints(points);
    data->SetVerts(vertices);
    data->GetPointData()->AddArray(orientation);
    data->GetPointData()->AddArray(scale);
    data->GetPointData()->AddArray(ids);
    data->GetPointData()->SetScalars(force);
  }
};

/// The colour of liquid bridges: a water blue apart from the chains' sequential map.
constexpr double bridge_colour[3] = {0.12, 0.47, 0.85};

} // namespace

ForceChainLayer::ForceChainLayer()
  : data_(vtkSmartPointer<vtkPolyData>::New()), legend_data_(vtkSmartPointer<vtkPolyData>::New()),
    legend_text_(vtkSmartPointer<vtkTextActor>::New()), colour_map_(sequential_colour_map())
{
  actor_ = stick_actor(data_, colour_map_);
  legend_actor_ = stick_actor(legend_data_, colour_map_);
  for (int k = 0; k < line_classes; ++k)
  {
    line_data_[k] = vtkSmartPointer<vtkPolyData>::New();
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(line_data_[k]);
    mapper->SetLookupTable(colour_map_);
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToMapScalars();
    line_actors_[k] = vtkSmartPointer<vtkActor>::New();
    line_actors_[k]->SetMapper(mapper);
    line_actors_[k]->GetProperty()->SetLineWidth(static_cast<float>(k + 1));
    line_actors_[k]->GetProperty()->LightingOff();
    line_actors_[k]->SetVisibility(false);
  }
  // The stick mapper needs point colours (it fails without scalars): a one-colour table.
  bridge_colours_ = vtkSmartPointer<vtkLookupTable>::New();
  bridge_colours_->SetNumberOfTableValues(1);
  bridge_colours_->SetTableValue(0, bridge_colour[0], bridge_colour[1], bridge_colour[2], 1.0);
  bridge_colours_->Build();
  bridge_data_ = vtkSmartPointer<vtkPolyData>::New();
  bridge_actor_ = stick_actor(bridge_data_, bridge_colours_);
  bridge_line_data_ = vtkSmartPointer<vtkPolyData>::New();
  auto bridge_lines = vtkSmartPointer<vtkPolyDataMapper>::New();
  bridge_lines->SetInputData(bridge_line_data_);
  bridge_lines->ScalarVisibilityOff();
  bridge_line_actor_ = vtkSmartPointer<vtkActor>::New();
  bridge_line_actor_->SetMapper(bridge_lines);
  bridge_line_actor_->GetProperty()->SetColor(bridge_colour[0], bridge_colour[1], bridge_colour[2]);
  bridge_line_actor_->GetProperty()->LightingOff();
  legend_text_->GetPositionCoordinate()->SetCoordinateSystemToWorld();
  legend_text_->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  legend_text_->GetTextProperty()->SetVerticalJustificationToCentered();
}

double ForceChainLayer::largest_force(const Snapshot& s)
{
  double largest = 0.0;
  for (double f : s.normal_force)
    largest = std::max(largest, f);
  return largest;
}

double ForceChainLayer::legend_force(double scale)
{
  if (!(scale > 0))
    return 1.0;
  const double target = 0.5 * scale;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= target)
      return m * decade;
  return decade;
}

double ForceChainLayer::width_of(double force) const
{
  return full_width_ * std::clamp(force / force_scale_, 0.0, 1.0);
}

void ForceChainLayer::update(const Snapshot& s, const SceneOptions& asked)
{
  SceneOptions options = asked;
  options.chains_as_lines = asked.chains_as_lines || asked.light;
  const bool visible = options.force_chains;
  actor_->SetVisibility(visible && !options.chains_as_lines);
  for (auto& line : line_actors_)
    line->SetVisibility(visible && options.chains_as_lines);
  legend_actor_->SetVisibility(visible && options.legend);
  legend_text_->SetVisibility(visible && options.legend);
  bridge_actor_->SetVisibility(false);
  bridge_line_actor_->SetVisibility(false);
  bridges_drawn_ = 0;
  if (!visible)
    return;

  force_scale_ = options.force_scale > 0 ? options.force_scale : largest_force(s);
  if (!(force_scale_ > 0))
    force_scale_ = 1.0;
  if (options.chain_width > 0)
    full_width_ = options.chain_width;
  else
  {
    const double sum = std::accumulate(s.radius.begin(), s.radius.end(), 0.0);
    full_width_ = s.radius.empty() ? 1e-3 : sum / static_cast<double>(s.radius.size());
  }

  colour_map_->SetTableRange(0.0, force_scale_);
  update_bridges(s, options);
  if (options.chains_as_lines)
  {
    update_lines(s, options);
    legend_actor_->SetVisibility(false);
    legend_text_->SetVisibility(false);
    return;
  }
  StickBuilder sticks;
  for (std::size_t c : contacts_in_slab(s, options.slab))
  {
    const double f = s.normal_force[c];
    if (f <= 0.0 || f < options.force_threshold)
      continue;
    const auto& pair = s.contact_pair[c];
    sticks.add(s.position[static_cast<std::size_t>(pair[0])],
               s.position[static_cast<std::size_t>(pair[1])], 0.5 * width_of(f), f);
  }
  sticks.into(data_);
  drawn_ = data_->GetNumberOfPoints();
  actor_->GetMapper()->SetScalarRange(0.0, force_scale_);
  legend_actor_->GetMapper()->SetScalarRange(0.0, force_scale_);

  // Legend: one cylinder of a round force below the box, at the same scale as the chains.
  const SpecimenBounds box = specimen_bounds(s);
  if (!box.valid()) // nothing to place it under (an empty snapshot)
  {
    legend_data_->Initialize();
    legend_actor_->SetVisibility(false);
    legend_text_->SetVisibility(false);
    return;
  }
  const double legend = legend_force(force_scale_);
  const double size = (box.high - box.low).x();
  const double z = box.low.z() - 0.08 * size;
  const Vec3 start(box.low.x(), box.low.y(), z);
  const Vec3 end(box.low.x() + 0.15 * size, box.low.y(), z);
  StickBuilder legend_stick;
  legend_stick.add(start, end, 0.5 * width_of(legend), legend);
  legend_stick.into(legend_data_);
  legend_text_->SetInput(
    (bridges_drawn_ > 0 ? fmt::format("chain width: {:g} N; blue: liquid bridges across a gap", legend)
                        : fmt::format("chain width: {:g} N", legend))
      .c_str());
  legend_text_->GetPositionCoordinate()->SetValue(end.x() + 0.02 * size, end.y(), z);
}

void ForceChainLayer::update_bridges(const Snapshot& s, const SceneOptions& options)
{
  // Older files and dry runs have no bridges (an empty or all-zero column).
  if (s.bridge_force.size() != s.contact_pair.size())
    return;
  StickBuilder sticks;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (std::size_t c : contacts_in_slab(s, options.slab))
  {
    // A wet pair that touches is already drawn as a chain; what only the bridges show is the
    // pull across a gap.
    const double f = s.bridge_force[c];
    if (!(f > 0.0) || s.normal_force[c] > 0.0)
      continue;
    const Vec3& a = s.position[static_cast<std::size_t>(s.contact_pair[c][0])];
    const Vec3& b = s.position[static_cast<std::size_t>(s.contact_pair[c][1])];
    sticks.add(a, b, 0.06 * full_width_, f);
    const vtkIdType ends[2] = {points->InsertNextPoint(a.data()), points->InsertNextPoint(b.data())};
    lines->InsertNextCell(2, ends);
    ++bridges_drawn_;
  }
  sticks.into(bridge_data_);
  bridge_line_data_->Initialize();
  bridge_line_data_->SetPoints(points);
  bridge_line_data_->SetLines(lines);
  bridge_actor_->SetVisibility(bridges_drawn_ > 0 && !options.chains_as_lines);
  bridge_line_actor_->SetVisibility(bridges_drawn_ > 0 && options.chains_as_lines);
}

void ForceChainLayer::update_lines(const Snapshot& s, const SceneOptions& options)
{
  // All classes share one point set (the particle centres); class k holds the chains whose force
  // lies in the k-th sixth of the scale, drawn k + 1 pixels wide.
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(s.position.size()));
  for (std::size_t i = 0; i < s.position.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), s.position[i].data());
  std::array<vtkSmartPointer<vtkCellArray>, line_classes> lines;
  std::array<vtkSmartPointer<vtkFloatArray>, line_classes> forces;
  for (int k = 0; k < line_classes; ++k)
  {
    lines[k] = vtkSmartPointer<vtkCellArray>::New();
    forces[k] = vtkSmartPointer<vtkFloatArray>::New();
    forces[k]->SetName("normal_force");
  }
  drawn_ = 0;
  for (std::size_t c : contacts_in_slab(s, options.slab))
  {
    const double f = s.normal_force[c];
    if (f <= 0.0 || f < options.force_threshold)
      continue;
    const int k = std::clamp(static_cast<int>(line_classes * f / force_scale_), 0, line_classes - 1);
    const vtkIdType ends[2] = {s.contact_pair[c][0], s.contact_pair[c][1]};
    lines[k]->InsertNextCell(2, ends);
    forces[k]->InsertNextValue(static_cast<float>(f));
    ++drawn_;
  }
  for (int k = 0; k < line_classes; ++k)
  {
    line_data_[k]->Initialize();
    line_data_[k]->SetPoints(points);
    line_data_[k]->SetLines(lines[k]);
    line_data_[k]->GetCellData()->SetScalars(forces[k]);
    line_actors_[k]->GetMapper()->SetScalarRange(0.0, force_scale_);
  }
}
} // namespace shearbox::scene

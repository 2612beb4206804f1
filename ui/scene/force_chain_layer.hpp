#pragma once
// Force chains (the paper's Fig. 6): one cylinder per particle-particle contact between the two
// centres, width and colour proportional to the normal force, drawn through cylinder imposters
// (vtkOpenGLStickMapper). The force scale is an option so that pictures at several shear
// displacements share it; a legend cylinder of a round force is drawn below the box. Liquid
// bridges across a gap (contact.cohesion: a pull, no compression) are drawn as thin blue sticks
// of one width; a wet pair that touches is a chain like any other.
#include "measure/snapshot.hpp"
#include "scene/scene_options.hpp"

#include <vtkActor.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

#include <array>

namespace shearbox::scene
{
class ForceChainLayer
{
public:
  ForceChainLayer();
  void update(const Snapshot& snapshot, const SceneOptions& options);

  [[nodiscard]] vtkActor* actor() const { return actor_; }
  /// The flat-line actors, one per width class (see SceneOptions::chains_as_lines).
  [[nodiscard]] const auto& line_actors() const { return line_actors_; }
  [[nodiscard]] vtkActor* legend_actor() const { return legend_actor_; }
  [[nodiscard]] vtkTextActor* legend_text() const { return legend_text_; }
  [[nodiscard]] vtkLookupTable* colour_map() const { return colour_map_; }
  [[nodiscard]] vtkIdType drawn() const { return drawn_; }
  /// The liquid-bridge sticks (or lines), and how many were drawn in the last update.
  [[nodiscard]] vtkActor* bridge_actor() const { return bridge_actor_; }
  [[nodiscard]] vtkActor* bridge_line_actor() const { return bridge_line_actor_; }
  [[nodiscard]] vtkIdType bridges_drawn() const { return bridges_drawn_; }
  /// N drawn at full width in the last update.
  [[nodiscard]] double force_scale() const { return force_scale_; }
  /// m: drawn width of a chain carrying `force` in the last update.
  [[nodiscard]] double width_of(double force) const;

  /// The largest normal force of a snapshot (N), e.g. to share one scale across panels.
  static double largest_force(const Snapshot& snapshot);
  /// A round force (1, 2 or 5 x 10^k N) near half of `scale`, for the legend.
  static double legend_force(double scale);

private:
  vtkSmartPointer<vtkPolyData> data_;
  vtkSmartPointer<vtkActor> actor_;
  static constexpr int line_classes = 6;
  std::array<vtkSmartPointer<vtkPolyData>, line_classes> line_data_;
  std::array<vtkSmartPointer<vtkActor>, line_classes> line_actors_;
  vtkSmartPointer<vtkPolyData> legend_data_;
  vtkSmartPointer<vtkActor> legend_actor_;
  vtkSmartPointer<vtkTextActor> legend_text_;
  vtkSmartPointer<vtkLookupTable> colour_map_;
  double force_scale_ = 1.0;
  double full_width_ = 1.0;
  vtkIdType drawn_ = 0;
  vtkSmartPointer<vtkLookupTable> bridge_colours_;
  vtkSmartPointer<vtkPolyData> bridge_data_;
  vtkSmartPointer<vtkActor> bridge_actor_;
  vtkSmartPointer<vtkPolyData> bridge_line_data_;
  vtkSmartPointer<vtkActor> bridge_line_actor_;
  vtkIdType bridges_drawn_ = 0;

  void update_bridges(const Snapshot& snapshot, const SceneOptions& options);

  void update_lines(const Snapshot& snapshot, const SceneOptions& options);
};
} // namespace shearbox::scene

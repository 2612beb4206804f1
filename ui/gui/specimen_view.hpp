#pragma once
// The live 3D view: a QVTKOpenGLNativeWidget showing a scene::SpecimenScene, with the controls that
// fill scene::SceneOptions (colour, view direction, slab, force chains, displacement vectors) and a
// label describing the particle under a click. Snapshots are stored when they arrive and drawn
// from a timer, so a burst of snapshots never starves the event loop.
#include "measure/snapshot.hpp"
#include "scene/specimen_scene.hpp"

#include <QWidget>

#include <memory>
#include <string>

class QVTKOpenGLNativeWidget;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;
class QTimer;

namespace shearbox::gui
{
class SpecimenView : public QWidget
{
  Q_OBJECT

public:
  explicit SpecimenView(QWidget* parent = nullptr);

  /// Stores `snapshot` for the next frame (nullptr clears the view).
  void set_snapshot(std::shared_ptr<const Snapshot> snapshot);
  /// Frame the next snapshot afresh (another specimen: a results file or a new run).
  void reframe() { camera_set_ = false; dirty_ = true; }
  /// Displacement vectors start at this snapshot's positions (nullptr: the start of shear).
  void set_displacement_reference(std::shared_ptr<const Snapshot> reference);
  /// Forget the force scale seen so far (a new run); a replay fixes it to its largest force.
  void reset_force_scale(double scale = 0.0);
  /// Draws now if something changed since the last frame.
  void render_if_needed();
  /// Draws now, unconditionally (benchmarks, screenshots).
  void render_now();

  [[nodiscard]] scene::SceneOptions options() const;
  void set_options(const scene::SceneOptions& options);
  [[nodiscard]] QVTKOpenGLNativeWidget* vtk_widget() const { return vtk_; }
  [[nodiscard]] scene::SpecimenScene& scene() { return scene_; }
  [[nodiscard]] const std::shared_ptr<const Snapshot>& snapshot() const { return snapshot_; }
  [[nodiscard]] QString picked_text() const;
  /// Describes the particle hit by the view ray through widget pixel `position` (Qt coordinates).
  void pick(const QPoint& position);
  [[nodiscard]] int frames_rendered() const { return frames_; }
  /// The mouse turns the view: draw the light scene (SceneOptions::light) until stop_dragging().
  void start_dragging();
  void stop_dragging();
  [[nodiscard]] bool dragging() const { return dragging_; }

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  void options_changed();
  void update_threshold_label();

  QVTKOpenGLNativeWidget* vtk_ = nullptr;
  scene::SpecimenScene scene_;
  QCheckBox* particles_ = nullptr;
  QComboBox* colour_by_ = nullptr;
  QCheckBox* slab_ = nullptr;
  QDoubleSpinBox* slab_min_ = nullptr; // mm
  QDoubleSpinBox* slab_max_ = nullptr; // mm
  std::shared_ptr<const Snapshot> reference_;
  QCheckBox* chains_ = nullptr;
  QCheckBox* chain_lines_ = nullptr;
  QSlider* threshold_ = nullptr;       // per mille of the force scale
  QLabel* threshold_label_ = nullptr;
  QCheckBox* vectors_ = nullptr;
  QDoubleSpinBox* vector_scale_ = nullptr;
  QLabel* pick_label_ = nullptr;
  QTimer* frame_timer_ = nullptr;

  std::shared_ptr<const Snapshot> snapshot_;
  bool dirty_ = false;
  bool dragging_ = false;
  bool camera_set_ = false;
  bool slab_range_set_ = false;
  scene::ViewDirection direction_ = scene::ViewDirection::Front;
  double force_scale_ = 0.0;   // N, the largest force seen in this stage since reset_force_scale
  std::string scale_stage_;
  bool force_scale_fixed_ = false;
  int picked_ = -1;
  QPoint press_position_;
  int frames_ = 0;
};
} // namespace shearbox::gui

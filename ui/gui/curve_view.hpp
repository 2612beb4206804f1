#pragma once
// The live curves: scene::CurvePlots (shear stress and dilation against displacement or strain)
// in a vtkContextView inside a QVTKOpenGLNativeWidget, with the lab peak envelope, user lab curves
// and the earlier runs of the session overlaid. Data is stored when it arrives and drawn from a
// slow timer (the charts cost more than the points they show).
#include "io/lab_reference.hpp"
#include "scene/curve_plots.hpp"

#include <QWidget>

#include <vtkContextView.h>
#include <vtkSmartPointer.h>

class QVTKOpenGLNativeWidget;
class QComboBox;
class QTimer;

class QLabel;

namespace shearbox::gui
{
class CurveView : public QWidget
{
  Q_OBJECT

public:
  explicit CurveView(QWidget* parent = nullptr);

  /// The run being shown (live or replayed); drawn after the kept runs.
  void set_current(const scene::PlotRun& run);
  void clear_current();
  /// Keeps the current run as an earlier run of the session (it stays on the plots).
  void keep_current();
  void clear_kept();
  void add_lab_curve(const LabCurve& curve);
  void set_lab_envelope(std::vector<LabPeak> envelope);

  void render_if_needed();
  void render_now();

  [[nodiscard]] QVTKOpenGLNativeWidget* vtk_widget() const { return vtk_; }
  [[nodiscard]] std::size_t kept_runs() const { return kept_.size(); }
  [[nodiscard]] std::size_t lab_curves() const { return lab_curves_.size(); }
  /// sigma_n, tau and tau/sigma_n of the current run's last point, as shown beside the curves.
  [[nodiscard]] QString reading() const;

protected:
  void resizeEvent(QResizeEvent* event) override;

private:
  QVTKOpenGLNativeWidget* vtk_ = nullptr;
  QComboBox* axis_ = nullptr;
  QLabel* reading_ = nullptr;
  QTimer* timer_ = nullptr;
  vtkSmartPointer<vtkContextView> view_;
  scene::CurvePlots plots_;
  std::vector<scene::PlotRun> kept_;
  std::optional<scene::PlotRun> current_;
  std::vector<LabCurve> lab_curves_;
  std::vector<LabPeak> envelope_;
  bool dirty_ = true;
};
} // namespace shearbox::gui

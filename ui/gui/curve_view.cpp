#include "gui/curve_view.hpp"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkContextScene.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

namespace shearbox::gui
{
CurveView::CurveView(QWidget* parent) : QWidget(parent), view_(vtkSmartPointer<vtkContextView>::New())
{
  vtk_ = new QVTKOpenGLNativeWidget(this);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  window->SetMultiSamples(0);
  vtk_->setRenderWindow(window);
  view_->SetRenderWindow(vtk_->renderWindow());
  view_->SetInteractor(vtk_->interactor());
  view_->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  view_->GetScene()->AddItem(plots_.item());
  plots_.set_font_size(12);
  vtk_->setMinimumSize(320, 200);

  axis_ = new QComboBox;
  axis_->addItem("against horizontal displacement (mm)", int(scene::CurveAxis::Displacement));
  axis_->addItem("against shear strain (%)", int(scene::CurveAxis::Strain));
  auto* row = new QHBoxLayout;
  row->addWidget(new QLabel("Curves"));
  row->addWidget(axis_);
  row->addStretch();
  reading_ = new QLabel;
  reading_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  row->addWidget(reading_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(row);
  layout->addWidget(vtk_, 1);
  connect(axis_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { dirty_ = true; });

  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &CurveView::render_if_needed);
  timer_->start(250); // 4 Hz is plenty for curves that grow by a few points a second
}

void CurveView::set_current(const scene::PlotRun& run)
{
  current_ = run;
  dirty_ = true;
  // The numbers a student reads off the curves, at their last point.
  const std::vector<CurvePoint> shear = scene::shear_stage(run.curve);
  if (shear.empty())
  {
    reading_->setText(run.curve.empty() ? QString()
                                        : QString("before shear: σn %1 kPa")
                                            .arg(run.curve.back().normal_stress / 1e3, 0, 'f', 1));
    return;
  }
  const CurvePoint& p = shear.back();
  reading_->setText(QString("at %1 mm: σn %2 kPa, τ %3 kPa, τ/σn %4")
                      .arg(p.shear_displacement * 1e3, 0, 'f', 2)
                      .arg(p.normal_stress / 1e3, 0, 'f', 1)
                      .arg(p.shear_stress / 1e3, 0, 'f', 1)
                      .arg(p.normal_stress > 0 ? p.shear_stress / p.normal_stress : 0.0, 0, 'f', 3));
}

QString CurveView::reading() const { return reading_->text(); }

void CurveView::clear_current()
{
  current_.reset();
  reading_->clear();
  dirty_ = true;
}

void CurveView::keep_current()
{
  if (current_ && !current_->curve.empty())
    kept_.push_back(*current_);
  current_.reset();
  dirty_ = true;
}

void CurveView::clear_kept()
{
  kept_.clear();
  dirty_ = true;
}

void CurveView::add_lab_curve(const LabCurve& curve)
{
  lab_curves_.push_back(curve);
  dirty_ = true;
}

void CurveView::set_lab_envelope(std::vector<LabPeak> envelope)
{
  envelope_ = std::move(envelope);
  dirty_ = true;
}

void CurveView::resizeEvent(QResizeEvent* event)
{
  QWidget::resizeEvent(event);
  dirty_ = true; // the axis titles' form depends on the height
}

void CurveView::render_if_needed()
{
  if (dirty_ && isVisible())
    render_now();
}

void CurveView::render_now()
{
  dirty_ = false;
  // A run with fewer than two shear points has no line yet (VTK logs an error for one).
  std::vector<scene::PlotRun> runs;
  for (const scene::PlotRun& run : kept_)
    if (scene::shear_stage(run.curve).size() >= 2)
      runs.push_back(run);
  if (current_ && scene::shear_stage(current_->curve).size() >= 2)
    runs.push_back(*current_);
  plots_.set_view_height(static_cast<int>(vtk_->height() * vtk_->devicePixelRatioF()));
  plots_.show(runs, lab_curves_, envelope_, scene::CurveAxis(axis_->currentData().toInt()));
  vtk_->renderWindow()->Render();
}
} // namespace shearbox::gui

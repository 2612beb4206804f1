#include "gui/specimen_view.hpp"

#include "measure/contact_count.hpp"
#include "scene/force_chain_layer.hpp"
#include "scene/particle_quantity.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindowInteractor.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace shearbox::gui
{
SpecimenView::SpecimenView(QWidget* parent) : QWidget(parent)
{
  vtk_ = new QVTKOpenGLNativeWidget(this);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  window->SetMultiSamples(0); // 8x MSAA makes a frame ~4x slower on llvmpipe
  vtk_->setRenderWindow(window);
  vtk_->renderWindow()->AddRenderer(scene_.renderer());
  vtkNew<vtkInteractorStyleTrackballCamera> style; // free 3D rotation, zoom, pan
  vtk_->interactor()->SetInteractorStyle(style);
  // A lighter scene while the mouse turns the view, the full one when it stops.
  // (The style, not the interactor, announces the start and end of a rotation.)
  style->AddObserver(vtkCommand::StartInteractionEvent, this, &SpecimenView::start_dragging);
  style->AddObserver(vtkCommand::EndInteractionEvent, this, &SpecimenView::stop_dragging);
  vtk_->setMinimumSize(320, 240);
  vtk_->installEventFilter(this);

  particles_ = new QCheckBox("Particles");
  particles_->setChecked(true);
  particles_->setToolTip("Hide the spheres to see the force chains or displacement vectors inside");
  colour_by_ = new QComboBox;
  for (const scene::ParticleQuantityInfo& q : scene::particle_quantities())
    colour_by_->addItem(QString::fromUtf8(q.title), int(q.quantity));
  colour_by_->setToolTip("Quantity the particles are coloured by");
  auto* front = new QPushButton("Front");
  front->setToolTip("Orthographic view along +y (the paper's viewpoint)");
  auto* iso = new QPushButton("Iso");
  iso->setToolTip("Perspective view from the front-left-top; drag to rotate freely");

  slab_ = new QCheckBox("Slab y (mm)");
  slab_->setToolTip("Show only the particles and contacts with min <= y <= max");
  slab_min_ = new QDoubleSpinBox;
  slab_max_ = new QDoubleSpinBox;
  for (QDoubleSpinBox* s : {slab_min_, slab_max_})
  {
    s->setRange(-1000.0, 1000.0);
    s->setDecimals(1);
    s->setSingleStep(1.0);
  }
  slab_max_->setValue(60.0);

  chains_ = new QCheckBox("Force chains");
  chains_->setToolTip("One stick per particle contact, width and colour proportional to the normal "
                      "force; the force scale is the largest force seen in this run");
  chain_lines_ = new QCheckBox("as lines");
  chain_lines_->setChecked(true); // every chain at >= 10 fps on a software renderer; cylinders are not
  chain_lines_->setToolTip("Draw chains as flat lines 1-6 px wide in six classes of force; off: "
                           "cylinders whose width is exactly proportional to the force (slower)");
  threshold_ = new QSlider(Qt::Horizontal);
  threshold_->setRange(0, 1000);
  threshold_->setToolTip("Hide contacts weaker than this force");
  threshold_label_ = new QLabel;
  threshold_label_->setMinimumWidth(110);

  vectors_ = new QCheckBox("Displacement x");
  vectors_->setToolTip("Arrows from each particle's position at the start of shear, scaled by the factor");
  vector_scale_ = new QDoubleSpinBox;
  vector_scale_->setRange(0.1, 100.0);
  vector_scale_->setValue(1.0);
  vector_scale_->setSingleStep(0.5);

  pick_label_ = new QLabel("Click a particle to inspect it.");
  pick_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  pick_label_->setWordWrap(true);

  auto* row1 = new QHBoxLayout;
  row1->addWidget(particles_);
  row1->addWidget(new QLabel("colour"));
  row1->addWidget(colour_by_);
  row1->addWidget(front);
  row1->addWidget(iso);
  row1->addSpacing(12);
  row1->addWidget(slab_);
  row1->addWidget(slab_min_);
  row1->addWidget(slab_max_);
  row1->addStretch();
  auto* row2 = new QHBoxLayout;
  row2->addWidget(chains_);
  row2->addWidget(chain_lines_);
  row2->addWidget(new QLabel("threshold"));
  row2->addWidget(threshold_, 1);
  row2->addWidget(threshold_label_);
  row2->addSpacing(12);
  row2->addWidget(vectors_);
  row2->addWidget(vector_scale_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(vtk_, 1);
  layout->addLayout(row1);
  layout->addLayout(row2);
  layout->addWidget(pick_label_);

  connect(colour_by_, qOverload<int>(&QComboBox::currentIndexChanged), this, &SpecimenView::options_changed);
  for (QCheckBox* c : {particles_, slab_, chains_, chain_lines_, vectors_})
    connect(c, &QCheckBox::toggled, this, &SpecimenView::options_changed);
  for (QDoubleSpinBox* s : {slab_min_, slab_max_, vector_scale_})
    connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &SpecimenView::options_changed);
  connect(threshold_, &QSlider::valueChanged, this, &SpecimenView::options_changed);
  auto set_direction = [this](scene::ViewDirection d)
  {
    direction_ = d;
    if (snapshot_)
    {
      scene_.reset_camera(d);
      dirty_ = true;
    }
  };
  connect(front, &QPushButton::clicked, this, [set_direction] { set_direction(scene::ViewDirection::Front); });
  connect(iso, &QPushButton::clicked, this, [set_direction] { set_direction(scene::ViewDirection::Iso); });

  // Frames come from here only, at most ~30 per second, and only when something changed.
  frame_timer_ = new QTimer(this);
  connect(frame_timer_, &QTimer::timeout, this, &SpecimenView::render_if_needed);
  frame_timer_->start(33);
  update_threshold_label();
}

void SpecimenView::set_snapshot(std::shared_ptr<const Snapshot> snapshot)
{
  snapshot_ = std::move(snapshot);
  if (snapshot_ && !force_scale_fixed_)
  {
    // One scale per stage: the pressing transients of equilibration would make every shear-stage
    // chain look faint.
    if (snapshot_->stage != scale_stage_)
      force_scale_ = 0.0;
    scale_stage_ = snapshot_->stage;
    force_scale_ = std::max(force_scale_, scene::ForceChainLayer::largest_force(*snapshot_));
  }
  if (snapshot_ && !slab_range_set_ && !snapshot_->position.empty())
  {
    double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
    for (std::size_t i = 0; i < snapshot_->position.size(); ++i)
    {
      lo = std::min(lo, snapshot_->position[i].y() - snapshot_->radius[i]);
      hi = std::max(hi, snapshot_->position[i].y() + snapshot_->radius[i]);
    }
    const QSignalBlocker b1(slab_min_), b2(slab_max_);
    slab_min_->setValue(lo * 1e3);
    slab_max_->setValue(hi * 1e3);
    slab_range_set_ = true;
  }
  update_threshold_label();
  dirty_ = true;
}

void SpecimenView::reset_force_scale(double scale)
{
  force_scale_ = scale;
  force_scale_fixed_ = scale > 0.0;
  slab_range_set_ = false;
  update_threshold_label();
}

void SpecimenView::set_displacement_reference(std::shared_ptr<const Snapshot> reference)
{
  reference_ = std::move(reference);
  dirty_ = true;
}

scene::SceneOptions SpecimenView::options() const
{
  scene::SceneOptions o;
  o.particles = particles_->isChecked();
  o.colour_by = scene::ParticleQuantity(colour_by_->currentData().toInt());
  if (slab_->isChecked())
    o.slab = scene::Slab{slab_min_->value() * 1e-3, slab_max_->value() * 1e-3};
  o.force_chains = chains_->isChecked();
  o.chains_as_lines = chain_lines_->isChecked();
  o.force_scale = force_scale_;
  o.force_threshold = force_scale_ * threshold_->value() / 1000.0;
  o.displacement_vectors = vectors_->isChecked();
  o.displacement_scale = vector_scale_->value();
  o.displacement_reference = reference_;
  o.light = dragging_;
  return o;
}

void SpecimenView::set_options(const scene::SceneOptions& o)
{
  particles_->setChecked(o.particles);
  colour_by_->setCurrentIndex(colour_by_->findData(int(o.colour_by)));
  slab_->setChecked(o.slab.has_value());
  if (o.slab)
  {
    slab_min_->setValue(o.slab->y_min * 1e3);
    slab_max_->setValue(o.slab->y_max * 1e3);
    slab_range_set_ = true;
  }
  chains_->setChecked(o.force_chains);
  chain_lines_->setChecked(o.chains_as_lines);
  if (force_scale_ > 0)
    threshold_->setValue(int(std::lround(1000.0 * std::clamp(o.force_threshold / force_scale_, 0.0, 1.0))));
  vectors_->setChecked(o.displacement_vectors);
  vector_scale_->setValue(o.displacement_scale);
  options_changed();
}

void SpecimenView::options_changed()
{
  update_threshold_label();
  dirty_ = true;
}

void SpecimenView::update_threshold_label()
{
  threshold_label_->setText(QString("%1 / %2 N")
                              .arg(force_scale_ * threshold_->value() / 1000.0, 0, 'g', 3)
                              .arg(force_scale_, 0, 'g', 3));
}

void SpecimenView::start_dragging()
{
  dragging_ = true;
  // The interactor style renders right after this event; the light scene must be in place.
  static const Snapshot nothing;
  scene_.show(snapshot_ ? *snapshot_ : nothing, options());
}

void SpecimenView::stop_dragging()
{
  dragging_ = false;
  dirty_ = true; // the full scene at the next frame tick
}

void SpecimenView::render_if_needed()
{
  if (dirty_ && isVisible())
    render_now();
}

void SpecimenView::render_now()
{
  dirty_ = false;
  static const Snapshot nothing; // an empty scene still sets the colour bar's lookup table
  scene_.show(snapshot_ ? *snapshot_ : nothing, options());
  if (snapshot_)
  {
    if (!camera_set_)
    {
      scene_.reset_camera(direction_);
      camera_set_ = true;
    }
  }
  vtk_->renderWindow()->Render();
  ++frames_;
}

bool SpecimenView::eventFilter(QObject* watched, QEvent* event)
{
  if (watched == vtk_)
  {
    if (event->type() == QEvent::MouseButtonPress)
      press_position_ = static_cast<QMouseEvent*>(event)->pos();
    else if (event->type() == QEvent::MouseButtonRelease)
    {
      const QPoint at = static_cast<QMouseEvent*>(event)->pos();
      if ((at - press_position_).manhattanLength() < 4) // a click, not a rotation
        pick(at);
    }
  }
  return QWidget::eventFilter(watched, event);
}

void SpecimenView::pick(const QPoint& position)
{
  picked_ = -1;
  if (snapshot_)
  {
    // The view ray through the pixel, intersected with every drawn sphere (imposters cannot be
    // picked by geometry, and 20 000 ray-sphere tests take well under a millisecond).
    vtkRenderer* r = scene_.renderer();
    const double ratio = vtk_->devicePixelRatioF();
    const double x = position.x() * ratio, y = (vtk_->height() - position.y()) * ratio;
    Vec3 ends[2];
    for (int k = 0; k < 2; ++k)
    {
      r->SetDisplayPoint(x, y, double(k));
      r->DisplayToWorld();
      double w[4];
      r->GetWorldPoint(w);
      ends[k] = Vec3(w[0], w[1], w[2]) / (w[3] != 0.0 ? w[3] : 1.0);
    }
    const Vec3 origin = ends[0];
    const Vec3 direction = (ends[1] - ends[0]).normalized();
    const std::optional<scene::Slab> slab = options().slab;
    double best = std::numeric_limits<double>::max();
    const Snapshot& s = *snapshot_;
    for (std::size_t i = 0; i < s.position.size(); ++i)
    {
      if (slab && (s.position[i].y() < slab->y_min || s.position[i].y() > slab->y_max))
        continue;
      const Vec3 to_centre = s.position[i] - origin;
      const double along = to_centre.dot(direction);
      const double miss2 = to_centre.squaredNorm() - along * along;
      const double r2 = s.radius[i] * s.radius[i];
      if (miss2 > r2)
        continue;
      const double hit = along - std::sqrt(r2 - miss2);
      if (hit < best)
      {
        best = hit;
        picked_ = int(i);
      }
    }
  }
  pick_label_->setText(picked_text());
}

QString SpecimenView::picked_text() const
{
  if (!snapshot_ || picked_ < 0 || std::size_t(picked_) >= snapshot_->position.size())
    return "No particle under the cursor.";
  const Snapshot& s = *snapshot_;
  const auto i = std::size_t(picked_);
  const ContactCounts counts = contact_counts(s);
  auto mm = [](const Vec3& v) { return QString("(%1, %2, %3)").arg(v.x() * 1e3, 0, 'f', 3).arg(v.y() * 1e3, 0, 'f', 3).arg(v.z() * 1e3, 0, 'f', 3); };
  const Vec3 displacement = i < s.displacement.size() ? s.displacement[i] : Vec3::Zero();
  return QString("Particle %1: radius %2 mm, position %3 mm, velocity %4 mm/s, displacement %5 mm, %6 contacts (%7 with grains, %8 with walls)")
    .arg(picked_)
    .arg(s.radius[i] * 1e3, 0, 'f', 3)
    .arg(mm(s.position[i]))
    .arg(mm(s.velocity[i]))
    .arg(mm(displacement))
    .arg(counts.total(i))
    .arg(counts.grains[i])
    .arg(counts.walls[i]);
}
} // namespace shearbox::gui

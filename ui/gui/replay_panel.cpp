#include "gui/replay_panel.hpp"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QVBoxLayout>

namespace shearbox::gui
{
ReplayPanel::ReplayPanel(QWidget* parent) : QWidget(parent)
{
  source_ = new QLabel("No results open. File > Open results..., or finish a run.");
  source_->setWordWrap(true);
  label_ = new QLabel;
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setToolTip("Saved snapshot to show (test.snapshot_displacements)");
  slider_->setPageStep(1);
  play_ = new QPushButton("Play");
  play_->setCheckable(true);
  timer_ = new QTimer(this);
  timer_->setInterval(600);
  reference_ = new QComboBox;
  reference_->setToolTip("Displacement vectors start at the particles' positions in this snapshot");

  auto* row = new QHBoxLayout;
  row->addWidget(play_);
  row->addWidget(slider_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(source_);
  layout->addLayout(row);
  layout->addWidget(label_);
  auto* from = new QHBoxLayout;
  from->addWidget(new QLabel("Displacement vectors from"));
  from->addWidget(reference_, 1);
  layout->addLayout(from);
  layout->addStretch();
  connect(reference_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { emit referenceSelected(); });

  connect(slider_, &QSlider::valueChanged, this,
          [this](int i)
          {
            update_label();
            emit snapshotSelected(i);
          });
  connect(play_, &QPushButton::toggled, this, [this](bool on) { on ? timer_->start() : timer_->stop(); });
  connect(timer_, &QTimer::timeout, this,
          [this] { slider_->setValue(slider_->value() >= slider_->maximum() ? 0 : slider_->value() + 1); });
  clear();
}

void ReplayPanel::set_result(std::shared_ptr<const RunResult> result, const QString& source)
{
  result_ = std::move(result);
  source_->setText(QString("%1\n%2 particles, %3 steps, status %4")
                     .arg(source)
                     .arg(result_->info.particle_count)
                     .arg(result_->info.steps)
                     .arg(QString::fromStdString(result_->info.status)));
  const int last = std::max(0, int(result_->snapshots.size()) - 1);
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, last);
    slider_->setValue(0);
  }
  {
    const QSignalBlocker block(reference_);
    reference_->clear();
    reference_->addItem("start of shear", -1);
    for (std::size_t k = 0; k < result_->snapshots.size(); ++k)
      if (result_->snapshots[k].stage == "shear")
        reference_->addItem(QString("x = %1 mm").arg(result_->snapshots[k].shear_displacement * 1e3, 0, 'f', 2),
                            int(k));
    reference_->setEnabled(reference_->count() > 1);
  }
  setEnabled(true);
  slider_->setEnabled(!result_->snapshots.empty());
  play_->setEnabled(result_->snapshots.size() > 1);
  update_label();
}

void ReplayPanel::clear()
{
  result_.reset();
  play_->setChecked(false);
  slider_->setRange(0, 0);
  slider_->setEnabled(false);
  play_->setEnabled(false);
  label_->clear();
  const QSignalBlocker block(reference_);
  reference_->clear();
  reference_->setEnabled(false);
}

std::shared_ptr<const Snapshot> ReplayPanel::displacement_reference() const
{
  return reference_->currentIndex() < 0 ? nullptr : snapshot(reference_->currentData().toInt());
}

int ReplayPanel::index() const { return slider_->value(); }

void ReplayPanel::set_index(int index) { slider_->setValue(index); }

std::shared_ptr<const Snapshot> ReplayPanel::snapshot(int index) const
{
  if (!result_ || index < 0 || std::size_t(index) >= result_->snapshots.size())
    return nullptr;
  return std::shared_ptr<const Snapshot>(result_, &result_->snapshots[std::size_t(index)]);
}

void ReplayPanel::update_label()
{
  const auto s = snapshot(slider_->value());
  if (!s)
  {
    label_->setText(result_ ? "This file holds no snapshots (only the curve)." : "");
    return;
  }
  label_->setText(QString("snapshot %1 of %2: %3, shear displacement %4 mm, step %5, t = %6 s")
                    .arg(slider_->value() + 1)
                    .arg(result_->snapshots.size())
                    .arg(QString::fromStdString(s->stage))
                    .arg(s->shear_displacement * 1e3, 0, 'f', 2)
                    .arg(s->step)
                    .arg(s->time, 0, 'g', 4));
}
} // namespace shearbox::gui

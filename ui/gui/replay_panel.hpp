#pragma once
// Replay of a finished run (an opened results.h5 or the run that just ended): a time slider over
// its saved snapshots, with play/pause. It only selects; the main window shows the selection.
#include "io/results_file.hpp"

#include <QWidget>

#include <memory>

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;

namespace shearbox::gui
{
class ReplayPanel : public QWidget
{
  Q_OBJECT

public:
  explicit ReplayPanel(QWidget* parent = nullptr);

  void set_result(std::shared_ptr<const RunResult> result, const QString& source);
  void clear();
  [[nodiscard]] const std::shared_ptr<const RunResult>& result() const { return result_; }
  [[nodiscard]] int index() const;
  void set_index(int index);
  /// Snapshot `index` of the result, sharing ownership with it; nullptr if out of range.
  [[nodiscard]] std::shared_ptr<const Snapshot> snapshot(int index) const;
  /// Where displacement vectors start: a snapshot chosen in the "vectors from" box, or nullptr
  /// for the start of shear.
  [[nodiscard]] std::shared_ptr<const Snapshot> displacement_reference() const;

signals:
  void snapshotSelected(int index);
  void referenceSelected();

private:
  void update_label();

  std::shared_ptr<const RunResult> result_;
  QLabel* source_ = nullptr;
  QLabel* label_ = nullptr;
  QSlider* slider_ = nullptr;
  QPushButton* play_ = nullptr;
  QComboBox* reference_ = nullptr;
  QTimer* timer_ = nullptr;
};
} // namespace shearbox::gui

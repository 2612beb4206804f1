#pragma once
// The "Gap" tab: a diagnosis written by `shearbox gap` (its gap.json) shown as its verdict, the
// held-out gap before and after, the ranked candidates, the features lab against model (the
// significant ones marked) and the figure of each normal stress beside the file.
#include <QWidget>

#include <filesystem>

class QComboBox;
class QLabel;
class QTableWidget;

namespace shearbox::gui
{
class GapPanel : public QWidget
{
  Q_OBJECT

public:
  explicit GapPanel(QWidget* parent = nullptr);

  /// Reads a gap.json. Throws ConfigError naming the file and the problem (not JSON, not a
  /// diagnosis).
  void open(const std::filesystem::path& file);

  [[nodiscard]] QString verdict() const;
  [[nodiscard]] int effect_count() const;
  [[nodiscard]] int significant_count() const { return significant_; }
  [[nodiscard]] int figure_count() const;

private:
  void show_figure(int index);

  QLabel* verdict_ = nullptr;
  QLabel* shrink_ = nullptr;
  QTableWidget* effects_ = nullptr;
  QTableWidget* features_ = nullptr;
  QComboBox* figures_ = nullptr;
  QLabel* figure_ = nullptr;
  std::filesystem::path dir_;
  int significant_ = 0;
};
} // namespace shearbox::gui

#pragma once
// The "Lesson" tab: the teaching lessons of resources/lessons/ (each a small study file with a
// text beside it, NAME.toml and NAME.md), the text of the chosen one, a button that runs its cases
// one after the other (their curves overlaid), and a list of its finished runs to show in the 3D
// view.
#include "io/parameters.hpp"
#include "protocol/run_result.hpp"

#include <QWidget>

#include <filesystem>
#include <memory>
#include <vector>

class QComboBox;
class QLabel;
class QPushButton;
class QTextBrowser;

namespace shearbox::gui
{
/// Where the lessons are: $SHEARBOX_LESSONS_DIR, or resources/lessons.
std::filesystem::path lessons_directory();

struct LessonRun
{
  QString label;         ///< "dense", "normal_stress = 200 kPa"
  Parameters parameters;
};

class LessonPanel : public QWidget
{
  Q_OBJECT

public:
  explicit LessonPanel(QWidget* parent = nullptr);

  [[nodiscard]] int lesson_count() const;
  void select(int index);
  [[nodiscard]] QString title() const;
  [[nodiscard]] QString text() const;
  /// The chosen lesson's runs, in order. Throws ConfigError if its file is broken.
  [[nodiscard]] std::vector<LessonRun> runs() const;

  void clear_finished();
  void add_finished(const QString& label, std::shared_ptr<const RunResult> result);
  [[nodiscard]] std::shared_ptr<const RunResult> finished(int index) const;
  [[nodiscard]] int finished_count() const { return static_cast<int>(results_.size()); }
  /// "running 2 of 3: loose" while a lesson runs, "" when none.
  void set_status(const QString& text);

signals:
  void runRequested();
  void showRequested(int finished_index);

private:
  void show_text();

  struct Lesson
  {
    QString title;
    std::filesystem::path file;
  };
  std::vector<Lesson> lessons_;
  QComboBox* choice_ = nullptr;
  QTextBrowser* text_ = nullptr;
  QPushButton* run_ = nullptr;
  QComboBox* shown_ = nullptr;
  QLabel* status_ = nullptr;
  std::vector<std::shared_ptr<const RunResult>> results_;
};
} // namespace shearbox::gui

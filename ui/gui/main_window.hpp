#pragma once
// The desktop app's window: 3D view and live curves in the middle, parameters and replay in a
// side panel, run controls in the tool bar, progress in the status bar. It owns the
// SimulationController and pulls from it on a timer; it never reads live engine state.
#include "gui/simulation_controller.hpp"

#include <QMainWindow>

#include <filesystem>
#include <functional>
#include <memory>

class QAction;
class QComboBox;
class QLabel;
class QPlainTextEdit;
class QTabWidget;
class QTimer;

namespace shearbox::gui
{
class CurveView;
class LessonPanel;
struct LessonRun;
class GapPanel;
class ParameterForm;
class ReplayPanel;
class SpecimenView;

class MainWindow : public QMainWindow
{
  Q_OBJECT

public:
  /// The stage of the test in words a student understands, with its target.
  static QString stage_in_words(const std::string& stage, const Parameters& p);
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens a TOML config (into the form) or a results file (into the replay). On failure shows
  /// the reason in a message box unless `quiet`, and returns it; empty on success.
  QString open_file(const std::filesystem::path& path, bool quiet = false);
  /// Starts a run with the form's values; false (and the reason in the form) if they are invalid.
  bool start_run();
  /// Writes the finished or replayed run. Throws ResultsFileError (e.g. the file exists and
  /// `overwrite` is false).
  void save_results(const std::filesystem::path& path, bool overwrite);
  /// The whole window as shown, with the OpenGL views read from their framebuffers.
  QImage grab_window_image();

  [[nodiscard]] SimulationController& controller() { return *controller_; }
  [[nodiscard]] SpecimenView& specimen_view() { return *specimen_; }
  [[nodiscard]] CurveView& curve_view() { return *curves_; }
  [[nodiscard]] ParameterForm& parameter_form() { return *form_; }
  [[nodiscard]] ReplayPanel& replay_panel() { return *replay_; }
  [[nodiscard]] LessonPanel& lesson_panel() { return *lesson_; }
  [[nodiscard]] GapPanel& gap_panel() { return *gap_; }
  /// Runs the chosen lesson's cases one after the other; false (with the reason in the status
  /// bar) if a run is in progress or the lesson cannot be read.
  bool start_lesson();
  /// Shows finished lesson run `index` in the 3D view and the replay; false while a run is live.
  bool show_lesson_run(int index);
  /// Live curve points of the current run received so far.
  [[nodiscard]] std::size_t live_curve_points() const { return live_curve_.size(); }

protected:
  void closeEvent(QCloseEvent* event) override;

private:
  /// Starts a live run with `start` and sets the views up for it.
  void begin_live_run(const std::function<void()>& start);
  void build_actions();
  void poll();          ///< newest snapshot, progress, messages (fast timer)
  void poll_curves();   ///< new curve points (slow timer)
  void state_changed(RunState state);
  void show_replay_snapshot(int index);
  void update_actions();
  void choose_and_open();
  void choose_and_save();
  void choose_and_export();
  /// Writes STEM_view.png and STEM_plots.png; false if either fails.
  bool export_images(const QString& stem);
  void choose_lab_curve();
  void log(const QString& text);
  QString run_label() const;
  void start_next_lesson_run();
  void end_lesson(const QString& why);


  std::unique_ptr<SimulationController> controller_;
  SpecimenView* specimen_ = nullptr;
  CurveView* curves_ = nullptr;
  ParameterForm* form_ = nullptr;
  ReplayPanel* replay_ = nullptr;
  LessonPanel* lesson_ = nullptr;
  GapPanel* gap_ = nullptr;
  std::vector<LessonRun> lesson_queue_; ///< the lesson's runs still to start
  QString lesson_run_;                  ///< label of the lesson run in progress, "" if none
  int lesson_total_ = 0;
  QTabWidget* side_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QComboBox* presets_ = nullptr;
  QAction* run_ = nullptr;
  QAction* pause_ = nullptr;
  QAction* step_ = nullptr;
  QAction* stop_ = nullptr;
  QAction* reset_ = nullptr;
  QAction* save_ = nullptr;
  QLabel* state_label_ = nullptr;
  QLabel* stage_label_ = nullptr;
  QLabel* sheared_label_ = nullptr;
  QLabel* speed_label_ = nullptr;
  QLabel* eta_label_ = nullptr;
  QTimer* poll_timer_ = nullptr;
  QTimer* curve_timer_ = nullptr;

  std::filesystem::path config_path_;
  std::vector<CurvePoint> live_curve_;
  bool live_ = false;     ///< the views follow the controller (else the replay)
  bool run_kept_ = true;  ///< the current run's curve was moved to the earlier runs
};
} // namespace shearbox::gui

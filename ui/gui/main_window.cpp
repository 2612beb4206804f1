#include "gui/main_window.hpp"

#include "gui/curve_view.hpp"
#include "gui/gap_panel.hpp"
#include "gui/lesson_panel.hpp"
#include "gui/parameter_form.hpp"
#include "gui/presets.hpp"
#include "gui/replay_panel.hpp"
#include "gui/specimen_view.hpp"

#include "scene/force_chain_layer.hpp"

#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "io/lab_reference.hpp"
#include "protocol/run_result.hpp"
#include "util/error.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPlainTextEdit>
#include <QSaveFile>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QVTKOpenGLNativeWidget.h>

namespace shearbox::gui
{
MainWindow::MainWindow(QWidget* parent)
  : QMainWindow(parent), controller_(std::make_unique<SimulationController>())
{
  setWindowTitle("shearbox — direct shear test");
  specimen_ = new SpecimenView;
  curves_ = new CurveView;
  form_ = new ParameterForm;
  replay_ = new ReplayPanel;
  lesson_ = new LessonPanel;
  gap_ = new GapPanel;
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(2000);

  side_ = new QTabWidget;
  side_->addTab(form_, "Parameters");
  side_->addTab(replay_, "Replay");
  side_->addTab(lesson_, "Lesson");
  side_->addTab(gap_, "Gap");
  side_->addTab(log_, "Messages");
  side_->setMinimumWidth(400);

  auto* views = new QSplitter(Qt::Vertical);
  views->addWidget(specimen_);
  views->addWidget(curves_);
  views->setStretchFactor(0, 3);
  views->setStretchFactor(1, 2);
  auto* centre = new QSplitter(Qt::Horizontal);
  centre->addWidget(views);
  centre->addWidget(side_);
  centre->setStretchFactor(0, 3);
  centre->setStretchFactor(1, 1);
  setCentralWidget(centre);

  state_label_ = new QLabel;
  stage_label_ = new QLabel;
  sheared_label_ = new QLabel;
  speed_label_ = new QLabel;
  eta_label_ = new QLabel;
  for (QLabel* l : {state_label_, stage_label_, sheared_label_, speed_label_, eta_label_})
    statusBar()->addPermanentWidget(l);

  build_actions();

  try
  {
    curves_->set_lab_envelope(read_lab_envelope(default_lab_envelope_path()));
  }
  catch (const ConfigError& e)
  {
    log(QString("lab envelope not shown: %1").arg(e.what()));
  }

  connect(controller_.get(), &SimulationController::stateChanged, this, &MainWindow::state_changed);
  connect(replay_, &ReplayPanel::snapshotSelected, this, &MainWindow::show_replay_snapshot);
  connect(lesson_, &LessonPanel::runRequested, this, &MainWindow::start_lesson);
  connect(lesson_, &LessonPanel::showRequested, this, &MainWindow::show_lesson_run);
  connect(replay_, &ReplayPanel::referenceSelected, this,
          [this] { specimen_->set_displacement_reference(replay_->displacement_reference()); });
  poll_timer_ = new QTimer(this);
  connect(poll_timer_, &QTimer::timeout, this, &MainWindow::poll);
  poll_timer_->start(50);
  curve_timer_ = new QTimer(this);
  connect(curve_timer_, &QTimer::timeout, this, &MainWindow::poll_curves);
  curve_timer_->start(300);
  update_actions();
  resize(1600, 1000);
}

MainWindow::~MainWindow() = default;

void MainWindow::build_actions()
{
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open config, results, checkpoint or gap diagnosis...", this, &MainWindow::choose_and_open, QKeySequence(QKeySequence::Open));
  save_ = file->addAction("&Save results...", this, &MainWindow::choose_and_save, QKeySequence(QKeySequence::Save));
  file->addAction("Load &lab curve (CSV)...", this, &MainWindow::choose_lab_curve);
  file->addAction("&Export view and plots (PNG)...", this, &MainWindow::choose_and_export);
  file->addAction("Forget earlier runs' curves", this, [this] { curves_->clear_kept(); });
  file->addSeparator();
  file->addAction("&Quit", this, &QWidget::close, QKeySequence(QKeySequence::Quit));

  QToolBar* bar = addToolBar("Run");
  bar->setObjectName("run_toolbar");
  presets_ = new QComboBox;
  presets_->addItem("Presets...");
  for (const Preset& p : presets())
    presets_->addItem(p.name, QString::fromStdString(p.path.string()));
  presets_->setToolTip("Load a ready-made configuration from resources/configs into the form");
  connect(presets_, qOverload<int>(&QComboBox::activated), this,
          [this](int i)
          {
            if (i > 0)
              open_file(presets_->itemData(i).toString().toStdString());
          });
  bar->addWidget(presets_);
  bar->addSeparator();
  run_ = bar->addAction("Run", this,
                        [this]
                        {
                          if (controller_->state() == RunState::Paused)
                            controller_->resume();
                          else
                            start_run();
                        });
  run_->setShortcut(Qt::Key_F5);
  run_->setToolTip("Start a run with the form's parameters, or resume a paused one (F5)");
  pause_ = bar->addAction("Pause", this, [this] { controller_->pause(); });
  pause_->setShortcut(Qt::Key_F6);
  pause_->setToolTip("Pause at the next poll (F6)");
  step_ = bar->addAction("Step", this, [this] { controller_->step(); });
  step_->setShortcut(Qt::Key_F7);
  step_->setToolTip("Advance a few hundred steps, to the next poll, and pause (F7)");
  stop_ = bar->addAction("Stop", this, [this] { controller_->stop(); });
  stop_->setShortcut(Qt::Key_F8);
  stop_->setToolTip("End the run early; what was recorded is kept and can be saved (F8)");
  reset_ = bar->addAction("Reset", this,
                          [this]
                          {
                            if (!lesson_run_.isEmpty())
                              end_lesson("reset");
                            controller_->reset();
                            live_ = false;
                            live_curve_.clear();
                            curves_->clear_current();
                            run_kept_ = true;
                            specimen_->set_snapshot(nullptr);
                          });
  reset_->setToolTip("Stop and forget the current run");
  for (QMenu* run_menu = menuBar()->addMenu("&Run"); QAction* a : {run_, pause_, step_, stop_, reset_})
    run_menu->addAction(a);
}

QString MainWindow::open_file(const std::filesystem::path& path, bool quiet)
{
  QString error;
  try
  {
    if (path.extension() == ".json")
    {
      gap_->open(path); // a diagnosis of `shearbox gap`: shown in its tab, the run is not touched
      side_->setCurrentWidget(gap_);
      log(QString("gap diagnosis %1").arg(QString::fromStdString(path.string())));
      return error;
    }
    if (path.extension() == ".h5")
    {
      if (controller_->state() == RunState::Running || controller_->state() == RunState::Paused)
      {
        if (!quiet && QMessageBox::question(this, "Stop the run?",
                                            "A run is in progress. Stop it and discard it to open " +
                                              QString::fromStdString(path.filename().string()) + "?") !=
                        QMessageBox::Yes)
          return "kept the running test";
        controller_->reset();
      }
      if (is_checkpoint_file(path))
      {
        // A checkpoint of an unfinished run (shearbox run writes them): continue it.
        RunCheckpoint checkpoint = read_checkpoint(path);
        form_->set_parameters(checkpoint.parameters);
        const std::int64_t step = checkpoint.state.step;
        const std::string stage = stage_name(checkpoint.progress.stage);
        begin_live_run([&] { controller_->start_from_checkpoint(std::move(checkpoint)); });
        log(QString("continuing %1 from step %2 (%3 stage)")
              .arg(QString::fromStdString(path.string()))
              .arg(step)
              .arg(QString::fromStdString(stage)));
        update_actions();
        return error;
      }
      auto result = std::make_shared<const RunResult>(read_results(path));
      if (!run_kept_)
        curves_->keep_current();
      live_ = false;
      run_kept_ = false;
      form_->set_parameters(result->parameters);
      double largest = 0.0;
      for (const Snapshot& s : result->snapshots)
        largest = std::max(largest, scene::ForceChainLayer::largest_force(s));
      specimen_->reset_force_scale(largest); // one force scale across the replay
      replay_->set_result(result, QString::fromStdString(path.string()));
      specimen_->set_displacement_reference(nullptr);
      curves_->set_current(scene::PlotRun{path.parent_path().filename().string() + " (file)", result->curve,
                                          result->parameters.real("test.normal_stress")});
      specimen_->reframe();
      show_replay_snapshot(0);
      side_->setCurrentWidget(replay_);
      log(QString("opened %1").arg(QString::fromStdString(path.string())));
      // What the run warned of while it ran (a porosity off its target, a stage that gave up).
      const std::vector<std::string> warnings = split_lines(result->info.warnings);
      for (const std::string& w : warnings)
        log(QString("warning (from the run): %1").arg(QString::fromStdString(w)));
      if (!warnings.empty())
        statusBar()->showMessage(QString("This run warned%1 (see Messages): %2")
                                   .arg(warnings.size() > 1 ? QString(" %1 times").arg(warnings.size()) : QString())
                                   .arg(QString::fromStdString(warnings.front())));
    }
    else
    {
      const Parameters parameters = load_config(path);
      for (const std::string& w : parameters.unit_warnings())
        log(QString("warning: %1").arg(QString::fromStdString(w)));
      form_->set_parameters(parameters);
      config_path_ = path;
      side_->setCurrentWidget(form_);
      log(QString("loaded %1").arg(QString::fromStdString(path.string())));
    }
  }
  catch (const std::exception& e) // ConfigError, ResultsFileError
  {
    error = QString::fromStdString(e.what());
    log("error: " + error);
    if (!quiet)
      QMessageBox::warning(this, "Cannot open", error);
  }
  update_actions();
  return error;
}

bool MainWindow::start_run()
{
  const std::optional<Parameters> parameters = form_->parameters();
  if (!parameters)
  {
    side_->setCurrentWidget(form_);
    statusBar()->showMessage("Not started: " + form_->error_text(), 8000);
    return false;
  }
  try
  {
    begin_live_run([&] { controller_->start(*parameters); });
  }
  catch (const ConfigError& e)
  {
    statusBar()->showMessage(QString("Not started: %1").arg(e.what()), 8000);
    return false;
  }
  log(QString("run started: %1").arg(run_label()));
  update_actions();
  return true;
}

void MainWindow::begin_live_run(const std::function<void()>& start)
{
  start();
  if (!run_kept_)
    curves_->keep_current();
  run_kept_ = false;
  live_ = true;
  live_curve_.clear();
  replay_->clear();
  specimen_->set_displacement_reference(nullptr);
  specimen_->reset_force_scale();
  specimen_->set_snapshot(nullptr);
  specimen_->reframe();
}

QString MainWindow::stage_in_words(const std::string& stage, const Parameters& p)
{
  const double stress = p.real("test.normal_stress") / 1e3;
  if (stage == "generation")
    return "making the specimen: the grains grow in a loose cloud";
  if (stage == "equilibration")
    return QString("settling: the cap presses the grains to %1 kPa").arg(stress, 0, 'g', 4);
  if (stage == "consolidation")
    return QString("consolidating: the cap holds σn = %1 kPa").arg(stress, 0, 'g', 4);
  if (stage == "opening gap")
    return QString("opening a %1 mm gap between the box halves").arg(p.real("box.gap") * 1e3, 0, 'g', 3);
  if (stage == "shear")
    return QString("shearing: the lower box moves at %1 mm/s, σn held at %2 kPa")
      .arg(p.real("test.shear_velocity") * 1e3, 0, 'g', 3)
      .arg(stress, 0, 'g', 4);
  return QString::fromStdString(stage);
}

QString MainWindow::run_label() const
{
  if (!lesson_run_.isEmpty())
    return lesson_run_;
  const QString name = config_path_.empty() ? QString("run") : preset_name(config_path_);
  return QString("%1, %2 kPa").arg(name).arg(controller_->parameters().real("test.normal_stress") / 1e3, 0, 'g', 4);
}

void MainWindow::poll()
{
  for (const std::string& m : controller_->take_messages())
    log(QString::fromStdString(m));
  if (!live_)
    return;
  if (auto snapshot = controller_->take_snapshot())
    specimen_->set_snapshot(std::move(snapshot)); // drawn by the view's own frame timer
  if (const auto p = controller_->progress())
  {
    stage_label_->setText(stage_in_words(p->stage, controller_->parameters()));
    QString sheared = QString("sheared %1 / %2 mm").arg(p->shear_displacement * 1e3, 0, 'f', 2).arg(p->target_displacement * 1e3, 0, 'f', 2);
    if (p->escaped_grains > 0)
      sheared += QString(", %1 grains lost through the gap").arg(p->escaped_grains);
    sheared_label_->setText(sheared);
    speed_label_->setText(QString("%1 steps/s").arg(p->steps_per_second, 0, 'f', 0));
    if (controller_->state() == RunState::Finished)
      eta_label_->setText("done");
    else
      eta_label_->setText(p->eta_seconds >= 0 ? QString("%1 s left").arg(p->eta_seconds, 0, 'f', 0)
                                              : QString("time left: ?"));
  }
}

void MainWindow::poll_curves()
{
  if (!live_)
    return;
  const std::size_t before = live_curve_.size();
  controller_->append_new_curve_points(live_curve_);
  if (live_curve_.size() != before)
    curves_->set_current(scene::PlotRun{run_label().toStdString(), live_curve_,
                                        controller_->parameters().real("test.normal_stress")});
}

void MainWindow::state_changed(RunState state)
{
  state_label_->setText(QString("[%1]").arg(run_state_name(state)));
  if (state == RunState::Finished && live_)
  {
    poll();
    poll_curves();
    if (auto snapshot = controller_->latest_snapshot())
      specimen_->set_snapshot(snapshot);
    const auto result = controller_->result();
    log(QString("run %1: %2 steps in %3 s (%4 steps/s)")
          .arg(QString::fromStdString(result->info.status))
          .arg(result->info.steps)
          .arg(result->info.wall_seconds, 0, 'f', 1)
          .arg(double(result->info.steps) / std::max(result->info.wall_seconds, 1e-9), 0, 'f', 0));
    replay_->set_result(result, "this session's run: " + run_label());
    specimen_->set_displacement_reference(nullptr);
    if (!lesson_run_.isEmpty())
    {
      lesson_->add_finished(lesson_run_, result);
      if (result->info.status != "complete")
        end_lesson("stopped");
      else if (lesson_queue_.empty())
        end_lesson("done: switch between its runs with \"show\" in the Lesson tab");
      else
        QTimer::singleShot(0, this, &MainWindow::start_next_lesson_run);
    }
  }
  else if (state == RunState::Failed)
  {
    if (!lesson_run_.isEmpty())
      end_lesson("a run failed");
    log("run failed: " + QString::fromStdString(controller_->error()));
    statusBar()->showMessage("Run failed: " + QString::fromStdString(controller_->error()));
  }
  update_actions();
}

bool MainWindow::start_lesson()
{
  if (controller_->state() == RunState::Running || controller_->state() == RunState::Paused)
  {
    statusBar()->showMessage("A run is in progress: stop it first to start the lesson", 8000);
    return false;
  }
  try
  {
    lesson_queue_ = lesson_->runs();
  }
  catch (const std::exception& e)
  {
    statusBar()->showMessage(QString("Cannot start the lesson: %1").arg(e.what()), 8000);
    return false;
  }
  if (lesson_queue_.empty())
    return false;
  lesson_total_ = static_cast<int>(lesson_queue_.size());
  lesson_->clear_finished();
  curves_->clear_kept(); // the plots show the lesson's runs, overlaid
  run_kept_ = true;
  log(QString("lesson: %1 (%2 runs)").arg(lesson_->title()).arg(lesson_total_));
  start_next_lesson_run();
  side_->setCurrentWidget(lesson_); // its text beside the runs
  return true;
}

void MainWindow::start_next_lesson_run()
{
  if (lesson_queue_.empty())
    return;
  LessonRun next = std::move(lesson_queue_.front());
  lesson_queue_.erase(lesson_queue_.begin());
  lesson_run_ = next.label;
  form_->set_parameters(next.parameters);
  try
  {
    begin_live_run([&] { controller_->start(next.parameters); });
  }
  catch (const ConfigError& e)
  {
    end_lesson(QString("not started: %1").arg(e.what()));
    return;
  }
  const int number = lesson_total_ - static_cast<int>(lesson_queue_.size());
  lesson_->set_status(QString("running %1 of %2: %3").arg(number).arg(lesson_total_).arg(lesson_run_));
  log(QString("lesson run %1 of %2: %3").arg(number).arg(lesson_total_).arg(lesson_run_));
  update_actions();
}

void MainWindow::end_lesson(const QString& why)
{
  lesson_queue_.clear();
  lesson_run_.clear();
  lesson_->set_status("");
  log("lesson " + why);
  statusBar()->showMessage("Lesson " + why, 8000);
}

bool MainWindow::show_lesson_run(int index)
{
  const auto result = lesson_->finished(index);
  if (!result || controller_->state() == RunState::Running || controller_->state() == RunState::Paused)
    return false;
  double largest = 0.0;
  for (const Snapshot& s : result->snapshots)
    largest = std::max(largest, scene::ForceChainLayer::largest_force(s));
  live_ = false;
  specimen_->reset_force_scale(largest);
  replay_->set_result(result, QString("lesson run: %1").arg(index + 1));
  specimen_->set_displacement_reference(nullptr);
  if (!result->snapshots.empty())
    show_replay_snapshot(static_cast<int>(result->snapshots.size()) - 1); // the end of the shear shows most
  return true;
}

void MainWindow::show_replay_snapshot(int index)
{
  if (auto s = replay_->snapshot(index))
  {
    live_ = false;
    specimen_->set_snapshot(std::move(s));
  }
}

void MainWindow::update_actions()
{
  const RunState s = controller_->state();
  const bool active = s == RunState::Running || s == RunState::Paused;
  run_->setText(s == RunState::Paused ? "Resume" : "Run");
  run_->setEnabled(s != RunState::Running);
  pause_->setEnabled(s == RunState::Running);
  step_->setEnabled(active);
  stop_->setEnabled(active);
  reset_->setEnabled(s != RunState::Idle);
  save_->setEnabled(controller_->result() || replay_->result());
  form_->setEnabled(!active);
  state_label_->setText(QString("[%1]").arg(run_state_name(s)));
}

void MainWindow::save_results(const std::filesystem::path& path, bool overwrite)
{
  std::shared_ptr<const RunResult> result = replay_->result() ? replay_->result() : controller_->result();
  if (!result)
    throw ResultsFileError("there is no finished run to save");
  write_results(path, *result, overwrite);
  log(QString("saved %1").arg(QString::fromStdString(path.string())));
}

void MainWindow::choose_and_open()
{
  const QString file = QFileDialog::getOpenFileName(this, "Open", QString::fromStdString(presets_directory().string()),
                                                    "Configs, results, checkpoints and gap diagnoses (*.toml *.h5 *.json);;All files (*)");
  if (!file.isEmpty())
    open_file(file.toStdString());
}

void MainWindow::choose_and_save()
{
  const QString file = QFileDialog::getSaveFileName(this, "Save results", "results.h5", "Results (*.h5)", nullptr,
                                                    QFileDialog::DontConfirmOverwrite);
  if (file.isEmpty())
    return;
  bool overwrite = false;
  if (std::filesystem::exists(file.toStdString()))
  {
    if (QMessageBox::question(this, "Replace?", file + " exists. Replace it?") != QMessageBox::Yes)
      return;
    overwrite = true;
  }
  try
  {
    save_results(file.toStdString(), overwrite);
  }
  catch (const ResultsFileError& e)
  {
    QMessageBox::warning(this, "Not saved", e.what());
  }
}

void MainWindow::choose_and_export()
{
  // The dialog names a stem; the files written are STEM_view.png and STEM_plots.png, so those are
  // the ones to ask about.
  const QString base = QFileDialog::getSaveFileName(this, "Export PNG (view and plots)", "shearbox.png",
                                                    "PNG (*.png)", nullptr, QFileDialog::DontConfirmOverwrite);
  if (base.isEmpty())
    return;
  QString stem = base;
  if (stem.endsWith(".png", Qt::CaseInsensitive))
    stem.chop(4);
  const QString view = stem + "_view.png", plots = stem + "_plots.png";
  QStringList existing;
  for (const QString& f : {view, plots})
    if (QFileInfo::exists(f))
      existing << QFileInfo(f).fileName();
  if (!existing.isEmpty() &&
      QMessageBox::question(this, "Replace files?", existing.join(" and ") + " already exist. Replace them?") !=
        QMessageBox::Yes)
    return;
  const bool ok = export_images(stem);
  log(ok ? QString("exported %1 and %2").arg(view, plots) : QString("export to %1 failed").arg(stem));
}

bool MainWindow::export_images(const QString& stem)
{
  // Through QSaveFile: a failed write leaves an existing picture as it was.
  auto write = [](const QImage& image, const QString& file)
  {
    QSaveFile out(file);
    return out.open(QIODevice::WriteOnly) && image.save(&out, "PNG") && out.commit();
  };
  return write(specimen_->vtk_widget()->grabFramebuffer(), stem + "_view.png") &&
         write(curves_->vtk_widget()->grabFramebuffer(), stem + "_plots.png");
}

void MainWindow::choose_lab_curve()
{
  const QString file = QFileDialog::getOpenFileName(this, "Lab curve", QString(), "CSV (*.csv);;All files (*)");
  if (file.isEmpty())
    return;
  try
  {
    curves_->add_lab_curve(read_lab_curve(file.toStdString()));
  }
  catch (const ConfigError& e)
  {
    QMessageBox::warning(this, "Cannot read lab curve", e.what());
  }
}

QImage MainWindow::grab_window_image()
{
  // QWidget::grab() leaves QOpenGLWidgets blank or stale; paint their framebuffers over it.
  QImage image = grab().toImage();
  QPainter painter(&image);
  for (QVTKOpenGLNativeWidget* w : {specimen_->vtk_widget(), curves_->vtk_widget()})
    painter.drawImage(QRect(w->mapTo(this, QPoint(0, 0)), w->size()), w->grabFramebuffer());
  return image;
}

void MainWindow::log(const QString& text) { log_->appendPlainText(text); }

void MainWindow::closeEvent(QCloseEvent* event)
{
  controller_->reset(); // the worker ends before the widgets it never touches anyway
  event->accept();
}
} // namespace shearbox::gui

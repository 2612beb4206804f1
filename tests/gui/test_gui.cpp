// Desktop app tests: the simulation controller (start, pause, step, resume, stop, reset on the
// teaching demo), replay of a results file, the parameter form refusing an invalid value, and the
// real window under Xvfb (pixels of the 3D view and the plots). Run under xvfb-run (see
// CMakeLists.txt): the VTK widgets need a real GLX context.
#include "gui/curve_view.hpp"
#include "gui/gap_panel.hpp"
#include "gui/lesson_panel.hpp"
#include "gui/main_window.hpp"
#include "gui/parameter_form.hpp"
#include "gui/replay_panel.hpp"
#include "gui/simulation_controller.hpp"
#include "gui/specimen_view.hpp"
#include "gui/synthetic_snapshot.hpp"

#include "gap/gap_json.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "io/results_file.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"

#include <QComboBox>
#include <QImage>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProcess>
#include <QSet>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace shearbox;
using gui::RunState;

namespace
{
/// A quick box of x3 grains (seconds to run), not the teaching demo.
const std::filesystem::path demo = std::filesystem::path(SHEARBOX_SOURCE_DIR) / "tests/data/quick_box.toml";

/// The quick box, shortened: 1 mm of shear with snapshots at 0, 0.5 and 1 mm (a few seconds).
Parameters short_demo()
{
  Parameters p = load_config(demo);
  apply_overrides(p, {"test.shear_displacement=0.001", "test.snapshot_displacements=[0, 0.0005, 0.001]"});
  return p;
}

/// The quick box sheared 12 mm, twelve times the short run's shear, for the tests that pause,
/// stop or reset a run: on a fast machine the short run could end before the command reached it
/// (seen: `stop` after `resume` found the run complete). They never run it to its end.
Parameters long_demo()
{
  Parameters p = load_config(demo);
  apply_overrides(p, {"test.shear_displacement=0.012", "test.snapshot_displacements=[0]"});
  return p;
}

/// A wait in ms, stretched by SHEARBOX_TEST_TIME_FACTOR (set for sanitizer builds, where the
/// engine runs several times slower).
int patience(int ms)
{
  const char* factor = std::getenv("SHEARBOX_TEST_TIME_FACTOR");
  return factor != nullptr ? ms * std::max(1, std::atoi(factor)) : ms;
}

std::int64_t latest_step(const gui::SimulationController& c)
{
  const auto s = c.latest_snapshot();
  return s ? s->step : -1;
}

struct PixelStats
{
  double non_background = 0.0; ///< fraction of pixels that are not near-white/near-grey
  int colours = 0;             ///< distinct colours (quantised to 4 bits a channel)
  int bluish = 0;              ///< pixels of a blue-dominated colour (the first curve's line)
};

PixelStats stats(const QImage& image)
{
  PixelStats s;
  QSet<int> colours;
  long other = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
    {
      const QRgb c = image.pixel(x, y);
      const int r = qRed(c), g = qGreen(c), b = qBlue(c);
      const bool greyish = std::abs(r - g) < 12 && std::abs(g - b) < 12;
      if (!greyish)
        ++other;
      if (b > 120 && b > r + 50 && b > g + 20)
        ++s.bluish;
      colours.insert(((r >> 4) << 8) | ((g >> 4) << 4) | (b >> 4));
    }
  s.non_background = double(other) / double(image.width() * image.height());
  s.colours = int(colours.size());
  return s;
}

QString screenshot_path(const QString& name)
{
  QDir().mkpath(SHEARBOX_GUI_SCREENSHOT_DIR);
  return QString(SHEARBOX_GUI_SCREENSHOT_DIR) + "/" + name;
}
} // namespace

class GuiTest : public QObject
{
  Q_OBJECT

private slots:
  void controllerPauseStepResumeStop()
  {
    gui::SimulationController c;
    QCOMPARE(c.state(), RunState::Idle);
    c.start(long_demo());
    QCOMPARE(c.state(), RunState::Running);
    QTRY_VERIFY_WITH_TIMEOUT(c.progress().has_value(), patience(20000));

    c.pause();
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Paused, patience(10000));
    const std::int64_t paused_at = latest_step(c); // a pause publishes the state it stopped at
    QVERIFY(paused_at > 0);
    QTest::qWait(300);
    QCOMPARE(c.state(), RunState::Paused);
    QCOMPARE(latest_step(c), paused_at); // nothing moves while paused

    c.step();
    QTRY_VERIFY_WITH_TIMEOUT(latest_step(c) > paused_at, patience(10000));
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Paused, patience(10000));
    const std::int64_t stepped_to = latest_step(c);
    QVERIFY2(stepped_to - paused_at <= 2000, qPrintable(QString("one step advanced %1 steps").arg(stepped_to - paused_at)));
    QTest::qWait(200);
    QCOMPARE(latest_step(c), stepped_to);

    c.resume();
    QTRY_VERIFY_WITH_TIMEOUT(c.progress() && c.progress()->step > stepped_to + 1000, patience(10000));
    std::vector<CurvePoint> curve;
    c.append_new_curve_points(curve);
    QVERIFY(!curve.empty());

    c.stop();
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Finished, patience(10000));
    QVERIFY(c.result());
    QCOMPARE(QString::fromStdString(c.result()->info.status), QString("interrupted"));
  }

  void controllerResetAndRestartAtAnyMoment()
  {
    gui::SimulationController c;
    for (int delay_ms : {0, 50, 400})
    {
      c.start(long_demo());
      QTest::qWait(delay_ms);
      c.reset(); // joins the worker; must not hang or crash in any stage
      QCOMPARE(c.state(), RunState::Idle);
      QVERIFY(!c.latest_snapshot());
    }
    // Reset while paused, and stop while paused.
    c.start(long_demo());
    c.pause();
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Paused, patience(20000));
    c.reset();
    QCOMPARE(c.state(), RunState::Idle);
    c.start(long_demo());
    c.pause();
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Paused, patience(20000));
    c.stop();
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Finished, patience(10000));
    // A controller destroyed mid-run stops and joins its worker.
    auto doomed = std::make_unique<gui::SimulationController>();
    doomed->start(long_demo());
    QTest::qWait(100);
    doomed.reset();
  }

  void controllerRunsToCompletionAndReplays()
  {
    gui::SimulationController c;
    c.start(short_demo());
    QTRY_COMPARE_WITH_TIMEOUT(c.state(), RunState::Finished, patience(60000));
    const auto result = c.result();
    QCOMPARE(QString::fromStdString(result->info.status), QString("complete"));
    QCOMPARE(result->snapshots.size(), std::size_t(3));

    QTemporaryDir dir;
    const std::filesystem::path h5 = dir.filePath("results.h5").toStdString();
    write_results(h5, *result, false);

    gui::MainWindow window;
    window.show();
    QVERIFY(window.open_file(h5, true).isEmpty());
    gui::ReplayPanel& replay = window.replay_panel();
    QVERIFY(replay.result());
    QCOMPARE(replay.result()->snapshots.size(), std::size_t(3));
    QCOMPARE(replay.result()->curve.size(), result->curve.size());
    replay.set_index(2);
    QCOMPARE(window.specimen_view().snapshot()->step, result->snapshots[2].step);
    QVERIFY(std::abs(window.specimen_view().snapshot()->shear_displacement - 0.001) < 1e-6);
    replay.set_index(0);
    QCOMPARE(window.specimen_view().snapshot()->step, result->snapshots[0].step);
    // Beside the curves: the last point's sigma_n, tau and tau/sigma_n.
    const CurvePoint& last = result->curve.back();
    const QString reading = window.curve_view().reading();
    QVERIFY2(reading.contains(QString("τ/σn %1").arg(last.shear_stress / last.normal_stress, 0, 'f', 3)),
             qPrintable(reading));
    QVERIFY2(reading.contains(QString("σn %1 kPa").arg(last.normal_stress / 1e3, 0, 'f', 1)), qPrintable(reading));
    QVERIFY(gui::MainWindow::stage_in_words("consolidation", short_demo()).contains("160 kPa"));

    // Displacement vectors from a chosen snapshot instead of the start of shear.
    QVERIFY(!window.specimen_view().options().displacement_reference);
    auto* from = replay.findChild<QComboBox*>();
    QVERIFY(from);
    QCOMPARE(from->count(), 4); // start of shear + the 3 shear-stage snapshots
    from->setCurrentIndex(2);
    const auto reference = window.specimen_view().options().displacement_reference;
    QVERIFY(reference);
    QCOMPARE(reference->step, result->snapshots[1].step);
    from->setCurrentIndex(0);
    QVERIFY(!window.specimen_view().options().displacement_reference);

    // Saving refuses to overwrite unless asked.
    QVERIFY_EXCEPTION_THROWN(window.save_results(h5, false), ResultsFileError);
    window.save_results(h5, true);
    QCOMPARE(read_results(h5).curve.size(), result->curve.size());

    // What the run warned of is shown when its file is opened: in the log and the status bar.
    RunResult warned = *result;
    warned.info.warnings = "the porosity reached, 0.430, is below the target 0.440\nconsolidation gave up at its step limit";
    const std::filesystem::path warned_h5 = dir.filePath("warned.h5").toStdString();
    write_results(warned_h5, warned, false);
    auto* log = window.findChild<QPlainTextEdit*>();
    QVERIFY(log);
    QVERIFY(!log->toPlainText().contains("warning (from the run)"));
    QVERIFY(window.open_file(warned_h5, true).isEmpty());
    QVERIFY2(log->toPlainText().contains("warning (from the run): the porosity reached, 0.430, is below the target 0.440"),
             qPrintable(log->toPlainText()));
    QVERIFY(log->toPlainText().contains("warning (from the run): consolidation gave up at its step limit"));
    QVERIFY2(window.statusBar()->currentMessage().contains("This run warned 2 times (see Messages): the porosity reached"),
             qPrintable(window.statusBar()->currentMessage()));

    // A file that is not a results file is refused with its reason.
    QVERIFY(!window.open_file(demo.parent_path() / "no_such_file.h5", true).isEmpty());
    window.close();
  }

  void windowContinuesARunFromItsCheckpoint()
  {
    // The run stopped half way (as `shearbox run` leaves it at Ctrl-C or kill -9), then opened in
    // the window: it continues and ends with the same curve as a run that never stopped.
    DirectShearProtocol whole(short_demo());
    const RunResult reference = whole.run();
    DirectShearProtocol half(short_demo());
    half.run(RunLimit{std::nullopt, reference.info.steps / 2});
    QTemporaryDir dir;
    const std::filesystem::path file = dir.filePath("checkpoint.h5").toStdString();
    write_checkpoint(file, half.checkpoint());
    QVERIFY(is_checkpoint_file(file));
    QVERIFY(!is_checkpoint_file(demo));

    gui::MainWindow window;
    window.show();
    QVERIFY(window.open_file(file, true).isEmpty());
    QTRY_COMPARE_WITH_TIMEOUT(window.controller().state(), RunState::Finished, patience(60000));
    const auto result = window.controller().result();
    QCOMPARE(QString::fromStdString(result->info.status), QString("complete"));
    QCOMPARE(result->curve.size(), reference.curve.size());
    for (std::size_t k = 0; k < reference.curve.size(); ++k)
      for (std::size_t c = 0; c < curve_columns().size(); ++c)
        QVERIFY2(curve_column(result->curve[k], c) == curve_column(reference.curve[k], c),
                 qPrintable(QString("%1 at point %2").arg(curve_columns()[c].name).arg(k)));
    QCOMPARE(result->snapshots.size(), reference.snapshots.size());
    for (std::size_t k = 0; k < reference.snapshots.size(); ++k)
    {
      QVERIFY(result->snapshots[k].position == reference.snapshots[k].position);
      QVERIFY(result->snapshots[k].shear_force == reference.snapshots[k].shear_force);
    }
    std::vector<CurvePoint> shown;
    window.controller().append_new_curve_points(shown);
    QCOMPARE(shown.size(), reference.curve.size()); // the curve before the checkpoint too
    window.close();
  }

  void formRefusesInvalidParameter()
  {
    gui::MainWindow window;
    QVERIFY(window.open_file(demo, true).isEmpty());
    gui::ParameterForm& form = window.parameter_form();
    QVERIFY(form.parameters().has_value());
    QVERIFY(form.set_text("material.friction", "-0.3"));
    QVERIFY(form.error_text().contains("material.friction")); // shown as soon as it is typed
    QVERIFY(!form.parameters().has_value());
    QVERIFY2(form.error_text().contains("material.friction") && form.error_text().contains("-0.3"),
             qPrintable(form.error_text()));
    QVERIFY(!window.start_run());
    QCOMPARE(window.controller().state(), RunState::Idle);
    QVERIFY(form.set_text("material.friction", "abc"));
    QVERIFY(!form.parameters().has_value());
    QVERIFY(form.error_text().contains("not a number"));
    // Cross-parameter rules are checked before a run too.
    QVERIFY(form.set_text("material.friction", "0.3"));
    QVERIFY(form.set_text("test.shear_displacement", "50")); // mm: more than half the box
    QVERIFY(!form.parameters().has_value());
    QVERIFY2(form.error_text().contains("test.shear_displacement"), qPrintable(form.error_text()));
    QVERIFY(form.set_text("test.shear_displacement", "4"));
    QVERIFY(form.parameters().has_value());
    QVERIFY(form.error_text().isEmpty());
  }

  void formShowsAndTakesTheUnitsPeopleThinkIn()
  {
    gui::MainWindow window;
    QVERIFY(window.open_file(demo, true).isEmpty());
    gui::ParameterForm& form = window.parameter_form();
    // Shown in kPa and mm, files in Pa and m.
    auto* stress = qobject_cast<QLineEdit*>(form.editor("test.normal_stress"));
    QVERIFY(stress);
    QCOMPARE(stress->text(), QString("160"));
    QVERIFY2(stress->toolTip().contains("160000 Pa"), qPrintable(stress->toolTip()));
    QVERIFY(form.set_text("test.normal_stress", "80"));
    QCOMPARE(form.parameters()->real("test.normal_stress"), 80e3);
    // Another unit typed with the number is converted; one of another dimension is refused.
    QVERIFY(form.set_text("test.normal_stress", "0.04 MPa"));
    QCOMPARE(form.parameters()->real("test.normal_stress"), 40e3);
    QVERIFY(form.set_text("test.normal_stress", "160 mm"));
    QVERIFY(!form.parameters().has_value());
    QVERIFY2(form.error_text().contains("kPa") && form.error_text().contains("not a unit"),
             qPrintable(form.error_text()));
    QVERIFY(form.set_text("test.normal_stress", "160"));
    QVERIFY(form.set_text("specimen.diameter_min", "1.2"));
    QVERIFY(form.set_text("material.emod", "2"));
    QVERIFY(form.set_text("test.shear_velocity", "10"));
    const std::optional<Parameters> p = form.parameters();
    QVERIFY2(p.has_value(), qPrintable(form.error_text()));
    QCOMPARE(p->real("specimen.diameter_min"), 1.2e-3);
    QCOMPARE(p->real("material.emod"), 2e9);
    QCOMPARE(p->real("test.shear_velocity"), 0.01);
    // shearbox-gui --set takes SI bare numbers, as shearbox run does.
    QVERIFY(form.set_from_command_line("test.normal_stress", "40000").isEmpty());
    QCOMPARE(stress->text(), QString("40"));
    QVERIFY(form.set_from_command_line("test.normal_stress", "80 kPa").isEmpty());
    QCOMPARE(form.parameters()->real("test.normal_stress"), 80e3);
    QVERIFY(form.set_from_command_line("test.shear_displacement", "0.5").isEmpty()); // 0.5 m
    QCOMPARE(qobject_cast<QLineEdit*>(form.editor("test.shear_displacement"))->text(), QString("500"));
    QVERIFY(!form.parameters().has_value()); // more than half the box
    QVERIFY(!form.set_from_command_line("no.such_key", "1").isEmpty());
  }

  void windowShowsLiveRun()
  {
    gui::MainWindow window;
    window.resize(1600, 1000);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.open_file(demo, true).isEmpty());
    QVERIFY(window.start_run());
    // Into the shear stage, so that curves have been drawn.
    QTRY_VERIFY_WITH_TIMEOUT(window.controller().progress() && window.controller().progress()->stage == "shear" &&
                               window.controller().progress()->shear_displacement > 0.001, patience(60000));
    QTest::qWait(800); // a few frames and one curve redraw more
    QVERIFY(window.specimen_view().frames_rendered() > 3);
    QVERIFY(window.live_curve_points() > 10);

    const QImage view = window.specimen_view().vtk_widget()->grabFramebuffer();
    const QImage plots = window.curve_view().vtk_widget()->grabFramebuffer();
    const QImage whole = window.grab_window_image();
    QVERIFY(view.save(screenshot_path("live_view.png")));
    QVERIFY(plots.save(screenshot_path("live_plots.png")));
    QVERIFY(whole.save(screenshot_path("live_window.png")));

    const PixelStats v = stats(view), p = stats(plots);
    qInfo("3D view %dx%d: %.1f %% coloured, %d colours; plots: %d blue line pixels", view.width(), view.height(),
          100 * v.non_background, v.colours, p.bluish);
    QVERIFY2(v.non_background > 0.05, "the 3D view shows (almost) no particles");
    QVERIFY2(v.colours > 100, "the 3D view has too few colours for shaded, coloured spheres");
    QVERIFY2(p.bluish > 300, "no curve line in the plots");
    QVERIFY(stats(whole).non_background > 0.02);

    // Clicking the middle of the specimen picks a particle.
    window.specimen_view().pick(window.specimen_view().vtk_widget()->rect().center() - QPoint(0, 80));
    QVERIFY2(window.specimen_view().picked_text().startsWith("Particle"), qPrintable(window.specimen_view().picked_text()));

    // Force chains on: the same view gets the chain colours on top.
    scene::SceneOptions o = window.specimen_view().options();
    o.force_chains = true;
    o.particles = false; // the chains run inside the spheres
    window.specimen_view().set_options(o);
    window.specimen_view().render_now();
    QVERIFY(window.specimen_view().scene().force_chains().drawn() > 0);
    QVERIFY(window.specimen_view().vtk_widget()->grabFramebuffer().save(screenshot_path("live_view_chains.png")));

    window.controller().stop();
    QTRY_COMPARE_WITH_TIMEOUT(window.controller().state(), RunState::Finished, patience(10000));
    QTRY_VERIFY_WITH_TIMEOUT(window.replay_panel().result(), patience(5000)); // the finished run can be replayed at once
  }

  void draggingTheViewDrawsChainsAsLinesAndCylindersWhenItStops()
  {
    gui::SpecimenView view;
    view.vtk_widget()->setFixedSize(800, 500);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.set_snapshot(std::make_shared<const Snapshot>(gui::synthetic_snapshot({.particles = 6000, .contacts = 15000})));
    scene::SceneOptions o = view.options();
    QVERIFY2(o.chains_as_lines, "chains are lines by default (every chain at >= 10 fps)");
    o.force_chains = true;
    o.chains_as_lines = false; // cylinders: the light scene must draw lines instead
    view.set_options(o);
    view.render_now();
    const auto& chains = view.scene().force_chains();
    const vtkIdType all_particles = view.scene().particles().drawn(), all_chains = chains.drawn();
    QCOMPARE(all_particles, vtkIdType(6000));
    QCOMPARE(all_chains, vtkIdType(15000));
    QVERIFY(chains.actor()->GetVisibility());

    QWidget* gl = view.vtk_widget();
    const QPoint centre = gl->rect().center();
    QTest::mousePress(gl, Qt::LeftButton, Qt::NoModifier, centre);
    QVERIFY(view.dragging());
    // Every particle and every chain still, the chains as lines.
    QCOMPARE(view.scene().particles().drawn(), all_particles);
    QCOMPARE(chains.drawn(), all_chains);
    QVERIFY(!chains.actor()->GetVisibility());
    QVERIFY(chains.line_actors()[0]->GetVisibility());
    QMouseEvent move(QEvent::MouseMove, centre + QPoint(60, 20), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(gl, &move);
    QVERIFY(view.dragging());

    QTest::mouseRelease(gl, Qt::LeftButton, Qt::NoModifier, centre + QPoint(60, 20));
    QVERIFY(!view.dragging());
    QTRY_VERIFY_WITH_TIMEOUT(chains.actor()->GetVisibility(), 2000); // cylinders again at the next frame tick
    QVERIFY(!chains.line_actors()[0]->GetVisibility());
    QCOMPARE(chains.drawn(), all_chains);
  }

  void lessonRunsItsCasesOneAfterAnotherAndShowsEach()
  {
    // The shipped lessons: listed, with their text, and every case a valid configuration.
    qunsetenv("SHEARBOX_LESSONS_DIR");
    {
      gui::LessonPanel shipped;
      QVERIFY(shipped.lesson_count() >= 3);
      for (int k = 0; k < shipped.lesson_count(); ++k)
      {
        shipped.select(k);
        QVERIFY2(shipped.text().contains("What to look for"), qPrintable(shipped.title()));
        const auto runs = shipped.runs();
        QVERIFY(runs.size() >= 2 && runs.size() <= 3);
      }
    }
    // A short lesson of two runs, as a teacher would write one.
    QTemporaryDir dir;
    QFile toml(dir.filePath("short.toml")), text(dir.filePath("short.md"));
    QVERIFY(toml.open(QIODevice::WriteOnly) && text.open(QIODevice::WriteOnly));
    toml.write(QString("[study]\ndescription = \"Smooth and rough\"\nbase = \"%1\"\n"
                       "[set]\ntest.shear_displacement = 0.0005\ntest.snapshot_displacements = [0.0, 0.0005]\n"
                       "[[case]]\nname = \"smooth\"\nmaterial.friction = 0.1\n[[case]]\nname = \"rough\"\nmaterial.friction = 0.6\n")
                 .arg(QString::fromStdString(demo.string()))
                 .toUtf8());
    text.write("# Smooth and rough\n\n**What to look for**: the rough grains are stronger.\n");
    toml.close();
    text.close();
    qputenv("SHEARBOX_LESSONS_DIR", dir.path().toUtf8());
    gui::MainWindow window;
    window.resize(1600, 1000);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QCOMPARE(window.lesson_panel().lesson_count(), 1);
    QCOMPARE(window.lesson_panel().title(), QString("Smooth and rough"));
    QVERIFY(window.lesson_panel().text().contains("rough grains are stronger"));
    QVERIFY(window.start_lesson());
    QVERIFY(!window.start_lesson()); // one lesson at a time
    QTRY_VERIFY_WITH_TIMEOUT(window.lesson_panel().finished_count() == 2 && window.controller().state() == RunState::Finished,
                             patience(90000));
    QCOMPARE(window.curve_view().kept_runs(), std::size_t(1)); // the first run's curves under the second's
    const auto smooth = window.lesson_panel().finished(0), rough = window.lesson_panel().finished(1);
    QCOMPARE(smooth->parameters.real("material.friction"), 0.1);
    QCOMPARE(rough->parameters.real("material.friction"), 0.6);
    QVERIFY(window.show_lesson_run(0));
    QCOMPARE(window.specimen_view().snapshot()->step, smooth->snapshots.back().step);
    QVERIFY(window.show_lesson_run(1));
    QCOMPARE(window.specimen_view().snapshot()->step, rough->snapshots.back().step);
    window.specimen_view().render_now();
    window.curve_view().render_now();
    QVERIFY(window.grab_window_image().save(screenshot_path("lesson_window.png")));
    qunsetenv("SHEARBOX_LESSONS_DIR");
  }

  void windowShowsAGapDiagnosis()
  {
    // A diagnosis as shearbox gap writes it (its own writer), with a figure beside it.
    GapDiagnosis g;
    g.lab.source = "lab";
    g.stresses = {40e3, 80e3};
    g.held_out = {false, true};
    g.seeds = 3;
    g.features = {{40e3, "peak_stress_ratio", 0.9, 1.06, 0.03, true, true}, {40e3, "dilation_rate", 0.30, 0.33, 0.04, true, false},
                  {80e3, "peak_stress_ratio", 0.8, 1.02, 0.03, false, true}};
    RankedEffect cohesion, recal;
    cohesion.fit = {"cohesion", {"cohesion"}, {"material.surface_tension"}, {12.5}, {2.0}, 3.0, 2.0, 1.0, 5.0, 4};
    cohesion.delta_bic = -9.0;
    cohesion.explained_fraction = 0.8;
    recal.fit = {"recalibration", {"recalibration"}, {"material.friction", "material.rolling_friction"}, {0.2, 0.3}, {0.01, 0.02}, 12.0, 8.0, 4.0, 14.0, 4};
    g.effects = {cohesion, recal};
    g.verdict = "cohesion";
    g.verdict_text = "The gap is attributed to cohesion.";
    g.gap_before = 4.0;
    g.gap_after = 1.2;
    g.reran = true;
    QTemporaryDir dir;
    const std::filesystem::path json = dir.filePath("gap.json").toStdString();
    std::ofstream(json) << gap_json(g);
    QImage picture(600, 220, QImage::Format_RGB32);
    picture.fill(Qt::white);
    QVERIFY(picture.save(dir.filePath("gap_40kPa.png")));

    gui::MainWindow window;
    window.resize(1500, 950);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QString error = window.open_file(json, true);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    gui::GapPanel& panel = window.gap_panel();
    QVERIFY(panel.isVisible());
    QVERIFY(panel.verdict().contains("cohesion"));
    QCOMPARE(panel.effect_count(), 2);
    QCOMPARE(panel.significant_count(), 2);
    QCOMPARE(panel.figure_count(), 1);
    QVERIFY(window.grab_window_image().save(screenshot_path("gap_window.png")));

    // Not a diagnosis: said, and the panel keeps what it showed.
    const std::filesystem::path other = dir.filePath("other.json").toStdString();
    std::ofstream(other) << "{\"claims\": []}";
    QVERIFY(window.open_file(other, true).contains("not a gap diagnosis"));
    std::ofstream(dir.filePath("broken.json").toStdString()) << "{ not json";
    QVERIFY(window.open_file(dir.filePath("broken.json").toStdString(), true).contains("not JSON"));
    QCOMPARE(panel.effect_count(), 2);
  }

  void executableRefusesADamagedFileWithoutTheLibrarysNoiseAtExit()
  {
    // One bit of an object header's checksum flipped: HDF5 1.10 refuses the file, then loops
    // closing itself at exit ("infinite loop closing library" and a screenful of letters).
    QTemporaryDir dir;
    const std::string damaged = dir.filePath("damaged.h5").toStdString();
    std::filesystem::copy_file(std::filesystem::path(SHEARBOX_SOURCE_DIR) / "tests/data/demo_results.h5", damaged);
    {
      std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(122);
      const char byte = static_cast<char>(f.get());
      f.seekp(122);
      f.put(static_cast<char>(byte ^ 0x04));
    }
    QProcess app;
    app.setProcessChannelMode(QProcess::MergedChannels);
    app.start(SHEARBOX_GUI_BINARY, {QString::fromStdString(damaged), "--quit-after", "2"});
    QVERIFY(app.waitForFinished(patience(30000)));
    const QString out = QString::fromLocal8Bit(app.readAll());
    QCOMPARE(app.exitCode(), 1);
    QVERIFY2(out.contains("damaged.h5") && out.contains("checksum"), qPrintable(out));
    QVERIFY2(!out.contains("infinite loop") && !out.contains("HDF5-DIAG"), qPrintable(out));
  }

  void executableRunsDemoAndTakesScreenshot()
  {
    const QString png = screenshot_path("app_window.png");
    QFile::remove(png);
    QProcess app;
    app.setProcessChannelMode(QProcess::MergedChannels);
    app.start(SHEARBOX_GUI_BINARY, {QString::fromStdString(demo.string()), "--run", "--quit-after", "8", "--screenshot", png});
    QVERIFY(app.waitForFinished(patience(60000)));
    QVERIFY2(app.exitCode() == 0, app.readAll().constData());
    QImage image(png);
    QVERIFY(!image.isNull());
    const PixelStats s = stats(image);
    qInfo("app window %dx%d: %.1f %% coloured, %d colours, %d blue pixels", image.width(), image.height(),
          100 * s.non_background, s.colours, s.bluish);
    QVERIFY(s.non_background > 0.05);
    QVERIFY(s.colours > 100);
    QVERIFY(s.bluish > 300);
  }
};

int main(int argc, char** argv)
{
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  GuiTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_gui.moc"

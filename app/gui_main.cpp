// shearbox-gui [CONFIG.toml | RESULTS.h5] [--run]: the desktop app. Also a few options that make
// the real window scriptable for tests and measurements (--screenshot, --quit-after,
// --exit-when-finished, --bench-frames).
#include "gui/main_window.hpp"
#include "gui/parameter_form.hpp"
#include "gui/simulation_controller.hpp"
#include "gui/specimen_view.hpp"
#include "gui/synthetic_snapshot.hpp"

#include "io/hdf5_errors.hpp"
#include "io/results_file.hpp"

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCamera.h>
#include <vtkRenderWindow.h>

#include <clocale>
#include <cstdio>
#include <cstdlib>

namespace
{
using namespace shearbox;

/// Renders `frames` frames of a synthetic specimen at `size` and prints frames per second, for
/// spheres alone and with every force chain, and the light scene drawn while the view is dragged,
/// turning the camera a little each frame; and the cost of rebuilding the scene from a new
/// snapshot (what a live update costs).
int bench(int frames, QSize size)
{
  gui::SpecimenView view;
  view.vtk_widget()->setFixedSize(size);
  view.show();
  const Snapshot snapshot = gui::synthetic_snapshot();
  std::printf("synthetic snapshot: %zu particles, %zu contacts, view %dx%d\n", snapshot.position.size(),
              snapshot.contact_pair.size(), size.width(), size.height());
  auto shared = std::make_shared<const Snapshot>(snapshot);
  struct Layers
  {
    bool particles, chains, lines;
    const char* name;
    bool light = false;
  };
  for (const Layers layers :
       {Layers{false, false, false, "box and labels only"}, Layers{true, false, false, "spheres only"},
        Layers{true, true, false, "spheres + all chains (sticks)"},
        Layers{true, true, true, "spheres + all chains (lines)"}, Layers{false, true, false, "all chains only (sticks)"},
        Layers{false, true, true, "all chains only (lines)"},
        Layers{true, true, false, "dragging (chains as lines)", true}})
    for (const bool rebuild : {false, true})
    {
      scene::SceneOptions o = view.options();
      o.particles = layers.particles;
      o.force_chains = layers.chains;
      o.chains_as_lines = layers.lines;
      o.light = layers.light;
      o.force_threshold = 0.0;
      view.set_options(o);
      view.set_snapshot(shared);
      view.render_now();
      view.scene().reset_camera(scene::ViewDirection::Iso);
      for (int i = 0; i < 2; ++i) // warm up: shader compilation, first upload
      {
        view.render_now();
        QApplication::processEvents();
      }
      QElapsedTimer timer;
      timer.start();
      for (int i = 0; i < frames; ++i)
      {
        view.scene().renderer()->GetActiveCamera()->Azimuth(2.0);
        if (rebuild)
          view.set_snapshot(shared); // show() runs again: new snapshot data every frame
        view.render_now();
        view.vtk_widget()->renderWindow()->WaitForCompletion();
        QApplication::processEvents();
      }
      const double seconds = double(timer.nsecsElapsed()) * 1e-9;
      std::printf("%-32s %-24s %6.1f fps (%.1f ms/frame, %d frames)\n",
                  layers.name,
                  rebuild ? "new snapshot each frame" : "camera turn only", frames / seconds,
                  1e3 * seconds / frames, frames);
    }
  return 0;
}

int run_app(int argc, char** argv)
{
  // Without a display Qt aborts with a message about platform plugins; say what to do instead.
  const auto unset = [](const char* name) { return !std::getenv(name) || !*std::getenv(name); };
  if (unset("DISPLAY") && unset("WAYLAND_DISPLAY") && unset("QT_QPA_PLATFORM"))
  {
    std::fprintf(stderr, "error: shearbox-gui needs a display (DISPLAY or WAYLAND_DISPLAY is not set). "
                         "Run it on a desktop or under xvfb-run; for pictures with no display at all use "
                         "`shearbox figure RESULTS.h5 --kind ...`\n");
    return 1;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  // Qt adopts the user's locale; numbers in files, labels and parsing stay "2.5", not "2,5".
  std::setlocale(LC_NUMERIC, "C");
  QApplication::setApplicationName("shearbox-gui");
  QCommandLineParser parser;
  parser.setApplicationDescription("shearbox desktop app: live direct shear test and replay");
  parser.addHelpOption();
  parser.addPositionalArgument("file", "CONFIG.toml to load into the form, RESULTS.h5 to replay, or a checkpoint.h5 to continue");
  const QCommandLineOption run({"r", "run"}, "Start the loaded config at once");
  const QCommandLineOption threads({"j", "threads"}, "Worker threads (solver.threads; 0 = all cores)", "N");
  const QCommandLineOption screenshot("screenshot", "Save a PNG of the whole window to FILE before quitting", "FILE");
  const QCommandLineOption quit_after("quit-after", "Quit after SECONDS (with --screenshot: take it then)", "SECONDS");
  const QCommandLineOption exit_when_finished("exit-when-finished", "Quit when the run ends and print its speed");
  const QCommandLineOption bench_frames("bench-frames", "Render N frames of a synthetic 20 000-particle specimen, print fps", "N");
  const QCommandLineOption set({"s", "set"}, "Set a parameter of the loaded config (repeatable)", "KEY=VALUE");
  const QCommandLineOption bench_size("bench-size", "View size for --bench-frames (default 1280x720)", "WxH");
  for (const auto& o : {run, threads, set, screenshot, quit_after, exit_when_finished, bench_frames, bench_size})
    parser.addOption(o);
  parser.process(app);

  if (parser.isSet(bench_frames))
  {
    QSize size(1280, 720);
    if (parser.isSet(bench_size))
    {
      const QStringList wh = parser.value(bench_size).split('x');
      if (wh.size() == 2)
        size = QSize(wh[0].toInt(), wh[1].toInt());
    }
    return bench(std::max(1, parser.value(bench_frames).toInt()), size);
  }

  gui::MainWindow window;
  window.show();
  const QStringList files = parser.positionalArguments();
  if (!files.isEmpty())
    if (const QString error = window.open_file(files.first().toStdString(), parser.isSet(quit_after));
        !error.isEmpty() && parser.isSet(quit_after)) // scripted: no dialog to read it in
    {
      std::fprintf(stderr, "error: %s\n", qPrintable(error));
      return 1;
    }
  if (parser.isSet(threads))
    window.parameter_form().set_text("solver.threads", parser.value(threads));
  for (const QString& assignment : parser.values(set))
  {
    // As for `shearbox run`: a bare number is SI, a number may carry its unit.
    const int equals = assignment.indexOf('=');
    const QString problem =
      equals <= 0 ? QString("expected KEY=VALUE with a key from `shearbox params`")
                  : window.parameter_form().set_from_command_line(assignment.left(equals).trimmed().toStdString(),
                                                                  assignment.mid(equals + 1).trimmed());
    if (!problem.isEmpty())
    {
      std::fprintf(stderr, "error: --set %s: %s\n", qPrintable(assignment), qPrintable(problem));
      return 1;
    }
  }
  if (parser.isSet(run) && !window.start_run())
  {
    std::fprintf(stderr, "error: %s\n", qPrintable(window.parameter_form().error_text()));
    if (parser.isSet(quit_after) || parser.isSet(exit_when_finished))
      return 1;
  }

  int status = 0;
  auto finish = [&]
  {
    if (parser.isSet(screenshot))
    {
      const QString file = parser.value(screenshot);
      if (!window.grab_window_image().save(file))
      {
        std::fprintf(stderr, "error: cannot write %s\n", qPrintable(file));
        status = 3;
      }
      else
        std::printf("screenshot: %s\n", qPrintable(file));
    }
    window.close();
    QApplication::quit();
  };
  if (parser.isSet(quit_after))
    QTimer::singleShot(int(parser.value(quit_after).toDouble() * 1000.0), &window, finish);
  if (parser.isSet(exit_when_finished))
    QObject::connect(&window.controller(), &gui::SimulationController::stateChanged, &window,
                     [&](gui::RunState s)
                     {
                       if (s == gui::RunState::Failed)
                       {
                         std::fprintf(stderr, "error: %s\n", window.controller().error().c_str());
                         status = 2;
                       }
                       else if (s == gui::RunState::Finished)
                       {
                         const RunInfo& info = window.controller().result()->info;
                         std::printf("%s: %lld steps in %.2f s = %.0f steps/s, %d frames drawn\n", info.status.c_str(),
                                     static_cast<long long>(info.steps), info.wall_seconds,
                                     double(info.steps) / info.wall_seconds, window.specimen_view().frames_rendered());
                       }
                       else
                         return;
                       // Let the last snapshot and curve be drawn before a screenshot.
                       QTimer::singleShot(500, &window, finish);
                     });
  const int code = QApplication::exec();
  return status ? status : code;
}
} // namespace

int main(int argc, char** argv)
{
  const int code = run_app(argc, argv); // the window and the application are gone by now
  // After a file with a damaged checksum HDF5 1.10 cannot close itself: at exit it loops and
  // prints a screenful. Everything is written and closed, so end without its closing, as the
  // command line does.
  if (hdf5::library_may_not_close())
  {
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}

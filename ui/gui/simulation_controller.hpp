#pragma once
// Runs one DirectShearProtocol on a worker thread and hands what it produces to the GUI thread through
// a mailbox: the newest live snapshot (immutable, shared), the recorded curve points, the latest
// progress and the messages. The GUI never touches the engine; the worker never touches Qt widgets.
// Pause and single step block the worker inside an observer callback on a condition variable;
// stop is cooperative through RunObserver::stop_requested().
#include "io/parameters.hpp"
#include "io/results_file.hpp"
#include "measure/curve_point.hpp"
#include "measure/snapshot.hpp"
#include "protocol/run_checkpoint.hpp"
#include "protocol/run_observer.hpp"

#include <QObject>

#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace shearbox::gui
{
enum class RunState
{
  Idle,     ///< nothing started, or reset
  Running,
  Paused,   ///< the worker waits inside an observer callback
  Finished, ///< the run ended (complete or interrupted); result() holds it
  Failed    ///< the run threw; error() says why
};

const char* run_state_name(RunState state);

class SimulationController : public QObject
{
  Q_OBJECT

public:
  explicit SimulationController(QObject* parent = nullptr);
  ~SimulationController() override; ///< stops and joins the worker

  /// Starts a run (stopping and discarding any previous one). Throws ConfigError if the
  /// parameters are invalid (the test's constructor runs on the worker, so errors there arrive
  /// as Failed with error()).
  void start(const Parameters& parameters);
  /// Continues the run a checkpoint holds (written by `shearbox run`), the same way.
  void start_from_checkpoint(RunCheckpoint checkpoint);
  void pause();
  void resume();
  /// From Paused: advance to the next observer poll (a few hundred steps), then pause again.
  void step();
  /// Ends the run early; the result so far arrives as Finished ("interrupted") once the worker
  /// reaches its next poll (stop() does not wait for it).
  void stop();
  /// Stops any run and forgets everything: back to Idle.
  void reset();

  [[nodiscard]] RunState state() const;
  /// The newest live snapshot if it arrived after the last call, else nullptr. Taking it tells the
  /// worker that the GUI is ready for the next one.
  std::shared_ptr<const Snapshot> take_snapshot();
  /// The newest snapshot seen (taken or not), e.g. to redraw after an option change.
  [[nodiscard]] std::shared_ptr<const Snapshot> latest_snapshot() const;
  /// Appends the curve points recorded since `into.size()` (the caller keeps the whole curve).
  void append_new_curve_points(std::vector<CurvePoint>& into) const;
  [[nodiscard]] std::optional<Progress> progress() const;
  /// Messages since the last call.
  std::vector<std::string> take_messages();
  /// The finished run (complete or interrupted); empty until Finished.
  [[nodiscard]] std::shared_ptr<const RunResult> result() const;
  [[nodiscard]] std::string error() const;
  [[nodiscard]] const Parameters& parameters() const { return parameters_; }
  /// Least time between two live snapshots (the GUI cannot show more anyway).
  void set_snapshot_interval(std::chrono::milliseconds interval);

signals:
  /// Emitted on the GUI thread whenever state() changes.
  void stateChanged(shearbox::gui::RunState state);

private:
  class Observer;
  friend class Observer;
  void launch(const Parameters& parameters, std::shared_ptr<RunCheckpoint> from);
  void work(Parameters parameters, std::shared_ptr<RunCheckpoint> from);
  void set_state_locked(RunState state); ///< mutex_ held, any thread; the signal is queued
  void join();

  Parameters parameters_;
  std::thread worker_;
  std::unique_ptr<Observer> observer_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  RunState state_ = RunState::Idle;
  std::uint64_t run_ = 0; ///< counts start()/reset(), to drop state events about an older run
  bool stop_ = false;
  bool pause_ = false;
  bool pause_at_next_poll_ = false;
  std::shared_ptr<const Snapshot> newest_;
  bool newest_taken_ = true;
  std::chrono::steady_clock::time_point last_snapshot_{};
  std::chrono::milliseconds snapshot_interval_{100};
  std::vector<CurvePoint> curve_;
  std::optional<Progress> progress_;
  std::vector<std::string> messages_;
  std::shared_ptr<const RunResult> result_;
  std::string error_;
};
} // namespace shearbox::gui

Q_DECLARE_METATYPE(shearbox::gui::RunState)

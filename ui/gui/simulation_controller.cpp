#include "gui/simulation_controller.hpp"

#include "parallel/core_share.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"

#include <QMetaObject>

namespace shearbox::gui
{
const char* run_state_name(RunState state)
{
  switch (state)
  {
    case RunState::Idle: return "idle";
    case RunState::Running: return "running";
    case RunState::Paused: return "paused";
    case RunState::Finished: return "finished";
    case RunState::Failed: return "failed";
  }
  return "?";
}

/// The test's view of the controller. Called on the worker thread only; every access to shared
/// data goes through the controller's mutex and is a short copy.
class SimulationController::Observer : public RunObserver
{
public:
  explicit Observer(SimulationController& controller) : c_(controller) {}

  void on_message(const std::string& text) override
  {
    const std::lock_guard lock(c_.mutex_);
    c_.messages_.push_back(text);
  }
  void on_progress(const Progress& progress) override
  {
    const std::lock_guard lock(c_.mutex_);
    c_.progress_ = progress;
  }
  void on_curve_point(const CurvePoint& point) override
  {
    const std::lock_guard lock(c_.mutex_);
    c_.curve_.push_back(point);
  }
  void on_snapshot(std::shared_ptr<const Snapshot> snapshot) override
  {
    const std::lock_guard lock(c_.mutex_);
    c_.newest_ = std::move(snapshot);
    c_.newest_taken_ = false;
    c_.last_snapshot_ = std::chrono::steady_clock::now();
  }
  bool wants_snapshot() override
  {
    const std::lock_guard lock(c_.mutex_);
    // The test asks this first and stop_requested() right after: decide here whether this poll
    // pauses, so that a pause requested in between waits for the next poll instead of pausing
    // without the snapshot of the state it stops at.
    if (c_.pause_at_next_poll_)
    {
      c_.pause_at_next_poll_ = false;
      c_.pause_ = true;
    }
    pause_this_poll_ = c_.pause_;
    if (c_.pause_ || c_.stop_)
      return true;
    // Otherwise only when the GUI took the last one and a while has passed (a snapshot of
    // 20 000 particles costs a few ms to fill).
    return c_.newest_taken_ &&
           std::chrono::steady_clock::now() - c_.last_snapshot_ >= c_.snapshot_interval_;
  }
  bool stop_requested() override
  {
    std::unique_lock lock(c_.mutex_);
    if (pause_this_poll_ && c_.pause_ && !c_.stop_)
    {
      c_.set_state_locked(RunState::Paused);
      c_.wake_.wait(lock, [this] { return !c_.pause_ || c_.stop_; });
      if (!c_.stop_)
        c_.set_state_locked(RunState::Running);
    }
    return c_.stop_;
  }

private:
  SimulationController& c_;
  bool pause_this_poll_ = false; ///< worker thread only
};

SimulationController::SimulationController(QObject* parent) : QObject(parent)
{
  qRegisterMetaType<RunState>("shearbox::gui::RunState");
}

SimulationController::~SimulationController()
{
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  join();
}

void SimulationController::join()
{
  if (worker_.joinable())
    worker_.join();
}

void SimulationController::start(const Parameters& parameters)
{
  parameters.validate(); // throws ConfigError before anything changes
  launch(parameters, nullptr);
}

void SimulationController::start_from_checkpoint(RunCheckpoint checkpoint)
{
  checkpoint.parameters.validate();
  const Parameters parameters = checkpoint.parameters;
  launch(parameters, std::make_shared<RunCheckpoint>(std::move(checkpoint)));
}

void SimulationController::launch(const Parameters& parameters, std::shared_ptr<RunCheckpoint> from)
{
  reset();
  parameters_ = parameters;
  // "All cores" leaves one to the window: llvmpipe draws on the CPU, and on 2 cores a solver
  // thread competing with it slowed the run by ~15 % where one thread fewer cost ~6 %.
  if (parameters_.integer("solver.threads") == 0)
    parameters_.set("solver.threads", std::int64_t(std::max(1u, automatic_thread_count() - 1)));
  observer_ = std::make_unique<Observer>(*this);
  {
    const std::lock_guard lock(mutex_);
    if (from)
    {
      // The thread count changes no result; the curve so far is the run's own.
      from->parameters.set("solver.threads", parameters_.value("solver.threads"));
      curve_ = from->result.curve;
    }
    set_state_locked(RunState::Running);
  }
  worker_ = std::thread([this, copy = parameters_, from] { work(copy, from); });
}

void SimulationController::work(Parameters parameters, std::shared_ptr<RunCheckpoint> from)
{
  try
  {
    const auto test = from ? std::make_unique<DirectShearProtocol>(std::move(*from), observer_.get())
                           : std::make_unique<DirectShearProtocol>(parameters, observer_.get());
    auto result = std::make_shared<const RunResult>(test->run());
    const std::lock_guard lock(mutex_);
    result_ = std::move(result);
    set_state_locked(RunState::Finished);
  }
  catch (const std::exception& e) // ConfigError, SimulationError, bad_alloc: all end the run
  {
    const std::lock_guard lock(mutex_);
    error_ = e.what();
    set_state_locked(RunState::Failed);
  }
}

void SimulationController::set_state_locked(RunState state)
{
  if (state_ == state)
    return;
  state_ = state;
  // Queued to the GUI thread, one event per change, in order; dropped if the controller is gone
  // by then, or if a later start()/reset() began another run. A worker that has ended is joined
  // there, so that no finished thread lingers.
  QMetaObject::invokeMethod(
    this,
    [this, state, run = run_]
    {
      {
        const std::lock_guard lock(mutex_);
        if (run != run_)
          return;
      }
      if (state == RunState::Finished || state == RunState::Failed)
        join(); // set as the worker's last act, so this returns at once
      emit stateChanged(state);
    },
    Qt::QueuedConnection);
}

void SimulationController::pause()
{
  const std::lock_guard lock(mutex_);
  if (state_ == RunState::Running)
    pause_ = true;
}

void SimulationController::resume()
{
  {
    const std::lock_guard lock(mutex_);
    pause_ = false;
    pause_at_next_poll_ = false;
  }
  wake_.notify_all();
}

void SimulationController::step()
{
  {
    const std::lock_guard lock(mutex_);
    if (state_ != RunState::Paused && state_ != RunState::Running)
      return;
    pause_ = false;
    pause_at_next_poll_ = true;
  }
  wake_.notify_all();
}

void SimulationController::stop()
{
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
}

void SimulationController::reset()
{
  stop();
  join(); // waits for the worker's next poll (a few hundred steps)
  observer_.reset();
  const std::lock_guard lock(mutex_);
  ++run_; // events still queued about the old run are dropped
  stop_ = pause_ = pause_at_next_poll_ = false;
  newest_.reset();
  newest_taken_ = true;
  last_snapshot_ = {};
  curve_.clear();
  progress_.reset();
  messages_.clear();
  result_.reset();
  error_.clear();
  set_state_locked(RunState::Idle);
}

RunState SimulationController::state() const
{
  const std::lock_guard lock(mutex_);
  return state_;
}

std::shared_ptr<const Snapshot> SimulationController::take_snapshot()
{
  const std::lock_guard lock(mutex_);
  if (newest_taken_)
    return nullptr;
  newest_taken_ = true;
  return newest_;
}

std::shared_ptr<const Snapshot> SimulationController::latest_snapshot() const
{
  const std::lock_guard lock(mutex_);
  return newest_;
}

void SimulationController::append_new_curve_points(std::vector<CurvePoint>& into) const
{
  const std::lock_guard lock(mutex_);
  if (into.size() < curve_.size())
    into.insert(into.end(), curve_.begin() + std::ptrdiff_t(into.size()), curve_.end());
}

std::optional<Progress> SimulationController::progress() const
{
  const std::lock_guard lock(mutex_);
  return progress_;
}

std::vector<std::string> SimulationController::take_messages()
{
  const std::lock_guard lock(mutex_);
  return std::exchange(messages_, {});
}

std::shared_ptr<const RunResult> SimulationController::result() const
{
  const std::lock_guard lock(mutex_);
  return result_;
}

std::string SimulationController::error() const
{
  const std::lock_guard lock(mutex_);
  return error_;
}

void SimulationController::set_snapshot_interval(std::chrono::milliseconds interval)
{
  const std::lock_guard lock(mutex_);
  snapshot_interval_ = interval;
}
} // namespace shearbox::gui

#pragma once
// The direct shear test of Benmebarek & Movahedi Rad (2023), Section 2.2, as named stages:
//   generation (spheres for the target porosity grown in a loose cloud) -> equilibration (cap
//   presses the cloud to the target stress, then gravity and material friction on, cycle to a
//   small unbalanced-force ratio) -> consolidation (servo holds the target normal stress) ->
//   shear (lower box at constant velocity, servo on, record).
// Each stage runs in chunks (10 steps while the spheres grow, up to 200 after) and keeps its
// counters in ProtocolProgress,
// so a run can stop after any chunk (a stop request, a named stage, a step count) and continue,
// in the same process or from a checkpoint, exactly as if it had never stopped.
#include "engine/simulation.hpp"
#include "io/parameters.hpp"
#include "protocol/protocol_progress.hpp"
#include "protocol/run_checkpoint.hpp"
#include "protocol/run_result.hpp"
#include "protocol/run_observer.hpp"
#include "protocol/shear_box.hpp"
#include "protocol/stress_servo.hpp"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>

namespace shearbox
{
/// Where run() pauses besides the end: after a stage, or once the engine reaches a step count.
struct RunLimit
{
  std::optional<Stage> after_stage;
  std::optional<std::int64_t> at_step; ///< checked between chunks: may stop up to a chunk later
};

class DirectShearProtocol
{
public:
  /// Validates the parameters and builds the box, the specimen's spheres and the engine
  /// (nothing runs yet).
  explicit DirectShearProtocol(const Parameters& parameters, RunObserver* observer = nullptr);
  /// Continues from a checkpoint (same parameters, same state, same progress).
  explicit DirectShearProtocol(RunCheckpoint checkpoint, RunObserver* observer = nullptr);

  /// Runs the stages from where the protocol stands and returns what was recorded. A stop request
  /// or the limit ends it early (info.status "interrupted" or "paused: ..."); a SimulationError
  /// propagates after status is set to failed.
  RunResult run(const RunLimit& limit = {});
  /// Called after every chunk of steps (a few hundred), when the protocol could be saved and
  /// continued; e.g. to write a checkpoint every few minutes.
  void set_chunk_callback(std::function<void(const DirectShearProtocol&)> callback)
  {
    chunk_callback_ = std::move(callback);
  }
  /// The state to continue from, taken between chunks.
  [[nodiscard]] RunCheckpoint checkpoint() const;

  /// Runs one stage to its end (the protocol must stand at that stage).
  void generate();
  void equilibrate();
  void consolidate();
  void shear();
  /// Enters the shear stage without stepping: takes the reference positions and sets the lower
  /// box moving (with a box.gap, sets the upper box rising first; the lower box starts once the
  /// gap is open).
  void begin_shear();
  /// The lower box is moving: the shear stage is entered and its gap, if any, is open.
  [[nodiscard]] bool shearing() const;
  /// Runs `steps` steps, with the cap servo if `servo`; polls the observer and checks the state.
  /// Returns false if a stop was requested.
  bool advance(std::int64_t steps, bool servo);

  [[nodiscard]] Simulation& simulation() { return *simulation_; }
  [[nodiscard]] const Simulation& simulation() const { return *simulation_; }
  [[nodiscard]] const ShearBox& box() const { return box_; }
  [[nodiscard]] const RunResult& result() const { return result_; }
  [[nodiscard]] const ProtocolProgress& progress() const { return progress_; }
  [[nodiscard]] bool stopped() const { return stopped_; }

  /// The current state as a curve point (stresses on the shear plane, strains, porosity ...).
  [[nodiscard]] CurvePoint measure() const;
  /// Cross-section of the shear plane corrected for the displacement: B (L - d).
  [[nodiscard]] double shear_area() const;
  [[nodiscard]] double shear_displacement() const;
  /// sigma_n, eq. (1): cap force over the corrected area.
  [[nodiscard]] double cap_stress() const;
  /// tau, eq. (2): horizontal force on the upper box over the corrected area.
  [[nodiscard]] double shear_stress() const;
  /// m^3, the solid volume of the spheres at full size.
  [[nodiscard]] double solid_volume() const;
  /// 1 - solid volume of the grains in the box / (L B h), h the cap height.
  [[nodiscard]] double porosity() const;

private:
  DirectShearProtocol(const Parameters& parameters, RunObserver* observer, ShearBox box);
  void announce() const;
  /// Tells the observer "warning: <text>" and keeps the text in the run's info (RunInfo::warnings).
  void warn(const std::string& text);
  /// Sets what the engine runs with in the current stage (contact law, gravity, servo limits):
  /// a function of the stage and its progress, so a resumed run sets the same.
  void apply_stage_settings();
  /// One-time set-up on entering the current stage, one chunk of it, and what ends it.
  void enter_stage();
  void run_chunk();
  void leave_stage();
  /// Warns where the recorded shear strayed from the target normal stress by more than 5 %.
  void check_servo_held();
  [[nodiscard]] bool stage_done() const;
  /// A preparation step count at this run's pace (progress_.protocol_pace).
  [[nodiscard]] std::int64_t paced(std::int64_t steps) const;
  /// Equilibration with porosity control: judges the settled packing and, while it is too loose,
  /// lowers the generation friction (false); true once the porosity is reached or cannot be.
  bool porosity_search_done();
  /// Shear: lifts the upper box by one chunk towards box.gap; starts shearing once it is there.
  void open_gap_chunk();
  /// Shear: takes the reference positions and h0 and sets the lower box moving.
  void start_shearing();
  /// Removes the grains that have left the box through the gap, counting them.
  void remove_escaped_grains();
  /// Runs the current stage on until it ends (true), a stop is requested or the limit's step is
  /// reached (false).
  bool run_stage(const RunLimit& limit);
  bool advance_steps(std::int64_t steps, bool servo, bool calm);
  void servo_cap();
  /// One step of the floating upper frame (box.upper_box_mass): sets its walls' velocity.
  void float_upper_box();
  void record();
  void save_snapshot();
  void report(bool force = false);
  void check_health() const;
  bool poll_observer(); ///< true to stop
  void finish_info(const std::string& status);
  /// Wall time of the run so far, over every run() call and the run before a checkpoint.
  [[nodiscard]] double wall_seconds() const;

  Parameters parameters_;
  RunObserver* observer_;
  ShearBox box_;
  std::unique_ptr<Simulation> simulation_;
  StressServo servo_;
  RunResult result_;
  ProtocolProgress progress_;
  bool stopped_ = false;
  bool said_upper_box_landed_ = false; ///< the floating upper frame's landing is news once
  std::function<void(const DirectShearProtocol&)> chunk_callback_;
  double wall_seconds_before_ = 0.0; ///< wall time of the run before it was continued
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_report_;
  std::int64_t last_report_step_ = 0;
  double steps_per_second_ = 0.0;
};
} // namespace shearbox

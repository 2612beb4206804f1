#pragma once
// The direct shear test of Benmebarek & Movahedi Rad (2023), Section 2.2, as named stages:
//   generate (spheres for the target porosity grown in a loose cloud) -> equilibrate (cap presses
//   the cloud to the target stress, then gravity and material friction on, cycle to a small
//   unbalanced-force ratio) -> consolidate (servo holds the target normal stress) -> shear
//   (lower box at constant velocity, servo on, record).
#include "engine/simulation.hpp"
#include "io/parameters.hpp"
#include "io/results_file.hpp"
#include "protocol/run_observer.hpp"
#include "protocol/shear_box.hpp"
#include "protocol/stress_servo.hpp"

#include <chrono>
#include <memory>
#include <optional>

namespace shearbox
{
class DirectShearTest
{
public:
  /// Validates the parameters and builds the box and the engine (nothing runs yet).
  explicit DirectShearTest(const Parameters& parameters, RunObserver* observer = nullptr);

  /// Runs every stage and returns what was recorded. A stop request ends it early with
  /// info.status = "interrupted"; a SimulationError propagates after status is set to failed.
  RunResult run();

  void generate();
  void equilibrate();
  void consolidate();
  void shear();
  /// First part of shear(): takes the reference positions and sets the lower box moving.
  void begin_shear();
  /// Runs `steps` steps, with the cap servo if `servo`; polls the observer and checks the state.
  /// Returns false if a stop was requested.
  bool advance(std::int64_t steps, bool servo);

  [[nodiscard]] Simulation& simulation() { return *simulation_; }
  [[nodiscard]] const ShearBox& box() const { return box_; }
  [[nodiscard]] const RunResult& result() const { return result_; }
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

private:
  enum Stage
  {
    Generation,
    Equilibration,
    Consolidation,
    Shearing
  };
  void servo_cap();
  void record();
  void save_snapshot();
  void report(bool force = false);
  void check_health() const;
  bool poll_observer(); ///< true to stop

  Parameters parameters_;
  RunObserver* observer_;
  ShearBox box_;
  std::unique_ptr<Simulation> simulation_;
  StressServo servo_;
  RunResult result_;
  Stage stage_ = Generation;
  double solid_volume_ = 0.0;
  double lower_box_origin_x_ = 0.0; ///< lower floor x at the start of shear
  double cap_height_at_shear_ = 0.0;
  std::vector<Vec3> shear_reference_;
  std::vector<double> pending_snapshots_;
  bool stopped_ = false;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_report_;
  std::int64_t last_report_step_ = 0;
  std::int64_t last_stage_record_ = 0;
  double steps_per_second_ = 0.0;
};
} // namespace shearbox

#pragma once
// Where a direct shear protocol stands: its stage and the counters its loops keep. Together with
// the engine state and what was recorded, this is all a run needs to continue from a checkpoint.
#include "measure/stage.hpp"
#include "model/vec3.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

namespace shearbox
{
struct ProtocolProgress
{
  Stage stage = Stage::Generation;
  bool stage_entered = false;  ///< the stage's one-time set-up (cap, records, reference) is done
  bool finished = false;       ///< every stage done
  std::int64_t stage_steps = 0; ///< steps taken in the current stage
  std::int64_t last_stage_record = 0; ///< step of the last periodic record before shear
  int pressed_checks = 0;      ///< equilibration: checks in a row with sigma_n near the target
  /// Generation and equilibration: the friction the grains are packed with (specimen.
  /// generation_friction, lowered by the porosity control); negative: not set yet.
  double generation_friction = -1.0;
  int porosity_trials = 0;           ///< generation frictions the porosity control has settled at
  double last_trial_friction = -1.0; ///< the previous one and the porosity it gave (secant)
  double last_trial_porosity = -1.0;
  bool converged = false;      ///< equilibration and consolidation: the stage's goal was reached
  /// The reference step over the time step: the protocol's step counts (growth, holds, step
  /// limits) and the servo's integral steps are multiplied by it and its relaxation per step
  /// divided, so that the test runs at the same physical pace at any step (1 at 0.5 x the
  /// undamped critical step, 2/3 at the default 0.75 of a model without dashpots).
  double protocol_pace = 1.0;
  int in_tolerance = 0;        ///< consolidation: checks in a row with sigma_n within tolerance
  double servo_integral_velocity = 0.0; ///< m/s, the cap servo's integral part
  double gap_opened = 0.0;          ///< m, shear: how far the upper box has been lifted (box.gap)
  std::int64_t escaped_grains = 0;  ///< grains that left the box through the gap, removed
  double escaped_volume = 0.0;      ///< m^3, their solid volume
  double lower_box_origin_x = 0.0;  ///< m, shear: lower floor x at the start of shear
  /// Shear, box.upper_box_mass > 0: the floating upper frame's height above the lower frame and
  /// its vertical velocity.
  double upper_box_lift = 0.0;      ///< m
  double upper_box_velocity = 0.0;  ///< m/s
  double cap_height_at_shear = 0.0; ///< m, shear: h0
  double next_record = 0.0;         ///< m, shear: displacement of the next recorded point
  std::vector<double> pending_snapshots; ///< m, shear: snapshot displacements still to come
  /// Per sphere id: the full radius the generation grows it to (m).
  std::vector<double> full_radius_by_id;
  /// Per sphere id: its position at the start of shear (displacements are measured from it).
  std::vector<Vec3> shear_reference_by_id;

  /// Members a checkpoint of an earlier version lacks: they read as their defaults.
  static bool added_later(const char* name)
  {
    const std::string_view n = name;
    return n == "generation_friction" || n == "porosity_trials" || n == "last_trial_friction" ||
           n == "last_trial_porosity" || n == "upper_box_lift" || n == "upper_box_velocity" ||
           n == "protocol_pace";
  }

  /// Calls f(name, member) for every member, so that saving and loading cannot forget one.
  template <class F>
  void for_each_field(F&& f)
  {
    f("stage", stage);
    f("stage_entered", stage_entered);
    f("finished", finished);
    f("stage_steps", stage_steps);
    f("last_stage_record", last_stage_record);
    f("pressed_checks", pressed_checks);
    f("generation_friction", generation_friction);
    f("porosity_trials", porosity_trials);
    f("last_trial_friction", last_trial_friction);
    f("last_trial_porosity", last_trial_porosity);
    f("converged", converged);
    f("protocol_pace", protocol_pace);
    f("in_tolerance", in_tolerance);
    f("servo_integral_velocity", servo_integral_velocity);
    f("gap_opened", gap_opened);
    f("escaped_grains", escaped_grains);
    f("escaped_volume", escaped_volume);
    f("lower_box_origin_x", lower_box_origin_x);
    f("upper_box_lift", upper_box_lift);
    f("upper_box_velocity", upper_box_velocity);
    f("cap_height_at_shear", cap_height_at_shear);
    f("next_record", next_record);
    f("pending_snapshots", pending_snapshots);
    f("full_radius_by_id", full_radius_by_id);
    f("shear_reference_by_id", shear_reference_by_id);
  }
  template <class F>
  void for_each_field(F&& f) const
  {
    const_cast<ProtocolProgress*>(this)->for_each_field(
      [&](const char* name, const auto& member) { f(name, member); });
  }
};
} // namespace shearbox

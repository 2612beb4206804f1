#pragma once
// How a running test talks to whoever drives it (the command line now, the GUI thread later):
// progress, recorded points and snapshots flow out; a stop request flows in. The test calls these
// from its own thread; an observer must not touch the engine, only copy what it is given.
#include "measure/curve_point.hpp"
#include "measure/snapshot.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace shearbox
{
struct Progress
{
  std::string stage; ///< the stage's name, or "opening gap" while the upper box is lifted
  std::int64_t step = 0;
  double time = 0.0;                 ///< s, simulated
  double shear_displacement = 0.0;   ///< m
  double target_displacement = 0.0;  ///< m
  double normal_stress = 0.0;        ///< Pa
  double shear_stress = 0.0;         ///< Pa
  double unbalanced_ratio = 0.0;
  double steps_per_second = 0.0;
  double eta_seconds = -1.0;         ///< wall-clock time left, < 0 when unknown
  std::int64_t escaped_grains = 0;   ///< grains lost through the box gap so far
};

class RunObserver
{
public:
  virtual ~RunObserver() = default;
  virtual void on_message(const std::string& /*text*/) {}
  virtual void on_progress(const Progress& /*progress*/) {}
  virtual void on_curve_point(const CurvePoint& /*point*/) {}
  /// A snapshot that is saved in the results (at test.snapshot_displacements) or was asked for.
  virtual void on_snapshot(std::shared_ptr<const Snapshot> /*snapshot*/) {}
  /// Polled every few hundred steps: true makes the test publish a live snapshot.
  virtual bool wants_snapshot() { return false; }
  /// Polled every few hundred steps: true ends the run early (status "interrupted").
  virtual bool stop_requested() { return false; }
};
} // namespace shearbox

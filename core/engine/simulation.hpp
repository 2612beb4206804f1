#pragma once
// The DEM engine: it advances a SimulationState (bodies, spheres, walls, contact store, clock)
// under a contact law. One step is a readable sequence of named actions (after MercuryDPM):
//   update neighbour lists if due -> per sphere, in index order: contact forces with its
//   listed partners, then sum forces, wall contacts, gravity, local damping, central-difference
//   update -> sum wall forces -> move walls.
// Bodies of several spheres (clumps) take a second path with the same contact code: the members'
// positions and velocities are derived from their body's, each member's contacts are summed, and
// then each body moves under its members' forces and torques (translation as a sphere's, rotation
// by integrate/rigid_rotation.hpp). Members of one clump do not touch each other.
// Everything it computes for a sphere depends only on that sphere's inputs at the start of the
// step, and every sum is taken in a fixed order, so results are identical for any thread count
// and for any neighbour-list schedule.
#include "contact/contact_law.hpp"
#include "contact/stiffness.hpp"
#include "engine/sweep_avx2.hpp"
#include "measure/snapshot.hpp"
#include "neighbour/neighbour_list.hpp"
#include "parallel/thread_pool.hpp"
#include "state/simulation_state.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace shearbox
{
/// The engine's vector kernels, narrowest first: none (the scalar loops), AVX2 (pairs and motion
/// four at a time), AVX-512 (pairs eight at a time, motion four).
enum class KernelSet
{
  scalar,
  avx2,
  avx512
};

/// The name of a kernel set, as the bench reports it: "scalar", "avx2", "avx512".
[[nodiscard]] const char* kernel_set_name(KernelSet k);

struct SimulationSettings
{
  double time_step = 1e-7;       ///< s
  Vec3 gravity{0.0, 0.0, -9.81}; ///< m/s^2
  double local_damping = 0.0;    ///< alpha of PFC local damping
  double skin = 1e-4;            ///< m, Verlet skin
  ContactStiffness stiffness;
  unsigned threads = 1;          ///< 0 = all cores
  /// Also rebuild the neighbour lists every this many steps (0: only when a contact could be
  /// missed). Changes no result; for checking exactly that.
  std::int64_t neighbour_rebuild_interval = 0;
  /// Where the CPU has AVX2, compute the reference law's pairs and move lone spheres four at a
  /// time (engine/sweep_avx2.hpp), and where it has AVX-512 the pairs eight at a time
  /// (engine/sweep_avx512.hpp); false keeps the scalar loops. The results are bit-identical
  /// either way; the environment variable SHEARBOX_KERNELS=scalar (or =avx2) caps them.
  bool vector_kernels = true;
};

/// Counts and sums over the current contacts (computed on request, serially, in fixed order).
struct ContactStatistics
{
  std::int64_t particle_contacts = 0; ///< sphere pairs in touch
  std::int64_t body_contacts = 0;     ///< grain pairs in touch: a clump pair touching twice is one
  std::int64_t wall_contacts = 0;
  std::int64_t bridges_across_gap = 0; ///< liquid bridges between grains that no longer touch
  double mean_contact_force = 0.0;    ///< N, over all contacts
  double mean_unbalanced_force = 0.0; ///< N, mean |contact + gravity force| over bodies
  [[nodiscard]] double unbalanced_ratio() const
  {
    return mean_contact_force > 0.0 ? mean_unbalanced_force / mean_contact_force : 0.0;
  }
};

struct EnergyBudget
{
  double kinetic = 0.0;       ///< J, translational + rotational (real masses)
  double elastic = 0.0;       ///< J, normal, shear and rolling springs
  double gravitational = 0.0; ///< J, m g . (-x) relative to z = 0
  [[nodiscard]] double total() const { return kinetic + elastic + gravitational; }
};

class Simulation
{
public:
  /// Takes the state (bodies, spheres, walls, contact store, clock) to advance.
  Simulation(SimulationState state, ContactLaw particle_law, ContactLaw wall_law,
             SimulationSettings settings);

  /// Advances one time step.
  void step();
  /// Advances n steps.
  void run(std::int64_t n);

  [[nodiscard]] const SimulationState& state() const { return state_; }
  [[nodiscard]] const Bodies& bodies() const { return state_.bodies; }
  /// Mutable access for protocols (positions, velocities); call invalidate_neighbours() after
  /// moving bodies by more than the skin. A clump turns by its angular momentum: a spin written
  /// here alone is replaced at its next move. A clump's members are derived from their body after
  /// each step and by calm(), scale_bodies() and reorder(); a clump moved here is not seen by its
  /// members (and its contacts) until then.
  Bodies& bodies() { return state_.bodies; }
  [[nodiscard]] const Spheres& spheres() const { return state_.spheres; }
  [[nodiscard]] const std::vector<Wall>& walls() const { return state_.walls; }
  std::vector<Wall>& walls() { return state_.walls; }
  [[nodiscard]] const SimulationSettings& settings() const { return settings_; }
  void set_time_step(double dt) { settings_.time_step = dt; }
  void set_local_damping(double alpha) { settings_.local_damping = alpha; }
  void set_gravity(const Vec3& g) { settings_.gravity = g; }
  /// Chooses the kernels (SimulationSettings::vector_kernels) from the next step on: the
  /// results are the same bits either way, so a benchmark may time both on one packing.
  void set_vector_kernels(bool on) { set_kernels(on ? KernelSet::avx512 : KernelSet::scalar); }
  /// The widest kernels to run from the next step on; narrower where the CPU, the build or
  /// SHEARBOX_KERNELS do not allow them (kernels() says which run).
  void set_kernels(KernelSet widest);
  [[nodiscard]] KernelSet kernels() const { return kernels_; }
  /// Whether vector kernels run (the pairs' only for the reference law).
  [[nodiscard]] bool vector_kernels() const { return kernels_ != KernelSet::scalar; }
  /// A law that acts further beyond touching than the old one makes the lists rebuild.
  void set_particle_law(ContactLaw law)
  {
    if (law.interaction_range() > particle_law_.interaction_range())
      neighbours_.invalidate();
    particle_law_ = std::move(law);
  }
  /// Changes the radius of a lone sphere (and its mass and inertia); radius growth counts like
  /// motion towards the neighbours when the lists decide whether to rebuild.
  void set_sphere_radius(std::size_t sphere, double radius, double density, double density_scale);
  /// Scales every body by its factor (SimulationState::scale_bodies): how clumps grow.
  void scale_bodies(const std::vector<double>& factor);
  /// Whether some body is made of several spheres.
  [[nodiscard]] bool has_clumps() const { return clumps_; }
  /// Members of body b: spheres [first[b], first[b + 1]) (SimulationState::first_sphere_of_body).
  [[nodiscard]] const std::vector<std::uint32_t>& first_sphere_of_body() const { return body_first_; }
  /// World position of each sphere (for a lone sphere, its body's), as of the last step.
  [[nodiscard]] const std::vector<Vec3>& sphere_positions() const
  {
    return clumps_ ? sphere_position_ : state_.bodies.position;
  }
  /// Sets every velocity and spin to zero (PFC's "calm"): removes the kinetic energy that
  /// growing particles pump into the packing.
  void calm();
  void invalidate_neighbours() { neighbours_.invalidate(); }
  /// Keeps the bodies listed in `order`, in that order, removing the others with their spheres
  /// and contacts (SimulationState::reorder). The lists are rebuilt at once, and the kept contacts'
  /// last results carried, so measurements before the next step still see their forces.
  void reorder(const std::vector<std::uint32_t>& order);

  [[nodiscard]] double time() const { return state_.time; }
  [[nodiscard]] std::int64_t step_count() const { return state_.step; }
  [[nodiscard]] unsigned thread_count() const { return pool_->size(); }
  [[nodiscard]] const NeighbourList& neighbours() const { return neighbours_; }

  /// The measurements below describe the last step's forces: valid once a step has run since
  /// construction or reorder().
  [[nodiscard]] ContactStatistics contact_statistics() const;
  [[nodiscard]] EnergyBudget energy() const;
  /// Bytes held by the engine's arrays (state, neighbour lists, contact results).
  [[nodiscard]] std::size_t memory_bytes() const;
  /// The largest speed of a body or, for clumps, of a member sphere (its spin included), m/s.
  [[nodiscard]] double max_speed() const;

  /// Throws SimulationError with a diagnosis if the state is not finite or bodies left the
  /// region [lower, upper].
  void check_health(const Vec3& lower, const Vec3& upper) const;

  /// Fills the particle, contact and wall parts of a snapshot. `reference_by_id` (may be empty)
  /// gives, for each sphere id, the position displacements are measured from.
  void fill_snapshot(Snapshot& snapshot, const std::vector<Vec3>& reference_by_id) const;

private:
  /// What a pair contact hands to its partner j (particle i sums its own side in the pair loop).
  /// All zero while the pair is apart, so the partner adds it without testing for contact.
  struct PairResult
  {
    Vec3 force = Vec3::Zero(); ///< on i (j gets -force)
    Vec3 torque_j = Vec3::Zero();
    double normal_force = 0.0;
  };
  struct WallResult
  {
    Vec3 force = Vec3::Zero(); ///< on the particle
    double normal_force = 0.0;
    double normal_stiffness = 0.0; ///< 0 when not in contact
  };

  /// What the contact code reads and writes per sphere: a lone sphere's body arrays, or the
  /// members' arrays derived from their clumps.
  struct SphereView
  {
    const Vec3* position;
    const Vec3* velocity;
    const Vec3* spin;
    const double* inv_mass; ///< of the sphere's body, inertial
    Vec3* force;            ///< contact sums, about the sphere's centre
    Vec3* torque;
  };
  [[nodiscard]] SphereView sphere_view();

  void update_neighbours();
  /// Reads which bodies are clumps and sizes the members' arrays (after construction, reorder).
  void adopt_bodies();
  /// Members' positions, velocities and spins from their bodies (after each step and whatever
  /// moves, grows or stops bodies between steps); with `track_motion`, also the largest member
  /// displacement since the last neighbour build.
  void derive_member_kinematics(bool track_motion);
  /// Per-thread particle ranges of about equal work, and the particles that must wait for a
  /// pair another thread computes (see compute_and_move); set at each neighbour rebuild.
  void split_work();
  /// All contact forces and the particles' central-difference update, in one sweep.
  template <class PairLaw, class WallLaw>
  void compute_and_move(const PairLaw& pair_law, const WallLaw& wall_law);
  /// Contacts of particle i with its listed partners j > i: i's side summed into force[i] and
  /// torque[i], j's side stored in pair_results_.
  template <class PairLaw>
  void sum_own_pairs(std::size_t i, const PairLaw& law, const SphereView& sv);
  /// Whether the AVX2 pair kernel serves this law: the reference study's, without dashpots or
  /// cohesion.
  template <class PairLaw>
  static constexpr bool vector_kernel_law =
    std::is_same_v<PairLaw, ResolvedLaw<NormalLinear, NoDamping, TangentialCoulomb, RollingLinear,
                                        NoCohesion>>;
  /// The kernel's view of the arrays sum_own_pairs reads and writes.
  [[nodiscard]] sweep_avx2::Arrays sweep_pair_arrays(const SphereView& sv);
  /// The motion kernel's view of the lone spheres' arrays (Bodies).
  [[nodiscard]] sweep_avx2::MotionArrays sweep_motion_arrays();
  /// The sweep's blocks of spheres: long enough to fill the lanes across spheres (about three
  /// listed partners each) and to move four at a time, short enough that a block's data is still
  /// in cache when it moves.
  static constexpr std::size_t block_spheres = 16;
  /// The own pairs of spheres [first, k) for some k <= end, k > first: with the AVX2 kernels a
  /// block of them (through the pair kernel where it serves the law), else sphere first alone.
  /// Returns k.
  template <class PairLaw>
  std::size_t sum_own_pairs_block(std::size_t first, std::size_t end, const PairLaw& law,
                                  const SphereView& sv, const sweep_avx2::Arrays& arrays);
  /// Adds to sphere i's own sums the pairs in which i is the partner and i's wall contacts.
  template <class WallLaw>
  inline void sum_partner_and_wall_contacts(std::size_t i, const WallLaw& law, const SphereView& sv,
                                            Vec3& force, Vec3& torque);
  /// Adds the pairs in which sphere i is the partner to force and torque.
  inline void add_partner_pairs(std::size_t i, Vec3& force, Vec3& torque) const;
  /// Whether the last neighbour build listed a wall near sphere i.
  [[nodiscard]] bool has_wall_candidates(std::size_t i) const
  {
    return state_.contacts.walls.begin[i] != state_.contacts.walls.begin[i + 1];
  }
  /// Adds sphere i's wall contacts to force and torque (and updates their histories).
  template <class WallLaw>
  void add_wall_contacts(std::size_t i, const WallLaw& law, const SphereView& sv, Vec3& force, Vec3& torque);
  /// Lone sphere i's force and torque, complete: its own pairs' sums (already in them), the
  /// pairs in which it is the partner, its walls and gravity.
  template <class WallLaw>
  inline void complete_forces(std::size_t i, const WallLaw& law, const SphereView& sv);
  /// Completes lone sphere i's forces, then moves it.
  template <class WallLaw>
  void move_particle(std::size_t i, const WallLaw& law, const SphereView& sv, double& max_move2);
  /// Moves lone sphere i under its complete force and torque (central difference, local damping).
  void move_sphere(std::size_t i, double& max_move2);
  /// Folds lone sphere i's squared displacement since the last neighbour build into max_move2.
  void track_move(std::size_t i, double& max_move2) const;
  /// The clumps' path: every member's contacts, then every body's motion.
  template <class PairLaw, class WallLaw>
  void compute_and_move_clumps(const PairLaw& pair_law, const WallLaw& wall_law);
  /// Sums clump b's members' forces and torques onto it and moves it.
  void move_clump(std::size_t b);
  /// A wall candidate apart (or a seam): no history, no force.
  void clear_wall_contact(std::uint32_t entry);
  /// I + m r^2 of sphere i about a contact point on its surface, for the rolling dashpot (a clump
  /// member: the clump's smallest moment plus its mass at the member's radius).
  [[nodiscard]] double rolling_inertia(std::size_t i) const;
  /// The cohesion slot's pull (N) on the listed pair (i, j) at `overlap` (< 0: a gap).
  [[nodiscard]] double bridge_pull(std::size_t i, std::size_t j, double overlap,
                                   ContactHistory history) const;
  /// Zeroes the walls' force, stiffness and contact sums for this step's contacts.
  void begin_wall_sums();
  /// Adds wall-table entries [first, last) to their walls' sums (in table order, so the sums have
  /// the same bits however they are cut).
  void add_wall_results(std::size_t first, std::size_t last);
  void move_walls();

  SimulationState state_;
  std::vector<Vec3> wall_normals_;
  ContactLaw particle_law_;
  ContactLaw wall_law_;
  SimulationSettings settings_;
  std::unique_ptr<ThreadPool> pool_;
  NeighbourList neighbours_;
  std::vector<PairResult> pair_results_; ///< per entry of the pair table, zero where apart
  std::vector<WallResult> wall_results_; ///< per entry of the wall table
  std::vector<double> thread_max_displacement2_;
  std::vector<std::size_t> motion_split_;    ///< per-thread particle ranges of the sweep
  std::vector<std::size_t> tail_start_;       ///< per range: its tail, whose pairs come first
  /// Per range: the end of its head, which holds every particle that is the partner of a pair an
  /// earlier range owns; the head moves once the earlier ranges' tails are computed.
  std::vector<std::size_t> head_end_;
  std::size_t walls_summed_ = 0; ///< wall-table entries already added to the walls this step
  /// Per thread: the pairs of its range's tail are computed this step (one cache line each).
  struct alignas(64) TailDone
  {
    std::atomic<bool> flag{false};
  };
  std::unique_ptr<TailDone[]> tail_done_;
  KernelSet kernels_ = KernelSet::scalar; ///< settings_.vector_kernels, as far as the CPU and build have them
  bool clumps_ = false;
  std::vector<std::uint32_t> body_first_; ///< members of body b: [body_first_[b], [b + 1])
  // Clumps only: per sphere, derived from its body (derive_member_kinematics).
  std::vector<Vec3> sphere_position_;
  std::vector<Vec3> sphere_velocity_;
  std::vector<Vec3> sphere_spin_;
  std::vector<double> sphere_inv_mass_;
  std::vector<double> sphere_rolling_inertia_;
  std::vector<Vec3> sphere_force_;
  std::vector<Vec3> sphere_torque_;
  double max_displacement_ = 0.0; ///< since the last neighbour build, from the last step
  double radius_growth_ = 0.0;    ///< largest radius increase since the last neighbour build
  std::int64_t last_build_step_ = 0;
};
} // namespace shearbox

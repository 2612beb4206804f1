#include "engine/simulation.hpp"

#include "engine/sweep_avx512.hpp"
#include "engine/wall_seams.hpp"
#include "integrate/rigid_rotation.hpp"

#include "util/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <cmath>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <utility>

namespace shearbox
{
namespace
{
/// The most walls the engine takes (the shear box has 12): a sphere's wall touches are sorted out
/// in a fixed array of this size.
constexpr int max_wall_touches = 16;

/// PFC local damping on one degree of freedom: F_d = -alpha |F| sign(v).
inline double damped(double f, double v, double alpha)
{
  return v > 0.0 ? f - alpha * std::abs(f) : (v < 0.0 ? f + alpha * std::abs(f) : f);
}

inline Vec3 damped(const Vec3& f, const Vec3& v, double alpha)
{
  return {damped(f.x(), v.x(), alpha), damped(f.y(), v.y(), alpha), damped(f.z(), v.z(), alpha)};
}
} // namespace

Simulation::Simulation(SimulationState state, ContactLaw particle_law, ContactLaw wall_law,
                       SimulationSettings settings)
  : state_(std::move(state))
  , particle_law_(std::move(particle_law))
  , wall_law_(std::move(wall_law))
  , settings_(settings)
  , pool_(std::make_unique<ThreadPool>(settings.threads))
{
  thread_max_displacement2_.assign(pool_->size(), 0.0);
  set_vector_kernels(settings_.vector_kernels);
  adopt_bodies();
  if (state_.walls.size() > std::size_t(max_wall_touches))
    throw std::invalid_argument(fmt::format("{} walls: the engine takes at most {}",
                                            state_.walls.size(), max_wall_touches));
  for (const Wall& w : state_.walls)
    wall_normals_.push_back(w.edge_u.cross(w.edge_v).normalized());
  tail_done_ = std::make_unique<TailDone[]>(pool_->size());
  update_neighbours(); // so measurements are valid before the first step
}

const char* kernel_set_name(KernelSet k)
{
  return k == KernelSet::avx512 ? "avx512" : k == KernelSet::avx2 ? "avx2" : "scalar";
}

void Simulation::set_kernels(KernelSet widest)
{
  settings_.vector_kernels = widest != KernelSet::scalar;
  if (const char* cap = std::getenv("SHEARBOX_KERNELS"))
  {
    if (std::string_view(cap) == "scalar")
      widest = KernelSet::scalar;
    else if (std::string_view(cap) == "avx2")
      widest = std::min(widest, KernelSet::avx2);
  }
  if (widest == KernelSet::avx512 && !sweep_avx512::available())
    widest = KernelSet::avx2;
  if (widest == KernelSet::avx2 && !sweep_avx2::available())
    widest = KernelSet::scalar;
  kernels_ = widest;
}

void Simulation::adopt_bodies()
{
  clumps_ = !state_.lone_spheres_only();
  body_first_ = state_.first_sphere_of_body();
  if (!clumps_)
  {
    for (auto* a : {&sphere_position_, &sphere_velocity_, &sphere_spin_, &sphere_force_, &sphere_torque_})
      a->clear();
    sphere_inv_mass_.clear();
    sphere_rolling_inertia_.clear();
    return;
  }
  const std::size_t n = state_.spheres.size();
  for (auto* a : {&sphere_position_, &sphere_velocity_, &sphere_spin_, &sphere_force_, &sphere_torque_})
    a->assign(n, Vec3::Zero());
  sphere_inv_mass_.assign(n, 0.0);
  sphere_rolling_inertia_.assign(n, 0.0);
  derive_member_kinematics(false);
}

void Simulation::derive_member_kinematics(bool track_motion)
{
  const Bodies& b = state_.bodies;
  const Spheres& spheres = state_.spheres;
  const bool track = track_motion && neighbours_.valid();
  pool_->parallel_for(
    b.size(),
    [&](std::size_t begin, std::size_t end, unsigned thread)
    {
      double max_move2 = 0.0;
      for (std::size_t body = begin; body < end; ++body)
      {
        const Eigen::Matrix3d rotation = b.orientation[body].toRotationMatrix();
        const double smallest_moment = 1.0 / b.inv_inertial_moment[body].maxCoeff();
        for (std::uint32_t s = body_first_[body]; s < body_first_[body + 1]; ++s)
        {
          const Vec3 arm = rotation * spheres.offset[s];
          sphere_position_[s] = b.position[body] + arm;
          sphere_velocity_[s] = b.velocity[body] + b.spin[body].cross(arm);
          sphere_spin_[s] = b.spin[body];
          sphere_inv_mass_[s] = b.inv_inertial_mass[body];
          const double r = spheres.radius[s];
          sphere_rolling_inertia_[s] = smallest_moment + r * r / b.inv_inertial_mass[body];
          if (track)
            max_move2 = std::max(max_move2, (sphere_position_[s] - neighbours_.position_at_build(s)).squaredNorm());
        }
      }
      thread_max_displacement2_[thread] = max_move2;
    });
  double m = 0.0;
  for (double& d : thread_max_displacement2_)
    m = std::max(m, std::exchange(d, 0.0));
  if (track)
    max_displacement_ = std::sqrt(m);
}

Simulation::SphereView Simulation::sphere_view()
{
  Bodies& b = state_.bodies;
  if (!clumps_)
    return {b.position.data(), b.velocity.data(), b.spin.data(), b.inv_inertial_mass.data(),
            b.force.data(), b.torque.data()};
  return {sphere_position_.data(), sphere_velocity_.data(), sphere_spin_.data(),
          sphere_inv_mass_.data(), sphere_force_.data(), sphere_torque_.data()};
}

void Simulation::scale_bodies(const std::vector<double>& factor)
{
  state_.scale_bodies(factor);
  if (neighbours_.valid())
    for (std::size_t s = 0; s < state_.spheres.size(); ++s)
      radius_growth_ = std::max(radius_growth_, state_.spheres.radius[s] - neighbours_.radius_at_build(s));
  if (clumps_) // the members move out with their offsets: that counts towards the rebuild too
    derive_member_kinematics(true);
}

void Simulation::set_sphere_radius(std::size_t sphere, double radius, double density,
                                   double density_scale)
{
  state_.set_sphere_radius(sphere, radius, density, density_scale);
  // Radius growth counts like motion towards the neighbours: fold it into the rebuild test.
  if (neighbours_.valid())
    radius_growth_ = std::max(radius_growth_, radius - neighbours_.radius_at_build(sphere));
}

void Simulation::calm()
{
  for (Vec3& v : state_.bodies.velocity)
    v.setZero();
  for (Vec3& w : state_.bodies.spin)
    w.setZero();
  for (Vec3& l : state_.bodies.angular_momentum)
    l.setZero();
  if (clumps_)
    derive_member_kinematics(false);
}

void Simulation::reorder(const std::vector<std::uint32_t>& order)
{
  // The rebuild lays the contact results out anew (zero); what is measured before the next step
  // (a curve point, a snapshot) must still see the kept contacts' last forces: carry them by the
  // spheres' ids. The next step recomputes every result before it reads one.
  auto key = [](SphereId a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; };
  std::unordered_map<std::uint64_t, PairResult> pair_by_ids;
  std::unordered_map<std::uint64_t, WallResult> wall_by_id;
  {
    const auto& id = state_.spheres.id;
    const ContactTable& pairs = state_.contacts.pairs;
    const ContactTable& walls = state_.contacts.walls;
    for (std::uint32_t i = 0; i + 1 < pairs.begin.size(); ++i)
      for (std::uint32_t p = pairs.begin[i]; p < pairs.begin[i + 1]; ++p)
        if (pairs.touching[p] && p < pair_results_.size())
          pair_by_ids[key(id[i], id[pairs.other[p]])] = pair_results_[p];
    for (std::uint32_t i = 0; i + 1 < walls.begin.size(); ++i)
      for (std::uint32_t e = walls.begin[i]; e < walls.begin[i + 1]; ++e)
        if (e < wall_results_.size() && wall_results_[e].normal_stiffness > 0.0)
          wall_by_id[key(id[i], walls.other[e])] = wall_results_[e];
  }
  state_.reorder(order);
  neighbours_.invalidate();
  thread_max_displacement2_.assign(pool_->size(), 0.0);
  adopt_bodies();
  update_neighbours();
  const auto& id = state_.spheres.id;
  const ContactTable& pairs = state_.contacts.pairs;
  const ContactTable& walls = state_.contacts.walls;
  for (std::uint32_t i = 0; i + 1 < pairs.begin.size(); ++i)
    for (std::uint32_t p = pairs.begin[i]; p < pairs.begin[i + 1]; ++p)
    {
      const SphereId j = id[pairs.other[p]];
      if (auto same = pair_by_ids.find(key(id[i], j)); same != pair_by_ids.end())
        pair_results_[p] = same->second;
      else if (auto swapped = pair_by_ids.find(key(j, id[i])); swapped != pair_by_ids.end())
        pair_results_[p] = PairResult{-swapped->second.force, Vec3::Zero(), swapped->second.normal_force};
    }
  for (std::uint32_t i = 0; i + 1 < walls.begin.size(); ++i)
    for (std::uint32_t e = walls.begin[i]; e < walls.begin[i + 1]; ++e)
      if (auto found = wall_by_id.find(key(id[i], walls.other[e])); found != wall_by_id.end())
        wall_results_[e] = found->second;
}

void Simulation::run(std::int64_t n)
{
  for (std::int64_t k = 0; k < n; ++k)
    step();
}

void Simulation::step()
{
  update_neighbours();
  begin_wall_sums();
  walls_summed_ = 0;
  // The wall law normally differs from the particles' only in its coefficients and its lack of
  // cohesion (walls are dry): one loop per particle law then serves both; any other pair of laws
  // runs with the wall law chosen at run time.
  particle_law_.resolve(
    [&](const auto& pair_law)
    {
      using P = std::decay_t<decltype(pair_law)>;
      const auto wall_law =
        wall_law_.resolved_as<typename P::NormalLaw, typename P::DampingLaw,
                              typename P::TangentialLaw, typename P::RollingLaw, NoCohesion>();
      if (clumps_ && wall_law)
        compute_and_move_clumps(pair_law, *wall_law);
      else if (clumps_)
        compute_and_move_clumps(pair_law, RuntimeLaw{wall_law_});
      else if (wall_law)
        compute_and_move(pair_law, *wall_law);
      else
        compute_and_move(pair_law, RuntimeLaw{wall_law_});
    });
  add_wall_results(walls_summed_, state_.contacts.walls.size());
  move_walls();
  state_.time += settings_.time_step;
  ++state_.step;
}

void Simulation::update_neighbours()
{
  const std::int64_t interval = settings_.neighbour_rebuild_interval;
  const bool scheduled = interval > 0 && state_.step - last_build_step_ >= interval;
  if (!scheduled && !neighbours_.needs_rebuild(max_displacement_ + radius_growth_, state_.walls))
    return;
  neighbours_.build(sphere_positions(), state_.spheres.radius, state_.walls, settings_.skin,
                    particle_law_.interaction_range(), *pool_, state_.contacts,
                    clumps_ ? &state_.spheres.body : nullptr);
  // The partner's side of each pair and the wall results are recomputed at every step before they
  // are read; laid out anew for the new tables here.
  pair_results_.assign(state_.contacts.pairs.size(), PairResult{});
  wall_results_.assign(state_.contacts.walls.size(), WallResult{});
  if (!clumps_) // the clumps' path splits its passes evenly
    split_work();
  max_displacement_ = 0.0;
  radius_growth_ = 0.0;
  last_build_step_ = state_.step;
}

void Simulation::split_work()
{
  const NeighbourList& nl = neighbours_;
  const ContactTable& pairs = state_.contacts.pairs;
  const ContactTable& wall_table = state_.contacts.walls;
  const std::size_t n = state_.spheres.size();
  const unsigned threads = pool_->size();
  // Whether particle i is the partner of a pair owned before particle `start`: pairs are stored
  // by owner and i's incoming pairs ascend, so its first one tells.
  auto partners_before = [&](std::size_t i, std::size_t start)
  {
    return nl.incoming_begin[i] < nl.incoming_begin[i + 1] &&
           nl.incoming_pair[nl.incoming_begin[i]] < pairs.begin[start];
  };
  // waits[i]: particle i is the partner of a pair an earlier range owns.
  std::vector<std::uint8_t> waits(n, 0);
  auto find_waiting = [&]
  {
    waits.assign(n, 0);
    for (unsigned t = 1; t < threads; ++t)
      for (std::size_t i = motion_split_[t]; i < motion_split_[t + 1]; ++i)
        waits[i] = partners_before(i, motion_split_[t]);
  };
  auto serial = [&]
  {
    motion_split_.assign(threads + 1, n);
    motion_split_[0] = 0;
    waits.assign(n, 0);
  };
  serial();
  if (threads > 1 && n >= ThreadPool::min_parallel)
  {
    // Rough costs in units of one listed pair: a particle's pairs, and its move (its incoming
    // pairs, wall candidates at ~6, its own update at ~8; a waiting particle's at ~3 more, for
    // the head it makes, moved in a second pass out of cache). Which particles wait depends on
    // the split: two rounds settle it. (The extra 3 was the best of 0, 3, 5 and 7 measured in
    // one process at real size on 2 threads, by less than 1 %.)
    std::vector<std::size_t> before(n + 1, 0);
    for (int round = 0; round < 2; ++round)
    {
      for (std::size_t i = 0; i < n; ++i)
        before[i + 1] = before[i] + std::size_t(pairs.begin[i + 1] - pairs.begin[i]) + 2 +
                        std::size_t(nl.incoming_begin[i + 1] - nl.incoming_begin[i]) +
                        6 * std::size_t(wall_table.begin[i + 1] - wall_table.begin[i]) + 8 +
                        (waits[i] ? 3 : 0);
      motion_split_ = pool_->balanced_split(n, [&](std::size_t i) { return before[i]; });
      find_waiting();
    }
    // An empty range is skipped by the pool and never reports its tail done.
    if (std::adjacent_find(motion_split_.begin(), motion_split_.end()) != motion_split_.end())
      serial();
  }
  tail_start_.assign(threads, n);
  head_end_.assign(threads, n);
  for (unsigned t = 0; t < threads; ++t)
  {
    const std::size_t start = motion_split_[t], stop = motion_split_[t + 1];
    // The range's head up to its last waiting particle.
    head_end_[t] = start;
    for (std::size_t i = start; i < stop; ++i)
      if (waits[i])
        head_end_[t] = i + 1;
    // The range's tail from its first particle that owns a pair beyond the range.
    tail_start_[t] = stop;
    for (std::size_t i = start; i < stop && tail_start_[t] == stop; ++i)
      if (std::any_of(&pairs.other[pairs.begin[i]], &pairs.other[pairs.begin[i + 1]],
                      [stop](std::uint32_t j) { return j >= stop; }))
        tail_start_[t] = i;
  }
}

template <class PairLaw, class WallLaw>
void Simulation::compute_and_move(const PairLaw& pair_law, const WallLaw& wall_law)
{
  // One sweep in particle order: a particle's own pairs (partners j > i), then its move. By the
  // time the sweep reaches i, every pair of i has been computed, and no later pair reads i, so i
  // can move at once, while its data is still in cache.
  //
  // With several threads each sweeps its own range, and the pairs across a boundary are computed
  // first: a thread begins with the pairs of its range's tail, from the first particle that owns
  // a pair whose partner lies in a later range, then says so. A later thread's particles that
  // are such partners lie in the head of its range and move only after that word (the earlier
  // threads' pairs have read their state by then). So a thread computes its head's pairs next,
  // sweeps the rest of its range, and moves the head, in blocks like the sweep's, as soon as the
  // word has come. Nothing then depends on when it comes, unless it comes after the sweep. The
  // tail's and the head's own sums are kept in memory (sum_own_pairs writes them) until their
  // forces are completed. Nothing in the sweep may throw: a later thread would wait for this
  // one's word forever.
  const unsigned threads = pool_->size();
  const SphereView sv = sphere_view();
  const sweep_avx2::Arrays arrays = sweep_pair_arrays(sv);
  const sweep_avx2::MotionArrays motion = sweep_motion_arrays();
  for (unsigned t = 0; t < threads; ++t)
    tail_done_[t].flag.store(false, std::memory_order_relaxed);
  pool_->parallel_for_split(
    motion_split_,
    [&](std::size_t begin, std::size_t end, unsigned thread)
    {
      const std::size_t tail_start = tail_start_[thread];
      const std::size_t head_end = head_end_[thread];
      for (std::size_t i = tail_start; i < end;)
        i = sum_own_pairs_block(i, end, pair_law, sv, arrays);
      tail_done_[thread].flag.store(true, std::memory_order_release);
      const std::size_t head_pairs_end = std::min(head_end, tail_start); // the tail's are done
      for (std::size_t i = begin; i < head_pairs_end;)
        i = sum_own_pairs_block(i, head_pairs_end, pair_law, sv, arrays);
      double max_move2 = 0.0;
      auto earlier_done = [&]
      {
        for (unsigned t = 0; t < thread; ++t)
          if (!tail_done_[t].flag.load(std::memory_order_acquire))
            return false;
        return true;
      };
      // A block's pairs are all computed before its spheres move: each sphere still moves after
      // its own pairs and before any later pair could read it (their owners are beyond the
      // block, or in the tail or the head and computed).
      auto move_block = [&](std::size_t i, std::size_t block_end)
      {
        if (block_end - i >= 4 && vector_kernels())
        {
          // The block's forces, then its motion four spheres at a time (the rest one by one).
          for (std::size_t k = i; k < block_end; ++k)
            complete_forces(k, wall_law, sv);
          const std::size_t moved =
            sweep_avx2::move_spheres(motion, settings_.time_step, settings_.local_damping, i, block_end);
          for (; i < moved; ++i)
            track_move(i, max_move2);
          for (; i < block_end; ++i)
            move_sphere(i, max_move2);
          return;
        }
        for (; i < block_end; ++i)
          move_particle(i, wall_law, sv, max_move2);
      };
      bool head_moved = head_end == begin;
      auto move_head = [&]
      {
        for (std::size_t i = begin; i < head_end;)
        {
          const std::size_t block_end = std::min(head_end, i + block_spheres);
          move_block(i, block_end);
          i = block_end;
        }
        head_moved = true;
      };
      for (std::size_t i = head_end; i < end;)
      {
        const std::size_t block_end = i < tail_start
                                        ? sum_own_pairs_block(i, tail_start, pair_law, sv, arrays)
                                        : std::min(end, i + block_spheres);
        if (!head_moved && earlier_done())
          move_head();
        move_block(i, block_end);
        i = block_end;
      }
      if (!head_moved)
      {
        for (int spin = 0; !earlier_done(); ++spin)
        {
          if (spin < 4000)
            ThreadPool::relax_cpu(); // the earlier tails end within a fraction of a step
          else
            std::this_thread::yield(); // or a thread lost its core: let it have ours
        }
        move_head();
      }
      thread_max_displacement2_[thread] = max_move2;
      // The first range's wall contacts are the first entries of the wall table: their sum, in
      // table order, begins while later threads still sweep, and step() adds the rest.
      if (thread == 0)
      {
        walls_summed_ = state_.contacts.walls.begin[end];
        add_wall_results(0, walls_summed_);
      }
    });
  double m = 0.0;
  for (double& d : thread_max_displacement2_)
    m = std::max(m, std::exchange(d, 0.0));
  max_displacement_ = std::sqrt(m);
}

// The two hot loops are flattened: every law call is inlined into them. Left to its heuristics
// GCC stops inlining once this file's many law instantiations have used up its growth budget, and
// the tangential spring alone then cost 16 % of the instructions as a call (callgrind, bench
// --scale 4: 14.3 G instructions without, 12.5 G with; curves bit-identical).
template <class PairLaw>
[[gnu::flatten]] void Simulation::sum_own_pairs(std::size_t i, const PairLaw& law,
                                                const SphereView& sv)
{
  ContactTable& pairs = state_.contacts.pairs;
  const Vec3* x = sv.position;
  const Vec3* v = sv.velocity;
  const Vec3* w = sv.spin;
  const auto& radius = state_.spheres.radius;
  const ContactStiffness& stiffness = settings_.stiffness;
  const Vec3 xi = x[i];
  const double ri = radius[i];
  // Particle i's own side is summed here, in pair order; only the partner's side goes through
  // memory (pair_results_), to be added when the partner moves.
  Vec3 force_i = Vec3::Zero();
  Vec3 torque_i = Vec3::Zero();
  const double range = law.interaction_range();
  for (std::uint32_t p = pairs.begin[i]; p < pairs.begin[i + 1]; ++p)
  {
    const std::uint32_t j = pairs.other[p];
    const Vec3 d = xi - x[j];
    const double reach = ri + radius[j] + range;
    const double dist2 = d.squaredNorm();
    // Most listed pairs are not touching: only a contact that just opened is written to.
    if (dist2 >= reach * reach)
    {
      if (pairs.touching[p])
      {
        pairs.touching[p] = 0;
        pairs.history[p] = ContactHistory{};
        pair_results_[p] = PairResult{};
      }
      continue;
    }
    if constexpr (!PairLaw::acts_apart)
      pairs.touching[p] = 1; // in reach is in touch
    const double rsum = ri + radius[j];
    const double dist = std::sqrt(dist2);
    ContactGeometry g;
    g.normal = d / dist;
    g.overlap = rsum - dist;
    const Vec3 arm_i = -(ri - 0.5 * g.overlap) * g.normal;
    const Vec3 arm_j = (radius[j] - 0.5 * g.overlap) * g.normal;
    g.relative_velocity = v[i] + w[i].cross(arm_i) - v[j] - w[j].cross(arm_j);
    g.relative_spin = w[i] - w[j];
    g.twist_spin = 0.5 * (w[i] + w[j]).dot(g.normal);
    const double inv_rsum = 1.0 / rsum; // shared by R_eff and k_n = pi r^2 E* / (R1 + R2)
    g.effective_radius = ri * radius[j] * inv_rsum;
    if constexpr (PairLaw::needs_effective_mass)
      g.effective_mass = 1.0 / (sv.inv_mass[i] + sv.inv_mass[j]);
    else
      g.effective_mass = 0.0;
    if constexpr (PairLaw::needs_rolling_inertia)
      g.rolling_inertia = 1.0 / (1.0 / rolling_inertia(i) + 1.0 / rolling_inertia(j));
    g.normal_stiffness = stiffness.normal_particle_particle(ri, radius[j], inv_rsum);
    g.shear_stiffness = stiffness.shear(g.normal_stiffness);
    g.dt = settings_.time_step;
    const ContactResult c = law(g, pairs.history[p]);
    // A cohesive law also acts across a gap while its bridge holds; a pair in reach without one
    // is apart (the law has already left its history zero).
    if constexpr (PairLaw::acts_apart)
      pairs.touching[p] = g.overlap > 0.0 || !pairs.history[p].is_zero();
    force_i += c.force;
    torque_i += arm_i.cross(c.force) + c.moment;
    PairResult& out = pair_results_[p];
    out.force = c.force;
    out.torque_j = arm_j.cross(-c.force) - c.moment;
    out.normal_force = c.normal_force;
  }
  sv.force[i] = force_i;
  sv.torque[i] = torque_i;
}

sweep_avx2::Arrays Simulation::sweep_pair_arrays(const SphereView& sv)
{
  // The kernel reads the engine's arrays as doubles.
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  static_assert(sizeof(ContactHistory) == 7 * sizeof(double));
  static_assert(sizeof(PairResult) == 7 * sizeof(double));
  ContactTable& pairs = state_.contacts.pairs;
  return {reinterpret_cast<const double*>(sv.position),
          reinterpret_cast<const double*>(sv.velocity),
          reinterpret_cast<const double*>(sv.spin),
          state_.spheres.radius.data(),
          pairs.begin.data(),
          pairs.other.data(),
          pairs.touching.data(),
          reinterpret_cast<double*>(pairs.history.data()),
          reinterpret_cast<double*>(pair_results_.data()),
          reinterpret_cast<double*>(sv.force),
          reinterpret_cast<double*>(sv.torque)};
}

sweep_avx2::MotionArrays Simulation::sweep_motion_arrays()
{
  Bodies& b = state_.bodies;
  auto flat = [](std::vector<Vec3>& a) { return reinterpret_cast<double*>(a.data()); };
  return {flat(b.position), flat(b.velocity), flat(b.spin),
          flat(b.force),    flat(b.torque),   b.inv_inertial_mass.data(),
          flat(b.inv_inertial_moment)};
}

template <class PairLaw>
std::size_t Simulation::sum_own_pairs_block(std::size_t first, std::size_t end, const PairLaw& law,
                                            const SphereView& sv, const sweep_avx2::Arrays& arrays)
{
  if (!vector_kernels())
  {
    sum_own_pairs(first, law, sv);
    return first + 1;
  }
  if constexpr (vector_kernel_law<PairLaw>)
  {
    const auto& begin = state_.contacts.pairs.begin;
    std::size_t last = first;
    while (last < end && last - first < block_spheres &&
           begin[last + 1] - begin[first] <= sweep_avx2::max_block_pairs)
      ++last;
    if (last > first)
    {
      const sweep_avx2::RollingLinearLaw numbers{
        settings_.stiffness.emod, settings_.stiffness.stiffness_ratio, law.tangential.friction,
        law.rolling.rolling_friction, settings_.time_step};
      if (kernels_ == KernelSet::avx512)
        sweep_avx512::sum_own_pairs(arrays, numbers, first, last);
      else
        sweep_avx2::sum_own_pairs(arrays, numbers, first, last);
      return last;
    }
  }
  const std::size_t last = std::min(end, first + block_spheres);
  for (std::size_t k = first; k < last; ++k)
    sum_own_pairs(k, law, sv);
  return last;
}

[[gnu::always_inline]] inline void Simulation::add_partner_pairs(std::size_t i, Vec3& force, Vec3& torque) const
{
  // sum_own_pairs left the sums over i's own pairs; add the pairs in which i is the partner
  // (zero results for pairs apart: no branch to mispredict).
  const NeighbourList& nl = neighbours_;
  for (std::uint32_t q = nl.incoming_begin[i]; q < nl.incoming_begin[i + 1]; ++q)
  {
    const PairResult& r = pair_results_[nl.incoming_pair[q]];
    force -= r.force;
    torque += r.torque_j;
  }
}

template <class WallLaw>
[[gnu::always_inline]] inline void Simulation::sum_partner_and_wall_contacts(std::size_t i, const WallLaw& law,
                                                                            const SphereView& sv, Vec3& force,
                                                                            Vec3& torque)
{
  // Inlined into the sweeps, with the walls out of line: most spheres have no wall candidate,
  // and the wall code's frame and branches cost them 3-4 % (docs/engine_loop.md).
  Vec3 f = sv.force[i];
  Vec3 t = sv.torque[i];
  add_partner_pairs(i, f, t);
  if (has_wall_candidates(i))
    add_wall_contacts(i, law, sv, f, t);
  force = f;
  torque = t;
}

template <class WallLaw>
[[gnu::flatten, gnu::noinline]] void Simulation::add_wall_contacts(std::size_t i, const WallLaw& law,
                                                                   const SphereView& sv, Vec3& f, Vec3& t)
{
  ContactTable& wall_table = state_.contacts.walls;
  const Vec3* x = sv.position;
  const Vec3* v = sv.velocity;
  const Vec3* w = sv.spin;
  const double dt = settings_.time_step;
  const double ri = state_.spheres.radius[i];
  // The walls the sphere overlaps, then the seams between walls sorted out (engine/wall_seams.hpp),
  // then their forces, in candidate order.
  WallTouch touches[max_wall_touches];
  std::uint32_t touch_entry[max_wall_touches];
  int count = 0;
  for (std::uint32_t e = wall_table.begin[i]; e < wall_table.begin[i + 1]; ++e)
  {
    const std::uint32_t wi = wall_table.other[e];
    bool on_face = false;
    const Vec3 point = state_.walls[wi].closest_point(x[i], on_face);
    if ((x[i] - point).squaredNorm() < ri * ri)
    {
      touches[count] = WallTouch{wi, point, on_face, true};
      touch_entry[count++] = e;
    }
    else
      clear_wall_contact(e);
  }
  if (count > 1)
    drop_seam_contacts(touches, count, state_.walls, 1e-9 * ri);
  for (int k = 0; k < count; ++k)
  {
    const std::uint32_t e = touch_entry[k];
    if (!touches[k].keep)
    {
      clear_wall_contact(e);
      continue;
    }
    const std::uint32_t wi = touches[k].wall;
    const Wall& wall = state_.walls[wi];
    const Vec3 d = x[i] - touches[k].point;
    const double dist2 = d.squaredNorm();
    wall_table.touching[e] = 1;
    const double dist = std::sqrt(dist2);
    ContactGeometry g;
    // A centre exactly on the wall plane has no closest-point direction: use the face normal.
    g.normal = dist > 0.0 ? Vec3(d / dist) : wall_normals_[wi];
    g.overlap = ri - dist;
    const Vec3 arm = -(ri - 0.5 * g.overlap) * g.normal;
    g.relative_velocity = v[i] + w[i].cross(arm) - wall.velocity;
    g.relative_spin = w[i];
    g.twist_spin = 0.5 * w[i].dot(g.normal);
    g.effective_radius = ri;
    if constexpr (WallLaw::needs_effective_mass)
      g.effective_mass = 1.0 / sv.inv_mass[i];
    else
      g.effective_mass = 0.0;
    if constexpr (WallLaw::needs_rolling_inertia)
      g.rolling_inertia = rolling_inertia(i);
    g.normal_stiffness = settings_.stiffness.normal_particle_wall(ri);
    g.shear_stiffness = settings_.stiffness.shear(g.normal_stiffness);
    g.dt = dt;
    const ContactResult c = law(g, wall_table.history[e]);
    wall_results_[e] = WallResult{c.force, c.normal_force, g.normal_stiffness};
    f += c.force;
    t += arm.cross(c.force) + c.moment;
  }
}

template <class WallLaw>
[[gnu::always_inline]] inline void Simulation::complete_forces(std::size_t i, const WallLaw& law,
                                                              const SphereView& sv)
{
  // A lone sphere: sphere i is body i.
  Bodies& bodies = state_.bodies;
  Vec3 f, t;
  sum_partner_and_wall_contacts(i, law, sv, f, t);
  f += bodies.mass[i] * settings_.gravity;
  bodies.force[i] = f;
  bodies.torque[i] = t;
}

template <class WallLaw>
[[gnu::flatten]] void Simulation::move_particle(std::size_t i, const WallLaw& law,
                                                const SphereView& sv, double& max_move2)
{
  complete_forces(i, law, sv);
  move_sphere(i, max_move2);
}

void Simulation::move_sphere(std::size_t i, double& max_move2)
{
  Bodies& bodies = state_.bodies;
  auto& x = bodies.position;
  auto& v = bodies.velocity;
  auto& w = bodies.spin;
  const double dt = settings_.time_step;
  const double alpha = settings_.local_damping;
  const Vec3& f = bodies.force[i];
  const Vec3& t = bodies.torque[i];
  // Central difference: v(t + dt/2) = v(t - dt/2) + a dt, x(t + dt) = x(t) + v(t + dt/2) dt.
  // A lone sphere's inertia is isotropic: one principal moment serves all axes.
  // (sweep_avx2::move_spheres does the same for four spheres at a time.)
  v[i] += damped(f, v[i], alpha) * (bodies.inv_inertial_mass[i] * dt);
  w[i] += damped(t, w[i], alpha) * (bodies.inv_inertial_moment[i].x() * dt);
  x[i] += v[i] * dt;
  track_move(i, max_move2);
}

void Simulation::track_move(std::size_t i, double& max_move2) const
{
  max_move2 = std::max(max_move2, (state_.bodies.position[i] - neighbours_.position_at_build(i)).squaredNorm());
}

template <class PairLaw, class WallLaw>
void Simulation::compute_and_move_clumps(const PairLaw& pair_law, const WallLaw& wall_law)
{
  // Three passes, each over its own items, so every sum keeps a fixed order for any thread count:
  // members' own pairs, members' partner and wall contacts (the partner's side of every pair is
  // written by the first pass), then the bodies.
  const SphereView sv = sphere_view();
  const sweep_avx2::Arrays arrays = sweep_pair_arrays(sv);
  const std::size_t n = state_.spheres.size();
  pool_->parallel_for(n,
                      [&](std::size_t begin, std::size_t end, unsigned)
                      {
                        for (std::size_t i = begin; i < end;)
                          i = sum_own_pairs_block(i, end, pair_law, sv, arrays);
                      });
  pool_->parallel_for(n,
                      [&](std::size_t begin, std::size_t end, unsigned)
                      {
                        for (std::size_t i = begin; i < end; ++i)
                          sum_partner_and_wall_contacts(i, wall_law, sv, sphere_force_[i], sphere_torque_[i]);
                      });
  pool_->parallel_for(state_.bodies.size(),
                      [&](std::size_t begin, std::size_t end, unsigned)
                      {
                        for (std::size_t b = begin; b < end; ++b)
                          move_clump(b);
                      });
  // For the next step's contacts and its rebuild test, and for what is read between steps.
  derive_member_kinematics(true);
}

void Simulation::move_clump(std::size_t b)
{
  Bodies& bodies = state_.bodies;
  const double dt = settings_.time_step;
  const double alpha = settings_.local_damping;
  Vec3 f = Vec3::Zero();
  Vec3 t = Vec3::Zero();
  for (std::uint32_t s = body_first_[b]; s < body_first_[b + 1]; ++s)
  {
    f += sphere_force_[s];
    t += sphere_torque_[s] + (sphere_position_[s] - bodies.position[b]).cross(sphere_force_[s]);
  }
  f += bodies.mass[b] * settings_.gravity;
  bodies.force[b] = f;
  bodies.torque[b] = t;
  // Translation as a sphere's; rotation with the angular momentum at the half steps. PFC's local
  // damping acts on each component of the force and of the torque against the motion.
  bodies.velocity[b] += damped(f, bodies.velocity[b], alpha) * (bodies.inv_inertial_mass[b] * dt);
  const RotationStep turn =
    rotate_rigid_body(bodies.orientation[b], bodies.angular_momentum[b],
                      damped(t, bodies.spin[b], alpha), bodies.inv_inertial_moment[b], dt);
  bodies.orientation[b] = turn.orientation;
  bodies.angular_momentum[b] = turn.angular_momentum;
  bodies.spin[b] = turn.spin;
  bodies.position[b] += bodies.velocity[b] * dt;
}

void Simulation::clear_wall_contact(std::uint32_t entry)
{
  ContactTable& wall_table = state_.contacts.walls;
  wall_table.history[entry] = ContactHistory{};
  wall_table.touching[entry] = 0;
  wall_results_[entry] = WallResult{};
}

double Simulation::bridge_pull(std::size_t i, std::size_t j, double overlap,
                               ContactHistory history) const
{
  // The cohesion slot evaluated as the force loop does, on a copy: reading must not form or
  // break a bridge.
  ContactGeometry g;
  g.overlap = overlap;
  const double ri = state_.spheres.radius[i], rj = state_.spheres.radius[j];
  g.effective_radius = ri * rj / (ri + rj);
  return std::visit([&](const auto& cohesion) { return cohesion.pull(g, history); },
                    particle_law_.cohesion);
}

double Simulation::rolling_inertia(std::size_t i) const
{
  // I + m r^2 of a lone sphere, with the inertial (density-scaled) mass and moment.
  if (clumps_)
    return sphere_rolling_inertia_[i];
  const Bodies& b = state_.bodies;
  const double r = state_.spheres.radius[i];
  return 1.0 / b.inv_inertial_moment[i].x() + r * r / b.inv_inertial_mass[i];
}

void Simulation::begin_wall_sums()
{
  for (Wall& w : state_.walls)
  {
    w.force = Vec3::Zero();
    w.stiffness_sum = 0.0;
    w.contact_count = 0;
  }
}

void Simulation::add_wall_results(std::size_t first, std::size_t last)
{
  const ContactTable& wall_table = state_.contacts.walls;
  for (std::size_t e = first; e < last; ++e)
  {
    const WallResult& r = wall_results_[e];
    if (r.normal_stiffness == 0.0)
      continue;
    Wall& w = state_.walls[wall_table.other[e]];
    w.force -= r.force;
    w.stiffness_sum += r.normal_stiffness;
    ++w.contact_count;
  }
}

void Simulation::move_walls()
{
  for (Wall& w : state_.walls)
    w.origin += w.velocity * settings_.time_step;
}

ContactStatistics Simulation::contact_statistics() const
{
  ContactStatistics s;
  double force_sum = 0.0;
  const ContactTable& pairs = state_.contacts.pairs;
  // Grains in contact press on each other (F_n > 0); a liquid bridge across a gap is not a contact.
  // Two clumps touching through several member pairs are one contact of the grains.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> body_pairs;
  const auto& body = state_.spheres.body;
  for (std::size_t i = 0; i < state_.spheres.size(); ++i)
    for (std::uint32_t p = pairs.begin[i]; p < pairs.begin[i + 1]; ++p)
      if (pairs.touching[p] && pair_results_[p].normal_force > 0.0)
      {
        ++s.particle_contacts;
        force_sum += pair_results_[p].force.norm();
        if (clumps_)
          body_pairs.emplace_back(std::minmax(body[i], body[pairs.other[p]]));
      }
      else if (pairs.touching[p])
        ++s.bridges_across_gap;
  if (clumps_)
  {
    std::sort(body_pairs.begin(), body_pairs.end());
    s.body_contacts = std::unique(body_pairs.begin(), body_pairs.end()) - body_pairs.begin();
  }
  else
    s.body_contacts = s.particle_contacts;
  for (const WallResult& r : wall_results_)
    if (r.normal_stiffness > 0.0)
    {
      ++s.wall_contacts;
      force_sum += r.force.norm();
    }
  const auto contacts = s.particle_contacts + s.wall_contacts;
  s.mean_contact_force = contacts ? force_sum / double(contacts) : 0.0;
  double unbalanced = 0.0;
  for (const Vec3& f : state_.bodies.force)
    unbalanced += f.norm();
  const std::size_t n = state_.bodies.size();
  s.mean_unbalanced_force = n ? unbalanced / double(n) : 0.0;
  return s;
}

EnergyBudget Simulation::energy() const
{
  EnergyBudget e;
  const Bodies& b = state_.bodies;
  for (std::size_t i = 0; i < b.size(); ++i)
  {
    // A clump turns about its principal axes: (1/2) sum I_k w_k^2 in the body frame.
    const double rotational =
      clumps_ ? (b.orientation[i].conjugate() * b.spin[i]).cwiseAbs2().dot(b.inertia[i])
              : b.inertia[i].x() * b.spin[i].squaredNorm();
    e.kinetic += 0.5 * b.mass[i] * b.velocity[i].squaredNorm() + 0.5 * rotational;
    e.gravitational -= b.mass[i] * settings_.gravity.dot(b.position[i]);
  }
  // Spring energies: F_n^2 / 2k_n + |F_s|^2 / 2k_s + |M_r|^2 / 2k_r.
  auto spring = [](double fn, const ContactHistory& h, double kn, double ks, double reff)
  {
    const double kr = ks * reff * reff;
    return 0.5 * fn * fn / kn + 0.5 * h.shear_force.squaredNorm() / ks +
           (kr > 0.0 ? 0.5 * h.rolling_moment.squaredNorm() / kr : 0.0);
  };
  const ContactTable& pairs = state_.contacts.pairs;
  const ContactTable& wall_table = state_.contacts.walls;
  const auto& radius = state_.spheres.radius;
  const ContactStiffness& k = settings_.stiffness;
  for (std::size_t i = 0; i < radius.size(); ++i)
  {
    for (std::uint32_t q = pairs.begin[i]; q < pairs.begin[i + 1]; ++q)
    {
      if (!pairs.touching[q])
        continue;
      const std::uint32_t j = pairs.other[q];
      const double kn = k.normal_particle_particle(radius[i], radius[j]);
      const double reff = radius[i] * radius[j] / (radius[i] + radius[j]);
      e.elastic += spring(pair_results_[q].normal_force, pairs.history[q], kn, k.shear(kn), reff);
    }
    for (std::uint32_t q = wall_table.begin[i]; q < wall_table.begin[i + 1]; ++q)
    {
      if (wall_results_[q].normal_stiffness <= 0.0)
        continue;
      const double kn = wall_results_[q].normal_stiffness;
      e.elastic += spring(wall_results_[q].normal_force, wall_table.history[q], kn, k.shear(kn), radius[i]);
    }
  }
  return e;
}

std::size_t Simulation::memory_bytes() const
{
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t total = 0;
  state_.bodies.for_each_field([&](const char*, const char*, const auto& a) { total += bytes(a); });
  state_.spheres.for_each_field([&](const char*, const char*, const auto& a) { total += bytes(a); });
  for (const ContactTable* t : {&state_.contacts.pairs, &state_.contacts.walls})
    total += bytes(t->begin) + bytes(t->other) + bytes(t->history) + bytes(t->touching);
  for (const auto* a : {&sphere_position_, &sphere_velocity_, &sphere_spin_, &sphere_force_, &sphere_torque_})
    total += bytes(*a);
  total += bytes(sphere_inv_mass_) + bytes(sphere_rolling_inertia_) + bytes(body_first_);
  return total + neighbours_.memory_bytes() + bytes(pair_results_) + bytes(wall_results_) +
         bytes(tail_start_) + bytes(head_end_);
}

double Simulation::max_speed() const
{
  // A clump's members also move by its spin: the fastest member is what a blow-up shows in.
  double m = 0.0;
  for (const Vec3& v : clumps_ ? sphere_velocity_ : state_.bodies.velocity)
    m = std::max(m, v.squaredNorm());
  return std::sqrt(m);
}

void Simulation::check_health(const Vec3& lower, const Vec3& upper) const
{
  const Bodies& b = state_.bodies;
  const Spheres& spheres = state_.spheres;
  const std::vector<Vec3>& position = sphere_positions();
  for (std::size_t i = 0; i < spheres.size(); ++i)
  {
    const Vec3& x = position[i];
    const double r = spheres.radius[i];
    const std::uint32_t body = spheres.body[i];
    if (!x.allFinite() || !b.velocity[body].allFinite() || !b.spin[body].allFinite())
      throw SimulationError(fmt::format(
        "the simulation diverged at step {} (t = {:.6g} s): particle {} has a non-finite position "
        "or velocity. The time step {:.3g} s is probably too large for the contact stiffness "
        "(k_n up to {:.3g} N/m); lower solver.safety_factor or solver.time_step",
        state_.step, state_.time, spheres.id[i], settings_.time_step,
        settings_.stiffness.normal_particle_wall(r)));
    if ((x.array() < lower.array()).any() || (x.array() > upper.array()).any())
      throw SimulationError(fmt::format(
        "particle {} escaped the box at step {} (t = {:.6g} s): position ({:.4g}, {:.4g}, {:.4g}) m "
        "is outside ({:.4g}..{:.4g}, {:.4g}..{:.4g}, {:.4g}..{:.4g}) m. Either the time step "
        "{:.3g} s is too large for k_n = {:.3g} N/m, or the walls leave an opening (check "
        "box.gap_wall_length and box.upper_extension)",
        spheres.id[i], state_.step, state_.time, x.x(), x.y(), x.z(), lower.x(), upper.x(),
        lower.y(), upper.y(), lower.z(), upper.z(), settings_.time_step,
        settings_.stiffness.normal_particle_wall(r)));
  }
}

void Simulation::fill_snapshot(Snapshot& s, const std::vector<Vec3>& reference_by_id) const
{
  const Spheres& spheres = state_.spheres;
  const std::vector<Vec3>& position = sphere_positions();
  const std::size_t n = spheres.size();
  s.step = state_.step;
  s.time = state_.time;
  s.id.assign(spheres.id.begin(), spheres.id.end());
  s.position = position;
  s.radius = spheres.radius;
  s.velocity = clumps_ ? sphere_velocity_ : state_.bodies.velocity;
  s.spin = clumps_ ? sphere_spin_ : state_.bodies.spin;
  s.grain.clear();
  if (clumps_)
    for (std::size_t i = 0; i < n; ++i)
      s.grain.push_back(spheres.id[body_first_[spheres.body[i]]]);
  s.displacement.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const SphereId id = spheres.id[i];
    s.displacement[i] =
      id < reference_by_id.size() ? Vec3(position[i] - reference_by_id[id]) : Vec3::Zero();
  }

  const ContactTable& pairs = state_.contacts.pairs;
  s.contact_pair.clear();
  s.contact_point.clear();
  s.contact_normal.clear();
  s.normal_force.clear();
  s.shear_force.clear();
  s.rolling_moment.clear();
  s.bridge_force.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t q = pairs.begin[i]; q < pairs.begin[i + 1]; ++q)
    {
      if (!pairs.touching[q])
        continue;
      const PairResult& r = pair_results_[q];
      const std::uint32_t j = pairs.other[q];
      const Vec3 d = position[i] - position[j];
      const double dist = d.norm();
      const Vec3 normal = d / dist;
      const double overlap = spheres.radius[i] + spheres.radius[j] - dist;
      s.contact_pair.push_back({std::int32_t(i), std::int32_t(j)});
      s.contact_normal.push_back(normal);
      s.contact_point.push_back(position[j] + (spheres.radius[j] - 0.5 * overlap) * normal);
      s.normal_force.push_back(r.normal_force);
      s.shear_force.push_back(pairs.history[q].shear_force);
      s.rolling_moment.push_back(pairs.history[q].rolling_moment);
      s.bridge_force.push_back(bridge_pull(i, j, overlap, pairs.history[q]));
    }
  const ContactTable& wall_table = state_.contacts.walls;
  s.wall_contact.clear();
  s.wall_normal_force.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t q = wall_table.begin[i]; q < wall_table.begin[i + 1]; ++q)
      if (wall_results_[q].normal_stiffness > 0.0)
      {
        s.wall_contact.push_back({std::int32_t(i), std::int32_t(wall_table.other[q])});
        s.wall_normal_force.push_back(wall_results_[q].normal_force);
      }
  s.walls.clear();
  for (const Wall& w : state_.walls)
    s.walls.push_back(w.geometry());
}
} // namespace shearbox

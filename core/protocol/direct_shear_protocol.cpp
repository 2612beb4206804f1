#include "protocol/direct_shear_protocol.hpp"

#include "io/contact_law_config.hpp"
#include "integrate/time_step.hpp"
#include "protocol/specimen_generator.hpp"
#include "util/error.hpp"
#include "util/iso_time.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <ctime>

namespace shearbox
{
namespace
{
constexpr double expansion_start = 0.6; ///< radius expansion starts at this fraction of the size
constexpr std::int64_t poll_interval = 200;     ///< steps between observer polls and checks
constexpr std::int64_t growth_interval = 10;    ///< steps between radius increments
/// Equilibration: first pressed to within 5 % of the target at the generation friction (the
/// densification knob), held for this many checks, then in equilibrium at the material friction.
constexpr double near_target = 0.05;
constexpr int pressed_hold = 5;
/// Porosity control: the share of the secant's friction step taken (see porosity_search_done).
constexpr double secant_share = 0.7;
/// Consolidation converges once the stress stays within tolerance this many checks in a row.
constexpr int tolerance_hold = 20;
/// The protocol's step counts (specimen.growth_steps, the holds, the step limits) and the servo's
/// gains are per step of this fraction of the undamped critical step (the default automatic step
/// until 2026-12-23; the default 0.75 runs at pace 2/3, as the surveys that chose it did):
/// a run at another step (a dashpot's lower limit, another safety factor) grows, presses and
/// shears its specimen at the same physical pace. In plain steps, radius expansion at a smaller
/// step grew the grains faster and packed them looser (x3, 160 kPa: porosity 0.474 at a sixth of
/// this step against 0.443), so a law that only lowers the step seemed to change the specimen.
constexpr double reference_safety_factor = 0.5;
/// A particle that moves this fraction of the smallest radius in one step is a sign of
/// divergence: contact detection assumes much smaller steps.
constexpr double step_motion_limit = 0.2;

bool distributed(const Parameters& p) { return p.text("specimen.method") == "distribute"; }

/// Size at which the spheres are placed, as a fraction of their full size.
double initial_radius_fraction(const Parameters& p) { return distributed(p) ? 1.0 : expansion_start; }

/// Height of the region the spheres are placed in: for radius expansion a loose cloud of the same
/// solid volume at the generation porosity; for "ball distribute" the box itself.
double generation_height(const Parameters& p)
{
  if (distributed(p))
    return p.real("box.height");
  return p.real("box.height") * (1.0 - p.real("specimen.porosity")) /
         (1.0 - p.real("specimen.generation_porosity"));
}

ShearBoxGeometry box_geometry(const Parameters& p)
{
  const double H = p.real("box.height");
  const double dmax = p.real("specimen.diameter_max") * p.real("specimen.scale");
  // The upper box must also enclose the taller generation cloud.
  const double extension = std::max(p.real("box.upper_extension"), generation_height(p) - H + dmax);
  return {p.real("box.length"), p.real("box.width"), H, extension, p.real("box.gap_wall_length")};
}

SpecimenSpec specimen_spec(const Parameters& p, const ShearBoxGeometry& box)
{
  const double scale = p.real("specimen.scale");
  SpecimenSpec spec;
  spec.diameter_min = p.real("specimen.diameter_min") * scale;
  spec.diameter_max = p.real("specimen.diameter_max") * scale;
  spec.distribution = p.text("specimen.size_distribution") == "mass" ? SizeDistribution::UniformByMass
                                                                       : SizeDistribution::UniformByNumber;
  spec.seed = std::uint64_t(p.integer("specimen.seed"));
  spec.upper = Vec3(box.length, box.width, generation_height(p));
  // The cloud's volume sets the particle count; use the nominal box for it.
  spec.porosity = 1.0 - (1.0 - p.real("specimen.porosity")) * box.height / spec.upper.z();
  spec.avoid_overlap = !distributed(p);
  if (p.text("specimen.grain_shape") == "clump")
  {
    spec.clump_spheres = int(p.integer("specimen.clump_spheres"));
    spec.clump_aspect_ratio = p.real("specimen.clump_aspect_ratio");
  }
  return spec;
}

SimulationSettings engine_settings(const Parameters& p)
{
  SimulationSettings settings;
  settings.stiffness = {p.real("material.emod"), p.real("material.stiffness_ratio")};
  settings.gravity = Vec3(0, 0, -p.real("solver.gravity"));
  settings.local_damping = p.real("material.local_damping");
  const double dmin = p.real("specimen.diameter_min") * p.real("specimen.scale");
  settings.skin = p.real("solver.skin") > 0 ? p.real("solver.skin") : 0.05 * dmin;
  settings.threads = unsigned(p.integer("solver.threads"));
  settings.neighbour_rebuild_interval = p.integer("solver.neighbour_rebuild_interval");
  return settings;
}

/// The material law with the generation friction in place of the material friction. The grains
/// are packed dry (no bridges) and wetted once packed, so every cohesion keeps one specimen.
ContactLaw generation_law(const Parameters& p, double friction)
{
  Parameters generation = p;
  generation.set("contact.cohesion", std::string("none"));
  generation.set("material.friction", friction);
  generation.set("material.rolling_friction", p.real("specimen.generation_rolling_friction"));
  return make_contact_law(generation, ContactKind::ParticleParticle);
}

/// Why a checkpoint cannot be continued as a run of its own parameters, or "". The file reader
/// checks that the state is a consistent one; this checks that it is this protocol's.
std::string checkpoint_problem(const RunCheckpoint& c, const ShearBox& box)
{
  const SimulationState& s = c.state;
  const ProtocolProgress& progress = c.progress;
  if (s.spheres.size() == 0)
    return "it holds no spheres";
  const bool clumps = c.parameters.text("specimen.grain_shape") == "clump";
  if (s.lone_spheres_only() == clumps)
    return clumps ? "its parameters make clumps but it holds lone spheres"
                  : "it holds bodies of several spheres, which its parameters do not make";
  if (s.walls.size() != box.walls.size())
    return fmt::format("it holds {} walls, the box of its parameters {}", s.walls.size(), box.walls.size());
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (s.walls[w].name != box.walls[w].name || s.walls[w].assembly != box.walls[w].assembly)
      return fmt::format("wall {} is '{}', the box's is '{}'", w, s.walls[w].name, box.walls[w].name);
  const RunInfo& info = c.result.info;
  if (!(info.time_step > 0.0 && info.critical_time_step > 0.0 &&
        info.time_step <= info.critical_time_step && std::isfinite(info.critical_time_step)))
    return fmt::format("its time step {} s is not between 0 and its critical step {} s", info.time_step,
                       info.critical_time_step);
  if (progress.full_radius_by_id.size() != s.next_sphere_id)
    return fmt::format("it holds {} full radii for {} sphere ids", progress.full_radius_by_id.size(),
                       s.next_sphere_id);
  for (SphereId id : s.spheres.id)
    if (!(std::isfinite(progress.full_radius_by_id[id]) && progress.full_radius_by_id[id] > 0.0))
      return fmt::format("sphere {} has the full radius {}", id, progress.full_radius_by_id[id]);
  const bool shearing = progress.stage == Stage::Shear && progress.stage_entered &&
                        progress.gap_opened >= c.parameters.real("box.gap");
  if (!(progress.gap_opened >= 0.0 && progress.gap_opened <= c.parameters.real("box.gap")) ||
      progress.escaped_grains < 0 || !(progress.escaped_volume >= 0.0) ||
      !(progress.upper_box_lift >= 0.0) || !std::isfinite(progress.upper_box_velocity))
    return "its gap opening, escaped-grain counts or floating upper box are out of range";
  if (shearing && progress.shear_reference_by_id.size() != s.next_sphere_id)
    return fmt::format("it is shearing but holds {} reference positions for {} sphere ids",
                       progress.shear_reference_by_id.size(), s.next_sphere_id);
  if (progress.stage_steps < 0 || progress.last_stage_record < 0 || progress.pressed_checks < 0 ||
      progress.in_tolerance < 0 || !std::isfinite(progress.servo_integral_velocity) ||
      !std::isfinite(progress.next_record) || !std::isfinite(progress.lower_box_origin_x) ||
      !std::isfinite(progress.cap_height_at_shear) ||
      !(progress.protocol_pace > 0.0 && std::isfinite(progress.protocol_pace)))
    return "its protocol counters are not counts or not finite";
  if (!std::is_sorted(progress.pending_snapshots.begin(), progress.pending_snapshots.end()))
    return "its pending snapshots are not in order";
  return {};
}

/// The test's servo at the protocol's pace: per step it relaxes 1 / pace of what it relaxes per
/// reference step and integrates over pace times as many steps, the same in physical time. At a
/// step above the reference it relaxes at most the whole error per step (more would overshoot).
StressServo test_servo(const Parameters& p, double pace)
{
  return {p.real("test.normal_stress"), std::min(1.0, p.real("test.servo_relaxation") / pace),
          p.real("test.servo_max_velocity"), p.real("test.servo_max_velocity"),
          double(p.integer("test.servo_integral_steps")) * pace};
}
} // namespace

DirectShearProtocol::DirectShearProtocol(const Parameters& parameters, RunObserver* observer,
                                         ShearBox box)
  : parameters_(parameters), observer_(observer), box_(std::move(box)),
    servo_(test_servo(parameters, 1.0))
{
}

DirectShearProtocol::DirectShearProtocol(const Parameters& parameters, RunObserver* observer)
  : DirectShearProtocol(parameters, observer, make_shear_box(box_geometry(parameters)))
{
  const Parameters& p = parameters_;
  p.validate();
  const SpecimenSpec spec = specimen_spec(p, box_.geometry);
  const double density = p.real("material.density");
  const double density_scale = p.real("solver.density_scale");
  const double fraction = initial_radius_fraction(p);
  SimulationState state = generate_specimen(spec, density, density_scale, fraction);
  // The spheres start small and grow to full size; the time step is set for full-size spheres
  // (their contacts are the stiffest).
  SimulationState full_size = state;
  progress_.full_radius_by_id.assign(state.next_sphere_id, 0.0);
  for (std::size_t s = 0; s < state.spheres.size(); ++s)
  {
    const double full = state.spheres.radius[s] / fraction;
    progress_.full_radius_by_id[state.spheres.id[s]] = full;
    if (state.lone_spheres_only())
      full_size.set_sphere_radius(s, full, density, density_scale);
  }
  if (!state.lone_spheres_only())
    full_size.scale_bodies(std::vector<double>(state.bodies.size(), 1.0 / fraction));

  SimulationSettings settings = engine_settings(p);
  const TimeStepEstimate estimate =
    estimate_time_step(full_size, settings.stiffness, dashpot_ratios(p));
  const TimeStepEstimate undamped = estimate_time_step(full_size, settings.stiffness);
  const double requested = p.real("solver.time_step");
  if (requested > estimate.critical)
    throw ConfigError(fmt::format(
      "solver.time_step = {:.3g} s is above the critical time step {:.3g} s for k_n = {:.3g} N/m "
      "and particle mass {:.3g} kg; use at most {:.3g} s, or 0 for the automatic step",
      requested, estimate.critical, estimate.stiffest_normal, estimate.lightest_mass,
      estimate.critical));
  settings.time_step = requested > 0 ? requested : p.real("solver.safety_factor") * estimate.critical;
  progress_.protocol_pace = reference_safety_factor * undamped.critical / settings.time_step;

  state.walls = box_.walls;
  simulation_ = std::make_unique<Simulation>(std::move(state),
                                             make_contact_law(p, ContactKind::ParticleParticle),
                                             make_contact_law(p, ContactKind::ParticleWall), settings);

  result_.parameters = parameters_;
  result_.info.shearbox_version = SHEARBOX_VERSION;
  result_.info.particle_count = std::int64_t(simulation_->spheres().size());
  result_.info.time_step = settings.time_step;
  result_.info.critical_time_step = estimate.critical;
  result_.info.density_scale = density_scale;
  result_.info.solid_volume = solid_volume();
  result_.info.threads = simulation_->thread_count();
  progress_.pending_snapshots = p.real_list("test.snapshot_displacements");
  std::sort(progress_.pending_snapshots.begin(), progress_.pending_snapshots.end());
  progress_.generation_friction = p.real("specimen.generation_friction");
  announce();
}

DirectShearProtocol::DirectShearProtocol(RunCheckpoint checkpoint, RunObserver* observer)
  : DirectShearProtocol(checkpoint.parameters, observer,
                        make_shear_box(box_geometry(checkpoint.parameters)))
{
  const Parameters& p = parameters_;
  p.validate();
  if (const std::string problem = checkpoint_problem(checkpoint, box_); !problem.empty())
    throw ResultsFileError("the checkpoint does not fit a run of its own parameters: " + problem);
  SimulationSettings settings = engine_settings(p);
  settings.time_step = checkpoint.result.info.time_step;
  simulation_ = std::make_unique<Simulation>(std::move(checkpoint.state),
                                             make_contact_law(p, ContactKind::ParticleParticle),
                                             make_contact_law(p, ContactKind::ParticleWall), settings);
  // A contact with history that the lists cannot reach would be lost without a word.
  if (simulation_->neighbours().dropped_with_state() != 0)
    throw ResultsFileError(fmt::format(
      "the checkpoint does not fit a run of its own parameters: {} of its contacts are out of reach",
      simulation_->neighbours().dropped_with_state()));
  progress_ = std::move(checkpoint.progress);
  if (progress_.generation_friction < 0.0) // a checkpoint from before the porosity control
    progress_.generation_friction = p.real("specimen.generation_friction");
  result_ = std::move(checkpoint.result);
  result_.info.threads = simulation_->thread_count();
  wall_seconds_before_ = result_.info.wall_seconds;
  apply_stage_settings();
  announce();
}

void DirectShearProtocol::announce() const
{
  if (!observer_)
    return;
  const Parameters& p = parameters_;
  const double scale = p.real("specimen.scale");
  const RunInfo& info = result_.info;
  observer_->on_message(fmt::format(
    "{} particles (D {:.4g}-{:.4g} mm, {} distribution), time step {:.3g} s = {:.2f} x critical "
    "{:.3g} s, {} threads",
    simulation_->spheres().size(), p.real("specimen.diameter_min") * scale * 1e3,
    p.real("specimen.diameter_max") * scale * 1e3,
    p.text("specimen.size_distribution") == "mass" ? "by mass" : "by number", info.time_step,
    info.time_step / info.critical_time_step, info.critical_time_step, simulation_->thread_count()));
  if (progress_.protocol_pace != 1.0)
    observer_->on_message(fmt::format(
      "the preparation and the servo count {:.3g} steps for each step at the reference step {:.3g} s "
      "(0.5 x the undamped critical step), so the test keeps its physical pace",
      progress_.protocol_pace, progress_.protocol_pace * info.time_step));
  if (info.density_scale != 1.0)
    observer_->on_message(fmt::format(
      "DENSITY SCALING is on: inertial masses are x{:g} (gravity uses the real mass); dynamic "
      "effects are exaggerated, check that results are quasi-static",
      info.density_scale));
}

void DirectShearProtocol::check_servo_held()
{
  // 5 %, the report's bound too (there about the run's mean): a curve sheared at another normal
  // stress is no test at the one asked for. The usual cause is the cap's speed limit: a dilating
  // specimen needs the cap to rise at the shear velocity times the dilation rate.
  const double target = parameters_.real("test.normal_stress");
  const CurvePoint* worst = nullptr;
  double departure = 0.0;
  for (const CurvePoint& c : result_.curve)
    if (c.stage == int(Stage::Shear) && std::abs(c.normal_stress - target) / target > departure)
    {
      departure = std::abs(c.normal_stress - target) / target;
      worst = &c;
    }
  if (!worst || departure <= 0.05)
    return;
  const double shear = parameters_.real("test.shear_velocity"), cap = parameters_.real("test.servo_max_velocity");
  warn(fmt::format("the servo did not hold sigma_n in shear: {:.4g} kPa at {:.2f} mm, {:.0f} % from the target {:.4g} "
                   "kPa{}",
                   worst->normal_stress / 1e3, 1e3 * worst->shear_displacement, 100.0 * departure, target / 1e3,
                   shear >= 0.5 * cap
                     ? fmt::format("; the cap rises no faster than test.servo_max_velocity = {:g} m/s, so at "
                                   "test.shear_velocity = {:g} m/s it cannot follow a dilation steeper than {:.2f} mm "
                                   "per mm: shear slower or raise the limit",
                                   cap, shear, cap / shear)
                     : ""));
}

void DirectShearProtocol::warn(const std::string& text)
{
  std::string& kept = result_.info.warnings;
  kept += (kept.empty() ? "" : "\n") + text;
  if (observer_)
    observer_->on_message("warning: " + text);
}

double DirectShearProtocol::solid_volume() const
{
  const Spheres& spheres = simulation_->spheres();
  double v = 0.0;
  if (!simulation_->has_clumps())
  {
    for (SphereId id : spheres.id)
      v += sphere_volume(progress_.full_radius_by_id[id]);
    return v;
  }
  // A clump's members overlap: its volume is its mass's, grown to full size.
  const Bodies& bodies = simulation_->bodies();
  const std::vector<std::uint32_t>& first = simulation_->first_sphere_of_body();
  const double density = parameters_.real("material.density");
  for (std::size_t b = 0; b < bodies.size(); ++b)
  {
    const std::uint32_t s = first[b];
    const double growth = progress_.full_radius_by_id[spheres.id[s]] / spheres.radius[s];
    v += bodies.mass[b] / density * growth * growth * growth;
  }
  return v;
}

RunCheckpoint DirectShearProtocol::checkpoint() const
{
  RunCheckpoint c{parameters_, simulation_->state(), progress_, result_};
  c.result.info.wall_seconds = wall_seconds();
  c.result.info.steps = simulation_->step_count();
  return c;
}

RunResult DirectShearProtocol::run(const RunLimit& limit)
{
  started_ = last_report_ = std::chrono::steady_clock::now();
  last_report_step_ = simulation_->step_count();
  std::string paused;
  Stage last_stage = progress_.stage; // the stage the last steps ran in
  try
  {
    while (!progress_.finished)
    {
      const Stage stage = last_stage = progress_.stage;
      if (!run_stage(limit))
        break;
      if (limit.after_stage == stage && !progress_.finished)
      {
        paused = fmt::format("paused: after {}", stage_name(stage));
        break;
      }
    }
  }
  catch (const SimulationError& e)
  {
    finish_info(std::string("failed: ") + e.what());
    throw;
  }
  if (!progress_.finished && !stopped_ && paused.empty())
    paused = fmt::format("paused: at step {}", simulation_->step_count());
  finish_info(progress_.finished ? "complete" : stopped_ ? "interrupted" : paused);
  // A later run() continues the clock from here.
  wall_seconds_before_ = result_.info.wall_seconds;
  started_ = {};
  report(true);
  if (progress_.finished)
  {
    record();
    return result_;
  }
  // A run that continues later must not record here (an uninterrupted run would not); what it
  // hands back ends with the state it stopped in, unless the last point already shows it.
  RunResult so_far = result_;
  if (so_far.curve.empty() || so_far.curve.back().step != simulation_->step_count())
  {
    so_far.curve.push_back(measure());
    so_far.curve.back().stage = int(last_stage); // paused after a stage: not the next one yet
  }
  return so_far;
}

double DirectShearProtocol::wall_seconds() const
{
  const bool running = started_ != std::chrono::steady_clock::time_point{};
  return wall_seconds_before_ +
         (running ? std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() : 0.0);
}

void DirectShearProtocol::finish_info(const std::string& status)
{
  result_.info.status = status;
  result_.info.wall_seconds = wall_seconds();
  result_.info.steps = simulation_->step_count();
  result_.info.created = iso_time_now();
}

void DirectShearProtocol::apply_stage_settings()
{
  const Parameters& p = parameters_;
  Simulation& sim = *simulation_;
  const Vec3 gravity(0, 0, -p.real("solver.gravity"));
  servo_ = test_servo(p, progress_.protocol_pace);
  switch (progress_.stage)
  {
    case Stage::Generation:
      // Radius expansion without gravity: growing under gravity, the spheres would first settle
      // into a bed that then has to expand as a whole, fast enough to launch its top layer.
      sim.set_particle_law(generation_law(p, progress_.generation_friction));
      sim.set_gravity(Vec3::Zero());
      break;
    case Stage::Equilibration:
      // The cap comes down at most at the deposition velocity while the cloud settles.
      servo_.max_velocity = servo_.approach_velocity = p.real("specimen.deposition_velocity");
      servo_.integral_steps = 0.0; // the cap comes down as fast as allowed: nothing to remember
      sim.set_particle_law(progress_.pressed_checks < paced(pressed_hold)
                             ? generation_law(p, progress_.generation_friction)
                             : make_contact_law(p, ContactKind::ParticleParticle));
      sim.set_gravity(gravity);
      break;
    case Stage::Consolidation:
    case Stage::Shear:
      sim.set_particle_law(make_contact_law(p, ContactKind::ParticleParticle));
      sim.set_gravity(gravity);
      break;
  }
}

void DirectShearProtocol::enter_stage()
{
  Simulation& sim = *simulation_;
  progress_.stage_entered = true;
  apply_stage_settings();
  switch (progress_.stage)
  {
    case Stage::Generation:
    {
      // Radius expansion in a cloud looser than any jammed packing, with the cap held above it:
      // the spheres only push their neighbours aside and no collective motion is needed.
      Wall& cap = sim.walls()[box_.cap];
      cap.origin.z() = generation_height(parameters_);
      cap.velocity = Vec3::Zero();
      record();
      break;
    }
    case Stage::Equilibration:
      break;
    case Stage::Consolidation:
      progress_.servo_integral_velocity = 0.0;
      break;
    case Stage::Shear:
      progress_.lower_box_origin_x = sim.walls()[0].origin.x();
      // With a box.gap the upper frame is lifted first, chunk by chunk (open_gap_chunk).
      if (!(parameters_.real("box.gap") > 0.0))
        start_shearing();
      break;
  }
}

bool DirectShearProtocol::shearing() const
{
  return progress_.stage == Stage::Shear && progress_.stage_entered &&
         progress_.gap_opened >= parameters_.real("box.gap");
}

void DirectShearProtocol::open_gap_chunk()
{
  // The real apparatus's gap screws lift the upper frame once the specimen is consolidated:
  // slowly (at the shear velocity), the cap servo holding sigma_n meanwhile.
  Simulation& sim = *simulation_;
  const double gap = parameters_.real("box.gap");
  const double velocity = parameters_.real("test.shear_velocity");
  const double dt = sim.settings().time_step;
  const double left = gap - progress_.gap_opened;
  const std::int64_t steps =
    std::min<std::int64_t>(poll_interval, std::max<std::int64_t>(1, std::int64_t(std::ceil(left / (velocity * dt)))));
  // The last chunk lands exactly on the gap.
  const double speed = std::min(velocity, left / (double(steps) * dt));
  ShearBox::set_assembly_velocity(sim.walls(), WallAssembly::UpperBox, Vec3(0, 0, speed));
  advance(steps, true);
  progress_.gap_opened = speed * double(steps) * dt >= left ? gap : progress_.gap_opened + speed * double(steps) * dt;
  if (progress_.gap_opened >= gap)
  {
    ShearBox::set_assembly_velocity(sim.walls(), WallAssembly::UpperBox, Vec3::Zero());
    start_shearing();
  }
}

void DirectShearProtocol::start_shearing()
{
  Simulation& sim = *simulation_;
  progress_.cap_height_at_shear = sim.walls()[box_.cap].origin.z();
  progress_.shear_reference_by_id.assign(sim.state().next_sphere_id, Vec3::Zero());
  for (std::size_t s = 0; s < sim.spheres().size(); ++s)
    progress_.shear_reference_by_id[sim.spheres().id[s]] = sim.sphere_positions()[s];
  result_.info.specimen_height = progress_.cap_height_at_shear;
  result_.info.preparation_seconds = wall_seconds();
  result_.info.preparation_steps = sim.step_count();
  progress_.upper_box_lift = parameters_.real("box.gap");
  progress_.upper_box_velocity = 0.0;
  ShearBox::set_assembly_velocity(sim.walls(), WallAssembly::LowerBox,
                                  Vec3(parameters_.real("test.shear_velocity"), 0, 0));
  record();
  progress_.next_record =
    parameters_.real("test.shear_displacement") / double(parameters_.integer("output.curve_points"));
  save_snapshot();
}

void DirectShearProtocol::remove_escaped_grains()
{
  // A grain is out once its centre is more than its radius beyond the footprint of both halves
  // (x from the leftmost to the rightmost box wall, y across the box): the walls no longer hold
  // it, and it would fall away from the apparatus.
  Simulation& sim = *simulation_;
  const ShearBoxGeometry& g = box_.geometry;
  const double shift = sim.walls()[0].origin.x();
  const double x_min = std::min(0.0, shift), x_max = std::max(g.length, g.length + shift);
  const Bodies& bodies = sim.bodies();
  const Spheres& spheres = sim.spheres();
  const std::vector<Vec3>& position = sim.sphere_positions();
  const std::vector<std::uint32_t>& first = sim.first_sphere_of_body();
  std::vector<std::uint32_t> kept;
  kept.reserve(bodies.size());
  double volume = 0.0;
  for (std::uint32_t b = 0; b < bodies.size(); ++b)
  {
    // A clump is out once all its members are.
    bool out = true;
    for (std::uint32_t s = first[b]; s < first[b + 1] && out; ++s)
    {
      const Vec3& x = position[s];
      const double r = spheres.radius[s];
      out = x.x() < x_min - r || x.x() > x_max + r || x.y() < -r || x.y() > g.width + r;
    }
    if (!out)
      kept.push_back(b);
    else if (sim.has_clumps())
      volume += bodies.mass[b] / parameters_.real("material.density");
    else
      volume += sphere_volume(spheres.radius[first[b]]);
  }
  const std::size_t escaped = bodies.size() - kept.size();
  if (escaped == 0)
    return;
  sim.reorder(kept);
  const std::int64_t before = progress_.escaped_grains;
  progress_.escaped_grains += std::int64_t(escaped);
  progress_.escaped_volume += volume;
  result_.info.solid_volume -= volume;
  // Said at the first loss and whenever the count has doubled since: a flow of grains through a
  // wide gap is news once, not at every grain.
  const bool doubled =
    before == 0 || std::uint64_t(progress_.escaped_grains) >= 2 * std::bit_floor(std::uint64_t(before));
  if (observer_ && doubled)
    observer_->on_message(fmt::format("{} grain{} left the box through the {:.3g} mm gap so far",
                                      progress_.escaped_grains, progress_.escaped_grains == 1 ? "" : "s",
                                      parameters_.real("box.gap") * 1e3));
}

double DirectShearProtocol::porosity() const
{
  const ShearBoxGeometry& g = box_.geometry;
  return 1.0 - result_.info.solid_volume / (g.length * g.width * simulation_->walls()[box_.cap].origin.z());
}

bool DirectShearProtocol::porosity_search_done()
{
  const Parameters& p = parameters_;
  if (p.text("specimen.porosity_control") == "none")
    return true;
  // Judge the porosity of a settled packing only: one still moving would be judged too loose.
  if (simulation_->contact_statistics().unbalanced_ratio() >= p.real("specimen.equilibrium_ratio"))
    return false;
  const double n = porosity();
  const double target = p.real("specimen.porosity");
  const double tolerance = p.real("specimen.porosity_tolerance");
  const double friction = progress_.generation_friction;
  ++progress_.porosity_trials;
  auto say = [&](const std::string& text)
  {
    if (observer_)
      observer_->on_message(text);
  };
  if (n <= target + tolerance)
  {
    if (n < target - tolerance)
      warn(fmt::format(
        "porosity {:.4f} at generation friction {:.3g}, below the target {:.4g} - {:.3g}{}",
        n, friction, target, tolerance,
        progress_.porosity_trials == 1
          ? ": the first packing is already too dense; raise specimen.generation_friction (or "
            "specimen.generation_rolling_friction) so the control can start looser"
          : ": the last friction step compacted more than expected"));
    else
      say(fmt::format("porosity {:.4f} reached at generation friction {:.3g} (target {:.4g} +- {:.3g}, "
                      "{} packing{})",
                      n, friction, target, tolerance, progress_.porosity_trials,
                      progress_.porosity_trials == 1 ? "" : "s"));
    return true;
  }
  if (friction == 0.0)
  {
    warn(fmt::format("porosity {:.4f} at zero generation friction is the densest this "
                     "preparation reaches, above the target {:.4g} + {:.3g}; the specimen is sheared "
                     "at this porosity (larger boxes, smaller grains, specimen.method = distribute "
                     "or lower specimen.generation_rolling_friction pack denser)",
                     n, target, tolerance));
    return true;
  }
  // Lowering the friction of a packing held at sigma_n lets it compact further and never looser
  // (the friction-reduction method of Yade's triaxial compaction, Chareyre et al. 2002); the next
  // friction is aimed by the secant of the last two packings in log(friction) (the porosity
  // falls ever faster as the friction nears zero; against its logarithm it is close to a straight
  // line) at the upper half of the band, since a step too far cannot be undone, shortened and
  // bounded so that one step does not compact past it (a loose packing can collapse at once).
  const double aim = target + 0.5 * tolerance;
  double next = 0.7 * friction;
  const double dn = progress_.last_trial_porosity - n;
  if (progress_.last_trial_friction > friction && dn > 0.0)
  {
    const double dlog = std::log(progress_.last_trial_friction / friction);
    next = friction * std::exp(-secant_share * (n - aim) * dlog / dn);
  }
  next = std::clamp(next, 0.6 * friction, 0.9 * friction);
  if (next < 1e-3)
    next = 0.0;
  say(fmt::format("porosity {:.4f} at generation friction {:.3g}, target {:.4g} +- {:.3g}: "
                  "lowering the friction to {:.3g}",
                  n, friction, target, tolerance, next));
  progress_.last_trial_friction = friction;
  progress_.last_trial_porosity = n;
  progress_.generation_friction = next;
  progress_.stage_steps = 0; // specimen.max_equilibrium_steps holds at each friction
  simulation_->set_particle_law(generation_law(p, next));
  return false;
}

bool DirectShearProtocol::stage_done() const
{
  const Parameters& p = parameters_;
  switch (progress_.stage)
  {
    case Stage::Generation:
      return progress_.stage_steps >= paced(p.integer("specimen.growth_steps"));
    case Stage::Equilibration:
      return progress_.converged ||
             progress_.stage_steps >= paced(p.integer("specimen.max_equilibrium_steps"));
    case Stage::Consolidation:
      return progress_.converged ||
             progress_.stage_steps >= paced(p.integer("test.max_consolidation_steps"));
    case Stage::Shear:
      return shearing() && shear_displacement() >= p.real("test.shear_displacement") - 1e-15;
  }
  return true;
}

std::int64_t DirectShearProtocol::paced(std::int64_t steps) const
{
  return std::max<std::int64_t>(1, std::llround(double(steps) * progress_.protocol_pace));
}

void DirectShearProtocol::run_chunk()
{
  const Parameters& p = parameters_;
  Simulation& sim = *simulation_;
  switch (progress_.stage)
  {
    case Stage::Generation:
    {
      if (distributed(p))
      {
        // Spheres placed at full size regardless of overlap push apart; calming every step (PFC's
        // "cycle 1 calm") lets the overlaps relax without launching anything through the walls.
        advance_steps(growth_interval, false, true);
        break;
      }
      const std::int64_t steps = paced(p.integer("specimen.growth_steps"));
      const double density = p.real("material.density");
      const double density_scale = p.real("solver.density_scale");
      const double f = std::min(1.0, expansion_start + (1.0 - expansion_start) *
                                                         double(progress_.stage_steps + growth_interval) /
                                                         double(steps));
      if (sim.has_clumps())
      {
        // A clump grows as one body, by the ratio its (equal) members grow by.
        const Spheres& spheres = sim.spheres();
        const std::vector<std::uint32_t>& first = sim.first_sphere_of_body();
        std::vector<double> factor(sim.bodies().size());
        for (std::size_t b = 0; b < factor.size(); ++b)
          factor[b] = f * progress_.full_radius_by_id[spheres.id[first[b]]] / spheres.radius[first[b]];
        sim.scale_bodies(factor);
      }
      else
        for (std::size_t s = 0; s < sim.spheres().size(); ++s)
          sim.set_sphere_radius(s, f * progress_.full_radius_by_id[sim.spheres().id[s]], density,
                                density_scale);
      advance(growth_interval, false);
      break;
    }
    case Stage::Equilibration:
    {
      advance(poll_interval, true);
      const std::int64_t hold = paced(pressed_hold);
      if (progress_.pressed_checks < hold)
      {
        const bool near = std::abs(cap_stress() - servo_.target) < near_target * servo_.target;
        progress_.pressed_checks = near ? progress_.pressed_checks + 1 : 0;
        if (progress_.pressed_checks == hold && !porosity_search_done())
          progress_.pressed_checks = int(std::min<std::int64_t>(progress_.pressed_checks, hold - 1));
        if (progress_.pressed_checks == hold)
          apply_stage_settings(); // the material friction from now on
      }
      else
        progress_.converged =
          sim.contact_statistics().unbalanced_ratio() < p.real("specimen.equilibrium_ratio");
      break;
    }
    case Stage::Consolidation:
    {
      advance(poll_interval, true);
      const double tolerance = p.real("test.stress_tolerance");
      const bool stress_ok = std::abs(cap_stress() - servo_.target) <= tolerance * servo_.target;
      progress_.in_tolerance = stress_ok ? progress_.in_tolerance + 1 : 0;
      progress_.converged = progress_.in_tolerance >= paced(tolerance_hold) &&
                            sim.contact_statistics().unbalanced_ratio() < p.real("specimen.equilibrium_ratio");
      break;
    }
    case Stage::Shear:
    {
      if (!shearing())
      {
        open_gap_chunk();
        break;
      }
      // Step until the box has moved the target; the chunks end on the recorded points and on
      // the target.
      const double target = p.real("test.shear_displacement");
      const double velocity = p.real("test.shear_velocity");
      const double spacing = target / double(p.integer("output.curve_points"));
      const double dt = sim.settings().time_step;
      const double d = shear_displacement();
      const std::int64_t left = std::int64_t(std::ceil((target - d) / (velocity * dt)));
      const std::int64_t chunk = std::min<std::int64_t>(
        {poll_interval, left,
         std::max<std::int64_t>(1, std::int64_t(std::ceil((progress_.next_record - d) / (velocity * dt))))});
      advance(chunk, true);
      if (shear_displacement() >= progress_.next_record - 1e-12 * target)
      {
        record();
        progress_.next_record += spacing;
      }
      save_snapshot();
      break;
    }
  }
}

void DirectShearProtocol::leave_stage()
{
  Simulation& sim = *simulation_;
  switch (progress_.stage)
  {
    case Stage::Generation:
      sim.calm();
      break;
    case Stage::Equilibration:
      if (!progress_.converged)
        warn(fmt::format(
          "equilibration stopped after {} steps without reaching an unbalanced-force "
          "ratio of {:g} (sigma_n = {:.4g} kPa); raise specimen.max_equilibrium_steps if this "
          "matters",
          progress_.stage_steps, parameters_.real("specimen.equilibrium_ratio"), cap_stress() / 1e3));
      record();
      break;
    case Stage::Consolidation:
      if (!progress_.converged)
        warn(fmt::format(
          "consolidation did not converge in {} steps (sigma_n = {:.4g} kPa, target "
          "{:.4g} kPa); shearing anyway",
          progress_.stage_steps, cap_stress() / 1e3, servo_.target / 1e3));
      record();
      // Without porosity control specimen.porosity only sizes the grain count: the packing is as
      // dense as the generation friction makes it. Said (not warned: the porosity studies pack
      // their specimens so on purpose), since a reader of the configuration would expect it.
      if (const double n = porosity(), asked = parameters_.real("specimen.porosity");
          parameters_.text("specimen.porosity_control") == "none" && std::abs(n - asked) > 0.02 && observer_)
        observer_->on_message(fmt::format(
          "porosity {:.4f} at shear, where specimen.porosity = {:g}: without specimen.porosity_control that "
          "value sets only the number of grains, and specimen.generation_friction sets how densely they pack "
          "(porosity_control = \"friction\" prepares the specimen to it)",
          n, asked));
      break;
    case Stage::Shear:
      ShearBox::set_assembly_velocity(sim.walls(), WallAssembly::LowerBox, Vec3::Zero());
      ShearBox::set_assembly_velocity(sim.walls(), WallAssembly::UpperBox, Vec3::Zero());
      check_servo_held();
      break;
  }
  progress_.stage_entered = false;
  progress_.stage_steps = 0;
  progress_.converged = false;
  if (progress_.stage == Stage::Shear)
    progress_.finished = true;
  else
  {
    progress_.stage = Stage(int(progress_.stage) + 1);
    apply_stage_settings();
  }
}

bool DirectShearProtocol::run_stage(const RunLimit& limit)
{
  if (!progress_.stage_entered)
    enter_stage();
  while (!stage_done())
  {
    run_chunk();
    // Neither a stop nor a checkpoint falls on a stage's last chunk: the stage change that follows
    // records points from the last step's contact forces, which a checkpoint does not hold, so a
    // run continued from there would record zeros (coordination number, unbalanced ratio).
    const bool last_chunk = stage_done();
    if (stopped_ && !last_chunk)
      return false;
    if (chunk_callback_ && !last_chunk)
      chunk_callback_(*this);
    if (limit.at_step && simulation_->step_count() >= *limit.at_step)
      return false;
  }
  leave_stage();
  return true;
}

void DirectShearProtocol::generate()
{
  if (progress_.stage == Stage::Generation)
    run_stage({});
}

void DirectShearProtocol::equilibrate()
{
  if (progress_.stage == Stage::Equilibration)
    run_stage({});
}

void DirectShearProtocol::consolidate()
{
  if (progress_.stage == Stage::Consolidation)
    run_stage({});
}

void DirectShearProtocol::shear()
{
  if (progress_.stage == Stage::Shear && !progress_.finished)
    run_stage({});
}

void DirectShearProtocol::begin_shear()
{
  if (progress_.stage == Stage::Shear && !progress_.stage_entered)
    enter_stage();
}

bool DirectShearProtocol::advance(std::int64_t steps, bool servo)
{
  return advance_steps(steps, servo, false);
}

bool DirectShearProtocol::advance_steps(std::int64_t steps, bool servo, bool calm)
{
  const bool floating_upper_box = parameters_.real("box.upper_box_mass") > 0.0 && shearing();
  for (std::int64_t k = 0; k < steps; ++k)
  {
    if (calm)
      simulation_->calm();
    if (servo)
      servo_cap();
    if (floating_upper_box)
      float_upper_box();
    simulation_->step();
  }
  progress_.stage_steps += steps;
  if (progress_.stage == Stage::Shear && parameters_.real("box.gap") > 0.0)
    remove_escaped_grains();
  check_health();
  if (progress_.stage != Stage::Shear &&
      simulation_->step_count() - progress_.last_stage_record >= parameters_.integer("output.stage_record_interval"))
    record();
  report();
  return !poll_observer();
}

void DirectShearProtocol::float_upper_box()
{
  // The frame moves vertically only, under its weight and what the grains exert on its walls (a
  // vertical wall feels only friction up or down, a grain under its lower edge or its gap wall
  // holds it up); no numerical damping: a frame that nothing holds falls at g. The lower frame
  // stops it (lift >= 0).
  Simulation& sim = *simulation_;
  const double m = parameters_.real("box.upper_box_mass");
  const double dt = sim.settings().time_step;
  double& v = progress_.upper_box_velocity;
  double& lift = progress_.upper_box_lift;
  const double f = ShearBox::assembly_force(sim.walls(), WallAssembly::UpperBox).z() -
                   m * parameters_.real("solver.gravity");
  v += f / m * dt;
  if (lift + v * dt <= 0.0)
  {
    v = -lift / dt; // lands on the lower frame this step
    if (lift > 0.0 && observer_ && !said_upper_box_landed_)
    {
      observer_->on_message(fmt::format(
        "the upper box came down onto the lower one at {:.3g} mm of shear: the grains do not "
        "carry its {:.3g} N",
        shear_displacement() * 1e3, m * parameters_.real("solver.gravity")));
      said_upper_box_landed_ = true;
    }
  }
  lift += v * dt;
  ShearBox::set_assembly_velocity(sim.walls(), WallAssembly::UpperBox, Vec3(0, 0, v));
  if (lift <= 0.0)
  {
    lift = 0.0;
    v = 0.0;
  }
}

void DirectShearProtocol::servo_cap()
{
  Wall& cap = simulation_->walls()[box_.cap];
  cap.velocity = Vec3(0, 0, servo_.velocity(cap_stress(), shear_area(), cap.stiffness_sum,
                                            simulation_->settings().time_step,
                                            progress_.servo_integral_velocity));
}

double DirectShearProtocol::shear_area() const
{
  return box_.geometry.width * (box_.geometry.length - shear_displacement());
}

double DirectShearProtocol::shear_displacement() const
{
  // A finished test keeps its displacement (the last progress report comes after the stage ends).
  return shearing() || progress_.finished ? simulation_->walls()[0].origin.x() - progress_.lower_box_origin_x
                                          : 0.0;
}

double DirectShearProtocol::shear_stress() const
{
  // eq. (2): horizontal force on the upper box (its side and gap walls, and the cap it holds).
  const std::vector<Wall>& walls = simulation_->walls();
  return (ShearBox::assembly_force(walls, WallAssembly::UpperBox).x() +
          ShearBox::assembly_force(walls, WallAssembly::Cap).x()) /
         shear_area();
}

double DirectShearProtocol::cap_stress() const
{
  return simulation_->walls()[box_.cap].force.z() / shear_area();
}

CurvePoint DirectShearProtocol::measure() const
{
  const Simulation& sim = *simulation_;
  const std::vector<Wall>& walls = sim.walls();
  const ContactStatistics contacts = sim.contact_statistics();
  const double area = shear_area();
  const double cap_z = walls[box_.cap].origin.z();
  CurvePoint c;
  c.step = sim.step_count();
  c.time = sim.time();
  c.stage = int(progress_.stage);
  c.shear_displacement = shear_displacement();
  c.normal_stress = cap_stress();
  c.shear_stress = shear_stress();
  c.lower_box_shear_stress = -ShearBox::assembly_force(walls, WallAssembly::LowerBox).x() / area;
  c.cap_height = cap_z;
  c.escaped_grains = progress_.escaped_grains;
  if (shearing())
  {
    const double h0 = progress_.cap_height_at_shear;
    c.vertical_displacement = cap_z - h0;
    c.shear_strain = c.shear_displacement / h0;
    c.volumetric_strain = c.vertical_displacement / h0;
  }
  c.porosity = porosity();
  const std::size_t n = sim.bodies().size();
  c.coordination_number = n ? 2.0 * double(contacts.body_contacts) / double(n) : 0.0;
  c.unbalanced_ratio = contacts.unbalanced_ratio();
  c.kinetic_energy = sim.energy().kinetic;
  return c;
}

void DirectShearProtocol::record()
{
  const CurvePoint c = measure();
  if (!result_.curve.empty() && result_.curve.back().step == c.step && result_.curve.back().stage == c.stage)
    return;
  result_.curve.push_back(c);
  progress_.last_stage_record = c.step;
  if (observer_)
    observer_->on_curve_point(c);
}

void DirectShearProtocol::save_snapshot()
{
  const double d = shear_displacement();
  const double tolerance = 1e-9 * parameters_.real("box.length");
  std::vector<double>& pending = progress_.pending_snapshots;
  if (pending.empty() || d < pending.front() - tolerance)
    return;
  while (!pending.empty() && d >= pending.front() - tolerance)
    pending.erase(pending.begin());
  auto snapshot = std::make_shared<Snapshot>();
  snapshot->stage = stage_name(progress_.stage);
  snapshot->shear_displacement = d;
  simulation_->fill_snapshot(*snapshot, progress_.shear_reference_by_id);
  result_.snapshots.push_back(*snapshot);
  if (observer_)
    observer_->on_snapshot(std::move(snapshot));
}

void DirectShearProtocol::check_health() const
{
  const ShearBoxGeometry& g = box_.geometry;
  const double margin = 2.0 * parameters_.real("specimen.diameter_max") * parameters_.real("specimen.scale");
  const Vec3 lower(-g.gap_wall_length - margin, -margin, -margin);
  const Vec3 upper(g.length + g.gap_wall_length + margin, g.width + margin,
                   g.height + g.upper_extension + parameters_.real("box.gap") + margin);
  simulation_->check_health(lower, upper);
  const double v = simulation_->max_speed();
  const double dt = simulation_->settings().time_step;
  const auto& radius = simulation_->spheres().radius;
  const double r_min = *std::min_element(radius.begin(), radius.end());
  if (v * dt > step_motion_limit * r_min)
    throw SimulationError(fmt::format(
      "kinetic energy blow-up at step {} (t = {:.6g} s): a particle moves at {:.3g} m/s, {:.2g} "
      "of the smallest radius per step. The time step {:.3g} s is too large for k_n up to {:.3g} "
      "N/m (critical {:.3g} s), or the loading is far too fast",
      simulation_->step_count(), simulation_->time(), v, v * dt / r_min, dt,
      simulation_->settings().stiffness.normal_particle_wall(r_min), result_.info.critical_time_step));
}

bool DirectShearProtocol::poll_observer()
{
  if (!observer_)
    return false;
  if (observer_->wants_snapshot())
  {
    auto snapshot = std::make_shared<Snapshot>();
    snapshot->stage = stage_name(progress_.stage);
    snapshot->shear_displacement = shear_displacement();
    simulation_->fill_snapshot(*snapshot, progress_.shear_reference_by_id);
    observer_->on_snapshot(std::move(snapshot));
  }
  stopped_ = observer_->stop_requested();
  return stopped_;
}

void DirectShearProtocol::report(bool force)
{
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_report_).count();
  if (!observer_ || (!force && since < 0.5))
    return;
  const Simulation& sim = *simulation_;
  if (since > 0)
    steps_per_second_ = double(sim.step_count() - last_report_step_) / since;
  last_report_ = now;
  last_report_step_ = sim.step_count();
  Progress p;
  const bool opening_gap = progress_.stage == Stage::Shear && progress_.stage_entered && !shearing();
  p.stage = opening_gap ? "opening gap" : stage_name(progress_.stage);
  p.escaped_grains = progress_.escaped_grains;
  p.step = sim.step_count();
  p.time = sim.time();
  p.shear_displacement = shear_displacement();
  p.target_displacement = parameters_.real("test.shear_displacement");
  p.normal_stress = cap_stress();
  p.shear_stress = shear_stress();
  p.steps_per_second = steps_per_second_;
  if (progress_.stage == Stage::Shear && steps_per_second_ > 0)
    p.eta_seconds = (p.target_displacement - p.shear_displacement) /
                    (parameters_.real("test.shear_velocity") * sim.settings().time_step) / steps_per_second_;
  observer_->on_progress(p);
}
} // namespace shearbox

#include "protocol/direct_shear_test.hpp"

#include "contact/law_registry.hpp"
#include "integrate/time_step.hpp"
#include "protocol/specimen_generator.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <thread>

namespace shearbox
{
namespace
{
constexpr double initial_radius_fraction = 0.6; ///< radius expansion starts here
constexpr std::int64_t poll_interval = 200;     ///< steps between observer polls and checks
/// A particle that moves this fraction of the smallest radius in one step is a sign of
/// divergence: contact detection assumes much smaller steps.
constexpr double step_motion_limit = 0.2;

std::string iso_time_now()
{
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// Height of the loose cloud the spheres are grown in: same solid volume at the generation
/// porosity.
double generation_height(const Parameters& p)
{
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
} // namespace

DirectShearTest::DirectShearTest(const Parameters& parameters, RunObserver* observer)
  : parameters_(parameters), observer_(observer), box_(make_shear_box(box_geometry(parameters)))
{
  const Parameters& p = parameters_;
  p.validate();
  const double scale = p.real("specimen.scale");
  SpecimenSpec spec;
  spec.porosity = p.real("specimen.porosity");
  spec.diameter_min = p.real("specimen.diameter_min") * scale;
  spec.diameter_max = p.real("specimen.diameter_max") * scale;
  spec.distribution = p.text("specimen.size_distribution") == "mass" ? SizeDistribution::UniformByMass
                                                                       : SizeDistribution::UniformByNumber;
  spec.seed = std::uint64_t(p.integer("specimen.seed"));
  spec.upper = Vec3(box_.geometry.length, box_.geometry.width, generation_height(p));
  // The cloud's volume sets the particle count; use the nominal box for it.
  spec.porosity = 1.0 - (1.0 - spec.porosity) * box_.geometry.height / spec.upper.z();
  const double density = p.real("material.density");
  const double density_scale = p.real("solver.density_scale");
  Particles particles = generate_specimen(spec, density, density_scale, initial_radius_fraction);
  // The time step is set for full-size particles (their contacts are the stiffest).
  Particles full_size = particles;
  for (std::size_t i = 0; i < full_size.size(); ++i)
    full_size.set_radius(i, particles.radius[i] / initial_radius_fraction, density, density_scale);
  for (double r : full_size.radius)
    solid_volume_ += 4.0 / 3.0 * std::numbers::pi * r * r * r;

  SimulationSettings settings;
  settings.stiffness = {p.real("material.emod"), p.real("material.stiffness_ratio")};
  settings.gravity = Vec3(0, 0, -p.real("solver.gravity"));
  settings.local_damping = p.real("material.local_damping");
  settings.skin = p.real("solver.skin") > 0 ? p.real("solver.skin") : 0.05 * spec.diameter_min;
  settings.threads = unsigned(p.integer("solver.threads"));

  const TimeStepEstimate estimate = estimate_time_step(full_size, settings.stiffness);
  const double requested = p.real("solver.time_step");
  if (requested > estimate.critical)
    throw ConfigError(fmt::format(
      "solver.time_step = {:.3g} s is above the critical time step {:.3g} s for k_n = {:.3g} N/m "
      "and particle mass {:.3g} kg; use at most {:.3g} s, or 0 for the automatic step",
      requested, estimate.critical, estimate.stiffest_normal, estimate.lightest_mass,
      estimate.critical));
  settings.time_step = requested > 0 ? requested : p.real("solver.safety_factor") * estimate.critical;

  result_.parameters = parameters_;
  result_.info.shearbox_version = SHEARBOX_VERSION;
  result_.info.particle_count = std::int64_t(particles.size());
  result_.info.time_step = settings.time_step;
  result_.info.critical_time_step = estimate.critical;
  result_.info.density_scale = density_scale;
  result_.info.solid_volume = solid_volume_;

  simulation_ = std::make_unique<Simulation>(std::move(particles), box_.walls,
                                             make_contact_law(p, ContactKind::ParticleParticle),
                                             make_contact_law(p, ContactKind::ParticleWall), settings);
  result_.info.threads = simulation_->thread_count();
  servo_ = {p.real("test.normal_stress"), p.real("test.servo_relaxation"),
            p.real("test.servo_max_velocity"), p.real("test.servo_max_velocity")};
  pending_snapshots_ = p.real_list("test.snapshot_displacements");
  std::sort(pending_snapshots_.begin(), pending_snapshots_.end());

  if (observer_)
  {
    observer_->on_message(fmt::format(
      "{} particles (D {:.4g}-{:.4g} mm, {} distribution), time step {:.3g} s = {:.2f} x critical "
      "{:.3g} s, {} threads",
      simulation_->particles().size(), spec.diameter_min * 1e3, spec.diameter_max * 1e3,
      p.text("specimen.size_distribution") == "mass" ? "by mass" : "by number", settings.time_step,
      settings.time_step / estimate.critical, estimate.critical, simulation_->thread_count()));
    if (density_scale != 1.0)
      observer_->on_message(fmt::format(
        "DENSITY SCALING is on: inertial masses are x{:g} (gravity uses the real mass); dynamic "
        "effects are exaggerated, check that results are quasi-static",
        density_scale));
  }
}

RunResult DirectShearTest::run()
{
  started_ = last_report_ = std::chrono::steady_clock::now();
  try
  {
    generate();
    if (!stopped_)
      equilibrate();
    if (!stopped_)
      consolidate();
    if (!stopped_)
      shear();
  }
  catch (const SimulationError& e)
  {
    result_.info.status = std::string("failed: ") + e.what();
    result_.info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    result_.info.steps = simulation_->step_count();
    result_.info.created = iso_time_now();
    throw;
  }
  record();
  result_.info.status = stopped_ ? "interrupted" : "complete";
  result_.info.wall_seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  result_.info.steps = simulation_->step_count();
  result_.info.created = iso_time_now();
  report(true);
  return result_;
}

void DirectShearTest::generate()
{
  stage_ = Generation;
  Simulation& sim = *simulation_;
  Particles& particles = sim.particles();
  std::vector<double> full(particles.radius);
  for (double& r : full)
    r /= initial_radius_fraction;
  const std::int64_t steps = parameters_.integer("specimen.growth_steps");
  const double density = parameters_.real("material.density");
  const double density_scale = parameters_.real("solver.density_scale");
  constexpr std::int64_t growth_interval = 10;
  // Radius expansion in a cloud looser than any jammed packing, with the cap held above it: the
  // spheres only push their neighbours aside and no collective motion is needed. Gravity waits
  // until they are full size: growing under gravity, they would first settle into a bed that
  // then has to expand as a whole, fast enough to launch its top layer.
  Parameters generation = parameters_;
  generation.set("material.friction", parameters_.real("specimen.generation_friction"));
  generation.set("material.rolling_friction", parameters_.real("specimen.generation_rolling_friction"));
  sim.set_particle_law(make_contact_law(generation, ContactKind::ParticleParticle));
  const Vec3 gravity = sim.settings().gravity;
  sim.set_gravity(Vec3::Zero());
  Wall& cap = sim.walls()[box_.cap];
  cap.origin.z() = generation_height(parameters_);
  cap.velocity = Vec3::Zero();
  record();
  for (std::int64_t done = 0; done < steps; done += growth_interval)
  {
    const double f = std::min(1.0, initial_radius_fraction + (1.0 - initial_radius_fraction) *
                                                                 double(done + growth_interval) / double(steps));
    for (std::size_t i = 0; i < particles.size(); ++i)
      particles.set_radius(i, f * full[i], density, density_scale);
    sim.radii_changed();
    if (!advance(growth_interval, false))
      break;
  }
  sim.calm();
  sim.set_gravity(gravity);
}

void DirectShearTest::equilibrate()
{
  // Deposition: the grown cloud settles under gravity while the cap comes down (at most at the
  // deposition velocity) and presses it to the target stress, at the generation friction, which
  // sets how dense it packs. Then the material friction is switched on and the packing is cycled
  // to equilibrium.
  stage_ = Equilibration;
  const double target = parameters_.real("specimen.equilibrium_ratio");
  const std::int64_t max_steps = parameters_.integer("specimen.max_equilibrium_steps");
  const StressServo consolidation_servo = servo_;
  servo_.max_velocity = servo_.approach_velocity = parameters_.real("specimen.deposition_velocity");
  // First pressed to within 5 % of the target at the generation friction (the densification
  // knob), then in equilibrium at the material friction.
  constexpr double near_target = 0.05;
  constexpr int hold = 5;
  int pressed_checks = 0;
  bool converged = false;
  for (std::int64_t done = 0; done < max_steps && !converged; done += poll_interval)
  {
    if (!advance(poll_interval, true))
      break;
    if (pressed_checks < hold)
    {
      const bool near = std::abs(cap_stress() - servo_.target) < near_target * servo_.target;
      pressed_checks = near ? pressed_checks + 1 : 0;
      if (pressed_checks == hold)
        simulation_->set_particle_law(make_contact_law(parameters_, ContactKind::ParticleParticle));
    }
    else
      converged = simulation_->contact_statistics().unbalanced_ratio() < target;
  }
  if (!converged && !stopped_ && observer_)
    observer_->on_message(fmt::format(
      "warning: equilibration stopped after {} steps without reaching an unbalanced-force ratio "
      "of {:g} (sigma_n = {:.4g} kPa); raise specimen.max_equilibrium_steps if this matters",
      max_steps, target, cap_stress() / 1e3));
  servo_ = consolidation_servo;
  simulation_->set_particle_law(make_contact_law(parameters_, ContactKind::ParticleParticle));
  record();
}

void DirectShearTest::consolidate()
{
  stage_ = Consolidation;
  const double tolerance = parameters_.real("test.stress_tolerance");
  const double ratio_target = parameters_.real("specimen.equilibrium_ratio");
  const std::int64_t max_steps = parameters_.integer("test.max_consolidation_steps");
  // Converged once the stress has stayed within tolerance for `hold` checks in a row and the
  // packing is in equilibrium.
  constexpr int hold = 20;
  int in_tolerance = 0;
  std::int64_t done = 0;
  for (; done < max_steps; done += poll_interval)
  {
    if (!advance(poll_interval, true))
      return;
    const bool stress_ok = std::abs(cap_stress() - servo_.target) <= tolerance * servo_.target;
    in_tolerance = stress_ok ? in_tolerance + 1 : 0;
    if (in_tolerance >= hold && simulation_->contact_statistics().unbalanced_ratio() < ratio_target)
      break;
  }
  if (done >= max_steps && observer_)
    observer_->on_message(fmt::format(
      "warning: consolidation did not converge in {} steps (sigma_n = {:.4g} kPa, target {:.4g} "
      "kPa); shearing anyway",
      max_steps, cap_stress() / 1e3, servo_.target / 1e3));
  record();
}

void DirectShearTest::begin_shear()
{
  stage_ = Shearing;
  Simulation& sim = *simulation_;
  shear_reference_ = sim.particles().position;
  lower_box_origin_x_ = sim.walls()[0].origin.x();
  cap_height_at_shear_ = sim.walls()[box_.cap].origin.z();
  result_.info.specimen_height = cap_height_at_shear_;
  ShearBox::set_lower_box_velocity(sim.walls(), Vec3(parameters_.real("test.shear_velocity"), 0, 0));
  record();
}

void DirectShearTest::shear()
{
  begin_shear();
  Simulation& sim = *simulation_;
  const double target = parameters_.real("test.shear_displacement");
  const double velocity = parameters_.real("test.shear_velocity");
  const double spacing = target / double(parameters_.integer("output.curve_points"));
  double next_record = spacing;
  save_snapshot();
  // Step until the box has moved `target`; the last step is shortened to land on it exactly.
  while (shear_displacement() < target - 1e-15)
  {
    const double dt = sim.settings().time_step;
    const std::int64_t left = std::int64_t(std::ceil((target - shear_displacement()) / (velocity * dt)));
    const std::int64_t chunk = std::min<std::int64_t>(
      {poll_interval, left,
       std::max<std::int64_t>(1, std::int64_t(std::ceil((next_record - shear_displacement()) / (velocity * dt))))});
    if (!advance(chunk, true))
      return;
    if (shear_displacement() >= next_record - 1e-12 * target)
    {
      record();
      next_record += spacing;
    }
    save_snapshot();
  }
  ShearBox::set_lower_box_velocity(sim.walls(), Vec3::Zero());
}

bool DirectShearTest::advance(std::int64_t steps, bool servo)
{
  for (std::int64_t k = 0; k < steps; ++k)
  {
    if (servo)
      servo_cap();
    simulation_->step();
  }
  check_health();
  if (stage_ != Shearing &&
      simulation_->step_count() - last_stage_record_ >= parameters_.integer("output.stage_record_interval"))
    record();
  report();
  return !poll_observer();
}

void DirectShearTest::servo_cap()
{
  Wall& cap = simulation_->walls()[box_.cap];
  cap.velocity = Vec3(0, 0, servo_.velocity(cap_stress(), shear_area(), cap.stiffness_sum,
                                            simulation_->settings().time_step));
}

double DirectShearTest::shear_area() const
{
  return box_.geometry.width * (box_.geometry.length - shear_displacement());
}

double DirectShearTest::shear_displacement() const
{
  return stage_ == Shearing ? simulation_->walls()[0].origin.x() - lower_box_origin_x_ : 0.0;
}

double DirectShearTest::shear_stress() const
{
  // eq. (2): horizontal force on the upper box (its side and gap walls, and the cap it holds).
  const std::vector<Wall>& walls = simulation_->walls();
  return (ShearBox::assembly_force(walls, WallAssembly::UpperBox).x() +
          ShearBox::assembly_force(walls, WallAssembly::Cap).x()) /
         shear_area();
}

double DirectShearTest::cap_stress() const
{
  return simulation_->walls()[box_.cap].force.z() / shear_area();
}

CurvePoint DirectShearTest::measure() const
{
  const Simulation& sim = *simulation_;
  const std::vector<Wall>& walls = sim.walls();
  const ContactStatistics contacts = sim.contact_statistics();
  const double area = shear_area();
  const double cap_z = walls[box_.cap].origin.z();
  CurvePoint c;
  c.step = sim.step_count();
  c.time = sim.time();
  c.stage = int(stage_);
  c.shear_displacement = shear_displacement();
  c.normal_stress = cap_stress();
  c.shear_stress = shear_stress();
  c.lower_box_shear_stress = -ShearBox::assembly_force(walls, WallAssembly::LowerBox).x() / area;
  c.cap_height = cap_z;
  if (stage_ == Shearing)
  {
    c.vertical_displacement = cap_z - cap_height_at_shear_;
    c.shear_strain = c.shear_displacement / cap_height_at_shear_;
    c.volumetric_strain = c.vertical_displacement / cap_height_at_shear_;
  }
  c.porosity = 1.0 - solid_volume_ / (box_.geometry.length * box_.geometry.width * cap_z);
  c.coordination_number =
    sim.particles().size() ? 2.0 * double(contacts.particle_contacts) / double(sim.particles().size()) : 0.0;
  c.unbalanced_ratio = contacts.unbalanced_ratio();
  c.kinetic_energy = sim.energy().kinetic;
  return c;
}

void DirectShearTest::record()
{
  const CurvePoint c = measure();
  if (!result_.curve.empty() && result_.curve.back().step == c.step && result_.curve.back().stage == c.stage)
    return;
  result_.curve.push_back(c);
  last_stage_record_ = c.step;
  if (observer_)
    observer_->on_curve_point(c);
}

void DirectShearTest::save_snapshot()
{
  const double d = shear_displacement();
  const double tolerance = 1e-9 * parameters_.real("box.length");
  if (pending_snapshots_.empty() || d < pending_snapshots_.front() - tolerance)
    return;
  while (!pending_snapshots_.empty() && d >= pending_snapshots_.front() - tolerance)
    pending_snapshots_.erase(pending_snapshots_.begin());
  auto snapshot = std::make_shared<Snapshot>();
  snapshot->stage = stage_names()[std::size_t(stage_)];
  snapshot->shear_displacement = d;
  simulation_->fill_snapshot(*snapshot, shear_reference_);
  result_.snapshots.push_back(*snapshot);
  if (observer_)
    observer_->on_snapshot(std::move(snapshot));
}

void DirectShearTest::check_health() const
{
  const ShearBoxGeometry& g = box_.geometry;
  const double margin = 2.0 * parameters_.real("specimen.diameter_max") * parameters_.real("specimen.scale");
  const Vec3 lower(-g.gap_wall_length - margin, -margin, -margin);
  const Vec3 upper(g.length + g.gap_wall_length + margin, g.width + margin,
                   g.height + g.upper_extension + margin);
  simulation_->check_health(lower, upper);
  const double v = simulation_->max_speed();
  const double dt = simulation_->settings().time_step;
  const auto& radius = simulation_->particles().radius;
  const double r_min = *std::min_element(radius.begin(), radius.end());
  if (v * dt > step_motion_limit * r_min)
    throw SimulationError(fmt::format(
      "kinetic energy blow-up at step {} (t = {:.6g} s): a particle moves at {:.3g} m/s, {:.2g} "
      "of the smallest radius per step. The time step {:.3g} s is too large for k_n up to {:.3g} "
      "N/m (critical {:.3g} s), or the loading is far too fast",
      simulation_->step_count(), simulation_->time(), v, v * dt / r_min, dt,
      simulation_->settings().stiffness.normal_particle_wall(r_min), result_.info.critical_time_step));
}

bool DirectShearTest::poll_observer()
{
  if (!observer_)
    return false;
  if (observer_->wants_snapshot())
  {
    auto snapshot = std::make_shared<Snapshot>();
    snapshot->stage = stage_names()[std::size_t(stage_)];
    snapshot->shear_displacement = shear_displacement();
    simulation_->fill_snapshot(*snapshot, shear_reference_);
    observer_->on_snapshot(std::move(snapshot));
  }
  stopped_ = observer_->stop_requested();
  return stopped_;
}

void DirectShearTest::report(bool force)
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
  p.stage = stage_names()[std::size_t(stage_)];
  p.step = sim.step_count();
  p.time = sim.time();
  p.shear_displacement = shear_displacement();
  p.target_displacement = parameters_.real("test.shear_displacement");
  p.normal_stress = cap_stress();
  p.shear_stress = shear_stress();
  p.steps_per_second = steps_per_second_;
  if (stage_ == Shearing && steps_per_second_ > 0)
    p.eta_seconds = (p.target_displacement - p.shear_displacement) /
                    (parameters_.real("test.shear_velocity") * sim.settings().time_step) / steps_per_second_;
  observer_->on_progress(p);
}
} // namespace shearbox

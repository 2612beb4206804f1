// shearbox bench: particle-steps per second on a dense real-size specimen, static and shearing.
// The packing is prepared with the protocol's own stages (shortened where a timing allows); the
// timed parts run at the real density with dt = 2e-7 s.
#include "commands.hpp"

#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <string>

namespace shearbox::app
{
namespace
{
struct BenchOptions
{
  int threads = 0;
  bool json = false;
  std::int64_t steps = 20000;
  double scale = 1.0;
  double time_step = 2e-7;
  bool compare_kernels = false;
};

std::size_t resident_bytes()
{
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0)
      return std::stoul(line.substr(6)) * 1024;
  return 0;
}

struct Timing
{
  double seconds = 0.0;
  double contacts_per_particle = 0.0;
  double rate = 0.0;
  double listed_pairs_per_particle = 0.0; ///< neighbour-list entries, each pair once
  std::int64_t neighbour_builds = 0;
};

template <class F>
Timing time_steps(DirectShearProtocol& test, std::int64_t steps, F&& advance)
{
  Simulation& sim = test.simulation();
  const std::int64_t builds = sim.neighbours().build_count();
  const auto t0 = std::chrono::steady_clock::now();
  advance(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Timing t;
  t.seconds = s;
  t.rate = double(sim.spheres().size()) * double(steps) / s;
  t.contacts_per_particle =
    2.0 * double(sim.contact_statistics().particle_contacts) / double(sim.spheres().size());
  t.listed_pairs_per_particle = double(sim.state().contacts.pairs.size()) / double(sim.spheres().size());
  t.neighbour_builds = sim.neighbours().build_count() - builds;
  return t;
}

/// The scalar and the vector kernels timed against each other on one packing (their results are
/// the same bits): in each phase, `steps` steps with each in the order scalar, AVX2, AVX-512,
/// AVX-512, AVX2, scalar (AVX-512 where the CPU has it), so that a steady drift of the machine's
/// speed falls on all alike.
int compare_kernels(DirectShearProtocol& test, const BenchOptions& o)
{
  Simulation& sim = test.simulation();
  if (!sweep_avx2::available())
    throw std::runtime_error("--compare-kernels: no AVX2 kernels on this CPU or in this build");
  sim.set_kernels(KernelSet::avx512);
  const KernelSet widest = sim.kernels();
  std::vector<KernelSet> order{KernelSet::scalar, KernelSet::avx2};
  if (widest == KernelSet::avx512)
    order.push_back(KernelSet::avx512);
  for (std::size_t k = order.size(); k-- > 0;)
    order.push_back(order[k]);
  std::string phases;
  for (const bool shearing : {false, true})
  {
    if (shearing)
      test.begin_shear();
    double seconds[3] = {0.0, 0.0, 0.0};
    Timing last;
    for (const KernelSet k : order)
    {
      sim.set_kernels(k);
      if (sim.kernels() != k)
        throw std::runtime_error(fmt::format("--compare-kernels: SHEARBOX_KERNELS keeps the {} kernels off",
                                             kernel_set_name(k)));
      last = time_steps(test, o.steps,
                        [&](std::int64_t n)
                        {
                          if (shearing)
                            test.advance(n, true);
                          else
                            sim.run(n);
                        });
      seconds[int(k)] += last.seconds;
    }
    const double particle_steps = 2.0 * double(sim.spheres().size()) * double(o.steps);
    std::string avx512;
    if (widest == KernelSet::avx512)
      avx512 = fmt::format(R"(, "avx512": {:.6g}, "ratio_avx512_avx2": {:.4f})", particle_steps / seconds[2],
                           seconds[1] / seconds[2]);
    phases += fmt::format(R"({}"{}": {{"scalar": {:.6g}, "avx2": {:.6g}, "ratio": {:.4f}{}, "contacts_per_particle": {:.4f}}})",
                          shearing ? ", " : "", shearing ? "shear" : "static",
                          particle_steps / seconds[0], particle_steps / seconds[1],
                          seconds[0] / seconds[1], avx512, last.contacts_per_particle);
  }
  sim.set_kernels(widest);
  fmt::print(R"({{"particles": {}, "steps": {}, "threads": {}, "unit": "particle-steps/s", {}}})"
             "\n",
             sim.spheres().size(), o.steps, sim.thread_count(), phases);
  return ok;
}

int run_bench(const BenchOptions& o)
{
  Parameters p;
  p.set("specimen.porosity", 0.40);
  p.set("specimen.generation_friction", 0.0); // densest packing, like the peer's
  p.set("specimen.scale", o.scale);
  p.set("material.friction", 0.3);
  p.set("material.rolling_friction", 0.25);
  p.set("test.normal_stress", 100e3);
  p.set("solver.threads", std::int64_t(o.threads));
  // Quick preparation: a denser cloud (real-size frictionless spheres do not jam at 0.42) and a
  // fast cap.
  p.set("specimen.generation_porosity", 0.42);
  p.set("specimen.deposition_velocity", 1.0);
  p.set("solver.time_step", o.time_step * o.scale);
  p.set("specimen.growth_steps", std::int64_t(4000));
  // A packing good enough to time: stop preparing after a bounded number of steps.
  p.set("specimen.max_equilibrium_steps", std::int64_t(100000));
  p.set("test.max_consolidation_steps", std::int64_t(4000));
  const auto t0 = std::chrono::steady_clock::now();
  DirectShearProtocol test(p);
  Simulation& sim = test.simulation();
  test.generate();
  test.equilibrate();
  test.consolidate();
  const Spheres& particles = sim.spheres();
  sim.walls()[test.box().cap].velocity = Vec3::Zero();
  sim.run(3000);
  const double prep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::int64_t prep_steps = sim.step_count();

  if (o.compare_kernels)
    return compare_kernels(test, o);
  const Timing still = time_steps(test, o.steps, [&](std::int64_t n) { sim.run(n); });
  test.begin_shear();
  const Timing shear = time_steps(test, o.steps, [&](std::int64_t n) { test.advance(n, true); });

  const double n = double(particles.size());
  const double porosity = test.measure().porosity;
  if (o.json)
  {
    auto part = [](const Timing& t)
    {
      return fmt::format(R"({{"seconds": {:.4f}, "particle_steps_per_second": {:.6g}, "contacts_per_particle": {:.4f}, )"
                         R"("listed_pairs_per_particle": {:.4f}, "neighbour_builds": {}}})",
                         t.seconds, t.rate, t.contacts_per_particle, t.listed_pairs_per_particle,
                         t.neighbour_builds);
    };
    fmt::print(R"({{"particles": {}, "steps": {}, "threads": {}, "time_step": {:.4g}, "porosity": {:.4f}, )"
               R"("contacts_per_particle": {:.4f}, "particle_steps_per_second": {:.6g}, )"
               R"("engine_bytes_per_particle": {:.1f}, "resident_bytes_per_particle": {:.1f}, )"
               R"("prepare_seconds": {:.2f}, "prepare_steps": {}, "kernels": "{}", "static": {}, "shear": {}}})"
               "\n",
               particles.size(), o.steps, sim.thread_count(), o.time_step * o.scale, porosity,
               still.contacts_per_particle, still.rate, double(sim.memory_bytes()) / n,
               double(resident_bytes()) / n, prep, prep_steps, kernel_set_name(sim.kernels()),
               part(still), part(shear));
  }
  else
  {
    fmt::print("{} particles, porosity {:.3f}, dt {:.3g} s, {} threads, {} kernels, prepared in {:.1f} s ({} steps)\n",
               particles.size(), porosity, o.time_step * o.scale, sim.thread_count(),
               kernel_set_name(sim.kernels()), prep, prep_steps);
    fmt::print("static cap : {:.3g} particle-steps/s ({} steps in {:.2f} s, {:.2f} contacts/particle)\n",
               still.rate, o.steps, still.seconds, still.contacts_per_particle);
    fmt::print("shearing   : {:.3g} particle-steps/s ({} steps in {:.2f} s, {:.2f} contacts/particle)\n",
               shear.rate, o.steps, shear.seconds, shear.contacts_per_particle);
    fmt::print("memory     : {:.0f} bytes/particle in the engine, {:.0f} bytes/particle resident\n",
               double(sim.memory_bytes()) / n, double(resident_bytes()) / n);
  }
  return ok;
}
} // namespace

void add_bench_command(CLI::App& app, int& exit_code)
{
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure throughput on a dense real-size packing (static cap and shearing)");
  cmd->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->add_option("--steps", o->steps, "Timed steps for each phase (1 to 10^8)")->check(CLI::Range(std::int64_t(1), std::int64_t(100000000)));
  cmd->add_option("--scale", o->scale, "Particle scale factor (1 = real size, ~19 000 spheres)")->check(CLI::Range(1.0, 5.0));
  cmd->add_option("--dt", o->time_step, "Time step at real size, s (scaled with --scale; above 0, at most 1e-5)")
    ->check(CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = parse_finite_number(text);
        return value && *value > 0.0 && *value <= 1e-5 ? "" : "must be a time step above 0 and at most 1e-5 s";
      },
      "SECONDS"));
  cmd->add_flag("--compare-kernels", o->compare_kernels,
                "Time the scalar and the vector kernels (AVX2, AVX-512 where the CPU has it) on one packing, alternating (JSON)");
  cmd->callback(
    [o, &exit_code]
    {
      try
      {
        exit_code = run_bench(*o);
      }
      catch (const std::exception& e)
      {
        fmt::print(stderr, "error: {}\n", e.what());
        exit_code = simulation_error;
      }
    });
}
} // namespace shearbox::app

#include "io/parameters.hpp"

#include "contact/law_registry.hpp"
#include "io/display_units.hpp"
#include "util/parse_number.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <numbers>
#include <charconv>
#include <cmath>
#include <sstream>

namespace shearbox
{
namespace
{
ParameterSpec real(std::string key, double def, std::string unit, std::string doc, double min,
                   double max, double typical_min = -1e300, double typical_max = 1e300,
                   std::string unit_hint = {})
{
  return ParameterSpec{std::move(key), ParameterType::Real, def, std::move(unit), std::move(doc),
                       min, max, typical_min, typical_max, {}, std::move(unit_hint)};
}

ParameterSpec integer(std::string key, std::int64_t def, std::string doc, double min, double max)
{
  return ParameterSpec{std::move(key), ParameterType::Integer, def, "-", std::move(doc), min, max,
                       -1e300, 1e300, {}, {}};
}

ParameterSpec text(std::string key, std::string def, std::string doc,
                   std::vector<std::string> choices)
{
  return ParameterSpec{std::move(key), ParameterType::Text, std::move(def), "-", std::move(doc),
                       -1e300, 1e300, -1e300, 1e300, std::move(choices), {}};
}

std::vector<ParameterSpec> make_table()
{
  constexpr double inf = 1e300;
  const std::string looks_mm = "looks like millimetres: lengths are in metres (1.2 mm = 1.2e-3)";
  std::vector<ParameterSpec> t;
  // --- material: Table 2 of Benmebarek & Movahedi Rad (2023) ---
  t.push_back(real("material.emod", 2e9, "Pa",
                   "Effective modulus E* of the deformability method: k_n = pi r^2 E* / L", 1.0, inf,
                   1e6, 1e12, "looks like GPa or MPa: the modulus is in pascals (2 GPa = 2e9)"));
  t.back().hint_below = true;
  t.push_back(real("material.stiffness_ratio", 1.0, "-", "Normal-to-shear stiffness ratio k_n/k_s",
                   1e-3, 1e3, 0.5, 5.0));
  t.push_back(real("material.friction", 0.3, "-", "Particle-particle Coulomb friction coefficient mu",
                   0.0, 100.0, 0.0, 2.0));
  t.push_back(real("material.rolling_friction", 0.25, "-",
                   "Rolling resistance coefficient mu_r: the rolling moment is capped at mu_r R_eff F_n", 0.0, 100.0, 0.0,
                   2.0));
  t.push_back(real("material.wall_friction", 0.0, "-",
                   "Particle-wall Coulomb friction coefficient (Table 2 of the reference: 0)", 0.0,
                   100.0, 0.0, 2.0));
  t.push_back(real("material.wall_rolling_friction", 0.0, "-",
                   "Particle-wall rolling resistance coefficient (R_eff = R at a wall); 0 = smooth "
                   "walls: the reference gives particle-wall friction 0 and no wall rolling "
                   "resistance",
                   0.0, 100.0, 0.0, 2.0));
  t.push_back(real("material.density", 2600.0, "kg/m^3", "Particle density", 1.0, inf, 100.0,
                   25000.0, "looks like g/cm^3: density is in kg/m^3 (2.6 g/cm^3 = 2600)"));
  t.back().hint_below = true;
  t.push_back(real("material.local_damping", 0.5, "-",
                   "PFC local damping alpha: F_d = -alpha abs(F) sign(v) on each degree of freedom",
                   0.0, 0.99));
  t.push_back(real("material.normal_damping", 0.0, "-",
                   "Normal viscous dashpot, fraction beta_n of critical damping 2 sqrt(m* k_n)", 0.0,
                   1.0));
  t.push_back(real("material.shear_damping", 0.0, "-",
                   "Shear viscous dashpot, fraction beta_s of critical damping (off while sliding)",
                   0.0, 1.0));
  t.push_back(real("material.rolling_damping", 0.3, "-",
                   "Viscous rolling damping of contact.rolling = linear_damped, fraction eta_r of "
                   "critical rolling damping 2 sqrt(I_r k_r) (Ai et al. 2011, type C)",
                   0.0, 1.0));
  t.push_back(real("material.surface_tension", 0.0728, "N/m",
                   "Surface tension gamma of the liquid of contact.cohesion = capillary (water at "
                   "20 C: 0.0728); a bridge pulls its grains together with up to 2 pi R gamma "
                   "cos(theta)",
                   0.0, 100.0, 0.0, 1.0));
  t.push_back(real("material.contact_angle", 0.0, "rad",
                   "Liquid-solid contact angle theta of the capillary bridges (0 = fully wetting)",
                   0.0, 1.5));
  t.push_back(real("material.bridge_volume_ratio", 0.01, "-",
                   "Liquid volume of one capillary bridge over R^3, R = 2 R1 R2 / (R1 + R2) (about "
                   "w (rho_s / rho_w) (8 pi / 3) / Z for water content w and Z contacts per grain; "
                   "docs/effects.md)",
                   1e-6, 0.5, 1e-5, 0.1));
  // --- contact law slots: the names come from core/contact/law_registry.cpp ---
  t.push_back(text("contact.normal", "linear", "Normal force law", law_names(LawSlot::Normal)));
  t.push_back(text("contact.damping", "viscous",
                   "Damping law (viscous dashpots with material.*_damping; 0 disables them)",
                   law_names(LawSlot::Damping)));
  t.push_back(text("contact.tangential", "coulomb", "Tangential force law",
                   law_names(LawSlot::Tangential)));
  t.push_back(text("contact.rolling", "linear",
                   "Rolling resistance law (linear_damped adds viscous rolling damping, "
                   "material.rolling_damping)",
                   law_names(LawSlot::Rolling)));
  t.push_back(text("contact.cohesion", "none",
                   "Cohesion between grains: 'capillary' = liquid bridges of a moist sand (Willett "
                   "et al. 2000; material.surface_tension, contact_angle, bridge_volume_ratio); the "
                   "walls stay dry",
                   law_names(LawSlot::Cohesion)));
  // --- specimen ---
  t.push_back(real("specimen.porosity", 0.41, "-",
                   "Porosity of the specimen in the closed box: it sets the number of grains, and "
                   "specimen.porosity_control = friction prepares the specimen to it (with 'none' "
                   "specimen.generation_friction sets how densely the grains pack)", 0.33, 0.6));
  t.push_back(real("specimen.diameter_min", 1.2e-3, "m", "Smallest particle diameter (before scale)",
                   1e-7, inf, 1e-5, 0.05, looks_mm));
  t.push_back(real("specimen.diameter_max", 2.15e-3, "m", "Largest particle diameter (before scale)",
                   1e-7, inf, 1e-5, 0.05, looks_mm));
  t.push_back(text("specimen.size_distribution", "number",
                   "Diameters uniform by number, or uniform by mass (number density ~ D^-3)",
                   {"number", "mass"}));
  t.push_back(text("specimen.grain_shape", "sphere",
                   "Grain shape: 'sphere', or 'clump' = a rigid row of specimen.clump_spheres equal "
                   "overlapping spheres, specimen.clump_aspect_ratio long per wide, whose volume is "
                   "that of the sphere of the sampled diameter (docs/effects.md, shape)",
                   {"sphere", "clump"}));
  t.push_back(integer("specimen.clump_spheres", 2,
                      "Member spheres of a clump, in a row (specimen.grain_shape = 'clump')", 2, 8));
  t.push_back(real("specimen.clump_aspect_ratio", 1.5, "-",
                   "Length over width of a clump (above 1, at most 0.95 x specimen.clump_spheres "
                   "so that neighbouring members overlap)",
                   1.01, 8.0, 1.1, 2.0));
  t.push_back(real("specimen.scale", 1.0, "-",
                   "Parallel-gradation scale factor applied to both diameters (x2, x3 up-scaling)",
                   0.1, 20.0, 1.0, 5.0));
  t.push_back(integer("specimen.seed", 1, "Random seed of the generation (same seed, same specimen)",
                      0, 9e18));
  t.push_back(text("specimen.method", "expansion",
                   "How the specimen is made: 'expansion' grows spheres from 60 % of their size in "
                   "a loose cloud taller than the box (specimen.generation_porosity); 'distribute' "
                   "places them at full size in the box regardless of overlap and relaxes the "
                   "overlaps calming every step, as the reference's PFC 'ball distribute' did",
                   {"expansion", "distribute"}));
  t.push_back(real("specimen.generation_friction", 0.1, "-",
                   "Particle friction while the spheres grow; lower values pack denser (the knob "
                   "for dense, medium and loose specimens)",
                   0.0, 100.0, 0.0, 2.0));
  t.push_back(text("specimen.porosity_control", "none",
                   "How the porosity is reached: 'none' packs at specimen.generation_friction as "
                   "given; 'friction' starts there and lowers the generation friction step by step "
                   "while the specimen is held at the test's normal stress, until its porosity is "
                   "within specimen.porosity_tolerance of specimen.porosity (start loose: "
                   "generation_friction about the material friction)",
                   {"none", "friction"}));
  t.push_back(real("specimen.porosity_tolerance", 0.005, "-",
                   "How close to specimen.porosity the 'friction' porosity control must come", 1e-4,
                   0.05));
  t.push_back(real("specimen.generation_rolling_friction", 0.0, "-",
                   "Rolling resistance coefficient while the spheres grow", 0.0, 100.0, 0.0, 2.0));
  t.push_back(real("specimen.generation_porosity", 0.5, "-",
                   "Porosity of the loose cloud in which the spheres are grown (the box is that much "
                   "taller at first); must be above specimen.porosity and below jamming",
                   0.4, 0.9));
  t.push_back(integer("specimen.growth_steps", 10000,
                      "Steps of the generation stage: radii grow from 60 % to full size in the loose "
                      "cloud (expansion), or the overlaps relax (distribute); counted at 0.5 x the "
                      "undamped critical step (a run at a smaller step takes more, in the same time)", 100,
                      1e9));
  t.push_back(real("specimen.deposition_velocity", 0.5, "m/s",
                   "Largest cap speed while the grown cloud settles under gravity and is pressed "
                   "to the target stress",
                   1e-6, 100.0, 1e-3, 10.0));
  t.push_back(real("specimen.equilibrium_ratio", 1e-3, "-",
                   "Equilibrium when the mean unbalanced-force ratio falls below this", 1e-9, 1.0));
  t.push_back(integer("specimen.max_equilibrium_steps", 400000,
                      "Give up cycling to equilibrium after this many steps (with porosity control: at each "
                      "generation friction); counted as specimen.growth_steps", 0, 1e12));
  // --- box: Section 2.2 ---
  t.push_back(real("box.length", 0.06, "m", "Box length L along the shear direction x", 1e-6, inf,
                   1e-3, 2.0, looks_mm));
  t.push_back(real("box.width", 0.06, "m", "Box width B along y", 1e-6, inf, 1e-3, 2.0, looks_mm));
  t.push_back(real("box.height", 0.024, "m", "Specimen box height H; split at H/2", 1e-6, inf, 1e-3,
                   2.0, looks_mm));
  t.push_back(real("box.upper_extension", 0.006, "m",
                   "How far the upper box side walls reach above H (room for the cap to rise)", 0.0,
                   inf, 0.0, 1.0, looks_mm));
  t.push_back(real("box.gap_wall_length", 0.02, "m",
                   "Length of the two horizontal walls closing the gap beside the shear plane", 0.0,
                   inf, 0.0, 1.0, looks_mm));
  t.push_back(real("box.gap", 0.0, "m",
                   "Opening between the box halves set before shearing: the upper box is lifted "
                   "this far (at the shear velocity, the cap servo holding sigma_n) once the "
                   "specimen is consolidated; grains that leave the box through the opening are "
                   "removed and counted. 0 = the halves touch, as in the reference",
                   0.0, inf, 0.0, 0.01, looks_mm));
  t.push_back(real("box.upper_box_mass", 0.0, "kg",
                   "Mass of the upper box frame, free to move vertically once shearing starts (its "
                   "weight rides on the sand through the wall friction, material.wall_friction; it "
                   "comes to rest on the lower frame if that cannot carry it). 0 = the frame is "
                   "held where the gap screws set it",
                   0.0, 1e3, 0.0, 20.0));
  // --- test protocol ---
  t.push_back(real("test.normal_stress", 160e3, "Pa", "Target normal stress of the servo-controlled cap",
                   1.0, inf, 1e3, 1e8, "looks like kPa: stresses are in pascals (160 kPa = 160e3)"));
  t.back().hint_below = true;
  t.push_back(real("test.shear_velocity", 0.01, "m/s", "Lower box velocity in +x during shear", 1e-9,
                   inf, 1e-6, 1.0, "looks like mm/s: velocities are in m/s (10 mm/s = 0.01)"));
  t.push_back(real("test.shear_displacement", 0.008, "m", "Shear the lower box this far", 0.0, inf,
                   1e-5, 0.05, looks_mm));
  t.push_back(ParameterSpec{"test.snapshot_displacements", ParameterType::RealList,
                            std::vector<double>{0.0, 0.002, 0.004, 0.006, 0.008}, "m",
                            "Shear displacements at which all particles and contacts are saved", 0.0,
                            inf, 0.0, 0.05, {}, looks_mm});
  t.push_back(real("test.servo_relaxation", 0.5, "-",
                   "Servo gain factor: cap velocity = factor * A * stress error / (sum k_n * dt), at 0.5 x "
                   "the undamped critical step (scaled at another step to the same physical rate)",
                   1e-3, 1.0));
  t.push_back(real("test.servo_max_velocity", 0.05, "m/s",
                   "Largest cap speed the servo may use: the cap follows a dilation of at most "
                   "this / test.shear_velocity mm per mm of shear (a config warns below 0.7)",
                   1e-9, inf, 1e-5, 10.0));
  t.push_back(integer("test.servo_integral_steps", 200,
                      "Integral action of the cap servo during consolidation and shear: its "
                      "integral velocity grows by the proportional velocity / this many steps, so "
                      "a dilating specimen is held at the target stress; 0 = proportional only; counted "
                      "as specimen.growth_steps",
                      0, 1e9));
  t.push_back(real("test.stress_tolerance", 0.01, "-",
                   "Consolidation ends when the relative stress error stays below this", 1e-6,
                   0.5));
  t.push_back(integer("test.max_consolidation_steps", 1000000,
                      "Give up consolidation after this many steps; counted as specimen.growth_steps", 100, 1e12));
  // --- solver ---
  t.push_back(real("solver.time_step", 0.0, "s", "Time step; 0 = automatic (safety * critical)", 0.0,
                   1.0, 0.0, 1e-3));
  t.push_back(real("solver.safety_factor", 0.75, "-",
                   "Automatic time step = factor * the single-contact critical step of the lightest "
                   "grain at a wall, min(sqrt(m / k_n), sqrt(I / 2 k_s R^2)); a shaken packing at "
                   "160 kPa stays stable to 1.5 and not at 1.7; 0.75 and 0.5 give the same curves "
                   "within the scatter of packings, 0.5 is 1.5 x slower (docs/time_step.md)",
                   1e-4, 1.0));
  t.push_back(real("solver.density_scale", 1.0, "-",
                   "Inertial mass multiplier (density scaling, 1 = off); gravity uses real mass",
                   1.0, 1e12));
  t.push_back(real("solver.gravity", 9.81, "m/s^2", "Gravitational acceleration along -z", 0.0,
                   1e4));
  t.push_back(real("solver.skin", 0.0, "m",
                   "Verlet skin of the neighbour lists; 0 = automatic (0.05 x smallest diameter)",
                   0.0, inf, 0.0, 0.05, looks_mm));
  t.push_back(integer("solver.threads", 0, "Worker threads; 0 = all cores", 0, 1024));
  t.push_back(integer("solver.neighbour_rebuild_interval", 0,
                      "Also rebuild the neighbour lists every this many steps; 0 = only when a "
                      "contact could be missed. Changes no result (a check of exactly that)",
                      0, 1e12));
  // --- output ---
  t.push_back(integer("output.curve_points", 400,
                      "Number of recorded points over the shear stage (plus every stage change)", 2,
                      1e8));
  t.push_back(real("output.checkpoint_interval", 300.0, "s",
                   "Write a checkpoint to continue the run from (shearbox run --resume) every this "
                   "many seconds of wall time; 0 = never",
                   0.0, 1e9));
  t.push_back(integer("output.stage_record_interval", 2000,
                      "Record a point every this many steps during generation and consolidation",
                      1, 1e12));
  return t;
}

bool is_number_type(ParameterType t)
{
  return t == ParameterType::Real || t == ParameterType::Integer || t == ParameterType::RealList;
}

std::string type_name(ParameterType t)
{
  switch (t)
  {
    case ParameterType::Real: return "a number";
    case ParameterType::Integer: return "a whole number";
    case ParameterType::Boolean: return "true or false";
    case ParameterType::Text: return "a string";
    case ParameterType::RealList: return "a list of numbers";
  }
  return "?";
}

std::string allowed_text(const ParameterSpec& spec)
{
  if (spec.type == ParameterType::Text)
    return fmt::format("one of: {}", fmt::join(spec.choices, ", "));
  std::string range;
  if (spec.min > -1e299 && spec.max < 1e299)
    range = fmt::format(" between {} and {}", spec.min, spec.max);
  else if (spec.min > -1e299)
    range = fmt::format(" >= {}", spec.min);
  else if (spec.max < 1e299)
    range = fmt::format(" <= {}", spec.max);
  const std::string unit = spec.unit == "-" ? "" : fmt::format(" (in {})", spec.unit);
  return type_name(spec.type) + range + unit;
}

[[noreturn]] void reject(const ParameterSpec& spec, const std::string& value, const std::string& why)
{
  throw ConfigError(fmt::format("{} = {}: {}; allowed: {}", spec.key, value, why, allowed_text(spec)));
}

void check_range(const ParameterSpec& spec, double x, const std::string& shown)
{
  if (!std::isfinite(x))
    reject(spec, shown, "not a finite number");
  if (x < spec.min || x > spec.max)
    reject(spec, shown, "out of range");
}

/// Converts `value` to the spec's type where that is lossless (an integer written as 2 for a real).
ParameterValue coerce(const ParameterSpec& spec, const ParameterValue& value)
{
  // Strings are shown quoted, so that "0.3" given for a number does not read like 0.3.
  const auto* given_text = std::get_if<std::string>(&value);
  const std::string shown = given_text ? fmt::format("\"{}\"", *given_text) : format_value(value);
  switch (spec.type)
  {
    case ParameterType::Real:
      if (const auto* d = std::get_if<double>(&value))
        return (check_range(spec, *d, shown), *d);
      if (const auto* i = std::get_if<std::int64_t>(&value))
        return (check_range(spec, double(*i), shown), double(*i));
      break;
    case ParameterType::Integer:
      if (const auto* i = std::get_if<std::int64_t>(&value))
        return (check_range(spec, double(*i), shown), *i);
      if (const auto* d = std::get_if<double>(&value); d && std::floor(*d) == *d && std::abs(*d) < 9e18)
        return (check_range(spec, *d, shown), std::int64_t(*d));
      break;
    case ParameterType::Boolean:
      if (std::holds_alternative<bool>(value))
        return value;
      break;
    case ParameterType::Text:
      if (const auto* s = std::get_if<std::string>(&value))
      {
        if (std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end())
          reject(spec, shown, "unknown choice");
        return value;
      }
      break;
    case ParameterType::RealList:
      if (const auto* l = std::get_if<std::vector<double>>(&value))
      {
        for (double x : *l)
          check_range(spec, x, shown);
        return value;
      }
      if (const auto* d = std::get_if<double>(&value))
        return (check_range(spec, *d, shown), std::vector<double>{*d});
      if (const auto* i = std::get_if<std::int64_t>(&value)) // `= 0` as `= [0]`
        return (check_range(spec, double(*i), shown), std::vector<double>{double(*i)});
      break;
  }
  // The variant alternatives are declared in ParameterType order.
  const std::string given = type_name(static_cast<ParameterType>(value.index()));
  reject(spec, shown, fmt::format("wrong type ({} given)", given));
}

std::optional<double> parse_double(const std::string& s)
{
  double x = 0;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, x);
  if (ec != std::errc() || ptr != end)
    return std::nullopt;
  return x;
}


/// Levenshtein distance: insertions, deletions and substitutions to turn `a` into `b`.
std::size_t edit_distance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

const ParameterSpec& spec_or_throw(const std::string& key)
{
  if (const ParameterSpec* spec = find_parameter(key))
    return *spec;
  // Suggest keys that share the last component, since a wrong section is the usual mistake.
  // Then keys that contain it, then names within one or two typing errors (a misspelled name).
  const std::string tail = key.substr(key.find('.') == std::string::npos ? 0 : key.find('.') + 1);
  std::vector<std::string> near;
  const auto collect = [&near](auto&& matches)
  {
    if (near.empty())
      for (const ParameterSpec& s : parameter_table())
        if (matches(s.key))
          near.push_back(s.key);
  };
  if (!tail.empty())
  {
    collect([&tail](const std::string& k) { return k.ends_with("." + tail); });
    collect([&tail](const std::string& k) { return k.find(tail) != std::string::npos; });
  }
  const std::size_t typos = std::min<std::size_t>(2, tail.size() / 3);
  collect([&tail, typos](const std::string& k)
          { return edit_distance(k.substr(k.find('.') + 1), tail) <= typos; });
  const std::string hint =
    near.empty() ? "run `shearbox params` for the list" : fmt::format("did you mean {}?", fmt::join(near, " or "));
  throw ConfigError(fmt::format("unknown parameter '{}'; {}", key, hint));
}
} // namespace

const std::vector<ParameterSpec>& parameter_table()
{
  static const std::vector<ParameterSpec> table = make_table();
  return table;
}

const ParameterSpec* find_parameter(const std::string& key)
{
  for (const ParameterSpec& s : parameter_table())
    if (s.key == key)
      return &s;
  return nullptr;
}

std::string format_value(const ParameterValue& value)
{
  return std::visit(
    [](const auto& v) -> std::string
    {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, std::vector<double>>)
        return fmt::format("[{}]", fmt::join(v, ", "));
      else if constexpr (std::is_same_v<T, bool>)
        return v ? "true" : "false";
      else
        return fmt::format("{}", v);
    },
    value);
}

Parameters::Parameters()
{
  for (const ParameterSpec& s : parameter_table())
    values_[s.key] = s.default_value;
}

void Parameters::set(const std::string& key, const ParameterValue& value)
{
  values_[key] = coerce(spec_or_throw(key), value);
}

void Parameters::set_from_text(const std::string& key, const std::string& raw, double bare_to_si)
{
  const ParameterSpec& spec = spec_or_throw(key);
  const std::string s = trimmed(raw);
  const Unit bare{bare_to_si == 1.0 ? spec.unit : display_unit(spec).name, bare_to_si};
  switch (spec.type)
  {
    case ParameterType::Real:
      return set(key, parse_quantity(spec, s, bare));
    case ParameterType::Integer:
      if (auto x = parse_double(s))
        return set(key, *x);
      reject(spec, s, "not a number");
    case ParameterType::Boolean:
      if (s == "true" || s == "false")
        return set(key, s == "true");
      reject(spec, s, "not a boolean");
    case ParameterType::Text:
      return set(key, s);
    case ParameterType::RealList:
    {
      std::string body = s;
      if (!body.empty() && body.front() == '[' && body.back() == ']')
        body = body.substr(1, body.size() - 2);
      std::vector<double> list;
      std::stringstream in(body);
      for (std::string item; std::getline(in, item, ',');)
      {
        if (trimmed(item).empty())
          continue;
        list.push_back(parse_quantity(spec, trimmed(item), bare));
      }
      return set(key, list);
    }
  }
}

const ParameterValue& Parameters::value(const std::string& key) const
{
  auto it = values_.find(key);
  if (it == values_.end())
    throw ConfigError(fmt::format("unknown parameter '{}'", key));
  return it->second;
}

double Parameters::real(const std::string& key) const { return std::get<double>(value(key)); }
std::int64_t Parameters::integer(const std::string& key) const
{
  return std::get<std::int64_t>(value(key));
}
bool Parameters::flag(const std::string& key) const { return std::get<bool>(value(key)); }
const std::string& Parameters::text(const std::string& key) const
{
  return std::get<std::string>(value(key));
}
const std::vector<double>& Parameters::real_list(const std::string& key) const
{
  return std::get<std::vector<double>>(value(key));
}

double expected_grains(const Parameters& p)
{
  const double scale = p.real("specimen.scale");
  const double d_min = scale * p.real("specimen.diameter_min"), d_max = scale * p.real("specimen.diameter_max");
  // Mean cube of a diameter uniform by number in [d_min, d_max].
  const double mean_cube =
    d_max > d_min ? (std::pow(d_max, 4) - std::pow(d_min, 4)) / (4.0 * (d_max - d_min)) : std::pow(d_min, 3);
  const double solid = (1.0 - p.real("specimen.porosity")) * p.real("box.length") * p.real("box.width") *
                       p.real("box.height");
  return solid / (std::numbers::pi / 6.0 * mean_cube);
}

void Parameters::validate() const
{
  const double scale = real("specimen.scale");
  const double dmin = real("specimen.diameter_min") * scale;
  const double dmax = real("specimen.diameter_max") * scale;
  if (dmin > dmax)
    throw ConfigError(fmt::format(
      "specimen.diameter_min = {} is larger than specimen.diameter_max = {}; the minimum must not "
      "exceed the maximum",
      real("specimen.diameter_min"), real("specimen.diameter_max")));
  const double half_height = 0.5 * real("box.height");
  const double smallest_box = std::min({real("box.length"), real("box.width"), half_height});
  if (dmax >= smallest_box)
    throw ConfigError(fmt::format(
      "the box is too small for the particles: the largest diameter {} m (diameter_max x scale) "
      "must be smaller than the smallest box dimension (length, width, height/2) = {} m",
      dmax, smallest_box));
  {
    // A box of sand far finer than its size would fill the memory long before it ran. Some 10 kB
    // a sphere (19 338 take 197 MB).
    const double spheres = expected_grains(*this);
    constexpr double most_spheres = 5e6;
    if (spheres > most_spheres)
      throw ConfigError(fmt::format("the box would hold about {:.3g} spheres of {:.3g}-{:.3g} mm, more than the {:g} "
                                    "(some 50 GB of memory) shearbox takes: use larger grains (specimen.scale) or a "
                                    "smaller box", spheres, 1e3 * dmin, 1e3 * dmax, most_spheres));
  }
  const double shear = real("test.shear_displacement");
  if (shear >= 0.5 * real("box.length"))
    throw ConfigError(fmt::format("test.shear_displacement = {} m must be less than half of "
                                  "box.length = {} m",
                                  shear, real("box.length")));
  if (real("box.gap_wall_length") < shear + dmax)
    throw ConfigError(fmt::format(
      "box.gap_wall_length = {} m must cover the shear displacement plus one particle ({} m), or "
      "particles fall out of the gap beside the shear plane",
      real("box.gap_wall_length"), shear + dmax));
  if (real("box.upper_extension") < 0.5 * dmax)
    throw ConfigError(fmt::format("box.upper_extension = {} m must be at least half the largest "
                                  "particle diameter ({} m) so the cap can rise without opening "
                                  "a gap under the upper box walls",
                                  real("box.upper_extension"), 0.5 * dmax));
  if (real("specimen.generation_porosity") <= real("specimen.porosity"))
    throw ConfigError(fmt::format("specimen.generation_porosity = {} must be larger than "
                                  "specimen.porosity = {}: the spheres grow in a looser cloud",
                                  real("specimen.generation_porosity"), real("specimen.porosity")));
  if (text("specimen.grain_shape") == "clump" &&
      real("specimen.clump_aspect_ratio") > 0.95 * double(integer("specimen.clump_spheres")))
    throw ConfigError(fmt::format(
      "specimen.clump_aspect_ratio = {} is too long for specimen.clump_spheres = {}: neighbouring "
      "members must overlap (ratio at most 0.95 x the member count, {})",
      real("specimen.clump_aspect_ratio"), integer("specimen.clump_spheres"),
      0.95 * double(integer("specimen.clump_spheres"))));
  for (double d : real_list("test.snapshot_displacements"))
    if (d > shear + 1e-12)
      throw ConfigError(fmt::format("test.snapshot_displacements contains {} m, beyond "
                                    "test.shear_displacement = {} m",
                                    d, shear));
}

std::string unit_slip_hint(const ParameterSpec& spec, double x)
{
  const bool below = x < spec.typical_min, above = x > spec.typical_max;
  return (spec.hint_below ? below : above) ? spec.unit_hint : std::string();
}

std::vector<std::string> Parameters::unit_warnings() const
{
  std::vector<std::string> warnings;
  bool grains_warned = false; // a key of the grain count below already looks like a unit slip
  for (const ParameterSpec& spec : parameter_table())
  {
    if (!is_number_type(spec.type))
      continue;
    std::vector<double> xs;
    if (spec.type == ParameterType::RealList)
      xs = real_list(spec.key);
    else
      xs = {spec.type == ParameterType::Real ? real(spec.key) : double(integer(spec.key))};
    for (double x : xs)
      if (x != 0.0 && (x < spec.typical_min || x > spec.typical_max))
      {
        const std::string slip = unit_slip_hint(spec, x);
        const std::string hint = slip.empty() ? std::string("unusual value") : slip;
        warnings.push_back(fmt::format("{} = {} {} is outside the usual range [{}, {}]: {}", spec.key,
                                       x, spec.unit, spec.typical_min, spec.typical_max, hint));
        grains_warned = grains_warned || spec.key.rfind("box.", 0) == 0 || spec.key == "specimen.scale" ||
                        spec.key == "specimen.porosity" || spec.key.rfind("specimen.diameter_", 0) == 0;
        break;
      }
  }
  // Each value may be usual and the box still hold a handful of grains, which is no sand.
  if (const double grains = expected_grains(*this); !grains_warned && grains > 0.0 && grains < 100.0)
    warnings.push_back(fmt::format("the box would hold only about {:.0f} grains (the reference's holds about 19 000, "
                                   "x3 grains about 700): too few to form a shear band; check specimen.scale, the "
                                   "diameters and the box",
                                   grains));
  // The cap follows a dilation of at most servo_max / shear_velocity mm per mm; this model's dense
  // specimens dilate at up to about 0.6 (paper_full's mu_r sweep: 0.63), and a cap that cannot
  // follow lets sigma_n climb (2.3 x the target at 0.1 m/s with the limit 0.05).
  if (const double shear = real("test.shear_velocity"), cap = real("test.servo_max_velocity");
      shear > 0.0 && cap > 0.0 && cap < 0.7 * shear)
    warnings.push_back(fmt::format("test.servo_max_velocity = {:g} m/s lets the cap follow a dilation no "
                                   "steeper than {:.2f} mm per mm at test.shear_velocity = {:g} m/s, and "
                                   "dense specimens dilate at up to about 0.6: sigma_n would rise above its "
                                   "target; raise the limit to {:g} m/s or more",
                                   cap, cap / shear, shear, 0.7 * shear));
  return warnings;
}

double as_number(const ParameterValue& value)
{
  return std::visit(
    [](const auto& x) -> double
    {
      using T = std::decay_t<decltype(x)>;
      if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::int64_t> || std::is_same_v<T, bool>)
        return static_cast<double>(x);
      else
        return std::nan("");
    },
    value);
}

} // namespace shearbox

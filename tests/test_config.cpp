// Parameters and configuration files: the defaults of the reference study, the shipped configs,
// the messages for unknown keys, wrong types, out-of-range values and syntax errors, unit
// warnings, cross-parameter checks, --set overrides and the to_toml() round trip.
#include "io/config.hpp"
#include "measure/inertial_number.hpp"
#include "io/parameters.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using shearbox::ConfigError;
using shearbox::Parameters;
using shearbox::ParameterSpec;
using shearbox::ParameterType;
using shearbox::ParameterValue;

/// The message of the ConfigError that `action` throws; a test failure if it throws none.
std::string config_error(const std::function<void()>& action)
{
  try
  {
    action();
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return {};
}

/// Whether `text` contains every one of `parts`; names the missing one and shows the text if not.
::testing::AssertionResult mentions(const std::string& text, const std::vector<std::string>& parts)
{
  for (const std::string& part : parts)
    if (text.find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "'" << part << "' not in: " << text;
  return ::testing::AssertionSuccess();
}

Parameters parse(const std::string& toml)
{
  return shearbox::parse_config(toml, "test.toml");
}

/// parse_config followed by validate().
Parameters parse_valid(const std::string& toml)
{
  Parameters p = parse(toml);
  p.validate();
  return p;
}

fs::path config_dir()
{
  return fs::path(SHEARBOX_SOURCE_DIR) / "resources" / "configs";
}

// ---------------------------------------------------------------------------------------------
// The parameter table and its defaults

TEST(ParameterDefaults, EqualTable2OfTheReferenceStudy)
{
  const Parameters p;
  EXPECT_DOUBLE_EQ(p.real("material.emod"), 2e9);
  EXPECT_DOUBLE_EQ(p.real("material.stiffness_ratio"), 1.0);
  EXPECT_DOUBLE_EQ(p.real("material.density"), 2600.0);
  EXPECT_DOUBLE_EQ(p.real("material.local_damping"), 0.5);
  EXPECT_DOUBLE_EQ(p.real("material.friction"), 0.3);
  EXPECT_DOUBLE_EQ(p.real("material.wall_friction"), 0.0);
  EXPECT_DOUBLE_EQ(p.real("material.rolling_friction"), 0.25);
  EXPECT_DOUBLE_EQ(p.real("specimen.porosity"), 0.41);
  EXPECT_DOUBLE_EQ(p.real("specimen.diameter_min"), 1.2e-3);
  EXPECT_DOUBLE_EQ(p.real("specimen.diameter_max"), 2.15e-3);
  EXPECT_DOUBLE_EQ(p.real("specimen.scale"), 1.0);
  EXPECT_DOUBLE_EQ(p.real("box.length"), 0.06);
  EXPECT_DOUBLE_EQ(p.real("box.width"), 0.06);
  EXPECT_DOUBLE_EQ(p.real("box.height"), 0.024);
  EXPECT_DOUBLE_EQ(p.real("test.shear_velocity"), 0.01);
  EXPECT_DOUBLE_EQ(p.real("test.shear_displacement"), 0.008);
}

TEST(ParameterDefaults, ValidateAndGiveNoUnitWarnings)
{
  const Parameters p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.unit_warnings(), std::vector<std::string>{});
}

TEST(ParameterTable, KeysAreUniqueSectionDotNameWithDocAndUnit)
{
  std::set<std::string> seen;
  for (const ParameterSpec& spec : shearbox::parameter_table())
  {
    EXPECT_TRUE(seen.insert(spec.key).second) << "duplicate key " << spec.key;
    const auto dot = spec.key.find('.');
    ASSERT_NE(dot, std::string::npos) << spec.key;
    EXPECT_GT(dot, 0U) << spec.key;
    EXPECT_LT(dot + 1, spec.key.size()) << spec.key;
    EXPECT_EQ(spec.key.find('.', dot + 1), std::string::npos) << spec.key;
    EXPECT_FALSE(spec.doc.empty()) << spec.key;
    EXPECT_FALSE(spec.unit.empty()) << spec.key;
    EXPECT_EQ(shearbox::find_parameter(spec.key), &spec);
  }
  EXPECT_EQ(shearbox::find_parameter("material.bogus"), nullptr);
}

TEST(ParameterTable, EveryDefaultHasTheDeclaredTypeAndLiesWithinItsLimits)
{
  const Parameters p;
  for (const ParameterSpec& spec : shearbox::parameter_table())
  {
    // The variant alternatives are declared in the order of ParameterType.
    EXPECT_EQ(spec.default_value.index(), static_cast<std::size_t>(spec.type)) << spec.key;
    EXPECT_EQ(p.value(spec.key), spec.default_value) << spec.key;
    // Setting the default again goes through the same checks as a user value.
    EXPECT_NO_THROW(Parameters().set(spec.key, spec.default_value)) << spec.key;
    if (spec.type == ParameterType::Text)
    {
      EXPECT_NE(std::find(spec.choices.begin(),
                          spec.choices.end(),
                          std::get<std::string>(spec.default_value)),
                spec.choices.end())
        << spec.key;
    }
  }
  EXPECT_EQ(p.values().size(), shearbox::parameter_table().size());
}

TEST(ParameterTable, AccessorsOfTheWrongKindOrAnUnknownKeyThrow)
{
  const Parameters p;
  EXPECT_EQ(p.integer("specimen.seed"), 1);
  EXPECT_EQ(p.text("specimen.size_distribution"), "number");
  EXPECT_EQ(p.real_list("test.snapshot_displacements"),
            (std::vector<double>{ 0.0, 0.002, 0.004, 0.006, 0.008 }));
  EXPECT_THROW((void)p.real("specimen.seed"), std::bad_variant_access);
  EXPECT_TRUE(
    mentions(config_error([&] { (void)p.real("material.bogus"); }), { "material.bogus" }));
}

// ---------------------------------------------------------------------------------------------
// The shipped configuration files

TEST(ShippedConfigs, EveryFileParsesValidatesAndGivesNoUnitWarnings)
{
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(config_dir()))
  {
    if (entry.path().extension() != ".toml")
      continue;
    names.insert(entry.path().filename().string());
    SCOPED_TRACE(entry.path().string());
    Parameters p;
    ASSERT_NO_THROW(p = shearbox::load_config(entry.path()));
    EXPECT_NO_THROW(p.validate());
    EXPECT_EQ(p.unit_warnings(), std::vector<std::string>{});
  }
  for (const char* expected : { "calibration_40kPa.toml",
                                "calibration_80kPa.toml",
                                "calibration_160kPa.toml",
                                "calibration_40kPa_x3.toml",
                                "calibration_80kPa_x3.toml",
                                "calibration_160kPa_x3.toml",
                                "demo.toml" })
    EXPECT_EQ(names.count(expected), 1U) << expected << " missing from " << config_dir();
}

TEST(ShippedConfigs, CalibrationFilesHaveTheirNormalStressScaleAndTable2Values)
{
  const Parameters defaults;
  for (const int kpa : { 40, 80, 160 })
    for (const bool x3 : { false, true })
    {
      const std::string name =
        "calibration_" + std::to_string(kpa) + "kPa" + (x3 ? "_x3" : "") + ".toml";
      SCOPED_TRACE(name);
      Parameters p;
      ASSERT_NO_THROW(p = shearbox::load_config(config_dir() / name));
      EXPECT_DOUBLE_EQ(p.real("test.normal_stress"), kpa * 1e3);
      EXPECT_DOUBLE_EQ(p.real("specimen.scale"), x3 ? 3.0 : 1.0);
      // Apart from the stress and the scale, a calibration file is Table 2, i.e. the defaults.
      for (const auto& [key, value] : p.values())
      {
        if (key != "test.normal_stress" && key != "specimen.scale")
        {
          EXPECT_EQ(value, defaults.value(key)) << key;
        }
      }
    }
}

TEST(ShippedConfigs, TheTeachingDemoRespectsTheBoxToGrainRuleAndIsQuasiStatic)
{
  Parameters p;
  ASSERT_NO_THROW(p = shearbox::load_config(config_dir() / "demo.toml"));
  EXPECT_NO_THROW(p.validate());
  // ASTM D3080: the box at least 10 largest grains wide, the specimen at least 6 high.
  const double dmax = p.real("specimen.diameter_max") * p.real("specimen.scale");
  EXPECT_GE(std::min(p.real("box.length"), p.real("box.width")), 10.0 * dmax);
  EXPECT_GE(p.real("box.height"), 6.0 * dmax);
  EXPECT_LT(shearbox::inertial_number(p), shearbox::quasi_static_inertial_number);
}

TEST(ShippedConfigs, EveryShippedConfigShearsQuasiStatically)
{
  for (const auto& entry : fs::directory_iterator(config_dir()))
  {
    SCOPED_TRACE(entry.path().filename().string());
    const Parameters p = shearbox::load_config(entry.path());
    EXPECT_LT(shearbox::inertial_number(p), shearbox::quasi_static_inertial_number);
  }
}

// ---------------------------------------------------------------------------------------------
// Messages for unusable configuration text

TEST(ConfigErrors, UnknownKeyNamesTheKeyFileAndLine)
{
  const std::string message =
    config_error([] { parse("[material]\nfriction = 0.3\n\nbogus = 1\n"); });
  EXPECT_TRUE(mentions(message, { "test.toml:4", "material.bogus", "unknown parameter" }));
}

TEST(ConfigErrors, UnknownKeyInAFileNamesThePathAndLine)
{
  std::random_device random;
  const fs::path path =
    fs::temp_directory_path() / ("shearbox_config_" + std::to_string(random()) + ".toml");
  {
    std::ofstream out(path);
    out << "# comment\n[test]\nnormal_stress = 80e3\nnormal_strees = 80e3\n";
  }
  const std::string message = config_error([&] { shearbox::load_config(path); });
  fs::remove(path);
  EXPECT_TRUE(mentions(message, { path.string() + ":4", "test.normal_strees" }));
}

TEST(ConfigErrors, MisspelledNameSuggestsTheRightKey)
{
  EXPECT_TRUE(mentions(config_error([] { parse("[material]\nfrictoin = 0.5\n"); }),
                       { "material.frictoin", "did you mean material.friction" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\ndiametre_max = 2e-3\n"); }),
                       { "specimen.diametre_max", "did you mean specimen.diameter_max" }));
}

TEST(ConfigErrors, MisspelledSectionSuggestsTheRightKey)
{
  EXPECT_TRUE(mentions(config_error([] { parse("[specmen]\nporosity = 0.4\n"); }),
                       { "specmen.porosity", "did you mean specimen.porosity" }));
  // The same name in another section is the likeliest intent and is offered alone.
  const std::string message = config_error([] { parse("[materail]\nfriction = 0.4\n"); });
  EXPECT_TRUE(mentions(message, { "materail.friction", "did you mean material.friction?" }));
  // A key that resembles nothing points to the list instead of guessing.
  EXPECT_TRUE(
    mentions(config_error([] { parse("[material]\nbogus = 1\n"); }), { "shearbox params" }));
}

TEST(ConfigErrors, StringForANumberNamesKeyValueAndWhatIsAllowed)
{
  const std::string message = config_error([] { parse("[material]\nfriction = \"0.3\"\n"); });
  EXPECT_TRUE(
    mentions(message, { "test.toml:2", "material.friction", "\"0.3\"", "wrong type", "a number" }));
  EXPECT_TRUE(mentions(message, { "between 0 and 100" }));
}

TEST(ConfigErrors, OtherWrongTypesAreRefused)
{
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\nseed = 1.5\n"); }),
                       { "specimen.seed", "1.5", "a whole number" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\nsize_distribution = 3\n"); }),
                       { "specimen.size_distribution", "one of: number, mass" }));
  const std::string list_message =
    config_error([] { parse("[test]\nsnapshot_displacements = [0, \"a\"]\n"); });
  EXPECT_TRUE(
    mentions(list_message, { "test.toml:2", "test.snapshot_displacements", "list of numbers" }));
  EXPECT_EQ(list_message.find("test.toml:2"), list_message.rfind("test.toml:2")) << list_message;
  EXPECT_TRUE(mentions(config_error([] { parse("[test]\nnormal_stress = true\n"); }),
                       { "test.normal_stress", "wrong type" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[box]\nlength = 1979-05-27\n"); }),
                       { "test.toml:2", "box.length" }));
}

TEST(ConfigErrors, UnknownChoiceListsTheChoices)
{
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\nsize_distribution = \"volume\"\n"); }),
                       { "specimen.size_distribution", "volume", "one of: number, mass" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[contact]\nnormal = \"hertz\"\n"); }),
                       { "contact.normal", "hertz", "linear" }));
}

TEST(ConfigErrors, OutOfRangeValuesAreRefusedWithTheKey)
{
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\ndiameter_min = -1.2e-3\n"); }),
                       { "test.toml:2", "specimen.diameter_min", "-0.0012", "out of range" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\nporosity = 0.9\n"); }),
                       { "specimen.porosity", "0.9", "out of range", "between 0.33 and 0.6" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[material]\nlocal_damping = 1.5\n"); }),
                       { "material.local_damping", "1.5", "out of range" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[test]\nsnapshot_displacements = [0, -1]\n"); }),
                       { "test.snapshot_displacements", "out of range" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[material]\nfriction = nan\n"); }),
                       { "material.friction", "not a finite number" }));
  EXPECT_TRUE(mentions(config_error([] { parse("[specimen]\ngrowth_steps = 10\n"); }),
                       { "specimen.growth_steps", "out of range" }));
}

TEST(ConfigErrors, RefusedSetLeavesTheOldValue)
{
  Parameters p;
  p.set("material.friction", 0.4);
  EXPECT_THROW(p.set("material.friction", -1.0), ConfigError);
  EXPECT_THROW(p.set("material.friction", std::string("high")), ConfigError);
  EXPECT_DOUBLE_EQ(p.real("material.friction"), 0.4);
}

TEST(ConfigErrors, TomlSyntaxErrorNamesFileAndLine)
{
  const std::string message = config_error(
    [] { shearbox::parse_config("[material]\nfriction = 0.3\ndensity = = 2\n", "b.toml"); });
  EXPECT_TRUE(mentions(message, { "b.toml:3", "TOML syntax error" }));
  EXPECT_TRUE(mentions(config_error([] { shearbox::parse_config("[material\n", "c.toml"); }),
                       { "c.toml:1", "TOML syntax error" }));
}

TEST(ConfigErrors, MissingFileNamesThePath)
{
  const fs::path path = fs::temp_directory_path() / "shearbox_no_such_dir" / "absent.toml";
  EXPECT_TRUE(mentions(config_error([&] { shearbox::load_config(path); }),
                       { path.string(), "no such file" }));
}

// ---------------------------------------------------------------------------------------------
// Unit warnings

TEST(UnitWarnings, NormalStressInKilopascalsIsFlagged)
{
  const Parameters p = parse("[test]\nnormal_stress = 160\n");
  EXPECT_NO_THROW(p.validate()); // a legal value, only suspicious
  const std::vector<std::string> warnings = p.unit_warnings();
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_TRUE(mentions(warnings[0], { "test.normal_stress", "160", "kPa", "160e3" }));
}

TEST(UnitWarnings, DiameterInMillimetresIsFlagged)
{
  Parameters p;
  p.set("specimen.diameter_min", 1.2);
  const std::vector<std::string> warnings = p.unit_warnings();
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_TRUE(mentions(warnings[0], { "specimen.diameter_min", "1.2", "millimetres" }));
}

TEST(UnitWarnings, EachSuspiciousValueIsReportedOnceAndTypicalValuesAreNot)
{
  Parameters p;
  p.set("test.normal_stress", 160e3);
  p.set("material.density", 2.6);
  p.set("test.snapshot_displacements", std::vector<double>{ 0.0, 2.0, 4.0, 8.0 });
  const std::vector<std::string> warnings = p.unit_warnings();
  ASSERT_EQ(warnings.size(), 2U);
  EXPECT_TRUE(mentions(warnings[0], { "material.density", "g/cm^3" }));
  EXPECT_TRUE(mentions(warnings[1], { "test.snapshot_displacements", "millimetres" }));
}

TEST(UnitWarnings, AHintIsGivenOnlyOnTheSideOfTheRangeItExplains)
{
  Parameters p;
  p.set("specimen.diameter_min", 1e-6); // too small: no "looks like millimetres"
  p.set("specimen.diameter_max", 2e-6);
  p.set("box.length", 0.001); // not a grain-count slip: typical, and the box still holds spheres
  std::vector<std::string> warnings = p.unit_warnings();
  ASSERT_GE(warnings.size(), 1U);
  EXPECT_TRUE(mentions(warnings[0], { "specimen.diameter_min", "unusual value" })) << warnings[0];
  EXPECT_FALSE(mentions(warnings[0], { "millimetres" })) << warnings[0];
  Parameters q;
  q.set("material.density", 2.6); // too small: the g/cm^3 hint is written for that side
  q.set("test.normal_stress", 1e9); // too large: the kPa hint is not
  warnings = q.unit_warnings();
  ASSERT_EQ(warnings.size(), 2U);
  EXPECT_TRUE(mentions(warnings[0], { "material.density", "g/cm^3" })) << warnings[0];
  EXPECT_TRUE(mentions(warnings[1], { "test.normal_stress", "unusual value" })) << warnings[1];
}

TEST(UnitWarnings, ABoxOfAHandfulOfGrainsIsFlagged)
{
  Parameters p;
  for (const char* key : { "box.length", "box.width", "box.height" })
    p.set(key, 6e-3); // every value usual, but about 48 grains of the reference sand
  p.set("test.shear_displacement", 2e-3);
  p.set("test.snapshot_displacements", std::vector<double>{ 0.0, 2e-3 });
  EXPECT_NO_THROW(p.validate());
  const std::vector<std::string> warnings = p.unit_warnings();
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_TRUE(mentions(warnings[0], { "about 48 grains", "too few" })) << warnings[0];
  Parameters also_kpa = p;
  also_kpa.set("test.normal_stress", 160.0); // another slip hides nothing
  EXPECT_EQ(also_kpa.unit_warnings().size(), 2U);
  p.set("box.length", 20e-3);
  p.set("box.width", 20e-3);
  EXPECT_EQ(p.unit_warnings(), std::vector<std::string>{}); // about 530
}

TEST(UnitWarnings, ACapTooSlowToFollowTheDilationIsFlagged)
{
  Parameters p;
  p.set("test.shear_velocity", 0.1); // the default cap limit, 0.05 m/s: half the shear speed
  const std::vector<std::string> warnings = p.unit_warnings();
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_TRUE(mentions(warnings[0], { "test.servo_max_velocity = 0.05", "no steeper than 0.50 mm per mm",
                                      "raise the limit to 0.07 m/s" })) << warnings[0];
  p.set("test.servo_max_velocity", 0.07);
  EXPECT_EQ(p.unit_warnings(), std::vector<std::string>{});
  p.set("test.shear_velocity", 0.05); // paper_full's speed, the cap's default limit
  p.set("test.servo_max_velocity", 0.05);
  EXPECT_EQ(p.unit_warnings(), std::vector<std::string>{});
}

// ---------------------------------------------------------------------------------------------
// Cross-parameter checks of validate()

TEST(Validate, MinimumDiameterAboveMaximumIsRefused)
{
  const Parameters p = parse("[specimen]\ndiameter_min = 3e-3\n");
  EXPECT_TRUE(mentions(config_error([&] { p.validate(); }),
                       { "specimen.diameter_min", "specimen.diameter_max" }));
  // Equal diameters (a monodisperse specimen) are fine.
  EXPECT_NO_THROW(parse_valid("[specimen]\ndiameter_min = 2e-3\ndiameter_max = 2e-3\n"));
}

TEST(Validate, BoxSmallerThanAParticleIsRefused)
{
  const Parameters p = parse("[specimen]\nscale = 20\n");
  EXPECT_TRUE(mentions(config_error([&] { p.validate(); }), { "box is too small", "diameter" }));
  const Parameters thin = parse("[box]\nheight = 0.004\n");
  EXPECT_TRUE(mentions(config_error([&] { thin.validate(); }), { "box is too small" }));
}

TEST(Validate, ShearDisplacementBeyondHalfTheBoxIsRefused)
{
  const Parameters p = parse("[test]\nshear_displacement = 0.031\n");
  EXPECT_TRUE(
    mentions(config_error([&] { p.validate(); }), { "test.shear_displacement", "box.length" }));
  const Parameters half = parse("[test]\nshear_displacement = 0.03\n");
  EXPECT_TRUE(mentions(config_error([&] { half.validate(); }), { "test.shear_displacement" }));
}

TEST(Validate, GapWallAndUpperExtensionMustCoverTheMotion)
{
  const Parameters gap = parse("[box]\ngap_wall_length = 0.005\n");
  EXPECT_TRUE(mentions(config_error([&] { gap.validate(); }), { "box.gap_wall_length" }));
  const Parameters cap = parse("[box]\nupper_extension = 0.0005\n");
  EXPECT_TRUE(mentions(config_error([&] { cap.validate(); }), { "box.upper_extension" }));
}

TEST(Validate, AClumpTooLongForItsMembersToOverlapIsRefused)
{
  const Parameters p = parse("[specimen]\ngrain_shape = \"clump\"\nclump_spheres = 2\nclump_aspect_ratio = 1.95\n");
  EXPECT_TRUE(mentions(config_error([&] { p.validate(); }),
                       { "specimen.clump_aspect_ratio", "specimen.clump_spheres", "overlap" }));
  // The same ratio with three members overlaps, and spheres ignore the ratio.
  EXPECT_NO_THROW(parse_valid("[specimen]\ngrain_shape = \"clump\"\nclump_spheres = 3\nclump_aspect_ratio = 1.95\n"));
  EXPECT_NO_THROW(parse_valid("[specimen]\nclump_aspect_ratio = 1.95\n"));
}

TEST(Validate, SnapshotBeyondTheShearDisplacementIsRefused)
{
  const Parameters p = parse("[test]\nsnapshot_displacements = [0, 0.004, 0.009]\n");
  EXPECT_TRUE(mentions(config_error([&] { p.validate(); }),
                       { "test.snapshot_displacements", "0.009", "test.shear_displacement" }));
  EXPECT_NO_THROW(parse_valid("[test]\nshear_displacement = 0.004\nsnapshot_displacements = [0, "
                              "0.004]\n"));
  EXPECT_NO_THROW(parse_valid("[test]\nsnapshot_displacements = []\n"));
  // One number, real or whole, is a list of one.
  EXPECT_EQ(parse("[test]\nsnapshot_displacements = 0\n").real_list("test.snapshot_displacements"), std::vector<double>{0.0});
  EXPECT_EQ(parse("[test]\nsnapshot_displacements = 0.002\n").real_list("test.snapshot_displacements"),
            std::vector<double>{0.002});
}

TEST(Validate, GenerationPorosityMustExceedTheTargetPorosity)
{
  for (const char* toml : { "[specimen]\nporosity = 0.41\ngeneration_porosity = 0.41\n",
                            "[specimen]\nporosity = 0.45\ngeneration_porosity = 0.42\n" })
  {
    const Parameters p = parse(toml);
    EXPECT_TRUE(mentions(config_error([&] { p.validate(); }),
                         { "specimen.generation_porosity", "specimen.porosity" }))
      << toml;
  }
  EXPECT_NO_THROW(parse_valid("[specimen]\nporosity = 0.41\ngeneration_porosity = 0.42\n"));
}

// ---------------------------------------------------------------------------------------------
// --set overrides

TEST(Overrides, KeyEqualsValueIsApplied)
{
  Parameters p;
  shearbox::apply_overrides(p, { "material.friction=0.5" });
  EXPECT_DOUBLE_EQ(p.real("material.friction"), 0.5);
  shearbox::apply_overrides(p,
                            { "material.friction = 0.6",
                              "specimen.seed=7",
                              "specimen.growth_steps=2e3",
                              "specimen.size_distribution=mass" });
  EXPECT_DOUBLE_EQ(p.real("material.friction"), 0.6);
  EXPECT_EQ(p.integer("specimen.seed"), 7);
  EXPECT_EQ(p.integer("specimen.growth_steps"), 2000);
  EXPECT_EQ(p.text("specimen.size_distribution"), "mass");
}

TEST(Overrides, LaterOverridesWin)
{
  Parameters p;
  shearbox::apply_overrides(p, { "test.normal_stress=40e3", "test.normal_stress=80e3" });
  EXPECT_DOUBLE_EQ(p.real("test.normal_stress"), 80e3);
}

TEST(Overrides, MalformedOverridesAreRefused)
{
  Parameters p;
  EXPECT_TRUE(mentions(config_error([&] { shearbox::apply_overrides(p, { "material.friction" }); }),
                       { "material.friction", "key=value" }));
  EXPECT_TRUE(
    mentions(config_error([&] { shearbox::apply_overrides(p, { "=0.5" }); }), { "key=value" }));
  EXPECT_TRUE(
    mentions(config_error([&] { shearbox::apply_overrides(p, { "material.friction=abc" }); }),
             { "material.friction", "abc", "not a number" }));
  EXPECT_TRUE(
    mentions(config_error([&] { shearbox::apply_overrides(p, { "material.friction=" }); }),
             { "material.friction", "not a number" }));
  EXPECT_TRUE(mentions(config_error([&] { shearbox::apply_overrides(p, { "specimen.seed=1.5" }); }),
                       { "specimen.seed", "whole number" }));
  EXPECT_TRUE(mentions(config_error([&] { shearbox::apply_overrides(p, { "material.bogus=1" }); }),
                       { "material.bogus" }));
  EXPECT_TRUE(
    mentions(config_error([&] { shearbox::apply_overrides(p, { "specimen.porosity=0.9" }); }),
             { "specimen.porosity", "out of range" }));
  EXPECT_DOUBLE_EQ(p.real("material.friction"), 0.3);
}

TEST(Overrides, ListsWithAndWithoutBrackets)
{
  const std::vector<double> expected{ 0.0, 0.004 };
  Parameters p;
  shearbox::apply_overrides(p, { "test.snapshot_displacements=0,0.004" });
  EXPECT_EQ(p.real_list("test.snapshot_displacements"), expected);
  p = Parameters();
  shearbox::apply_overrides(p, { "test.snapshot_displacements=[0, 0.004]" });
  EXPECT_EQ(p.real_list("test.snapshot_displacements"), expected);
  shearbox::apply_overrides(p, { "test.snapshot_displacements=0.002" });
  EXPECT_EQ(p.real_list("test.snapshot_displacements"), std::vector<double>{ 0.002 });
  shearbox::apply_overrides(p, { "test.snapshot_displacements=[]" });
  EXPECT_TRUE(p.real_list("test.snapshot_displacements").empty());
  EXPECT_TRUE(mentions(
    config_error([&] { shearbox::apply_overrides(p, { "test.snapshot_displacements=0,x" }); }),
    { "test.snapshot_displacements", "'x' is not a number" }));
}

// ---------------------------------------------------------------------------------------------
// Numbers and the TOML round trip

TEST(Numbers, IntegerForARealParameterIsAccepted)
{
  const Parameters p =
    parse("[material]\nfriction = 1\ndensity = 2600\n[test]\nsnapshot_displacements = [0, 0]\n");
  ASSERT_TRUE(std::holds_alternative<double>(p.value("material.friction")));
  EXPECT_DOUBLE_EQ(p.real("material.friction"), 1.0);
  EXPECT_DOUBLE_EQ(p.real("material.density"), 2600.0);
  EXPECT_EQ(p.real_list("test.snapshot_displacements"), (std::vector<double>{ 0.0, 0.0 }));
  Parameters q;
  q.set("specimen.scale", std::int64_t{ 2 });
  EXPECT_DOUBLE_EQ(q.real("specimen.scale"), 2.0);
  // A whole-valued real is also accepted for an integer parameter.
  q.set("specimen.seed", 5.0);
  EXPECT_EQ(q.integer("specimen.seed"), 5);
}

TEST(RoundTrip, DefaultsSurviveToTomlAndBack)
{
  const Parameters defaults;
  const std::string toml = shearbox::to_toml(defaults);
  Parameters back;
  ASSERT_NO_THROW(back = shearbox::parse_config(toml, "to_toml"));
  EXPECT_EQ(back.values(), defaults.values());
  for (const ParameterSpec& spec : shearbox::parameter_table())
  {
    std::string line = "\n";
    line += spec.key.substr(spec.key.find('.') + 1) + " = ";
    EXPECT_NE(toml.find(line), std::string::npos) << spec.key;
  }
}

TEST(RoundTrip, ChangedValuesSurviveExactly)
{
  Parameters p;
  p.set("material.friction", 0.1 + 0.2); // 0.30000000000000004: needs all 17 digits
  p.set("material.emod", 3.3e9);
  p.set("material.density", 2650.0);
  p.set("specimen.scale", 2.0);
  p.set("specimen.diameter_min", 1.0 / 3.0 * 1e-3);
  p.set("specimen.seed", std::int64_t{ 123456789012 });
  p.set("specimen.size_distribution", std::string("mass"));
  p.set("contact.rolling", std::string("none"));
  p.set("test.normal_stress", 1e20);
  p.set("test.snapshot_displacements", std::vector<double>{ 0.0, 1e-7, 2.5e-3 });
  p.set("solver.time_step", 1.5e-7);
  const std::string toml = shearbox::to_toml(p);
  Parameters back;
  ASSERT_NO_THROW(back = shearbox::parse_config(toml, "to_toml")) << toml;
  for (const auto& [key, value] : p.values())
    EXPECT_EQ(back.value(key), value) << key << " in\n" << toml;
}

TEST(RoundTrip, EmptyListSurvives)
{
  Parameters p;
  p.set("test.snapshot_displacements", std::vector<double>{});
  const Parameters back = shearbox::parse_config(shearbox::to_toml(p), "to_toml");
  EXPECT_TRUE(back.real_list("test.snapshot_displacements").empty());
}
} // namespace

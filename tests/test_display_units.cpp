// The units people think in: numbers with a unit of their dimension are converted to SI exactly
// as a config file's literal would be, a bare number is SI on the command line and in the
// display unit in the form, and a unit of another dimension is refused naming those it takes.
#include "io/display_units.hpp"
#include "io/parameters.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace shearbox;

namespace
{
const ParameterSpec& spec(const char* key) { return *find_parameter(key); }

std::string refusal(const char* key, const std::string& text)
{
  try
  {
    Parameters p;
    p.set_from_text(key, text);
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  return {};
}
} // namespace

TEST(DisplayUnits, NumbersWithUnitsAreConvertedToSi)
{
  Parameters p;
  p.set_from_text("test.normal_stress", "160 kPa");
  EXPECT_EQ(p.real("test.normal_stress"), 160e3);
  p.set_from_text("test.normal_stress", "0.16MPa");
  EXPECT_EQ(p.real("test.normal_stress"), 160e3);
  p.set_from_text("material.emod", "2 GPa");
  EXPECT_EQ(p.real("material.emod"), 2e9);
  p.set_from_text("specimen.diameter_min", "1.2 mm");
  EXPECT_EQ(p.real("specimen.diameter_min"), 1.2e-3); // the same double as the literal, not 1.2 * 1e-3
  p.set_from_text("test.shear_velocity", "0.6 mm/min");
  EXPECT_DOUBLE_EQ(p.real("test.shear_velocity"), 1e-5);
  p.set_from_text("material.contact_angle", "30 deg");
  EXPECT_DOUBLE_EQ(p.real("material.contact_angle"), 0.5235987755982988);
  p.set_from_text("test.snapshot_displacements", "[0, 2 mm, 4mm]");
  EXPECT_EQ(p.real_list("test.snapshot_displacements"), (std::vector<double>{0.0, 2e-3, 4e-3}));
  // A bare number on the command line is SI, as in files.
  p.set_from_text("test.normal_stress", "40000");
  EXPECT_EQ(p.real("test.normal_stress"), 40e3);
}

TEST(DisplayUnits, TheFormsBareNumbersAreInTheDisplayUnit)
{
  EXPECT_EQ(display_unit(spec("test.normal_stress")).name, "kPa");
  EXPECT_EQ(display_unit(spec("material.emod")).name, "GPa");
  EXPECT_EQ(display_unit(spec("box.length")).name, "mm");
  EXPECT_EQ(display_unit(spec("test.shear_velocity")).name, "mm/s");
  EXPECT_EQ(display_unit(spec("material.friction")).name, "");
  Parameters p;
  p.set_from_text("box.length", "60", display_unit(spec("box.length")).to_si);
  EXPECT_EQ(p.real("box.length"), 0.06);
  EXPECT_EQ(format_in_display_unit(spec("box.length"), p.value("box.length")), "60");
  EXPECT_EQ(format_in_display_unit(spec("test.normal_stress"), ParameterValue(160e3)), "160");
  EXPECT_EQ(format_in_display_unit(spec("test.snapshot_displacements"),
                                   ParameterValue(std::vector<double>{0.0, 0.002, 0.008})),
            "0, 2, 8");
  // What the form shows reads back as the same double for every default.
  for (const ParameterSpec& s : parameter_table())
    if (s.type == ParameterType::Real)
    {
      Parameters q;
      q.set_from_text(s.key, format_in_display_unit(s, s.default_value), display_unit(s).to_si);
      EXPECT_EQ(q.real(s.key), std::get<double>(s.default_value)) << s.key;
    }
}

TEST(DisplayUnits, AUnitOfAnotherDimensionIsRefusedNamingTheRightOnes)
{
  const std::string wrong = refusal("test.normal_stress", "160 mm");
  EXPECT_NE(wrong.find("test.normal_stress"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("'mm' is not a unit of Pa"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("kPa"), std::string::npos) << wrong;
  EXPECT_NE(refusal("material.friction", "0.3 kPa").find("no unit"), std::string::npos);
  EXPECT_NE(refusal("test.normal_stress", "kPa").find("not a number"), std::string::npos);
  EXPECT_NE(refusal("box.length", "6 cm and more").find("not a unit"), std::string::npos);
}

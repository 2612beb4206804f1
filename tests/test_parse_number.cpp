// The one text-to-number rule of lab files and figure options: all of the text or nothing.
#include "util/parse_number.hpp"

#include <gtest/gtest.h>

namespace
{
using shearbox::parse_finite_number;

TEST(ParseNumber, AcceptsPlainNumbersWithSurroundingBlanks)
{
  EXPECT_EQ(parse_finite_number("2.5"), 2.5);
  EXPECT_EQ(parse_finite_number(" 2.5\r"), 2.5);
  EXPECT_EQ(parse_finite_number("+4"), 4.0);
  EXPECT_EQ(parse_finite_number("-1e-3"), -1e-3);
}

TEST(ParseNumber, RefusesAnythingElse)
{
  for (const char* bad : {"", " ", "2.5mm", "2,5", "nan", "inf", "1e999", "--1", "0x", "abc"})
    EXPECT_FALSE(parse_finite_number(bad).has_value()) << "'" << bad << "'";
}
} // namespace

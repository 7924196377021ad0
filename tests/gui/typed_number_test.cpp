// What a typed number field reads: a number with or without the field's unit, the other speed
// unit converted, and anything else refused with its reason (never read as the number it
// starts with).
#include "typed_number.hpp"

#include <gtest/gtest.h>

using merge::gui::read_typed_number;
using merge::gui::unit_of_label;

TEST(TypedNumber, APlainNumberIsInTheFieldsUnit) {
  EXPECT_TRUE(read_typed_number("80", "km/h").ok);
  EXPECT_DOUBLE_EQ(read_typed_number("  80.5 ", "km/h").value, 80.5);
  EXPECT_DOUBLE_EQ(read_typed_number("-35", "m").value, -35);
  EXPECT_DOUBLE_EQ(read_typed_number("1e3", "").value, 1000);
}

TEST(TypedNumber, TheFieldsOwnUnitMayBeTyped) {
  EXPECT_DOUBLE_EQ(read_typed_number("80.0 km/h", "km/h").value, 80);  // the text it shows
  EXPECT_DOUBLE_EQ(read_typed_number("6 m", "m").value, 6);
  EXPECT_DOUBLE_EQ(read_typed_number("6m", "m").value, 6);
  EXPECT_DOUBLE_EQ(read_typed_number("1.5 m/s^2", "m/s\xc2\xb2").value, 1.5);
  EXPECT_DOUBLE_EQ(read_typed_number("90 KPH", "km/h").value, 90);
}

TEST(TypedNumber, TheOtherSpeedUnitIsConverted) {
  EXPECT_DOUBLE_EQ(read_typed_number("22 m/s", "km/h").value, 22 * 3.6);
  EXPECT_DOUBLE_EQ(read_typed_number("72 km/h", "m/s").value, 20);
  EXPECT_DOUBLE_EQ(read_typed_number("36kmh", "m/s").value, 10);
}

TEST(TypedNumber, AnythingElseIsRefusedWithItsReason) {
  for (const char* t : {"abc", "", "  ", "nan", "inf", "1e999", "km/h 80"}) {
    const auto r = read_typed_number(t, "km/h");
    EXPECT_FALSE(r.ok) << t;
    EXPECT_NE(r.why.find("not a number"), std::string::npos) << t << ": " << r.why;
  }
  const auto ft = read_typed_number("5 ft", "m");
  EXPECT_FALSE(ft.ok);
  EXPECT_NE(ft.why.find("the unit here is m"), std::string::npos) << ft.why;
  const auto speed = read_typed_number("22 mph", "km/h");
  EXPECT_FALSE(speed.ok);
  EXPECT_NE(speed.why.find("km/h (or m/s)"), std::string::npos) << speed.why;
  EXPECT_FALSE(read_typed_number("22 m/s", "m").ok);  // a speed where a length is asked
  EXPECT_FALSE(read_typed_number("3 s", "").ok);      // a plain number is expected
}

TEST(TypedNumber, TheUnitOfALabelIsInItsBrackets) {
  EXPECT_EQ(unit_of_label("Ego position [m]"), "m");
  EXPECT_EQ(unit_of_label(" [km/h]"), "km/h");
  EXPECT_EQ(unit_of_label("Decay gamma"), "");
}

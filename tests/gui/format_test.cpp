// The numbers the editor prints: a value that rounds to zero has no sign, the others keep theirs.
#include <gtest/gtest.h>

#include "ui_internal.hpp"

using merge::gui::ui::fmt;

TEST(Format, AValueThatRoundsToZeroHasNoSign) {
  EXPECT_EQ(fmt(", a = %.2f m/s", -0.001), ", a = 0.00 m/s");
  EXPECT_EQ(fmt("%.0f m", -0.4), "0 m");
  EXPECT_EQ(fmt("%.2f", -0.0), "0.00");
  EXPECT_EQ(fmt("x = %.1f s", -0.04), "x = 0.0 s");
}

TEST(Format, OtherNumbersKeepTheirSign) {
  EXPECT_EQ(fmt("%.1f", -0.06), "-0.1");
  EXPECT_EQ(fmt("%.2f", -0.5), "-0.50");
  EXPECT_EQ(fmt("%.0f m", -3), "-3 m");
  EXPECT_EQ(fmt("%.4g", -0.0001234), "-0.0001234");
  EXPECT_EQ(fmt("%.3g", 1.5e-05), "1.5e-05");
  EXPECT_EQ(fmt("%.3g", -1.5e-05), "-1.5e-05");
  EXPECT_EQ(fmt("%.2f", 0.0), "0.00");
}

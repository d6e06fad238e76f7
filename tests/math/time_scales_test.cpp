// Tests of Julian dates and GMST IAU 1982 against Meeus (ex. 7.a, 12.a/b) and Vallado (ex. 3-4, 3-5).
#include "math/time_scales.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cs {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798154814105;

TEST(JulianDate, KnownEpochs) {
  EXPECT_DOUBLE_EQ(julian_date(2000, 1, 1, 12, 0, 0), 2451545.0);  // J2000.0
  EXPECT_DOUBLE_EQ(julian_date(2012, 1, 1, 0, 0, 0), 2455927.5);
  EXPECT_DOUBLE_EQ(julian_date(1957, 10, 4, 19, 26, 24), 2436116.31);         // Meeus example 7.a (Sputnik 1)
  EXPECT_NEAR(julian_date(1996, 10, 26, 14, 20, 0), 2450383.09722222, 1e-8);  // Vallado example 3-4
  EXPECT_DOUBLE_EQ(julian_date(1900, 3, 1, 0, 0, 0) - julian_date(1900, 2, 28, 0, 0, 0),
                   1.0);  // 1900 not leap
  EXPECT_DOUBLE_EQ(julian_date(2000, 3, 1, 0, 0, 0) - julian_date(2000, 2, 28, 0, 0, 0), 2.0);  // 2000 leap
}

TEST(Iso8601, AcceptedForms) {
  EXPECT_DOUBLE_EQ(*parse_iso8601_utc_to_jd("2012-01-01T00:00:00Z"), 2455927.5);
  EXPECT_DOUBLE_EQ(*parse_iso8601_utc_to_jd("2012-01-01T00:00:00"), 2455927.5);
  EXPECT_DOUBLE_EQ(*parse_iso8601_utc_to_jd("2012-01-01"), 2455927.5);
  EXPECT_DOUBLE_EQ(*parse_iso8601_utc_to_jd("2000-01-01T12:00:00Z"), 2451545.0);
  const double jd = *parse_iso8601_utc_to_jd("2012-03-20T05:14:30.250Z");
  EXPECT_NEAR((jd - julian_date(2012, 3, 20, 5, 14, 0)) * 86400.0, 30.25, 1e-4);
}

TEST(Iso8601, RejectedForms) {
  for (const char* bad : {"", "2012", "2012-1-01", "2012-13-01", "2011-02-29", "2012-01-32",
                          "2012-01-01T24:00:00", "2012-01-01T00:60:00", "2012-01-01T00:00",
                          "2012-01-01T00:00:00+03:00", "2012-01-01x", "2012-01-01T00:00:00.Z", "yesterday"}) {
    EXPECT_FALSE(parse_iso8601_utc_to_jd(bad).has_value()) << bad;
  }
  EXPECT_TRUE(parse_iso8601_utc_to_jd("2012-02-29").has_value());
}

TEST(Gmst, MeeusExamples12) {
  // 12.a: 1987-04-10 0h UT -> GMST 13h10m46.3668s; 12.b: 19h21m00s UT -> 8h34m57.0896s.
  const double a = (13 + 10 / 60.0 + 46.3668 / 3600.0) * 15.0;
  const double b = (8 + 34 / 60.0 + 57.0896 / 3600.0) * 15.0;
  EXPECT_NEAR(gmst_rad(julian_date(1987, 4, 10, 0, 0, 0)) * kRadToDeg, a, 1e-6);
  EXPECT_NEAR(gmst_rad(julian_date(1987, 4, 10, 19, 21, 0)) * kRadToDeg, b, 1e-6);
}

TEST(Gmst, ValladoExample3_5) {
  // 1992-08-20 12:14 UT1 -> GMST = 152.578787810°.
  const double g = gmst_rad(julian_date(1992, 8, 20, 12, 14, 0)) * kRadToDeg;
  std::printf("[ measured ] GMST(1992-08-20 12:14 UT1) = %.9f deg (Vallado 152.578787810)\n", g);
  EXPECT_NEAR(g, 152.578787810, 1e-7);
}

TEST(Gmst, RangeAndRate) {
  for (double jd = 2440000.3; jd < 2470000; jd += 1234.567) {
    const double g = gmst_rad(jd);
    EXPECT_GE(g, 0.0);
    EXPECT_LT(g, 2 * M_PI);
  }
  // One solar day advances GMST by 360.98564736629° (mod 360).
  const double d = gmst_rad(2455927.5 + 1.0) - gmst_rad(2455927.5);
  EXPECT_NEAR(std::remainder(d * kRadToDeg - 0.98564736629, 360.0), 0.0, 1e-6);
}

}  // namespace
}  // namespace cs

// Tests of the Sun direction at the 2012 March equinox and June solstice, and of the cylindrical shadow.
#include "models/sun_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/time_scales.h"

namespace cs {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(Sun, MarchEquinox2012) {
  // 2012-03-20 05:14 UTC: the Sun crosses the equator going north, at RA 0.
  const Vec3 s = sun_direction_eci(julian_date(2012, 3, 20, 5, 14, 0));
  const double angle_deg = std::acos(std::min(1.0, s.dot(Vec3::UnitX()))) / kDeg;
  std::printf("[ measured ] equinox: angle to +X = %.4f deg\n", angle_deg);
  EXPECT_LT(angle_deg, 0.05);
  EXPECT_NEAR(s.norm(), 1.0, 1e-15);
}

TEST(Sun, JuneSolstice2012) {
  // 2012-06-20 23:09 UTC: declination = obliquity ≈ 23.44°, RA = 90°.
  const Vec3 s = sun_direction_eci(julian_date(2012, 6, 20, 23, 9, 0));
  const double dec_deg = std::asin(s.z()) / kDeg;
  const double ra_deg = std::atan2(s.y(), s.x()) / kDeg;
  std::printf("[ measured ] solstice: declination = %.4f deg, RA = %.4f deg\n", dec_deg, ra_deg);
  EXPECT_NEAR(dec_deg, 23.44, 0.01);
  EXPECT_NEAR(ra_deg, 90.0, 0.05);
}

TEST(Sun, CylindricalShadow) {
  const Vec3 sun = Vec3::UnitX();
  const double re = 6.378e6;
  EXPECT_TRUE(in_cylindrical_shadow(Vec3(-7000e3, 0, 0), sun, re));
  EXPECT_FALSE(in_cylindrical_shadow(Vec3(7000e3, 0, 0), sun, re));
  EXPECT_FALSE(in_cylindrical_shadow(Vec3(-7000e3, 6.4e6, 0), sun, re));
  EXPECT_TRUE(in_cylindrical_shadow(Vec3(-7000e3, 0, 6.3e6), sun, re));
  EXPECT_FALSE(in_cylindrical_shadow(Vec3(0, 0, 7000e3), sun, re));
}

}  // namespace
}  // namespace cs

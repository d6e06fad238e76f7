// Tests of ECI<->ECEF and WGS-84 geodetic altitude (pole, equator, forward-formula round trip).
#include "models/earth_shape.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cs {
namespace {

constexpr double kA = 6378137.0;
constexpr double kF = 1 / 298.257223563;
constexpr double kB = kA * (1 - kF);  // 6356752.314245 m

Vec3 from_geodetic(double lat, double lon, double h) {
  const double e2 = kF * (2 - kF);
  const double n = kA / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
  return Vec3((n + h) * std::cos(lat) * std::cos(lon), (n + h) * std::cos(lat) * std::sin(lon),
              (n * (1 - e2) + h) * std::sin(lat));
}

TEST(EarthShape, PoleAndEquator) {
  EXPECT_NEAR(kB, 6356752.314245, 1e-6);
  EXPECT_NEAR(geodetic_altitude_m(Vec3(0, 0, kB + 340e3)), 340e3, 1e-6);
  EXPECT_NEAR(geodetic_altitude_m(Vec3(0, 0, -kB - 500e3)), 500e3, 1e-6);
  EXPECT_NEAR(geodetic_altitude_m(Vec3(0, 0, kB)), 0, 1e-6);
  EXPECT_NEAR(geodetic_altitude_m(Vec3(kA + 340e3, 0, 0)), 340e3, 1e-6);
  EXPECT_NEAR(geodetic_altitude_m(Vec3(0, -kA, 0)), 0, 1e-6);
  // 5 m off the axis the surface is p²/(2 a²/b) ≈ 2e-6 m below the pole.
  EXPECT_NEAR(geodetic_altitude_m(Vec3(3, 4, kB + 1e3)), 1e3 + 25 / (2 * kA * kA / kB), 1e-7);
  // A sphere of 6711 km: 333 km above the equator, 354 km above the pole.
  EXPECT_NEAR(geodetic_altitude_m(Vec3(6711e3, 0, 0)), 6711e3 - kA, 1e-6);
  EXPECT_NEAR(geodetic_altitude_m(Vec3(0, 0, 6711e3)), 6711e3 - kB, 1e-6);
}

TEST(EarthShape, GeodeticRoundTrip) {
  for (double lat_deg : {-89.9, -60.0, -30.0, 0.5, 10.0, 45.0, 51.7, 75.0, 89.99}) {
    for (double h : {0.0, 340e3, 600e3, 36000e3}) {
      const Vec3 r = from_geodetic(lat_deg * M_PI / 180, 0.7, h);
      EXPECT_NEAR(geodetic_altitude_m(r), h, 1e-6) << lat_deg << " " << h;
    }
  }
}

TEST(EarthShape, Rotation) {
  const Mat3 e = eci_to_ecef(M_PI / 2);
  // After a quarter turn the ECI X axis is seen along −Y in ECEF; Z is unchanged.
  EXPECT_LT((e * Vec3::UnitX() - (-Vec3::UnitY())).norm(), 1e-15);
  EXPECT_LT((e * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((eci_to_ecef(0.3) * eci_to_ecef(-0.3) - Mat3::Identity()).norm(), 1e-15);
  EarthRotation rot;
  rot.angle_at_epoch_rad = 1.0;
  EXPECT_DOUBLE_EQ(rot.angle_rad(100), 1.0 + 7.2921159e-3);
}

}  // namespace
}  // namespace cs

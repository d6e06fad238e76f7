// Tests of ECI<->ECEF (positions, and velocities against finite differences of the rotating position), WGS-84
// geodetic coordinates (Vallado, Fundamentals of Astrodynamics, 4th ed., Example 3-3; grid round trips incl.
// poles and equator) and the NED frame.
#include "models/earth_shape.h"

#include <gtest/gtest.h>

#include <algorithm>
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

constexpr double kDeg = M_PI / 180;

TEST(Geodetic, ValladoExample3_3) {
  // r_ECEF = (6524.834, 6862.875, 6448.296) km -> φ_gd = 34.352496°, λ = 46.4464°, h_ellp = 5085.22 km.
  const Geodetic g = ecef_to_geodetic(Vec3(6524.834e3, 6862.875e3, 6448.296e3));
  std::printf("[ measured ] Vallado 3-3: lat = %.7f deg, lon = %.5f deg, h = %.4f km\n", g.lat_rad / kDeg,
              g.lon_rad / kDeg, g.h_m / 1e3);
  EXPECT_NEAR(g.lat_rad / kDeg, 34.352496, 1e-6);
  EXPECT_NEAR(g.lon_rad / kDeg, 46.4464, 1e-4);
  EXPECT_NEAR(g.h_m / 1e3, 5085.22, 0.01);
  EXPECT_EQ(g.h_m, geodetic_altitude_m(Vec3(6524.834e3, 6862.875e3, 6448.296e3)));
}

TEST(Geodetic, ConstantsAndAxes) {
  EXPECT_NEAR(kWgs84E2, 6.69437999014e-3, 1e-14);  // NIMA TR8350.2 Table 3.3
  EXPECT_NEAR(kWgs84B_m, 6356752.3142, 1e-4);
  Geodetic g = ecef_to_geodetic(Vec3(0, 0, -kB - 400e3));
  EXPECT_EQ(g.lat_rad, -M_PI / 2);
  EXPECT_NEAR(g.h_m, 400e3, 1e-6);
  g = ecef_to_geodetic(Vec3(0, -kA - 1.0, 0));
  EXPECT_NEAR(g.lat_rad, 0.0, 1e-16);
  EXPECT_NEAR(g.lon_rad, -M_PI / 2, 1e-16);
  EXPECT_NEAR(g.h_m, 1.0, 1e-9);
  EXPECT_NEAR(geodetic_to_ecef({M_PI / 2, 0.3, 0}).z(), kB, 1e-6);
  EXPECT_NEAR(geodetic_to_ecef({0, 0, 0}).x(), kA, 1e-9);
}

TEST(Geodetic, RoundTripGrid) {
  // geodetic -> ECEF -> geodetic over latitudes incl. both poles and the equator, all longitudes, h 0..36000
  // km.
  double worst_h = 0, worst_lat = 0, worst_lon = 0;
  for (double lat_deg = -90; lat_deg <= 90; lat_deg += 7.5) {
    for (double lon_deg = -180; lon_deg < 180; lon_deg += 22.5) {
      for (double h : {-100.0, 0.0, 340e3, 600e3, 20200e3, 36000e3}) {
        const Geodetic in{lat_deg * kDeg, lon_deg * kDeg, h};
        const Geodetic out = ecef_to_geodetic(geodetic_to_ecef(in));
        worst_h = std::max(worst_h, std::abs(out.h_m - h));
        worst_lat = std::max(worst_lat, std::abs(out.lat_rad - in.lat_rad));
        // At a pole the longitude is undefined (returned as 0); elsewhere ±180° is the same meridian.
        if (std::abs(lat_deg) < 90) {
          worst_lon = std::max(worst_lon, std::abs(std::remainder(out.lon_rad - in.lon_rad, 2 * M_PI)));
        }
        EXPECT_LT((geodetic_to_ecef(out) - geodetic_to_ecef(in)).norm(), 1e-3);
      }
    }
  }
  std::printf("[ measured ] round trip: |dh| <= %.3g m, |dlat| <= %.3g rad, |dlon| <= %.3g rad\n", worst_h,
              worst_lat, worst_lon);
  EXPECT_LT(worst_h, 1e-3);
  EXPECT_LT(worst_lat, 1e-10);
  EXPECT_LT(worst_lon, 1e-10);
}

TEST(Ned, AxesAndOrthonormality) {
  // At (0°, 0°): N = +Z, E = +Y, D = −X.
  const Mat3 m = ecef_to_ned(0, 0);
  EXPECT_LT((m.row(0).transpose() - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((m.row(1).transpose() - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((m.row(2).transpose() + Vec3::UnitX()).norm(), 1e-15);
  for (double lat_deg : {-90.0, -45.0, 0.0, 34.35, 89.0}) {
    for (double lon_deg : {-170.0, 0.0, 46.45, 120.0}) {
      const double lat = lat_deg * kDeg, lon = lon_deg * kDeg;
      const Mat3 n = ecef_to_ned(lat, lon);
      EXPECT_LT((n * n.transpose() - Mat3::Identity()).norm(), 1e-15);
      EXPECT_NEAR(n.determinant(), 1.0, 1e-15);
      EXPECT_EQ((ned_to_ecef(lat, lon) - n.transpose()).norm(), 0.0);
      // N and E are the directions of increasing latitude and longitude, D is along −∂r/∂h.
      const double d = 1e-7;
      const Vec3 r0 = geodetic_to_ecef({lat, lon, 500e3});
      const Vec3 dn = (geodetic_to_ecef({lat + d, lon, 500e3}) - r0).normalized();
      const Vec3 dh = (geodetic_to_ecef({lat, lon, 500e3 + 1.0}) - r0).normalized();
      EXPECT_GT(n.row(0).dot(dn), 1 - 1e-9);
      EXPECT_GT(n.row(2).dot(-dh), 1 - 1e-12);
      if (std::abs(lat_deg) < 90) {
        const Vec3 de = (geodetic_to_ecef({lat, lon + d, 500e3}) - r0).normalized();
        EXPECT_GT(n.row(1).dot(de), 1 - 1e-9);
      }
    }
  }
}

TEST(EciEcef, StateRoundTripAndVelocity) {
  EarthRotation rot;
  rot.angle_at_epoch_rad = 1.234;
  StateVector s;
  s.r_m = Vec3(-4.1e6, 5.2e6, 1.9e6);
  s.v_m_s = Vec3(-5.1e3, -3.3e3, 4.6e3);
  const double t0 = 345.0;
  const StateVector e = eci_to_ecef_state(s, rot, t0);
  EXPECT_LT((e.r_m - eci_to_ecef(rot.angle_rad(t0)) * s.r_m).norm(), 1e-9);
  const StateVector back = ecef_to_eci_state(e, rot, t0);
  EXPECT_LT((back.r_m - s.r_m).norm(), 1e-8);
  EXPECT_LT((back.v_m_s - s.v_m_s).norm(), 1e-11);
  EXPECT_LT((ecef_to_eci(0.7) * eci_to_ecef(0.7) - Mat3::Identity()).norm(), 1e-15);
  // v_ecef = d/dt [R(θ(t)) r_eci(t)] at t0 with r_eci(t) = r + v (t − t0) (only the first derivative at t0
  // matters). Central differences err by ≈ dt²/6 (3 ω² |v| + ω³ |r|) ≈ 2e-5 m/s · (dt / 1 s)².
  auto r_ecef_at = [&](double t) -> Vec3 {
    return eci_to_ecef(rot.angle_rad(t)) * (s.r_m + s.v_m_s * (t - t0));
  };
  const double dt = 0.1;
  const Vec3 v_fd = (r_ecef_at(t0 + dt) - r_ecef_at(t0 - dt)) / (2 * dt);
  std::printf("[ measured ] |v_ecef − finite difference| = %.3g m/s (|v_ecef| = %.1f m/s)\n",
              (v_fd - e.v_m_s).norm(), e.v_m_s.norm());
  EXPECT_LT((v_fd - e.v_m_s).norm(), 1e-6);
  // A point fixed on the rotating Earth has zero ECEF velocity and ECI velocity ω × r.
  StateVector fixed;
  fixed.r_m = geodetic_to_ecef({30 * kDeg, 10 * kDeg, 0});
  const StateVector f_eci = ecef_to_eci_state(fixed, 0.4, rot.rate_rad_s);
  EXPECT_LT((f_eci.v_m_s - Vec3(0, 0, rot.rate_rad_s).cross(f_eci.r_m)).norm(), 1e-12);
  EXPECT_LT(eci_to_ecef_state(f_eci, 0.4, rot.rate_rad_s).v_m_s.norm(), 1e-11);
}

}  // namespace
}  // namespace cs

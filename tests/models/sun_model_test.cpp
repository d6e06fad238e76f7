// Tests of the Sun position against Vallado, Fundamentals of Astrodynamics (4th ed.), Example 5-1, the 2024
// equinoxes, solstices and apsides (USNO "Earth's Seasons and Apsides"), and of the cylindrical and conical
// (Montenbruck & Gill §3.4.2) Earth shadow: umbra, sunlight, penumbra band, and eclipse fractions of a 340 km
// orbit.
#include "models/sun_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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

TEST(Sun, ValladoExample5_1) {
  // 2006 April 2 00:00 UTC (JD 2453827.5): r⊙,MOD = (146186212, 28788976, 12481064) km; RA and declination of
  // that vector: 11.1408985°, 4.7884248°.
  const double jd = julian_date(2006, 4, 2, 0, 0, 0);
  EXPECT_EQ(jd, 2453827.5);
  const SunPosition sp = sun_position(jd);
  const Vec3 ref_m = Vec3(146186212, 28788976, 12481064) * 1e3;
  const double ra_ref = std::atan2(ref_m.y(), ref_m.x()), dec_ref = std::asin(ref_m.z() / ref_m.norm());
  std::printf("[ measured ] Vallado 5-1: r = (%.1f, %.1f, %.1f) km, RA = %.7f deg, dec = %.7f deg\n",
              sp.r_eci_m.x() / 1e3, sp.r_eci_m.y() / 1e3, sp.r_eci_m.z() / 1e3, sp.ra_rad / kDeg,
              sp.dec_rad / kDeg);
  EXPECT_LT((sp.r_eci_m - ref_m).norm(), 2e3);  // the book rounds to 1 km
  EXPECT_NEAR(sp.distance_m, ref_m.norm(), 2e3);
  EXPECT_NEAR(sp.ra_rad / kDeg, ra_ref / kDeg, 1e-6);
  EXPECT_NEAR(sp.dec_rad / kDeg, dec_ref / kDeg, 1e-6);
  EXPECT_NEAR(sp.ra_rad / kDeg, 11.1408985, 1e-6);
  EXPECT_NEAR(sp.dec_rad / kDeg, 4.7884248, 1e-6);
  EXPECT_NEAR(sp.dir_eci.norm(), 1.0, 1e-15);
  EXPECT_LT((sp.dir_eci * sp.distance_m - sp.r_eci_m).norm(), 1e-4);
  EXPECT_EQ(sun_direction_eci(jd), sp.dir_eci);
  // RA/declination are those of the vector.
  EXPECT_NEAR(std::asin(sp.dir_eci.z()), sp.dec_rad, 1e-15);
  EXPECT_NEAR(std::atan2(sp.dir_eci.y(), sp.dir_eci.x()), sp.ra_rad, 1e-15);
}

TEST(Sun, Seasons2024) {
  // USNO, Earth's Seasons and Apsides 2024 (UT): equinoxes Mar 20 03:06 and Sep 22 12:44, solstices Jun 20
  // 20:51 and Dec 21 09:20. Declination 0 / ±ε (ε ≈ 23.436° mean + ≈ 0.002° nutation in 2024), RA
  // 0/90/180/270°, to the Almanac's ~0.01°.
  struct Season {
    int month, day, hour, minute;
    double ra_deg, dec_deg;
  };
  for (const Season& e : {Season{3, 20, 3, 6, 0, 0}, Season{6, 20, 20, 51, 90, 23.44},
                          Season{9, 22, 12, 44, 180, 0}, Season{12, 21, 9, 20, 270, -23.44}}) {
    const SunPosition sp = sun_position(julian_date(2024, e.month, e.day, e.hour, e.minute, 0));
    std::printf("[ measured ] 2024-%02d-%02d: RA = %.4f deg, dec = %+.4f deg\n", e.month, e.day,
                sp.ra_rad / kDeg, sp.dec_rad / kDeg);
    EXPECT_NEAR(std::remainder(sp.ra_rad / kDeg - e.ra_deg, 360.0), 0.0, 0.01) << e.month;
    EXPECT_NEAR(sp.dec_rad / kDeg, e.dec_deg, 0.01) << e.month;
  }
  // Apsides: perihelion Jan 3 00:39 UT at 0.98331 AU (147.1006e6 km), aphelion Jul 5 05:06 at 1.01673 AU.
  EXPECT_NEAR(sun_position(julian_date(2024, 1, 3, 0, 39, 0)).distance_m / kAstronomicalUnit_m, 0.98331,
              1e-4);
  EXPECT_NEAR(sun_position(julian_date(2024, 7, 5, 5, 6, 0)).distance_m / kAstronomicalUnit_m, 1.01673, 1e-4);
}

TEST(Shadow, UmbraAndSunlight) {
  const double re = 6.378e6;
  const SunPosition sp = sun_position(julian_date(2024, 5, 1, 0, 0, 0));
  const Vec3 behind = -(re + 400e3) * sp.dir_eci;  // on the anti-Sun axis at 400 km
  EXPECT_EQ(illuminated_fraction_conical(behind, sp.r_eci_m, re), 0.0);
  EXPECT_EQ(illuminated_fraction(ShadowModel::kConical, behind, sp.r_eci_m, re), 0.0);
  EXPECT_EQ(illuminated_fraction(ShadowModel::kCylindrical, behind, sp.r_eci_m, re), 0.0);
  const Vec3 sunward = (re + 400e3) * sp.dir_eci;
  EXPECT_EQ(illuminated_fraction(ShadowModel::kConical, sunward, sp.r_eci_m, re), 1.0);
  EXPECT_EQ(illuminated_fraction(ShadowModel::kCylindrical, sunward, sp.r_eci_m, re), 1.0);
  const Vec3 pole = (re + 400e3) * sp.dir_eci.cross(Vec3::UnitX()).normalized();  // over the terminator
  EXPECT_EQ(illuminated_fraction(ShadowModel::kConical, pole, sp.r_eci_m, re), 1.0);
  EXPECT_EQ(illuminated_fraction_conical(Vec3(1e6, 0, 0), sp.r_eci_m, re), 0.0);  // inside the Earth
  // Far beyond the umbra's apex (1.38e9 m) the Earth covers only part of the Sun: an annular eclipse.
  const double f = illuminated_fraction_conical(-3e9 * sp.dir_eci, sp.r_eci_m, re);
  EXPECT_GT(f, 0.0);
  EXPECT_LT(f, 1.0);
}

TEST(Shadow, PenumbraBandIsMonotonic) {
  // A circle of radius r = R_E + 400 km through the anti-Sun point: seen from the satellite the Earth has the
  // apparent radius b = asin(R_E/r) and lies u away from the Sun (u = angle from the anti-Sun point), so the
  // penumbra spans u ∈ [b − a, b + a], a ≈ 0.2666° the Sun's apparent radius, with ν ≈ 1/2 at u = b.
  const double re = 6.378e6, r = re + 400e3;
  const SunPosition sp = sun_position(julian_date(2024, 5, 1, 0, 0, 0));
  const Vec3 e = sp.dir_eci.cross(Vec3::UnitZ()).normalized();
  auto nu = [&](double u) {
    return illuminated_fraction_conical(r * (-std::cos(u) * sp.dir_eci + std::sin(u) * e), sp.r_eci_m, re);
  };
  const double b = std::asin(re / r), a = std::asin(kSunRadius_m / sp.distance_m);
  double prev = 0, first_lit = -1, last_partial = -1;
  int partial = 0;
  const double step = 1e-3 * kDeg;
  for (double u = 0; u <= M_PI / 2; u += step) {
    const double f = nu(u);
    EXPECT_GE(f, prev - 1e-15) << u / kDeg;
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    if (f > 0 && first_lit < 0) first_lit = u;
    if (f > 0 && f < 1) {
      ++partial;
      last_partial = u;
    }
    prev = f;
  }
  std::printf(
      "[ measured ] penumbra at 400 km: u = %.4f..%.4f deg (b - a = %.4f, b + a = %.4f), %d samples\n",
      first_lit / kDeg, last_partial / kDeg, (b - a) / kDeg, (b + a) / kDeg, partial);
  EXPECT_EQ(nu(0), 0.0);
  EXPECT_EQ(nu(M_PI / 2), 1.0);
  // The Sun at a finite distance is seen r sin b / |r⊙| ≈ 0.0024° (parallax) further from the Earth's centre.
  const double parallax = r * std::sin(b) / sp.distance_m;
  EXPECT_NEAR(first_lit, b - a + parallax, 2 * step);
  EXPECT_NEAR(last_partial, b + a + parallax, 2 * step);
  EXPECT_NEAR(nu(b), 0.5, 0.01);
  EXPECT_GT(partial, 400);
}

TEST(Shadow, CylindricalAndConicalAgreeAwayFromBoundary) {
  // Outside 60 km of the cylinder's surface both models agree (the cones depart from the cylinder by ≈ L · a,
  // < 40 km for a distance L < 8400 km behind the Earth).
  const double re = 6.378e6;
  const SunPosition sp = sun_position(julian_date(2012, 1, 1, 0, 0, 0));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), alt(200e3, 2000e3);
  int checked = 0, in_shadow = 0;
  for (int k = 0; k < 200000; ++k) {
    const Vec3 r = Vec3(unit(rng), unit(rng), unit(rng)).normalized() * (re + alt(rng));
    const double along = r.dot(sp.dir_eci);
    const double perp = (r - along * sp.dir_eci).norm();
    if (along < 0 && std::abs(perp - re) < 60e3) continue;
    ++checked;
    const bool cyl = in_cylindrical_shadow(r, sp.dir_eci, re);
    in_shadow += cyl;
    EXPECT_EQ(illuminated_fraction(ShadowModel::kCylindrical, r, sp.r_eci_m, re), cyl ? 0.0 : 1.0);
    EXPECT_EQ(illuminated_fraction(ShadowModel::kConical, r, sp.r_eci_m, re), cyl ? 0.0 : 1.0);
  }
  EXPECT_GT(checked, 190000);
  EXPECT_GT(in_shadow, 10000);
}

TEST(Shadow, EclipseFractionOf340kmOrbitOverAYear) {
  // [AERO] §3.3 orbit: circular, 340 km, i = 51.7°, its node regressing by −3/2 n J2 (R_E/a)² cos i ≈
  // −5°/day. Every 3 days of 2012 one orbit is sampled every 2 s; eclipse fraction = time average of 1 − ν.
  // With β = 0 the cylindrical value is asin(R_E/a)/π... = 2 asin(R_E/a)/(2π) ≈ 39.8 %, so every orbit is in
  // 0–40 %.
  const double re = 6.378e6, a = 6378137.0 + 340e3, mu = 3.986004418e14, j2 = 1.0826e-3;
  const double n = std::sqrt(mu / (a * a * a)), period = 2 * M_PI / n, inc = 51.7 * kDeg;
  const double raan_rate = -1.5 * n * j2 * (re / a) * (re / a) * std::cos(inc);
  const double jd0 = julian_date(2012, 1, 1, 0, 0, 0);
  double f_min = 1, f_max = 0, worst_diff = 0;
  for (int day = 0; day < 366; day += 3) {
    const double t0 = day * 86400.0;
    double shadow_con = 0, shadow_cyl = 0;
    int samples = 0;
    for (double t = t0; t < t0 + period; t += 2.0) {
      const double raan = raan_rate * t, u = n * t;
      const Vec3 r = a * Vec3(std::cos(raan) * std::cos(u) - std::sin(raan) * std::sin(u) * std::cos(inc),
                              std::sin(raan) * std::cos(u) + std::cos(raan) * std::sin(u) * std::cos(inc),
                              std::sin(u) * std::sin(inc));
      const SunPosition sp = sun_position(jd0 + t / 86400.0);
      shadow_con += 1.0 - illuminated_fraction(ShadowModel::kConical, r, sp.r_eci_m, re);
      shadow_cyl += 1.0 - illuminated_fraction(ShadowModel::kCylindrical, r, sp.r_eci_m, re);
      ++samples;
    }
    const double fc = shadow_con / samples, fy = shadow_cyl / samples;
    EXPECT_GE(fc, 0.0) << day;
    EXPECT_LE(fc, 0.40) << day;
    EXPECT_LE(fy, 0.40) << day;
    f_min = std::min(f_min, fc);
    f_max = std::max(f_max, fc);
    worst_diff = std::max(worst_diff, std::abs(fc - fy));
  }
  std::printf(
      "[ measured ] 340 km, i = 51.7 deg, 2012: eclipse fraction %.4f..%.4f, |conical - cyl| <= %.4f\n",
      f_min, f_max, worst_diff);
  EXPECT_GT(f_max, 0.37);  // β ≈ 0 occurs as the node sweeps
  EXPECT_LT(worst_diff, 0.01);
}

}  // namespace
}  // namespace cs

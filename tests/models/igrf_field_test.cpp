// Tests of the IGRF-14 field: the official BGS/IAGA check values (data/igrf/CHECK_VALUES.md), the degree-1
// limit against the dipole, B = −∇V, ∇×B = 0, ∇·B = 0, poles, ECI/ECEF, geodetic rotation, time interpolation
// and SV, and loader errors.
#include "models/igrf_field.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "math/time_scales.h"
#include "models/earth_shape.h"
#include "models/magnetic_field.h"

namespace cs {
namespace {

constexpr double kDeg = M_PI / 180.0;
const std::string kCoeffPath = std::string(CS_SOURCE_DIR) + "/common/models/data/igrf/igrf14coeffs.txt";

const IgrfCoefficients& coeffs() {
  static const IgrfCoefficients c = load_igrf_coefficients(kCoeffPath);
  return c;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "igrf_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Message of the runtime_error thrown by load_igrf_coefficients(path, sha), or "" if none.
std::string load_error(const std::string& path, const std::string& sha = kIgrf14Sha256) {
  try {
    load_igrf_coefficients(path, sha);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// First `n` lines of the official file, each with its '\n'.
std::string first_lines(int n) {
  std::istringstream in(read_all(kCoeffPath));
  std::string out, line;
  for (int k = 0; k < n && std::getline(in, line); ++k) out += line + "\n";
  return out;
}

TEST(IgrfLoader, ReadsOfficialFile) {
  const IgrfCoefficients& c = coeffs();
  ASSERT_EQ(c.epochs_yr.size(), 26u);
  EXPECT_EQ(c.epochs_yr.front(), 1900.0);
  EXPECT_EQ(c.epochs_yr.back(), 2025.0);
  EXPECT_EQ(c.max_degree, 13);
  EXPECT_EQ(c.g_nT[0][igrf_index(1, 0)], -31543.0);   // g 1 0 @1900
  EXPECT_EQ(c.g_nT[25][igrf_index(1, 0)], -29350.0);  // g 1 0 @2025
  EXPECT_EQ(c.h_nT[25][igrf_index(1, 1)], 4545.5);    // h 1 1 @2025
  EXPECT_EQ(c.g_sv_nT_yr[igrf_index(1, 0)], 12.6);    // SV 2025-30
  EXPECT_EQ(c.h_sv_nT_yr[igrf_index(1, 1)], -21.5);
  EXPECT_EQ(c.h_nT[25][igrf_index(13, 13)], -0.5);  // last row @2025
  EXPECT_EQ(c.g_nT[19][igrf_index(11, 0)], 0.0);    // 1995: degree 10 only
  EXPECT_NE(c.g_nT[20][igrf_index(11, 0)], 0.0);    // 2000: degree 13
  EXPECT_EQ(c.g_sv_nT_yr[igrf_index(9, 0)], 0.0);   // SV to degree 8
}

TEST(IgrfLoader, TruncatedFileNamesFileAndLine) {
  // Cut at a row boundary: 100 lines = 4 header lines + 96 of the 195 rows.
  const std::string cut = temp_file("trunc.txt", first_lines(100));
  const std::string e1 = load_error(cut);
  EXPECT_NE(e1.find(cut + ":100:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("96 of 195"), std::string::npos) << e1;
  // Cut in the middle of line 60.
  std::string text = first_lines(60);
  text.resize(text.size() - 40);
  const std::string mid = temp_file("trunc_mid.txt", text);
  const std::string e2 = load_error(mid);
  EXPECT_NE(e2.find(mid + ":60: expected 30 fields"), std::string::npos) << e2;
  std::remove(cut.c_str());
  std::remove(mid.c_str());
}

TEST(IgrfLoader, NonNumericEntryNamesFileAndLine) {
  std::string text = first_lines(199);
  // Line 50's 10th field becomes "12x".
  std::size_t pos = 0;
  for (int k = 1; k < 50; ++k) pos = text.find('\n', pos) + 1;
  std::istringstream row(text.substr(pos, text.find('\n', pos) - pos));
  std::string tok;
  for (int k = 0; k < 10; ++k) row >> tok;
  const std::size_t at = text.find(" " + tok + " ", pos) + 1;
  text.replace(at, tok.size(), "12x");
  const std::string bad = temp_file("nonnum.txt", text);
  const std::string e = load_error(bad);
  EXPECT_NE(e.find(bad + ":50: field 10 ('12x')"), std::string::npos) << e;
  EXPECT_NE(e.find("is not a number"), std::string::npos) << e;
  std::remove(bad.c_str());
}

TEST(IgrfLoader, ChecksSha256) {
  std::string text = read_all(kCoeffPath);
  const std::size_t at = text.find("-29350.0");
  ASSERT_NE(at, std::string::npos);
  text[at + 5] = '1';  // -29351.0: well formed, different bytes
  const std::string mod = temp_file("modified.txt", text);
  const std::string e = load_error(mod);
  EXPECT_NE(e.find(mod + ": SHA-256"), std::string::npos) << e;
  EXPECT_NE(e.find(kIgrf14Sha256), std::string::npos) << e;
  EXPECT_EQ(load_error(mod, ""), "");
  EXPECT_EQ(load_igrf_coefficients(mod, "").g_nT[25][igrf_index(1, 0)], -29351.0);
  std::remove(mod.c_str());
}

struct CheckValue {
  double year, colat_deg, elon_deg, r_km, x_nT, y_nT, z_nT;
};

// CHECK_VALUES.md, "Official IGRF-14 reference code test values" (geocentric). The IGRF-13-only 2020.0 value
// (X = 3732.49, Y = 1293.25, Z = 50833.96) is not tested: only igrf14coeffs.txt is in the project.
const CheckValue kGeocentric[] = {
    {1900.0, 175, -150, 6300, -5072.93, 10620.34, -67233.55},
    {1915.0, 155, -120, 6350, 14692.62, 12387.97, -59640.81},
    {1930.0, 135, -90, 6400, 23925.47, 10358.94, -30640.98},
    {1945.0, 115, -60, 6450, 23642.86, -200.29, -7607.92},
    {1960.0, 95, -30, 6500, 23647.00, -9302.27, -3610.73},
    {1975.0, 75, 0, 6550, 30050.59, -3367.82, 6332.69},
    {1990.0, 55, 30, 6600, 25224.81, 1058.25, 30965.61},
    {2005.0, 35, 60, 6650, 14718.37, 2842.99, 46050.88},
    {2010.0, 170, 0, 6371, 17529.48, -7143.78, -42722.46},
    {2020.0, 15, 90, 6700, 3734.07, 1294.17, 50833.13},
    {2025.0, 56, -3, 6375, 28927.56, 261.98, 30910.08},
    {2030.0, 45, -5, 6375, 22959.82, 224.80, 40764.14},
};

TEST(IgrfCheckValues, OfficialGeocentricTableTo0p1nT) {
  double worst = 0;
  for (const CheckValue& v : kGeocentric) {
    const IgrfField f(coeffs(), 13, v.year);
    const NedField b = f.field_geocentric_ned_nT(v.r_km * 1e3, v.colat_deg * kDeg, v.elon_deg * kDeg);
    EXPECT_NEAR(b.x_north_nT, v.x_nT, 0.1) << v.year;
    EXPECT_NEAR(b.y_east_nT, v.y_nT, 0.1) << v.year;
    EXPECT_NEAR(b.z_down_nT, v.z_nT, 0.1) << v.year;
    EXPECT_NEAR(b.f_nT, std::sqrt(v.x_nT * v.x_nT + v.y_nT * v.y_nT + v.z_nT * v.z_nT), 0.2) << v.year;
    worst = std::max({worst, std::abs(b.x_north_nT - v.x_nT), std::abs(b.y_east_nT - v.y_nT),
                      std::abs(b.z_down_nT - v.z_nT)});
  }
  std::printf("[ measured ] worst |X, Y, Z - check value| over 12 cases: %.4f nT\n", worst);
}

// CHECK_VALUES.md has no geodetic table: check the igrf14syn rotation against the ECEF field projected on the
// WGS-84 north/east/down axes of the same point.
TEST(IgrfGeodetic, EqualsEcefFieldInEllipsoidalNedAxes) {
  const IgrfField f(coeffs(), 13, 2025.0);
  const double a = 6378137.0, fl = 1 / 298.257223563, e2 = fl * (2 - fl);
  for (const double lat_deg : {-89.0, -60.0, -34.0, 0.0, 23.5, 45.0, 72.0, 89.9}) {
    for (const double lon_deg : {-150.0, -3.0, 60.0}) {
      for (const double h_m : {0.0, 400e3, 2000e3}) {
        const double la = lat_deg * kDeg, lo = lon_deg * kDeg;
        const double n = a / std::sqrt(1 - e2 * std::sin(la) * std::sin(la));
        const Vec3 r((n + h_m) * std::cos(la) * std::cos(lo), (n + h_m) * std::cos(la) * std::sin(lo),
                     (n * (1 - e2) + h_m) * std::sin(la));
        ASSERT_NEAR(geodetic_altitude_m(r), h_m, 1e-3);
        const Vec3 north(-std::sin(la) * std::cos(lo), -std::sin(la) * std::sin(lo), std::cos(la));
        const Vec3 east(-std::sin(lo), std::cos(lo), 0);
        const Vec3 down(-std::cos(la) * std::cos(lo), -std::cos(la) * std::sin(lo), -std::sin(la));
        const Vec3 b = f.field_ecef_T(r) * 1e9;
        const NedField g = f.field_geodetic_ned_nT(h_m, la, lo);
        EXPECT_NEAR(g.x_north_nT, b.dot(north), 1e-7) << lat_deg << " " << lon_deg << " " << h_m;
        EXPECT_NEAR(g.y_east_nT, b.dot(east), 1e-7) << lat_deg << " " << lon_deg << " " << h_m;
        EXPECT_NEAR(g.z_down_nT, b.dot(down), 1e-7) << lat_deg << " " << lon_deg << " " << h_m;
        EXPECT_NEAR(g.f_nT, b.norm(), 1e-7);
      }
    }
  }
  // On the equator geodetic = geocentric at r = a + h; elsewhere X, Z differ (the rotation is not a no-op).
  const NedField eq_gd = f.field_geodetic_ned_nT(300e3, 0, 0.7);
  const NedField eq_gc = f.field_geocentric_ned_nT(a + 300e3, M_PI / 2, 0.7);
  EXPECT_NEAR(eq_gd.x_north_nT, eq_gc.x_north_nT, 1e-9);
  EXPECT_NEAR(eq_gd.z_down_nT, eq_gc.z_down_nT, 1e-9);
  const double la = 45 * kDeg, n = a / std::sqrt(1 - e2 * std::sin(la) * std::sin(la));
  const double rho = n * std::cos(la), z = n * (1 - e2) * std::sin(la);
  const NedField gd = f.field_geodetic_ned_nT(0, la, 0);
  const NedField gc = f.field_geocentric_ned_nT(std::hypot(rho, z), std::atan2(rho, z), 0);
  EXPECT_NEAR(gd.y_east_nT, gc.y_east_nT, 1e-9);
  EXPECT_NEAR(gd.f_nT, gc.f_nT, 1e-9);
  EXPECT_GT(std::abs(gd.x_north_nT - gc.x_north_nT), 100.0);  // ≈ Z sin(0.19°)
}

TEST(IgrfDegree1, EqualsDipoleWithSameCoefficients) {
  for (const double year : {2025.0, 1965.3, 2028.1}) {
    const IgrfField f(coeffs(), 1, year);
    const DipoleField d = dipole_from_igrf(f);
    EXPECT_EQ(d.g10_nT, f.g_nT(1, 0));
    EXPECT_EQ(d.h11_nT, f.h_nT(1, 1));
    for (const Vec3& r : {Vec3(6371.2e3, 0, 0), Vec3(3000e3, -4000e3, 4500e3), Vec3(100e3, 200e3, 6900e3),
                          Vec3(-5000e3, 2000e3, -4800e3), Vec3(-1e6, -6.6e6, 1e5), Vec3(0, 0, -7e6)}) {
      const Vec3 ref = dipole_field_ecef(d, r);
      EXPECT_LT((f.field_ecef_T(r) - ref).norm(), 1e-12 * ref.norm()) << year << ": " << r.transpose();
    }
  }
  // At 2025.0 the degree-1 coefficients are the project's default dipole.
  const DipoleField d = dipole_from_igrf(IgrfField(coeffs(), 13, 2025.0));
  EXPECT_EQ(d.g10_nT, DipoleField{}.g10_nT);
  EXPECT_EQ(d.g11_nT, DipoleField{}.g11_nT);
  EXPECT_EQ(d.h11_nT, DipoleField{}.h11_nT);
}

const Vec3 kPoints[] = {
    Vec3(6378e3, 0, 0),         Vec3(3000e3, -4000e3, 4500e3), Vec3(-4500e3, 2000e3, -4400e3),
    Vec3(-1e6, -6.6e6, 1e5),    Vec3(1.2e6, 0.8e6, 6.6e6),     Vec3(2e4, -1e4, -6.9e6),
    Vec3(-2.9e6, 5.1e6, 3.8e6), Vec3(5.9e6, 3.1e6, -1.5e6)};

TEST(IgrfConsistency, FieldIsMinusGradientOfPotential) {
  const IgrfField f(coeffs(), 13, 2025.0);
  const double h = 20.0;
  for (const Vec3& r : kPoints) {
    Vec3 grad;
    for (int k = 0; k < 3; ++k) {
      const Vec3 dr = h * Vec3::Unit(k);
      grad[k] = (f.potential_T_m(r + dr) - f.potential_T_m(r - dr)) / (2 * h);
    }
    const Vec3 b = f.field_ecef_T(r);
    EXPECT_LT((b + grad).norm(), 1e-8 * b.norm()) << r.transpose() << "\n"
                                                  << b.transpose() << "\n"
                                                  << -grad.transpose();
  }
}

TEST(IgrfConsistency, CurlAndDivergenceVanish) {
  const IgrfField f(coeffs(), 13, 2025.0);
  const double h = 10.0;
  for (const Vec3& r : kPoints) {
    Mat3 jac;  // jac(i, k) = ∂B_i/∂x_k
    for (int k = 0; k < 3; ++k) {
      const Vec3 dr = h * Vec3::Unit(k);
      jac.col(k) = (f.field_ecef_T(r + dr) - f.field_ecef_T(r - dr)) / (2 * h);
    }
    const Vec3 curl(jac(2, 1) - jac(1, 2), jac(0, 2) - jac(2, 0), jac(1, 0) - jac(0, 1));
    const double scale = jac.norm();  // ≈ 3 |B| / r
    EXPECT_GT(scale, 1e-12);
    EXPECT_LT(curl.norm(), 1e-7 * scale) << r.transpose();
    EXPECT_LT(std::abs(jac.trace()), 1e-7 * scale) << r.transpose();
  }
}

TEST(IgrfConsistency, SurfaceMagnitudeInObservedRange) {
  const IgrfField f(coeffs(), 13, 2025.0);
  double lo = 1e9, hi = 0;
  for (double lat = -90; lat <= 90; lat += 1) {
    for (double lon = -180; lon < 180; lon += 1) {
      const double fn = f.field_geodetic_ned_nT(0, lat * kDeg, lon * kDeg).f_nT;
      lo = std::min(lo, fn);
      hi = std::max(hi, fn);
    }
  }
  std::printf("[ measured ] |B| on the WGS-84 surface at 2025.0 (1 deg grid): %.0f .. %.0f nT\n", lo, hi);
  EXPECT_GT(lo, 22000.0);
  EXPECT_LT(hi, 67000.0);
  EXPECT_LT(lo, 24000.0);  // the South Atlantic anomaly is there
  EXPECT_GT(hi, 64000.0);
}

TEST(IgrfPoles, FiniteAndContinuous) {
  const IgrfField f(coeffs(), 13, 2020.0);
  for (const double z : {6371.2e3, -6371.2e3, 7000e3, -7000e3}) {
    const Vec3 b0 = f.field_ecef_T(Vec3(0, 0, z));
    ASSERT_TRUE(b0.allFinite());
    for (const double lon : {0.0, 1.0, 2.5, -2.0}) {
      const Vec3 near(1e-2 * std::cos(lon), 1e-2 * std::sin(lon), z);  // 1 cm off the axis
      EXPECT_LT((f.field_ecef_T(near) - b0).norm(), 1e-7 * b0.norm()) << z << " " << lon;
      const Vec3 off(1e3 * std::cos(lon), 1e3 * std::sin(lon), z);  // 1 km off: a small, smooth change
      EXPECT_LT((f.field_ecef_T(off) - b0).norm(), 1e-3 * b0.norm()) << z << " " << lon;
    }
  }
  for (const double colat : {0.0, M_PI}) {
    for (const double lon : {0.0, 1.3}) {
      const NedField a = f.field_geocentric_ned_nT(6800e3, colat, lon);
      const NedField b = f.field_geocentric_ned_nT(6800e3, colat == 0 ? 1e-9 : M_PI - 1e-9, lon);
      ASSERT_TRUE(std::isfinite(a.x_north_nT) && std::isfinite(a.y_east_nT) && std::isfinite(a.z_down_nT));
      EXPECT_NEAR(a.x_north_nT, b.x_north_nT, 1e-4);
      EXPECT_NEAR(a.y_east_nT, b.y_east_nT, 1e-4);
      EXPECT_NEAR(a.z_down_nT, b.z_down_nT, 1e-4);
    }
  }
}

TEST(IgrfFrames, EciRotatedBackEqualsEcef) {
  const IgrfField f(coeffs(), 13, 2025.0);
  for (const double angle : {0.0, 1.234, -2.9, 5.5}) {
    const Mat3 e = eci_to_ecef(angle);
    for (const Vec3& r_eci : kPoints) {
      const Vec3 b_ecef = f.field_ecef_T(e * r_eci);
      EXPECT_LT((e * f.field_eci_T(r_eci, angle) - b_ecef).norm(), 1e-14 * b_ecef.norm());
    }
  }
  EXPECT_EQ(f.field_eci_T(kPoints[1], 0), f.field_ecef_T(kPoints[1]));
}

TEST(IgrfTime, SecularVariationAndLinearInterpolation) {
  const IgrfCoefficients& c = coeffs();
  IgrfField f(c, 13, 2027.5);
  for (int n = 1; n <= 13; ++n) {
    for (int m = 0; m <= n; ++m) {
      const int i = igrf_index(n, m);
      EXPECT_NEAR(f.g_nT(n, m), c.g_nT[25][i] + 2.5 * c.g_sv_nT_yr[i], 1e-9) << n << " " << m;
      EXPECT_NEAR(f.h_nT(n, m), c.h_nT[25][i] + 2.5 * c.h_sv_nT_yr[i], 1e-9) << n << " " << m;
    }
  }
  EXPECT_NEAR(f.g_nT(1, 0), -29350.0 + 2.5 * 12.6, 1e-9);
  // Between epochs: 2012.5 is the mean of 2010 and 2015; 2011.0 is 4/5 of 2010 + 1/5 of 2015.
  f.set_time_decimal_year(2012.5);
  EXPECT_NEAR(f.g_nT(1, 0), 0.5 * (-29496.57 + -29441.46), 1e-9);
  f.set_time_decimal_year(2011.0);
  for (int n = 1; n <= 13; ++n) {
    for (int m = 0; m <= n; ++m) {
      const int i = igrf_index(n, m);
      EXPECT_NEAR(f.g_nT(n, m), 0.8 * c.g_nT[22][i] + 0.2 * c.g_nT[23][i], 1e-9);
      EXPECT_NEAR(f.h_nT(n, m), 0.8 * c.h_nT[22][i] + 0.2 * c.h_nT[23][i], 1e-9);
    }
  }
  // So the field is linear in time between epochs, and re-timing equals a fresh model.
  const Vec3 r(3000e3, -4000e3, 4500e3);
  const Vec3 b10 = IgrfField(c, 13, 2010.0).field_ecef_T(r), b15 = IgrfField(c, 13, 2015.0).field_ecef_T(r);
  f.set_time_decimal_year(2012.5);
  EXPECT_LT((f.field_ecef_T(r) - 0.5 * (b10 + b15)).norm(), 1e-12 * b10.norm());
  f.set_time_decimal_year(2015.0);
  EXPECT_EQ(f.field_ecef_T(r), b15);
  EXPECT_EQ(f.decimal_year(), 2015.0);
  // Exactly on the last epoch and from a Julian date.
  f.set_time_jd_utc(julian_date(2025, 1, 1, 0, 0, 0));
  EXPECT_EQ(f.g_nT(1, 0), -29350.0);
}

TEST(IgrfTime, DecimalYearFromJulianDateAsNoaa) {
  EXPECT_NEAR(decimal_year_from_jd_utc(julian_date(2022, 10, 5, 0, 0, 0)), 2022.75890, 5e-6);
  EXPECT_NEAR(decimal_year_from_jd_utc(julian_date(2022, 10, 5, 0, 0, 0)), 2022 + 277.0 / 365.0, 1e-9);
  EXPECT_NEAR(decimal_year_from_jd_utc(julian_date(2024, 12, 31, 12, 0, 0)), 2024 + 365.5 / 366.0, 1e-9);
  EXPECT_NEAR(decimal_year_from_jd_utc(julian_date(2000, 1, 1, 0, 0, 0)), 2000.0, 1e-9);
  EXPECT_NEAR(decimal_year_from_jd_utc(julian_date(1999, 12, 31, 18, 0, 0)), 1999 + 364.75 / 365.0, 1e-9);
}

TEST(IgrfField, RejectsBadDegreeAndTime) {
  EXPECT_THROW(IgrfField(coeffs(), 0, 2025.0), std::invalid_argument);
  EXPECT_THROW(IgrfField(coeffs(), 14, 2025.0), std::invalid_argument);
  EXPECT_THROW(IgrfField(coeffs(), 13, 1899.9), std::out_of_range);
  EXPECT_THROW(IgrfField(coeffs(), 13, 2035.1), std::out_of_range);
  EXPECT_NO_THROW(IgrfField(coeffs(), 13, 2035.0));
}

}  // namespace
}  // namespace cs

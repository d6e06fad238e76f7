// Tests of the dipole against a direct degree-1 spherical-harmonic sum, equatorial |B|, ECI/ECEF relation.
#include "models/magnetic_field.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/earth_shape.h"

namespace cs {
namespace {

Vec3 direct_degree1(const DipoleField& d, const Vec3& r_ecef) {
  const double r = r_ecef.norm();
  const double th = std::acos(r_ecef.z() / r);
  const double ph = std::atan2(r_ecef.y(), r_ecef.x());
  const double q = std::pow(d.reference_radius_m / r, 3);
  const double g10 = d.g10_nT * 1e-9, g11 = d.g11_nT * 1e-9, h11 = d.h11_nT * 1e-9;
  const double br = 2 * q * (g10 * std::cos(th) + (g11 * std::cos(ph) + h11 * std::sin(ph)) * std::sin(th));
  const double bt = -q * (-g10 * std::sin(th) + (g11 * std::cos(ph) + h11 * std::sin(ph)) * std::cos(th));
  const double bp = -q * (-g11 * std::sin(ph) + h11 * std::cos(ph));
  const Vec3 e_r(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  const Vec3 e_t(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), -std::sin(th));
  const Vec3 e_p(-std::sin(ph), std::cos(ph), 0);
  return br * e_r + bt * e_t + bp * e_p;
}

TEST(Dipole, MatchesDirectSphericalHarmonicSum) {
  const DipoleField d;
  for (const Vec3& r : {Vec3(6371.2e3, 0, 0), Vec3(3000e3, -4000e3, 4500e3), Vec3(100e3, 200e3, 6900e3),
                        Vec3(-5000e3, 2000e3, -4800e3), Vec3(-1e6, -6.6e6, 1e5)}) {
    const Vec3 b = dipole_field_ecef(d, r);
    const Vec3 ref = direct_degree1(d, r);
    EXPECT_LT((b - ref).norm(), 1e-12 * ref.norm()) << r.transpose();
  }
}

TEST(Dipole, EquatorialSurfaceMagnitudeAndDirection) {
  const DipoleField d;
  const Vec3 m(d.g11_nT, d.h11_nT, d.g10_nT);  // moment direction ∝ −(Earth's dipole), in nT·a³
  // A point on the magnetic equator (m·r = 0) at the reference radius: |B| = |m| = sqrt(g10² + g11² + h11²).
  const Vec3 r = m.unitOrthogonal() * d.reference_radius_m;
  const double b_uT = dipole_field_ecef(d, r).norm() * 1e6;
  std::printf("[ measured ] |B| at the magnetic equator, r = a: %.3f uT\n", b_uT);
  EXPECT_NEAR(b_uT, 29.733, 0.002);
  EXPECT_NEAR(b_uT, 29.8, 0.1);
  // There the field is antiparallel to m (i.e. points to geographic north for g10 < 0), and twice as strong
  // at the magnetic poles.
  EXPECT_GT(dipole_field_ecef(d, r).z(), 0);
  EXPECT_NEAR(dipole_field_ecef(d, m.normalized() * d.reference_radius_m).norm() * 1e6, 2 * b_uT, 1e-9);
  // 1/r³ fall-off.
  EXPECT_NEAR(dipole_field_ecef(d, 2 * r).norm() * 8, dipole_field_ecef(d, r).norm(), 1e-18);
}

TEST(Dipole, EciIsRotatedEcef) {
  const DipoleField d;
  const Vec3 r_eci(4000e3, 3000e3, 4200e3);
  const double angle = 1.234;
  const Mat3 e = eci_to_ecef(angle);
  const Vec3 b_eci = dipole_field_eci(d, r_eci, angle);
  EXPECT_LT((e * b_eci - dipole_field_ecef(d, e * r_eci)).norm(), 1e-20);
  EXPECT_LT((dipole_field_eci(d, r_eci, 0) - dipole_field_ecef(d, r_eci)).norm(), 1e-20);
}

}  // namespace
}  // namespace cs

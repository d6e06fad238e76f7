// ECI->ECEF rotation R3(θ) and WGS-84 geodetic height h = p cosφ + z sinφ − a√(1 − e² sin²φ) — MODELS.md §11.
#include "models/earth_shape.h"

#include <cmath>

namespace cs {
namespace {
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);
constexpr double kWgs84B = kWgs84A * (1.0 - kWgs84F);
}  // namespace

Mat3 eci_to_ecef(double earth_angle_rad) {
  const double c = std::cos(earth_angle_rad), s = std::sin(earth_angle_rad);
  Mat3 m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

double geodetic_altitude_m(const Vec3& r_m) {
  const double z = r_m.z();
  const double p = std::hypot(r_m.x(), r_m.y());
  if (p < 1e-9) return std::abs(z) - kWgs84B;  // on the axis
  // φ_{k+1} = atan2(z + e² N(φ_k) sin φ_k, p); the error contracts by ≈ e² N/(N + h) < 0.0067 per iteration,
  // so six iterations from the geocentric-corrected start reach rounding for any point outside a few km of
  // the centre.
  double phi = std::atan2(z, p * (1.0 - kWgs84E2));
  for (int k = 0; k < 6; ++k) {
    const double s = std::sin(phi);
    const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * s * s);
    phi = std::atan2(z + kWgs84E2 * n * s, p);
  }
  const double s = std::sin(phi), c = std::cos(phi);
  return p * c + z * s - kWgs84A * std::sqrt(1.0 - kWgs84E2 * s * s);
}

}  // namespace cs

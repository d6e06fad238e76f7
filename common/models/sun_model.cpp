// Sun direction (Astronomical Almanac low-precision formula) and cylindrical Earth shadow — MODELS.md §11.
#include "models/sun_model.h"

#include <cmath>

namespace cs {

Vec3 sun_direction_eci(double jd) {
  constexpr double kDeg = 0.017453292519943295769236907684886;
  const double n = jd - 2451545.0;
  const double l_deg = 280.460 + 0.9856474 * n;       // mean longitude (aberration included)
  const double g = (357.528 + 0.9856003 * n) * kDeg;  // mean anomaly
  const double lambda =
      (l_deg + 1.915 * std::sin(g) + 0.020 * std::sin(2.0 * g)) * kDeg;  // ecliptic longitude
  const double eps = (23.439 - 0.0000004 * n) * kDeg;                    // obliquity of the ecliptic
  const double cl = std::cos(lambda), sl = std::sin(lambda);
  return Vec3(cl, std::cos(eps) * sl, std::sin(eps) * sl).normalized();
}

bool in_cylindrical_shadow(const Vec3& r_eci_m, const Vec3& sun_dir_eci, double earth_radius_m) {
  const double along = r_eci_m.dot(sun_dir_eci);
  if (along >= 0) return false;  // on the day side of the terminator plane
  const Vec3 perp = r_eci_m - along * sun_dir_eci;
  return perp.squaredNorm() < earth_radius_m * earth_radius_m;
}

}  // namespace cs

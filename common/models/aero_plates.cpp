// Plate + body aerodynamic acceleration — MODELS.md §4, [AERO] eq. 5 (per plate) and eq. 8 (p(θ), g(θ)).
#include "models/aero_plates.h"

#include <cmath>

namespace cs {

Vec3 aero_accel_eci(const AeroProperties& p, double mass_kg, double density_kg_m3, const Vec3& v_rel_eci_m_s,
                    const Mat3& body_to_eci) {
  const double v2 = v_rel_eci_m_s.squaredNorm();
  if (!(density_kg_m3 > 0) || !(v2 > 0) || !(mass_kg > 0)) return Vec3::Zero();
  const double v = std::sqrt(v2);
  const Vec3 e_v = v_rel_eci_m_s / v;
  const double q = density_kg_m3 * v2 / mass_kg;  // ρV²/m
  const double eps = p.epsilon, eta = p.eta;
  Vec3 f = Vec3::Zero();
  for (const AeroPlate& plate : p.plates) {
    if (!(plate.area_m2 > 0)) continue;
    Vec3 n = body_to_eci * plate.normal_body.normalized();
    double c = e_v.dot(n);
    if (c < 0) {  // the flow meets the other face
      n = -n;
      c = -c;
    }
    // Eq. 5: f = −(ρV²S/m) {(1−ε) c e_v + 2ε c² n + (1−ε) η c n}.
    const double k = q * plate.area_m2;
    f -= k * ((1.0 - eps) * c * e_v + (2.0 * eps * c * c + (1.0 - eps) * eta * c) * n);
  }
  // Body drag f0 = −½ C_D ρ V² S0/m e_v.
  if (p.body_area_m2 > 0) f -= (0.5 * p.body_cd * q * p.body_area_m2) * e_v;
  return f;
}

// Eq. 8: p(θ) = −2ε sin³θ + η(ε−1) sin²θ + (ε−1) sin θ.
double aero_p(double theta_rad, double epsilon, double eta) {
  const double s = std::sin(theta_rad);
  return -2.0 * epsilon * s * s * s + eta * (epsilon - 1.0) * s * s + (epsilon - 1.0) * s;
}

// Eq. 8: g(θ) = −cos θ sin θ (η − εη + 2ε sin θ).
double aero_g(double theta_rad, double epsilon, double eta) {
  const double s = std::sin(theta_rad), c = std::cos(theta_rad);
  return -c * s * (eta - epsilon * eta + 2.0 * epsilon * s);
}

}  // namespace cs

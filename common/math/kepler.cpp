// Kepler elements <-> ECI; two-body propagation by Kepler's equation in ΔE with Lagrange f, g (Vallado §2.3).
#include "math/kepler.h"

#include <cmath>
#include <stdexcept>

namespace cs {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

double wrap_two_pi(double x) {
  double y = std::fmod(x, kTwoPi);
  if (y < 0) y += kTwoPi;
  return y;
}

// Rotation from the perifocal frame (P toward periapsis, Q 90° ahead in the orbit, W the orbit normal) to
// ECI: R3(−Ω) R1(−i) R3(−ω).
Mat3 perifocal_to_eci(double raan, double inc, double argp) {
  const double co = std::cos(raan), so = std::sin(raan);
  const double ci = std::cos(inc), si = std::sin(inc);
  const double cw = std::cos(argp), sw = std::sin(argp);
  Mat3 m;
  m << co * cw - so * sw * ci, -co * sw - so * cw * ci, so * si,  //
      so * cw + co * sw * ci, -so * sw + co * cw * ci, -co * si,  //
      sw * si, cw * si, ci;
  return m;
}

}  // namespace

StateVector elements_to_eci(const KeplerElements& el, double mu) {
  if (!(el.a_m > 0) || !(el.e >= 0 && el.e < 1))
    throw std::invalid_argument("elements_to_eci: need a > 0, 0 <= e < 1");
  const double p = el.a_m * (1 - el.e * el.e);
  const double cn = std::cos(el.true_anomaly_rad), sn = std::sin(el.true_anomaly_rad);
  const double r = p / (1 + el.e * cn);
  const double vs = std::sqrt(mu / p);
  const Vec3 r_pf(r * cn, r * sn, 0);
  const Vec3 v_pf(-vs * sn, vs * (el.e + cn), 0);
  const Mat3 m = perifocal_to_eci(el.raan_rad, el.i_rad, el.argp_rad);
  StateVector s;
  s.r_m = m * r_pf;
  s.v_m_s = m * v_pf;
  return s;
}

KeplerElements eci_to_elements(const StateVector& s, double mu) {
  const Vec3& r = s.r_m;
  const Vec3& v = s.v_m_s;
  const double rn = r.norm();
  const Vec3 h = r.cross(v);
  const double hn = h.norm();
  if (!(rn > 0) || !(hn > 0)) throw std::invalid_argument("eci_to_elements: degenerate state");
  const Vec3 hu = h / hn;
  const Vec3 e_vec = ((v.squaredNorm() - mu / rn) * r - r.dot(v) * v) / mu;
  KeplerElements el;
  el.a_m = 1.0 / (2.0 / rn - v.squaredNorm() / mu);
  el.e = e_vec.norm();
  el.i_rad = std::atan2(std::hypot(h.x(), h.y()), h.z());
  // Node line; for an equatorial orbit the X axis is taken as the reference direction (Ω = 0).
  Vec3 node(-h.y(), h.x(), 0);
  Vec3 node_u = Vec3::UnitX();
  if (node.norm() > 1e-12 * hn) {
    node_u = node.normalized();
    el.raan_rad = wrap_two_pi(std::atan2(node_u.y(), node_u.x()));
  } else {
    el.raan_rad = 0;
  }
  const Vec3 ru = r / rn;
  if (el.e > 1e-13) {
    const Vec3 eu = e_vec / el.e;
    el.argp_rad = wrap_two_pi(std::atan2(hu.dot(node_u.cross(eu)), node_u.dot(eu)));
    el.true_anomaly_rad = wrap_two_pi(std::atan2(hu.dot(eu.cross(ru)), eu.dot(ru)));
  } else {  // circular: periapsis at the node, the true anomaly is the argument of latitude
    el.argp_rad = 0;
    el.true_anomaly_rad = wrap_two_pi(std::atan2(hu.dot(node_u.cross(ru)), node_u.dot(ru)));
  }
  return el;
}

StateVector kepler_propagate(const StateVector& s0, double dt, double mu) {
  const Vec3& r0v = s0.r_m;
  const Vec3& v0v = s0.v_m_s;
  const double r0 = r0v.norm();
  const double alpha = 2.0 / r0 - v0v.squaredNorm() / mu;  // 1/a
  if (!(alpha > 0)) throw std::invalid_argument("kepler_propagate: orbit is not elliptic");
  const double a = 1.0 / alpha;
  const double sqrt_a = std::sqrt(a);
  const double n = std::sqrt(mu * alpha * alpha * alpha);
  const double sigma0 = r0v.dot(v0v) / std::sqrt(mu);  // r0·v0/√μ
  const double ecos_e0 = 1.0 - r0 * alpha;
  const double esin_e0 = sigma0 / sqrt_a;
  // Mean anomaly difference reduced to [−π, π]; f, g are periodic in ΔE.
  const double m_full = n * dt;
  const double m = m_full - kTwoPi * std::nearbyint(m_full / kTwoPi);
  // Kepler's equation in x = ΔE: x + e sinE0 (1 − cos x) − e cosE0 sin x = M. Its derivative is r/a > 0 and
  // the root lies in [M − 2, M + 2]: Newton with a bisection safeguard.
  double lo = m - 2.0, hi = m + 2.0, x = m;
  for (int it = 0; it < 100; ++it) {
    const double sx = std::sin(x), cx = std::cos(x);
    const double f = x + esin_e0 * (1.0 - cx) - ecos_e0 * sx - m;
    if (f > 0)
      hi = x;
    else
      lo = x;
    const double fp = 1.0 + esin_e0 * sx - ecos_e0 * cx;
    double xn = x - f / fp;
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    const double dx = xn - x;
    x = xn;
    if (std::abs(dx) <= 1e-15 * (1.0 + std::abs(x))) break;
  }
  const double sx = std::sin(x), cx = std::cos(x);
  const double s_half = std::sin(0.5 * x);
  const double one_minus_c = 2.0 * s_half * s_half;
  const double r = a * (1.0 - ecos_e0 * cx + esin_e0 * sx);
  const double f = 1.0 - (a / r0) * one_minus_c;
  const double g = (sigma0 * a * one_minus_c + r0 * sqrt_a * sx) / std::sqrt(mu);
  const double fdot = -std::sqrt(mu * a) * sx / (r * r0);
  const double gdot = 1.0 - (a / r) * one_minus_c;
  StateVector s;
  s.r_m = f * r0v + g * v0v;
  s.v_m_s = fdot * r0v + gdot * v0v;
  return s;
}

}  // namespace cs

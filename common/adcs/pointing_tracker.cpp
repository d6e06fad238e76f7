// Rate- and acceleration-limited attitude reference (eigen-axis-like shaping on a fixed substep grid); the
// law, its integration and the determinism rules are in pointing_tracker.h.
#include "adcs/pointing_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cs {
namespace {

constexpr double kTickTolerance = 1e-9;  // in substeps

// exp(θ/2) as a unit quaternion: the rotation by |θ| about θ / |θ|.
Quat exp_rotation(const Vec3& theta) {
  const double a = theta.norm();
  // sin(a/2) / a, by its series where the quotient would lose digits (the a⁴ term is below 1e-19 there).
  const double s = a < 1e-4 ? 0.5 - a * a / 48.0 : std::sin(0.5 * a) / a;
  return Quat(std::cos(0.5 * a), s * theta.x(), s * theta.y(), s * theta.z());
}

std::string num(double x) { return std::to_string(x); }

}  // namespace

PointingTracker::PointingTracker(const Quat& initial, double max_rate_rad_s, double max_accel_rad_s2,
                                 double substep_s)
    : w_max_(max_rate_rad_s),
      e_max_(max_accel_rad_s2),
      h_(substep_s),
      q0_(initial.normalized()),
      target_(q0_) {
  for (double x : {w_max_, e_max_, h_}) {
    if (!(x > 0) || !std::isfinite(x)) {
      throw std::invalid_argument(
          "PointingTracker: max_rate_rad_s, max_accel_rad_s2 and substep_s must be finite and > 0");
    }
  }
  gain_1_s_ = kGainPerSubstep / h_;
  phi0_rad_ = kShapeMargin * kShapeMargin * e_max_ / (2.0 * gain_1_s_ * gain_1_s_);
}

long PointingTracker::tick_floor(double t_s) const {
  return static_cast<long>(std::floor(t_s / h_ + kTickTolerance));
}

void PointingTracker::set_target(double t_s, const Quat& target) {
  const long k = static_cast<long>(std::ceil(t_s / h_ - kTickTolerance));
  if (k < n_) {
    throw std::logic_error("PointingTracker::set_target: t = " + num(t_s) +
                           " s is before the current substep, which starts at " + num(substep_start_s()) +
                           " s");
  }
  const Quat q = target.normalized();
  pending_.erase(
      std::remove_if(pending_.begin(), pending_.end(), [k](const auto& p) { return p.first >= k; }),
      pending_.end());
  if (k > n_) {
    pending_.emplace_back(k, q);
    return;
  }
  // For the current substep (t_s at its start): its acceleration is chosen again from the boundary state.
  target_ = q;
  targeted_ = true;
  resting_ = false;
  shape();
}

void PointingTracker::shape() {
  if (resting_) {
    a_ = Vec3::Zero();
    return;
  }
  Quat d = q0_.conjugate() * target_;  // the target in the current axes
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const double s = d.vec().norm();
  const double phi = 2.0 * std::atan2(s, d.w());
  if (phi <= kRestAngle_rad && w0_.norm() <= kRestRate_rad_s) {
    // Snap onto the target, with the sign nearest the current quaternion.
    q0_ = q0_.coeffs().dot(target_.coeffs()) < 0 ? Quat(-target_.coeffs()) : target_;
    w0_ = Vec3::Zero();
    a_ = Vec3::Zero();
    resting_ = true;
    return;
  }
  // v(φ) = min(ω_max, k √(2 ε_max) (√(φ + φ0) − √φ0)), written without the cancellation near φ = 0.
  const double speed = std::min(w_max_, kShapeMargin * std::sqrt(2.0 * e_max_) * phi /
                                            (std::sqrt(phi + phi0_rad_) + std::sqrt(phi0_rad_)));
  const Vec3 w_desired = s > 0 ? Vec3(d.vec() * (speed / s)) : Vec3::Zero();
  a_ = (w_desired - w0_) / h_;
  const double a_norm = a_.norm();
  if (a_norm > e_max_) a_ *= e_max_ / a_norm;
}

void PointingTracker::propagate(double tau_s, Quat* q, Vec3* w) const {
  const Vec3 theta =
      w0_ * tau_s + a_ * (0.5 * tau_s * tau_s) + w0_.cross(a_) * (tau_s * tau_s * tau_s / 12.0);
  *q = (q0_ * exp_rotation(theta)).normalized();
  *w = w0_ + a_ * tau_s;
}

void PointingTracker::step() {
  if (!resting_) {
    Quat q;
    Vec3 w;
    propagate(h_, &q, &w);
    q0_ = q;
    w0_ = w;
  }
  ++n_;
  if (!pending_.empty() && pending_.front().first <= n_) {
    target_ = pending_.front().second;
    pending_.erase(pending_.begin());
    targeted_ = true;
    resting_ = false;
  }
  shape();
}

void PointingTracker::advance_to(double t_s) {
  const long m = tick_floor(t_s);
  if (m < n_) {
    throw std::logic_error("PointingTracker::advance_to: t = " + num(t_s) +
                           " s is before the current substep, which starts at " + num(substep_start_s()) +
                           " s");
  }
  while (n_ < m) {
    if (resting_) {
      // Nothing moves until the next target: skip to the tick before it (step() then does what stepping
      // through would have done — nothing — and enters the next substep).
      const long next = pending_.empty() ? m : std::min(m, pending_.front().first);
      n_ = std::max(n_, next - 1);
    }
    step();
  }
  t_s_ = std::max(t_s_, t_s);
}

PointingTracker::State PointingTracker::at(double t_s) {
  advance_to(t_s);
  return evaluate(t_s);
}

PointingTracker::State PointingTracker::evaluate(double t_s) const {
  State st;
  st.t_s = t_s;
  st.at_rest = resting_;
  st.targeted = targeted_;
  if (resting_) {
    st.orientation = q0_;
    return st;
  }
  propagate(t_s - static_cast<double>(n_) * h_, &st.orientation, &st.rate_rad_s);
  st.accel_rad_s2 = a_;
  return st;
}

}  // namespace cs

// Tests of the rate- and acceleration-limited attitude reference (adcs/pointing_tracker.h): |ε| ≤ ε_max and
// |ω| ≤ ω_max at every substep, rest-to-rest turns between the time-optimal 2 √(Φ/ε) (or Φ/ω + ω/ε) and
// 1.3 × it, convergence onto the target and rest there (ω = 0 exactly), no overshoot, a retarget while
// turning with ω continuous, the target's quaternion sign irrelevant, ω and ε equal to the finite
// differences of q and ω, and bit-for-bit determinism (also across different query patterns and skips at
// rest).
#include "adcs/pointing_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace cs {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kH = 0.05;

// Rotation vector (angle · axis) of a unit quaternion, the short way round.
Vec3 rotation_vector(Quat q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s == 0) return Vec3::Zero();
  return q.vec() * (2.0 * std::atan2(s, q.w()) / s);
}

double angle_between(const Quat& a, const Quat& b) { return rotation_vector(a.conjugate() * b).norm(); }

Quat rot(double angle_rad, const Vec3& axis) { return Quat(Eigen::AngleAxisd(angle_rad, axis.normalized())); }

bool bit_equal(const PointingTracker::State& a, const PointingTracker::State& b) {
  return a.orientation.coeffs() == b.orientation.coeffs() && a.rate_rad_s == b.rate_rad_s &&
         a.accel_rad_s2 == b.accel_rad_s2 && a.at_rest == b.at_rest && a.targeted == b.targeted;
}

struct Limits {
  double max_rate = 0, max_accel = 0, max_rate_jump = 0;  // rate jump: |Δω| / Δt between samples
  bool monotone = true;                                   // angle to the target never grew
  double settle_s = -1;  // first sample with angle < 1e-6 rad and |ω| < 1e-8 rad/s after which it stays so
  double rest_s = -1;    // first sample at rest
};

// Samples the tracker every substep and at a quarter and three quarters of it, from its time to t_end.
Limits run(PointingTracker& p, double t_end, bool check_monotone = false) {
  Limits l;
  double prev_angle = angle_between(p.state().orientation, p.target());
  Vec3 prev_w = p.rate();
  double prev_t = p.time_s();
  const long n0 = p.tick();
  const long n1 = static_cast<long>(std::llround(t_end / kH));
  for (long n = n0; n < n1; ++n) {
    for (double f : {0.0, 0.25, 0.75}) {
      const double t = (static_cast<double>(n) + f) * kH;
      if (t < p.time_s()) continue;
      const PointingTracker::State s = p.at(t);
      l.max_rate = std::max(l.max_rate, s.rate_rad_s.norm());
      l.max_accel = std::max(l.max_accel, s.accel_rad_s2.norm());
      if (t > prev_t + 1e-9)  // (not the same instant written twice: 7.3 and 146 · 0.05)
        l.max_rate_jump = std::max(l.max_rate_jump, (s.rate_rad_s - prev_w).norm() / (t - prev_t));
      const double angle = angle_between(s.orientation, p.target());
      if (check_monotone && angle > prev_angle + 1e-12) l.monotone = false;
      const bool settled = angle < 1e-6 && s.rate_rad_s.norm() < 1e-8;
      if (!settled) l.settle_s = -1;
      if (settled && l.settle_s < 0) l.settle_s = t;
      if (s.at_rest && l.rest_s < 0) l.rest_s = t;
      if (!s.at_rest) l.rest_s = -1;
      prev_angle = angle;
      prev_w = s.rate_rad_s;
      prev_t = t;
    }
  }
  return l;
}

TEST(PointingTracker, RestToRestTurnIsNearTimeOptimalWithinTheLimits) {
  const double e_max = 1.0 * kDeg;
  const Quat q0 = rot(0.4, Vec3(1, -2, 0.5));
  const Vec3 axis = Vec3(0.3, 1, -0.2).normalized();
  const double phi = 90 * kDeg;
  {
    // Acceleration-limited (the rate limit is not reached): T* = 2 √(Φ/ε).
    PointingTracker p(q0, 20 * kDeg, e_max);
    p.set_target(0.0, q0 * rot(phi, axis));
    const Limits l = run(p, 60.0, true);
    const double t_opt = 2.0 * std::sqrt(phi / e_max);
    std::printf("90 deg, 1 deg/s^2: settled at %.2f s, at rest at %.2f s, time-optimal %.2f s (x%.3f)\n",
                l.settle_s, l.rest_s, t_opt, l.settle_s / t_opt);
    EXPECT_LE(l.max_accel, e_max * (1 + 1e-12));
    EXPECT_LE(l.max_rate, 20 * kDeg * (1 + 1e-12));
    EXPECT_LE(l.max_rate_jump, e_max * (1 + 1e-9));  // ω continuous: Lipschitz with ε_max
    EXPECT_TRUE(l.monotone);
    EXPECT_GE(l.settle_s, t_opt);
    EXPECT_LE(l.settle_s, 1.3 * t_opt);
    EXPECT_GT(l.rest_s, 0);
    EXPECT_LE(l.rest_s, 1.3 * t_opt);
    EXPECT_TRUE(p.at_rest());
    EXPECT_EQ(p.rate(), Vec3::Zero());
    EXPECT_EQ(p.accel(), Vec3::Zero());
    EXPECT_LT(angle_between(p.orientation(), q0 * rot(phi, axis)), 1e-9);
  }
  {
    // Rate-limited: T* = Φ/ω + ω/ε.
    const double w_max = 2.0 * kDeg;
    PointingTracker p(q0, w_max, e_max);
    p.set_target(0.0, q0 * rot(phi, axis));
    const Limits l = run(p, 120.0, true);
    const double t_opt = phi / w_max + w_max / e_max;
    std::printf("90 deg, 2 deg/s, 1 deg/s^2: settled at %.2f s, time-optimal %.2f s (x%.3f)\n", l.settle_s,
                t_opt, l.settle_s / t_opt);
    EXPECT_LE(l.max_accel, e_max * (1 + 1e-12));
    EXPECT_LE(l.max_rate, w_max * (1 + 1e-12));
    EXPECT_GT(l.max_rate, w_max * (1 - 1e-9));  // it coasts at the limit
    EXPECT_TRUE(l.monotone);
    EXPECT_GE(l.settle_s, t_opt);
    EXPECT_LE(l.settle_s, 1.3 * t_opt);
  }
}

TEST(PointingTracker, NoOvershootAlongTheEigenAxis) {
  // The turn stays on the eigen axis and the angle turned never passes Φ.
  for (double phi_deg : {0.01, 1.0, 20.0, 90.0, 179.0}) {
    const Quat q0 = rot(1.0, Vec3(0, 1, 1));
    const Vec3 axis = Vec3(1, 2, 3).normalized();
    const double phi = phi_deg * kDeg;
    PointingTracker p(q0, 3 * kDeg, 0.1 * kDeg);
    p.set_target(0.0, q0 * rot(phi, axis));
    double max_turned = 0, max_off_axis = 0;
    for (int n = 1; n < 40000 && !p.at_rest(); ++n) {
      const PointingTracker::State s = p.at(n * kH);
      const Vec3 turned = rotation_vector(q0.conjugate() * s.orientation);
      max_turned = std::max(max_turned, turned.dot(axis));
      max_off_axis = std::max(max_off_axis, (turned - turned.dot(axis) * axis).norm());
    }
    EXPECT_TRUE(p.at_rest()) << phi_deg;
    EXPECT_LE(max_turned, phi + 1e-10) << phi_deg;
    EXPECT_LT(max_off_axis, 1e-12) << phi_deg;
  }
}

TEST(PointingTracker, ConvergesAndStaysAtRestOnTheTarget) {
  const Quat target = rot(2.5, Vec3(-1, 0.2, 0.7));
  PointingTracker p(Quat::Identity(), 5 * kDeg, 1 * kDeg);
  p.set_target(0.0, target);
  const Limits l = run(p, 200.0);
  EXPECT_GT(l.settle_s, 0);
  EXPECT_GT(l.rest_s, 0);
  EXPECT_LT(l.rest_s, 100.0);
  // From the rest time to the end: always within the tolerances; at rest ω, ε are exactly zero.
  for (double t = 200.0; t < 400.0; t += 0.37) {
    const PointingTracker::State s = p.at(t);
    ASSERT_TRUE(s.at_rest);
    EXPECT_LT(angle_between(s.orientation, target), 1e-9);
    EXPECT_EQ(s.rate_rad_s, Vec3::Zero());
    EXPECT_EQ(s.accel_rad_s2, Vec3::Zero());
  }
}

TEST(PointingTracker, RetargetWhileTurningIsContinuousAndConverges) {
  const double w_max = 5 * kDeg, e_max = 1 * kDeg;
  const Quat q0 = Quat::Identity();
  const Quat a = rot(90 * kDeg, Vec3::UnitX());
  const Quat b = rot(60 * kDeg, Vec3::UnitY()) * rot(-30 * kDeg, Vec3::UnitZ());
  for (double t_retarget : {7.33, 8.0}) {  // inside a substep (effective at 7.35 s) and on a tick
    PointingTracker p(q0, w_max, e_max);
    p.set_target(0.0, a);
    const Limits l1 = run(p, t_retarget);
    const PointingTracker::State before = p.at(t_retarget);
    EXPECT_GT(before.rate_rad_s.norm(), 3 * kDeg);  // moving fast
    p.set_target(t_retarget, b);
    // On a tick: for the substep starting there; else pending until the next tick.
    EXPECT_LT(angle_between(p.target(), t_retarget == 8.0 ? b : a), 1e-15);
    const Limits l2 = run(p, 120.0);
    for (const Limits& l : {l1, l2}) {
      EXPECT_LE(l.max_accel, e_max * (1 + 1e-12));
      EXPECT_LE(l.max_rate, w_max * (1 + 1e-12));
      EXPECT_LE(l.max_rate_jump, e_max * (1 + 1e-9));
    }
    EXPECT_GT(l2.settle_s, t_retarget);
    EXPECT_GT(l2.rest_s, t_retarget);
    EXPECT_TRUE(p.at_rest());
    EXPECT_LT(angle_between(p.orientation(), b), 1e-9);
    std::printf("retarget at %.2f s: settled at %.2f s\n", t_retarget, l2.settle_s);
  }
}

TEST(PointingTracker, TheTargetsQuaternionSignDoesNotMatter) {
  const Quat q0 = rot(0.3, Vec3(1, 1, 0));
  const Quat t1 = rot(2.0, Vec3(0, 1, -1));
  const Quat t2 = rot(-1.0, Vec3(1, 0, 0.5));
  const Quat t1n(-t1.coeffs()), t2n(-t2.coeffs());
  PointingTracker p(q0, 4 * kDeg, 0.5 * kDeg), m(q0, 4 * kDeg, 0.5 * kDeg);
  p.set_target(0.0, t1);
  m.set_target(0.0, t1n);
  for (int n = 0; n < 6000; ++n) {
    const double t = n * 0.1;
    if (n == 1500) {
      p.set_target(t, t2);
      m.set_target(t, t2n);
    }
    ASSERT_TRUE(bit_equal(p.at(t), m.at(t))) << t;
  }
  EXPECT_TRUE(p.at_rest());
  EXPECT_LT(angle_between(p.orientation(), t2), 1e-9);
}

TEST(PointingTracker, RateAndAccelerationMatchFiniteDifferences) {
  // A three-axis case (retarget while turning: ω and ε not parallel, the Magnus term matters).
  PointingTracker p(rot(0.2, Vec3(1, 0, 0)), 5 * kDeg, 1 * kDeg);
  p.set_target(0.0, rot(1.5, Vec3(0, 0, 1)));
  p.advance_to(6.0);
  p.set_target(6.0, rot(1.2, Vec3(1, 1, 0)));
  const double d = 1e-4;
  double w_err = 0, e_err = 0, w_err_tick = 0, w_max = 0, cross_max = 0;
  for (int n = 121; n < 800; ++n) {
    // Inside substep n (ε constant there) and across its start (ω and q continuous: ω has a kink there, so
    // the central difference of q is off by |Δε| d / 4 ≤ ε_max d / 2).
    for (double f : {0.0, 0.5}) {
      const double t = (n + f) * kH;
      const PointingTracker::State sm = p.at(t - d);
      const PointingTracker::State s = p.at(t);
      const PointingTracker::State sp = p.at(t + d);
      const Vec3 w_fd = rotation_vector(sm.orientation.conjugate() * sp.orientation) / (2 * d);
      double& err = f == 0 ? w_err_tick : w_err;
      err = std::max(err, (w_fd - s.rate_rad_s).norm());
      w_max = std::max(w_max, s.rate_rad_s.norm());
      cross_max = std::max(cross_max, s.rate_rad_s.cross(s.accel_rad_s2).norm());
      if (f == 0.5) {
        e_err = std::max(e_err, ((sp.rate_rad_s - sm.rate_rad_s) / (2 * d) - s.accel_rad_s2).norm());
      }
    }
  }
  std::printf(
      "|w_fd - w| <= %.2e rad/s inside substeps, %.2e at ticks (|w| <= %.2e), |e_fd - e| <= %.2e rad/s^2, "
      "max |w x e| %.2e\n",
      w_err, w_err_tick, w_max, e_err, cross_max);
  EXPECT_GT(cross_max, 1e-5);  // really three-axis
  EXPECT_LT(w_err, 1e-10);
  EXPECT_LT(w_err_tick, 0.5 * 1 * kDeg * d + 1e-10);
  EXPECT_LT(e_err, 1e-10);
}

TEST(PointingTracker, IsDeterministicWhateverTheQueries) {
  // Runs A and B: the same calls, dense queries. Run C: sparse advances beyond the queried time, queries
  // back inside the current substep. Run D: stepped through the rest before the first target tick by tick
  // (A skips it). Run E: a copy taken mid-way.
  const Quat first = rot(1.0, Vec3(1, 2, 3)), second = rot(-0.5, Vec3(0, 1, 0));
  auto make = [&] {
    PointingTracker p(rot(0.1, Vec3(0, 0, 1)), 3 * kDeg, 0.7 * kDeg);
    p.set_target(1000.02, first);
    return p;
  };
  auto time_of = [](int k) { return 1000.0 + k * 0.013; };
  const int k_second = 20000;
  PointingTracker a = make(), b = make(), c = make();
  std::vector<PointingTracker::State> sa;
  for (int k = 0; k <= 40000; ++k) {
    const double t = time_of(k);
    if (k == k_second) {
      a.set_target(t, second);
      b.set_target(t, second);
    }
    sa.push_back(a.at(t));
    ASSERT_TRUE(bit_equal(sa.back(), b.at(t))) << k;
  }
  int compared = 0;
  bool second_set = false;
  for (int k = 0; k <= 40000; k += 7) {
    if (k >= k_second && !second_set) {
      c.set_target(time_of(k_second), second);
      second_set = true;
    }
    c.advance_to(time_of(k) + 0.01);
    if (!c.answers(time_of(k))) continue;  // t + 0.01 is in the next substep
    ASSERT_TRUE(bit_equal(c.at(time_of(k)), sa[static_cast<std::size_t>(k)])) << k;
    ++compared;
  }
  EXPECT_GT(compared, 3000);
  PointingTracker d = make();
  for (int n = 0; n <= 20000; ++n) d.advance_to(n * kH);
  EXPECT_TRUE(bit_equal(d.at(time_of(300)), sa[300]));
  PointingTracker e = make();
  e.advance_to(1010.0);
  PointingTracker f = e;
  EXPECT_TRUE(bit_equal(e.at(time_of(1000)), sa[1000]));
  EXPECT_TRUE(bit_equal(f.at(time_of(1000)), sa[1000]));
}

TEST(PointingTracker, TargetsTakeEffectAtTheNextTick) {
  PointingTracker p(Quat::Identity(), 1.0, 1.0);
  EXPECT_FALSE(p.state().targeted);
  p.set_target(1.01, rot(0.5, Vec3::UnitZ()));  // tick 21 (1.05 s)
  EXPECT_LT(angle_between(p.last_target(), rot(0.5, Vec3::UnitZ())), 1e-15);
  EXPECT_EQ(p.target().coeffs(), Quat::Identity().coeffs());
  const PointingTracker::State s1 = p.at(1.04);
  EXPECT_TRUE(s1.at_rest);
  EXPECT_FALSE(s1.targeted);
  const PointingTracker::State s2 = p.at(1.05);
  EXPECT_FALSE(s2.at_rest);
  EXPECT_TRUE(s2.targeted);
  EXPECT_EQ(s2.rate_rad_s, Vec3::Zero());
  EXPECT_GT(s2.accel_rad_s2.z(), 0);
  // A later command drops a pending one at or after its tick.
  p.set_target(2.0, rot(0.3, Vec3::UnitX()));
  p.set_target(1.5, rot(0.2, Vec3::UnitY()));
  p.advance_to(3.0);
  EXPECT_LT(angle_between(p.target(), rot(0.2, Vec3::UnitY())), 1e-15);
  // Inside a substep: pending until the next tick.
  p.set_target(3.01, rot(0.1, Vec3::UnitX()));
  EXPECT_LT(angle_between(p.target(), rot(0.2, Vec3::UnitY())), 1e-15);
  p.advance_to(3.05);
  EXPECT_LT(angle_between(p.target(), rot(0.1, Vec3::UnitX())), 1e-15);
}

TEST(PointingTracker, RejectsThePastAndBadLimits) {
  PointingTracker p(Quat::Identity(), 1.0, 1.0);
  p.advance_to(10.02);
  EXPECT_NO_THROW(p.at(10.01));  // same substep [10.0, 10.05)
  EXPECT_THROW(p.at(9.99), std::logic_error);
  EXPECT_THROW(p.advance_to(9.9), std::logic_error);
  EXPECT_THROW(p.set_target(9.9, Quat::Identity()), std::logic_error);
  EXPECT_NO_THROW(p.set_target(10.0, Quat::Identity()));  // takes effect for the current substep
  EXPECT_THROW(PointingTracker(Quat::Identity(), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(PointingTracker(Quat::Identity(), 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(PointingTracker(Quat::Identity(), 1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(PointingTracker(Quat::Identity(), INFINITY, 1.0), std::invalid_argument);
}

TEST(PointingTracker, HalfTurnConverges) {
  PointingTracker p(Quat::Identity(), 10 * kDeg, 2 * kDeg);
  p.set_target(0.0, rot(M_PI, Vec3::UnitZ()));
  p.advance_to(200.0);
  EXPECT_TRUE(p.at_rest());
  EXPECT_LT(angle_between(p.orientation(), rot(M_PI, Vec3::UnitZ())), 1e-9);
}

}  // namespace
}  // namespace cs

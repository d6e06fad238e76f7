// Tests of OrbitPropagator: two-body vs Kepler over 10 orbits (one call, 1 s steps), J2 nodal drift, errors.
#include "models/orbit_propagator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "math/kepler.h"
#include "models/gravity_model.h"

namespace cs {
namespace {

struct TwoBodyResult {
  double energy_drift = 0;    // max |E − E0|/|E0| at the checkpoints
  double momentum_drift = 0;  // max |h − h0|/|h0|
  double kepler_error_m = 0;  // |r − r_Kepler| at 10 orbits
  long rhs = 0, steps = 0, calls = 0;
};

// LEO a = 7000 km, e = 0.01, i = 51.7°; 10 orbits; `macro_step_s` 0: one advance_to over the whole span
// (invariants checked every orbit), else advance_to in increments of macro_step_s.
TwoBodyResult run_two_body(const IntegratorSettings& is, double macro_step_s) {
  GravityModel g;
  g.j2_enabled = false;
  const double mu = g.mu_m3_s2;
  const KeplerElements el{7000e3, 0.01, 51.7 * M_PI / 180, 0.3, 0.5, 0.1};
  const StateVector s0 = elements_to_eci(el, mu);
  const double period = 2 * M_PI * std::sqrt(el.a_m * el.a_m * el.a_m / mu);
  const double t_end = 10 * period;
  auto energy = [mu](const StateVector& s) { return s.v_m_s.squaredNorm() / 2 - mu / s.r_m.norm(); };
  const double e0 = energy(s0);
  const Vec3 h0 = s0.r_m.cross(s0.v_m_s);
  OrbitPropagator p(is, 0, s0, [&g](double, const Vec3& r, const Vec3&) { return gravity_accel_eci(g, r); });
  TwoBodyResult res;
  auto check = [&]() {
    const StateVector s = p.state();
    res.energy_drift = std::max(res.energy_drift, std::abs(energy(s) / e0 - 1));
    res.momentum_drift = std::max(res.momentum_drift, (s.r_m.cross(s.v_m_s) - h0).norm() / h0.norm());
  };
  if (macro_step_s <= 0) {
    for (int k = 1; k <= 10; ++k) {
      p.advance_to(k * period);
      ++res.calls;
      check();
    }
  } else {
    const long n = static_cast<long>(std::floor(t_end / macro_step_s));
    for (long k = 1; k <= n; ++k) {
      p.advance_to(k * macro_step_s);
      ++res.calls;
      if (k % 600 == 0) check();
    }
    p.advance_to(t_end);
    ++res.calls;
    check();
  }
  EXPECT_DOUBLE_EQ(p.t_s(), t_end);
  res.kepler_error_m = (p.state().r_m - kepler_propagate(s0, t_end, mu).r_m).norm();
  res.rhs = p.rhs_evaluations();
  res.steps = p.internal_steps();
  return res;
}

void report(const char* what, const TwoBodyResult& r) {
  std::printf(
      "[ measured ] %s: energy drift %.2e, |h| drift %.2e, |r - r_Kepler| = %.3e m, %ld steps, %ld RHS\n",
      what, r.energy_drift, r.momentum_drift, r.kepler_error_m, r.steps, r.rhs);
}

TEST(OrbitPropagator, TwoBodyTenOrbitsOneCall) {
  IntegratorSettings is;  // Verner 6(5)
  is.rtol = 1e-12;
  is.atol_position_m = 1e-9;
  is.atol_velocity_m_s = 1e-12;
  const TwoBodyResult r = run_two_body(is, 0);
  report("verner65 rtol 1e-12, one call per orbit", r);
  EXPECT_LT(r.energy_drift, 1e-10);
  EXPECT_LT(r.momentum_drift, 1e-10);
  EXPECT_LT(r.kepler_error_m, 1e-3);
}

TEST(OrbitPropagator, TwoBodyTenOrbitsOtherTables) {
  for (auto m : {IntegratorSettings::Method::kFehlberg78, IntegratorSettings::Method::kDormandPrince54}) {
    IntegratorSettings is;
    is.method = m;
    is.rtol = 1e-13;
    is.atol_position_m = 1e-9;
    is.atol_velocity_m_s = 1e-12;
    const TwoBodyResult r = run_two_body(is, 0);
    report((std::string(to_string(m)) + " rtol 1e-13").c_str(), r);
    EXPECT_LT(r.energy_drift, 1e-10);
    EXPECT_LT(r.momentum_drift, 1e-10);
    EXPECT_LT(r.kepler_error_m, 1e-3);
  }
}

TEST(OrbitPropagator, TwoBodyTenOrbitsInOneSecondMacroSteps) {
  const IntegratorSettings is;  // defaults: Verner 6(5), rtol 1e-11
  const auto t0 = std::chrono::steady_clock::now();
  const TwoBodyResult r = run_two_body(is, 1.0);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  report("verner65 defaults, advance_to every 1 s", r);
  const double calls = static_cast<double>(r.calls);
  std::printf("[ measured ] macro-step cost: %.2f us per advance_to, %.2f RHS per call\n", us / calls,
              r.rhs / calls);
  EXPECT_LT(r.energy_drift, 1e-10);
  EXPECT_LT(r.momentum_drift, 1e-10);
  EXPECT_LT(r.kepler_error_m, 1e-3);
  // A restart costs no step-size estimation: one internal step and (stages + 1) RHS evaluations per 1 s call
  // (Verner 6(5) has 8 stages; the +1 is f(t_k, y_k) recomputed after ARKStepReset). Only the first call
  // estimates an initial step (measured: 4 steps, 35 RHS).
  EXPECT_LE(r.steps, calls + 5);
  EXPECT_LE(r.rhs, 9 * calls + 40);
}

TEST(OrbitPropagator, J2NodalDrift) {
  GravityModel g;  // J2 on
  const double mu = g.mu_m3_s2;
  const KeplerElements el{7000e3, 0.01, 51.7 * M_PI / 180, 0.3, 0.5, 0.1};
  IntegratorSettings is;
  OrbitPropagator p(is, 0, elements_to_eci(el, mu),
                    [&g](double, const Vec3& r, const Vec3&) { return gravity_accel_eci(g, r); });
  // Sample the osculating elements every 10 s for one day; least-squares line through the (unwrapped) RAAN.
  // The short-period J2 terms (period ≈ T/2, amplitude ~1e-4 rad) average out of the slope; the formula is
  // evaluated with the day-averaged a, e, i.
  const int n = 8640;
  std::vector<double> t(n + 1), raan(n + 1);
  double a_sum = 0, e_sum = 0, i_sum = 0;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) p.advance_to(10.0 * k);
    const KeplerElements o = eci_to_elements(p.state(), mu);
    t[k] = 10.0 * k;
    raan[k] = o.raan_rad;
    if (k > 0) raan[k] = raan[k - 1] + std::remainder(raan[k] - raan[k - 1], 2 * M_PI);
    a_sum += o.a_m, e_sum += o.e, i_sum += o.i_rad;
  }
  double tm = 0, rm = 0;
  for (int k = 0; k <= n; ++k) tm += t[k], rm += raan[k];
  tm /= n + 1, rm /= n + 1;
  double num = 0, den = 0;
  for (int k = 0; k <= n; ++k) num += (t[k] - tm) * (raan[k] - rm), den += (t[k] - tm) * (t[k] - tm);
  const double slope = num / den;
  const double ref = j2_nodal_drift_rad_s(g, a_sum / (n + 1), e_sum / (n + 1), i_sum / (n + 1));
  const double ref_initial = j2_nodal_drift_rad_s(g, el.a_m, el.e, el.i_rad);
  std::printf(
      "[ measured ] J2 nodal drift: fitted %.6f deg/day, formula %.6f deg/day (averaged elements; %.6f with "
      "the initial osculating ones), relative difference %.3f %%\n",
      slope * 86400 * 180 / M_PI, ref * 86400 * 180 / M_PI, ref_initial * 86400 * 180 / M_PI,
      100 * (slope / ref - 1));
  EXPECT_NEAR(slope / ref, 1.0, 0.01);
}

TEST(OrbitPropagator, DeterministicAndPiecewiseInputs) {
  GravityModel g;
  const StateVector s0 = elements_to_eci({6711e3, 0.001, 0.9, 0.3, 0.5, 0.1}, g.mu_m3_s2);
  auto run = [&]() {
    double drag = 0;  // a piecewise-constant input changed between calls
    OrbitPropagator p(IntegratorSettings{}, 0, s0, [&](double, const Vec3& r, const Vec3& v) {
      return Vec3(gravity_accel_eci(g, r) - drag * v.normalized());
    });
    for (int k = 1; k <= 3000; ++k) {
      drag = 1e-6 * (1 + std::sin(0.01 * k));
      p.advance_to(k);
    }
    return p.state();
  };
  const StateVector a = run(), b = run();
  EXPECT_EQ(a.r_m, b.r_m);  // bit for bit
  EXPECT_EQ(a.v_m_s, b.v_m_s);
}

TEST(OrbitPropagator, ResetAndErrors) {
  GravityModel g;
  const StateVector s0 = elements_to_eci({6711e3, 0.001, 0.9, 0.3, 0.5, 0.1}, g.mu_m3_s2);
  OrbitPropagator p(IntegratorSettings{}, 100, s0,
                    [&g](double, const Vec3& r, const Vec3&) { return gravity_accel_eci(g, r); });
  EXPECT_EQ(p.t_s(), 100);
  p.advance_to(100);  // no-op
  EXPECT_EQ(p.state().r_m, s0.r_m);
  EXPECT_THROW(p.advance_to(50), std::invalid_argument);
  p.advance_to(160);
  p.reset(0, s0);
  EXPECT_EQ(p.t_s(), 0);
  EXPECT_EQ(p.state().r_m, s0.r_m);
  p.advance_to(60);
  OrbitPropagator q(IntegratorSettings{}, 0, s0,
                    [&g](double, const Vec3& r, const Vec3&) { return gravity_accel_eci(g, r); });
  q.advance_to(60);
  EXPECT_LT((p.state().r_m - q.state().r_m).norm(), 1e-6);
  // An exception thrown by the acceleration function reaches the caller; the state stays at the last good
  // one.
  int calls = 0;
  OrbitPropagator bad(IntegratorSettings{}, 0, s0, [&](double t, const Vec3& r, const Vec3&) -> Vec3 {
    if (++calls > 50 && t > 5) throw std::domain_error("boom");
    return gravity_accel_eci(g, r);
  });
  bad.advance_to(1);
  const StateVector good = bad.state();
  EXPECT_THROW(bad.advance_to(1000), std::domain_error);
  EXPECT_EQ(bad.t_s(), 1);
  EXPECT_EQ(bad.state().r_m, good.r_m);
  // A non-finite acceleration is an error.
  OrbitPropagator nan(IntegratorSettings{}, 0, s0,
                      [](double, const Vec3&, const Vec3&) { return Vec3(NAN, 0, 0); });
  EXPECT_THROW(nan.advance_to(1), std::runtime_error);
  EXPECT_STREQ(to_string(IntegratorSettings::Method::kVerner65), "verner-6-5");
}

}  // namespace
}  // namespace cs

// Tests of windowed environment sampling (models/windowed_sampling.h): the prediction against the closed-form
// circular orbit (two-body) and against the adaptive integrator the satellites use (J2); the window's samples
// are the environment's samples at the predicted states, the first one at the given state itself.
#include "models/windowed_sampling.h"

#include <cmath>

#include <gtest/gtest.h>

#include "math/time_scales.h"
#include "models/orbit_propagator.h"

namespace cs {
namespace {

constexpr double kRadius = 6378e3 + 500e3;

GravityModel two_body() {
  GravityModel g;
  g.j2_enabled = false;
  return g;
}

StateVector circular(const GravityModel& g, double inclination_rad) {
  const double v = std::sqrt(g.mu_m3_s2 / kRadius);
  return {Vec3(kRadius, 0, 0), Vec3(0, v * std::cos(inclination_rad), v * std::sin(inclination_rad))};
}

TEST(PredictStates, FollowsTheCircularOrbitOfTwoBodies) {
  const GravityModel g = two_body();
  const StateVector s0 = circular(g, 0.9);
  const double n = std::sqrt(g.mu_m3_s2 / (kRadius * kRadius * kRadius));
  const auto path = predict_states(g, s0, 1.0, 101);
  ASSERT_EQ(path.size(), 101u);
  EXPECT_EQ(path[0].r_m, s0.r_m);
  EXPECT_EQ(path[0].v_m_s, s0.v_m_s);
  const Vec3 u = s0.v_m_s.normalized();
  for (std::size_t j = 0; j < path.size(); ++j) {
    const double a = n * static_cast<double>(j);
    const Vec3 exact = kRadius * (std::cos(a) * Vec3::UnitX() + std::sin(a) * u);
    EXPECT_LT((path[j].r_m - exact).norm(), 1e-6) << "step " << j;
  }
}

TEST(PredictStates, AgreesWithTheAdaptiveIntegratorUnderJ2) {
  const GravityModel g;  // central + J2
  const StateVector s0 = circular(g, 0.92);
  IntegratorSettings tight;
  tight.rtol = 1e-13;
  tight.atol_position_m = 1e-9;
  tight.atol_velocity_m_s = 1e-12;
  OrbitPropagator reference(tight, 0, s0,
                            [&](double, const Vec3& r, const Vec3&) { return gravity_accel_eci(g, r); });
  for (double step : {1.0, 10.0}) {
    reference.reset(0, s0);
    const auto path = predict_states(g, s0, step, 101);
    for (std::size_t j = 1; j < path.size(); ++j) {
      reference.advance_to(static_cast<double>(j) * step);
      // 100 steps of 1 s: below a micrometre; 1000 s in 10-s steps of ten 1-s sub-steps: the same
      EXPECT_LT((path[j].r_m - reference.state().r_m).norm(), 1e-6) << "dt " << step << " step " << j;
    }
  }
}

TEST(SampleWindow, SamplesTheEnvironmentAlongThePrediction) {
  EnvironmentConfig c;
  c.epoch_jd_utc = julian_date(2012, 1, 1, 0, 0, 0);
  c.earth.angle_at_epoch_rad = gmst_rad(c.epoch_jd_utc);
  EnvironmentModels env(c);
  EnvironmentModels same(c);
  const StateVector s0 = circular(c.gravity, 0.9);
  const double t0 = 3600;
  const auto w = sample_window(env, s0, t0, 2.0, 5);
  const auto path = predict_states(c.gravity, s0, 2.0, 5);
  ASSERT_EQ(w.size(), 5u);
  for (std::size_t j = 0; j < w.size(); ++j) {
    const EnvironmentSampleData e = same.sample(path[j], t0 + 2.0 * static_cast<double>(j));
    EXPECT_EQ(w[j].density_kg_m3, e.density_kg_m3);
    EXPECT_EQ(w[j].altitude_m, e.altitude_m);
    EXPECT_EQ(w[j].b_eci_T, e.b_eci_T);
    EXPECT_EQ(w[j].sun_dir_eci, e.sun_dir_eci);
  }
  // a window of one is the sample of the state itself
  EXPECT_EQ(sample_window(env, s0, t0, 1.0, 1)[0].b_eci_T, same.sample(s0, t0).b_eci_T);
}

TEST(Windows, StartAtMultiplesAndEndWithTheRun) {
  EXPECT_TRUE(starts_window(0, 10));
  EXPECT_FALSE(starts_window(9, 10));
  EXPECT_TRUE(starts_window(20, 10));
  EXPECT_TRUE(starts_window(7, 1));
  EXPECT_EQ(window_length(0, 10, 95), 10u);
  EXPECT_EQ(window_length(90, 10, 95), 5u);
  EXPECT_EQ(window_length(95, 10, 95), 0u);
  EXPECT_EQ(window_length(3, 1, 95), 1u);
}

}  // namespace
}  // namespace cs

// Tests of SatelliteOrbitModel: bit-identical reruns, held vs continuous density, attitude in LVLH, moves.
#include "models/satellite_orbit_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "math/frames.h"
#include "math/kepler.h"
#include "math/time_scales.h"

namespace cs {
namespace {

SpacecraftConfig tablet_sat() {
  SpacecraftConfig sc;
  sc.id = "sat1";
  sc.mass_kg = 26;
  sc.aero.body_area_m2 = 0.1;
  sc.aero.plates = {{Vec3(std::sin(0.6), std::cos(0.6), 0), 0.6}};
  sc.q_body_to_lvlh = Quat(Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.1).normalized()));
  return sc;
}

EnvironmentConfig environment() {
  EnvironmentConfig c;
  c.epoch_jd_utc = julian_date(2012, 1, 1, 0, 0, 0);
  c.earth.angle_at_epoch_rad = gmst_rad(c.epoch_jd_utc);
  return c;
}

StateVector initial(const EnvironmentConfig& env) {
  return elements_to_eci({6371e3 + 340e3, 0.001, 51.7 * M_PI / 180, 0.3, 0.5, 0.1}, env.gravity.mu_m3_s2);
}

// Lock-step run: sample at t_k, advance to t_k + 1 s; returns the bytes of every state.
std::vector<double> lockstep_run(int steps, bool corotating) {
  EnvironmentConfig env = environment();
  env.atmosphere.corotating = corotating;
  EnvironmentModels models(env);
  SatelliteOrbitModel m(tablet_sat(), env, IntegratorSettings{}, 0, initial(env));
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    m.advance(models.sample(m.state(), m.t_s()), k + 1.0);
    const StateVector s = m.state();
    const Quat q = m.q_body_to_eci();
    const Vec3 w = m.omega_body_rad_s();
    for (double x : {s.r_m.x(), s.r_m.y(), s.r_m.z(), s.v_m_s.x(), s.v_m_s.y(), s.v_m_s.z(), q.w(), q.x(),
                     q.y(), q.z(), w.x(), w.y(), w.z()}) {
      out.push_back(x);
    }
  }
  return out;
}

TEST(SatelliteOrbitModel, DeterministicReruns) {
  const std::vector<double> a = lockstep_run(2000, true), b = lockstep_run(2000, true);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(SatelliteOrbitModel, HeldSampleTracksContinuousDensity) {
  // e = 0.01 at a = 6711 km: geodetic altitude ≈ 255…420 km, crossing the 300, 350 and 400 km bands. Over one
  // orbit in 1 s steps the held sample with ρ(h) = ρ_k exp(−(h − h_k)/H_k) follows the reference with the
  // density evaluated continuously (exact inside a band; the error comes from steps that straddle a band
  // base), and is far better than holding ρ_k constant over the step.
  EnvironmentConfig env = environment();
  EnvironmentModels models(env);
  const StateVector s0 =
      elements_to_eci({6711e3, 0.01, 51.7 * M_PI / 180, 0.3, 0.5, 0.1}, env.gravity.mu_m3_s2);
  SatelliteOrbitModel held(tablet_sat(), env, IntegratorSettings{}, 0, s0);
  SatelliteOrbitModel flat(tablet_sat(), env, IntegratorSettings{}, 0, s0);
  SatelliteOrbitModel cont(tablet_sat(), env, IntegratorSettings{}, 0, s0);
  SpacecraftConfig bare = tablet_sat();
  bare.aero = AeroProperties{};
  SatelliteOrbitModel grav_only(bare, env, IntegratorSettings{}, 0, s0);
  const int n = 5470;
  for (int k = 0; k < n; ++k) {
    held.advance(models.sample(held.state(), held.t_s()), k + 1.0);
    EnvironmentSampleData d = models.sample(flat.state(), flat.t_s());
    d.density_scale_height_m = 0;  // ρ_k held constant over the step
    flat.advance(d, k + 1.0);
    cont.advance_continuous(models, k + 1.0);
    grav_only.advance(models.sample(grav_only.state(), grav_only.t_s()), k + 1.0);
  }
  const double coupling = (held.state().r_m - cont.state().r_m).norm();
  const double coupling_flat = (flat.state().r_m - cont.state().r_m).norm();
  const double drag_effect = (cont.state().r_m - grav_only.state().r_m).norm();
  std::printf(
      "[ measured ] one orbit (e = 0.01), 1 s steps: drag displacement %.3e m; held sample vs continuous "
      "density %.3e m (%.3e m with rho_k held constant)\n",
      drag_effect, coupling, coupling_flat);
  EXPECT_GT(drag_effect, 1.0);              // the drag is really there
  EXPECT_LT(coupling, 1e-5 * drag_effect);  // and the coupling error is far below it
  EXPECT_LT(coupling, 0.1 * coupling_flat);
}

TEST(SatelliteOrbitModel, AccelerationParts) {
  EnvironmentConfig env = environment();
  const SpacecraftConfig sc = tablet_sat();
  SatelliteOrbitModel m(sc, env, IntegratorSettings{}, 0, initial(env));
  const StateVector s = initial(env);
  const double rho = 1e-11;
  const Mat3 b2e = eci_to_lvlh(s.r_m, s.v_m_s).transpose() * sc.q_body_to_lvlh.toRotationMatrix();
  const Vec3 expected =
      gravity_accel_eci(env.gravity, s.r_m) + aero_accel_eci(sc.aero, 26, rho, s.v_m_s, b2e);
  EXPECT_LT((m.acceleration(s.r_m, s.v_m_s, rho) - expected).norm(), 1e-15 * expected.norm());
  EXPECT_EQ(m.acceleration(s.r_m, s.v_m_s, 0), gravity_accel_eci(env.gravity, s.r_m));
  // Co-rotating atmosphere: the flow is v − ω_E × r.
  env.atmosphere.corotating = true;
  SatelliteOrbitModel c(sc, env, IntegratorSettings{}, 0, s);
  const Vec3 v_rel = s.v_m_s - Vec3(0, 0, 7.2921159e-5).cross(s.r_m);
  const Vec3 expected_c =
      gravity_accel_eci(env.gravity, s.r_m) + aero_accel_eci(sc.aero, 26, rho, v_rel, b2e);
  EXPECT_LT((c.acceleration(s.r_m, s.v_m_s, rho) - expected_c).norm(), 1e-15 * expected_c.norm());
}

TEST(SatelliteOrbitModel, AttitudeHeldInLvlh) {
  EnvironmentConfig env = environment();
  SpacecraftConfig sc = tablet_sat();
  sc.q_body_to_lvlh = Quat::Identity();
  const StateVector s0 = elements_to_eci({6711e3, 0, 0.9, 0.3, 0, 0.1}, env.gravity.mu_m3_s2);  // circular
  SatelliteOrbitModel m(sc, env, IntegratorSettings{}, 0, s0);
  const Mat3 g = eci_to_lvlh(s0.r_m, s0.v_m_s);
  EXPECT_LT((m.q_body_to_eci().toRotationMatrix() - g.transpose()).norm(), 1e-14);
  // Body z (= LVLH z) is radial; the rate in body axes is (0, n, 0) on a circular orbit.
  EXPECT_LT((m.q_body_to_eci() * Vec3::UnitZ() - s0.r_m.normalized()).norm(), 1e-14);
  const double n = std::sqrt(env.gravity.mu_m3_s2 / std::pow(6711e3, 3));
  EXPECT_LT((m.omega_body_rad_s() - Vec3(0, n, 0)).norm(), 1e-12 * n);
  // A rotated body: q_body_to_eci = q_lvlh_to_eci · q_body_to_lvlh.
  SpacecraftConfig sc2 = tablet_sat();
  SatelliteOrbitModel m2(sc2, env, IntegratorSettings{}, 0, s0);
  const Mat3 expected = g.transpose() * sc2.q_body_to_lvlh.toRotationMatrix();
  EXPECT_LT((m2.q_body_to_eci().toRotationMatrix() - expected).norm(), 1e-14);
  EXPECT_LT(
      (m2.omega_body_rad_s() - expected.transpose() * lvlh_angular_velocity_eci(s0.r_m, s0.v_m_s)).norm(),
      1e-18);
}

TEST(SatelliteOrbitModel, SafeWhenMoved) {
  EnvironmentConfig env = environment();
  EnvironmentModels models(env);
  std::vector<SatelliteOrbitModel> v;
  v.emplace_back(tablet_sat(), env, IntegratorSettings{}, 0, initial(env));
  for (int k = 0; k < 8; ++k)
    v.emplace_back(tablet_sat(), env, IntegratorSettings{}, 0, initial(env));  // realloc
  SatelliteOrbitModel alone(tablet_sat(), env, IntegratorSettings{}, 0, initial(env));
  for (int k = 0; k < 100; ++k) {
    EnvironmentSampleData d = models.sample(alone.state(), alone.t_s());
    alone.advance(d, k + 1.0);
    for (auto& m : v) m.advance(models.sample(m.state(), m.t_s()), k + 1.0);
  }
  for (auto& m : v) EXPECT_EQ(m.state().r_m, alone.state().r_m);
}

}  // namespace
}  // namespace cs

// The attitude-hardware, ADCS and failure keys of issue 5 (docs/scenario-reference.md "Attitude hardware and
// ADCS", "failures"): a full satellite loads with every value carried, defaults are those documented, each
// kind of error names the file, line, column and key, and every shipped scenario still loads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "scenario/scenario_loader.h"

namespace cs {
namespace {

const std::string kSource = CS_SOURCE_DIR;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Lines 1-5; the satellites list starts on line 6.
const std::string kHead =
    "name: t\n"
    "epoch: 2012-01-01T00:00:00Z\n"
    "step_s: 1\n"
    "duration_s: 100\n"
    "satellites:\n";

// Lines 6-9: id, mass, orbit; the satellite's own keys continue at column 5 on line 10.
const std::string kSat =
    "  - id: a\n"
    "    mass_kg: 250\n"
    "    orbit:\n"
    "      elements: {altitude_m: 600e3, i_deg: 97.8}\n";

// Line 10 (with kSat before it): a wheel cluster that later keys can rely on.
const std::string kInertiaWheels =
    "    inertia_kg_m2: [38, 47, 51]\n"
    "    wheels: {layout: ge-pyramid}\n";

struct Caught {
  bool thrown = false;
  std::string file, key, what;
  int line = -1, column = -1;
};

Caught load_error(const std::string& yaml) {
  Caught c;
  try {
    load_scenario_text(yaml, "adcs.yaml");
  } catch (const ScenarioError& e) {
    c = Caught{true, e.file(), e.key(), e.what(), e.line(), e.column()};
  }
  return c;
}

#define EXPECT_SCENARIO_ERROR(c, line_, column_, key_)        \
  do {                                                        \
    ASSERT_TRUE((c).thrown) << "no ScenarioError was thrown"; \
    EXPECT_EQ((c).file, "adcs.yaml") << (c).what;             \
    EXPECT_EQ((c).line, line_) << (c).what;                   \
    EXPECT_EQ((c).column, column_) << (c).what;               \
    EXPECT_EQ((c).key, key_) << (c).what;                     \
  } while (0)

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(AdcsKeys, FullSatelliteCarriesEveryValue) {
  const Scenario sc = load_scenario_text(
      kHead + kSat +
          "    inertia_kg_m2: [[40, 1, 0], [1, 50, 0.5], [0, 0.5, 60]]\n"
          "    wheels:\n"
          "      layout: ge-pyramid\n"
          "      gamma_deg: 60\n"
          "      rotor_inertia_kg_m2: 0.02\n"
          "      max_torque_Nm: 0.2\n"
          "      max_momentum_Nms: [10, 10, 9, 8]\n"
          "      dry_friction_Nm: 2e-4\n"
          "      viscous_friction_Nms: 1e-6\n"
          "      initial_speed_rad_s: [1, -2, 3, -4]\n"
          "    magnetorquers: {max_dipole_Am2: 150}\n"
          "    sensors:\n"
          "      star_tracker: {period_s: 0.5, noise_rad: 1e-5, bias_rad: [1e-6, 2e-6, 3e-6]}\n"
          "      gyro: {noise_rad_s: 1e-6, bias_rad_s: 1e-7}\n"
          "      wheel_speed: {period_s: 0.2, noise_rad_s: 0.01}\n"
          "      magnetometer: {noise_T: 1e-7}\n"
          "    adcs:\n"
          "      period_s: 1\n"
          "      magnetic_period_s: 3\n"
          "      distribution: {rho: 0.4, phi_rho_1_s: 0.02, mu_rho_1_s: 0.3}\n"
          "      attitude_law:\n"
          "        b: [0.1, 0.2, 0.3]\n"
          "        c: -5\n"
          "        k_1_s2: [0.01, 0.02, 0.03]\n"
          "        p: [6, 7, 8]\n"
          "        filter_time_constant_s: 0.5\n"
          "        rate_damping_1_s: [0.1, 0.1, 0.2]\n"
          "      friction_observer: {g1: 0.5, g2_1_s: -0.3}\n"
          "      unloading: {dump_impulse_Nms: 0.01}\n"
          "      guidance:\n"
          "        mode: scan\n"
          "        max_rate_deg_s: 1.0\n"
          "        max_accel_deg_s2: 0.05\n"
          "        segments:\n"
          "          - {start_s: 10, duration_s: 20, euler_lvlh_deg: [-10, 5, 0], "
          "rate_deg_s: [0, 0.05, 0]}\n"
          "          - {start_s: 40, duration_s: 30, euler_lvlh_deg: [10, 5, 1]}\n"
          "      failure_detection: observer\n"
          "failures:\n"
          "  - {at_s: 5, satellite: a, wheel: 1, mode: off}\n"
          "  - {at_s: 6, satellite: a, wheel: 2, mode: stuck}\n"
          "  - {at_s: 7, satellite: a, wheel: 3, mode: friction, magnitude_Nm: 1e-3}\n"
          "  - {at_s: 8, satellite: a, wheel: 4, mode: torque-limit, magnitude_Nm: 0.1}\n"
          "  - {at_s: 9.5, satellite: a, wheel: 1, mode: recover}\n",
      "full.yaml");
  const SatelliteSpec& s = sc.satellites.at(0);
  ASSERT_TRUE(s.inertia_kg_m2);
  EXPECT_EQ((*s.inertia_kg_m2)(0, 1), 1);
  EXPECT_EQ((*s.inertia_kg_m2)(2, 1), 0.5);
  EXPECT_EQ((*s.inertia_kg_m2)(2, 2), 60);

  ASSERT_TRUE(s.wheels);
  const WheelsSpec& w = *s.wheels;
  EXPECT_EQ(w.layout, WheelLayout::kGePyramid);
  EXPECT_DOUBLE_EQ(w.gamma_rad, 60 * kDeg);
  ASSERT_EQ(w.size(), 4);
  // a1 = (s, s, Cγ) with s = Sγ/√2 (WheelCluster::ge_pyramid).
  const double sg = std::sin(60 * kDeg) / std::sqrt(2.0);
  EXPECT_NEAR(w.wheels[0].axis_body.x(), sg, 1e-15);
  EXPECT_NEAR(w.wheels[0].axis_body.y(), sg, 1e-15);
  EXPECT_NEAR(w.wheels[0].axis_body.z(), 0.5, 1e-15);
  EXPECT_EQ(w.wheels[3].rotor_inertia_kgm2, 0.02);
  EXPECT_EQ(w.wheels[3].max_torque_Nm, 0.2);
  EXPECT_EQ(w.wheels[2].max_momentum_Nms, 9);
  EXPECT_EQ(w.wheels[3].max_momentum_Nms, 8);
  EXPECT_EQ(w.wheels[1].dry_friction_Nm, 2e-4);
  EXPECT_EQ(w.wheels[1].viscous_friction_Nms, 1e-6);
  EXPECT_EQ(w.initial_speed_rad_s, (std::vector<double>{1, -2, 3, -4}));

  ASSERT_TRUE(s.magnetorquers);
  EXPECT_EQ(s.magnetorquers->max_dipole_Am2, 150);

  EXPECT_EQ(s.sensors.star_tracker_period_s, 0.5);
  EXPECT_EQ(s.sensors.star_tracker_noise_rad, 1e-5);
  EXPECT_EQ(s.sensors.star_tracker_bias_rad, Vec3(1e-6, 2e-6, 3e-6));
  EXPECT_EQ(s.sensors.gyro_noise_rad_s, 1e-6);
  EXPECT_EQ(s.sensors.gyro_bias_rad_s, Vec3::Constant(1e-7));
  EXPECT_EQ(s.sensors.wheel_speed_period_s, 0.2);
  EXPECT_EQ(s.sensors.wheel_speed_noise_rad_s, 0.01);
  EXPECT_EQ(s.sensors.magnetometer_noise_T, 1e-7);

  ASSERT_TRUE(s.adcs);
  const AdcsSpec& a = *s.adcs;
  EXPECT_EQ(a.period_s, 1);
  EXPECT_EQ(a.magnetic_period_s, 3);
  EXPECT_EQ(a.distribution.rho, 0.4);
  EXPECT_EQ(a.distribution.phi_rho_1_s, 0.02);
  EXPECT_EQ(a.distribution.mu_rho_1_s, 0.3);
  EXPECT_EQ(a.attitude_law.b, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(a.attitude_law.c, Vec3::Constant(-5));
  EXPECT_EQ(a.attitude_law.k_1_s2, Vec3(0.01, 0.02, 0.03));
  EXPECT_EQ(a.attitude_law.p, Vec3(6, 7, 8));
  EXPECT_EQ(a.attitude_law.filter_time_constant_s, 0.5);
  EXPECT_EQ(a.attitude_law.rate_damping_1_s, Vec3(0.1, 0.1, 0.2));
  EXPECT_EQ(a.friction_observer.g1, 0.5);
  EXPECT_EQ(a.friction_observer.g2_1_s, -0.3);
  EXPECT_EQ(a.friction_observer.time_constant_s, 0);
  EXPECT_EQ(a.dump_impulse_Nms, 0.01);
  EXPECT_EQ(a.guidance.mode, GuidanceMode::kScan);
  EXPECT_DOUBLE_EQ(a.guidance.max_rate_rad_s, 1.0 * kDeg);
  EXPECT_DOUBLE_EQ(a.guidance.max_accel_rad_s2, 0.05 * kDeg);
  ASSERT_EQ(a.guidance.segments.size(), 2u);
  EXPECT_EQ(a.guidance.segments[0].start_s, 10);
  EXPECT_EQ(a.guidance.segments[0].duration_s, 20);
  EXPECT_DOUBLE_EQ(a.guidance.segments[0].euler_lvlh_rad.x(), -10 * kDeg);
  EXPECT_DOUBLE_EQ(a.guidance.segments[0].rate_rad_s.y(), 0.05 * kDeg);
  EXPECT_EQ(a.guidance.segments[1].rate_rad_s, Vec3::Zero());
  EXPECT_DOUBLE_EQ(a.guidance.segments[1].euler_lvlh_rad.z(), 1 * kDeg);
  EXPECT_EQ(a.failure_detection, FailureDetection::kObserver);

  ASSERT_EQ(sc.failures.size(), 5u);
  EXPECT_EQ(sc.failures[0].at_s, 5);
  EXPECT_EQ(sc.failures[0].satellite, "a");
  EXPECT_EQ(sc.failures[0].wheel, 1);
  EXPECT_EQ(sc.failures[0].mode, WheelFailureMode::kOff);
  EXPECT_EQ(sc.failures[1].mode, WheelFailureMode::kStuck);
  EXPECT_EQ(sc.failures[2].mode, WheelFailureMode::kFrictionIncrease);
  EXPECT_EQ(sc.failures[2].magnitude_Nm, 1e-3);
  EXPECT_EQ(sc.failures[3].mode, WheelFailureMode::kTorqueLimitReduction);
  EXPECT_EQ(sc.failures[3].wheel, 4);
  EXPECT_EQ(sc.failures[3].magnitude_Nm, 0.1);
  EXPECT_EQ(sc.failures[4].mode, WheelFailureMode::kRecover);
  EXPECT_EQ(sc.failures[4].at_s, 9.5);
}

TEST(AdcsKeys, DefaultsAreTheDocumentedOnes) {
  const Scenario sc = load_scenario_text(kHead + kSat + kInertiaWheels + "    adcs: {}\n", "d.yaml");
  const SatelliteSpec& s = sc.satellites.at(0);
  EXPECT_EQ(*s.inertia_kg_m2, Vec3(38, 47, 51).asDiagonal().toDenseMatrix());
  const WheelsSpec& w = *s.wheels;
  EXPECT_DOUBLE_EQ(w.gamma_rad, 72 * kDeg);
  ASSERT_EQ(w.size(), 4);
  for (const WheelProperties& p : w.wheels) {
    EXPECT_NEAR(p.axis_body.norm(), 1, 1e-15);
    EXPECT_EQ(p.rotor_inertia_kgm2, 0.01);
    EXPECT_EQ(p.max_torque_Nm, 0.2);
    EXPECT_EQ(p.max_momentum_Nms, 10);
    EXPECT_EQ(p.dry_friction_Nm, 2e-4);
    EXPECT_EQ(p.viscous_friction_Nms, 0);
  }
  EXPECT_EQ(w.initial_speed_rad_s, std::vector<double>(4, 0.0));
  EXPECT_FALSE(s.magnetorquers);
  EXPECT_EQ(s.sensors.star_tracker_period_s, 0.25);
  EXPECT_EQ(s.sensors.wheel_speed_period_s, 0.1);
  EXPECT_EQ(s.sensors.star_tracker_noise_rad, 0);
  const AdcsSpec& a = *s.adcs;
  EXPECT_EQ(a.period_s, 2);
  EXPECT_EQ(a.magnetic_period_s, 2);
  EXPECT_EQ(a.distribution.rho, 0.5);
  EXPECT_EQ(a.attitude_law.c, Vec3::Constant(-7));
  EXPECT_EQ(a.attitude_law.p, Vec3::Constant(8));
  EXPECT_EQ(a.attitude_law.k_1_s2, Vec3::Constant(0.01));
  // Critically damped at τ = 2 s, T_q = 0.1 s (control/friction_observer.h).
  const double lambda = std::exp(-0.1 / 2);
  EXPECT_EQ(a.friction_observer.time_constant_s, 2);
  EXPECT_DOUBLE_EQ(a.friction_observer.g1, 2 * (1 - lambda));
  EXPECT_DOUBLE_EQ(a.friction_observer.g2_1_s, -(1 - lambda) * (1 - lambda) / 0.1);
  EXPECT_EQ(a.dump_impulse_Nms, 0);  // no magnetorquers: no unloading
  EXPECT_EQ(a.guidance.mode, GuidanceMode::kNadir);
  EXPECT_DOUBLE_EQ(a.guidance.max_rate_rad_s, 1.2 * kDeg);
  EXPECT_DOUBLE_EQ(a.guidance.max_accel_rad_s2, 0.1 * kDeg);
  EXPECT_EQ(a.failure_detection, FailureDetection::kCommandOnly);
  EXPECT_TRUE(sc.failures.empty());
  // With magnetorquers the documented unloading default applies; a satellite without any key has none.
  const Scenario m =
      load_scenario_text(kHead + kSat + kInertiaWheels + "    magnetorquers: {}\n    adcs: {}\n", "m.yaml");
  EXPECT_EQ(m.satellites[0].adcs->dump_impulse_Nms, 0.005);
  EXPECT_EQ(m.satellites[0].magnetorquers->max_dipole_Am2, 200);
  const Scenario plain = load_scenario_text(kHead + kSat, "p.yaml");
  EXPECT_FALSE(plain.satellites[0].inertia_kg_m2 || plain.satellites[0].wheels || plain.satellites[0].adcs);
}

TEST(AdcsKeys, LayoutsNasaAndCustom) {
  const Scenario n = load_scenario_text(kHead + kSat +
                                            "    inertia_kg_m2: [38, 47, 51]\n"
                                            "    wheels: {layout: nasa-3-plus-1, initial_speed_rad_s: 5}\n",
                                        "n.yaml");
  ASSERT_EQ(n.satellites[0].wheels->size(), 4);
  EXPECT_NEAR((n.satellites[0].wheels->wheels[3].axis_body - Vec3(1, 1, 1) / std::sqrt(3.0)).norm(), 0,
              1e-15);
  EXPECT_EQ(n.satellites[0].wheels->initial_speed_rad_s, std::vector<double>(4, 5.0));
  const Scenario c = load_scenario_text(kHead + kSat +
                                            "    inertia_kg_m2: [38, 47, 51]\n"
                                            "    wheels: {layout: custom, axes_body: [[2, 0, 0], [0, 3, 0], "
                                            "[0, 0, 1], [1, 1, 0], [0, 1, 1]]}\n",
                                        "c.yaml");
  ASSERT_EQ(c.satellites[0].wheels->size(), 5);
  EXPECT_EQ(c.satellites[0].wheels->wheels[0].axis_body, Vec3::UnitX());  // normalised
  EXPECT_EQ(c.satellites[0].wheels->wheels[1].axis_body, Vec3::UnitY());
  EXPECT_NEAR(c.satellites[0].wheels->wheels[4].axis_body.norm(), 1, 1e-15);
}

// ---- errors: line, column and key of each kind
// ----------------------------------------------------------------

TEST(AdcsKeys, UnknownKeySuggestsTheNewKeys) {
  const Caught c = load_error(kHead + kSat + "    wheel: {}\n");
  EXPECT_SCENARIO_ERROR(c, 10, 5, "satellites[0].wheel");
  EXPECT_EQ(
      c.what,
      "adcs.yaml:10:5: key 'satellites[0].wheel': unknown key, did you mean 'wheels'? (allowed here: id, "
      "mass_kg, aero, attitude, orbit, inertia_kg_m2, wheels, magnetorquers, sensors, adcs, flexible_modes)");
  const Caught f = load_error(kHead + kSat + "failure: []\n");
  EXPECT_SCENARIO_ERROR(f, 10, 1, "failure");
  EXPECT_CONTAINS(f.what, "did you mean 'failures'?");
  const Caught w =
      load_error(kHead + kSat + "    inertia_kg_m2: [38, 47, 51]\n    wheels: {layuot: custom}\n");
  EXPECT_SCENARIO_ERROR(w, 11, 14, "satellites[0].wheels.layuot");
  EXPECT_CONTAINS(w.what, "did you mean 'layout'?");
}

TEST(AdcsKeys, InertiaErrors) {
  const Caught neg = load_error(kHead + kSat + "    inertia_kg_m2: [38, -47, 51]\n");
  EXPECT_SCENARIO_ERROR(neg, 10, 25, "satellites[0].inertia_kg_m2[1]");
  EXPECT_CONTAINS(neg.what, "out of range: must be > 0, got -47");
  const Caught two = load_error(kHead + kSat + "    inertia_kg_m2: [38, 47]\n");
  EXPECT_SCENARIO_ERROR(two, 10, 20, "satellites[0].inertia_kg_m2");
  EXPECT_CONTAINS(two.what, "expected the principal moments [Jxx, Jyy, Jzz] or a 3x3 list");
  const Caught asym = load_error(kHead + kSat + "    inertia_kg_m2: [[40, 1, 0], [2, 50, 0], [0, 0, 60]]\n");
  EXPECT_SCENARIO_ERROR(asym, 10, 20, "satellites[0].inertia_kg_m2");
  EXPECT_CONTAINS(asym.what, "must be symmetric: row 1, column 2 is 1 but row 2, column 1 is 2");
  const Caught indef =
      load_error(kHead + kSat + "    inertia_kg_m2: [[40, 45, 0], [45, 50, 0], [0, 0, 60]]\n");
  EXPECT_SCENARIO_ERROR(indef, 10, 20, "satellites[0].inertia_kg_m2");
  EXPECT_CONTAINS(indef.what, "must be positive definite");
  const Caught triangle = load_error(kHead + kSat + "    inertia_kg_m2: [10, 10, 30]\n");
  EXPECT_SCENARIO_ERROR(triangle, 10, 20, "satellites[0].inertia_kg_m2");
  EXPECT_CONTAINS(triangle.what, "triangle inequality");
  const Caught rotors = load_error(kHead + kSat +
                                   "    inertia_kg_m2: [0.3, 0.3, 0.3]\n"
                                   "    wheels: {rotor_inertia_kg_m2: 0.2, max_momentum_Nms: 10}\n");
  EXPECT_SCENARIO_ERROR(rotors, 10, 20, "satellites[0].inertia_kg_m2");
  EXPECT_CONTAINS(rotors.what, "without the rotors' spin inertia) is not positive definite");
}

TEST(AdcsKeys, FlexibleModes) {
  const Scenario sc =
      load_scenario_text(kHead + kSat + kInertiaWheels +
                             "    flexible_modes:\n"
                             "      - {modal_inertia_kg_m2: 5, frequency_hz: 0.4, damping_ratio: 0.005,"
                             " coupling_kg_m2: [0, 6, 1]}\n",
                         "adcs.yaml");
  ASSERT_EQ(sc.satellites[0].flexible_modes.size(), 1u);
  const FlexibleMode& f = sc.satellites[0].flexible_modes[0];
  EXPECT_EQ(f.modal_inertia_kgm2, 5);
  EXPECT_NEAR(f.frequency_rad_s, 2 * M_PI * 0.4, 1e-15);
  EXPECT_EQ(f.damping_ratio, 0.005);
  EXPECT_EQ(f.coupling_body_kgm2, Vec3(0, 6, 1));
  const Caught fast = load_error(
      kHead + kSat + kInertiaWheels +
      "    flexible_modes: [{modal_inertia_kg_m2: 5, frequency_hz: 4, coupling_kg_m2: [0, 1, 0]}]\n");
  EXPECT_SCENARIO_ERROR(fast, 12, 61, "satellites[0].flexible_modes[0].frequency_hz");
  EXPECT_CONTAINS(fast.what, "50 ms RK4 steps");
  const Caught big = load_error(
      kHead + kSat + kInertiaWheels +
      "    flexible_modes: [{modal_inertia_kg_m2: 1, frequency_hz: 1, coupling_kg_m2: [0, 9, 0]}]\n");
  EXPECT_SCENARIO_ERROR(big, 12, 21, "satellites[0].flexible_modes");
  EXPECT_CONTAINS(big.what, "coupling_kg_m2 is too large");
  const Caught none = load_error(kHead + kSat + "    flexible_modes: []\n");
  EXPECT_SCENARIO_ERROR(none, 10, 5, "satellites[0].flexible_modes");
  EXPECT_CONTAINS(none.what, "needs inertia_kg_m2");
}

TEST(AdcsKeys, HardwareNeedsInertiaAndAdcsNeedsWheels) {
  const Caught c = load_error(kHead + kSat + "    wheels: {}\n");
  EXPECT_SCENARIO_ERROR(c, 10, 5, "satellites[0].wheels");
  EXPECT_CONTAINS(c.what, "needs inertia_kg_m2");
  const Caught a = load_error(kHead + kSat + "    inertia_kg_m2: [38, 47, 51]\n    adcs: {}\n");
  EXPECT_SCENARIO_ERROR(a, 11, 5, "satellites[0].adcs");
  EXPECT_CONTAINS(a.what, "needs wheels");
}

TEST(AdcsKeys, WheelErrors) {
  const std::string j = "    inertia_kg_m2: [38, 47, 51]\n";
  const Caught layout = load_error(kHead + kSat + j + "    wheels: {layout: pyramid}\n");
  EXPECT_SCENARIO_ERROR(layout, 11, 22, "satellites[0].wheels.layout");
  EXPECT_CONTAINS(layout.what, "expected one of ge-pyramid, nasa-3-plus-1, custom; got 'pyramid'");
  const Caught gamma = load_error(kHead + kSat + j + "    wheels: {layout: nasa-3-plus-1, gamma_deg: 60}\n");
  EXPECT_SCENARIO_ERROR(gamma, 11, 48, "satellites[0].wheels.gamma_deg");
  EXPECT_CONTAINS(gamma.what, "only used by layout 'ge-pyramid'; the layout here is 'nasa-3-plus-1'");
  const Caught gamma90 = load_error(kHead + kSat + j + "    wheels: {gamma_deg: 90}\n");
  EXPECT_SCENARIO_ERROR(gamma90, 11, 25, "satellites[0].wheels.gamma_deg");
  EXPECT_CONTAINS(gamma90.what, "must be in (0, 90), got 90");
  const Caught axes_missing = load_error(kHead + kSat + j + "    wheels: {layout: custom}\n");
  EXPECT_SCENARIO_ERROR(axes_missing, 11, 13, "satellites[0].wheels.axes_body");
  EXPECT_CONTAINS(axes_missing.what, "missing required key 'axes_body'");
  const Caught axes_given = load_error(kHead + kSat + j + "    wheels: {axes_body: [[1, 0, 0]]}\n");
  EXPECT_SCENARIO_ERROR(axes_given, 11, 25, "satellites[0].wheels.axes_body");
  EXPECT_CONTAINS(axes_given.what,
                  "only used by layout 'custom'; the layout here is 'ge-pyramid' (the default)");
  const Caught few =
      load_error(kHead + kSat + j + "    wheels: {layout: custom, axes_body: [[1, 0, 0], [0, 1, 0]]}\n");
  EXPECT_SCENARIO_ERROR(few, 11, 41, "satellites[0].wheels.axes_body");
  EXPECT_CONTAINS(few.what, "expected at least 3 wheel axes (3 numbers each), got a list of 2 items");
  const Caught zero = load_error(
      kHead + kSat + j + "    wheels: {layout: custom, axes_body: [[1, 0, 0], [0, 0, 0], [0, 0, 1]]}\n");
  EXPECT_SCENARIO_ERROR(zero, 11, 53, "satellites[0].wheels.axes_body[1]");
  EXPECT_CONTAINS(zero.what, "a wheel axis must be a non-zero vector");
  const Caught plane = load_error(kHead + kSat + j +
                                  "    wheels:\n"
                                  "      layout: custom\n"
                                  "      axes_body: [[1, 0, 0], [0, 1, 0], [1, 1, 0], [1, -1, 0]]\n");
  EXPECT_SCENARIO_ERROR(plane, 13, 18, "satellites[0].wheels.axes_body");
  EXPECT_CONTAINS(plane.what, "span only a plane (rank 2); they must span all three body axes (rank 3)");
  const Caught count = load_error(kHead + kSat + j + "    wheels: {max_momentum_Nms: [10, 10, 10]}\n");
  EXPECT_SCENARIO_ERROR(count, 11, 32, "satellites[0].wheels.max_momentum_Nms");
  EXPECT_CONTAINS(
      count.what,
      "expected one number for all wheels or a list of 4 numbers (one per wheel), got a list of 3 items");
  const Caught torque = load_error(kHead + kSat + j + "    wheels: {max_torque_Nm: 0}\n");
  EXPECT_SCENARIO_ERROR(torque, 11, 29, "satellites[0].wheels.max_torque_Nm");
  EXPECT_CONTAINS(torque.what, "out of range: must be > 0, got 0");
  const Caught dry =
      load_error(kHead + kSat + j + "    wheels: {max_torque_Nm: 0.2, dry_friction_Nm: 0.3}\n");
  EXPECT_SCENARIO_ERROR(dry, 11, 51, "satellites[0].wheels.dry_friction_Nm");
  EXPECT_CONTAINS(dry.what, "wheel 1: dry friction 0.3 N m is not below max_torque_Nm = 0.2 N m");
  const Caught speed = load_error(kHead + kSat + j + "    wheels: {initial_speed_rad_s: [0, 0, 2000, 0]}\n");
  EXPECT_SCENARIO_ERROR(speed, 11, 42, "satellites[0].wheels.initial_speed_rad_s[2]");
  EXPECT_CONTAINS(speed.what, "wheel 3: |J_r Omega| = 20 N m s exceeds max_momentum_Nms = 10 N m s");
}

TEST(AdcsKeys, SensorAndMagnetorquerErrors) {
  const Caught dipole =
      load_error(kHead + kSat + "    inertia_kg_m2: [38, 47, 51]\n    magnetorquers: {max_dipole_Am2: -1}\n");
  EXPECT_SCENARIO_ERROR(dipole, 11, 37, "satellites[0].magnetorquers.max_dipole_Am2");
  const Caught noise = load_error(kHead + kSat + "    sensors: {gyro: {noise_rad_s: -1e-6}}\n");
  EXPECT_SCENARIO_ERROR(noise, 10, 35, "satellites[0].sensors.gyro.noise_rad_s");
  EXPECT_CONTAINS(noise.what, "out of range: must be >= 0");
  const Caught unknown = load_error(kHead + kSat + "    sensors: {sun_sensor: {}}\n");
  EXPECT_SCENARIO_ERROR(unknown, 10, 15, "satellites[0].sensors.sun_sensor");
  EXPECT_CONTAINS(unknown.what, "allowed here: star_tracker, gyro, wheel_speed, magnetometer");
  const Caught slow = load_error(kHead + kSat + kInertiaWheels +
                                 "    sensors: {wheel_speed: {period_s: 5}}\n"
                                 "    adcs: {period_s: 2}\n");
  EXPECT_SCENARIO_ERROR(slow, 12, 39, "satellites[0].sensors.wheel_speed.period_s");
  EXPECT_CONTAINS(slow.what, "a sensor period of 5 s is longer than the control period adcs.period_s = 2 s");
  const Caught fast_adcs = load_error(kHead + kSat + kInertiaWheels + "    adcs: {period_s: 0.2}\n");
  EXPECT_SCENARIO_ERROR(fast_adcs, 12, 22, "satellites[0].adcs.period_s");
  EXPECT_CONTAINS(fast_adcs.what, "a sensor period of 0.25 s is longer than the control period");
}

TEST(AdcsKeys, AdcsErrors) {
  const std::string base = kHead + kSat + kInertiaWheels;  // adcs on line 12
  const Caught mag = load_error(base + "    adcs: {period_s: 2, magnetic_period_s: 3}\n");
  EXPECT_SCENARIO_ERROR(mag, 12, 44, "satellites[0].adcs.magnetic_period_s");
  EXPECT_CONTAINS(mag.what,
                  "must be a whole multiple (>= 1) of period_s = 2 s (T_u^m >= T_u), got 3 s = 1.5 periods");
  const Caught mag_short = load_error(base + "    adcs: {magnetic_period_s: 1}\n");
  EXPECT_SCENARIO_ERROR(mag_short, 12, 31, "satellites[0].adcs.magnetic_period_s");
  const Caught rho = load_error(base + "    adcs: {distribution: {rho: 1}}\n");
  EXPECT_SCENARIO_ERROR(rho, 12, 32, "satellites[0].adcs.distribution.rho");
  EXPECT_CONTAINS(rho.what, "must be in (0, 1), got 1");
  const Caught b = load_error(base + "    adcs: {attitude_law: {b: [0, 1.5, 0]}}\n");
  EXPECT_SCENARIO_ERROR(b, 12, 34, "satellites[0].adcs.attitude_law.b[1]");
  const Caught k = load_error(base + "    adcs: {attitude_law: {k_1_s2: -1}}\n");
  EXPECT_SCENARIO_ERROR(k, 12, 35, "satellites[0].adcs.attitude_law.k_1_s2");
  const Caught both = load_error(base + "    adcs: {friction_observer: {time_constant_s: 1, g1: 0.5}}\n");
  EXPECT_SCENARIO_ERROR(both, 12, 52, "satellites[0].adcs.friction_observer.g1");
  EXPECT_CONTAINS(both.what, "give either time_constant_s or the gains g1 and g2_1_s, not both");
  const Caught half = load_error(base + "    adcs: {friction_observer: {g1: 0.5}}\n");
  EXPECT_SCENARIO_ERROR(half, 12, 31, "satellites[0].adcs.friction_observer.g2_1_s");
  EXPECT_CONTAINS(half.what, "missing required key 'g2_1_s'");
  const Caught unstable = load_error(base + "    adcs: {friction_observer: {g1: 0.5, g2_1_s: 0.3}}\n");
  EXPECT_SCENARIO_ERROR(unstable, 12, 31, "satellites[0].adcs.friction_observer");
  EXPECT_CONTAINS(unstable.what,
                  "unstable with g1 = 0.5, g2_1_s = 0.3 at T_q = sensors.wheel_speed.period_s = 0.1 s");
  const Caught dump = load_error(base + "    adcs: {unloading: {dump_impulse_Nms: 0.01}}\n");
  EXPECT_SCENARIO_ERROR(dump, 12, 42, "satellites[0].adcs.unloading.dump_impulse_Nms");
  EXPECT_CONTAINS(dump.what, "magnetic unloading needs magnetorquers");
  const Caught detect = load_error(base + "    adcs: {failure_detection: observers}\n");
  EXPECT_SCENARIO_ERROR(detect, 12, 31, "satellites[0].adcs.failure_detection");
  EXPECT_CONTAINS(detect.what, "did you mean 'observer'?");
}

TEST(AdcsKeys, GuidanceErrors) {
  const std::string base =
      kHead + kSat + kInertiaWheels + "    adcs:\n      guidance:\n";  // guidance keys: line 14
  const Caught mode = load_error(base + "        mode: nadri\n");
  EXPECT_SCENARIO_ERROR(mode, 14, 15, "satellites[0].adcs.guidance.mode");
  EXPECT_CONTAINS(mode.what,
                  "expected one of nadir, inertial-hold, scan, commanded; got 'nadri', did you mean 'nadir'?");
  const Caught rate = load_error(base + "        max_rate_deg_s: 0\n");
  EXPECT_SCENARIO_ERROR(rate, 14, 25, "satellites[0].adcs.guidance.max_rate_deg_s");
  const Caught not_scan = load_error(base + "        segments: []\n");
  EXPECT_SCENARIO_ERROR(not_scan, 14, 19, "satellites[0].adcs.guidance.segments");
  EXPECT_CONTAINS(not_scan.what, "only used by mode 'scan'; the mode here is 'nadir' (the default)");
  const Caught missing = load_error(base + "        mode: scan\n");
  EXPECT_SCENARIO_ERROR(missing, 14, 9, "satellites[0].adcs.guidance.segments");
  EXPECT_CONTAINS(missing.what, "missing required key 'segments'");
  const Caught empty = load_error(base + "        mode: scan\n        segments: []\n");
  EXPECT_SCENARIO_ERROR(empty, 15, 19, "satellites[0].adcs.guidance.segments");
  EXPECT_CONTAINS(empty.what, "at least one scanning segment");
  const std::string scan = base + "        mode: scan\n        segments:\n";  // segments: line 16 on
  const Caught overlap = load_error(scan +
                                    "          - {start_s: 10, duration_s: 20, euler_lvlh_deg: [0, 0, 0]}\n"
                                    "          - {start_s: 25, duration_s: 20, euler_lvlh_deg: [0, 0, 0]}\n");
  EXPECT_SCENARIO_ERROR(overlap, 17, 23, "satellites[0].adcs.guidance.segments[1].start_s");
  EXPECT_CONTAINS(overlap.what, "overlaps satellites[0].adcs.guidance.segments[0], which lasts until 30 s");
  const Caught late =
      load_error(scan + "          - {start_s: 100, duration_s: 20, euler_lvlh_deg: [0, 0, 0]}\n");
  EXPECT_SCENARIO_ERROR(late, 16, 23, "satellites[0].adcs.guidance.segments[0].start_s");
  EXPECT_CONTAINS(late.what, "not before the end of the run (duration_s = 100 s)");
  const Caught fast = load_error(scan +
                                 "          - {start_s: 0, duration_s: 20, euler_lvlh_deg: [0, 0, 0], "
                                 "rate_deg_s: [0, 2, 0]}\n");
  EXPECT_SCENARIO_ERROR(fast, 16, 81, "satellites[0].adcs.guidance.segments[0].rate_deg_s");
  EXPECT_CONTAINS(fast.what, "a scanning rate of 2 deg/s exceeds max_rate_deg_s = 1.2 deg/s");
  const Caught no_euler = load_error(scan + "          - {start_s: 0, duration_s: 20}\n");
  EXPECT_SCENARIO_ERROR(no_euler, 16, 13, "satellites[0].adcs.guidance.segments[0].euler_lvlh_deg");
}

TEST(AdcsKeys, FailureErrors) {
  // Satellite a has wheels; b has none. failures: is line 16, its items from line 17.
  const std::string base = kHead + kSat + kInertiaWheels +
                           "  - id: b\n"
                           "    mass_kg: 26\n"
                           "    orbit:\n"
                           "      elements: {altitude_m: 400e3}\n"
                           "failures:\n";
  const auto error = [&](const std::string& item) { return load_error(base + "  - " + item + "\n"); };
  const Caught sat = error("{at_s: 1, satellite: c, wheel: 1, mode: off}");
  EXPECT_SCENARIO_ERROR(sat, 17, 26, "failures[0].satellite");
  EXPECT_EQ(sat.what,
            "adcs.yaml:17:26: key 'failures[0].satellite': unknown satellite 'c': no satellite has this id, "
            "did you "
            "mean 'a'? (ids: a, b)");
  const Caught nowheels = error("{at_s: 1, satellite: b, wheel: 1, mode: off}");
  EXPECT_SCENARIO_ERROR(nowheels, 17, 26, "failures[0].satellite");
  EXPECT_CONTAINS(nowheels.what, "satellite 'b' has no wheels (satellites[1], line 12, has no 'wheels' key)");
  const Caught wheel = error("{at_s: 1, satellite: a, wheel: 5, mode: off}");
  EXPECT_SCENARIO_ERROR(wheel, 17, 36, "failures[0].wheel");
  EXPECT_CONTAINS(wheel.what, "satellite 'a' has 4 wheels (1..4), got wheel 5");
  const Caught wheel0 = error("{at_s: 1, satellite: a, wheel: 0, mode: off}");
  EXPECT_SCENARIO_ERROR(wheel0, 17, 36, "failures[0].wheel");
  EXPECT_CONTAINS(wheel0.what, "out of range: must be >= 1, got 0");
  const Caught late = error("{at_s: 100, satellite: a, wheel: 1, mode: off}");
  EXPECT_SCENARIO_ERROR(late, 17, 12, "failures[0].at_s");
  EXPECT_CONTAINS(late.what,
                  "at 100 s is not inside the run: times must be >= 0 and before duration_s = 100 s");
  const Caught early = error("{at_s: -1, satellite: a, wheel: 1, mode: off}");
  EXPECT_SCENARIO_ERROR(early, 17, 12, "failures[0].at_s");
  const Caught mode = error("{at_s: 1, satellite: a, wheel: 1, mode: stuk}");
  EXPECT_SCENARIO_ERROR(mode, 17, 45, "failures[0].mode");
  EXPECT_CONTAINS(
      mode.what,
      "expected one of off, stuck, friction, torque-limit, recover; got 'stuk', did you mean 'stuck'?");
  const Caught needs = error("{at_s: 1, satellite: a, wheel: 1, mode: friction}");
  EXPECT_SCENARIO_ERROR(needs, 17, 5, "failures[0].magnitude_Nm");
  EXPECT_CONTAINS(needs.what, "missing required key 'magnitude_Nm'");
  const Caught zero = error("{at_s: 1, satellite: a, wheel: 1, mode: friction, magnitude_Nm: 0}");
  EXPECT_SCENARIO_ERROR(zero, 17, 69, "failures[0].magnitude_Nm");
  EXPECT_CONTAINS(zero.what, "out of range: must be > 0, got 0");
  const Caught refused = error("{at_s: 1, satellite: a, wheel: 1, mode: stuck, magnitude_Nm: 1}");
  EXPECT_SCENARIO_ERROR(refused, 17, 66, "failures[0].magnitude_Nm");
  EXPECT_CONTAINS(refused.what, "only used by modes friction and torque-limit; the mode here is 'stuck'");
  const Caught limit = error("{at_s: 1, satellite: a, wheel: 2, mode: torque-limit, magnitude_Nm: 0.3}");
  EXPECT_SCENARIO_ERROR(limit, 17, 73, "failures[0].magnitude_Nm");
  EXPECT_CONTAINS(limit.what,
                  "a reduced torque limit of 0.3 N m exceeds the wheel's max_torque_Nm = 0.2 N m");
  const Caught twice = load_error(base +
                                  "  - {at_s: 1, satellite: a, wheel: 2, mode: off}\n"
                                  "  - {at_s: 1, satellite: a, wheel: 2, mode: recover}\n");
  EXPECT_SCENARIO_ERROR(twice, 18, 12, "failures[1].at_s");
  EXPECT_CONTAINS(twice.what, "failures[0] (line 17) already changes wheel 2 of 'a' at 1 s");
  const Caught not_list = load_error(base.substr(0, base.size() - 10) + "failures: {}\n");
  EXPECT_SCENARIO_ERROR(not_list, 16, 11, "failures");
  EXPECT_CONTAINS(not_list.what, "expected a list of failures");
}

TEST(AdcsKeys, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(load_scenario(entry.path().string()));
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(AdcsKeys, WheelsSurveyScenarioHasThePapersParameters) {
  const Scenario sc = load_scenario(kSource + "/scenarios/wheels-survey-600km.yaml");
  const SatelliteSpec& s = sc.satellites.at(0);
  EXPECT_EQ(s.mass_kg, 250);
  EXPECT_NEAR(s.orbit.elements.i_rad, 97.8 * kDeg, 1e-12);
  EXPECT_NEAR(s.orbit.elements.a_m - sc.mean_earth_radius_m, 600e3, 1e-6);
  ASSERT_TRUE(s.wheels && s.magnetorquers && s.adcs);
  EXPECT_DOUBLE_EQ(s.wheels->gamma_rad, 72 * kDeg);
  ASSERT_EQ(s.wheels->size(), 4);
  for (const WheelProperties& w : s.wheels->wheels) {
    EXPECT_EQ(w.max_torque_Nm, 0.2);     // m^m
    EXPECT_EQ(w.dry_friction_Nm, 2e-4);  // m^fm
    EXPECT_EQ(w.max_momentum_Nms, 10);   // h^m
  }
  EXPECT_EQ(s.magnetorquers->max_dipole_Am2, 200);  // l^m
  EXPECT_EQ(s.adcs->period_s, 2);                   // T_u
  EXPECT_EQ(s.adcs->magnetic_period_s, 2);          // T_u^m
  EXPECT_EQ(s.adcs->guidance.mode, GuidanceMode::kScan);
  ASSERT_EQ(s.adcs->guidance.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(
      s.adcs->guidance.segments[1].euler_lvlh_rad.x() - s.adcs->guidance.segments[0].euler_lvlh_rad.x(),
      20 * kDeg);                    // the 20° roll slew between the routes
  EXPECT_TRUE(sc.failures.empty());  // the example is commented out
}

}  // namespace
}  // namespace cs

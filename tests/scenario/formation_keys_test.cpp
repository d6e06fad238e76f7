// The `formation` keys of issue 6 (docs/scenario-reference.md "Formation"): a formation loads with every
// value carried, the defaults are those documented, and each kind of error names the file, line, column and
// key.
#include <gtest/gtest.h>

#include <string>

#include "scenario/scenario_loader.h"

namespace cs {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Lines 1-15: a chief, two deputies; `formation:` starts on line 16.
const std::string kHead =
    "name: t\n"
    "epoch: 2012-01-01T00:00:00Z\n"
    "step_s: 1\n"
    "duration_s: 100\n"
    "satellites:\n"
    "  - id: chief\n"
    "    mass_kg: 26\n"
    "    aero: {plates: [{normal_body: [0, 1, 0], area_m2: 0.6}]}\n"
    "    orbit: {elements: {altitude_m: 340e3, i_deg: 51.7}}\n"
    "  - id: d1\n"
    "    mass_kg: 26\n"
    "    aero: {plates: [{normal_body: [0, 1, 0], area_m2: 0.6}]}\n"
    "    orbit: {hcw: {chief: chief, c_m: [0, 0, 200, 0, 20, 0]}}\n"
    "  - {id: d2, mass_kg: 26, aero: {plates: [{normal_body: [0, 1, 0], area_m2: 0.6}]},\n"
    "     orbit: {hcw: {chief: chief, c_m: [0, 0, 100, 0, 10, 0]}}}\n";

struct Caught {
  bool thrown = false;
  std::string key, what;
  int line = -1;
};

Caught load_error(const std::string& yaml) {
  Caught c;
  try {
    load_scenario_text(yaml, "f.yaml");
  } catch (const ScenarioError& e) {
    c = Caught{true, e.key(), e.what(), e.line()};
  }
  return c;
}

#define EXPECT_FORMATION_ERROR(yaml, line_, key_, fragment)        \
  do {                                                             \
    const Caught c = load_error(yaml);                             \
    ASSERT_TRUE(c.thrown) << "no ScenarioError was thrown";        \
    EXPECT_EQ(c.line, line_) << c.what;                            \
    EXPECT_EQ(c.key, key_) << c.what;                              \
    EXPECT_NE(c.what.find(fragment), std::string::npos) << c.what; \
  } while (0)

TEST(FormationKeys, FullFormationLoadsWithEveryValue) {
  const Scenario sc =
      load_scenario_text(kHead +
                             "formation:\n"
                             "  chief: chief\n"
                             "  deputies:\n"
                             "    - {id: d1, target_c_m: [0, 0, 100, 0, 10, 0]}\n"
                             "    - {id: d2, target_c_m: [0, 50, 100, 0, 10, 5]}\n"
                             "  controller:\n"
                             "    period_s: 5\n"
                             "    k_m_s2: 1.4e-5\n"
                             "    r_x: 7.5e13\n"
                             "    r_yz: 3e14\n"
                             "    allocation: chief-reference\n"
                             "    chief_reference_theta_deg: 40\n"
                             "    chief_reference_phi_deg: 90\n"
                             "  attitude: {realisation: follow, max_accel_deg_s2: 0.5, "
                             "max_rate_deg_s: 2}\n"
                             "  navigation: {position_noise_m: 0.5, velocity_noise_m_s: 1e-4}\n"
                             "  study: {sigma: [50, 5, 50, 0, 0.005, 0.005]}\n",
                         "f.yaml");
  ASSERT_TRUE(sc.formation);
  const FormationSpec& f = *sc.formation;
  EXPECT_EQ(f.chief, "chief");
  ASSERT_EQ(f.deputies.size(), 2u);
  EXPECT_EQ(f.deputies[1].id, "d2");
  EXPECT_EQ(f.deputies[1].target_c_m[1], 50);
  EXPECT_EQ(f.controller_period_s, 5);
  ASSERT_TRUE(f.k_m_s2);
  EXPECT_EQ(*f.k_m_s2, 1.4e-5);
  EXPECT_EQ(f.r_x, 7.5e13);
  EXPECT_EQ(f.allocation, PlateAllocationMode::kChiefReference);
  EXPECT_DOUBLE_EQ(f.chief_reference_theta_rad, 40 * kDeg);
  EXPECT_DOUBLE_EQ(f.chief_reference_phi_rad, 90 * kDeg);
  EXPECT_DOUBLE_EQ(f.max_accel_rad_s2, 0.5 * kDeg);
  EXPECT_DOUBLE_EQ(f.max_rate_rad_s, 2 * kDeg);
  EXPECT_EQ(f.position_noise_m, 0.5);
  EXPECT_EQ(f.velocity_noise_m_s, 1e-4);
  EXPECT_EQ(f.study_sigma[0], 50);
}

TEST(FormationKeys, DefaultsAreThoseDocumented) {
  const Scenario sc = load_scenario_text(
      kHead + "formation:\n  chief: chief\n  deputies: [{id: d1, target_c_m: [0, 0, 100, 0, 10, 0]}]\n",
      "f.yaml");
  const FormationSpec& f = *sc.formation;
  EXPECT_EQ(f.controller_period_s, 10);
  EXPECT_EQ(f.assumed_density_kg_m3, 1e-11);
  EXPECT_FALSE(f.k_m_s2);
  EXPECT_EQ(f.r_x, 4.5e13);
  EXPECT_EQ(f.r_yz, 4e14);
  EXPECT_EQ(f.allocation, PlateAllocationMode::kPair);
  EXPECT_EQ(f.realisation, AttitudeRealisation::kFollow);
  EXPECT_DOUBLE_EQ(f.max_accel_rad_s2, kDeg);
  EXPECT_EQ(f.position_noise_m, 0);
}

TEST(FormationKeys, ErrorsNameLineAndKey) {
  const std::string d1 = "  deputies: [{id: d1, target_c_m: [0, 0, 100, 0, 10, 0]}]\n";
  EXPECT_FORMATION_ERROR(kHead + "formation:\n  chief: chef\n" + d1, 17, "formation.chief",
                         "did you mean 'chief'");
  EXPECT_FORMATION_ERROR(
      kHead + "formation:\n  chief: chief\n  deputies: [{id: chief, target_c_m: [0, 0, 0, 0, 0, 0]}]\n", 18,
      "formation.deputies[0].id", "its own deputy");
  EXPECT_FORMATION_ERROR(
      kHead +
          "formation:\n  chief: chief\n  deputies:\n    - {id: d1, target_c_m: [0, 0, 1, 0, 1, 0]}\n"
          "    - {id: d1, target_c_m: [0, 0, 1, 0, 1, 0]}\n",
      20, "formation.deputies[1].id", "listed twice");
  EXPECT_FORMATION_ERROR(
      kHead +
          "formation:\n  chief: chief\n  deputies:\n    - {id: d1, target_c_m: [0, 0, 1, 0, 1, 0]}\n"
          "    - {id: d2, target_c_m: [0, 0, 1, 0, 1, 0]}\n",
      19, "formation.deputies", "chief-reference");
  EXPECT_FORMATION_ERROR(kHead + "formation:\n  chief: chief\n" + d1 + "  controller: {period_s: 2.5}\n", 19,
                         "formation.controller.period_s", "whole multiple of step_s");
  EXPECT_FORMATION_ERROR(
      kHead + "formation:\n  chief: chief\n" + d1 + "  controller: {allocation: chief-reference}\n", 19,
      "formation.controller", "chief_reference_theta_deg");
  EXPECT_FORMATION_ERROR(kHead + "formation:\n  chief: chief\n" + d1 +
                             "  controller: {assumed_density_kg_m3: 1e-11, k_m_s2: 1e-5}\n",
                         19, "formation.controller.k_m_s2", "not both");
  EXPECT_FORMATION_ERROR(
      kHead + "formation:\n  chief: chief\n" + d1 + "  controller: {chief_reference_theta_deg: 30}\n", 19,
      "formation.controller.chief_reference_theta_deg", "only used by allocation");
  EXPECT_FORMATION_ERROR(kHead + "formation:\n  chief: chief\n" + d1 + "  attitude: {realisation: adcs}\n",
                         17, "formation.chief", "guidance mode 'commanded'");
  EXPECT_FORMATION_ERROR(
      kHead + "formation:\n  chief: d1\n  deputies: [{id: d2, target_c_m: [0, 0, 1, 0, 1, 0]}]\n", 17,
      "formation.chief", "placed by hcw");
  EXPECT_FORMATION_ERROR(
      kHead + "formation:\n  chief: chief\n  deputies: [{id: d1, target_c_m: [0, 0, 1]}]\n", 18,
      "formation.deputies[0].target_c_m", "");
}

}  // namespace
}  // namespace cs

// Received-sample checks (common/dds/sample_checks.h): each non-finite field is named, the owner check, and
// the step sequence accepts exactly 0, 1, 2, ... (replays, duplicates and skips are refused without
// advancing).
#include <limits>

#include <gtest/gtest.h>

#include "dds/sample_checks.h"

namespace cs::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SampleChecks, AFiniteStatePassesAndEachNonFiniteFieldIsNamed) {
  constellation::SatelliteState s;
  s.r_eci_m({7e6, 0, 0});
  s.q_body_to_eci({1, 0, 0, 0});
  s.mass_kg(20);
  EXPECT_EQ(non_finite_field(s), "");
  auto bad = s;
  bad.r_eci_m()[1] = kNaN;
  EXPECT_EQ(non_finite_field(bad), "non-finite r_eci_m");
  bad = s;
  bad.omega_body_rad_s()[2] = -kInf;
  EXPECT_EQ(non_finite_field(bad), "non-finite omega_body_rad_s");
  bad = s;
  bad.mass_kg(kNaN);
  EXPECT_EQ(non_finite_field(bad), "non-finite mass_kg");
  bad = s;
  bad.t_s(kInf);
  EXPECT_EQ(non_finite_field(bad), "non-finite t_s");
}

TEST(SampleChecks, EnvironmentSampleFields) {
  constellation::EnvironmentSample e;
  EXPECT_EQ(non_finite_field(e), "");
  e.density_kg_m3(kNaN);
  EXPECT_EQ(non_finite_field(e), "non-finite density_kg_m3");
  e.density_kg_m3(1e-12);
  e.b_eci_T()[0] = kInf;
  EXPECT_EQ(non_finite_field(e), "non-finite b_eci_T");
  e.b_eci_T()[0] = 0;
  e.kp(kNaN);
  EXPECT_EQ(non_finite_field(e), "non-finite kp");
}

constellation::EnvironmentSampleWindow window_of(const std::string& sat, std::uint64_t first, std::size_t n) {
  constellation::EnvironmentSampleWindow w;
  w.sat_id(sat);
  w.step(first);
  for (std::size_t j = 0; j < n; ++j) {
    constellation::EnvironmentSample e;
    e.sat_id(sat);
    e.step(first + j);
    w.samples().push_back(e);
  }
  return w;
}

TEST(SampleChecks, AWindowOfSamplesIsWholeAndInOrder) {
  EXPECT_EQ(malformed_window(window_of("a", 20, 10), 10), "");
  EXPECT_EQ(malformed_window(window_of("a", 30, 3), 10), "");  // the run's last, shorter window
  EXPECT_EQ(malformed_window(window_of("a", 7, 1), 1), "");    // W = 1: one sample per step
  EXPECT_EQ(malformed_window(window_of("a", 25, 10), 10), "window starts at step 25, not a multiple of 10");
  EXPECT_EQ(malformed_window(window_of("a", 20, 0), 10), "window of 0 samples (1..10 expected)");
  EXPECT_EQ(malformed_window(window_of("a", 20, 11), 10), "window of 11 samples (1..10 expected)");
  auto w = window_of("a", 20, 10);
  w.samples()[3].step(24);
  EXPECT_EQ(malformed_window(w, 10), "sample 3 is of step 24, expected 23");
  w = window_of("a", 20, 10);
  w.samples()[9].sat_id("b");
  EXPECT_EQ(malformed_window(w, 10), "sample 9 is for satellite \"b\"");
  w = window_of("a", 20, 10);
  w.samples()[5].density_kg_m3(kNaN);
  EXPECT_EQ(malformed_window(w, 10), "sample 5: non-finite density_kg_m3");
}

TEST(SampleChecks, FormationMessages) {
  constellation::RelativeState r;
  EXPECT_EQ(non_finite_field(r), "");
  r.v_lvlh_m_s()[0] = kNaN;
  EXPECT_EQ(non_finite_field(r), "non-finite v_lvlh_m_s");
  constellation::AttitudeCommand c;
  EXPECT_EQ(non_finite_field(c), "");
  c.q_body_to_lvlh()[3] = kNaN;
  EXPECT_EQ(non_finite_field(c), "non-finite q_body_to_lvlh");
}

TEST(SampleChecks, OnlyTheOwnerMaySend) {
  EXPECT_EQ(wrong_sender("environment", "environment"), "");
  EXPECT_EQ(wrong_sender("satellite/bravo", "satellite/alpha"),
            "sent by satellite/bravo, not by satellite/alpha");
  EXPECT_EQ(wrong_sender("", "supervisor"), "sent by a participant outside the run, not by supervisor");
}

TEST(SampleChecks, StepSequenceAcceptsEachStepOnceInOrder) {
  StepSequence q;
  EXPECT_EQ(q.accept(0), "");
  EXPECT_EQ(q.accept(1), "");
  EXPECT_EQ(q.accept(1), "step 1, expected 2");  // duplicate
  EXPECT_EQ(q.accept(0), "step 0, expected 2");  // replay
  EXPECT_EQ(q.accept(5), "step 5, expected 2");  // skip
  EXPECT_EQ(q.next(), 2u);                       // none of them advanced it
  EXPECT_EQ(q.accept(2), "");
}

}  // namespace
}  // namespace cs::dds

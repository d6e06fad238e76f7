// FailureSchedule: effective steps, scheduled failures in their grants (file order, split past 64), and the
// validation of failure requests against the scenario and the granted horizon, each rejection with its
// reason.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "scenario/scenario_loader.h"
#include "supervisor/failure_schedule.h"

namespace cs {
namespace {

const std::string kScenario = std::string(CS_SOURCE_DIR) + "/tests/integration/failure-injection-4sat.yaml";

Scenario paced_scenario() {
  Scenario sc = load_scenario(kScenario);
  sc.run.realtime_factor = 20;
  return sc;
}

FailureRequestFields request(const std::string& sat, int wheel, const std::string& mode, double magnitude = 0,
                             std::uint32_t id = 1) {
  FailureRequestFields r;
  r.requester = "test-host-1-abcd";
  r.request_id = id;
  r.sat_id = sat;
  r.wheel = wheel;
  r.mode = mode;
  r.magnitude = magnitude;
  r.now = true;
  return r;
}

FailureRequestFields at(FailureRequestFields r, double t_s) {
  r.now = false;
  r.at_t_s = t_s;
  return r;
}

// The reason of a rejection (fails the test when the request is accepted).
std::string rejection(FailureSchedule& s, const FailureRequestFields& r) {
  const auto v = s.decide(r);
  if (!v) {
    ADD_FAILURE() << "no answer (taken for a duplicate)";
    return "";
  }
  EXPECT_FALSE(v->accepted) << "accepted: " << v->reason;
  return v->reason;
}

FailureVerdict accepted(FailureSchedule& s, const FailureRequestFields& r) {
  const auto v = s.decide(r);
  if (!v) {
    ADD_FAILURE() << "no answer (taken for a duplicate)";
    return {};
  }
  EXPECT_TRUE(v->accepted) << "rejected: " << v->reason;
  return *v;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(EffectiveStep, IsTheFirstStepAtOrAfterTheTime) {
  EXPECT_EQ(effective_step_of(0, 1), 0u);
  EXPECT_EQ(effective_step_of(0.5, 1), 1u);
  EXPECT_EQ(effective_step_of(1, 1), 1u);
  EXPECT_EQ(effective_step_of(1 + 1e-12, 1), 1u);  // rounding, not a later step
  EXPECT_EQ(effective_step_of(1.000001, 1), 2u);
  EXPECT_EQ(effective_step_of(250.5, 1), 251u);
  EXPECT_EQ(effective_step_of(0.35, 0.1), 4u);
  EXPECT_EQ(effective_step_of(-3, 1), 0u);
}

TEST(EffectiveStep, TimesWrittenWith17DigitsMapBackToTheirStep) {
  for (const double step_s : {1.0, 0.1, 0.3, 0.7, 1.0 / 3.0, 2.5, 60.0}) {
    for (std::uint64_t k = 0; k < 200000; k += (k < 1000 ? 1 : 997)) {
      char text[40];
      std::snprintf(text, sizeof(text), "%.17g", static_cast<double>(k) * step_s);
      ASSERT_EQ(effective_step_of(std::strtod(text, nullptr), step_s), k) << text << " at step_s " << step_s;
    }
  }
}

TEST(FailureModes, ScenarioSpelling) {
  for (const char* name : {"off", "stuck", "friction", "torque-limit", "recover"}) {
    const auto m = parse_failure_mode(name);
    ASSERT_TRUE(m) << name;
    EXPECT_STREQ(failure_mode_name(*m), name);
  }
  EXPECT_FALSE(parse_failure_mode("broken"));
  EXPECT_FALSE(parse_failure_mode("OFF"));
  EXPECT_TRUE(failure_mode_uses_magnitude(WheelFailureMode::kFrictionIncrease));
  EXPECT_TRUE(failure_mode_uses_magnitude(WheelFailureMode::kTorqueLimitReduction));
  EXPECT_FALSE(failure_mode_uses_magnitude(WheelFailureMode::kOff));
}

TEST(FailureRequestRun, EmptyRunIdIsForAnyRun) {
  EXPECT_TRUE(request_is_for_run("", "abc"));
  EXPECT_TRUE(request_is_for_run("abc", "abc"));
  EXPECT_FALSE(request_is_for_run("abd", "abc"));
}

TEST(ScheduledFailures, GoIntoTheGrantOfTheirStepInFileOrder) {
  Scenario sc = paced_scenario();
  sc.failures = {
      {10.2, "alpha", 1, WheelFailureMode::kOff, 0},
      {11, "bravo", 2, WheelFailureMode::kFrictionIncrease, 1e-3},
      {5, "charlie", 3, WheelFailureMode::kStuck, 0},
      {10.5, "delta", 4, WheelFailureMode::kTorqueLimitReduction, 0.005},
  };
  FailureSchedule s(sc, false);
  EXPECT_EQ(s.problem(), "");
  const auto first = s.in_range(0, 9);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].satellite, "charlie");
  EXPECT_EQ(first[0].step, 5u);
  EXPECT_EQ(first[0].request_id, 0u);
  const auto second = s.in_range(10, 19);
  ASSERT_EQ(second.size(), 3u);
  EXPECT_EQ(second[0].satellite, "alpha");  // steps 11, 11, 11: file order
  EXPECT_EQ(second[1].satellite, "bravo");
  EXPECT_EQ(second[2].satellite, "delta");
  for (const auto& f : second) EXPECT_EQ(f.step, 11u);
  EXPECT_EQ(second[1].magnitude_Nm, 1e-3);
  EXPECT_EQ(second[2].mode, WheelFailureMode::kTorqueLimitReduction);
  EXPECT_TRUE(s.in_range(12, 299).empty());
  EXPECT_EQ(s.grant_end(0, 299), 299u);  // 4 failures fit one grant of the whole run
}

TEST(ScheduledFailures, AGrantWithMoreThan64IsSplitNeverDropped) {
  Scenario sc = paced_scenario();
  for (int i = 0; i < 40; ++i) sc.failures.push_back({10, "alpha", 1 + i % 4, WheelFailureMode::kOff, 0});
  for (int i = 0; i < 30; ++i) sc.failures.push_back({11, "bravo", 1 + i % 4, WheelFailureMode::kOff, 0});
  for (int i = 0; i < 64; ++i) sc.failures.push_back({200, "charlie", 1 + i % 4, WheelFailureMode::kOff, 0});
  FailureSchedule s(sc, true);
  EXPECT_EQ(s.problem(), "");
  // Batch mode wants one grant 0..299: it ends before step 11, whose 30 would make 70.
  std::uint64_t first = 0;
  using Range = std::pair<std::uint64_t, std::uint64_t>;
  std::vector<Range> grants;
  std::size_t carried = 0;
  while (first < 300) {
    const std::uint64_t last = s.grant_end(first, 299);
    ASSERT_GE(last, first);
    const auto f = s.in_range(first, last);
    EXPECT_LE(f.size(), kMaxFailuresPerGrant);
    carried += f.size();
    grants.emplace_back(first, last);
    first = last + 1;
  }
  EXPECT_EQ(carried, 134u);
  ASSERT_EQ(grants.size(), 3u);
  EXPECT_EQ(grants[0], Range(0, 10));
  EXPECT_EQ(grants[1], Range(11, 199));  // 30, then 64 would be 94
  EXPECT_EQ(grants[2], Range(200, 299));
}

TEST(ScheduledFailures, MoreThan64InOneStepCannotBeGranted) {
  Scenario sc = paced_scenario();
  for (int i = 0; i < 65; ++i) sc.failures.push_back({7, "alpha", 1 + i % 4, WheelFailureMode::kOff, 0});
  FailureSchedule s(sc, false);
  EXPECT_TRUE(contains(s.problem(), "step 7 has 65")) << s.problem();
}

TEST(FailureRequests, AreAllRejectedInBatchMode) {
  const Scenario sc = load_scenario(kScenario);
  FailureSchedule s(sc, true);
  const std::string why = rejection(s, request("alpha", 1, "off"));
  EXPECT_TRUE(contains(why, "batch mode")) << why;
  EXPECT_TRUE(contains(why, "--realtime")) << why;
  EXPECT_TRUE(contains(rejection(s, at(request("alpha", 1, "off", 0, 2), 100)), "batch mode"));
}

TEST(FailureRequests, NowTakesTheFirstStepBeyondEveryGrant) {
  const Scenario sc = paced_scenario();
  FailureSchedule s(sc, false);
  EXPECT_EQ(accepted(s, request("alpha", 1, "off", 0, 1)).effective_step, 0u);  // nothing granted yet
  s.mark_granted_through(9);
  s.mark_granted_through(19);
  const FailureVerdict v = accepted(s, request("bravo", 2, "stuck", 0, 2));
  EXPECT_EQ(v.effective_step, 20u);
  EXPECT_EQ(v.failure.satellite, "bravo");
  EXPECT_EQ(v.failure.wheel, 2);
  EXPECT_EQ(v.failure.mode, WheelFailureMode::kStuck);
  EXPECT_EQ(v.failure.request_id, 2u);
  EXPECT_TRUE(contains(v.reason, "step 20")) << v.reason;
  const auto g = s.in_range(20, 29);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].satellite, "bravo");
  EXPECT_EQ(g[0].step, 20u);
}

TEST(FailureRequests, AtTimeTakesItsStepUnlessGrantedOrBeyondTheEnd) {
  const Scenario sc = paced_scenario();
  FailureSchedule s(sc, false);
  s.mark_granted_through(59);
  EXPECT_EQ(accepted(s, at(request("alpha", 1, "off", 0, 1), 250.5)).effective_step, 251u);
  EXPECT_EQ(accepted(s, at(request("alpha", 2, "off", 0, 2), 60)).effective_step, 60u);
  EXPECT_EQ(accepted(s, at(request("alpha", 3, "off", 0, 3), 299)).effective_step, 299u);
  std::string why = rejection(s, at(request("alpha", 4, "off", 0, 4), 0));
  EXPECT_TRUE(contains(why, "in the past")) << why;
  EXPECT_TRUE(contains(why, "already granted up to step 59")) << why;
  EXPECT_EQ(accepted(s, at(request("alpha", 4, "off", 0, 5), 59.5)).effective_step, 60u);  // not granted yet
  why = rejection(s, at(request("alpha", 4, "off", 0, 6), 59));
  EXPECT_TRUE(contains(why, "already granted")) << why;
  why = rejection(s, at(request("alpha", 4, "off", 0, 7), 299.5));  // step 300 = K
  EXPECT_TRUE(contains(why, "beyond the end of the run")) << why;
  why = rejection(s, at(request("alpha", 4, "off", 0, 8), 1e30));
  EXPECT_TRUE(contains(why, "beyond the end of the run")) << why;
  why = rejection(s, at(request("alpha", 4, "off", 0, 9), -1));
  EXPECT_TRUE(contains(why, "before the start")) << why;
  why = rejection(s, at(request("alpha", 4, "off", 0, 10), std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(contains(why, "not a finite number")) << why;
  why = rejection(s, at(request("alpha", 4, "off", 0, 11), std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(contains(why, "not a finite number")) << why;
  s.mark_granted_through(299);
  why = rejection(s, request("alpha", 4, "off", 0, 12));
  EXPECT_TRUE(contains(why, "beyond the end of the run")) << why;
}

TEST(FailureRequests, SatelliteWheelAndModeAreChecked) {
  Scenario sc = paced_scenario();
  sc.satellites[3].wheels.reset();  // delta without wheels
  FailureSchedule s(sc, false);
  std::string why = rejection(s, request("echo", 1, "off", 0, 1));
  EXPECT_TRUE(contains(why, "unknown satellite 'echo'")) << why;
  EXPECT_TRUE(contains(why, "alpha, bravo, charlie, delta")) << why;
  why = rejection(s, request("delta", 1, "off", 0, 2));
  EXPECT_TRUE(contains(why, "has no wheels")) << why;
  why = rejection(s, request("alpha", 99, "off", 0, 3));
  EXPECT_TRUE(contains(why, "wheel 99")) << why;
  EXPECT_TRUE(contains(why, "1..4")) << why;
  EXPECT_TRUE(contains(rejection(s, request("alpha", 0, "off", 0, 4)), "wheel 0"));
  EXPECT_TRUE(contains(rejection(s, request("alpha", 5, "off", 0, 5)), "wheel 5"));
  why = rejection(s, request("alpha", 1, "broken", 0, 6));
  EXPECT_TRUE(contains(why, "unknown mode 'broken'")) << why;
  EXPECT_TRUE(contains(why, "torque-limit")) << why;
  EXPECT_EQ(accepted(s, request("bravo", 1, "off", 0, 7)).failure.mode, WheelFailureMode::kOff);
  EXPECT_EQ(accepted(s, request("bravo", 2, "stuck", 0, 8)).failure.mode, WheelFailureMode::kStuck);
  EXPECT_EQ(accepted(s, request("bravo", 4, "recover", 0, 9)).failure.mode, WheelFailureMode::kRecover);
}

TEST(FailureRequests, MagnitudeIsChecked) {
  const Scenario sc = paced_scenario();  // max_torque_Nm 0.01
  FailureSchedule s(sc, false);
  std::string why = rejection(s, request("alpha", 1, "friction", 0, 1));
  EXPECT_TRUE(contains(why, "friction needs a magnitude > 0")) << why;
  EXPECT_TRUE(contains(rejection(s, request("alpha", 1, "friction", -1e-3, 2)), "> 0"));
  why = rejection(s, request("alpha", 1, "torque-limit", 0, 3));
  EXPECT_TRUE(contains(why, "0 < magnitude <= the wheel's max_torque_Nm = 0.01")) << why;
  EXPECT_TRUE(contains(rejection(s, request("alpha", 1, "torque-limit", 0.011, 4)), "max_torque_Nm"));
  why = rejection(s, request("alpha", 1, "off", 0.5, 5));
  EXPECT_TRUE(contains(why, "only used by modes friction and torque-limit")) << why;
  why = rejection(s, request("alpha", 1, "friction", std::numeric_limits<double>::quiet_NaN(), 6));
  EXPECT_TRUE(contains(why, "not a finite number")) << why;
  why = rejection(s, request("alpha", 1, "torque-limit", std::numeric_limits<double>::infinity(), 7));
  EXPECT_TRUE(contains(why, "not a finite number")) << why;
  const FailureVerdict f = accepted(s, at(request("alpha", 1, "friction", 2e-3, 8), 30));
  EXPECT_EQ(f.failure.mode, WheelFailureMode::kFrictionIncrease);
  EXPECT_EQ(f.failure.magnitude_Nm, 2e-3);
  const FailureVerdict t = accepted(s, at(request("alpha", 2, "torque-limit", 0.01, 9), 30));  // = max: ok
  EXPECT_EQ(t.failure.mode, WheelFailureMode::kTorqueLimitReduction);
  EXPECT_EQ(t.failure.magnitude_Nm, 0.01);
}

TEST(FailureRequests, DuplicatesAreAnsweredOnce) {
  const Scenario sc = paced_scenario();
  FailureSchedule s(sc, false);
  EXPECT_TRUE(accepted(s, request("alpha", 1, "off", 0, 7)).accepted);
  EXPECT_FALSE(s.decide(request("alpha", 1, "off", 0, 7)));  // same requester and id: no second answer
  EXPECT_FALSE(s.decide(request("echo", 1, "off", 0, 7)));   // even when it would be rejected
  FailureRequestFields other = request("alpha", 2, "off", 0, 7);
  other.requester = "another-host-2-ef01";
  EXPECT_TRUE(accepted(s, other).accepted);  // same id, another requester: a request of its own
  EXPECT_EQ(s.in_range(0, 0).size(), 2u);
}

TEST(FailureRequests, OneFailurePerWheelAndStep) {
  Scenario sc = paced_scenario();
  sc.failures = {{40, "alpha", 1, WheelFailureMode::kOff, 0}};
  FailureSchedule s(sc, false);
  std::string why = rejection(s, at(request("alpha", 1, "stuck", 0, 1), 40));
  EXPECT_TRUE(contains(why, "already changes at step 40")) << why;
  EXPECT_TRUE(contains(why, "scenario failure")) << why;
  EXPECT_TRUE(accepted(s, at(request("alpha", 2, "stuck", 0, 2), 40)).accepted);
  why = rejection(s, at(request("alpha", 2, "off", 0, 3), 39.5));
  EXPECT_TRUE(contains(why, "request 2")) << why;
  // The scenario's failure of step 40 comes first, then the requests in the order they were accepted.
  EXPECT_TRUE(accepted(s, at(request("bravo", 3, "off", 0, 4), 40)).accepted);
  const auto g = s.in_range(40, 40);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].request_id, 0u);
  EXPECT_EQ(g[1].request_id, 2u);
  EXPECT_EQ(g[2].request_id, 4u);
}

TEST(FailureRequests, AFullStepTakesNoMore) {
  Scenario sc = paced_scenario();
  for (int i = 0; i < 64; ++i)
    sc.failures.push_back({50.5 + 0.001 * i, "alpha", 1 + i % 4, WheelFailureMode::kOff, 0});
  FailureSchedule s(sc, false);
  ASSERT_EQ(s.problem(), "");
  ASSERT_EQ(s.in_range(51, 51).size(), 64u);
  const std::string why = rejection(s, at(request("bravo", 1, "off", 0, 1), 51));
  EXPECT_TRUE(contains(why, "already holds 64 failures")) << why;
}

}  // namespace
}  // namespace cs

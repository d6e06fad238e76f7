// Bounded, seeded fuzzing of FailureSchedule (issue "Bad input, fuzzed"): random and hostile failure requests
// (NaN/inf/negative/huge magnitudes and times, wheels 0/-1/huge, unknown, empty, long and unicode satellite
// ids, unknown modes, repeated (requester, request_id), now and at, times before the granted horizon and
// beyond the end) interleaved with grants, against a model of what the schedule must do:
//   - decide never throws; a repeated (requester, request_id) gets nullopt;
//   - a rejection has a reason that names one of the problems the model sees in the request;
//   - an acceptance is valid: known satellite with wheels, wheel in range, known mode, finite magnitude in
//     range for its mode, effective step >= the first ungranted step and within the run, one failure per
//     wheel and step, at most 64 per step — and the model agrees that nothing is wrong with the request;
//   - in_range and grant_end only ever return valid, ordered failures of the range.
// Seed and case count: see scenario_fuzz_test.cpp (CS_FUZZ_SEED, CS_FUZZ_CASES, CS_FUZZ_CASE).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_common.h"
#include "scenario/scenario_loader.h"
#include "supervisor/failure_schedule.h"

namespace cs::fuzz {
namespace {

const std::string kSource = CS_SOURCE_DIR;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kMaxStep = std::numeric_limits<std::uint64_t>::max();

// Scenarios with wheels (and one without), loaded once.
const std::vector<Scenario>& bases() {
  static const std::vector<Scenario> all = [] {
    std::vector<Scenario> out;
    for (const char* f :
         {"tests/integration/failure-injection-4sat.yaml", "scenarios/wheels-survey-600km.yaml",
          "scenarios/formation-adcs-340km.yaml", "scenarios/default.yaml"}) {
      out.push_back(load_scenario(kSource + "/" + f));
    }
    return out;
  }();
  return all;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// What the schedule should make of a request, from the rules of failure_schedule.h written out again.
struct Expected {
  std::vector<std::string> problems;  // a keyword the reason must contain for each problem found
  std::uint64_t step = 0;
};

class Model {
 public:
  Model(const Scenario& sc, bool batch, const std::vector<ScheduledFailure>& initial)
      : sc_(sc), batch_(batch), steps_(sc.steps()), failures_(initial) {}

  Expected expect(const FailureRequestFields& r) const {
    Expected e;
    if (batch_) e.problems.push_back("batch");
    const SatelliteSpec* sat = sc_.find(r.sat_id);
    int n = 0;
    double max_torque = 0;
    if (sat == nullptr) {
      e.problems.push_back("unknown satellite");
    } else if (!sat->wheels) {
      e.problems.push_back("has no wheels");
    } else {
      n = sat->wheels->size();
      if (r.wheel < 1 || r.wheel > n) {
        e.problems.push_back("wheel " + std::to_string(r.wheel));
      } else {
        max_torque = sat->wheels->wheels[static_cast<std::size_t>(r.wheel - 1)].max_torque_Nm;
      }
    }
    const auto mode = parse_failure_mode(r.mode);
    if (!mode) {
      e.problems.push_back("unknown mode");
    } else if (!std::isfinite(r.magnitude)) {
      e.problems.push_back("magnitude");
    } else if (*mode == WheelFailureMode::kFrictionIncrease) {
      if (!(r.magnitude > 0)) e.problems.push_back("magnitude");
    } else if (*mode == WheelFailureMode::kTorqueLimitReduction) {
      if (!(r.magnitude > 0) || (max_torque > 0 && r.magnitude > max_torque))
        e.problems.push_back("magnitude");
    } else if (r.magnitude != 0) {
      e.problems.push_back("magnitude");
    }
    if (r.now) {
      e.step = first_ungranted_;
      if (e.step >= steps_) e.problems.push_back("now");
    } else if (!std::isfinite(r.at_t_s) || r.at_t_s < 0) {
      e.problems.push_back("time");
    } else {
      e.step = step_at_or_after(r.at_t_s, sc_.step_s);
      if (e.step >= steps_ || e.step < first_ungranted_) e.problems.push_back("time");
    }
    std::size_t at_step = 0;
    for (const auto& f : failures_) {
      if (f.step != e.step) continue;
      ++at_step;
      if (f.satellite == r.sat_id && f.wheel == r.wheel) e.problems.push_back("already changes");
    }
    if (at_step >= kMaxFailuresPerGrant) e.problems.push_back("already holds");
    return e;
  }

  // Granting through `last` means every step <= last is granted (saturating: nothing lies beyond UINT64_MAX).
  void grant_through(std::uint64_t last) {
    first_ungranted_ = std::max(first_ungranted_, last == kMaxStep ? kMaxStep : last + 1);
  }
  void add(const ScheduledFailure& f) { failures_.push_back(f); }
  std::uint64_t first_ungranted() const { return first_ungranted_; }
  std::uint64_t steps() const { return steps_; }
  std::size_t size() const { return failures_.size(); }

 private:
  const Scenario& sc_;
  bool batch_;
  std::uint64_t steps_;
  std::uint64_t first_ungranted_ = 0;
  std::vector<ScheduledFailure> failures_;
};

std::string describe(const FailureRequestFields& r) {
  std::ostringstream s;
  s.precision(17);
  s << "{requester '" << r.requester.substr(0, 40) << "' (" << r.requester.size() << " bytes), id "
    << r.request_id << ", sat '" << r.sat_id.substr(0, 40) << "' (" << r.sat_id.size() << " bytes), wheel "
    << r.wheel << ", mode '" << r.mode.substr(0, 40) << "', magnitude " << r.magnitude << ", "
    << (r.now ? std::string("now") : "at " + std::to_string(r.at_t_s)) << "}";
  return s.str();
}

// Problems with one failure the schedule hands out.
std::string invalid_failure(const Scenario& sc, const ScheduledFailure& f, std::uint64_t steps) {
  const SatelliteSpec* sat = sc.find(f.satellite);
  if (sat == nullptr || !sat->wheels) return "unknown satellite or one without wheels '" + f.satellite + "'";
  if (f.wheel < 1 || f.wheel > sat->wheels->size())
    return "wheel " + std::to_string(f.wheel) + " out of range";
  if (f.step >= steps) return "step " + std::to_string(f.step) + " beyond the run's " + std::to_string(steps);
  if (!std::isfinite(f.magnitude_Nm)) return "non-finite magnitude";
  const double max_torque = sat->wheels->wheels[static_cast<std::size_t>(f.wheel - 1)].max_torque_Nm;
  switch (f.mode) {
    case WheelFailureMode::kFrictionIncrease:
      if (!(f.magnitude_Nm > 0)) return "friction magnitude not > 0";
      break;
    case WheelFailureMode::kTorqueLimitReduction:
      if (!(f.magnitude_Nm > 0 && f.magnitude_Nm <= max_torque)) return "torque-limit magnitude out of range";
      break;
    case WheelFailureMode::kOff:
    case WheelFailureMode::kStuck:
    case WheelFailureMode::kRecover:
      if (f.magnitude_Nm != 0) return "a magnitude for a mode without one";
      break;
    default:
      return "unknown mode";
  }
  return "";
}

class RequestMaker {
 public:
  RequestMaker(const Scenario& sc, Rng& rng) : sc_(sc), rng_(rng) {}

  FailureRequestFields make(const Model& m) {
    FailureRequestFields r;
    r.requester = requester();
    r.request_id = request_id();
    const SatelliteSpec* sat = nullptr;
    r.sat_id = sat_id(sat);
    const int n = sat != nullptr && sat->wheels ? sat->wheels->size() : 4;
    r.wheel = wheel(n);
    r.mode = mode();
    const double max_torque = sat != nullptr && sat->wheels ? sat->wheels->wheels[0].max_torque_Nm : 0.2;
    const auto parsed = parse_failure_mode(r.mode);
    r.magnitude =
        (parsed && !failure_mode_uses_magnitude(*parsed) && rng_.chance(0.7)) ? 0 : magnitude(max_torque);
    r.now = rng_.chance(0.4);
    r.at_t_s = time(m);
    return r;
  }

 private:
  std::string requester() {
    static const std::vector<std::string> kPool = {"host-1-abcd",
                                                   "host-2-ef01",
                                                   "",
                                                   "\xe6\x97\xa5\xe6\x9c\xac",
                                                   std::string(10000, 'r'),
                                                   std::string("nul\0inside", 10)};
    return rng_.pick(kPool);
  }
  std::uint32_t request_id() {
    static const std::vector<std::uint32_t> kPool = {0, 1, 2, 3, 7, 0xffffffffu, 0x80000000u};
    return rng_.chance(0.5) ? rng_.pick(kPool) : static_cast<std::uint32_t>(rng_.next());
  }
  std::string sat_id(const SatelliteSpec*& sat) {
    const auto& sats = sc_.satellites;
    if (rng_.chance(0.65)) {
      sat = &sats[rng_.below(sats.size())];
      return sat->id;
    }
    const std::string known = sats[rng_.below(sats.size())].id;
    std::string upper = known;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const std::vector<std::string> hostile = {"",
                                              "nobody",
                                              upper,
                                              known.substr(0, known.size() - 1),
                                              known + " ",
                                              " " + known,
                                              known + std::string(1, '\0'),
                                              known + "\n",
                                              std::string(100000, 'x'),
                                              "\xc3\xa9" + known,
                                              "\xff\xfe",
                                              "\xe2\x80\xae" + known,
                                              "*",
                                              "%s%n"};
    return rng_.pick(hostile);
  }
  int wheel(int n) {
    if (rng_.chance(0.6)) return 1 + static_cast<int>(rng_.below(static_cast<std::size_t>(n)));
    const std::vector<int> hostile = {
        0,  -1,     n + 1, n, 1, 8, 9, std::numeric_limits<int>::max(), std::numeric_limits<int>::min(),
        -n, 1 << 30};
    return rng_.pick(hostile);
  }
  std::string mode() {
    static const std::vector<std::string> kValid = {"off", "stuck", "friction", "torque-limit", "recover"};
    static const std::vector<std::string> kHostile = {"",
                                                      "OFF",
                                                      "Off",
                                                      "broken",
                                                      "off ",
                                                      " off",
                                                      "torque_limit",
                                                      "frict",
                                                      "recover\n",
                                                      std::string("off\0x", 5),
                                                      std::string(5000, 'm'),
                                                      "\xe2\x80\x8boff",
                                                      "kOff",
                                                      "0",
                                                      "1"};
    return rng_.chance(0.75) ? rng_.pick(kValid) : rng_.pick(kHostile);
  }
  double magnitude(double max_torque) {
    const std::vector<double> hostile = {0.0,
                                         -0.0,
                                         kNaN,
                                         -kNaN,
                                         kInf,
                                         -kInf,
                                         -1,
                                         -1e-300,
                                         1e308,
                                         std::numeric_limits<double>::max(),
                                         std::numeric_limits<double>::denorm_min(),
                                         std::numeric_limits<double>::min(),
                                         max_torque,
                                         std::nextafter(max_torque, kInf),
                                         std::nextafter(max_torque, 0.0),
                                         max_torque * 2,
                                         1e-3,
                                         0.5 * max_torque};
    if (rng_.chance(0.3)) return rng_.uniform(0, 2 * max_torque);
    return rng_.pick(hostile);
  }
  double time(const Model& m) {
    const double step = sc_.step_s;
    const double k = static_cast<double>(m.steps());
    const double g = static_cast<double>(std::min<std::uint64_t>(m.first_ungranted(), m.steps() + 10));
    const std::vector<double> hostile = {kNaN,
                                         kInf,
                                         -kInf,
                                         -0.0,
                                         0.0,
                                         -1e-300,
                                         -1,
                                         std::numeric_limits<double>::denorm_min(),
                                         1e300,
                                         std::numeric_limits<double>::max(),
                                         1.8e19 * step,
                                         2e19 * step,
                                         k * step,
                                         (k - 1) * step,
                                         (k - 1) * step + 0.5 * step,
                                         (k - 1) * step + step * 1e-12,
                                         std::nextafter(k * step, 0.0),
                                         g * step,
                                         (g - 1) * step,
                                         g * step - step * 1e-12,
                                         g * step - step * 1e-6,
                                         (g + 0.5) * step,
                                         (g + 3) * step};
    if (rng_.chance(0.35)) return rng_.uniform(-0.1, 1.2) * k * step;
    return rng_.pick(hostile);
  }

  const Scenario& sc_;
  Rng& rng_;
};

struct Outcome {
  std::size_t decided = 0, accepted = 0, duplicates = 0;
};

// One case: a schedule over a base scenario (some with extra scheduled failures, another step or length)
// and 8-40 operations. Returns what went wrong (empty: nothing).
std::string run_case(Rng& rng, Outcome& out, std::string& trace) {
  Scenario sc = bases()[rng.below(bases().size())];
  if (rng.chance(0.4)) {  // other step lengths and run lengths, the rounding of times to steps
    const double step = std::vector<double>{1, 0.1, 1.0 / 3.0, 2.5, 60, 1e-3}[rng.below(6)];
    const std::uint64_t k = std::vector<std::uint64_t>{1, 2, 3, 10, 300, 5400, 1000000}[rng.below(7)];
    sc.step_s = step;
    sc.duration_s = static_cast<double>(k) * step;
    sc.failures.clear();
  }
  const std::uint64_t steps = sc.steps();
  std::vector<const SatelliteSpec*> wheeled;
  for (const auto& s : sc.satellites)
    if (s.wheels) wheeled.push_back(&s);
  if (!wheeled.empty() && rng.chance(0.3)) {  // scheduled failures, some at one step past 64
    const double at = rng.uniform(0, sc.duration_s);
    for (std::size_t i = 0, n = rng.below(80); i < n; ++i) {
      const SatelliteSpec& s = *wheeled[rng.below(wheeled.size())];
      FailureSpec f;
      f.at_s = rng.chance(0.5) ? at : rng.uniform(0, sc.duration_s);
      f.satellite = s.id;
      f.wheel = 1 + static_cast<int>(rng.below(static_cast<std::size_t>(s.wheels->size())));
      f.mode = WheelFailureMode::kOff;
      sc.failures.push_back(f);
    }
  }
  const bool batch = rng.chance(0.1);
  FailureSchedule s(sc, batch);
  {  // the scenario's schedule: a problem exactly when a failure lies beyond the run or a step holds > 64
    std::map<std::uint64_t, std::size_t> per_step;
    bool beyond = false;
    for (const auto& f : sc.failures) {
      const std::uint64_t k = failure_step(sc, f);
      beyond |= k >= steps;
      ++per_step[k];
    }
    bool crowded = false;
    for (const auto& [k, n] : per_step) crowded |= n > kMaxFailuresPerGrant;
    if (s.problem().empty() == (beyond || crowded))
      return "problem() is '" + s.problem() + "' but beyond = " + std::to_string(beyond) +
             ", crowded = " + std::to_string(crowded);
  }
  Model model(sc, batch, s.all());
  RequestMaker maker(sc, rng);
  std::set<std::pair<std::string, std::uint32_t>> answered;
  std::vector<FailureRequestFields> sent;

  for (std::size_t op = 0, n = 8 + rng.below(33); op < n; ++op) {
    const std::size_t kind = rng.below(100);
    if (kind < 15) {  // a grant: the next window, or a hostile last step
      const std::uint64_t g = model.first_ungranted();
      const std::vector<std::uint64_t> lasts = {
          g,          g + 9, g + rng.below(100), steps - 1,    steps,
          steps + 10, 0,     kMaxStep,           kMaxStep - 1, g == 0 ? 0 : g - 1};
      const std::uint64_t last = rng.pick(lasts);
      trace += "grant(" + std::to_string(last) + ") ";
      s.mark_granted_through(last);
      model.grant_through(last);
      if (s.first_ungranted_step() != model.first_ungranted()) {
        return "after mark_granted_through(" + std::to_string(last) + ") first_ungranted_step() is " +
               std::to_string(s.first_ungranted_step()) + ", expected " +
               std::to_string(model.first_ungranted());
      }
      continue;
    }
    if (kind < 22) {  // in_range and grant_end
      const std::uint64_t first = rng.chance(0.5) ? model.first_ungranted() : rng.below(steps + 5);
      const std::uint64_t span = rng.below(std::max<std::uint64_t>(2, steps / 4 + 1));
      const std::uint64_t last = rng.chance(0.1) || first > kMaxStep - span ? kMaxStep : first + span;
      trace += "in_range(" + std::to_string(first) + ", " + std::to_string(last) + ") ";
      const auto got = s.in_range(first, last);
      std::uint64_t prev = 0;
      for (const auto& f : got) {
        if (f.step < first || f.step > last)
          return "in_range returned a failure at step " + std::to_string(f.step);
        if (f.step < prev) return "in_range is not ordered by step";
        prev = f.step;
        // Scheduled failures beyond the run make problem() non-empty (checked above); the rest must be valid.
        if (const std::string why = invalid_failure(sc, f, steps); !why.empty() && s.problem().empty())
          return "in_range returned an invalid failure: " + why;
      }
      const std::uint64_t end = s.grant_end(first, last);
      if (end < first || end > last)
        return "grant_end(" + std::to_string(first) + ", " + std::to_string(last) +
               ") = " + std::to_string(end) + " outside the range";
      if (end > first && s.in_range(first, end).size() > kMaxFailuresPerGrant)
        return "grant_end gives a grant of more than 64 failures";
      continue;
    }
    FailureRequestFields r;
    if (kind < 32 && !sent.empty()) {  // the same (requester, request_id), maybe with other fields
      r = rng.chance(0.5) ? sent[rng.below(sent.size())] : maker.make(model);
      const FailureRequestFields& old = sent[rng.below(sent.size())];
      r.requester = old.requester;
      r.request_id = old.request_id;
    } else {
      r = maker.make(model);
    }
    trace += "decide" + describe(r) + " ";
    const Expected e = model.expect(r);
    std::optional<FailureVerdict> v;
    try {
      v = s.decide(r);
    } catch (const std::exception& ex) {
      return std::string("decide threw: ") + ex.what();
    } catch (...) {
      return "decide threw a non-std exception";
    }
    sent.push_back(r);
    const bool repeated = !answered.insert({r.requester, r.request_id}).second;
    if (repeated) {
      ++out.duplicates;
      if (v) return "a repeated (requester, request_id) got an answer: " + v->reason;
      continue;
    }
    if (!v) return "a new (requester, request_id) got no answer";
    ++out.decided;
    if (v->reason.empty())
      return std::string(v->accepted ? "accepted" : "rejected") + " with an empty reason";
    if (!v->accepted) {
      if (e.problems.empty()) return "rejected a valid request: " + v->reason;
      bool named = false;
      for (const auto& p : e.problems) named |= contains(v->reason, p);
      if (!named) {
        std::string list;
        for (const auto& p : e.problems) list += "'" + p + "' ";
        return "the reason '" + v->reason.substr(0, 300) + "' names none of the problems " + list;
      }
      continue;
    }
    ++out.accepted;
    if (!e.problems.empty()) return "accepted a request with problem '" + e.problems[0] + "': " + v->reason;
    const ScheduledFailure& f = v->failure;
    if (const std::string why = invalid_failure(sc, f, steps); !why.empty())
      return "accepted an invalid failure: " + why;
    if (f.satellite != r.sat_id || f.wheel != r.wheel || f.request_id != r.request_id ||
        f.mode != *parse_failure_mode(r.mode))
      return "the accepted failure is not the request";
    if (f.step != e.step || v->effective_step != f.step)
      return "effective step " + std::to_string(v->effective_step) + ", expected " + std::to_string(e.step);
    if (f.step < model.first_ungranted()) return "accepted at an already granted step";
    if (failure_mode_uses_magnitude(f.mode) ? f.magnitude_Nm != r.magnitude : f.magnitude_Nm != 0)
      return "the accepted magnitude is not the request's";
    model.add(f);
  }
  if (s.all().size() != model.size())
    return "the schedule holds " + std::to_string(s.all().size()) + " failures, the model " +
           std::to_string(model.size());
  return "";
}

TEST(FailureRequestFuzz, DecideNeverAcceptsInvalidRequestsAndExplainsRejections) {
  const std::uint64_t seed = base_seed();
  const std::uint64_t default_cases = 2500;
  std::cout << "[ fuzz     ] FailureRequests: seed " << seed << " (CS_FUZZ_SEED), "
            << case_count(default_cases) << " cases (CS_FUZZ_CASES)" << std::endl;
  bases();  // loaded outside the timed cases
  CaseGuard guard;
  Outcome out;
  std::size_t failures = 0;
  for (const std::uint64_t i : case_indices(default_cases)) {
    Rng rng(case_seed(seed, 3, i));
    std::ostringstream note;
    note << "FailureRequests: seed " << seed << ", case " << i << "\nrerun: CS_FUZZ_SEED=" << seed
         << " CS_FUZZ_CASE=" << i << " fuzz_tests --gtest_filter='*FailureRequestFuzz*'";
    guard.begin_case(note.str());
    std::string trace;
    const double t0 = thread_cpu_seconds();
    std::string problem = run_case(rng, out, trace);
    const double seconds = thread_cpu_seconds() - t0;
    guard.end_case();
    if (problem.empty() && seconds > kCaseLimitS)
      problem = "took " + std::to_string(seconds) + " s of CPU time";
    if (problem.empty()) continue;
    if (++failures <= 10) {
      if (trace.size() > 4000) trace = "..." + trace.substr(trace.size() - 4000);
      ADD_FAILURE() << note.str() << "\n" << problem << "\noperations: " << trace;
    }
  }
  std::cout << "[ fuzz     ] FailureRequests: " << out.decided << " requests decided, " << out.accepted
            << " accepted, " << out.duplicates << " repeats answered nullopt, " << failures << " failed cases"
            << std::endl;
  EXPECT_EQ(failures, 0u);
  EXPECT_GT(out.accepted, 100u);  // the generator reaches the accepting paths too
}

}  // namespace
}  // namespace cs::fuzz

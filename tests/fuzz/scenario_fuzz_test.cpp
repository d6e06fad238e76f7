// Bounded, seeded fuzzing of the scenario loader (issue "Bad input, fuzzed"). Every case starts from a
// shipped scenario (scenarios/*.yaml, the test scenarios under tests/, a few derived ones), applies 1-4
// structured mutations (scenario_mutator.h), writes the result to a temporary file and calls load_scenario —
// the one validation `constellation validate` and `run` do. A case passes when the loader either
//   - returns a scenario that satisfies the invariants of scenario_invariants.h (finite values, at least one
//     satellite, unique ids, failures at steps of the run, finite initial states), or
//   - throws cs::ScenarioError whose what() names the temporary file and a line (1-based, within the file)
//     and column of it, and says something after the key.
// Any other exception, a crash, or a case slower than 2 s fails. Rejections without a line exist only for
// files that cannot be read (missing, a directory: tests/scenario checks those), which the fuzzer never
// writes; an empty document is reported at 1:1, so every fuzzed rejection must carry a line.
//
// Seed policy (fuzz_common.h): the base seed is fixed (CS_FUZZ_SEED overrides it, "random" draws one) and is
// printed; each case derives its own seed from it, so a failing case is rerun alone with
//   CS_FUZZ_SEED=<seed> CS_FUZZ_CASE=<case> fuzz_tests --gtest_filter=<test>
// and its input is also kept as failure-seed<S>-case<I>.yaml in the printed folder.
// CS_FUZZ_CASES=N runs N cases per test (defaults: 6500 + 1000 here, 2500 in failure_request_fuzz_test.cpp).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_common.h"
#include "scenario/scenario_loader.h"
#include "scenario_invariants.h"
#include "scenario_mutator.h"

namespace cs::fuzz {
namespace {

const std::string kSource = CS_SOURCE_DIR;
constexpr std::size_t kMaxReportedFailures = 10;

// A satellite with what the shipped scenarios lack: custom wheel axes, flexible modes, observer gains,
// sensors with biases, a scan, HCW and ECI placements, scheduled failures of every mode.
const char* const kRichScenario = R"(name: rich
epoch: 2012-01-01T00:00:00.5Z
step_s: 0.5
duration_s: 100
constants: {mu_m3_s2: 3.986004418e14, j2: 1.0826e-3, r_e_m: 6.378e6, earth_rotation_rad_s: 7.2921159e-5}
environment:
  atmosphere: {model: constant, density_kg_m3: 1e-11, corotating: false}
  magnetic_field: {model: tilted-dipole, g10_nT: -29350, g11_nT: -1410, h11_nT: 4545}
  space_weather: {f107: 120, f107_avg: 130, kp: 2, kp_3h: 4}
  shadow: cylindrical
integrator: {method: dormand-prince-5-4, rtol: 1e-9, atol_position_m: 1e-4, atol_velocity_m_s: 1e-7, max_step_s: 10}
recording: {enabled: true, compression: lz4, chunk_size_kib: 64, chunk_max_wall_s: 0.5}
satellites:
  - id: a
    mass_kg: 250
    aero:
      epsilon: 0.2
      eta: 0.05
      body_cd: 2.1
      body_area_m2: 0.5
      body_center_of_pressure_m: [0.01, 0, 0]
      plates:
        - {normal_body: [0, 1, 0], area_m2: 1, center_of_pressure_m: [0, 0.5, 0]}
    attitude: {q_body_to_lvlh: [0.9, 0.1, 0, 0]}
    orbit:
      elements: {a_m: 6971e3, e: 0.001, i_deg: 97.8, raan_deg: 10, argp_deg: 20, true_anomaly_deg: 30}
    inertia_kg_m2: [[38, 0.1, 0], [0.1, 47, 0], [0, 0, 51]]
    flexible_modes:
      - {modal_inertia_kg_m2: 5, frequency_hz: 0.5, damping_ratio: 0.01, coupling_kg_m2: [0, 1, 0]}
    wheels:
      layout: custom
      axes_body: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]
      rotor_inertia_kg_m2: [0.02, 0.02, 0.02, 0.01]
      max_torque_Nm: 0.2
      max_momentum_Nms: [10, 10, 10, 5]
      dry_friction_Nm: 2e-4
      viscous_friction_Nms: 1e-6
      initial_speed_rad_s: [0, 10, -10, 0]
    magnetorquers: {max_dipole_Am2: 100}
    sensors:
      star_tracker: {period_s: 0.25, noise_rad: 1e-5, bias_rad: [1e-6, 0, 0]}
      gyro: {noise_rad_s: 1e-6, bias_rad_s: 1e-7}
      wheel_speed: {period_s: 0.1, noise_rad_s: 0.01}
      magnetometer: {noise_T: 1e-7}
    adcs:
      period_s: 1
      magnetic_period_s: 2
      distribution: {rho: 0.4, phi_rho_1_s: 0.02, mu_rho_1_s: 0.2}
      attitude_law: {b: 0, c: -7, k_1_s2: 0.01, p: 8, filter_time_constant_s: 1, rate_damping_1_s: 0.1, integral_limit: 1e-3}
      friction_observer: {g1: 0.5, g2_1_s: -0.5}
      unloading: {dump_impulse_Nms: 0.001}
      guidance:
        mode: scan
        max_rate_deg_s: 1
        max_accel_deg_s2: 0.1
        segments:
          - {start_s: 10, duration_s: 20, euler_lvlh_deg: [5, 0, 0], rate_deg_s: [0.01, 0, 0]}
          - {start_s: 40, duration_s: 20, euler_lvlh_deg: [-5, 0, 0]}
      failure_detection: observer
  - id: b
    mass_kg: 20
    orbit:
      hcw: {chief: c, c_m: [0, 0, 100, 0, 50, 0]}
  - id: c
    mass_kg: 20
    orbit:
      eci: {r_m: [7000e3, 0, 0], v_m_s: [0, 7546.053290107541, 0]}
failures:
  - {at_s: 5, satellite: a, wheel: 1, mode: off}
  - {at_s: 5.5, satellite: a, wheel: 2, mode: stuck}
  - {at_s: 20, satellite: a, wheel: 3, mode: friction, magnitude_Nm: 1e-3}
  - {at_s: 30, satellite: a, wheel: 4, mode: torque-limit, magnitude_Nm: 0.1}
  - {at_s: 99.5, satellite: a, wheel: 1, mode: recover}
)";

struct Seed {
  std::string name;
  std::string text;
};

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every scenario of the repository, plus derived ones (the commented-out failures switched on, the rich one).
const std::vector<Seed>& seeds() {
  static const std::vector<Seed> all = [] {
    std::vector<Seed> out;
    for (const char* dir : {"scenarios", "tests/integration", "tests/scenario/data"}) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(kSource + "/" + dir)) {
        if (e.path().extension() == ".yaml") files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());  // directory order is not deterministic
      for (const auto& f : files)
        out.push_back({std::string(dir) + "/" + f.filename().string(), read_text(f)});
    }
    for (const Seed& s : std::vector<Seed>(out)) {
      if (s.text.find("\n# failures:\n") == std::string::npos) continue;
      std::string t = s.text;
      t.replace(t.find("\n# failures:\n"), 13, "\nfailures:\n");
      for (std::size_t p; (p = t.find("\n#   - {")) != std::string::npos;) t.replace(p, 8, "\n  - {");
      out.push_back({s.name + " (failures on)", t});
    }
    out.push_back({"rich (inline)", kRichScenario});
    // Paths to data (relative to the scenario: absolute here, the fuzzed copies live in a temporary folder).
    const std::string data = kSource + "/common/models/data";
    out.push_back({"paths (inline)",
                   "name: paths\nepoch: 2025-01-01T00:00:00Z\nstep_s: 10\nduration_s: 600\n"
                   "environment:\n  data_dir: " +
                       data +
                       "\n  atmosphere: {model: gost}\n"
                       "  magnetic_field: {model: igrf, degree: 10}\n"
                       "  space_weather: {table: " +
                       data +
                       "/atmosphere_exponential.md}\n"
                       "satellites:\n  - id: s\n    mass_kg: 1\n"
                       "    orbit: {elements: {altitude_m: 500e3}}\n"});
    return out;
  }();
  return all;
}

std::vector<std::string> all_keys() {
  std::set<std::string> keys;
  for (const Seed& s : seeds()) {
    const Tokens tok = scan_tokens(s.text);
    for (const Span& k : tok.keys) keys.insert(s.text.substr(k.begin, k.end - k.begin));
  }
  return {keys.begin(), keys.end()};
}

std::vector<std::string> donor_lines() {
  std::vector<std::string> out;
  for (const Seed& s : seeds()) {
    for (const std::string& l : split_lines(s.text)) {
      const std::size_t c = l.find_first_not_of(' ');
      if (c != std::string::npos && l[c] != '#' && l[c] != '\n') out.push_back(l);
    }
  }
  return out;
}

std::size_t count_lines(const std::string& t) {
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n')) +
         (t.empty() || t.back() == '\n' ? 0 : 1);
}

// Loads the file; empty when the outcome meets the criteria, else what is wrong.
std::string judge(const std::string& path, const std::string& text, double& seconds, bool& accepted) {
  accepted = false;
  const double t0 = thread_cpu_seconds();
  std::string problem;
  try {
    const Scenario sc = load_scenario(path);
    accepted = true;
    const Problems p = scenario_invariants(sc);
    if (!p.empty()) problem = "accepted a scenario that breaks invariants:\n" + p.text();
  } catch (const ScenarioError& e) {
    const Problems p = rejection_problems(e, path, count_lines(text));
    if (!p.empty())
      problem = "unclear rejection '" + std::string(e.what()).substr(0, 300) + "':\n" + p.text();
  } catch (const std::exception& e) {
    problem = std::string("threw ") + typeid(e).name() + " (not cs::ScenarioError): " + e.what();
  } catch (...) {
    problem = "threw something that is not a std::exception";
  }
  seconds = thread_cpu_seconds() - t0;
  if (problem.empty() && seconds > kCaseLimitS)
    problem = "took " + std::to_string(seconds) + " s of CPU time";
  return problem;
}

struct Stats {
  std::size_t cases = 0, accepted = 0, failures = 0;
  double slowest_s = 0;
  std::uint64_t slowest_case = 0;
  std::map<std::string, std::pair<std::size_t, double>> by_kind;  // cases and seconds per seed or kind
};

// Runs the cases of one test: `make` builds the input of a case from its own Rng.
template <class Make>
Stats run_cases(const std::string& test, std::uint64_t salt, std::uint64_t default_cases, Make make) {
  const std::uint64_t seed = base_seed();
  TempDir dir(test);
  std::cout << "[ fuzz     ] " << test << ": seed " << seed << " (CS_FUZZ_SEED), "
            << case_count(default_cases) << " cases (CS_FUZZ_CASES), inputs in " << dir.path().string()
            << std::endl;
  CaseGuard guard;
  Stats st;
  for (const std::uint64_t i : case_indices(default_cases)) {
    Rng rng(case_seed(seed, salt, i));
    std::string ops;
    const std::string text = make(rng, ops);
    const std::string path = (dir.path() / ("case-" + std::to_string(i) + ".yaml")).string();
    write_file(path, text);
    std::ostringstream note;
    note << test << ": seed " << seed << ", case " << i << " (" << ops << "), input " << path
         << "\nrerun: CS_FUZZ_SEED=" << seed << " CS_FUZZ_CASE=" << i << " fuzz_tests --gtest_filter='*"
         << test << "*'";
    guard.begin_case(note.str());
    double seconds = 0;
    bool accepted = false;
    const std::string problem = judge(path, text, seconds, accepted);
    guard.end_case();
    ++st.cases;
    auto& kind = st.by_kind[ops.substr(0, ops.find(':'))];
    ++kind.first;
    kind.second += seconds;
    st.accepted += accepted ? 1 : 0;
    if (seconds > st.slowest_s) {
      st.slowest_s = seconds;
      st.slowest_case = i;
    }
    if (problem.empty()) {
      std::filesystem::remove(path);
      continue;
    }
    ++st.failures;
    dir.keep();
    const std::string kept =
        (dir.path() / ("failure-seed" + std::to_string(seed) + "-case" + std::to_string(i) + ".yaml"))
            .string();
    std::filesystem::rename(path, kept);
    if (st.failures <= kMaxReportedFailures) {
      ADD_FAILURE() << note.str() << "\ninput kept as " << kept << "\n" << problem;
    }
  }
  std::cout << "[ fuzz     ] " << test << ": " << st.cases << " cases, " << st.accepted << " accepted, "
            << st.failures << " failed; slowest case " << st.slowest_case << " took " << st.slowest_s
            << " s (CPU)" << std::endl;
  for (const auto& [kind, n_s] : st.by_kind) {
    std::cout << "[ fuzz     ]   " << kind << ": " << n_s.first << " cases, " << n_s.second << " s"
              << std::endl;
  }
  return st;
}

TEST(ScenarioFuzz, EverySeedLoads) {
  for (const Seed& s : seeds()) {
    if (s.name.find("/bad_") != std::string::npos) {  // tests/scenario/data/bad_*: rejected on purpose
      EXPECT_THROW(load_scenario_text(s.text, s.name), ScenarioError) << s.name;
      continue;
    }
    try {
      const Problems p = scenario_invariants(load_scenario_text(s.text, s.name));
      EXPECT_TRUE(p.empty()) << s.name << "\n" << p.text();
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << s.name << ": " << e.what();
    }
  }
  EXPECT_GE(seeds().size(), 10u);
}

// The main loop: 1-4 mutations of a seed.
TEST(ScenarioFuzz, MutatedScenariosLoadOrFailClearly) {
  const ScenarioMutator mutator(all_keys(), donor_lines());
  const Stats st = run_cases("MutatedScenarios", 1, 6500, [&](Rng& rng, std::string& ops) {
    const Seed& s = rng.pick(seeds());
    std::string text = s.text;
    ops = s.name + ": ";
    std::string log;
    for (std::size_t n = 1 + rng.below(4); n > 0; --n) mutator.mutate(text, rng, log);
    ops += log;
    return text;
  });
  EXPECT_EQ(st.failures, 0u);
}

// Whole documents of hostile shape: alias bombs, deep nesting, huge flat collections, a valid head with a
// hostile `satellites` or `failures` value, binary noise.
TEST(ScenarioFuzz, HostileDocumentsFailClearly) {
  const ScenarioMutator mutator(all_keys(), donor_lines());
  const std::string head = "name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: 1\nduration_s: 10\n";
  const Stats st = run_cases("HostileDocuments", 2, 1000, [&](Rng& rng, std::string& ops) {
    std::string text;
    switch (rng.below(7)) {
      case 0:
        ops = "alias bomb at the root";
        text = "bomb: " + alias_bomb(9, 10, "a") + "\n" + head;
        break;
      case 1: {
        ops = "alias bomb as satellites";
        const std::size_t levels = 2 + rng.below(9), width = 2 + rng.below(10);
        text = head + "satellites: " + alias_bomb(levels, width, "s") + "\n";
        break;
      }
      case 2: {
        ops = "aliased satellite items";
        text = head + "satellites:\n  - &s {id: a, mass_kg: 1, orbit: {elements: {altitude_m: 4e5}}}\n";
        for (std::size_t i = 0, n = rng.below(1000); i < n; ++i) text += "  - *s\n";
        break;
      }
      case 3: {
        ops = "deep nesting";
        const std::size_t depth =
            rng.chance(0.05) ? 100000 : std::vector<std::size_t>{100, 1999, 2000, 2001, 10000}[rng.below(5)];
        text = rng.chance(0.5) ? head + "satellites: " + nested("[", "", "]", depth) + "\n"
                               : nested("{a: ", "1", "}", depth) + "\n";
        break;
      }
      case 4: {
        ops = "huge flat satellites list";
        text = head + "satellites:\n";
        for (std::size_t i = 0, n = 1 + rng.below(600); i < n; ++i) {
          text += "  - {id: s" + std::to_string(i % 500) +
                  ", mass_kg: 1, orbit: {elements: {altitude_m: 4e5}}}\n";
        }
        break;
      }
      case 5: {
        ops = "hostile values in a valid head";
        text = head + "satellites:\n  - {id: a, mass_kg: " + mutator.hostile(rng) +
               ", orbit: {elements: {altitude_m: " + mutator.hostile(rng) +
               "}}}\nfailures: " + mutator.hostile(rng) + "\n";
        break;
      }
      default: {
        ops = "random bytes";
        text.resize(rng.below(4096));
        for (char& c : text) c = static_cast<char>(rng.below(256));
        break;
      }
    }
    return text;
  });
  EXPECT_EQ(st.failures, 0u);
}

}  // namespace
}  // namespace cs::fuzz

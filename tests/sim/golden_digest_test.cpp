// Pinned state digests of every shipped scenario (and the failure-injection scenario of the integration
// tests), propagated by the single-process reference over a shortened duration. A restructuring must leave
// them bit-identical; a change of the physics changes them on purpose, and then this table is updated in
// the same commit with the reason. The distributed run equals the reference bit for bit (integration tests),
// so these pin the distributed digests too.
//
// To print the current digests: CS_PRINT_GOLDEN_DIGESTS=1 build/release/bin/sim_tests
//   --gtest_filter='GoldenDigest*'
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"

namespace cs {
namespace {

struct GoldenCase {
  const char* file;    // relative to the source tree
  double duration_s;   // shortened: long enough to pass the first ADCS periods, failures and controller steps
  const char* digest;  // state_digest of run_single_process(kLockStep) with a sample per step (window 1)
  // The same with the default windowed sampling (run.environment_window_steps = 10, docs/architecture.md
  // "Coupling"): equal to the above for satellites whose only sampled input is the density (the scale-height
  // correction cancels the prediction's error below the last bit); different, by the field at a predicted
  // position a millimetre off, for satellites with magnetometers and magnetorquers.
  const char* digest_windowed;
  const char* extra_yaml = "";  // appended to the file (e.g. a failures: block)
};

// Test names say which case failed; the parameter itself prints as its file.
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.file << " over " << c.duration_s << " s"; }

class GoldenDigest : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(GoldenDigest, SingleProcessDigestIsPinned) {
  const GoldenCase& c = GetParam();
  ScenarioOverrides o;
  o.duration_s = c.duration_s;
  const std::string path = std::string(CS_SOURCE_DIR) + "/" + c.file;
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf() << "\n" << c.extra_yaml;
  Scenario sc = load_scenario_text(text.str(), path, o);
  ASSERT_EQ(sc.run.environment_window_steps, 10) << "the shipped scenarios keep the default window";
  const SingleProcessResult windowed = run_single_process(sc, CouplingMode::kLockStep);
  sc.run.environment_window_steps = 1;
  const SingleProcessResult r = run_single_process(sc, CouplingMode::kLockStep);
  if (std::getenv("CS_PRINT_GOLDEN_DIGESTS"))
    std::cout << "{\"" << c.file << "\", " << c.duration_s << ", \"" << r.state_digest << "\", \""
              << windowed.state_digest << "\"}" << (*c.extra_yaml ? " (with extra YAML)" : "") << "\n";
  EXPECT_EQ(r.state_digest, c.digest) << c.file << " over " << c.duration_s << " s";
  EXPECT_EQ(windowed.state_digest, c.digest_windowed) << c.file << " over " << c.duration_s << " s, windowed";
}

// clang-format off
const GoldenCase kGolden[] = {
    {"scenarios/default.yaml", 5400, "f5cff5f122da2258572fa128f0c66454e46a83ef79ed498e3c429b0708d170a7",
     "f5cff5f122da2258572fa128f0c66454e46a83ef79ed498e3c429b0708d170a7"},
    {"scenarios/aero-pair-340km.yaml", 5400, "3a14e3b1d74a9f0edac36dac13c44b7e8dffbddd8aea8d8528ee1b27b727b69a",
     "3a14e3b1d74a9f0edac36dac13c44b7e8dffbddd8aea8d8528ee1b27b727b69a"},
    {"scenarios/aero-full-340km.yaml", 5400, "296fe620d5fd3f3bf3f519b8bd08ecff7e80dd5334f0645550159ae01dfcabea",
     "296fe620d5fd3f3bf3f519b8bd08ecff7e80dd5334f0645550159ae01dfcabea"},
    {"scenarios/constellation-16.yaml", 600, "e7f84d57d09303c1a1625928f620834d53154646bde293104425f649192b2839",
     "e7f84d57d09303c1a1625928f620834d53154646bde293104425f649192b2839"},
    {"scenarios/formation-linear-340km.yaml", 6000, "71da193c44214bd702345dbc95b2a866cdb0be25a15429b4fa50949b9fd152d4",
     "71da193c44214bd702345dbc95b2a866cdb0be25a15429b4fa50949b9fd152d4"},
    {"scenarios/formation-full-340km.yaml", 6000, "7acd3c44b508f7b301db4d9ca65d305489e77eaee263825c6cd0df193d8f0c08",
     "7acd3c44b508f7b301db4d9ca65d305489e77eaee263825c6cd0df193d8f0c08"},
    {"scenarios/formation-adcs-340km.yaml", 1200, "180c97b6c9845c0b16eea15656c47bc8c0847ca713b8a4f7ee60b9b338a6c0a3",
     "6bd25783c78df8ccf56de065593356c86e20d4f2d38de4a2a8636d0b86019ba5"},
    {"scenarios/formation-4-deputies-340km.yaml", 6000, "c1ba3afc9f3cfa64be1550a97ef690a9c74136726a8798bb430c6be370741a79",
     "c1ba3afc9f3cfa64be1550a97ef690a9c74136726a8798bb430c6be370741a79"},
    {"scenarios/wheels-survey-600km.yaml", 3000, "3d00fd4c22d10e123e43c5dcc0f51b3a137ac8791124a0f82f1992d63bff9c9b",
     "5b45a793f5d056a94dc9e88e2eac61348c2bd11e39a662f34f762d7bcc0e1835"},
    {"scenarios/wheels-survey-slow-600km.yaml", 1500, "941ca9690b9b3e0d4ff6ab354acbab874d57b7842f8b57aa63a8c81d5b5647ca",
     "216c3711866141a10a62b71e1fcf015c06f6fbc9b98c65943e1dedb617fc9a2f"},
    {"tests/integration/failure-injection-4sat.yaml", 300, "e92d60e9a8135b2a2aa426d1a4d6292a95ac692ebd8c9e0f37fa6160e6da5e98",
     "b8d1034e424ce5f4f3e01de3b72c20ac3f841809587819d9a7813c02236ffb2f"},
    {"scenarios/wheels-survey-600km.yaml", 3000, "84b4bcbb700f2faeded756ddf620ac99b29519b0d6881748093991a535905fba",
     "01582487d51fd84b8f819dedcb26ec4fd19fe76a6d9096ae077bcdde651a0935",
     "failures:\n"
     "  - {at_s: 1300, satellite: survey, wheel: 1, mode: off}\n"
     "  - {at_s: 1300, satellite: survey, wheel: 3, mode: stuck}\n"
     "  - {at_s: 2500, satellite: survey, wheel: 1, mode: recover}\n"
     "  - {at_s: 2600, satellite: survey, wheel: 2, mode: friction, magnitude_Nm: 1e-3}\n"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, GoldenDigest, ::testing::ValuesIn(kGolden),
                         [](const ::testing::TestParamInfo<GoldenCase>& i) {
                           std::string n = i.param.file;
                           n = n.substr(n.rfind('/') + 1);
                           n = n.substr(0, n.find('.'));
                           if (*i.param.extra_yaml) n += "_with_failures";
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace cs

// One test per kind of bad scenario input: each asserts the file, line, column, key and message of the error.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "scenario/scenario_loader.h"

namespace cs {
namespace {

const std::string kSource = CS_SOURCE_DIR;

// Lines 1-5; the satellites list starts on line 6.
const std::string kHead =
    "name: t\n"
    "epoch: 2012-01-01T00:00:00Z\n"
    "step_s: 1\n"
    "duration_s: 10\n"
    "satellites:\n";

// A valid satellite for lines 6-9 (id at column 5).
const std::string kSatA =
    "  - id: a\n"
    "    mass_kg: 26\n"
    "    orbit:\n"
    "      elements: {altitude_m: 340e3, i_deg: 51.7}\n";

struct Caught {
  bool thrown = false;
  std::string file, key, what;
  int line = -1, column = -1;
};

Caught load_error(const std::string& yaml, const ScenarioOverrides& overrides = {}) {
  Caught c;
  try {
    load_scenario_text(yaml, "inline.yaml", overrides);
  } catch (const ScenarioError& e) {
    c = Caught{true, e.file(), e.key(), e.what(), e.line(), e.column()};
  }
  return c;
}

Caught load_file_error(const std::string& path) {
  Caught c;
  try {
    load_scenario(path);
  } catch (const ScenarioError& e) {
    c = Caught{true, e.file(), e.key(), e.what(), e.line(), e.column()};
  }
  return c;
}

#define EXPECT_SCENARIO_ERROR(c, file_, line_, column_, key_) \
  do {                                                        \
    ASSERT_TRUE((c).thrown) << "no ScenarioError was thrown"; \
    EXPECT_EQ((c).file, file_) << (c).what;                   \
    EXPECT_EQ((c).line, line_) << (c).what;                   \
    EXPECT_EQ((c).column, column_) << (c).what;               \
    EXPECT_EQ((c).key, key_) << (c).what;                     \
  } while (0)

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(ScenarioErrors, ValidBaseLoads) { EXPECT_NO_THROW(load_scenario_text(kHead + kSatA, "inline.yaml")); }

TEST(ScenarioErrors, YamlSyntaxErrorUsesParserMark) {
  const Caught c = load_error("name: t\nepoch: a: b\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 2, 9, "");
  EXPECT_EQ(c.what, "inline.yaml:2:9: key '': YAML syntax error: illegal map value");
}

TEST(ScenarioErrors, UnknownKeyListsAllowedKeys) {
  const Caught c = load_error(kHead + kSatA + "no_such_key_check: 1\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 1, "no_such_key_check");
  EXPECT_EQ(c.what,
            "inline.yaml:10:1: key 'no_such_key_check': unknown key (allowed here: name, epoch, step_s, "
            "duration_s, constants, environment, integrator, run, security, recording, failures, satellites, "
            "formation)");
}

TEST(ScenarioErrors, UnknownKeySuggestsClosest) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mas_kg: 26\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 7, 5, "satellites[0].mas_kg");
  EXPECT_EQ(c.what,
            "inline.yaml:7:5: key 'satellites[0].mas_kg': unknown key, did you mean 'mass_kg'? (allowed "
            "here: id, mass_kg, aero, attitude, orbit, inertia_kg_m2, wheels, magnetorquers, sensors, adcs, "
            "flexible_modes)");
}

TEST(ScenarioErrors, UnknownKeyInFlowMapping) {
  const Caught c =
      load_error(kHead + kSatA + "environment: {atmosphere: {model: constant, densty_kg_m3: 1e-11}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 45, "environment.atmosphere.densty_kg_m3");
  EXPECT_CONTAINS(c.what, "did you mean 'density_kg_m3'?");
}

TEST(ScenarioErrors, DuplicateMappingKeyReportsTheSecond) {
  const Caught c = load_error(
      "name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: 1\nstep_s: 2\nduration_s: 10\n"
      "satellites:\n" +
      kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 4, 1, "step_s");
  EXPECT_EQ(c.what, "inline.yaml:4:1: key 'step_s': duplicate key; it was already given at line 3, column 1");
}

TEST(ScenarioErrors, DuplicateKeyInsideSatellite) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n"
                              "    mass_kg: 27\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 9, 5, "satellites[0].mass_kg");
  EXPECT_CONTAINS(c.what, "duplicate key; it was already given at line 7, column 5");
}

TEST(ScenarioErrors, WrongTypeNumber) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: heavy\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 7, 14, "satellites[0].mass_kg");
  EXPECT_EQ(c.what, "inline.yaml:7:14: key 'satellites[0].mass_kg': expected a number > 0, got 'heavy'");
}

TEST(ScenarioErrors, WrongTypeQuotedNumber) {
  const Caught c = load_error(
      "name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: \"1\"\nduration_s: 10\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 3, 9, "step_s");
  EXPECT_EQ(c.what,
            "inline.yaml:3:9: key 'step_s': expected a number > 0, got the quoted string '1' (write numbers "
            "without quotes)");
}

TEST(ScenarioErrors, WrongTypeString) {
  const Caught c = load_error(
      "name: [a, b]\nepoch: 2012-01-01T00:00:00Z\nstep_s: 1\nduration_s: 10\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 1, 7, "name");
  EXPECT_EQ(c.what, "inline.yaml:1:7: key 'name': expected a string, got a list of 2 items");
}

TEST(ScenarioErrors, WrongTypeBool) {
  const Caught c = load_error(kHead + kSatA +
                              "environment:\n"
                              "  gravity:\n"
                              "    j2: yes please\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 12, 9, "environment.gravity.j2");
  EXPECT_EQ(
      c.what,
      "inline.yaml:12:9: key 'environment.gravity.j2': expected a bool (true or false), got 'yes please'");
}

TEST(ScenarioErrors, WrongTypeListOf3Numbers) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      eci:\n"
                              "        r_m: [7000e3, 0]\n"
                              "        v_m_s: [0, 7546, 0]\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 14, "satellites[0].orbit.eci.r_m");
  EXPECT_CONTAINS(c.what, "expected a list of 3 numbers, got a list of 2 items");
}

TEST(ScenarioErrors, WrongTypeListElement) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      eci:\n"
                              "        r_m: [7000e3, zero, 0]\n"
                              "        v_m_s: [0, 7546, 0]\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 23, "satellites[0].orbit.eci.r_m[1]");
  EXPECT_CONTAINS(c.what, "expected a number, got 'zero'");
}

TEST(ScenarioErrors, WrongTypeMapping) {
  const Caught c = load_error(kHead + kSatA + "run: fast\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 6, "run");
  EXPECT_CONTAINS(c.what, "expected a mapping (key: value lines), got 'fast'");
}

TEST(ScenarioErrors, EmptyValuePointsAtItsKey) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg:\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 7, 5, "satellites[0].mass_kg");
  EXPECT_CONTAINS(c.what, "expected a number > 0, got nothing (an empty value)");
}

TEST(ScenarioErrors, NonScalarKey) {
  const Caught c = load_error(kHead + kSatA + "? [a, b]\n: 1\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 3, "");
  EXPECT_CONTAINS(c.what, "expected a key name, got a list of 2 items");
}

TEST(ScenarioErrors, MissingRequiredTopLevelKeyPointsAtTheRoot) {
  const Caught c = load_error("name: t\nstep_s: 1\nduration_s: 10\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 1, 1, "epoch");
  EXPECT_EQ(c.what, "inline.yaml:1:1: key 'epoch': missing required key 'epoch' in this mapping");
}

TEST(ScenarioErrors, MissingRequiredSatelliteKeyPointsAtItsMapping) {
  const Caught c = load_error(kHead + kSatA +
                              "  - id: b\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 5, "satellites[1].mass_kg");
  EXPECT_EQ(c.what,
            "inline.yaml:10:5: key 'satellites[1].mass_kg': missing required key 'mass_kg' in this mapping");
}

TEST(ScenarioErrors, MissingOrbit) {
  const Caught c = load_error(kHead + "  - id: a\n    mass_kg: 26\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 6, 5, "satellites[0].orbit");
}

TEST(ScenarioErrors, MissingPlateArea) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    aero:\n"
                              "      plates:\n"
                              "        - normal_body: [0, 1, 0]\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 11, "satellites[0].aero.plates[0].area_m2");
}

TEST(ScenarioErrors, OutOfRangeEccentricity) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      elements:\n"
                              "        a_m: 7000e3\n"
                              "        e: 1.5\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 12, "satellites[0].orbit.elements.e");
  EXPECT_EQ(
      c.what,
      "inline.yaml:11:12: key 'satellites[0].orbit.elements.e': out of range: must be in [0, 1), got 1.5");
}

TEST(ScenarioErrors, OutOfRangeEpsilon) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    aero: {epsilon: -0.1}\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 8, 21, "satellites[0].aero.epsilon");
  EXPECT_CONTAINS(c.what, "out of range: must be in [0, 1], got -0.1");
}

TEST(ScenarioErrors, OutOfRangeStep) {
  const Caught c =
      load_error("name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: 0\nduration_s: 10\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 3, 9, "step_s");
  EXPECT_CONTAINS(c.what, "out of range: must be > 0, got 0");
}

TEST(ScenarioErrors, OutOfRangeDomainId) {
  const Caught c = load_error(kHead + kSatA + "run:\n  domain_id: 233\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 14, "run.domain_id");
  EXPECT_EQ(c.what, "inline.yaml:11:14: key 'run.domain_id': out of range: must be in 0..232, got 233");
}

TEST(ScenarioErrors, NotAWholeNumber) {
  const Caught c = load_error(kHead + kSatA + "run:\n  grant_window_steps: 2.5\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 23, "run.grant_window_steps");
  EXPECT_CONTAINS(c.what, "expected an integer >= 1, got '2.5'");
}

TEST(ScenarioErrors, OutOfRangeJitter) {
  const Caught c = load_error(kHead + kSatA + "run: {debug_publish_jitter_us: 200000}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 32, "run.debug_publish_jitter_us");
  EXPECT_CONTAINS(c.what, "must be in 0..100000, got 200000");
}

TEST(ScenarioErrors, DurationNotAMultipleOfStep) {
  const Caught c =
      load_error("name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: 0.3\nduration_s: 10\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 4, 13, "duration_s");
  EXPECT_CONTAINS(c.what, "must be a whole multiple of step_s = 0.3 s, got 10 s = 33.33");
}

TEST(ScenarioErrors, DurationShorterThanOneStep) {
  const Caught c =
      load_error("name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: 2\nduration_s: 1\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 4, 13, "duration_s");
}

TEST(ScenarioErrors, TooManySteps) {
  const Caught c = load_error(
      "name: t\nepoch: 2012-01-01T00:00:00Z\nstep_s: 1e-9\nduration_s: 1e4\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 4, 13, "duration_s");
  EXPECT_CONTAINS(c.what, "at most 1e12 are allowed");
}

TEST(ScenarioErrors, BadEpoch) {
  const Caught c = load_error("name: t\nepoch: yesterday\nstep_s: 1\nduration_s: 10\nsatellites:\n" + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 2, 8, "epoch");
  EXPECT_EQ(c.what,
            "inline.yaml:2:8: key 'epoch': expected an ISO-8601 UTC time such as 2012-01-01T00:00:00Z, got "
            "'yesterday'");
}

TEST(ScenarioErrors, UnknownChoiceSuggestsClosest) {
  const Caught c = load_error(kHead + kSatA + "run:\n  transport: tcp\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 14, "run.transport");
  EXPECT_EQ(c.what,
            "inline.yaml:11:14: key 'run.transport': expected one of shm, udp-localhost, udp, local, lan, "
            "discovery-server; got 'tcp', did "
            "you mean 'udp'?");
}

TEST(ScenarioErrors, UnknownIntegratorMethod) {
  const Caught c = load_error(kHead + kSatA + "integrator: {method: rk4}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 22, "integrator.method");
  EXPECT_CONTAINS(c.what, "expected one of verner-6-5, dormand-prince-5-4, fehlberg-7-8; got 'rk4'");
}

TEST(ScenarioErrors, DensityGivenForAnotherModel) {
  const Caught c = load_error(kHead + kSatA + "environment:\n  atmosphere:\n    density_kg_m3: 1e-11\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 12, 20, "environment.atmosphere.density_kg_m3");
  EXPECT_CONTAINS(c.what, "only used by model 'constant'; the model here is 'exponential' (the default)");
}

TEST(ScenarioErrors, DipoleCoefficientWithoutDipole) {
  const Caught c =
      load_error(kHead + kSatA + "environment: {magnetic_field: {model: none, g10_nT: -29000}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 53, "environment.magnetic_field.g10_nT");
}

TEST(ScenarioErrors, EmptySatelliteList) {
  const Caught c = load_error(kHead.substr(0, kHead.size() - 1) + " []\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 5, 13, "satellites");
  EXPECT_CONTAINS(c.what, "expected at least one satellite, got an empty list");
}

TEST(ScenarioErrors, SatellitesNotAList) {
  const Caught c = load_error(kHead + "  id: a\n  mass_kg: 26\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 6, 3, "satellites");
  EXPECT_CONTAINS(c.what, "expected a list of satellites (lines starting with '- '), got a mapping");
}

TEST(ScenarioErrors, DuplicateSatelliteId) {
  const Caught c = load_error(kHead + kSatA + kSatA);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 9, "satellites[1].id");
  EXPECT_EQ(c.what,
            "inline.yaml:10:9: key 'satellites[1].id': duplicate satellite id 'a'; satellites[0] (line 6) "
            "already has it");
}

TEST(ScenarioErrors, BadSatelliteId) {
  const Caught c = load_error(kHead +
                              "  - id: sat.1\n"
                              "    mass_kg: 26\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 6, 9, "satellites[0].id");
  EXPECT_CONTAINS(c.what, "expected an id of 1 to 32 characters from A-Z a-z 0-9 _ -, got 'sat.1'");
}

TEST(ScenarioErrors, UnknownHcwChief) {
  const Caught c = load_error(kHead + kSatA +
                              "  - id: b\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      hcw: {chief: aa, c_m: [0, 0, 200, 0, 20, 0]}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 13, 20, "satellites[1].orbit.hcw.chief");
  EXPECT_EQ(c.what,
            "inline.yaml:13:20: key 'satellites[1].orbit.hcw.chief': unknown chief 'aa': no satellite has "
            "this id, did you mean 'a'? (ids: a, b)");
}

TEST(ScenarioErrors, HcwChiefPlacedByHcw) {
  const Caught c = load_error(kHead + kSatA +
                              "  - id: b\n"
                              "    mass_kg: 26\n"
                              "    orbit: {hcw: {chief: a, c_m: [0, 0, 200, 0, 20, 0]}}\n"
                              "  - id: c\n"
                              "    mass_kg: 26\n"
                              "    orbit: {hcw: {chief: b, c_m: [0, 0, 100, 0, 10, 0]}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 15, 26, "satellites[2].orbit.hcw.chief");
  EXPECT_CONTAINS(c.what, "chief 'b' is itself placed by hcw (satellites[1], line 10)");
}

TEST(ScenarioErrors, HcwOwnChief) {
  const Caught c = load_error(kHead + kSatA +
                              "  - id: b\n"
                              "    mass_kg: 26\n"
                              "    orbit: {hcw: {chief: b, c_m: [0, 0, 200, 0, 20, 0]}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 12, 26, "satellites[1].orbit.hcw.chief");
  EXPECT_CONTAINS(c.what, "a satellite cannot be its own chief");
}

TEST(ScenarioErrors, HcwChiefNotCircularElements) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit: {elements: {altitude_m: 340e3, e: 0.001}}\n"
                              "  - id: b\n"
                              "    mass_kg: 26\n"
                              "    orbit: {hcw: {chief: a, c_m: [0, 0, 200, 0, 20, 0]}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 26, "satellites[1].orbit.hcw.chief");
  EXPECT_EQ(c.what,
            "inline.yaml:11:26: key 'satellites[1].orbit.hcw.chief': chief 'a' is not on a circular orbit: e "
            "= 0.001 (satellites[0], line 6); HCW constants need e < 1e-9");
}

TEST(ScenarioErrors, HcwChiefNotCircularEci) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit: {eci: {r_m: [7000e3, 0, 0], v_m_s: [0, 7600, 0]}}\n"
                              "  - id: b\n"
                              "    mass_kg: 26\n"
                              "    orbit: {hcw: {chief: a, c_m: [0, 0, 200, 0, 20, 0]}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 26, "satellites[1].orbit.hcw.chief");
  EXPECT_CONTAINS(
      c.what, "chief 'a' is not on a circular orbit: its ECI state has |r.v|/(|r||v|) = 0 and |v|^2 r/mu");
}

TEST(ScenarioErrors, BothSemiMajorAxisAndAltitude) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      elements:\n"
                              "        altitude_m: 340e3\n"
                              "        a_m: 6711e3\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 9, "satellites[0].orbit.elements.a_m");
  EXPECT_EQ(
      c.what,
      "inline.yaml:11:9: key 'satellites[0].orbit.elements.a_m': give either a_m or altitude_m, not both");
}

TEST(ScenarioErrors, NeitherSemiMajorAxisNorAltitude) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      elements: {e: 0, i_deg: 51.7}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 9, 17, "satellites[0].orbit.elements");
  EXPECT_CONTAINS(c.what, "missing the orbit size: give a_m");
}

TEST(ScenarioErrors, PerigeeInsideTheEarth) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit: {elements: {a_m: 7000e3, e: 0.5}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 8, 29, "satellites[0].orbit.elements.a_m");
  EXPECT_CONTAINS(c.what, "perigee radius a(1 - e) = 3500000 m is inside the Earth (mean radius 6371000 m)");
}

TEST(ScenarioErrors, TwoOrbitKinds) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit:\n"
                              "      elements: {altitude_m: 340e3}\n"
                              "      eci: {r_m: [7000e3, 0, 0], v_m_s: [0, 7546, 0]}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 7, "satellites[0].orbit.eci");
  EXPECT_EQ(c.what,
            "inline.yaml:10:7: key 'satellites[0].orbit.eci': give exactly one of elements, eci, hcw "
            "('elements' is already given)");
}

TEST(ScenarioErrors, NoOrbitKind) {
  const Caught c = load_error(kHead + "  - id: a\n    mass_kg: 26\n    orbit: {}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 8, 12, "satellites[0].orbit");
  EXPECT_CONTAINS(c.what, "give exactly one of elements, eci, hcw");
}

TEST(ScenarioErrors, BothAttitudeForms) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    attitude:\n"
                              "      q_body_to_lvlh: [1, 0, 0, 0]\n"
                              "      euler_lvlh_deg: [0, 0, 90]\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 7, "satellites[0].attitude.euler_lvlh_deg");
  EXPECT_CONTAINS(
      c.what, "give either euler_lvlh_deg or q_body_to_lvlh, not both ('q_body_to_lvlh' is already given)");
}

TEST(ScenarioErrors, ZeroQuaternion) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    attitude: {q_body_to_lvlh: [0, 0, 0, 0]}\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 8, 32, "satellites[0].attitude.q_body_to_lvlh");
  EXPECT_CONTAINS(c.what, "a rotation quaternion must be non-zero");
}

TEST(ScenarioErrors, ZeroPlateNormal) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    aero:\n"
                              "      plates:\n"
                              "        - {normal_body: [0, 0, 0], area_m2: 0.6}\n"
                              "    orbit: {elements: {altitude_m: 340e3}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 10, 25, "satellites[0].aero.plates[0].normal_body");
  EXPECT_CONTAINS(c.what, "a plate normal must be a non-zero vector");
}

TEST(ScenarioErrors, EciPositionInsideTheEarth) {
  const Caught c = load_error(kHead +
                              "  - id: a\n"
                              "    mass_kg: 26\n"
                              "    orbit: {eci: {r_m: [6000e3, 0, 0], v_m_s: [0, 7546, 0]}}\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 8, 24, "satellites[0].orbit.eci.r_m");
  EXPECT_CONTAINS(c.what, "is inside the Earth");
}

TEST(ScenarioErrors, RootIsNotAMapping) {
  const Caught c = load_error("- a\n- b\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 1, 1, "");
  EXPECT_CONTAINS(c.what, "expected a mapping (key: value lines), got a list of 2 items");
}

TEST(ScenarioErrors, EmptyDocument) {
  const Caught c = load_error("# nothing but a comment\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 1, 1, "");
  EXPECT_CONTAINS(c.what, "the document is empty");
}

TEST(ScenarioErrors, SecondDocument) {
  const Caught c = load_error(kHead + kSatA + "---\nname: other\n");
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", 11, 1, "");
  EXPECT_CONTAINS(c.what, "a scenario file holds one YAML document");
}

TEST(ScenarioErrors, FileNotFound) {
  const std::string path = kSource + "/tests/scenario/data/no-such-file.yaml";
  const Caught c = load_file_error(path);
  EXPECT_SCENARIO_ERROR(c, path, 0, 0, "");
  EXPECT_EQ(c.what, path + ":0:0: key '': cannot open the file: No such file or directory");
}

TEST(ScenarioErrors, DirectoryIsNotAFile) {
  const std::string path = kSource + "/tests/scenario/data";
  const Caught c = load_file_error(path);
  EXPECT_SCENARIO_ERROR(c, path, 0, 0, "");
  EXPECT_CONTAINS(c.what, "is a directory");
}

TEST(ScenarioErrors, RealFileWithMisspeltKey) {
  const std::string path = kSource + "/tests/scenario/data/bad_misspelt_mass.yaml";
  const Caught c = load_file_error(path);
  EXPECT_SCENARIO_ERROR(c, path, 17, 5, "satellites[1].mass_gk");
  EXPECT_CONTAINS(c.what, "unknown key, did you mean 'mass_kg'?");
}

TEST(ScenarioErrors, RealFileWithNonCircularChief) {
  const std::string path = kSource + "/tests/scenario/data/bad_chief_not_circular.yaml";
  const Caught c = load_file_error(path);
  EXPECT_SCENARIO_ERROR(c, path, 15, 16, "satellites[1].orbit.hcw.chief");
  EXPECT_CONTAINS(c.what, "is not on a circular orbit: e = 0.01 (satellites[0], line 7)");
}

// What the acceptance check 2-bad-scenario does: the default scenario plus an unknown key at the end.
TEST(ScenarioErrors, DefaultScenarioWithAnUnknownKeyAppended) {
  std::ifstream in(kSource + "/scenarios/default.yaml");
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str() + "\nno_such_key_check: 1\n";
  int line = 0;
  {
    std::istringstream lines(yaml);
    std::string l;
    for (int n = 1; std::getline(lines, l); ++n) {
      if (l.rfind("no_such_key_check", 0) == 0) line = n;
    }
  }
  const Caught c = load_error(yaml);
  EXPECT_SCENARIO_ERROR(c, "inline.yaml", line, 1, "no_such_key_check");
}

TEST(ScenarioErrors, OverrideDurationNotAMultiple) {
  ScenarioOverrides o;
  o.duration_s = 10.5;
  const Caught c = load_error(kHead + kSatA, o);
  EXPECT_SCENARIO_ERROR(c, "command line", 0, 0, "duration_s");
  EXPECT_EQ(c.what,
            "command line:0:0: key 'duration_s': must be a whole multiple of step_s = 1 s, got 10.5 s = 10.5 "
            "steps (step_s comes from inline.yaml)");
}

TEST(ScenarioErrors, OverrideDurationNotPositive) {
  ScenarioOverrides o;
  o.duration_s = -5;
  const Caught c = load_error(kHead + kSatA, o);
  EXPECT_SCENARIO_ERROR(c, "command line", 0, 0, "duration_s");
  EXPECT_CONTAINS(c.what, "out of range: must be > 0, got -5");
}

TEST(ScenarioErrors, OverrideRunOptionsOutOfRange) {
  ScenarioOverrides o;
  o.domain_id = 300;
  EXPECT_SCENARIO_ERROR(load_error(kHead + kSatA, o), "command line", 0, 0, "run.domain_id");
  o = {};
  o.realtime_factor = -1;
  EXPECT_SCENARIO_ERROR(load_error(kHead + kSatA, o), "command line", 0, 0, "run.realtime");
  o = {};
  o.debug_publish_jitter_us = 100001;
  EXPECT_SCENARIO_ERROR(load_error(kHead + kSatA, o), "command line", 0, 0, "run.debug_publish_jitter_us");
}

}  // namespace
}  // namespace cs

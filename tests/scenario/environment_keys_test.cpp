// The environment keys of issue 4: model names (an unknown one is an error naming file, line and key), the
// IGRF degree, the shadow model, space-weather constants or table (not both), and the data files each model
// needs, checked when the scenario loads — before anything starts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scenario/scenario_loader.h"

namespace cs {
namespace {

const std::string kHead =
    "name: t\n"
    "epoch: 2012-01-01T00:00:00Z\n"
    "step_s: 1\n"
    "duration_s: 10\n";
const std::string kSat =
    "satellites:\n"
    "  - id: a\n"
    "    mass_kg: 26\n"
    "    orbit:\n"
    "      elements: {altitude_m: 340e3, i_deg: 51.7}\n";

Scenario load(const std::string& environment) {
  return load_scenario_text(kHead + environment + kSat, "env.yaml");
}

std::string error_of(const std::string& environment) {
  try {
    load(environment);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(EnvironmentKeys, FullModelsLoad) {
  const Scenario sc = load(
      "environment:\n"
      "  atmosphere: {model: gost, corotating: true}\n"
      "  magnetic_field: {model: igrf, degree: 10}\n"
      "  shadow: cylindrical\n"
      "  space_weather: {f107: 125, f107_avg: 120, kp: 2, kp_3h: 3}\n");
  EXPECT_EQ(sc.environment.atmosphere.kind, AtmosphereKind::kGost);
  EXPECT_EQ(sc.environment.magnetic, MagneticFieldKind::kIgrf);
  EXPECT_EQ(sc.environment.igrf_degree, 10);
  EXPECT_EQ(sc.environment.shadow, ShadowModel::kCylindrical);
  EXPECT_EQ(sc.environment.space_weather.f107_avg, 120);
  EXPECT_EQ(sc.environment.space_weather.kp_3h, 3);
  // Defaults: IGRF degree 13, conical shadow.
  const Scenario d = load("environment:\n  magnetic_field: {model: igrf}\n");
  EXPECT_EQ(d.environment.igrf_degree, 13);
  EXPECT_EQ(d.environment.shadow, ShadowModel::kConical);
}

TEST(EnvironmentKeys, UnknownModelNamesAreErrors) {
  const std::string a = error_of("environment:\n  atmosphere: {model: msis}\n");
  EXPECT_NE(a.find("env.yaml:6:"), std::string::npos) << a;
  EXPECT_NE(a.find("environment.atmosphere.model"), std::string::npos) << a;
  EXPECT_NE(a.find("gost"), std::string::npos) << a;  // lists the choices
  const std::string f = error_of("environment:\n  magnetic_field: {model: wmm}\n");
  EXPECT_NE(f.find("environment.magnetic_field.model"), std::string::npos) << f;
  const std::string s = error_of("environment:\n  shadow: umbra\n");
  EXPECT_NE(s.find("environment.shadow"), std::string::npos) << s;
}

TEST(EnvironmentKeys, DegreeRangeAndPlace) {
  EXPECT_NE(error_of("environment:\n  magnetic_field: {model: igrf, degree: 14}\n").find("degree"),
            std::string::npos);
  EXPECT_NE(error_of("environment:\n  magnetic_field: {model: tilted-dipole, degree: 5}\n")
                .find("only used by model 'igrf'"),
            std::string::npos);
}

TEST(EnvironmentKeys, SpaceWeatherTableOrConstantsAndDataFiles) {
  const auto dir = std::filesystem::temp_directory_path() / ("cs-env-keys-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "sw.csv") << "date,f107_sfu,kp_daily,f81_sfu\n2012-01-01,125,2,125\n"; }
  const std::string table = (dir / "sw.csv").string();
  const Scenario sc =
      load("environment:\n  atmosphere: {model: gost}\n  space_weather: {table: " + table + "}\n");
  EXPECT_EQ(sc.environment.space_weather.table_path, table);
  EXPECT_NE(error_of("environment:\n  space_weather: {table: " + table + ", f107: 100}\n").find("not both"),
            std::string::npos);
  EXPECT_NE(error_of("environment:\n  space_weather: {table: /no/such/sw.csv}\n").find("does not exist"),
            std::string::npos);
  // A data folder without the model's files is refused when the scenario loads.
  const std::string e =
      error_of("environment:\n  data_dir: " + dir.string() + "\n  magnetic_field: {model: igrf}\n");
  EXPECT_NE(e.find("igrf14coeffs.txt"), std::string::npos) << e;
  EXPECT_NE(error_of("environment:\n  data_dir: /no/such/dir\n").find("no such folder"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cs

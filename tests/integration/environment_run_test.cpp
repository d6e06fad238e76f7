// [AERO] §3.3 full simulation end to end (issue 4's "done when"): J2, GOST density, IGRF-14, conical shadow,
// recorded and plotted. Along one orbit the density departs from the controller's constant 1e-11 kg/m³ by
// about ×1.5 either way, r − 6371 km swings by about 12 km (J2, [AERO] Fig. 17), the field is IGRF's at LEO,
// the penumbra shows, and the distributed run equals the single-process propagation bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cli_process.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"

namespace cs::test {
namespace {

const std::string kAeroFull = std::string(CS_SOURCE_DIR) + "/scenarios/aero-full-340km.yaml";

TEST(EnvironmentRun, AeroFullSimulationShowsDensityVariationAndJ2Swing) {
  const std::string out = temp_dir("aero-full");
  CliRun r =
      run_cli({"run", kAeroFull, "--out", out, "--quiet", "--duration", "5500", "--domain", "76", "--plot"},
              out + "/cli.log", 240);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  for (const char* png : {"density.png", "altitude.png", "magnetic_field.png", "eclipse.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/report/" + png)) << png;
  }
  double rho_lo = 1, rho_hi = 0, b_lo = 1, b_hi = 0, r_lo = 1e9, r_hi = 0;
  int penumbra = 0, umbra = 0;
  recording::RecordingFile f(out + "/recording.mcap");
  f.for_each([&](const recording::ChannelType& t, const recording::McapMessageView&,
                 const recording::DecodedMessage* d) {
    if (d == nullptr || d->find("sat_id") == nullptr || d->find("sat_id")->s != "chief") return;
    if (t.channel->topic == dds::kEnvironmentSampleTopic) {  // a window of samples
      for (int j = 0; d->find("samples[" + std::to_string(j) + "].step") != nullptr; ++j) {
        auto field = [&](const std::string& name) {
          return d->find("samples[" + std::to_string(j) + "]." + name)->d;
        };
        const double rho = field("density_kg_m3");
        rho_lo = std::min(rho_lo, rho);
        rho_hi = std::max(rho_hi, rho);
        const double b = std::hypot(field("b_eci_T[0]"), field("b_eci_T[1]"), field("b_eci_T[2]"));
        b_lo = std::min(b_lo, b);
        b_hi = std::max(b_hi, b);
        const double ill = field("illumination");
        if (ill > 0 && ill < 1) ++penumbra;
        if (ill == 0) ++umbra;
        EXPECT_EQ(field("f107_sfu"), 125.0);
      }
    } else if (t.channel->topic == dds::kSatelliteStateTopic) {
      const double rr =
          std::hypot(d->find("r_eci_m[0]")->d, d->find("r_eci_m[1]")->d, d->find("r_eci_m[2]")->d);
      r_lo = std::min(r_lo, rr);
      r_hi = std::max(r_hi, rr);
    }
  });
  std::printf(
      "density %.3e..%.3e kg/m^3 (x%.2f..x%.2f of 1e-11), r - 6371 km %.1f..%.1f km (%.1f p-p), "
      "|B| %.1f..%.1f uT, %d penumbra and %d umbra steps\n",
      rho_lo, rho_hi, rho_lo / 1e-11, rho_hi / 1e-11, r_lo / 1e3 - 6371, r_hi / 1e3 - 6371,
      (r_hi - r_lo) / 1e3, b_lo * 1e6, b_hi * 1e6, penumbra, umbra);
  // [AERO] §3.3: "almost 1.5 times" against the constant 1e-11.
  EXPECT_GT(rho_hi / 1e-11, 1.2);
  EXPECT_LT(rho_hi / 1e-11, 1.8);
  EXPECT_GT(1e-11 / rho_lo, 1.2);
  EXPECT_LT(1e-11 / rho_lo, 1.8);
  // [AERO] Fig. 17: about 12 km peak to peak.
  EXPECT_GT((r_hi - r_lo) / 1e3, 10.0);
  EXPECT_LT((r_hi - r_lo) / 1e3, 14.0);
  // IGRF at 340 km: 20-60 µT.
  EXPECT_GT(b_lo, 18e-6);
  EXPECT_LT(b_hi, 60e-6);
  // 2012-01-01 at i = 51.7°: the orbit crosses the shadow, with a penumbra of several seconds each side.
  EXPECT_GT(umbra, 500);
  EXPECT_GE(penumbra, 4);
  // The distributed run equals the same models in one process.
  ScenarioOverrides ov;
  ov.duration_s = 5500;
  const auto single = run_single_process(load_scenario(kAeroFull, ov), CouplingMode::kLockStep);
  EXPECT_EQ(read_json(out + "/summary.json")["state_digest"].get<std::string>(), single.state_digest);
}

}  // namespace
}  // namespace cs::test

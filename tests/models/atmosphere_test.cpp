// Tests of the Vallado Table 8-4 exponential atmosphere: band bases, bands, measured jumps; constant/none.
#include "models/atmosphere_model.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <cmath>
#include <string>

namespace cs {
namespace {

struct Row {
  double h0_km, rho0, h_km;
};

// The independent reference: the CSV block of the data file shipped with the sources (Vallado Table 8-4, as
// transcribed in common/models/data/atmosphere_exponential.md), not the table compiled into the model.
std::vector<Row> load_table() {
  std::ifstream in(std::string(CS_SOURCE_DIR) + "/common/models/data/atmosphere_exponential.md");
  std::vector<Row> rows;
  std::string line;
  bool in_csv = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (in_csv) break;
      in_csv = true;
      continue;
    }
    Row r{};
    if (in_csv && std::sscanf(line.c_str(), "%lf,%lf,%lf", &r.h0_km, &r.rho0, &r.h_km) == 3)
      rows.push_back(r);
  }
  return rows;
}
const std::vector<Row> kTable = load_table();

TEST(ExponentialAtmosphere, DataFileHasTheWholeTable) { EXPECT_EQ(kTable.size(), 28u); }

TEST(ExponentialAtmosphere, BandBasesEqualTable) {
  for (const Row& r : kTable) {
    const DensitySample s = exponential_density(r.h0_km * 1e3);
    EXPECT_NEAR(s.density_kg_m3 / r.rho0, 1.0, 1e-14) << r.h0_km;
    EXPECT_DOUBLE_EQ(s.scale_height_m, r.h_km * 1e3) << r.h0_km;
  }
}

TEST(ExponentialAtmosphere, InsideBandAndOutsideRange) {
  // 340 km lies in the 300 km band: 2.418e-11 exp(−40/53.628) ≈ 1.147e-11.
  EXPECT_NEAR(exponential_density(340e3).density_kg_m3, 2.418e-11 * std::exp(-40 / 53.628), 1e-24);
  EXPECT_DOUBLE_EQ(exponential_density(-500).density_kg_m3,
                   1.225 * std::exp(0.5 / 7.249));  // band 0 extended
  EXPECT_DOUBLE_EQ(exponential_density(1500e3).density_kg_m3, 3.019e-15 * std::exp(-500 / 268.0));
  EXPECT_DOUBLE_EQ(exponential_density(1500e3).scale_height_m, 268e3);
  // Monotone decreasing through the whole range.
  double prev = 1e9;
  for (double h = -1e3; h < 1200e3; h += 250) {
    const double rho = exponential_density(h).density_kg_m3;
    EXPECT_LT(rho, prev) << h;
    prev = rho;
  }
}

TEST(ExponentialAtmosphere, JumpsAtBandBases) {
  // The model is piecewise: the band below, extrapolated to the next base, differs from the next ρ0.
  // Measured: 0.136 % at 25 km, below 0.01 % at every other base (the data file's "better than 0.1 %" holds
  // above 25 km).
  double worst = 0, worst_above_25 = 0;
  for (std::size_t k = 1; k < std::size(kTable); ++k) {
    const double below = exponential_density(kTable[k].h0_km * 1e3 - 1e-6).density_kg_m3;
    const double at = exponential_density(kTable[k].h0_km * 1e3).density_kg_m3;
    const double jump = std::abs(below / at - 1);
    worst = std::max(worst, jump);
    if (kTable[k].h0_km > 25) worst_above_25 = std::max(worst_above_25, jump);
  }
  std::printf(
      "[ measured ] largest relative density jump at a band base: %.4f %% (25 km); above 25 km: %.4f %%\n",
      100 * worst, 100 * worst_above_25);
  EXPECT_LT(worst, 1.5e-3);
  EXPECT_LT(worst_above_25, 1e-4);
}

TEST(Atmosphere, Kinds) {
  AtmosphereConfig c;
  c.kind = AtmosphereKind::kConstant;
  c.constant_density_kg_m3 = 1e-11;
  EXPECT_EQ(atmosphere_density(c, 340e3).density_kg_m3, 1e-11);
  EXPECT_EQ(atmosphere_density(c, 900e3).density_kg_m3, 1e-11);
  EXPECT_EQ(atmosphere_density(c, 900e3).scale_height_m, 0);
  c.kind = AtmosphereKind::kNone;
  EXPECT_EQ(atmosphere_density(c, 340e3).density_kg_m3, 0);
  c.kind = AtmosphereKind::kExponential;
  EXPECT_EQ(atmosphere_density(c, 340e3).density_kg_m3, exponential_density(340e3).density_kg_m3);
  EXPECT_EQ(std::string(to_string(AtmosphereKind::kExponential)), "exponential");
  EXPECT_EQ(std::string(to_string(AtmosphereKind::kConstant)), "constant");
  EXPECT_EQ(std::string(to_string(AtmosphereKind::kNone)), "none");
}

}  // namespace
}  // namespace cs

// Tests of the Vallado Table 8-4 exponential atmosphere: band bases, bands, measured jumps; constant/none.
#include "models/atmosphere_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace cs {
namespace {

struct Row {
  double h0_km, rho0, h_km;
};
// Independent copy of the CSV in data/atmosphere_exponential.md.
const Row kTable[] = {
    {0, 1.225, 7.249},        {25, 3.899e-2, 6.349},    {30, 1.774e-2, 6.682},    {40, 3.972e-3, 7.554},
    {50, 1.057e-3, 8.382},    {60, 3.206e-4, 7.714},    {70, 8.770e-5, 6.549},    {80, 1.905e-5, 5.799},
    {90, 3.396e-6, 5.382},    {100, 5.297e-7, 5.877},   {110, 9.661e-8, 7.263},   {120, 2.438e-8, 9.473},
    {130, 8.484e-9, 12.636},  {140, 3.845e-9, 16.149},  {150, 2.070e-9, 22.523},  {180, 5.464e-10, 29.740},
    {200, 2.789e-10, 37.105}, {250, 7.248e-11, 45.546}, {300, 2.418e-11, 53.628}, {350, 9.518e-12, 53.298},
    {400, 3.725e-12, 58.515}, {450, 1.585e-12, 60.828}, {500, 6.967e-13, 63.822}, {600, 1.454e-13, 71.835},
    {700, 3.614e-14, 88.667}, {800, 1.170e-14, 124.64}, {900, 5.245e-15, 181.05}, {1000, 3.019e-15, 268.00}};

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

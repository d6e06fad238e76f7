// igrf_bench: IGRF-14 field evaluations per second (ECI input, Earth rotation applied) at degree 13 and 1 on
// one core, against the tilted dipole measured in the same run; target ≥ 300,000 evaluations/s at degree 13.
// Usage: igrf_bench [evaluations (default 2,000,000)] [path to igrf14coeffs.txt]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "models/igrf_field.h"
#include "models/magnetic_field.h"

namespace {

struct Sample {
  cs::Vec3 r_eci_m;
  double earth_angle_rad;
};

// Scattered LEO points: directions uniform on the sphere, radius 6,650–7,400 km, random Earth angle.
std::vector<Sample> leo_points(std::size_t n) {
  std::mt19937_64 rng(20250101);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> radius(6650e3, 7400e3), angle(0.0, 2.0 * M_PI);
  std::vector<Sample> s(n);
  for (Sample& p : s) {
    cs::Vec3 u(gauss(rng), gauss(rng), gauss(rng));
    p.r_eci_m = radius(rng) * u.normalized();
    p.earth_angle_rad = angle(rng);
  }
  return s;
}

// Best of `repeats` passes over all points; returns seconds per evaluation and a checksum of the results.
template <typename F>
double time_per_eval_s(const std::vector<Sample>& pts, int repeats, F&& field, double* checksum) {
  double best = 1e300;
  for (int k = 0; k < repeats; ++k) {
    cs::Vec3 acc = cs::Vec3::Zero();
    const auto t0 = std::chrono::steady_clock::now();
    for (const Sample& p : pts) acc += field(p);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    *checksum = acc.sum();
  }
  return best / static_cast<double>(pts.size());
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 2000000;
  const std::string path =
      argc > 2 ? argv[2] : std::string(CS_SOURCE_DIR) + "/common/models/data/igrf/igrf14coeffs.txt";
  const cs::IgrfCoefficients coeffs = cs::load_igrf_coefficients(path);
  const cs::IgrfField igrf13(coeffs, 13, 2025.5);
  const cs::IgrfField igrf1(coeffs, 1, 2025.5);
  const cs::DipoleField dipole = cs::dipole_from_igrf(igrf1);
  const std::vector<Sample> pts = leo_points(n);
  const int repeats = 3;

  double c13 = 0, c1 = 0, cd = 0;
  const double t13 = time_per_eval_s(
      pts, repeats, [&](const Sample& p) { return igrf13.field_eci_T(p.r_eci_m, p.earth_angle_rad); }, &c13);
  const double t1 = time_per_eval_s(
      pts, repeats, [&](const Sample& p) { return igrf1.field_eci_T(p.r_eci_m, p.earth_angle_rad); }, &c1);
  const double td = time_per_eval_s(
      pts, repeats,
      [&](const Sample& p) { return cs::dipole_field_eci(dipole, p.r_eci_m, p.earth_angle_rad); }, &cd);

  // Same inputs, so degree 1 and the dipole must agree (a check that both computed what was timed).
  double max_rel = 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 10000); ++i) {
    const cs::Vec3 a = igrf1.field_eci_T(pts[i].r_eci_m, pts[i].earth_angle_rad);
    const cs::Vec3 b = cs::dipole_field_eci(dipole, pts[i].r_eci_m, pts[i].earth_angle_rad);
    max_rel = std::max(max_rel, (a - b).norm() / b.norm());
  }

  std::printf(
      "igrf_bench: %zu scattered LEO points (r 6650-7400 km), ECI in/out with Earth rotation, one thread,"
      " best of %d passes, IGRF-14 at 2025.5\n",
      n, repeats);
  std::printf("  %-26s %14s %10s %12s\n", "model", "evals/s", "ns/eval", "vs dipole");
  std::printf("  %-26s %14.0f %10.1f %11.2fx\n", "IGRF degree 13", 1.0 / t13, t13 * 1e9, t13 / td);
  std::printf("  %-26s %14.0f %10.1f %11.2fx\n", "IGRF degree 1", 1.0 / t1, t1 * 1e9, t1 / td);
  std::printf("  %-26s %14.0f %10.1f %11.2fx\n", "tilted dipole (baseline)", 1.0 / td, td * 1e9, 1.0);
  std::printf("  degree 1 vs dipole: max relative difference %.2e; checksums %.6e %.6e %.6e\n", max_rel, c13,
              c1, cd);
  const double target = 300000.0;
  const bool pass = 1.0 / t13 >= target;
  std::printf("  target >= %.0f evals/s at degree 13: %s (%.0f)\n", target, pass ? "PASS" : "MISS",
              1.0 / t13);
  return max_rel < 1e-12 ? 0 : 1;
}

// adcs_bench: CPU cost of one satellite with full ADCS (attitude dynamics, wheels, sensors, guidance,
// control) per simulated second, against the same satellite without attitude dynamics in the same run (a
// measurement, not a ctest test; docs/benchmark.md "ADCS cost"). Target: ≤ 100 µs per simulated second. Also
// prints the pointing errors of the run (mean and σ of δφ and δω per axis inside the scan segments).
//
//   adcs_bench [SCENARIO] [--duration S] [--csv FILE]   (FILE: t, phase, mode, δφ°, δω°/s, h, m per step)
//   adcs_bench --constellation N [--duration S]        (N satellites as processes, with and without ADCS)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include <fstream>

#include <nlohmann/json.hpp>

#include "bench_scenario.h"
#include "models/environment_models.h"
#include "scenario/scenario_loader.h"
#include "sim/satellite_model.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  long n = 0;
  cs::Vec3 sum = cs::Vec3::Zero(), sum2 = cs::Vec3::Zero();
  void add(const cs::Vec3& x) {
    ++n;
    sum += x;
    sum2 += x.cwiseProduct(x);
  }
  cs::Vec3 mean() const { return n ? cs::Vec3(sum / n) : cs::Vec3::Zero(); }
  cs::Vec3 sigma() const {
    if (n < 2) return cs::Vec3::Zero();
    const cs::Vec3 m = mean();
    return (sum2 / n - m.cwiseProduct(m)).cwiseMax(0).cwiseSqrt();
  }
};

// Runs the scenario's first satellite for `steps`; returns wall seconds.
FILE* g_csv = nullptr;

double run(const cs::Scenario& sc, const cs::SatelliteSpec& spec, std::uint64_t steps, Stats* att,
           Stats* rate, double* peak_deg) {
  cs::EnvironmentModels env(sc.environment);
  cs::SatelliteModel m(sc, spec, sc.environment);
  const auto t0 = Clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) {
    m.apply_scheduled_failures(sc, k);
    m.advance(env.sample(m.state(), m.t_s()), static_cast<double>(k + 1) * sc.step_s);
    if (att && m.attitude()) {
      const cs::AttitudeTelemetry tm = *m.telemetry();
      if (tm.guidance_phase.rfind("segment", 0) == 0) {
        att->add(tm.attitude_error_rad.cwiseAbs() * 180 / M_PI);
        rate->add(tm.rate_error_rad_s.cwiseAbs() * 180 / M_PI);
      }
      *peak_deg = std::max(*peak_deg, tm.attitude_error_rad.norm() * 180 / M_PI);
      if (g_csv) {
        std::fprintf(g_csv, "%.1f,%s,%s", tm.t_s, tm.guidance_phase.c_str(), tm.mode.c_str());
        for (int i = 0; i < 3; ++i) std::fprintf(g_csv, ",%.6e", tm.attitude_error_rad[i] * 180 / M_PI);
        for (int i = 0; i < 3; ++i) std::fprintf(g_csv, ",%.6e", tm.rate_error_rad_s[i] * 180 / M_PI);
        for (int i = 0; i < tm.wheel_momentum_Nms.size(); ++i)
          std::fprintf(g_csv, ",%.5e", tm.wheel_momentum_Nms[i]);
        for (int i = 0; i < tm.wheel_command_Nm.size(); ++i)
          std::fprintf(g_csv, ",%.5e", tm.wheel_command_Nm[i]);
        std::fprintf(g_csv, "\n");
      }
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// `constellation run` of the benchmark's N-satellite scenario (no recorder), with or without every
// satellite's ADCS; returns sim_seconds_per_wall_second (0 when the run failed).
double constellation_speed(int n, double duration_s, bool adcs, int domain) {
  cs::bench::BenchScenarioParams p;
  p.satellites = n;
  p.duration_s = duration_s;
  p.domain_id = domain;
  p.recording = false;
  p.adcs = adcs;
  const std::string dir = "/tmp/adcs_bench-" + std::to_string(n) + (adcs ? "-adcs" : "-orbit");
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ofstream(dir + "/scenario.yaml") << cs::bench::bench_scenario_yaml(p);
  const std::string cmd = std::string(CS_BIN_DIR) + "/constellation run " + dir + "/scenario.yaml --out " +
                          dir + "/out --quiet > " + dir + "/run.log 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "adcs_bench: run failed, see " << dir << "/run.log" << std::endl;
    return 0;
  }
  std::ifstream in(dir + "/out/summary.json");
  return nlohmann::json::parse(in)["sim_seconds_per_wall_second"].get<double>();
}

int constellation_comparison(int n, double duration_s) {
  std::printf("%d satellites as processes, %.0f simulated s, no recorder (2 runs each, best kept):\n", n,
              duration_s);
  double orbit = 0, adcs = 0;
  for (int trial = 0; trial < 2; ++trial) {
    orbit = std::max(orbit, constellation_speed(n, duration_s, false, 92));
    adcs = std::max(adcs, constellation_speed(n, duration_s, true, 93));
  }
  if (orbit <= 0 || adcs <= 0) return 1;
  std::printf("  orbit only  : %8.0fx real time\n", orbit);
  std::printf("  full ADCS   : %8.0fx real time  (x%.2f slower)\n", adcs, orbit / adcs);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(CS_SOURCE_DIR) + "/scenarios/wheels-survey-600km.yaml";
  double duration = -1;
  int constellation_n = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--constellation") && i + 1 < argc) {
      constellation_n = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) {
      g_csv = std::fopen(argv[++i], "w");
    } else if (!std::strcmp(argv[i], "--duration") && i + 1 < argc) {
      duration = std::atof(argv[++i]);
    } else {
      path = argv[i];
    }
  }
  if (constellation_n > 0) return constellation_comparison(constellation_n, duration > 0 ? duration : 1200);
  const cs::Scenario sc = cs::load_scenario(path);
  const cs::SatelliteSpec& spec = sc.satellites.at(0);
  if (!spec.adcs) {
    std::cerr << "adcs_bench: the first satellite of " << path << " has no adcs" << std::endl;
    return 2;
  }
  const double sim_s = duration > 0 ? duration : sc.duration_s;
  const auto steps = static_cast<std::uint64_t>(sim_s / sc.step_s + 0.5);
  cs::SatelliteSpec orbit_only = spec;
  orbit_only.inertia_kg_m2.reset();
  orbit_only.adcs.reset();
  orbit_only.wheels.reset();
  Stats att, rate;
  double peak = 0;
  const double wall_orbit = run(sc, orbit_only, steps, nullptr, nullptr, nullptr);
  const double wall_full = run(sc, spec, steps, &att, &rate, &peak);
  const double us_per_s = (wall_full - wall_orbit) / sim_s * 1e6;
  std::printf("scenario %s, satellite %s, %.0f simulated s\n", sc.name.c_str(), spec.id.c_str(), sim_s);
  std::printf("orbit only      : %8.3f s wall  (%.0f us per simulated s)\n", wall_orbit,
              wall_orbit / sim_s * 1e6);
  std::printf("orbit + ADCS    : %8.3f s wall  (%.0f us per simulated s)\n", wall_full,
              wall_full / sim_s * 1e6);
  std::printf("ADCS cost       : %8.1f us per simulated s  (target <= 100: %s)\n", us_per_s,
              us_per_s <= 100 ? "met" : "MISSED");
  std::printf("pointing in scan segments (%ld samples):\n", att.n);
  const cs::Vec3 am = att.mean(), as = att.sigma(), rm = rate.mean(), rs = rate.sigma();
  std::printf("  |dphi| deg   mean %.2e %.2e %.2e  sigma %.2e %.2e %.2e\n", am.x(), am.y(), am.z(), as.x(),
              as.y(), as.z());
  std::printf("  |domega| deg/s mean %.2e %.2e %.2e  sigma %.2e %.2e %.2e\n", rm.x(), rm.y(), rm.z(), rs.x(),
              rs.y(), rs.z());
  std::printf("  peak |dphi| over the run %.3e deg\n", peak);
  return 0;
}

// `constellation study ellipsoid SCENARIO [--out DIR] [...]`: the ellipsoid method of [AERO] §2.3 (MODELS.md
// §7) for the formation of a scenario — its chief (the satellite the others are placed relative to by HCW
// constants) and its first deputy give ω and k = ρ V² S / m; a grid over (r_x, r_yz) gives the stability
// degree and the peaks of the control ellipsoid; the last line is the optimum:
//   optimum r_x=<n> r_yz=<n> stability=<n> peak_u1=<n> peak_uyz=<n>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "formation/ellipsoid_study.h"
#include "models/aero_plates.h"
#include "scenario/scenario_loader.h"

namespace cs {
namespace fs = std::filesystem;

void add_study_command(CLI::App& app, StudyCommandOptions& o) {
  CLI::App* study = app.add_subcommand("study", "parameter studies of a scenario's formation");
  CLI::App* c = study->add_subcommand(
      "ellipsoid", "the ellipsoid method for the LQR weights ([AERO] 2.3): a grid over (r_x, r_yz)");
  study->require_subcommand(1);
  c->footer(
      "The last line printed is: optimum r_x=.. r_yz=.. stability=.. peak_u1=.. peak_uyz=.. (stability = "
      "max Re of the closed-loop eigenvalues, 1/s; peaks = peak |u1/k| and |u_yz/k| over the ellipsoid "
      "and one orbit). DIR/ellipsoid_grid.csv holds every grid point.");
  c->add_option("scenario", o.scenario, "scenario with a chief and a deputy placed by HCW constants")
      ->required();
  c->add_option("--out", o.out_dir, "folder for ellipsoid_grid.csv");
  c->add_option("--density", o.density_kg_m3,
                "density the controller assumes (default: the scenario's constant density, else 1e-11)");
  c->add_option("--grid", o.grid_points, "grid points per axis")->capture_default_str();
  c->add_option("--r-min", o.r_min, "smallest r_x, r_yz")->capture_default_str();
  c->add_option("--r-max", o.r_max, "largest r_x, r_yz")->capture_default_str();
  c->add_option("--sigma", o.sigma, "σ1..σ6 of (x, y, z, vx, vy, vz), m and m/s (σ4 is set to −2ω σ3)")
      ->expected(6);
  c->add_flag("--sigma-sweep", o.sigma_sweep,
              "also the best weights for σ1 = σ3 = 50..500 m (all σ scaled alike; [AERO] Fig. 15)");
}

int study_command(const StudyCommandOptions& o) {
  Scenario sc;
  try {
    sc = load_scenario(o.scenario);
  } catch (const std::exception& e) {
    std::cerr << e.what() << std::endl;
    return 2;
  }
  const SatelliteSpec* deputy = nullptr;
  for (const auto& s : sc.satellites)
    if (s.orbit.kind == InitialOrbit::Kind::kHcw) {
      deputy = &s;
      break;
    }
  if (!deputy) {
    std::cerr << o.scenario << ": no satellite is placed by HCW constants relative to a chief: no formation"
              << std::endl;
    return 2;
  }
  const SatelliteSpec* chief = sc.find(deputy->orbit.hcw_chief);
  const double mu = sc.environment.gravity.mu_m3_s2;
  const double a = chief->orbit.elements.a_m;
  EllipsoidStudyParams p;
  p.omega_rad_s = std::sqrt(mu / (a * a * a));
  double area = 0;
  for (const AeroPlate& pl : deputy->aero.plates) area += pl.area_m2;
  double rho = o.density_kg_m3;
  if (!(rho > 0))
    rho = sc.environment.atmosphere.kind == AtmosphereKind::kConstant
              ? sc.environment.atmosphere.constant_density_kg_m3
              : 1e-11;
  const double v = std::sqrt(mu / a);
  p.k_m_s2 = rho * v * v * area / deputy->mass_kg;
  double pmax = 0, gmax = 0;
  for (int i = 0; i <= 9000; ++i) {
    const double th = M_PI / 2 * i / 9000;
    pmax = std::max(pmax, std::abs(aero_p(th, deputy->aero.epsilon, deputy->aero.eta)));
    gmax = std::max(gmax, std::abs(aero_g(th, deputy->aero.epsilon, deputy->aero.eta)));
  }
  p.u1_max = pmax;
  p.uyz_max = 2 * gmax;
  if (o.sigma.size() == 6)
    for (int i = 0; i < 6; ++i) p.sigma[i] = o.sigma[i];
  p.grid_points = o.grid_points;
  p.r_min = o.r_min;
  p.r_max = o.r_max;
  std::printf(
      "formation %s -> %s: omega %.6e rad/s, k = rho V^2 S / m = %.4e m/s^2 (rho %.3g kg/m^3, S %.3g m^2, "
      "m %.3g kg); cylinder |u1| <= %.3f, |u_yz| <= %.3f\n",
      chief->id.c_str(), deputy->id.c_str(), p.omega_rad_s, p.k_m_s2, rho, area, deputy->mass_kg, p.u1_max,
      p.uyz_max);
  const EllipsoidStudyResult r = run_ellipsoid_study(p);
  if (!o.out_dir.empty()) {
    fs::create_directories(o.out_dir);
    std::ofstream csv(fs::path(o.out_dir) / "ellipsoid_grid.csv");
    csv << "r_x,r_yz,stability_1_s,peak_u1,peak_uyz,saturates\n";
    csv.precision(10);
    for (const auto& e : r.grid)
      csv << e.r_x << ',' << e.r_yz << ',' << e.stability_1_s << ',' << e.peak_u1 << ',' << e.peak_uyz << ','
          << (e.saturates ? 1 : 0) << '\n';
    csv.close();
    std::printf("grid: %s\n", (fs::path(o.out_dir) / "ellipsoid_grid.csv").c_str());
    std::fflush(stdout);
    // Contours like [AERO] Fig. 8 (Debian's matplotlib through /usr/bin/python3).
    const std::string grid = (fs::path(o.out_dir) / "ellipsoid_grid.csv").string(),
                      u1 = std::to_string(p.u1_max), uyz = std::to_string(p.uyz_max);
    const char* script =
        std::getenv("CS_ELLIPSOID_PLOT") ? std::getenv("CS_ELLIPSOID_PLOT") : CS_ELLIPSOID_PLOT;
    const pid_t pid = fork();
    if (pid == 0) {
      execl("/usr/bin/python3", "/usr/bin/python3", script, grid.c_str(), "--out", o.out_dir.c_str(),
            "--u1-max", u1.c_str(), "--uyz-max", uyz.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      std::fprintf(stderr, "constellation: the contour plot failed (%s)\n", script);
  }
  if (o.sigma_sweep) {
    std::ofstream csv;
    if (!o.out_dir.empty()) csv.open(fs::path(o.out_dir) / "ellipsoid_sigma_sweep.csv");
    if (csv) csv << "sigma_m,r_x,r_yz,stability_1_s,peak_u1,peak_uyz\n";
    std::printf("sigma sweep (best non-saturating weights):\n%10s %12s %12s %14s\n", "sigma (m)", "r_x",
                "r_yz", "stability");
    for (int s = 50; s <= 500; s += 50) {
      EllipsoidStudyParams q = p;
      for (double& x : q.sigma) x *= s / p.sigma[0];
      const EllipsoidStudyResult rs = run_ellipsoid_study(q);
      if (!rs.optimum) {
        std::printf("%10d %12s %12s %14s\n", s, "-", "-", "saturates");
        continue;
      }
      std::printf("%10d %12.4g %12.4g %14.6g\n", s, rs.optimum->r_x, rs.optimum->r_yz,
                  rs.optimum->stability_1_s);
      if (csv)
        csv << s << ',' << rs.optimum->r_x << ',' << rs.optimum->r_yz << ',' << rs.optimum->stability_1_s
            << ',' << rs.optimum->peak_u1 << ',' << rs.optimum->peak_uyz << '\n';
    }
  }
  if (!r.optimum) {
    std::cerr << "no weights on the grid keep the control ellipsoid inside the cylinder: widen --r-max"
              << std::endl;
    return 1;
  }
  const EllipsoidPoint& b = *r.optimum;
  std::printf("optimum r_x=%.4g r_yz=%.4g stability=%.6g peak_u1=%.4g peak_uyz=%.4g\n", b.r_x, b.r_yz,
              b.stability_1_s, b.peak_u1, b.peak_uyz);
  return 0;
}

}  // namespace cs

// Tests of the chief-reference plate allocation (common/formation/reference_plate_allocation.h): the round
// trip over the deputy's force surface, the nearest point for off-surface ũ against brute force (2-D over (θ,
// φ) and dense 1-D in the meridian), the edge-on chief, ũ = 0, t_yz = 0, the region helpers, input
// validation.
#include "formation/reference_plate_allocation.h"
#include "plate_command_expectations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "models/aero_plates.h"

namespace cs {
namespace {

constexpr double kEps = 0.1, kEta = 0.1;
constexpr double kDeg = M_PI / 180;

Vec3 plate_force(double theta, double phi, double eps = kEps, double eta = kEta) {
  const double g = aero_g(theta, eps, eta);
  return Vec3(aero_p(theta, eps, eta), g * std::cos(phi), g * std::sin(phi));
}

// dp/dθ and dr/dθ (r = |g| = −g) of eq. 8 for ε = η = 0.1, by central differences.
double dp(double theta) {
  const double h = 1e-6;
  return (aero_p(theta + h, kEps, kEta) - aero_p(theta - h, kEps, kEta)) / (2 * h);
}
double dr(double theta) {
  const double h = 1e-6;
  return -(aero_g(theta + h, kEps, kEta) - aero_g(theta - h, kEps, kEta)) / (2 * h);
}

// Brute force over a (θ, φ) grid of the deputy's plate: min |f_d − f_c − ũ|. Independent of the meridian
// argument of the library.
double brute_distance_2d(const Vec3& u, double theta_c, double phi_c, int n_theta, int n_phi) {
  const Vec3 t = u + plate_force(theta_c, phi_c);
  double best = INFINITY;
  for (int i = 0; i <= n_theta; ++i) {
    const double th = i * (M_PI / 2) / n_theta, p = aero_p(th, kEps, kEta), g = aero_g(th, kEps, kEta);
    for (int j = 0; j < n_phi; ++j) {
      const double ph = j * 2 * M_PI / n_phi;
      best = std::min(best, (Vec3(p, g * std::cos(ph), g * std::sin(ph)) - t).norm());
    }
  }
  return best;
}

// Dense 1-D brute force in the meridian half-plane of t: min over θ of |(p, |g|) − (t1, |t_yz|)|.
double brute_distance_meridian(const Vec3& u, double theta_c, double phi_c, int n) {
  const Vec3 t = u + plate_force(theta_c, phi_c);
  const double rho = std::hypot(t.y(), t.z());
  double best = INFINITY;
  for (int i = 0; i <= n; ++i) {
    const double th = i * (M_PI / 2) / n;
    best = std::min(best, std::hypot(aero_p(th, kEps, kEta) - t.x(), -aero_g(th, kEps, kEta) - rho));
  }
  return best;
}

TEST(ReferencePlateAllocation, RoundTripOverTheDeputysForceSurface) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> th(0, M_PI / 2), ph(0, 2 * M_PI);
  double worst = 0;
  int n = 0;
  std::vector<double> chief_thetas{0.0, 20 * kDeg, centred_chief_reference_theta(kEps, kEta), 60 * kDeg,
                                   M_PI / 2};
  for (int i = 0; i < 40; ++i) chief_thetas.push_back(th(rng));
  for (double tc : chief_thetas)
    for (int k = 0; k < 50; ++k) {
      const double pc = ph(rng), td = th(rng), pd = ph(rng);
      const Vec3 u = differential_force_per_k(td, pd, tc, pc, kEps, kEta);
      const PlateCommand c = allocate_deputy_plate(u, tc, pc, kEps, kEta);
      const double rel = (c.realised_u_tilde - u).norm() / u.norm();
      worst = std::max(worst, rel);
      ++n;
      EXPECT_LT(rel, 1e-9) << "theta_c " << tc << " theta_d " << td << " phi_d " << pd;
      EXPECT_FALSE(c.saturated);
      EXPECT_EQ(c.solutions, 1);
      EXPECT_EQ(c.theta_chief_rad, tc);
      EXPECT_NEAR(c.phi_chief_rad, pc, 1e-15);
      EXPECT_NEAR(c.theta_deputy_rad, td, 1e-9);  // p is strictly monotone: θ_d is unique
      EXPECT_NEAR(c.realised_u_tilde.norm(), u.norm(), 1e-12);
      EXPECT_LT(
          (c.realised_u_tilde - differential_force_per_k(c.theta_deputy_rad, c.phi_deputy_rad,
                                                         c.theta_chief_rad, c.phi_chief_rad, kEps, kEta))
              .norm(),
          1e-16);
      expect_angles_in_range(c);
    }
  std::printf("round trip: %d cases, worst relative error %.3g\n", n, worst);
}

TEST(ReferencePlateAllocation, OffSurfaceTargetsTakeTheNearestPoint) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> th(0, M_PI / 2), ph(0, 2 * M_PI), u1(-1.4, 0.6), uyz(-0.3, 0.3);
  constexpr int kTheta = 600, kPhi = 720;
  // Grid error of the 2-D brute force: half a cell along θ (|dc/dθ| ≤ 1.6) and along φ (|g| ≤ 0.13).
  const double grid_tol = 0.5 * (M_PI / 2 / kTheta) * 1.6 + 0.5 * (2 * M_PI / kPhi) * 0.13;
  for (int k = 0; k < 40; ++k) {
    const double tc = k < 4 ? (k == 0 ? 0.0 : k == 1 ? M_PI / 2 : k == 2 ? 30 * kDeg : 45 * kDeg) : th(rng);
    const double pc = ph(rng);
    const Vec3 u(u1(rng), uyz(rng), uyz(rng));
    const PlateCommand c = allocate_deputy_plate(u, tc, pc, kEps, kEta);
    const double residual = (c.realised_u_tilde - u).norm();
    EXPECT_DOUBLE_EQ(chief_reference_distance(u, tc, pc, kEps, kEta), residual);
    const double brute2 = brute_distance_2d(u, tc, pc, kTheta, kPhi);
    EXPECT_LE(residual, brute2 + 1e-13);
    EXPECT_LT(brute2 - residual, grid_tol);
    const double brute1 = brute_distance_meridian(u, tc, pc, 200000);
    EXPECT_LE(residual, brute1 + 1e-13);
    EXPECT_LT(brute1 - residual, 1e-8);
    EXPECT_TRUE(c.saturated) << "residual " << residual;
    EXPECT_EQ(c.solutions, 0);
    expect_angles_in_range(c);
  }
}

TEST(ReferencePlateAllocation, NearestPointOfTargetsJustOffTheSurfaceAndInsideTheSpindle) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> th(0.05, M_PI / 2 - 0.05), ph(0, 2 * M_PI), sgn(-1, 1);
  for (int k = 0; k < 100; ++k) {
    const double tc = th(rng), pc = ph(rng), td = th(rng), pd = ph(rng);
    const Vec3 on = differential_force_per_k(td, pd, tc, pc, kEps, kEta);
    // Along the surface's normal in the meridian (outwards or inwards) by δ: the nearest point stays (θ_d,
    // φ_d) for δ below the radius of curvature.
    const double a = dp(td), b = dr(td);  // tangent (p', r') of the meridian curve
    const double norm = std::hypot(a, b), delta = 1e-4 * sgn(rng);
    const Vec3 e_r(0, -std::cos(pd), -std::sin(pd));  // direction of the deputy's lateral force
    const Vec3 u = on + delta * (-b / norm * Vec3::UnitX() + a / norm * e_r);
    const PlateCommand c = allocate_deputy_plate(u, tc, pc, kEps, kEta);
    EXPECT_NEAR((c.realised_u_tilde - u).norm(), std::abs(delta), 1e-11);
    EXPECT_NEAR(c.theta_deputy_rad, td, 1e-9);
    EXPECT_TRUE(c.saturated);
  }
}

TEST(ReferencePlateAllocation, EdgeOnChiefOnlyBrakes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ph(0, 2 * M_PI), u1(-2, 2), uyz(-0.4, 0.4);
  for (int k = 0; k < 500; ++k) {
    const Vec3 u(u1(rng), uyz(rng), uyz(rng));
    const PlateCommand c = allocate_deputy_plate(u, 0.0, ph(rng), kEps, kEta);
    EXPECT_LE(c.realised_u_tilde.x(), 0.0);
    if (u.x() > 0) {
      EXPECT_TRUE(c.saturated);
    }
  }
  EXPECT_EQ(chief_reference_along_track_half_width(0.0, kEps, kEta), 0.0);
  EXPECT_NEAR(chief_reference_along_track_half_width(M_PI / 2, kEps, kEta), 0.0, 1e-15);
}

TEST(ReferencePlateAllocation, ZeroCommandGivesTheDeputyTheChiefsPlate) {
  for (double tc : {0.0, 1e-9, 10 * kDeg, 38 * kDeg, 70 * kDeg, M_PI / 2})
    for (double pc : {0.0, 1.0, 3.5, 2 * M_PI, -1.0, 13.0}) {
      const PlateCommand c = allocate_deputy_plate(Vec3::Zero(), tc, pc, kEps, kEta);
      EXPECT_EQ(c.theta_deputy_rad, c.theta_chief_rad);
      EXPECT_EQ(c.phi_deputy_rad, c.phi_chief_rad);
      EXPECT_EQ(c.theta_chief_rad, tc);
      EXPECT_NEAR(std::remainder(c.phi_chief_rad - pc, 2 * M_PI), 0.0, 1e-14);
      EXPECT_TRUE(c.realised_u_tilde.isZero(0));
      EXPECT_FALSE(c.saturated);
      EXPECT_EQ(c.solutions, 1);
      expect_angles_in_range(c);
    }
}

TEST(ReferencePlateAllocation, TargetOnTheAxisKeepsTheChiefsPhi) {
  // ũ_yz = −f_c,yz: t_yz = 0 exactly, every φ_d is as near; the law keeps φ_d = φ_c.
  for (double tc : {20 * kDeg, 50 * kDeg})
    for (double u1 : {-1.0, -0.3, 0.2}) {
      const double pc = 0.75, gc = aero_g(tc, kEps, kEta);
      const Vec3 u(u1, -gc * std::cos(pc), -gc * std::sin(pc));
      const PlateCommand c = allocate_deputy_plate(u, tc, pc, kEps, kEta);
      EXPECT_EQ(c.phi_deputy_rad, c.phi_chief_rad);
      // Residual: the distance from (t1, 0) to the meridian curve (p, |g|).
      EXPECT_NEAR((c.realised_u_tilde - u).norm(), brute_distance_meridian(u, tc, pc, 200000), 1e-8);
    }
}

TEST(ReferencePlateAllocation, RegionHelpers) {
  const double big_p = max_along_track_per_k(kEps, kEta);
  const double tc = centred_chief_reference_theta(kEps, kEta);
  EXPECT_NEAR(aero_p(tc, kEps, kEta), -big_p / 2, 1e-14);
  EXPECT_NEAR(chief_reference_along_track_half_width(tc, kEps, kEta), big_p / 2, 1e-14);
  for (double other : {10 * kDeg, 30 * kDeg, 50 * kDeg, 80 * kDeg})
    EXPECT_LT(chief_reference_along_track_half_width(other, kEps, kEta), big_p / 2);
  std::printf("centred reference theta_c = %.6f deg, half-width %.6f, |g(theta_c)| = %.6f\n", tc / kDeg,
              big_p / 2, -aero_g(tc, kEps, kEta));

  const std::vector<PairMeridianSample> pair = reachable_meridian_pair(kEps, kEta, 40);
  ASSERT_EQ(pair.size(), 41u);
  EXPECT_EQ(pair.front().u1, -big_p);
  EXPECT_EQ(pair.back().u1, big_p);
  EXPECT_NEAR(pair[20].u1, 0.0, 1e-15);
  EXPECT_NEAR(pair[20].uyz_max, max_out_of_plane_per_k(0.0, kEps, kEta), 1e-15);
  EXPECT_NEAR(pair[20].uyz_max, 0.24, 0.005);  // [AERO]'s 0.24
  for (const PairMeridianSample& s : pair) {
    EXPECT_GE(s.uyz_max, s.uyz_min_paper);
    EXPECT_GE(s.uyz_min_paper, 0.0);
  }

  // Every point of the chief-reference loop, put in the meridian plane through e = −(cos φ_c, sin φ_c), is
  // realised exactly.
  for (double theta_c : {0.0, 25 * kDeg, tc, 75 * kDeg}) {
    const double pc = 2.0;
    const Vec3 e(0, -std::cos(pc), -std::sin(pc));
    const auto loop = reachable_meridian_chief_reference(theta_c, kEps, kEta, 64);
    ASSERT_EQ(loop.size(), 130u);
    EXPECT_EQ(loop.front()[0], loop.back()[0]);
    EXPECT_EQ(loop.front()[1], loop.back()[1]);
    double u1_min = INFINITY, u1_max = -INFINITY;
    for (const auto& q : loop) {
      const Vec3 u = q[0] * Vec3::UnitX() + q[1] * e;
      const PlateCommand c = allocate_deputy_plate(u, theta_c, pc, kEps, kEta);
      EXPECT_LT((c.realised_u_tilde - u).norm(), 1e-12);
      // The pair mode may also put the chief at the reference: its region contains this one.
      EXPECT_LE(std::abs(q[1]), max_out_of_plane_per_k(q[0], kEps, kEta) + 1e-12);
      u1_min = std::min(u1_min, q[0]);
      u1_max = std::max(u1_max, q[0]);
    }
    EXPECT_NEAR(std::min(u1_max, -u1_min), chief_reference_along_track_half_width(theta_c, kEps, kEta),
                1e-14);
  }
}

TEST(ReferencePlateAllocation, OtherPlateParameters) {
  // Pure diffuse (ε = 0) and pure specular (ε = 1), and no lateral force at all (ε = η = 0).
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> th(0, M_PI / 2), ph(0, 2 * M_PI);
  for (auto [eps, eta] : {std::pair{0.0, 0.1}, std::pair{1.0, 0.0}, std::pair{0.3, 0.5}, std::pair{0.0, 0.0}})
    for (int k = 0; k < 50; ++k) {
      const double tc = th(rng), pc = ph(rng), td = th(rng), pd = ph(rng);
      const Vec3 u = differential_force_per_k(td, pd, tc, pc, eps, eta);
      const PlateCommand c = allocate_deputy_plate(u, tc, pc, eps, eta);
      EXPECT_LT((c.realised_u_tilde - u).norm(), 1e-9 * u.norm() + 1e-15) << eps << ' ' << eta;
      EXPECT_FALSE(c.saturated);
    }
}

TEST(ReferencePlateAllocation, Deterministic) {
  const Vec3 u(-0.4, 0.07, -0.02);
  const PlateCommand a = allocate_deputy_plate(u, 0.6, 1.1, kEps, kEta),
                     b = allocate_deputy_plate(u, 0.6, 1.1, kEps, kEta);
  EXPECT_EQ(a.theta_deputy_rad, b.theta_deputy_rad);
  EXPECT_EQ(a.phi_deputy_rad, b.phi_deputy_rad);
  EXPECT_EQ(a.realised_u_tilde, b.realised_u_tilde);
}

TEST(ReferencePlateAllocation, RejectsInvalidInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Vec3 u(0.1, 0.0, 0.05);
  for (double eps : {-0.1, 1.1, nan})
    EXPECT_THROW(allocate_deputy_plate(u, 0.5, 0.0, eps, kEta), std::invalid_argument);
  for (double eta : {-0.1, inf, nan})
    EXPECT_THROW(allocate_deputy_plate(u, 0.5, 0.0, kEps, eta), std::invalid_argument);
  for (const Vec3& bad : {Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3(0, 0, -inf)})
    EXPECT_THROW(allocate_deputy_plate(bad, 0.5, 0.0, kEps, kEta), std::invalid_argument);
  for (double tc : {-1e-3, M_PI / 2 + 1e-3, nan})
    EXPECT_THROW(allocate_deputy_plate(u, tc, 0.0, kEps, kEta), std::invalid_argument);
  for (double pc : {nan, inf})
    EXPECT_THROW(allocate_deputy_plate(u, 0.5, pc, kEps, kEta), std::invalid_argument);
  EXPECT_THROW(chief_reference_distance(u, 0.5, 0.0, -1, kEta), std::invalid_argument);
  EXPECT_THROW(chief_reference_along_track_half_width(2.0, kEps, kEta), std::invalid_argument);
  EXPECT_THROW(centred_chief_reference_theta(kEps, -1), std::invalid_argument);
  EXPECT_THROW(reachable_meridian_pair(kEps, kEta, 0), std::invalid_argument);
  EXPECT_THROW(reachable_meridian_chief_reference(0.5, kEps, kEta, 0), std::invalid_argument);
  EXPECT_THROW(reachable_meridian_chief_reference(0.5, 2.0, kEta, 8), std::invalid_argument);
}

}  // namespace
}  // namespace cs

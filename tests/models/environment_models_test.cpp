// Tests of EnvironmentModels::sample: it combines the chosen models (exponential or GOST density, dipole or
// IGRF field, Sun, cylindrical or conical shadow, relative wind) exactly as the models alone give them.
#include "models/environment_models.h"

#include <gtest/gtest.h>

#include "math/time_scales.h"
#include "models/sun_model.h"

namespace cs {
namespace {

EnvironmentConfig config() {
  EnvironmentConfig c;
  c.epoch_jd_utc = julian_date(2012, 1, 1, 0, 0, 0);
  c.earth.angle_at_epoch_rad = gmst_rad(c.epoch_jd_utc);
  c.shadow = ShadowModel::kCylindrical;
  return c;
}

StateVector leo_state() {
  StateVector s;
  s.r_m = Vec3(3000e3, -4000e3, 4200e3);
  s.v_m_s = Vec3(0, 5000, 5000);
  return s;
}

TEST(EnvironmentModels, SampleCombinesTheModels) {
  const EnvironmentConfig c = config();
  EnvironmentModels env(c);
  const StateVector s = leo_state();
  const double t = 5000;
  const EnvironmentSampleData d = env.sample(s, t);
  EXPECT_EQ(d.altitude_m, geodetic_altitude_m(s.r_m));
  EXPECT_EQ(d.density_kg_m3, exponential_density(d.altitude_m).density_kg_m3);
  EXPECT_EQ(d.density_scale_height_m, exponential_density(d.altitude_m).scale_height_m);
  EXPECT_EQ(env.density_at(s.r_m, t).density_kg_m3, d.density_kg_m3);
  EXPECT_EQ(d.b_eci_T, dipole_field_eci(c.dipole, s.r_m, c.earth.angle_rad(t)));
  EXPECT_GT(d.b_eci_T.norm(), 1e-5);
  EXPECT_EQ(d.sun_dir_eci, sun_direction_eci(c.epoch_jd_utc + t / 86400));
  EXPECT_EQ(d.in_eclipse, in_cylindrical_shadow(s.r_m, d.sun_dir_eci, c.gravity.r_e_m));
  // A still atmosphere: the wind is −v.
  EXPECT_EQ(d.wind_eci_m_s, -s.v_m_s);
  const Vec3 toward_sun = d.sun_dir_eci * 6800e3, away = -toward_sun;
  EXPECT_FALSE(env.sample({toward_sun, Vec3::Zero()}, t).in_eclipse);
  EXPECT_TRUE(env.sample({away, Vec3::Zero()}, t).in_eclipse);
  EXPECT_EQ(env.sample({away, Vec3::Zero()}, t).illumination, 0.0);
}

TEST(EnvironmentModels, NoneKinds) {
  EnvironmentConfig c = config();
  c.atmosphere.kind = AtmosphereKind::kNone;
  c.magnetic = MagneticFieldKind::kNone;
  EnvironmentModels env(c);
  StateVector s;
  s.r_m = Vec3(6711e3, 0, 0);
  const EnvironmentSampleData d = env.sample(s, 10);
  EXPECT_EQ(d.density_kg_m3, 0);
  EXPECT_EQ(d.density_scale_height_m, 0);
  EXPECT_EQ(d.b_eci_T, Vec3::Zero());
  EXPECT_EQ(env.density_at(s.r_m, 10).density_kg_m3, 0);
  c.atmosphere.kind = AtmosphereKind::kConstant;
  EXPECT_EQ(EnvironmentModels(c).sample(s, 10).density_kg_m3, c.atmosphere.constant_density_kg_m3);
}

TEST(EnvironmentModels, IgrfGostConicalAndCorotatingWind) {
  EnvironmentConfig c = config();
  c.magnetic = MagneticFieldKind::kIgrf;
  c.igrf_degree = 13;
  c.atmosphere.kind = AtmosphereKind::kGost;
  c.atmosphere.corotating = true;
  c.shadow = ShadowModel::kConical;
  c.space_weather.f107 = 125;
  c.space_weather.f107_avg = 125;
  c.space_weather.kp = 2;
  EnvironmentModels env(c);
  const StateVector s = leo_state();
  const double t = 4321;
  const double jd = c.epoch_jd_utc + t / 86400;
  const EnvironmentSampleData d = env.sample(s, t);
  // The field is IGRF-14 re-timed to t, in ECI.
  const IgrfField igrf(load_igrf_coefficients(c.data_dir + "/igrf/igrf14coeffs.txt"), 13,
                       decimal_year_from_jd_utc(jd));
  EXPECT_EQ(d.b_eci_T, igrf.field_eci_T(s.r_m, c.earth.angle_rad(t)));
  // Order does not matter: another time in between gives the same value again.
  env.sample(s, 99999);
  EXPECT_EQ(env.sample(s, t).b_eci_T, d.b_eci_T);
  // The density is GOST at the Earth-fixed position with the Sun of t.
  const GostAtmosphere gost = GostAtmosphere::load(c.data_dir + "/gost_atmosphere");
  const Vec3 r_ecef = eci_to_ecef(c.earth.angle_rad(t)) * s.r_m;
  SpaceWeatherSample sw = d.space_weather;
  EXPECT_EQ(sw.f107_sfu, 125);
  EXPECT_EQ(sw.f81_sfu, 125);
  EXPECT_EQ(d.density_kg_m3, gost.density(geodetic_altitude_m(r_ecef), r_ecef, jd,
                                          sun_ra_dec_from_direction(sun_direction_eci(jd)), sw)
                                 .density_kg_m3);
  EXPECT_GT(d.density_scale_height_m, 0);
  // Conical shadow fraction and the corotating wind.
  EXPECT_EQ(d.illumination, illuminated_fraction_conical(s.r_m, sun_position(jd).r_eci_m, c.gravity.r_e_m));
  EXPECT_EQ(d.wind_eci_m_s, Vec3(Vec3(0, 0, c.earth.rate_rad_s).cross(s.r_m) - s.v_m_s));
  EXPECT_NE(env.description().find("IGRF-14 degree 13"), std::string::npos);
  EXPECT_NE(env.description().find("gost"), std::string::npos);
}

TEST(EnvironmentModels, MissingDataIsAClearError) {
  EnvironmentConfig c = config();
  c.magnetic = MagneticFieldKind::kIgrf;
  c.data_dir = "/nonexistent";
  try {
    EnvironmentModels env(c);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/igrf/igrf14coeffs.txt"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cs

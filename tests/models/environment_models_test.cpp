// Tests of EnvironmentModels::sample: density, dipole B at the Earth angle, Sun, eclipse, kNone kinds.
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
  return c;
}

TEST(EnvironmentModels, SampleCombinesTheModels) {
  const EnvironmentConfig c = config();
  const EnvironmentModels env(c);
  StateVector s;
  s.r_m = Vec3(3000e3, -4000e3, 4200e3);
  s.v_m_s = Vec3(0, 5000, 5000);
  const double t = 5000;
  const EnvironmentSampleData d = env.sample(s, t);
  EXPECT_EQ(d.altitude_m, geodetic_altitude_m(s.r_m));
  EXPECT_EQ(d.density_kg_m3, exponential_density(d.altitude_m).density_kg_m3);
  EXPECT_EQ(d.density_scale_height_m, exponential_density(d.altitude_m).scale_height_m);
  EXPECT_EQ(env.density_at(s.r_m).density_kg_m3, d.density_kg_m3);
  EXPECT_EQ(d.b_eci_T, dipole_field_eci(c.dipole, s.r_m, c.earth.angle_rad(t)));
  EXPECT_GT(d.b_eci_T.norm(), 1e-5);
  EXPECT_EQ(d.sun_dir_eci, sun_direction_eci(c.epoch_jd_utc + t / 86400));
  EXPECT_EQ(d.in_eclipse, in_cylindrical_shadow(s.r_m, d.sun_dir_eci, c.gravity.r_e_m));
  // In January the Sun is near RA 280°: a satellite on the +X side at low altitude is in the shadow only if
  // the Sun is behind it; check one point on each side.
  const Vec3 toward_sun = d.sun_dir_eci * 6800e3, away = -toward_sun;
  EXPECT_FALSE(env.sample({toward_sun, Vec3::Zero()}, t).in_eclipse);
  EXPECT_TRUE(env.sample({away, Vec3::Zero()}, t).in_eclipse);
}

TEST(EnvironmentModels, NoneKinds) {
  EnvironmentConfig c = config();
  c.atmosphere.kind = AtmosphereKind::kNone;
  c.magnetic = MagneticFieldKind::kNone;
  const EnvironmentModels env(c);
  StateVector s;
  s.r_m = Vec3(6711e3, 0, 0);
  const EnvironmentSampleData d = env.sample(s, 10);
  EXPECT_EQ(d.density_kg_m3, 0);
  EXPECT_EQ(d.density_scale_height_m, 0);
  EXPECT_EQ(d.b_eci_T, Vec3::Zero());
  EXPECT_EQ(env.density_at(s.r_m).density_kg_m3, 0);
  c.atmosphere.kind = AtmosphereKind::kConstant;
  EXPECT_EQ(EnvironmentModels(c).sample(s, 10).density_kg_m3, c.atmosphere.constant_density_kg_m3);
}

}  // namespace
}  // namespace cs

// Plain model structs <-> generated topic types.
#include "dds/message_conversions.h"

#include <string>

namespace cs::dds {

constellation::EnvironmentModel to_msg(const EnvironmentConfig& cfg, const std::string& run_id) {
  constellation::EnvironmentModel m;
  m.run_id(run_id);
  m.epoch_jd_utc(cfg.epoch_jd_utc);
  m.mu_m3_s2(cfg.gravity.mu_m3_s2);
  m.j2(cfg.gravity.j2);
  m.r_e_m(cfg.gravity.r_e_m);
  m.j2_enabled(cfg.gravity.j2_enabled);
  m.earth_rotation_rad_s(cfg.earth.rate_rad_s);
  m.earth_angle_at_epoch_rad(cfg.earth.angle_at_epoch_rad);
  m.atmosphere_corotates(cfg.atmosphere.corotating);
  m.atmosphere_model(to_string(cfg.atmosphere.kind));
  m.constant_density_kg_m3(cfg.atmosphere.constant_density_kg_m3);
  m.dipole_g10_nT(cfg.dipole.g10_nT);
  m.dipole_g11_nT(cfg.dipole.g11_nT);
  m.dipole_h11_nT(cfg.dipole.h11_nT);
  m.f107_sfu(cfg.space_weather.f107);
  m.f107_avg_sfu(cfg.space_weather.f107_avg);
  m.kp(cfg.space_weather.kp);
  m.igrf_degree(static_cast<std::uint16_t>(cfg.igrf_degree));
  m.magnetic_model(cfg.magnetic == MagneticFieldKind::kIgrf           ? "igrf"
                   : cfg.magnetic == MagneticFieldKind::kTiltedDipole ? "tilted-dipole"
                                                                      : "none");
  m.shadow_model(cfg.shadow == ShadowModel::kConical ? "conical" : "cylindrical");
  m.space_weather_table(cfg.space_weather.table_path.substr(0, 255));
  return m;
}

EnvironmentConfig from_msg(const constellation::EnvironmentModel& m) {
  EnvironmentConfig cfg;
  cfg.epoch_jd_utc = m.epoch_jd_utc();
  cfg.gravity.mu_m3_s2 = m.mu_m3_s2();
  cfg.gravity.j2 = m.j2();
  cfg.gravity.r_e_m = m.r_e_m();
  cfg.gravity.j2_enabled = m.j2_enabled();
  cfg.earth.rate_rad_s = m.earth_rotation_rad_s();
  cfg.earth.angle_at_epoch_rad = m.earth_angle_at_epoch_rad();
  cfg.atmosphere.corotating = m.atmosphere_corotates();
  const std::string atm = m.atmosphere_model().to_string();
  cfg.atmosphere.kind = atm == "constant"      ? AtmosphereKind::kConstant
                        : atm == "exponential" ? AtmosphereKind::kExponential
                        : atm == "gost"        ? AtmosphereKind::kGost
                                               : AtmosphereKind::kNone;
  cfg.atmosphere.constant_density_kg_m3 = m.constant_density_kg_m3();
  const std::string field = m.magnetic_model().to_string();
  cfg.magnetic = field == "tilted-dipole" ? MagneticFieldKind::kTiltedDipole
                 : field == "igrf"        ? MagneticFieldKind::kIgrf
                                          : MagneticFieldKind::kNone;
  cfg.igrf_degree = m.igrf_degree();
  cfg.shadow =
      m.shadow_model().to_string() == "cylindrical" ? ShadowModel::kCylindrical : ShadowModel::kConical;
  cfg.space_weather.table_path = m.space_weather_table().to_string();
  cfg.dipole.g10_nT = m.dipole_g10_nT();
  cfg.dipole.g11_nT = m.dipole_g11_nT();
  cfg.dipole.h11_nT = m.dipole_h11_nT();
  cfg.space_weather.f107 = m.f107_sfu();
  cfg.space_weather.f107_avg = m.f107_avg_sfu();
  cfg.space_weather.kp = m.kp();
  return cfg;
}

void fill_sample(const EnvironmentSampleData& s, constellation::EnvironmentSample* msg) {
  msg->density_kg_m3(s.density_kg_m3);
  msg->density_scale_height_m(s.density_scale_height_m);
  msg->altitude_m(s.altitude_m);
  msg->b_eci_T(to_array(s.b_eci_T));
  msg->sun_dir_eci(to_array(s.sun_dir_eci));
  msg->in_eclipse(s.in_eclipse);
  msg->illumination(s.illumination);
  msg->wind_eci_m_s(to_array(s.wind_eci_m_s));
  msg->f107_sfu(s.space_weather.f107_sfu);
  msg->f81_sfu(s.space_weather.f81_sfu);
  msg->kp(s.space_weather.kp_daily);
}

EnvironmentSampleData from_msg(const constellation::EnvironmentSample& m) {
  EnvironmentSampleData s;
  s.density_kg_m3 = m.density_kg_m3();
  s.density_scale_height_m = m.density_scale_height_m();
  s.altitude_m = m.altitude_m();
  s.b_eci_T = to_vec3(m.b_eci_T());
  s.sun_dir_eci = to_vec3(m.sun_dir_eci());
  s.in_eclipse = m.in_eclipse();
  s.illumination = m.illumination();
  s.wind_eci_m_s = to_vec3(m.wind_eci_m_s());
  s.space_weather.f107_sfu = m.f107_sfu();
  s.space_weather.f81_sfu = m.f81_sfu();
  s.space_weather.kp_daily = m.kp();
  return s;
}

}  // namespace cs::dds

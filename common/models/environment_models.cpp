// Per-satellite environment sample at t_k (density, dipole B, Sun, eclipse) — MODELS.md §11, ARCHITECTURE.md.
#include "models/environment_models.h"

#include "models/sun_model.h"

namespace cs {

DensitySample EnvironmentModels::density_at(const Vec3& r_eci_m) const {
  if (cfg_.atmosphere.kind == AtmosphereKind::kNone) return DensitySample{};
  return atmosphere_density(cfg_.atmosphere, geodetic_altitude_m(r_eci_m));
}

EnvironmentSampleData EnvironmentModels::sample(const StateVector& s_eci, double t_s) const {
  EnvironmentSampleData out;
  out.altitude_m = geodetic_altitude_m(s_eci.r_m);
  const DensitySample d = atmosphere_density(cfg_.atmosphere, out.altitude_m);
  out.density_kg_m3 = d.density_kg_m3;
  out.density_scale_height_m = d.scale_height_m;
  if (cfg_.magnetic == MagneticFieldKind::kTiltedDipole) {
    out.b_eci_T = dipole_field_eci(cfg_.dipole, s_eci.r_m, cfg_.earth.angle_rad(t_s));
  }
  out.sun_dir_eci = sun_direction_eci(cfg_.epoch_jd_utc + t_s / 86400.0);
  out.in_eclipse = in_cylindrical_shadow(s_eci.r_m, out.sun_dir_eci, cfg_.gravity.r_e_m);
  return out;
}

}  // namespace cs

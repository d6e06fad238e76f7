// The environment as plain models (no DDS): what the environment service evaluates for one satellite at t_k,
// and the constants every satellite's integrator uses — MODELS.md §11, ARCHITECTURE.md "Coupling".
#pragma once
#include "math/vector_types.h"
#include "models/atmosphere_model.h"
#include "models/earth_shape.h"
#include "models/gravity_model.h"
#include "models/magnetic_field.h"

namespace cs {

enum class MagneticFieldKind { kNone, kTiltedDipole };

struct SpaceWeather {
  double f107 = 150;      // daily F10.7 (sfu)
  double f107_avg = 150;  // 81-day mean
  double kp = 3;
};

struct EnvironmentConfig {
  double epoch_jd_utc = 2455927.5;  // 2012-01-01T00:00:00Z
  GravityModel gravity;
  EarthRotation earth;  // angle_at_epoch_rad = GMST(epoch)
  AtmosphereConfig atmosphere;
  MagneticFieldKind magnetic = MagneticFieldKind::kTiltedDipole;
  DipoleField dipole;
  SpaceWeather space_weather;
};

// Per-satellite, per-step environment values: what the environment service publishes for step k.
struct EnvironmentSampleData {
  double density_kg_m3 = 0;
  double density_scale_height_m = 0;  // 0: no altitude dependence
  double altitude_m = 0;              // geodetic altitude at which the density was evaluated
  Vec3 b_eci_T = Vec3::Zero();
  Vec3 sun_dir_eci = Vec3::UnitX();
  bool in_eclipse = false;
};

class EnvironmentModels {
 public:
  explicit EnvironmentModels(const EnvironmentConfig& cfg) : cfg_(cfg) {}
  const EnvironmentConfig& config() const { return cfg_; }
  EnvironmentSampleData sample(const StateVector& s_eci, double t_s) const;
  DensitySample density_at(const Vec3& r_eci_m) const;

 private:
  EnvironmentConfig cfg_;
};

}  // namespace cs

// One satellite's lock-step step: failures, orbit, attitude — see satellite_model.h.
#include "sim/satellite_model.h"

#include <stdexcept>

#include "math/frames.h"
#include "scenario/scenario_loader.h"

namespace cs {
namespace {

SpacecraftConfig spacecraft_of(const SatelliteSpec& spec) {
  SpacecraftConfig c;
  c.id = spec.id;
  c.mass_kg = spec.mass_kg;
  c.aero = spec.aero;
  c.q_body_to_lvlh = spec.q_body_to_lvlh;
  return c;
}

}  // namespace

SatelliteModel::SatelliteModel(const Scenario& sc, const SatelliteSpec& spec, const EnvironmentConfig& env)
    : id_(spec.id), orbit_(spacecraft_of(spec), env, sc.integrator, 0.0, initial_state_eci(sc, spec)) {
  if (spec.inertia_kg_m2)
    attitude_ =
        std::make_unique<SatelliteAttitude>(spec, env.gravity.mu_m3_s2, sc.run.seed, 0.0, orbit_.state());
}

std::string SatelliteModel::apply_failure(int wheel_1based, WheelFailureMode mode, double magnitude) {
  if (!attitude_) return "this satellite has no wheels";
  return attitude_->apply_failure(wheel_1based, mode, magnitude);
}

std::vector<std::string> SatelliteModel::apply_scheduled_failures(const Scenario& sc, std::uint64_t k) {
  std::vector<std::string> errors;
  for (const FailureSpec& f : sc.failures) {
    if (f.satellite != id_ || failure_step(sc, f) != k) continue;
    const std::string e = apply_failure(f.wheel, f.mode, f.magnitude_Nm);
    if (!e.empty()) errors.push_back(e);
  }
  return errors;
}

void SatelliteModel::advance(const EnvironmentSampleData& sample_at_tk, double t_next_s) {
  if (!attitude_) {
    orbit_.advance(sample_at_tk, t_next_s);
    return;
  }
  const StateVector orbit_k = orbit_.state();
  orbit_.hold_attitude_in_lvlh(Quat(eci_to_lvlh(orbit_k.r_m, orbit_k.v_m_s)) * attitude_->q_body_to_eci());
  orbit_.advance(sample_at_tk, t_next_s);
  attitude_->advance(orbit_k, t_next_s, orbit_.state(), sample_at_tk);
}

void SatelliteModel::advance_continuous(const EnvironmentModels& env, double t_next_s) {
  if (attitude_) throw std::logic_error("SatelliteModel: the continuous reference has no attitude dynamics");
  orbit_.advance_continuous(env, t_next_s);
}

Quat SatelliteModel::q_body_to_eci() const {
  return attitude_ ? attitude_->q_body_to_eci() : orbit_.q_body_to_eci();
}

Vec3 SatelliteModel::omega_body_rad_s() const {
  return attitude_ ? attitude_->omega_body_rad_s() : orbit_.omega_body_rad_s();
}

std::optional<AttitudeTelemetry> SatelliteModel::telemetry() const {
  if (!attitude_) return std::nullopt;
  return attitude_->telemetry(orbit_.state());
}

}  // namespace cs

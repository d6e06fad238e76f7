// Received-sample checks — see sample_checks.h.
#include "dds/sample_checks.h"

#include <array>
#include <cmath>

namespace cs::dds {
namespace {

template <std::size_t N>
bool finite(const std::array<double, N>& a) {
  for (double x : a)
    if (!std::isfinite(x)) return false;
  return true;
}

// The name of the first non-finite field among (name, finite?) pairs, as "non-finite <name>".
std::string first_non_finite(std::initializer_list<std::pair<const char*, bool>> fields) {
  for (const auto& [name, ok] : fields)
    if (!ok) return std::string("non-finite ") + name;
  return "";
}

}  // namespace

std::string non_finite_field(const constellation::SatelliteState& s) {
  return first_non_finite({{"t_s", std::isfinite(s.t_s())},
                           {"r_eci_m", finite(s.r_eci_m())},
                           {"v_eci_m_s", finite(s.v_eci_m_s())},
                           {"q_body_to_eci", finite(s.q_body_to_eci())},
                           {"omega_body_rad_s", finite(s.omega_body_rad_s())},
                           {"mass_kg", std::isfinite(s.mass_kg())}});
}

std::string non_finite_field(const constellation::EnvironmentSample& s) {
  return first_non_finite({{"t_s", std::isfinite(s.t_s())},
                           {"density_kg_m3", std::isfinite(s.density_kg_m3())},
                           {"density_scale_height_m", std::isfinite(s.density_scale_height_m())},
                           {"altitude_m", std::isfinite(s.altitude_m())},
                           {"b_eci_T", finite(s.b_eci_T())},
                           {"sun_dir_eci", finite(s.sun_dir_eci())},
                           {"illumination", std::isfinite(s.illumination())},
                           {"wind_eci_m_s", finite(s.wind_eci_m_s())},
                           {"f107_sfu", std::isfinite(s.f107_sfu())},
                           {"f81_sfu", std::isfinite(s.f81_sfu())},
                           {"kp", std::isfinite(s.kp())}});
}

std::string malformed_window(const constellation::EnvironmentSampleWindow& w, std::uint64_t window_steps) {
  const std::uint64_t W = window_steps < 1 ? 1 : window_steps;
  const auto& samples = w.samples();
  if (w.step() % W != 0)
    return "window starts at step " + std::to_string(w.step()) + ", not a multiple of " + std::to_string(W);
  if (samples.empty() || samples.size() > W)
    return "window of " + std::to_string(samples.size()) + " samples (1.." + std::to_string(W) + " expected)";
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const std::string which = "sample " + std::to_string(j);
    if (samples[j].sat_id() != w.sat_id())
      return which + " is for satellite \"" + samples[j].sat_id().to_string() + "\"";
    if (samples[j].step() != w.step() + j)
      return which + " is of step " + std::to_string(samples[j].step()) + ", expected " +
             std::to_string(w.step() + j);
    if (std::string why = non_finite_field(samples[j]); !why.empty()) return which + ": " + why;
  }
  return "";
}

std::string non_finite_field(const constellation::RelativeState& s) {
  return first_non_finite({{"t_s", std::isfinite(s.t_s())},
                           {"r_lvlh_m", finite(s.r_lvlh_m())},
                           {"v_lvlh_m_s", finite(s.v_lvlh_m_s())},
                           {"aero_accel_lvlh_m_s2", finite(s.aero_accel_lvlh_m_s2())}});
}

std::string non_finite_field(const constellation::AttitudeCommand& s) {
  return first_non_finite({{"t_s", std::isfinite(s.t_s())},
                           {"plate_normal_lvlh", finite(s.plate_normal_lvlh())},
                           {"q_body_to_lvlh", finite(s.q_body_to_lvlh())},
                           {"theta_rad", std::isfinite(s.theta_rad())},
                           {"phi_rad", std::isfinite(s.phi_rad())}});
}

std::string wrong_sender(const std::string& sender, const std::string& owner) {
  if (sender == owner) return "";
  return "sent by " + (sender.empty() ? std::string("a participant outside the run") : sender) + ", not by " +
         owner;
}

std::string StepSequence::accept(std::uint64_t step) {
  if (step != next_) return "step " + std::to_string(step) + ", expected " + std::to_string(next_);
  next_ += stride_;
  return "";
}

}  // namespace cs::dds

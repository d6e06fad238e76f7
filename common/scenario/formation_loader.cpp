// The `formation` block of a scenario — see formation_loader.h.
#include "scenario/formation_loader.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace cs {
namespace {

using yaml_schema::format_number;
using yaml_schema::join;
using yaml_schema::Map;
using yaml_schema::Range;
using yaml_schema::Value;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

const std::vector<std::string> kAllocationNames = {"pair", "chief-reference"};
const std::vector<std::string> kRealisationNames = {"follow", "adcs"};

const SatelliteSpec& member(const Scenario& sc, const Value& id_value) {
  const std::string id = id_value.string();
  if (const SatelliteSpec* s = sc.find(id)) return *s;
  std::vector<std::string> ids;
  for (const auto& s : sc.satellites) ids.push_back(s.id);
  std::string msg = "unknown satellite '" + id + "': no satellite has this id";
  if (const auto c = yaml_schema::closest(id, ids)) msg += ", did you mean '" + *c + "'?";
  id_value.fail(msg + " (ids: " + join(ids) + ")");
}

void check_plate(const SatelliteSpec& s, const Value& at) {
  if (s.aero.plates.empty()) {
    at.fail("formation member '" + s.id +
            "' has no aero plate: the controller turns the first plate of aero.plates to make its force");
  }
}

void check_realisation(const FormationSpec& f, const SatelliteSpec& s, const Value& at) {
  if (f.realisation == AttitudeRealisation::kFollow && s.inertia_kg_m2) {
    at.fail("formation member '" + s.id + "' has attitude dynamics (inertia_kg_m2), but formation.attitude." +
            "realisation is 'follow' (attitude without dynamics); use realisation 'adcs' with its "
            "adcs.guidance " +
            "mode 'commanded', or remove its attitude hardware");
  }
  if (f.realisation == AttitudeRealisation::kAdcs &&
      !(s.adcs && s.adcs->guidance.mode == GuidanceMode::kCommanded)) {
    at.fail(
        "formation.attitude.realisation is 'adcs', but member '" + s.id +
        "' has no adcs with guidance mode 'commanded' (its ADCS must follow the plate attitude commands)");
  }
}

void read_controller(const Value& v, FormationSpec& f, double step_s) {
  const Map m = v.map({"period_s", "assumed_density_kg_m3", "k_m_s2", "omega_rad_s", "r_x", "r_yz",
                       "allocation", "chief_reference_theta_deg", "chief_reference_phi_deg"});
  if (const auto x = m.get("period_s")) {
    f.controller_period_s = x->number(Range::positive());
    const double n = std::round(f.controller_period_s / step_s);
    if (!(n >= 1 && std::abs(f.controller_period_s - n * step_s) <= 1e-9 * f.controller_period_s)) {
      x->fail("must be a whole multiple of step_s = " + format_number(step_s) + " s, got " +
              format_number(f.controller_period_s) + " s");
    }
  }
  if (m.has("assumed_density_kg_m3") && m.has("k_m_s2")) {
    m.fail_at_key("k_m_s2", "give either assumed_density_kg_m3 (k = rho V^2 S / m) or k_m_s2, not both");
  }
  if (const auto x = m.get("assumed_density_kg_m3")) f.assumed_density_kg_m3 = x->number(Range::positive());
  if (const auto x = m.get("k_m_s2")) f.k_m_s2 = x->number(Range::positive());
  if (const auto x = m.get("omega_rad_s")) f.omega_rad_s = x->number(Range::positive());
  if (const auto x = m.get("r_x")) f.r_x = x->number(Range::positive());
  if (const auto x = m.get("r_yz")) f.r_yz = x->number(Range::positive());
  if (const auto x = m.get("allocation"))
    f.allocation = static_cast<PlateAllocationMode>(x->choice(kAllocationNames));
  const bool reference = f.allocation == PlateAllocationMode::kChiefReference;
  for (const char* key : {"chief_reference_theta_deg", "chief_reference_phi_deg"}) {
    if (const auto x = m.get(key); x && !reference) {
      x->fail("only used by allocation 'chief-reference'; the allocation here is 'pair'" +
              std::string(m.has("allocation") ? "" : " (the default)"));
    }
  }
  if (const auto x = m.get("chief_reference_theta_deg"))
    f.chief_reference_theta_rad = x->number(Range::closed(0, 90)) * kDeg;
  if (const auto x = m.get("chief_reference_phi_deg"))
    f.chief_reference_phi_rad = x->number(Range::half_open(0, 360)) * kDeg;
  if (reference && !m.has("chief_reference_theta_deg")) {
    m.self().fail(
        "allocation 'chief-reference' needs chief_reference_theta_deg (and optionally "
        "chief_reference_phi_deg): the chief's fixed plate attitude");
  }
}

void read_attitude(const Value& v, FormationSpec& f) {
  const Map m = v.map({"realisation", "max_accel_deg_s2", "max_rate_deg_s"});
  if (const auto x = m.get("realisation"))
    f.realisation = static_cast<AttitudeRealisation>(x->choice(kRealisationNames));
  for (const char* key : {"max_accel_deg_s2", "max_rate_deg_s"}) {
    if (const auto x = m.get(key); x && f.realisation == AttitudeRealisation::kAdcs) {
      x->fail(
          "only used by realisation 'follow'; with 'adcs' the limits are each member's "
          "adcs.guidance.max_accel_deg_s2 / max_rate_deg_s");
    }
  }
  if (const auto x = m.get("max_accel_deg_s2")) f.max_accel_rad_s2 = x->number(Range::positive()) * kDeg;
  if (const auto x = m.get("max_rate_deg_s")) f.max_rate_rad_s = x->number(Range::positive()) * kDeg;
}

}  // namespace

FormationSpec read_formation(const Value& v, const Scenario& sc) {
  const Map m = v.map({"chief", "deputies", "controller", "attitude", "navigation", "study"});
  FormationSpec f;
  const Value chief_value = m.require("chief");
  const SatelliteSpec& chief = member(sc, chief_value);
  f.chief = chief.id;
  if (const auto x = m.get("controller")) read_controller(*x, f, sc.step_s);
  if (const auto x = m.get("attitude")) read_attitude(*x, f);
  if (const auto x = m.get("navigation")) {
    const Map n = x->map({"position_noise_m", "velocity_noise_m_s"});
    if (const auto y = n.get("position_noise_m")) f.position_noise_m = y->number(Range::at_least(0));
    if (const auto y = n.get("velocity_noise_m_s")) f.velocity_noise_m_s = y->number(Range::at_least(0));
  }
  if (const auto x = m.get("study")) {
    const Map s = x->map({"sigma"});
    if (const auto y = s.get("sigma")) {
      const std::vector<double> sigma = y->numbers(6, Range::at_least(0));
      std::copy(sigma.begin(), sigma.end(), f.study_sigma.begin());
    }
  }
  if (chief.orbit.kind == InitialOrbit::Kind::kHcw) {
    chief_value.fail("chief '" + chief.id +
                     "' is placed by hcw; the chief's orbit must be given by elements " +
                     "or eci (the controller's LVLH frame and rate are the chief's)");
  }
  check_plate(chief, chief_value);
  check_realisation(f, chief, chief_value);

  const Value list = m.require("deputies");
  const std::vector<Value> items = list.list();
  if (items.empty()) list.fail("expected at least one deputy, got an empty list");
  std::set<std::string> seen;
  for (const Value& item : items) {
    const Map d = item.map({"id", "target_c_m"});
    const Value id_value = d.require("id");
    const SatelliteSpec& dep = member(sc, id_value);
    if (dep.id == f.chief) id_value.fail("the chief '" + dep.id + "' cannot be its own deputy");
    if (!seen.insert(dep.id).second) id_value.fail("deputy '" + dep.id + "' is listed twice");
    check_plate(dep, id_value);
    check_realisation(f, dep, id_value);
    FormationDeputySpec ds;
    ds.id = dep.id;
    const std::vector<double> c = d.require("target_c_m").numbers(6);
    std::copy(c.begin(), c.end(), ds.target_c_m.begin());
    f.deputies.push_back(ds);
  }
  if (f.allocation == PlateAllocationMode::kPair && f.deputies.size() > 1) {
    list.fail("allocation 'pair' chooses both plates of one chief-deputy pair; with " +
              std::to_string(f.deputies.size()) +
              " deputies set formation.controller.allocation: chief-reference and chief_reference_theta_deg");
  }
  return f;
}

}  // namespace cs

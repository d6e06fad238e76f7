// The chief's side of a formation (FormationSpec of the scenario, [AERO] §2): one FormationController per
// deputy with the controller's own assumptions (ω of the chief's orbit, k = ρ̂ V² S / m), run at every
// controller step on the deputies' measured relative states, giving an attitude command per member and a
// report per deputy. Used as it is by the chief's satellite process and by the single-process reference.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formation/formation_controller.h"
#include "scenario/scenario.h"

namespace cs {

// Steps between controller steps: formation.controller_period_s / step_s (≥ 1).
std::uint64_t formation_period_steps(const Scenario& sc);

// The controller's configuration for one deputy of the scenario's formation.
FormationControllerConfig formation_controller_config(const Scenario& sc, const FormationDeputySpec& deputy);

struct MemberAttitudeCommand {
  std::string target_id;
  Vec3 plate_normal_lvlh = Vec3::UnitY();
  Quat q_body_to_lvlh = Quat::Identity();
  double theta_rad = 0, phi_rad = 0;
};

struct DeputyControlReport {
  std::string deputy_id;
  RelativeState measured;
  FormationCommand command;
};

struct FormationStepOutput {
  std::vector<MemberAttitudeCommand> commands;  // the chief first, then the deputies in formation order
  std::vector<DeputyControlReport> reports;     // one per deputy, formation order
};

class FormationCommander {
 public:
  explicit FormationCommander(const Scenario& sc);  // sc.formation must be set

  std::uint64_t period_steps() const { return period_steps_; }
  bool is_controller_step(std::uint64_t k) const { return k % period_steps_ == 0; }
  // measured[i] is deputy i's (formation order) relative state at t_s.
  FormationStepOutput command(double t_s, const std::vector<RelativeState>& measured) const;
  const std::vector<FormationController>& controllers() const { return controllers_; }

 private:
  const FormationSpec& spec_;
  const SatelliteSpec& chief_;
  std::vector<const SatelliteSpec*> deputies_;
  std::vector<FormationController> controllers_;
  std::uint64_t period_steps_ = 1;
};

}  // namespace cs

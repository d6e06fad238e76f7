// The chief's formation controller: HCW desired motion, LQR feedback, plate allocation — [AERO] §2.
#include "formation/formation_controller.h"

#include <stdexcept>

#include "formation/reference_plate_allocation.h"

namespace cs {

FormationController::FormationController(const FormationControllerConfig& cfg)
    : cfg_(cfg), lqr_(solve_hcw_lqr(cfg.omega_rad_s, cfg.r_x, cfg.r_yz)) {
  if (!(cfg.k_m_s2 > 0)) throw std::invalid_argument("FormationController: k must be > 0");
}

FormationCommand FormationController::command(double t_s, const RelativeState& deputy_lvlh) const {
  FormationCommand c;
  c.desired = hcw_state(cfg_.target, cfg_.omega_rad_s, t_s);
  c.deviation << deputy_lvlh.r_lvlh_m - c.desired.r_lvlh_m, deputy_lvlh.v_lvlh_m_s - c.desired.v_lvlh_m_s;
  c.u_commanded_m_s2 = -lqr_.K * c.deviation;
  const Vec3 u_tilde = c.u_commanded_m_s2 / cfg_.k_m_s2;
  c.plates = cfg_.chief_reference ? allocate_deputy_plate(u_tilde, cfg_.chief_theta_rad, cfg_.chief_phi_rad,
                                                          cfg_.epsilon, cfg_.eta)
                                  : allocate_plate_attitudes(u_tilde, cfg_.epsilon, cfg_.eta);
  c.u_realised_m_s2 = cfg_.k_m_s2 * c.plates.realised_u_tilde;
  return c;
}

}  // namespace cs

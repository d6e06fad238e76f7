// Relative navigation of a deputy: truth + seeded noise — see relative_navigation.h.
#include "formation/relative_navigation.h"

namespace cs {

RelativeNavigation::RelativeNavigation(double position_noise_m, double velocity_noise_m_s,
                                       std::uint64_t run_seed, const std::string& deputy_id)
    : sigma_r_(position_noise_m),
      sigma_v_(velocity_noise_m_s),
      noise_(splitmix64(run_seed ^ fnv1a64("relative-navigation/" + deputy_id))) {}

RelativeState RelativeNavigation::measure(const StateVector& chief_eci, const StateVector& deputy_eci) {
  RelativeState s = relative_state_lvlh(chief_eci, deputy_eci);
  if (sigma_r_ > 0)
    for (int i = 0; i < 3; ++i) s.r_lvlh_m[i] += sigma_r_ * noise_.next();
  if (sigma_v_ > 0)
    for (int i = 0; i < 3; ++i) s.v_lvlh_m_s[i] += sigma_v_ * noise_.next();
  return s;
}

}  // namespace cs

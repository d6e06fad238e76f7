// Plate normal → member attitude — see plate_attitude.h.
#include "formation/plate_attitude.h"

#include <stdexcept>

namespace cs {

Quat plate_attitude_in_lvlh(const Quat& q_nominal_body_to_lvlh, const Vec3& plate_normal_body,
                            const Vec3& commanded_normal_lvlh) {
  if (!(plate_normal_body.norm() > 0) || !(commanded_normal_lvlh.norm() > 0))
    throw std::invalid_argument("plate_attitude_in_lvlh: zero normal");
  const Vec3 from = (q_nominal_body_to_lvlh * plate_normal_body).normalized();
  Vec3 to = commanded_normal_lvlh.normalized();
  if (from.dot(to) < 0) to = -to;
  return (Quat::FromTwoVectors(from, to) * q_nominal_body_to_lvlh).normalized();
}

}  // namespace cs

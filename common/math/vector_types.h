// Short names for the Eigen types used everywhere: 3-vectors (SI units; the frame is in the variable's name).
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace cs {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Position and velocity in one frame (ECI unless the variable name says otherwise).
struct StateVector {
  Vec3 r_m = Vec3::Zero();
  Vec3 v_m_s = Vec3::Zero();
};
}  // namespace cs

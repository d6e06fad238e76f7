// Conversions between the plain model structs (common/models) and the generated topic types (idl/).
#pragma once
#include <array>

#include "EnvironmentModel.h"
#include "EnvironmentSample.h"
#include "SatelliteState.h"
#include "models/environment_models.h"

namespace cs::dds {

inline std::array<double, 3> to_array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 to_vec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
inline std::array<double, 4> to_array(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

constellation::EnvironmentModel to_msg(const EnvironmentConfig& cfg, const std::string& run_id);
// The constants a satellite's integrator needs, from the environment's model description.
EnvironmentConfig from_msg(const constellation::EnvironmentModel& m);

void fill_sample(const EnvironmentSampleData& s, constellation::EnvironmentSample* msg);
EnvironmentSampleData from_msg(const constellation::EnvironmentSample& m);

}  // namespace cs::dds

// Earth rotation (ECI <-> ECEF about Z) and geodetic altitude above the WGS-84 ellipsoid — MODELS.md §1, §11.
#pragma once
#include "math/vector_types.h"

namespace cs {

struct EarthRotation {
  double rate_rad_s = 7.2921159e-5;
  double angle_at_epoch_rad = 0;  // GMST at the scenario epoch
  double angle_rad(double t_s) const { return angle_at_epoch_rad + rate_rad_s * t_s; }
};

Mat3 eci_to_ecef(double earth_angle_rad);

// Height above the WGS-84 ellipsoid of an ECEF (or ECI: height does not depend on longitude) position.
double geodetic_altitude_m(const Vec3& r_m);

}  // namespace cs

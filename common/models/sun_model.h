// Sun direction (low-precision solar ephemeris of the Astronomical Almanac, ~0.01°) and a cylindrical Earth
// shadow test — MODELS.md §11.
#pragma once
#include "math/vector_types.h"

namespace cs {

// Unit vector from the Earth's centre to the Sun in ECI at a Julian date (TT ≈ UTC + 69.184 s is ignored).
Vec3 sun_direction_eci(double jd);

// True when the satellite is inside the Earth's cylindrical shadow.
bool in_cylindrical_shadow(const Vec3& r_eci_m, const Vec3& sun_dir_eci, double earth_radius_m);

}  // namespace cs

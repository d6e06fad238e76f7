// Keplerian elements <-> ECI state, and the closed-form two-body propagation (universal variables) used as an
// independent reference by the tests.
#pragma once
#include "math/vector_types.h"

namespace cs {

struct KeplerElements {
  double a_m = 0;               // semi-major axis
  double e = 0;                 // eccentricity, 0 <= e < 1
  double i_rad = 0;             // inclination
  double raan_rad = 0;          // right ascension of the ascending node
  double argp_rad = 0;          // argument of periapsis
  double true_anomaly_rad = 0;  // true anomaly at the epoch
};

StateVector elements_to_eci(const KeplerElements& el, double mu_m3_s2);
KeplerElements eci_to_elements(const StateVector& s, double mu_m3_s2);

// Two-body state after dt seconds (exact up to rounding; any conic with e < 1).
StateVector kepler_propagate(const StateVector& s0, double dt_s, double mu_m3_s2);

}  // namespace cs

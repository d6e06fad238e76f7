// Checks shared by the plate-allocation tests: every PlateCommand's angles lie in the ranges of [AERO] eq. 6.
#pragma once
#include <gtest/gtest.h>

#include <cmath>

#include "formation/plate_allocation.h"

namespace cs {

// θ ∈ [0, π/2] and φ ∈ [0, 2π) for both plates.
inline void expect_angles_in_range(const PlateCommand& c) {
  for (double th : {c.theta_deputy_rad, c.theta_chief_rad}) {
    EXPECT_GE(th, 0.0);
    EXPECT_LE(th, M_PI / 2);
  }
  for (double phi : {c.phi_deputy_rad, c.phi_chief_rad}) {
    EXPECT_GE(phi, 0.0);
    EXPECT_LT(phi, 2 * M_PI);
  }
}

}  // namespace cs

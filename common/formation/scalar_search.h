// One-dimensional searches of the plate allocations (plate_allocation.cpp, reference_plate_allocation.cpp):
// a bracketing root finder and golden-section extrema. Templates on the function; deterministic (no
// randomness, a fixed iteration order).
#pragma once
#include <algorithm>
#include <cfloat>
#include <cmath>

namespace cs::scalar_search {

// Brent's root finder (Numerical Recipes' zbrent) on [a, b] with fa = f(a), fb = f(b). Without a sign change
// it returns the end with the smaller |f| (the ends of a curve are roots up to rounding).
template <class F>
double brent_root(const F& f, double a, double b, double fa, double fb, double abs_tol) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  if ((fa > 0) == (fb > 0)) return std::abs(fa) < std::abs(fb) ? a : b;
  double c = b, fc = fb, d = b - a, e = d;
  for (int it = 0; it < 300; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      e = d = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2 * DBL_EPSILON * std::abs(b) + 0.5 * abs_tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2 * xm * s;
        q = 1 - s;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = s * (2 * xm * qq * (qq - r) - (b - a) * (r - 1));
        q = (qq - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2 * p < std::min(3 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : std::copysign(tol1, xm);
    fb = f(b);
  }
  return b;
}

// Golden-section search for the maximum of a unimodal f on [a, b].
template <class F>
double golden_argmax(const F& f, double a, double b, double tol) {
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
  while (b - a > tol) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(x1);
    }
  }
  return f1 < f2 ? x2 : x1;
}

// Golden-section search for the minimum of a unimodal f on [a, b] (the same steps as golden_argmax of −f).
template <class F>
double golden_argmin(const F& f, double a, double b, double tol) {
  return golden_argmax([&](double t) { return -f(t); }, a, b, tol);
}

}  // namespace cs::scalar_search

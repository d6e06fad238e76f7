// A deterministic rate- and acceleration-limited attitude reference: the orientation q(t) of a frame
// relative to LVLH that turns towards a commanded target orientation with |ω| ≤ ω_max and |ε| ≤ ε_max —
// the building block of a formation member's commanded plate attitude (docs/adcs.md "Commanded attitude
// (formation members)"): "follow" uses it as the attitude itself, guidance mode "commanded" (adcs/guidance.h)
// as the ADCS's reference.
//
// Frames: q maps the tracked frame's axes to LVLH (v_lvlh = q v_frame q̃); ω is the frame's angular velocity
// relative to LVLH and ε = dω/dt, both in the frame's own axes (q̇ = ½ q ⊗ ω).
//
// Time grid: substeps of length h counted from t = 0 by integer tick numbers (tick n at n·h, never an
// accumulated time). Substep n = [n h, (n+1) h) has a constant acceleration a_n, chosen at its start from the
// state at tick n and the target in force at tick n:
//   e     = rotation vector of q̃ ⊗ q_target (the target in the current axes, the short way: the sign of the
//           target quaternion does not matter), φ = |e|
//   v(φ)  = min(ω_max, k √(2 ε_max (φ + φ0)) − k √(2 ε_max φ0)), k = 0.9: the braking curve of ε_max with a
//           10 % margin (it needs only k² ε_max (1 − √(φ0/(φ+φ0))) < 0.81 ε_max to follow), shifted by φ0 so
//           that it is linear near zero, v ≈ g φ with g = 0.2 / h (φ0 = k² ε_max / (2 g²)): the sampled loop
//           then has real poles (no chatter, no overshoot)
//   ω_d   = v(φ) e / φ
//   a_n   = (ω_d − ω_n) / h, scaled down to |a_n| = ε_max if longer (the direction is kept)
// and over the substep ω(τ) = ω_n + a_n τ exactly (continuous, |ε| ≤ ε_max and |ω| ≤ ω_max to rounding since
// ω(τ) is a convex combination of ω_n and ω_d), q(τ) = q_n ⊗ exp(θ(τ)/2) with the second-order Magnus
// rotation vector θ(τ) = ω_n τ + ½ a_n τ² + (τ³/12) ω_n × a_n (exact for an eigen-axis turn, ω_n ∥ a_n; the
// neglected terms are O(τ⁴ |ω|² |a|), ≈ 1e-12 rad per substep at 5 °/s and 1 °/s²).
// At rest: when φ ≤ 1e-10 rad and |ω| ≤ 1e-9 rad/s at a tick the state snaps onto the target (q = ±target,
// the sign nearest the current one; ω = ε = 0 exactly) and stays there, without any arithmetic, until a new
// target: at_rest. Rest-to-rest turns (tests/adcs/pointing_tracker_test.cpp) against the time-optimal
// bang-bang 2 √(Φ/ε_max) (or Φ/ω_max + ω_max/ε_max with the rate limit): the margin k costs ≈ 6 % in the
// braking, the linear part near the target (time constant 1/g) a few seconds more to 1e-6 rad — 90° at
// 1 °/s² within 1e-6 rad after 23.1 s (× 1.22 of 18.97 s), 90° at 2 °/s and 1 °/s² after 50.0 s (× 1.06).
//
// Targets: set_target(t_s, q) takes effect at tick ceil(t_s / h) (within 1e-9 of a tick: that tick), i.e. for
// the substeps starting at or after t_s. Ticks are counted with a tolerance of 1e-9 h.
//
// Determinism: every result is a function of (initial orientation, limits, h, the targets and their ticks)
// only: the boundary states are advanced by whole substeps and a query at t evaluates the substep formula
// from the boundary state of its tick, so any sequence of queries and advances gives the same doubles; at
// rest whole stretches are skipped in O(1) (no substep arithmetic happens at rest, so this is exact too).
// Queries are cheap at nondecreasing times (each substep is computed once) and also answer earlier times
// within the current substep; a time before the current substep's start throws std::logic_error (keep a
// copy to go back further).
#pragma once
#include <utility>
#include <vector>

#include "math/vector_types.h"

namespace cs {

class PointingTracker {
 public:
  struct State {
    double t_s = 0;
    Quat orientation = Quat::Identity();  // frame → LVLH (unit; its sign is continuous in time)
    Vec3 rate_rad_s = Vec3::Zero();       // ω, frame axes
    Vec3 accel_rad_s2 = Vec3::Zero();     // ε = dω/dt, frame axes: that of the substep holding t_s
    bool at_rest = true;                  // snapped onto the target in force (ω = ε = 0 exactly)
    bool targeted = false;                // a set_target has taken effect (else the target is `initial`)
  };

  static constexpr double kShapeMargin = 0.9;      // k: fraction of the braking curve's speed
  static constexpr double kGainPerSubstep = 0.2;   // g h of the linear part near the target
  static constexpr double kRestAngle_rad = 1e-10;  // snap onto the target below these
  static constexpr double kRestRate_rad_s = 1e-9;

  // At rest at `initial` (its target) at t = 0 (tick 0). Throws std::invalid_argument unless the limits and
  // the substep are finite and > 0.
  PointingTracker(const Quat& initial, double max_rate_rad_s, double max_accel_rad_s2,
                  double substep_s = 0.05);

  // The target from tick ceil(t_s / h) on. Throws std::logic_error when that tick is before the current
  // substep's start (t_s earlier than substep_start_s()); a target for a later tick is kept pending. A call
  // drops the targets still pending at or after its own tick (the latest command wins). A target for the
  // current substep (t_s at its start tick) chooses its acceleration again: what was answered for times
  // inside it changes (answers before a command at their time are those of the targets known then).
  void set_target(double t_s, const Quat& target);

  // Moves the current time to max(time_s(), t_s). Throws std::logic_error when t_s < substep_start_s().
  void advance_to(double t_s);
  // advance_to(t_s), then the state at t_s (t_s may be earlier than time_s() inside the current substep).
  State at(double t_s);
  // Whether at / advance_to accept t_s (it is not before the current substep).
  bool answers(double t_s) const { return tick_floor(t_s) >= n_; }

  // At the current time (the furthest time advanced to).
  double time_s() const { return t_s_; }
  State state() const { return evaluate(t_s_); }
  Quat orientation() const { return state().orientation; }
  Vec3 rate() const { return state().rate_rad_s; }
  Vec3 accel() const { return state().accel_rad_s2; }
  bool at_rest() const { return resting_; }

  // The target in force at the current substep, and the last one set (pending or in force).
  const Quat& target() const { return target_; }
  const Quat& last_target() const { return pending_.empty() ? target_ : pending_.back().second; }
  double substep_s() const { return h_; }
  double substep_start_s() const { return static_cast<double>(n_) * h_; }
  long tick() const { return n_; }
  double max_rate_rad_s() const { return w_max_; }
  double max_accel_rad_s2() const { return e_max_; }

 private:
  State evaluate(double t_s) const;  // within the current substep (no check)
  // The state τ after tick n_ by the substep formula (not at rest).
  void propagate(double tau_s, Quat* q, Vec3* w) const;
  void step();   // to tick n_ + 1: its pending target, then shape()
  void shape();  // a_ of substep n_ from the boundary state and target_ (or the snap onto the target)
  long tick_floor(double t_s) const;

  double w_max_, e_max_, h_;
  double gain_1_s_, phi0_rad_;  // g and φ0 of the shaping law
  long n_ = 0;                  // tick of the boundary state
  double t_s_ = 0;              // current time, in [n_ h, (n_ + 1) h]
  Quat q0_;                     // boundary state at tick n_
  Vec3 w0_ = Vec3::Zero();
  Vec3 a_ = Vec3::Zero();  // acceleration of substep n_
  bool resting_ = true;
  bool targeted_ = false;
  Quat target_;
  std::vector<std::pair<long, Quat>> pending_;  // (tick, target), ticks increasing, all > n_
};

}  // namespace cs

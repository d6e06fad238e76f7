// Grant bookkeeping with gap detection (grants are reliable and keep-all, so a gap is a protocol error).
#include "dds/grant_tracker.h"

namespace cs::dds {

bool GrantTracker::accept(const constellation::RunControl& rc) {
  if (rc.run_id().to_string() != run_id_) {
    error_ = "run control of another run (" + rc.run_id().to_string() + ")";
    return false;
  }
  if (rc.grant_number() < next_grant_) return true;  // duplicate (transient-local replay): already held
  if (rc.grant_number() != next_grant_) {
    error_ = "grant " + std::to_string(next_grant_) + " missing (received " +
             std::to_string(rc.grant_number()) + ")";
    return false;
  }
  ++next_grant_;
  phase_ = rc.phase();
  reason_ = rc.reason().to_string();
  total_steps_ = rc.total_steps();
  step_s_ = rc.step_s();
  if (rc.phase() == constellation::PHASE_RUNNING && rc.granted_through_step() >= granted_through_) {
    granted_through_ = rc.granted_through_step();
  }
  for (const auto& f : rc.failures()) failures_.push_back(f);
  return true;
}

std::vector<constellation::FailureCommand> GrantTracker::failures_at(std::uint64_t k,
                                                                     const std::string& sat_id) const {
  std::vector<constellation::FailureCommand> out;
  for (const auto& f : failures_) {
    if (f.effective_step() == k && f.sat_id().to_string() == sat_id) out.push_back(f);
  }
  return out;
}

}  // namespace cs::dds

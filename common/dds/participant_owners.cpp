// Ownership of the run's process names by participants — see participant_owners.h.
#include "dds/participant_owners.h"

#include "dds/topic_names.h"

namespace cs::dds {

std::string participant_name(const std::string& process_name, const std::string& run_id, int generation) {
  return process_name + (generation > 0 ? "~" + std::to_string(generation) : "") + "@" + run_id;
}

std::string process_of_participant(const std::string& pname, const std::string& run_id, int* generation) {
  const std::string suffix = "@" + run_id;
  if (generation != nullptr) *generation = 0;
  if (pname.size() <= suffix.size() ||
      pname.compare(pname.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return "";
  }
  std::string proc = pname.substr(0, pname.size() - suffix.size());
  const auto tilde = proc.rfind('~');
  if (tilde != std::string::npos && tilde + 1 < proc.size() &&
      proc.find_first_not_of("0123456789", tilde + 1) == std::string::npos && proc.size() - tilde <= 4) {
    if (generation != nullptr) *generation = std::stoi(proc.substr(tilde + 1));
    proc.resize(tilde);
  }
  return proc;
}

ParticipantOwners::Claim ParticipantOwners::discovered(const std::string& process, int generation,
                                                       const GuidPrefix_t& prefix) {
  const auto [it, first] = owner_of_name_.emplace(process, Owner{prefix, generation});
  Claim claim = Claim::kOwner;
  if (!first && it->second.prefix != prefix) {
    const bool restart =
        restarts_allowed_ && generation > it->second.generation && is_satellite_process(process);
    if (!restart) {
      impostors_.insert(prefix);
      return Claim::kImpostor;
    }
    impostors_.insert(it->second.prefix);  // the predecessor speaks for nobody any more
    it->second = Owner{prefix, generation};
    restarted_.insert(process);
    claim = Claim::kRestart;
  }
  process_of_prefix_[prefix] = process;
  impostors_.erase(prefix);
  return claim;
}

std::string ParticipantOwners::removed(const GuidPrefix_t& prefix) const {
  const auto it = process_of_prefix_.find(prefix);
  if (it == process_of_prefix_.end()) return "";
  return owner_of_name_.at(it->second).prefix == prefix ? it->second : "";
}

std::string ParticipantOwners::process_of(const GuidPrefix_t& prefix) const {
  const auto it = process_of_prefix_.find(prefix);
  return it == process_of_prefix_.end() ? "" : it->second;
}

bool ParticipantOwners::owns(const GuidPrefix_t& prefix) const { return !removed(prefix).empty(); }

}  // namespace cs::dds

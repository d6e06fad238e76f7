// Which participant speaks for which process of a run (issue 7, hostile samples and restarts). A process's
// participant is named "<process>@<run>", or "<process>~<generation>@<run>" for a satellite the launcher
// restarted (generation 1, 2, ...). The first participant under a name owns it for good — discovered again
// after its lease expired under load it still does — and any other claiming the name is an impostor, except,
// when restarts are allowed, a satellite's participant of a higher generation: the restarted process takes
// the name over (its predecessor, dead or not yet noticed so, is an impostor from then on).
// Callers hold their own lock; the class is plain bookkeeping.
#pragma once
#include <map>
#include <set>
#include <string>

#include <fastdds/rtps/common/GuidPrefix_t.hpp>

namespace cs::dds {

using eprosima::fastrtps::rtps::GuidPrefix_t;

// "<process>[~<generation>]@<run_id>" for a participant of the run.
std::string participant_name(const std::string& process_name, const std::string& run_id, int generation = 0);
// The process of a participant of this run ("" for another run's or a foreign one); its generation.
std::string process_of_participant(const std::string& participant_name, const std::string& run_id,
                                   int* generation = nullptr);

class ParticipantOwners {
 public:
  explicit ParticipantOwners(bool restarts_allowed) : restarts_allowed_(restarts_allowed) {}

  enum class Claim { kOwner, kRestart, kImpostor };
  // A participant discovered under a process name: whether it owns the name now.
  Claim discovered(const std::string& process, int generation, const GuidPrefix_t& prefix);
  // A participant gone: the process it owned, "" when it owned none (an impostor, a replaced predecessor).
  std::string removed(const GuidPrefix_t& prefix) const;
  // The process a participant owns or owned (samples of a replaced one still in flight keep their sender);
  // "" for one that never owned a name.
  std::string process_of(const GuidPrefix_t& prefix) const;
  bool owns(const GuidPrefix_t& prefix) const;
  bool impostor(const GuidPrefix_t& prefix) const { return impostors_.count(prefix) > 0; }
  bool restarted(const std::string& process) const { return restarted_.count(process) > 0; }

 private:
  struct Owner {
    GuidPrefix_t prefix;
    int generation = 0;
  };
  bool restarts_allowed_;
  std::map<std::string, Owner> owner_of_name_;
  std::map<GuidPrefix_t, std::string> process_of_prefix_;  // owners, present and past
  std::set<GuidPrefix_t> impostors_;
  std::set<std::string> restarted_;
};

}  // namespace cs::dds

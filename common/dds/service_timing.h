// Deadlines and sizing rules that more than one service shares, each next to the reason for its value.
#pragma once
#include <chrono>
#include <cstddef>

namespace cs::dds {

// How long a service waits at start-up to be matched with its peers (environment model, state readers,
// sample writers, grant writers) before it gives up with an error. Start-up of a 256-satellite run on a
// 2-core machine takes tens of seconds (every participant discovers every other); 120 s leaves a margin of
// several times that and still ends a run whose peer never came within a couple of minutes.
inline constexpr std::chrono::seconds kReadinessDeadline{120};

// While a service waits to be matched it says what it still waits for, this often.
inline constexpr std::chrono::seconds kWaitReportPeriod{10};

// The participants of a run besides its satellites — supervisor, environment, recorder (and its tap), the
// launcher's progress reader, a discovery server — and tools that join it (inject, a watcher), with a
// margin. It sizes the UDP peer probing on loopback (docs/toolchain.md §9: only the first
// maxInitialPeersRange participant ids of a host are probed, so the range must cover every process of the
// run) and marks the ids the run's processes take from 0 up.
inline constexpr int kParticipantsBesideSatellites = 8;
// The participants a process of a run of N satellites expects on its host.
inline int expected_participants(std::size_t satellites) {
  return static_cast<int>(satellites) + kParticipantsBesideSatellites;
}
// The lease of a run's participants (a peer that announced nothing for this long is lost; each announces
// itself every lease / 5): 10 s, or 0.2 s per expected participant when more. Every participant's
// announcement reaches every other one, so announcements cost N² messages per period — at 264 participants
// and 2 s, 35 000 a second, a core of this 2-core machine — and during the discovery storm of a large
// start-up on 2 cores announcements were seen more than 3 s apart (false "lost" peers at 64 satellites with
// 10 s). On one host the launcher notices a dead child at once anyway (waitpid), whatever the lease.
inline double lease_duration_s(std::size_t satellites) {
  const double by_size = 0.2 * static_cast<double>(expected_participants(satellites));
  return by_size > 10.0 ? by_size : 10.0;
}

// The UDP peer probing covers the expected participants and this many more ids: announcements to unused
// ids only cost ICMP port-unreachable replies (docs/toolchain.md §9), while a participant past the range is
// never discovered by the others — a process that took an id late (a tool started during a run, a
// participant created again) must still be found.
inline constexpr int kInitialPeersMargin = 8;

// The highest RTPS participant id on a domain: participant id k listens on ports 7410 + 250·domain + 2k and
// the next (docs/toolchain.md §9), which stay inside the domain's block of 250 ports up to k = 119. A
// restarted satellite takes an id no process of the run had, from here down (docs/deployment.md "Restart on
// failure"), and probes every id of the domain (two restarted satellites must find each other).
inline constexpr int kHighestParticipantId = 119;
inline constexpr int kParticipantIdsOfADomain = kHighestParticipantId + 1;

// Instances (one per process name: every satellite, supervisor, environment, recorder) a reader of
// ProcessStatus keeps, beyond one per satellite: room for the three others and for names the reader drops
// after taking them (another run's, a forged sender's), so that those never crowd out the run's own.
inline constexpr int kStatusInstancesBesideSatellites = 16;
inline int status_instances(std::size_t satellites) {
  return static_cast<int>(satellites) + kStatusInstancesBesideSatellites;
}

}  // namespace cs::dds

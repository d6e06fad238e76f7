// The counting transport (a ChainingTransport), its descriptors and the process-wide atomic counters, one
// set per transport kind; what switches it on.
#include "dds/transport_counters.h"

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <typeinfo>
#include <utility>
#include <vector>

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/common/LocatorsIterator.hpp>

#include "dds/transport_counts_file.h"

namespace cs::dds {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;
using eprosima::fastrtps::rtps::SenderResource;

namespace {

constexpr auto kRelaxed = std::memory_order_relaxed;

// Static storage only (zero-initialised, trivially destructible): safe to count into and read from while
// the process exits.
struct AtomicDirection {
  std::atomic<std::uint64_t> messages, bytes, destinations, not_rtps, failures;
  std::array<std::atomic<std::uint64_t>, kSubmessageKinds> user, builtin;
  std::atomic<std::uint64_t> info, secure, other, malformed;

  void add(const RtpsCensus& c, std::size_t size, std::size_t to, bool failed) {
    messages.fetch_add(1, kRelaxed);
    bytes.fetch_add(size, kRelaxed);
    if (to != 0) destinations.fetch_add(to, kRelaxed);
    if (failed) failures.fetch_add(1, kRelaxed);
    if (!c.rtps) {
      not_rtps.fetch_add(1, kRelaxed);
      return;
    }
    for (std::size_t k = 0; k < kSubmessageKinds; ++k) {
      if (c.user[k] != 0) user[k].fetch_add(c.user[k], kRelaxed);
      if (c.builtin[k] != 0) builtin[k].fetch_add(c.builtin[k], kRelaxed);
    }
    if (c.info != 0) info.fetch_add(c.info, kRelaxed);
    if (c.secure != 0) secure.fetch_add(c.secure, kRelaxed);
    if (c.other != 0) other.fetch_add(c.other, kRelaxed);
    if (c.malformed != 0) malformed.fetch_add(c.malformed, kRelaxed);
  }

  MessageCounts load() const {
    MessageCounts m;
    m.messages = messages.load(kRelaxed);
    m.bytes = bytes.load(kRelaxed);
    m.destinations = destinations.load(kRelaxed);
    m.not_rtps = not_rtps.load(kRelaxed);
    m.failures = failures.load(kRelaxed);
    for (std::size_t k = 0; k < kSubmessageKinds; ++k) {
      m.user[k] = user[k].load(kRelaxed);
      m.builtin[k] = builtin[k].load(kRelaxed);
    }
    m.info = info.load(kRelaxed);
    m.secure = secure.load(kRelaxed);
    m.other = other.load(kRelaxed);
    m.malformed = malformed.load(kRelaxed);
    return m;
  }
};

struct AtomicTransport {
  std::atomic<bool> used;
  AtomicDirection received, sent;
};

// One slot per transport kind of Fast DDS (LOCATOR_KIND_*), the last for any other.
struct KindName {
  std::int32_t kind;
  const char* name;
};
constexpr KindName kKinds[] = {{LOCATOR_KIND_SHM, "shm"},     {LOCATOR_KIND_UDPv4, "udpv4"},
                               {LOCATOR_KIND_UDPv6, "udpv6"}, {LOCATOR_KIND_TCPv4, "tcpv4"},
                               {LOCATOR_KIND_TCPv6, "tcpv6"}, {LOCATOR_KIND_INVALID, "other"}};
constexpr std::size_t kSlots = sizeof(kKinds) / sizeof(kKinds[0]);
AtomicTransport g_counts[kSlots];

AtomicTransport& counts_of_kind(std::int32_t kind) {
  for (std::size_t i = 0; i + 1 < kSlots; ++i) {
    if (kKinds[i].kind == kind) return g_counts[i];
  }
  return g_counts[kSlots - 1];
}

// A locator range over an array: what the transport below walks instead of the participant's range.
class LocatorArrayIterator final : public rtps::LocatorsIterator {
 public:
  explicit LocatorArrayIterator(const Locator_t* at) : at_(at) {}
  LocatorArrayIterator& operator++() override {
    ++at_;
    return *this;
  }
  bool operator==(const rtps::LocatorsIterator& o) const override {
    return at_ == static_cast<const LocatorArrayIterator&>(o).at_;
  }
  bool operator!=(const rtps::LocatorsIterator& o) const override { return !(*this == o); }
  const Locator_t& operator*() const override { return *at_; }

 private:
  const Locator_t* at_;
};

class CountingTransport;

// The participant's handle on one sender resource of the transport below (which owns it).
class CountingSender final : public SenderResource {
 public:
  CountingSender(CountingTransport& transport, SenderResource* low);
  void add_locators_to_list(eprosima::fastrtps::rtps::LocatorList_t& locators) const override {
    low_->add_locators_to_list(locators);
  }

 private:
  SenderResource* low_;
};

// Proxies everything to the transport below (ChainingTransport) and counts each message on its way.
class CountingTransport final : public rtps::ChainingTransport {
 public:
  explicit CountingTransport(const rtps::ChainingTransportDescriptor& d)
      : rtps::ChainingTransport(d), counts_(counts_of_kind(kind())) {
    counts_.used.store(true);
  }
  ~CountingTransport() override { write_transport_counts_file("transport closed"); }

  // Not proxied by ChainingTransport; the participant asks it for the minimum send buffer size.
  rtps::TransportDescriptorInterface* get_configuration() override {
    return low_level_transport_->get_configuration();
  }

  // ChainingTransport's own hands the transport below the participant's list, whose resources it then
  // wraps: SHM and UDP look there for a resource of their own type to reuse (dynamic_cast), never find one,
  // and add another each time; every message then went out once per resource (Fast DDS 2.9.1). Here the
  // transport below sees only its own resources, and the participant gets a handle on each new one.
  bool OpenOutputChannel(rtps::SendResourceList& participant_senders, const Locator_t& loc) override {
    std::lock_guard<std::mutex> lock(senders_mutex_);
    const std::size_t known = low_senders_.size();
    const bool ok = low_level_transport_->OpenOutputChannel(low_senders_, loc);
    for (std::size_t i = known; i < low_senders_.size(); ++i) {
      participant_senders.emplace_back(new CountingSender(*this, low_senders_[i].get()));
    }
    return ok;
  }

  // The destinations of this transport's kind are copied (whoever walks the participant's range consumes
  // it) and handed on as they were; the others the transport below would skip anyway.
  bool send(SenderResource* low, const octet* buffer, std::uint32_t size,
            rtps::LocatorsIterator* destinations_begin, rtps::LocatorsIterator* destinations_end,
            const std::chrono::steady_clock::time_point& timeout) override {
    thread_local std::vector<Locator_t> destinations;
    destinations.clear();
    for (rtps::LocatorsIterator& it = *destinations_begin; it != *destinations_end; ++it) {
      if (IsLocatorSupported(*it)) destinations.push_back(*it);
    }
    LocatorArrayIterator first(destinations.data());
    LocatorArrayIterator last(destinations.data() + destinations.size());
    const bool ok = low->send(buffer, size, &first, &last, timeout);
    if (!destinations.empty()) {
      counts_.sent.add(take_census(buffer, size), size, destinations.size(), !ok);
      sample_transport_counts_if_due();
    }
    return ok;
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, std::uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    next->OnDataReceived(buffer, size, local, remote);  // the buffer stays valid until this returns
    counts_.received.add(take_census(buffer, size), size, 0, false);
    sample_transport_counts_if_due();
  }

 private:
  AtomicTransport& counts_;
  std::mutex senders_mutex_;
  rtps::SendResourceList low_senders_;  // destroyed before the transport below (a base class member)
};

CountingSender::CountingSender(CountingTransport& transport, SenderResource* low)
    : SenderResource(low->kind()), low_(low) {
  send_lambda_ = [&transport, low](const octet* data, std::uint32_t size, rtps::LocatorsIterator* begin,
                                   rtps::LocatorsIterator* end,
                                   const std::chrono::steady_clock::time_point& timeout) {
    return transport.send(low, data, size, begin, end, timeout);
  };
}

// Marks a descriptor as counting already (counted() of it is itself).
struct CountingDescriptor {
  virtual ~CountingDescriptor() = default;
};

// Any other descriptor: the plain chaining descriptor around it.
class CountedChain final : public rtps::ChainingTransportDescriptor, public CountingDescriptor {
 public:
  using rtps::ChainingTransportDescriptor::ChainingTransportDescriptor;
  rtps::TransportInterface* create_transport() const override { return new CountingTransport(*this); }
};

// A copy of a descriptor of Fast DDS's type D whose transport is the counting one over D's own transport:
// every dynamic_cast to D (Fast DDS's, the tests') still finds a D.
template <class D>
class CountedCopy final : public D, public CountingDescriptor {
 public:
  explicit CountedCopy(const D& low) : D(low) {}
  rtps::TransportInterface* create_transport() const override {
    const CountedChain chain(std::make_shared<D>(static_cast<const D&>(*this)));
    return new CountingTransport(chain);
  }
};

template <class D>
bool is_exactly(const rtps::TransportDescriptorInterface& d) {
  return typeid(d) == typeid(D);
}

std::string counts_dir() {
  const char* dir = std::getenv(kTransportCountsDirVariable);
  return dir == nullptr ? std::string() : std::string(dir);
}

}  // namespace

MessageCounts& MessageCounts::operator+=(const MessageCounts& o) {
  messages += o.messages;
  bytes += o.bytes;
  destinations += o.destinations;
  not_rtps += o.not_rtps;
  failures += o.failures;
  for (std::size_t k = 0; k < kSubmessageKinds; ++k) {
    user[k] += o.user[k];
    builtin[k] += o.builtin[k];
  }
  info += o.info;
  secure += o.secure;
  other += o.other;
  malformed += o.malformed;
  return *this;
}

TransportCounts& TransportCounts::operator+=(const TransportCounts& o) {
  received += o.received;
  sent += o.sent;
  return *this;
}

const char* summary_field_name(SummaryField f) {
  switch (f) {
    case kRtpsMessages:
      return "rtps_messages";
    case kReceivedBytes:
      return "received_bytes";
    case kDataUser:
      return "data_user";
    case kHeartbeatUser:
      return "heartbeat_user";
    case kAckNackUser:
      return "acknack_user";
    case kGapUser:
      return "gap_user";
    case kBuiltin:
      return "builtin";
    case kSends:
      return "sends";
    case kSendDestinations:
      return "send_destinations";
    case kSentBytes:
      return "sent_bytes";
    case kSummaryFields:
      break;
  }
  return "?";
}

CountsSummary summary_of(const TransportCounts& c) {
  const MessageCounts& r = c.received;
  CountsSummary s{};
  s[kRtpsMessages] = r.messages - r.not_rtps;
  s[kReceivedBytes] = r.bytes;
  s[kDataUser] = r.user[kData] + r.user[kDataFrag];
  s[kHeartbeatUser] = r.user[kHeartbeat] + r.user[kHeartbeatFrag];
  s[kAckNackUser] = r.user[kAckNack] + r.user[kNackFrag];
  s[kGapUser] = r.user[kGap];
  for (std::uint64_t b : r.builtin) s[kBuiltin] += b;
  s[kSends] = c.sent.messages;
  s[kSendDestinations] = c.sent.destinations;
  s[kSentBytes] = c.sent.bytes;
  return s;
}

bool transport_counting_on() { return !counts_dir().empty(); }

std::shared_ptr<rtps::TransportDescriptorInterface> counted(
    std::shared_ptr<rtps::TransportDescriptorInterface> low) {
  const std::string dir = counts_dir();
  if (low == nullptr || dir.empty() || dynamic_cast<const CountingDescriptor*>(low.get()) != nullptr) {
    return low;
  }
  start_transport_counts_file(dir);
  const rtps::TransportDescriptorInterface& d = *low;
  if (is_exactly<rtps::SharedMemTransportDescriptor>(d)) {
    return std::make_shared<CountedCopy<rtps::SharedMemTransportDescriptor>>(
        static_cast<const rtps::SharedMemTransportDescriptor&>(d));
  }
  if (is_exactly<rtps::UDPv4TransportDescriptor>(d)) {
    return std::make_shared<CountedCopy<rtps::UDPv4TransportDescriptor>>(
        static_cast<const rtps::UDPv4TransportDescriptor&>(d));
  }
  if (is_exactly<rtps::UDPv6TransportDescriptor>(d)) {
    return std::make_shared<CountedCopy<rtps::UDPv6TransportDescriptor>>(
        static_cast<const rtps::UDPv6TransportDescriptor&>(d));
  }
  return std::make_shared<CountedChain>(std::move(low));
}

std::map<std::string, TransportCounts> transport_counts() {
  std::map<std::string, TransportCounts> out;
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (!g_counts[i].used.load()) continue;
    TransportCounts& t = out[kKinds[i].name];
    t.received = g_counts[i].received.load();
    t.sent = g_counts[i].sent.load();
  }
  return out;
}

TransportCounts total_of(const std::map<std::string, TransportCounts>& per_transport) {
  TransportCounts total;
  for (const auto& [name, c] : per_transport) total += c;
  return total;
}

}  // namespace cs::dds

// DDS Security enforced by Fast DDS between participants of this test process (SHM only, domains 105-107):
// valid identities exchange samples; an unsecured participant, one from another CA, and identities without
// the permission get nothing through; a satellite's environment samples stay in its own partition; every role
// can create exactly the endpoints of its process. Every wait is bounded.
#include <chrono>
#include <iostream>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "EnvironmentSamplePubSubTypes.h"
#include "FailureRequestPubSubTypes.h"
#include "SatelliteStatePubSubTypes.h"
#include "dds/matched_count.h"
#include "dds/qos_profiles.h"
#include "dds/raw_payload_type.h"
#include "dds/run_participant.h"
#include "dds/topic_names.h"
#include "security/run_pki.h"
#include "security_test_util.h"

namespace cs::security {
namespace {

namespace fdds = eprosima::fastdds::dds;
using test::TempDir;
using test::wait_for;

constexpr int kLocalChecksDomain = 105;  // participants alone: local permission checks only
constexpr int kExchangeDomain = 106;     // who may talk to the supervisor's failure-request reader
constexpr int kPartitionDomain = 107;    // environment samples per satellite partition

dds::ParticipantOptions options(int domain, const std::string& name, const std::string& dir = "",
                                const std::string& identity = "") {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.transport = Transport::kShm;
  o.name = name;
  o.expected_participants = 8;
  o.security_dir = dir;
  o.security_identity = identity;
  return o;
}

using dds::matched_count;

// Samples received, counted by a key of theirs (the requester of a failure request, the satellite of an
// environment sample).
template <class Sample, std::string (*KeyOf)(const Sample&)>
struct Tally {
  std::map<std::string, int> by_key;
  void drain(fdds::DataReader* r) {
    Sample s;
    fdds::SampleInfo info;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) ++by_key[KeyOf(s)];
    }
  }
  int count(const std::string& key) const {
    auto it = by_key.find(key);
    return it == by_key.end() ? 0 : it->second;
  }
};
std::string requester_of(const constellation::FailureRequest& q) { return q.requester().to_string(); }
std::string satellite_of(const constellation::EnvironmentSampleWindow& e) { return e.sat_id().to_string(); }
using RequestTally = Tally<constellation::FailureRequest, requester_of>;
using SampleTally = Tally<constellation::EnvironmentSampleWindow, satellite_of>;

void write_request(fdds::DataWriter* w, const std::string& run_id, const std::string& requester,
                   unsigned id) {
  constellation::FailureRequest q;
  q.run_id(run_id);
  q.requester(requester);
  q.request_id(id);
  q.sat_id("a");
  q.wheel(1);
  q.mode("off");
  q.now(true);
  ASSERT_TRUE(w->write(&q));
}

fdds::Topic* request_topic(dds::RunParticipant& p) {
  return p.topic<constellation::FailureRequestPubSubType>(dds::kFailureRequestTopic);
}

// ---------------------------------------------------------------------------------------------------------
// (a) Two valid identities: inject writes a failure request, the supervisor reads it.

TEST(SecureDds, ValidIdentitiesMatchAndExchange) {
  TempDir d;
  const std::string run = test::unique_run_id("ok");
  const RunPki pki = make_run_pki(d.sub("pki"), run, kExchangeDomain, run_security_roles({"a"}, run));
  auto t0 = std::chrono::steady_clock::now();
  dds::RunParticipant sup(options(kExchangeDomain, "supervisor@" + run, pki.dir, kSupervisorIdentity), run);
  dds::RunParticipant inj(options(kExchangeDomain, "inject/test", pki.dir, kInjectIdentity), run);
  std::cout << "two secure participants created in " << test::ms_since(t0) << " ms" << std::endl;
  auto* reader = sup.reader(request_topic(sup), dds::latched_reader_qos(true, 1));
  auto* writer = inj.writer(request_topic(inj), dds::latched_writer_qos(true));
  t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_for([&] { return matched_count(reader) == 1 && matched_count(writer) == 1; }, 10.0))
      << "reader matched " << matched_count(reader) << ", writer matched " << matched_count(writer);
  std::cout << "secure writer/reader matched after " << test::ms_since(t0) << " ms (authentication included)"
            << std::endl;
  for (unsigned i = 1; i <= 5; ++i) write_request(writer, run, "inject-test", i);
  RequestTally tally;
  EXPECT_TRUE(wait_for(
      [&] {
        tally.drain(reader);
        return tally.count("inject-test") == 5;
      },
      5.0))
      << tally.count("inject-test") << " of 5 received";
}

// ---------------------------------------------------------------------------------------------------------
// (b), (c): intruders next to a working pair. The genuine inject keeps writing, so an empty tally of the
// intruder is not a broken setup.

class Intruders : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = test::unique_run_id("intr");
    pki_ = make_run_pki(dir_.sub("pki"), run_, kExchangeDomain, run_security_roles({"a"}, run_));
    sup_ = std::make_unique<dds::RunParticipant>(
        options(kExchangeDomain, "supervisor@" + run_, pki_.dir, kSupervisorIdentity), run_);
    inj_ = std::make_unique<dds::RunParticipant>(
        options(kExchangeDomain, "inject/ok", pki_.dir, kInjectIdentity), run_);
    reader_ = sup_->reader(request_topic(*sup_), dds::latched_reader_qos(true, 1));
    writer_ = inj_->writer(request_topic(*inj_), dds::latched_writer_qos(true));
    ASSERT_TRUE(wait_for([&] { return matched_count(reader_) == 1 && matched_count(writer_) == 1; }, 10.0));
  }

  // Both write for `seconds`; returns the intruder writer's largest matched count seen.
  int write_both(fdds::DataWriter* intruder, double seconds) {
    int most = 0;
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(seconds * 1e3));
    unsigned i = 0;
    while (std::chrono::steady_clock::now() < end) {
      ++i;
      write_request(writer_, run_, "genuine", i);
      if (intruder != nullptr) {
        write_request(intruder, run_, "intruder", i);
        most = std::max(most, matched_count(intruder));
      }
      tally_.drain(reader_);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    tally_.drain(reader_);
    return most;
  }

  // The intruders' writer w and reader r (sharing their own credentials) match only each other: the genuine
  // pair hears only itself, the intruders' reader only the intruder.
  void expect_apart(fdds::DataWriter* w, fdds::DataReader* r) {
    EXPECT_EQ(write_both(w, 3.0), 1);
    EXPECT_EQ(matched_count(reader_), 1);  // the genuine inject only
    EXPECT_EQ(matched_count(writer_), 1);  // the genuine supervisor only
    EXPECT_EQ(matched_count(r), 1);
    EXPECT_EQ(tally_.count("intruder"), 0);
    EXPECT_GT(tally_.count("genuine"), 10);
    RequestTally heard;
    heard.drain(r);
    EXPECT_EQ(heard.count("genuine"), 0);
    EXPECT_GT(heard.count("intruder"), 0);
  }

  TempDir dir_;
  std::string run_;
  RunPki pki_;
  std::unique_ptr<dds::RunParticipant> sup_, inj_;
  fdds::DataReader* reader_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  RequestTally tally_;
};

TEST_F(Intruders, ParticipantWithoutSecurityGetsNothingThrough) {
  dds::RunParticipant plain_inject(options(kExchangeDomain, "inject/plain"), run_);
  dds::RunParticipant plain_sup(options(kExchangeDomain, "supervisor@plain"), run_);
  auto* w = plain_inject.writer(request_topic(plain_inject), dds::latched_writer_qos(true));
  auto* r = plain_sup.reader(request_topic(plain_sup), dds::latched_reader_qos(true, 1));
  // The two unsecured ones match each other (so they work), never the secure pair.
  expect_apart(w, r);
}

TEST_F(Intruders, IdentityFromAnotherCaGetsNothingThrough) {
  // Same run id, same identity names and subjects, same domain: only the CA differs.
  const RunPki other =
      make_run_pki(dir_.sub("other"), run_, kExchangeDomain, run_security_roles({"a"}, run_));
  dds::RunParticipant fake_inject(options(kExchangeDomain, "inject/fake", other.dir, kInjectIdentity), run_);
  dds::RunParticipant fake_sup(options(kExchangeDomain, "supervisor@fake", other.dir, kSupervisorIdentity),
                               run_);
  auto* w = fake_inject.writer(request_topic(fake_inject), dds::latched_writer_qos(true));
  auto* r = fake_sup.reader(request_topic(fake_sup), dds::latched_reader_qos(true, 1));
  // The two fakes share their CA: they do match each other (so the files are valid), never the genuine pair.
  expect_apart(w, r);
}

TEST_F(Intruders, SatelliteCannotPublishFailureRequests) {
  dds::RunParticipant sat(options(kExchangeDomain, "satellite/a@" + run_, pki_.dir, satellite_identity("a")),
                          run_);
  fdds::Topic* t = request_topic(sat);
  EXPECT_EQ(sat.publisher()->create_datawriter(t, dds::latched_writer_qos(true)), nullptr);
  EXPECT_EQ(
      sat.publisher(dds::satellite_partition(run_, "a"))->create_datawriter(t, dds::latched_writer_qos(true)),
      nullptr);
  EXPECT_THROW(sat.writer(t, dds::latched_writer_qos(true)), std::runtime_error);
  EXPECT_EQ(sat.subscriber()->create_datareader(t, dds::latched_reader_qos(true, 1)), nullptr);
  // What it may create: its state writer. It reaches nothing of the supervisor's request reader.
  auto* state = sat.writer(sat.topic<constellation::SatelliteStatePubSubType>(dds::kSatelliteStateTopic),
                           dds::stream_writer_qos());
  ASSERT_NE(state, nullptr);
  constellation::SatelliteState s;
  s.sat_id("a");
  for (int i = 0; i < 5; ++i) {
    s.step(static_cast<std::uint64_t>(i));
    EXPECT_TRUE(state->write(&s));
  }
  write_both(nullptr, 2.0);
  EXPECT_EQ(matched_count(reader_), 1);
  EXPECT_EQ(tally_.by_key.size(), 1u);  // "genuine" only
  EXPECT_GT(tally_.count("genuine"), 5);
}

TEST_F(Intruders, TamperedPermissionsRefuseTheParticipant) {
  // "Upgrade" the launcher to write failure requests by editing its signed permissions.
  std::string p7s = test::read_text(pki_.permissions_p7s(kLauncherIdentity));
  const auto at = p7s.find("<subscribe>");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, 11,
              "<publish>\n          <topics>\n            <topic>*</topic>\n          </topics>\n"
              "          <partitions>\n            <partition>*</partition>\n          </partitions>\n"
              "        </publish>\n        <subscribe>");
  test::write_text(pki_.permissions_p7s(kLauncherIdentity), p7s);
  EXPECT_THROW(dds::RunParticipant(options(kExchangeDomain, "launcher", pki_.dir, kLauncherIdentity), run_),
               std::runtime_error);
  // A name that is not an identity of the run.
  EXPECT_THROW(dds::RunParticipant(options(kExchangeDomain, "nobody", pki_.dir, "sat-zz"), run_),
               std::runtime_error);
}

// ---------------------------------------------------------------------------------------------------------
// Environment samples per satellite partition.

class Partitions : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = test::unique_run_id("part");
    pki_ = make_run_pki(dir_.sub("pki"), run_, kPartitionDomain, run_security_roles({"a", "b"}, run_));
    env_ = participant("environment@", kEnvironmentIdentity);
    sat_a_ = participant("satellite/a@", satellite_identity("a"));
    sat_b_ = participant("satellite/b@", satellite_identity("b"));
    rec_ = participant("recorder-tap@", kRecorderIdentity);
    for (const char* s : {"a", "b"})
      env_writers_[s] = env_->writer(sample_topic(*env_), dds::window_writer_qos(1), part(s));
    reader_a_ = sat_a_->reader(sample_topic(*sat_a_), dds::window_reader_qos(2), part("a"));
    reader_b_ = sat_b_->reader(sample_topic(*sat_b_), dds::window_reader_qos(2), part("b"));
    tap_ = rec_->subscriber_in({dds::run_partition(run_), dds::run_partition(run_) + ".sat.*"})
               ->create_datareader(sample_topic(*rec_), dds::window_reader_qos(2));
    ASSERT_NE(tap_, nullptr);
    ASSERT_TRUE(wait_for(
        [&] {
          return matched_count(reader_a_) == 1 && matched_count(reader_b_) == 1 && matched_count(tap_) == 2;
        },
        10.0))
        << matched_count(reader_a_) << " " << matched_count(reader_b_) << " " << matched_count(tap_);
  }

  std::unique_ptr<dds::RunParticipant> participant(const std::string& name, const std::string& identity) {
    return std::make_unique<dds::RunParticipant>(options(kPartitionDomain, name + run_, pki_.dir, identity),
                                                 run_);
  }
  static fdds::Topic* sample_topic(dds::RunParticipant& p) {
    return p.topic<constellation::EnvironmentSampleWindowPubSubType>(dds::kEnvironmentSampleTopic);
  }
  std::string part(const std::string& sat) const { return dds::satellite_partition(run_, sat); }

  void write_samples(int n) {
    for (int i = 0; i < n; ++i) {
      for (auto& [sat, w] : env_writers_) {
        constellation::EnvironmentSampleWindow s;  // a window of one step
        s.sat_id(sat);
        s.step(static_cast<std::uint64_t>(step_));
        s.samples().resize(1);
        s.samples()[0].sat_id(sat);
        s.samples()[0].step(static_cast<std::uint64_t>(step_));
        ASSERT_TRUE(w->write(&s));
      }
      ++step_;
    }
  }

  TempDir dir_;
  std::string run_;
  RunPki pki_;
  std::unique_ptr<dds::RunParticipant> env_, sat_a_, sat_b_, rec_;
  std::map<std::string, fdds::DataWriter*> env_writers_;
  fdds::DataReader* reader_a_ = nullptr;
  fdds::DataReader* reader_b_ = nullptr;
  fdds::DataReader* tap_ = nullptr;
  int step_ = 0;
};

TEST_F(Partitions, SatelliteReadsOnlyItsOwnPartition) {
  fdds::Topic* t = sample_topic(*sat_a_);
  EXPECT_EQ(sat_a_->subscriber(part("b"))->create_datareader(t, dds::stream_reader_qos(2)), nullptr);
  EXPECT_EQ(sat_a_->subscriber()->create_datareader(t, dds::stream_reader_qos(2)), nullptr);  // run partition
  EXPECT_EQ(sat_a_->subscriber_in({dds::run_partition(run_) + ".sat.*"})
                ->create_datareader(t, dds::stream_reader_qos(2)),
            nullptr);
  EXPECT_EQ(sat_a_->subscriber_in({part("a"), part("b")})->create_datareader(t, dds::stream_reader_qos(2)),
            nullptr);
  // And it cannot forge samples for the other satellite.
  EXPECT_EQ(sat_a_->publisher(part("b"))->create_datawriter(t, dds::stream_writer_qos()), nullptr);

  write_samples(10);
  SampleTally a, b, all;
  EXPECT_TRUE(wait_for(
      [&] {
        a.drain(reader_a_);
        b.drain(reader_b_);
        all.drain(tap_);
        return a.count("a") == 10 && b.count("b") == 10 && all.count("a") == 10 && all.count("b") == 10;
      },
      5.0));
  EXPECT_EQ(a.count("b"), 0);
  EXPECT_EQ(b.count("a"), 0);
}

// A reader created in the satellite's own partition and then moved to another satellite's partition with
// set_qos: the local check is not repeated, but the environment's writer checks the reader's permissions
// again on the updated discovery data and must not match it.
TEST_F(Partitions, MovingAReaderToAnotherPartitionWithSetQosGetsNothing) {
  fdds::SubscriberQos q = fdds::SUBSCRIBER_QOS_DEFAULT;
  q.partition().push_back(part("a").c_str());
  fdds::Subscriber* sub = sat_a_->participant()->create_subscriber(q);
  ASSERT_NE(sub, nullptr);
  fdds::DataReader* r = sub->create_datareader(sample_topic(*sat_a_), dds::stream_reader_qos(2));
  ASSERT_NE(r, nullptr);
  ASSERT_TRUE(wait_for([&] { return matched_count(r) == 1; }, 10.0));
  q.partition().clear();
  q.partition().push_back(part("b").c_str());
  const ReturnCode_t rc = sub->set_qos(q);
  std::cout << "set_qos(partition of b) on a's subscriber: "
            << (rc == ReturnCode_t::RETCODE_OK ? "accepted" : "refused") << std::endl;
  SampleTally got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < end) {
    write_samples(1);
    got.drain(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  got.drain(r);
  std::cout << "after the move: matched " << matched_count(r) << ", samples of b " << got.count("b")
            << ", of a " << got.count("a") << std::endl;
  EXPECT_EQ(got.count("b"), 0);
}

// ---------------------------------------------------------------------------------------------------------
// Every role creates exactly the endpoints of its process (and nothing else) in the run's partition.

const std::map<std::string, std::string>& type_of_topic() {
  static const std::map<std::string, std::string> m = {
      {dds::kRunControlTopic, "constellation::RunControl"},
      {dds::kSatelliteStateTopic, "constellation::SatelliteState"},
      {dds::kEnvironmentRequestTopic, "constellation::SatelliteState"},
      {dds::kEnvironmentModelTopic, "constellation::EnvironmentModel"},
      {dds::kEnvironmentSampleTopic, "constellation::EnvironmentSampleWindow"},
      {dds::kProcessStatusTopic, "constellation::ProcessStatus"},
      {dds::kEventTopic, "constellation::Event"},
      {dds::kRelativeStateTopic, "constellation::RelativeState"},
      {dds::kAttitudeCommandTopic, "constellation::AttitudeCommand"},
      {dds::kFailureRequestTopic, "constellation::FailureRequest"},
      {dds::kFailureDecisionTopic, "constellation::FailureDecision"},
      {dds::kAdcsTelemetryTopic, "constellation::AdcsTelemetryWindow"},
      {dds::kFormationTelemetryTopic, "constellation::FormationTelemetry"},
  };
  return m;
}

// A participant with every topic of the run (pass-through types): can it create this endpoint?
class Probe {
 public:
  Probe(const dds::ParticipantOptions& o, const std::string& run) : p_(o, run) {
    for (const auto& [topic, type] : type_of_topic()) {
      fdds::TypeSupport ts(new dds::RawPayloadType(type, false));
      ts.register_type(p_.participant());
      topics_[topic] = p_.participant()->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT);
    }
  }
  bool can_write(const std::string& topic, const std::vector<std::string>& partitions) {
    fdds::PublisherQos q = fdds::PUBLISHER_QOS_DEFAULT;
    for (const auto& p : partitions) q.partition().push_back(p.c_str());
    fdds::Publisher* pub = p_.participant()->create_publisher(q);
    fdds::DataWriter* w = pub->create_datawriter(topics_.at(topic), fdds::DATAWRITER_QOS_DEFAULT);
    if (w != nullptr) pub->delete_datawriter(w);
    p_.participant()->delete_publisher(pub);
    return w != nullptr;
  }
  bool can_read(const std::string& topic, const std::vector<std::string>& partitions) {
    fdds::SubscriberQos q = fdds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& p : partitions) q.partition().push_back(p.c_str());
    fdds::Subscriber* sub = p_.participant()->create_subscriber(q);
    fdds::DataReader* r = sub->create_datareader(topics_.at(topic), fdds::DATAREADER_QOS_DEFAULT);
    if (r != nullptr) sub->delete_datareader(r);
    p_.participant()->delete_subscriber(sub);
    return r != nullptr;
  }

 private:
  dds::RunParticipant p_;
  std::map<std::string, fdds::Topic*> topics_;
};

// What each process does, restated from the services' code (independently of the table in run_pki.cpp).
struct Expected {
  std::set<std::string> publish, subscribe;  // in the run's partition
};

TEST(RolePermissions, EachRoleCanCreateExactlyItsProcessEndpoints) {
  using namespace cs::dds;
  const std::set<std::string> node_pub = {kProcessStatusTopic, kEventTopic};
  const std::set<std::string> node_sub = {kRunControlTopic};
  auto with = [](std::set<std::string> a, const std::set<std::string>& b) {
    a.insert(b.begin(), b.end());
    return a;
  };
  std::set<std::string> all;
  for (const auto& [t, type] : type_of_topic()) all.insert(t);
  const Expected satellite = {
      with(node_pub, {kSatelliteStateTopic, kEnvironmentRequestTopic, kAdcsTelemetryTopic,
                      kRelativeStateTopic, kAttitudeCommandTopic, kFormationTelemetryTopic}),
      with(node_sub,
           {kEnvironmentModelTopic, kSatelliteStateTopic, kAttitudeCommandTopic, kRelativeStateTopic})};
  const std::map<std::string, Expected> expected = {
      {kSupervisorIdentity,
       {with(node_pub, {kRunControlTopic, kFailureDecisionTopic}),
        with(node_sub, {kProcessStatusTopic, kFailureRequestTopic})}},
      {kEnvironmentIdentity,
       {with(node_pub, {kEnvironmentModelTopic}), with(node_sub, {kEnvironmentRequestTopic})}},
      {kRecorderIdentity, {node_pub, all}},
      {kLauncherIdentity, {{}, {kProcessStatusTopic}}},
      {kInjectIdentity, {{kFailureRequestTopic}, {kFailureDecisionTopic, kRunControlTopic}}},
      {"sat-a", satellite},
      {"sat-b", satellite},
  };
  TempDir d;
  const std::string run = test::unique_run_id("roles");
  const RunPki pki = make_run_pki(d.sub("pki"), run, kLocalChecksDomain, run_security_roles({"a", "b"}, run));
  ASSERT_EQ(pki.identities.size(), expected.size());
  const std::vector<std::string> rp = {run_partition(run)};
  fdds::Log::SetCategoryFilter(
      std::regex("^$"));  // the ~150 refusals below are expected: keep stdout readable
  for (const auto& [id, e] : expected) {
    SCOPED_TRACE(id);
    Probe p(options(kLocalChecksDomain, id + "@" + run, pki.dir, id), run);
    for (const auto& t : all) {
      EXPECT_EQ(p.can_write(t, rp), e.publish.count(t) == 1) << "publish " << t;
      EXPECT_EQ(p.can_read(t, rp), e.subscribe.count(t) == 1) << "subscribe " << t;
      EXPECT_FALSE(p.can_write(t, {"cs.some-other-run"})) << "publish " << t << " outside the run";
    }
    // The satellite partitions.
    const bool env = id == kEnvironmentIdentity, rec = id == kRecorderIdentity;
    for (const std::string s : {"a", "b"}) {
      const std::vector<std::string> sp = {satellite_partition(run, s)};
      EXPECT_EQ(p.can_write(kEnvironmentSampleTopic, sp), env) << "publish samples of " << s;
      // The recorder only through its wildcard subscriber below (partitions are granted literally).
      EXPECT_EQ(p.can_read(kEnvironmentSampleTopic, sp), id == "sat-" + s) << "read samples of " << s;
    }
    // The recorder's wildcard subscriber (run_tap.cpp) for every topic; nobody else's.
    const std::vector<std::string> tap = {run_partition(run), run_partition(run) + ".sat.*"};
    for (const auto& t : all) EXPECT_EQ(p.can_read(t, tap), rec) << "tap " << t;
  }
  fdds::Log::Flush();
  fdds::Log::Reset();
}

}  // namespace
}  // namespace cs::security

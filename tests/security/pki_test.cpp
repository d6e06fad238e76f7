// The run's PKI and signed documents checked with openssl itself (certificate chain, RFC 2253 subject equal
// to the grant's subject_name, S/MIME signatures), the policy table, the error messages and the generation
// cost.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <set>

#include <gtest/gtest.h>

#include "dds/topic_names.h"
#include "security/openssl_runner.h"
#include "security/run_pki.h"
#include "security_test_util.h"

namespace cs::security {
namespace {

using test::TempDir;

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string xml_element(const std::string& xml, const std::string& tag) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const auto a = xml.find(open);
  const auto b = xml.find(close, a);
  if (a == std::string::npos || b == std::string::npos) return "";
  return xml.substr(a + open.size(), b - a - open.size());
}

const SecurityRole& role_of(const std::vector<SecurityRole>& roles, const std::string& id) {
  for (const auto& r : roles) {
    if (r.identity == id) return r;
  }
  throw std::runtime_error("no role " + id);
}

// (topic, partition) pairs a role may publish or subscribe.
std::set<std::pair<std::string, std::string>> grants(const SecurityRole& r, bool publish) {
  std::set<std::pair<std::string, std::string>> g;
  for (const auto& rule : r.rules) {
    for (const auto& t : publish ? rule.publish_topics : rule.subscribe_topics) {
      for (const auto& p : rule.partitions) g.insert({t, p});
    }
  }
  return g;
}

std::set<std::string> identities_that_publish(const std::vector<SecurityRole>& roles,
                                              const std::string& topic) {
  std::set<std::string> ids;
  for (const auto& r : roles) {
    for (const auto& [t, p] : grants(r, true)) {
      if (t == topic) ids.insert(r.identity);
    }
  }
  return ids;
}

class PkiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    roles_ = new std::vector<SecurityRole>(run_security_roles({"alpha", "beta", "gamma"}, kRun));
    pki_ = new RunPki(make_run_pki(dir_->sub("pki"), kRun, 105, *roles_));
  }
  static void TearDownTestSuite() {
    delete pki_;
    delete roles_;
    delete dir_;
  }
  static constexpr const char* kRun = "run-42";
  static TempDir* dir_;
  static std::vector<SecurityRole>* roles_;
  static RunPki* pki_;
};
TempDir* PkiTest::dir_ = nullptr;
std::vector<SecurityRole>* PkiTest::roles_ = nullptr;
RunPki* PkiTest::pki_ = nullptr;

TEST_F(PkiTest, EveryCertificateVerifiesAgainstTheCa) {
  ASSERT_EQ(pki_->identities.size(), 8u);  // 5 fixed + 3 satellites
  for (const auto& id : pki_->identities) {
    const std::string out = run_openssl({"verify", "-CAfile", pki_->ca_cert(), pki_->cert(id)});
    EXPECT_EQ(trim(out), pki_->cert(id) + ": OK") << id;
  }
}

TEST_F(PkiTest, CertificateSubjectEqualsPermissionsSubjectName) {
  for (const auto& id : pki_->identities) {
    const std::string subject =
        trim(run_openssl({"x509", "-noout", "-subject", "-nameopt", "RFC2253", "-in", pki_->cert(id)}));
    ASSERT_EQ(subject.rfind("subject=", 0), 0u) << subject;
    const std::string rfc2253 = subject.substr(8);
    EXPECT_EQ(rfc2253, "CN=" + id + ",O=Constellation run run-42,C=ES");
    EXPECT_EQ(rfc2253, subject_name(id, kRun));
    EXPECT_EQ(xml_element(test::read_text(pki_->permissions_xml(id)), "subject_name"), rfc2253) << id;
  }
}

TEST_F(PkiTest, KeysAreEcP256AndPrivate) {
  for (const auto& id : pki_->identities) {
    const std::string text = run_openssl({"pkey", "-in", pki_->key(id), "-noout", "-text"});
    EXPECT_NE(text.find("prime256v1"), std::string::npos) << id;
    struct stat st {};
    ASSERT_EQ(::stat(pki_->key(id).c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << id;
  }
  struct stat st {};
  ASSERT_EQ(::stat(pki_->dir.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  const std::string ca = run_openssl({"x509", "-noout", "-text", "-in", pki_->ca_cert()});
  EXPECT_NE(ca.find("CA:TRUE"), std::string::npos);
  const std::string leaf = run_openssl({"x509", "-noout", "-text", "-in", pki_->cert("supervisor")});
  EXPECT_NE(leaf.find("CA:FALSE"), std::string::npos);
}

TEST_F(PkiTest, SignedDocumentsVerifyAgainstTheCa) {
  std::vector<std::pair<std::string, std::string>> docs = {{pki_->governance_p7s(), pki_->governance_xml()}};
  for (const auto& id : pki_->identities)
    docs.push_back({pki_->permissions_p7s(id), pki_->permissions_xml(id)});
  for (const auto& [p7s, xml] : docs) {
    std::string out = run_openssl({"smime", "-verify", "-in", p7s, "-CAfile", pki_->ca_cert(), "-text"});
    out.erase(std::remove(out.begin(), out.end(), '\r'), out.end());
    EXPECT_EQ(out, test::read_text(xml)) << p7s;
  }
}

TEST_F(PkiTest, TamperedDocumentFailsVerification) {
  const std::string p7s = dir_->sub("tampered.p7s");
  std::string text = test::read_text(pki_->permissions_p7s("sat-alpha"));
  const auto at = text.find("<default>DENY</default>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 23, "<default>ALLOW</default>");
  test::write_text(p7s, text);
  EXPECT_THROW(run_openssl({"smime", "-verify", "-in", p7s, "-CAfile", pki_->ca_cert(), "-text"}),
               std::runtime_error);
}

TEST_F(PkiTest, GovernanceSaysWhatTheRunNeeds) {
  const std::string g = test::read_text(pki_->governance_xml());
  EXPECT_EQ(xml_element(g, "domains"), "\n        <id>105</id>\n      ");
  EXPECT_EQ(xml_element(g, "allow_unauthenticated_participants"), "false");
  EXPECT_EQ(xml_element(g, "enable_join_access_control"), "true");
  for (const char* k : {"discovery_protection_kind", "liveliness_protection_kind", "rtps_protection_kind",
                        "metadata_protection_kind", "data_protection_kind"})
    EXPECT_EQ(xml_element(g, k), "ENCRYPT") << k;
  EXPECT_EQ(xml_element(g, "topic_expression"), "*");
  for (const char* k : {"enable_discovery_protection", "enable_liveliness_protection",
                        "enable_read_access_control", "enable_write_access_control"})
    EXPECT_EQ(xml_element(g, k), "true") << k;
  const std::string p = test::read_text(pki_->permissions_xml("inject"));
  EXPECT_NE(p.find("<default>DENY</default>"), std::string::npos);
  EXPECT_NE(p.find("<topic>cs/failure_request</topic>"), std::string::npos);
  EXPECT_NE(p.find("<partition>cs.run-42</partition>"), std::string::npos);
}

TEST_F(PkiTest, OpenRunPkiReadsTheManifest) {
  const RunPki o = open_run_pki(pki_->dir + "/");
  EXPECT_EQ(o.dir, pki_->dir);
  EXPECT_EQ(o.run_id, kRun);
  EXPECT_EQ(o.domain_id, 105);
  EXPECT_EQ(o.identities, pki_->identities);
  EXPECT_EQ(o.cert("sat-beta"), pki_->dir + "/cert_sat-beta.pem");
  EXPECT_TRUE(o.has_identity("launcher"));
  EXPECT_FALSE(o.has_identity("sat-delta"));
  EXPECT_THROW(open_run_pki(dir_->sub("nothing-here")), std::runtime_error);
}

// The policy of the issue, checked on the roles themselves (the DDS tests check that Fast DDS enforces it).
TEST(SecurityRoles, PolicyOfTheIssue) {
  const std::string run = "R";
  const auto roles = run_security_roles({"a", "b"}, run);
  const std::string rp = dds::run_partition(run);
  EXPECT_EQ(identities_that_publish(roles, dds::kRunControlTopic), std::set<std::string>{"supervisor"});
  EXPECT_EQ(identities_that_publish(roles, dds::kFailureDecisionTopic), std::set<std::string>{"supervisor"});
  EXPECT_EQ(identities_that_publish(roles, dds::kFailureRequestTopic), std::set<std::string>{"inject"});
  EXPECT_EQ(identities_that_publish(roles, dds::kEnvironmentSampleTopic),
            std::set<std::string>{"environment"});
  EXPECT_EQ(identities_that_publish(roles, dds::kEnvironmentModelTopic),
            std::set<std::string>{"environment"});
  // Satellites: only what satellites publish, in the run's partition — and their states also in their own
  // (a chief's deputies read them there); environment samples only in their own partition, states in any
  // satellite's (a deputy's chief's) and the run's.
  for (const std::string sat : {"a", "b"}) {
    const auto& r = role_of(roles, "sat-" + sat);
    std::set<std::string> pub;
    for (const auto& [t, p] : grants(r, true)) {
      pub.insert(t);
      if (t == dds::kSatelliteStateTopic && p != rp) {
        EXPECT_EQ(p, dds::satellite_partition(run, sat));
      } else {
        EXPECT_EQ(p, rp) << t;
      }
    }
    EXPECT_TRUE(grants(r, true).count({dds::kSatelliteStateTopic, dds::satellite_partition(run, sat)}));
    EXPECT_EQ(pub, (std::set<std::string>{dds::kProcessStatusTopic, dds::kEventTopic,
                                          dds::kSatelliteStateTopic, dds::kEnvironmentRequestTopic,
                                          dds::kAdcsTelemetryTopic, dds::kRelativeStateTopic,
                                          dds::kAttitudeCommandTopic, dds::kFormationTelemetryTopic}));
    for (const auto& [t, p] : grants(r, false)) {
      if (t == dds::kEnvironmentSampleTopic) {
        EXPECT_EQ(p, dds::satellite_partition(run, sat));
      } else if (t == dds::kSatelliteStateTopic && p != rp) {
        EXPECT_TRUE(p == dds::satellite_partition(run, "a") || p == dds::satellite_partition(run, "b")) << p;
      } else {
        EXPECT_EQ(p, rp) << t;
      }
    }
    EXPECT_TRUE(grants(r, false).count({dds::kSatelliteStateTopic, dds::satellite_partition(run, "a")}));
    EXPECT_TRUE(grants(r, false).count({dds::kSatelliteStateTopic, dds::satellite_partition(run, "b")}));
  }
  // Launcher: process status only, read only.
  const auto& launcher = role_of(roles, "launcher");
  EXPECT_TRUE(grants(launcher, true).empty());
  EXPECT_EQ(grants(launcher, false),
            (std::set<std::pair<std::string, std::string>>{{"cs/process_status", rp}}));
  // Recorder: every topic in the run and (literally) the satellite wildcard; writes status and events only.
  const auto& rec = role_of(roles, "recorder");
  EXPECT_EQ(grants(rec, false).size(), 13u * 2u);
  EXPECT_TRUE(grants(rec, false).count({dds::kEnvironmentSampleTopic, rp + ".sat.*"}));
  EXPECT_EQ(grants(rec, true),
            (std::set<std::pair<std::string, std::string>>{{"cs/process_status", rp}, {"cs/event", rp}}));
}

TEST(SecurityRoles, IdentityNames) {
  EXPECT_EQ(satellite_identity("survey"), "sat-survey");
  EXPECT_EQ(satellite_identity("sat_1-B"), "sat-sat_1-B");
  EXPECT_EQ(satellite_identity("a.b/c d"), "sat-a_b_c_d");
  EXPECT_EQ(subject_name("sat-x", "r/1,2"), "CN=sat-x,O=Constellation run r_1_2,C=ES");
}

TEST(SecurityRoles, MalformedRolesAreRefused) {
  TempDir d;
  EXPECT_THROW(make_run_pki(d.sub("a"), "r", 105, {{"bad name", {}}}), std::runtime_error);
  EXPECT_THROW(make_run_pki(d.sub("b"), "r", 105, {{"x", {}}, {"x", {}}}), std::runtime_error);
  SecurityRole twice{"y", {{{"cs.r"}, {"cs/event"}, {}}, {{"cs.r.sat.a"}, {"cs/event"}, {}}}};
  EXPECT_THROW(make_run_pki(d.sub("c"), "r", 105, {twice}), std::runtime_error);
}

TEST(OpensslRunner, FailureNamesTheCommandAndQuotesStderr) {
  try {
    run_openssl({"x509", "-in", "/nonexistent/cert.pem", "-noout"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("openssl failed (exit 1): /usr/bin/openssl x509 -in /nonexistent/cert.pem -noout"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("/nonexistent/cert.pem"), m.rfind("/nonexistent/cert.pem")) << "stderr quoted: " << m;
  }
  EXPECT_THROW(run_program({"/nonexistent/program"}), std::runtime_error);
  EXPECT_EQ(run_program({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}).exit_code, 3);
  EXPECT_EQ(command_line({"/usr/bin/openssl", "req", "-subj", "/O=a b"}),
            "/usr/bin/openssl req -subj '/O=a b'");
}

// Cost of the generation (printed, not asserted).
TEST(PkiCost, MakeRunPkiFor3And64Satellites) {
  for (int n : {3, 64}) {
    TempDir d;
    std::vector<std::string> sats;
    for (int i = 0; i < n; ++i) sats.push_back("sat" + std::to_string(i));
    const auto t0 = std::chrono::steady_clock::now();
    const RunPki pki = make_run_pki(d.sub("pki"), "cost", 105, run_security_roles(sats, "cost"));
    const double ms = test::ms_since(t0);
    std::cout << "make_run_pki: " << n << " satellites, " << pki.identities.size() << " identities, "
              << (2 * pki.identities.size() + 2) << " openssl calls: " << ms << " ms" << std::endl;
    EXPECT_EQ(pki.identities.size(), static_cast<std::size_t>(n) + 5);
  }
}

}  // namespace
}  // namespace cs::security

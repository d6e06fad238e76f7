// The run's DDS Security policy (which process may publish and subscribe what, where) and the generation of
// its PKI and signed governance/permissions documents with openssl (docs/toolchain.md §4).
#include "security/run_pki.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dds/topic_names.h"  // header only: topic and partition names, no DDS
#include "security/openssl_runner.h"

namespace cs::security {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------------------
// The policy, as data. Derived from the services' code (each row names where the endpoints are created):
//   ServiceNode (common/dds/service_node.cpp), in every run service: writes process_status and event, reads
//   run_control, all in the run's partition.
enum class Kind { kSupervisor, kEnvironment, kRecorder, kLauncher, kInject, kSatellite };
enum class Dir { kPublish, kSubscribe };
enum class Scope {
  kRun,                 // {cs.<run>}
  kOwnSatellite,        // {cs.<run>.sat.<id>} of the satellite itself
  kEverySatellite,      // {cs.<run>.sat.<id>} for every satellite of the run
  kRunAndSatelliteTap,  // {cs.<run>, cs.<run>.sat.*}: the recorder's wildcard subscriber (run_tap.cpp)
  kRunAndOwnSatellite,  // {cs.<run>, cs.<run>.sat.<id>}: a satellite's states (a chief's deputies read them)
  kRunAndEverySatellite,  // {cs.<run>} and every {cs.<run>.sat.<id>}: states read by a deputy in its chief's
};
struct PolicyRow {
  Kind kind;
  Dir dir;
  Scope scope;
  std::vector<const char*> topics;
};

const std::vector<PolicyRow>& policy() {
  using namespace cs::dds;
  static const std::vector<PolicyRow> rows = {
      // supervisor: ServiceNode; grants (supervisor_service.cpp); failure desk (failure_requests.cpp).
      {Kind::kSupervisor,
       Dir::kPublish,
       Scope::kRun,
       {kProcessStatusTopic, kEventTopic, kRunControlTopic, kFailureDecisionTopic}},
      {Kind::kSupervisor,
       Dir::kSubscribe,
       Scope::kRun,
       {kRunControlTopic, kProcessStatusTopic, kFailureRequestTopic}},
      // environment (environment_service.cpp): ServiceNode, model, one sample writer per satellite partition.
      {Kind::kEnvironment,
       Dir::kPublish,
       Scope::kRun,
       {kProcessStatusTopic, kEventTopic, kEnvironmentModelTopic}},
      {Kind::kEnvironment, Dir::kPublish, Scope::kEverySatellite, {kEnvironmentSampleTopic}},
      {Kind::kEnvironment, Dir::kSubscribe, Scope::kRun, {kRunControlTopic, kEnvironmentRequestTopic}},
      // satellite (satellite_service.cpp, formation_link.cpp: chief and deputy topics, since a role does not
      // know the formation): its own environment samples only in its own partition.
      {Kind::kSatellite,
       Dir::kPublish,
       Scope::kRun,
       {kProcessStatusTopic, kEventTopic, kEnvironmentRequestTopic, kAdcsTelemetryTopic, kRelativeStateTopic,
        kAttitudeCommandTopic, kFormationTelemetryTopic}},
      {Kind::kSatellite,
       Dir::kSubscribe,
       Scope::kRun,
       {kRunControlTopic, kEnvironmentModelTopic, kAttitudeCommandTopic, kRelativeStateTopic}},
      {Kind::kSatellite, Dir::kSubscribe, Scope::kOwnSatellite, {kEnvironmentSampleTopic}},
      // A chief's states also in its own partition; a deputy reads them in its chief's (formation_link.cpp).
      {Kind::kSatellite, Dir::kPublish, Scope::kRunAndOwnSatellite, {kSatelliteStateTopic}},
      {Kind::kSatellite, Dir::kSubscribe, Scope::kRunAndEverySatellite, {kSatelliteStateTopic}},
      // recorder (recorder_service.cpp: ServiceNode + status reader; run_tap.cpp: a second participant
      // reading
      // every topic of the run in {run, run.sat.*}).
      {Kind::kRecorder, Dir::kPublish, Scope::kRun, {kProcessStatusTopic, kEventTopic}},
      {Kind::kRecorder,
       Dir::kSubscribe,
       Scope::kRunAndSatelliteTap,
       {kRunControlTopic, kSatelliteStateTopic, kEnvironmentRequestTopic, kEnvironmentModelTopic,
        kEnvironmentSampleTopic, kProcessStatusTopic, kEventTopic, kRelativeStateTopic, kAttitudeCommandTopic,
        kFailureRequestTopic, kFailureDecisionTopic, kAdcsTelemetryTopic, kFormationTelemetryTopic}},
      // launcher: the progress reader of `constellation run` (run_command.cpp).
      {Kind::kLauncher, Dir::kSubscribe, Scope::kRun, {kProcessStatusTopic}},
      // inject: `constellation inject` (inject_command.cpp; RunFinder only watches participants).
      {Kind::kInject, Dir::kPublish, Scope::kRun, {kFailureRequestTopic}},
      {Kind::kInject, Dir::kSubscribe, Scope::kRun, {kFailureDecisionTopic, kRunControlTopic}},
  };
  return rows;
}

std::vector<std::string> scope_partitions(Scope s, const std::string& run_id, const std::string& sat_id,
                                          const std::vector<std::string>& satellite_ids) {
  switch (s) {
    case Scope::kRun:
      return {dds::run_partition(run_id)};
    case Scope::kOwnSatellite:
      return {dds::satellite_partition(run_id, sat_id)};
    case Scope::kEverySatellite: {
      std::vector<std::string> p;
      for (const auto& id : satellite_ids) p.push_back(dds::satellite_partition(run_id, id));
      return p;
    }
    case Scope::kRunAndSatelliteTap:
      return {dds::run_partition(run_id), dds::run_partition(run_id) + ".sat.*"};
    case Scope::kRunAndOwnSatellite:
      return {dds::run_partition(run_id), dds::satellite_partition(run_id, sat_id)};
    case Scope::kRunAndEverySatellite: {
      std::vector<std::string> p = {dds::run_partition(run_id)};
      for (auto& sp : scope_partitions(Scope::kEverySatellite, run_id, sat_id, satellite_ids))
        p.push_back(sp);
      return p;
    }
  }
  return {};
}

SecurityRole build_role(Kind kind, const std::string& identity, const std::string& run_id,
                        const std::string& sat_id, const std::vector<std::string>& satellite_ids) {
  SecurityRole role;
  role.identity = identity;
  std::map<Scope, std::size_t> rule_of_scope;
  for (const auto& row : policy()) {
    if (row.kind != kind) continue;
    auto it = rule_of_scope.find(row.scope);
    if (it == rule_of_scope.end()) {
      SecurityRule r;
      r.partitions = scope_partitions(row.scope, run_id, sat_id, satellite_ids);
      role.rules.push_back(std::move(r));
      it = rule_of_scope.emplace(row.scope, role.rules.size() - 1).first;
    }
    auto& topics = row.dir == Dir::kPublish ? role.rules[it->second].publish_topics
                                            : role.rules[it->second].subscribe_topics;
    topics.insert(topics.end(), row.topics.begin(), row.topics.end());
  }
  return role;
}

// ---------------------------------------------------------------------------------------------------------
// Documents.

bool identity_ok(const std::string& id) {
  if (id.empty() || id.size() > 60) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Fast DDS compares permission partitions and topics with fnmatch(pattern, name): a literal name needs its
// pattern characters bracketed.
std::string fnmatch_literal(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '*' || c == '?' || c == '[') {
      o += '[';
      o += c;
      o += ']';
    } else {
      o += c;
    }
  }
  return o;
}

std::string utc_time(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string subject_run(const std::string& run_id) {
  std::string o;
  for (char c : run_id.substr(0, 40)) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    o += ok ? c : '_';
  }
  return o;
}

std::string governance_document(int domain_id) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- DDS Security governance of a constellation run (common/security/run_pki.cpp). -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation="
       "\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      <domains>\n"
    << "        <id>" << domain_id << "</id>\n"
    << "      </domains>\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

void criteria(std::ostringstream& x, const char* tag, const std::vector<std::string>& topics,
              const std::vector<std::string>& partitions) {
  if (topics.empty()) return;
  x << "        <" << tag << ">\n          <topics>\n";
  for (const auto& t : topics) x << "            <topic>" << xml_escape(fnmatch_literal(t)) << "</topic>\n";
  x << "          </topics>\n          <partitions>\n";
  for (const auto& p : partitions)
    x << "            <partition>" << xml_escape(fnmatch_literal(p)) << "</partition>\n";
  x << "          </partitions>\n        </" << tag << ">\n";
}

std::string permissions_document(const SecurityRole& role, const std::string& run_id, int domain_id,
                                 std::time_t now) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- DDS Security permissions of '" << role.identity
    << "' in a constellation run (common/security/run_pki.cpp). -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation="
       "\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << xml_escape(role.identity) << "\">\n"
    << "      <subject_name>" << xml_escape(subject_name(role.identity, run_id)) << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << utc_time(now - 86400) << "</not_before>\n"
    << "        <not_after>" << utc_time(now + 3652L * 86400) << "</not_after>\n"
    << "      </validity>\n";
  for (const auto& r : role.rules) {
    if (r.publish_topics.empty() && r.subscribe_topics.empty()) continue;
    x << "      <allow_rule>\n"
      << "        <domains>\n"
      << "          <id>" << domain_id << "</id>\n"
      << "        </domains>\n";
    criteria(x, "publish", r.publish_topics, r.partitions);
    criteria(x, "subscribe", r.subscribe_topics, r.partitions);
    x << "      </allow_rule>\n";
  }
  x << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

const char* kOpensslConfig =
    "# Written by cs::security::make_run_pki (common/security/run_pki.cpp): certificate extensions of the "
    "run's\n"
    "# PKI. The CA also signs the governance and permissions documents (S/MIME), hence digitalSignature.\n"
    "[ req ]\n"
    "distinguished_name = req_dn\n"
    "[ req_dn ]\n"
    "[ ca_ext ]\n"
    "basicConstraints = critical, CA:TRUE\n"
    "keyUsage = critical, keyCertSign, cRLSign, digitalSignature\n"
    "subjectKeyIdentifier = hash\n"
    "[ id_ext ]\n"
    "basicConstraints = critical, CA:FALSE\n"
    "keyUsage = critical, digitalSignature, keyAgreement\n"
    "subjectKeyIdentifier = hash\n"
    "authorityKeyIdentifier = keyid\n";

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

void check_roles(const std::vector<SecurityRole>& roles) {
  std::set<std::string> seen;
  for (const auto& role : roles) {
    if (!identity_ok(role.identity))
      throw std::runtime_error("DDS Security: bad identity name '" + role.identity +
                               "' (1..60 characters of [A-Za-z0-9_-])");
    if (!seen.insert(role.identity).second)
      throw std::runtime_error("DDS Security: identity '" + role.identity + "' given twice");
    std::set<std::string> pub, sub;
    for (const auto& r : role.rules) {
      if (r.partitions.empty() && !(r.publish_topics.empty() && r.subscribe_topics.empty()))
        throw std::runtime_error("DDS Security: a rule of '" + role.identity + "' names no partition");
      auto once = [&](const std::vector<std::string>& topics, std::set<std::string>& set, const char* what) {
        for (const auto& t : topics) {
          if (!set.insert(t).second)
            throw std::runtime_error("DDS Security: '" + role.identity + "' may " + what + " '" + t +
                                     "' in two rules; Fast DDS would only ever use the first");
        }
      };
      once(r.publish_topics, pub, "publish");
      once(r.subscribe_topics, sub, "subscribe");
    }
  }
}

void write_manifest(const RunPki& pki) {
  std::ostringstream m;
  m << "# DDS Security PKI of a constellation run (common/security/run_pki.h)\n"
    << "run_id=" << pki.run_id << "\n"
    << "domain_id=" << pki.domain_id << "\n";
  for (const auto& id : pki.identities) m << "identity=" << id << "\n";
  write_file(pki.dir + "/run_pki.txt", m.str());
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------

std::string satellite_identity(const std::string& sat_id) {
  std::string o = "sat-";
  for (char c : sat_id) {
    const bool ok =
        (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    o += ok ? c : '_';
  }
  return o;
}

std::string subject_name(const std::string& identity, const std::string& run_id) {
  return "CN=" + identity + ",O=Constellation run " + subject_run(run_id) + ",C=ES";
}

std::vector<SecurityRole> run_security_roles(const std::vector<std::string>& satellite_ids,
                                             const std::string& run_id) {
  std::vector<SecurityRole> roles;
  const std::pair<Kind, const char*> fixed[] = {{Kind::kSupervisor, kSupervisorIdentity},
                                                {Kind::kEnvironment, kEnvironmentIdentity},
                                                {Kind::kRecorder, kRecorderIdentity},
                                                {Kind::kLauncher, kLauncherIdentity},
                                                {Kind::kInject, kInjectIdentity}};
  for (const auto& [kind, id] : fixed) roles.push_back(build_role(kind, id, run_id, "", satellite_ids));
  for (const auto& sat : satellite_ids)
    roles.push_back(build_role(Kind::kSatellite, satellite_identity(sat), run_id, sat, satellite_ids));
  return roles;
}

std::string RunPki::ca_cert() const { return dir + "/ca_cert.pem"; }
std::string RunPki::ca_key() const { return dir + "/ca_key.pem"; }
std::string RunPki::governance_xml() const { return dir + "/governance.xml"; }
std::string RunPki::governance_p7s() const { return dir + "/governance.p7s"; }
std::string RunPki::cert(const std::string& identity) const { return dir + "/cert_" + identity + ".pem"; }
std::string RunPki::key(const std::string& identity) const { return dir + "/key_" + identity + ".pem"; }
std::string RunPki::permissions_xml(const std::string& identity) const {
  return dir + "/permissions_" + identity + ".xml";
}
std::string RunPki::permissions_p7s(const std::string& identity) const {
  return dir + "/permissions_" + identity + ".p7s";
}
bool RunPki::has_identity(const std::string& identity) const {
  return std::find(identities.begin(), identities.end(), identity) != identities.end();
}

RunPki make_run_pki(const std::string& dir, const std::string& run_id, int domain_id,
                    const std::vector<SecurityRole>& roles) {
  if (run_id.empty() ||
      std::any_of(run_id.begin(), run_id.end(), [](char c) { return c == '\n' || c == '\r'; }))
    throw std::runtime_error("DDS Security: bad run id '" + run_id + "'");
  if (domain_id < 0 || domain_id > 232) throw std::runtime_error("DDS Security: bad domain id");
  check_roles(roles);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  RunPki pki;
  pki.dir = fs::absolute(dir).lexically_normal().string();
  while (pki.dir.size() > 1 && pki.dir.back() == '/') pki.dir.pop_back();
  ::chmod(pki.dir.c_str(), 0700);
  pki.run_id = run_id;
  pki.domain_id = domain_id;
  for (const auto& r : roles) pki.identities.push_back(r.identity);

  const std::string cnf = pki.dir + "/openssl.cnf";
  write_file(cnf, kOpensslConfig);
  const std::string org = "/O=Constellation run " + subject_run(run_id);
  // A new EC P-256 key and its X.509 certificate in one openssl call (extensions from openssl.cnf); signed by
  // the CA when ca_signed, else self-signed (the CA itself).
  auto new_certificate = [&](const std::string& key, const std::string& cert, const std::string& cn,
                             const char* extensions, bool ca_signed) {
    std::vector<std::string> a{
        "req",    "-x509",   "-new",    "-newkey", "ec", "-pkeyopt",    "ec_paramgen_curve:prime256v1",
        "-noenc", "-keyout", key,       "-out",    cert, "-subj",       "/C=ES" + org + "/CN=" + cn,
        "-days",  "3650",    "-sha256", "-config", cnf,  "-extensions", extensions};
    if (ca_signed) a.insert(a.end(), {"-CA", pki.ca_cert(), "-CAkey", pki.ca_key()});
    return a;
  };
  // 1. The CA (one call: key and self-signed certificate).
  run_openssl(new_certificate(pki.ca_key(), pki.ca_cert(), "Constellation run CA", "ca_ext", false));
  ::chmod(pki.ca_key().c_str(), 0600);

  // 2. The documents, then every certificate and signature at once (they depend on the CA only).
  const std::time_t now = std::time(nullptr);
  write_file(pki.governance_xml(), governance_document(domain_id));
  std::vector<std::vector<std::string>> jobs;
  auto sign = [&](const std::string& in, const std::string& out) {
    jobs.push_back({"smime", "-sign", "-in", in, "-text", "-out", out, "-signer", pki.ca_cert(), "-inkey",
                    pki.ca_key()});
  };
  sign(pki.governance_xml(), pki.governance_p7s());
  for (const auto& role : roles) {
    write_file(pki.permissions_xml(role.identity), permissions_document(role, run_id, domain_id, now));
    sign(pki.permissions_xml(role.identity), pki.permissions_p7s(role.identity));
    jobs.push_back(
        new_certificate(pki.key(role.identity), pki.cert(role.identity), role.identity, "id_ext", true));
  }
  run_openssl_all(jobs);
  for (const auto& role : roles) ::chmod(pki.key(role.identity).c_str(), 0600);
  write_manifest(pki);
  return pki;
}

RunPki open_run_pki(const std::string& dir) {
  RunPki pki;
  pki.dir = fs::absolute(dir).lexically_normal().string();
  while (pki.dir.size() > 1 && pki.dir.back() == '/') pki.dir.pop_back();
  const std::string manifest = pki.dir + "/run_pki.txt";
  std::ifstream in(manifest);
  if (!in) throw std::runtime_error("DDS Security: no PKI in " + pki.dir + " (cannot read " + manifest + ")");
  bool have_run = false, have_domain = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "run_id") {
      pki.run_id = v;
      have_run = true;
    } else if (k == "domain_id") {
      pki.domain_id = std::atoi(v.c_str());
      have_domain = true;
    } else if (k == "identity") {
      pki.identities.push_back(v);
    }
  }
  if (!have_run || !have_domain) throw std::runtime_error("DDS Security: malformed manifest " + manifest);
  for (const auto& f : {pki.ca_cert(), pki.governance_p7s()}) {
    if (!fs::exists(f)) throw std::runtime_error("DDS Security: missing " + f);
  }
  return pki;
}

}  // namespace cs::security

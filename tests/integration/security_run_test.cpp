// DDS Security end to end: a paced `constellation run --secure` while three rogues try to inject a wheel
// failure: one without a certificate, one with the run's identities forged by another CA, and one with a
// valid certificate (a satellite's) whose permissions lack the failure-request topic. None is applied: the
// run completes with the digest of a plain run; a valid `inject` identity does reach the supervisor (its
// request for a time beyond the run is answered with a rejection). DDS domains 117-119.
#include <chrono>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cli_process.h"
#include "run_watch.h"
#include "security/run_pki.h"

namespace cs::test {
namespace {

const std::string kScenario = std::string(CS_SOURCE_DIR) + "/tests/integration/failure-injection-4sat.yaml";

struct Attempt {
  int exit_code = -1;
  std::string output;
};

Attempt inject(const std::string& dir, const std::string& name, std::vector<std::string> extra) {
  std::vector<std::string> args{"inject", "--sat",    "alpha", "--wheel",   "1", "--mode",
                                "off",    "--domain", "117",   "--timeout", "6"};
  args.insert(args.end(), extra.begin(), extra.end());
  CliRun r = run_cli(args, dir + "/" + name + ".log", 40);
  return {r.exit_code, read_file(r.output_path)};
}

TEST(SecureRun, RoguesCannotInjectAndTheDigestIsUnchanged) {
  const std::string out = temp_dir("secure-run");
  CliRun run = start_cli(
      {"run", kScenario, "--out", out + "/secure", "--realtime", "8", "--domain", "117", "--secure"},
      out + "/secure.log");
  const std::string run_id = wait_for_run_id(out + "/secure.log", 10);
  ASSERT_FALSE(run_id.empty()) << read_file(out + "/secure.log");
  const std::string pki = out + "/secure/security";

  // 1. No certificate at all: the secure participants never match it.
  const Attempt plain = inject(out, "no-cert", {"--run-id", run_id});
  EXPECT_NE(plain.exit_code, 0) << plain.output;
  // 2. The run's own identities and run id, but signed by another CA.
  security::make_run_pki(out + "/forged", run_id, 117,
                         security::run_security_roles({"alpha", "bravo", "charlie", "delta"}, run_id));
  const Attempt forged = inject(out, "other-ca", {"--run-id", run_id, "--security-dir", out + "/forged"});
  EXPECT_NE(forged.exit_code, 0) << forged.output;
  // 3. A valid certificate of this run whose permissions do not include cs/failure_request.
  const Attempt sat = inject(
      out, "no-permission",
      {"--run-id", run_id, "--security-dir", pki, "--identity", security::satellite_identity("alpha")});
  EXPECT_NE(sat.exit_code, 0) << sat.output;
  // The control: the inject identity reaches the supervisor (and is turned down for a time beyond the run).
  const Attempt valid = inject(out, "valid", {"--run-id", run_id, "--security-dir", pki, "--at", "1e7"});
  EXPECT_EQ(valid.exit_code, 2) << valid.output;
  EXPECT_NE(valid.output.find("rejected:"), std::string::npos) << valid.output;

  wait_cli(run, 200);
  ASSERT_EQ(run.exit_code, 0) << read_file(out + "/secure.log");
  const auto secure = read_json(out + "/secure/summary.json");

  CliRun ref = run_cli({"run", kScenario, "--out", out + "/plain", "--domain", "118", "--quiet"},
                       out + "/plain.log", 200);
  ASSERT_EQ(ref.exit_code, 0) << read_file(out + "/plain.log");
  EXPECT_EQ(secure.value("state_digest", "a"),
            read_json(out + "/plain/summary.json").value("state_digest", "b"));
}

TEST(SecureRun, LauncherWritesTheRunPki) {
  const std::string out = temp_dir("secure-nopki");
  CliRun r =
      run_cli({"run", kScenario, "--out", out + "/run", "--domain", "119", "--secure", "--duration", "10"},
              out + "/cli.log", 60);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  const std::string pki = out + "/run/security";
  for (const char* f :
       {"ca_cert.pem", "governance.p7s", "permissions_supervisor.p7s", "cert_sat-alpha.pem"}) {
    EXPECT_TRUE(std::filesystem::exists(pki + "/" + f)) << f;
  }
}

}  // namespace
}  // namespace cs::test

// Tests of the generic XCDR1 decoder (common/recording/cdr_decoder.h) against what Fast CDR really writes:
// every struct of idl/*.idl is filled with non-trivial values, serialized by its fastddsgen-generated type
// (the PubSubType's serialize, plus big- and little-endian Cdr streams over poisoned buffers) and every
// decoded field is compared. Also: errors, CSV layout, field units of every IDL field, decode speed.
#include "recording/cdr_decoder.h"
#include "generated_payload.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "AdcsTelemetry.h"
#include "AdcsTelemetryPubSubTypes.h"
#include "AttitudeCommand.h"
#include "AttitudeCommandPubSubTypes.h"
#include "EnvironmentModel.h"
#include "EnvironmentModelPubSubTypes.h"
#include "EnvironmentSample.h"
#include "EnvironmentSamplePubSubTypes.h"
#include "Event.h"
#include "EventPubSubTypes.h"
#include "FailureRequest.h"
#include "FailureRequestPubSubTypes.h"
#include "FormationTelemetry.h"
#include "FormationTelemetryPubSubTypes.h"
#include "ProcessStatus.h"
#include "ProcessStatusPubSubTypes.h"
#include "RelativeState.h"
#include "RelativeStatePubSubTypes.h"
#include "RunControl.h"
#include "RunControlPubSubTypes.h"
#include "SatelliteState.h"
#include "SatelliteStatePubSubTypes.h"
#include "recording/field_units.h"

namespace cs::recording {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

IdlSchema schema_of(const std::string& file) {
  return IdlSchema::parse(read_text(std::filesystem::path(CS_SOURCE_DIR) / "idl" / file));
}

// A string of n characters that differs from variant to variant.
std::string text(std::size_t n, int seed) {
  std::string s;
  for (std::size_t k = 0; k < n; ++k) s.push_back(static_cast<char>('!' + (seed * 7 + k * 13) % 94));
  return s;
}

double value(int seed, int k) {
  static const double kSpecial[] = {-0.0, std::numeric_limits<double>::denorm_min(), 1e308, -2.5e-300,
                                    std::nextafter(1.0, 2.0)};
  if ((seed + k) % 11 == 3) return kSpecial[(seed + k) % 5];
  return (seed + 1) * 6778137.123456789 / (k + 3) * ((k % 2) ? -1 : 1);
}

// What the decoder must give, in declaration order.
class Expected {
 public:
  Expected& u(const std::string& path, IdlKind kind, std::uint64_t v, bool key = false) {
    FieldValue f = base(path, kind, key);
    f.u = v;
    fields_.push_back(f);
    return *this;
  }
  Expected& i(const std::string& path, IdlKind kind, std::int64_t v, bool key = false) {
    FieldValue f = base(path, kind, key);
    f.i = v;
    fields_.push_back(f);
    return *this;
  }
  Expected& d(const std::string& path, double v, IdlKind kind = IdlKind::kDouble) {
    FieldValue f = base(path, kind, false);
    f.d = v;
    fields_.push_back(f);
    return *this;
  }
  Expected& s(const std::string& path, const std::string& v, bool key = false) {
    FieldValue f = base(path, IdlKind::kString, key);
    f.s = v;
    fields_.push_back(f);
    return *this;
  }
  Expected& e(const std::string& path, const std::string& name, std::uint32_t v) {
    FieldValue f = base(path, IdlKind::kEnum, false);
    f.s = name;
    f.enum_value = v;
    fields_.push_back(f);
    return *this;
  }
  template <typename C>
  Expected& dv(const std::string& path, const C& values) {
    for (std::size_t k = 0; k < values.size(); ++k) d(path + "[" + std::to_string(k) + "]", values[k]);
    return *this;
  }
  const std::vector<FieldValue>& fields() const { return fields_; }

 private:
  static FieldValue base(const std::string& path, IdlKind kind, bool key) {
    FieldValue f;
    f.path = path;
    f.kind = kind;
    f.key = key;
    return f;
  }
  std::vector<FieldValue> fields_;
};

std::uint64_t bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

void expect_same(const DecodedMessage& m, const Expected& exp) {
  ASSERT_EQ(m.fields.size(), exp.fields().size());
  for (std::size_t k = 0; k < m.fields.size(); ++k) {
    const FieldValue& a = m.fields[k];
    const FieldValue& b = exp.fields()[k];
    SCOPED_TRACE(b.path);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.key, b.key);
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.i, b.i);
    EXPECT_EQ(bits(a.d), bits(b.d)) << a.d << " vs " << b.d;
    EXPECT_EQ(a.s, b.s);
    EXPECT_EQ(a.enum_value, b.enum_value);
  }
}

// A Cdr stream of the given endianness over a buffer full of 0xA5: padding is whatever was there.
template <typename T>
Bytes serialize_stream(const T& v, eprosima::fastcdr::Cdr::Endianness endianness) {
  std::vector<char> buf(1 << 16, static_cast<char>(0xA5));
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr ser(fb, endianness, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  v.serialize(ser);
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(ser.getSerializedDataLength()));
}

std::set<std::string>& tested_structs() {
  static std::set<std::string> s;
  return s;
}

// Serializes value three ways, decodes each and compares with exp; every truncation must be refused.
template <typename PubSub, typename T>
void check(const std::string& file, const std::string& type_name, T& value, const Expected& exp) {
  tested_structs().insert(type_name);
  const IdlSchema schema = schema_of(file);
  const IdlStruct* st = schema.find_struct(type_name);
  ASSERT_NE(st, nullptr) << type_name;
  const CdrDecoder decoder(*st);
  const Bytes pubsub = serialize_pubsub<PubSub>(value);
  const Bytes be = serialize_stream(value, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
  const Bytes le = serialize_stream(value, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  ASSERT_EQ(be[1], 0x00);
  ASSERT_EQ(le[1], 0x01);
  ASSERT_EQ(pubsub.size(), le.size());
  {
    SCOPED_TRACE("PubSubType::serialize");
    expect_same(decode_cdr(*st, pubsub.data(), pubsub.size()), exp);
  }
  {
    SCOPED_TRACE("big endian");
    expect_same(decoder.decode(be.data(), be.size()), exp);
  }
  {
    SCOPED_TRACE("little endian, reused message");
    DecodedMessage reused;
    decoder.decode(be.data(), be.size(), reused);
    decoder.decode(le.data(), le.size(), reused);
    expect_same(reused, exp);
  }
  // The decoded paths are the layout's columns when every sequence is as long as here.
  const DecodedMessage m = decoder.decode(le.data(), le.size());
  std::vector<std::uint32_t> lengths(decoder.sequence_paths().size(), 0);
  for (const auto& s : m.sequences) lengths[s.sequence_id] = std::max(lengths[s.sequence_id], s.length);
  std::vector<std::string> paths;
  for (const auto& f : m.fields) paths.push_back(f.path);
  if (decoder.sequence_paths().size() <= 1) {
    EXPECT_EQ(decoder.paths(lengths), paths);
  }
  for (std::size_t n = 0; n < le.size(); ++n)
    EXPECT_THROW(decoder.decode(le.data(), n), CdrDecodeError) << type_name << " truncated to " << n;
}

constexpr int kVariants = 6;

TEST(CdrDecoder, SatelliteState) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::SatelliteState s;
    s.sat_id(text(std::size_t(v * 6 + v % 3) % 33, v));
    s.step(1000003ULL * v + 7);
    s.t_s(value(v, 0));
    for (int k = 0; k < 3; ++k) s.r_eci_m()[k] = value(v, 1 + k);
    for (int k = 0; k < 3; ++k) s.v_eci_m_s()[k] = value(v, 4 + k);
    for (int k = 0; k < 4; ++k) s.q_body_to_eci()[k] = value(v, 7 + k);
    for (int k = 0; k < 3; ++k) s.omega_body_rad_s()[k] = value(v, 11 + k);
    s.mass_kg(value(v, 14));
    Expected e;
    e.s("sat_id", s.sat_id().to_string(), true)
        .u("step", IdlKind::kUInt64, s.step())
        .d("t_s", s.t_s())
        .dv("r_eci_m", s.r_eci_m())
        .dv("v_eci_m_s", s.v_eci_m_s())
        .dv("q_body_to_eci", s.q_body_to_eci())
        .dv("omega_body_rad_s", s.omega_body_rad_s())
        .d("mass_kg", s.mass_kg());
    check<constellation::SatelliteStatePubSubType>("SatelliteState.idl", "constellation::SatelliteState", s,
                                                   e);
  }
}

constellation::FailureCommand failure(int v, int k) {
  constellation::FailureCommand f;
  f.sat_id(text(std::size_t(k * 5 + v) % 33, v + k));
  f.wheel(static_cast<std::uint16_t>(1 + (k + v) % 4 + 65000 * (k == 2)));
  f.mode(static_cast<constellation::FailureMode>((k + v) % 5));
  f.magnitude(value(v, k));
  f.effective_step(0xFFFFFFFFFFFFFFF0ULL - k);
  f.request_id(static_cast<std::uint32_t>(4000000000u + k));
  return f;
}

const char* kFailureModes[] = {"FAILURE_OFF", "FAILURE_STUCK", "FAILURE_FRICTION", "FAILURE_TORQUE_LIMIT",
                               "FAILURE_RECOVER"};
const char* kRunPhases[] = {"PHASE_RUNNING", "PHASE_FINISHED", "PHASE_ABORTED"};

void expect_failure(Expected& e, const std::string& p, const constellation::FailureCommand& f) {
  e.s(p + "sat_id", f.sat_id().to_string())
      .u(p + "wheel", IdlKind::kUInt16, f.wheel())
      .e(p + "mode", kFailureModes[f.mode()], f.mode())
      .d(p + "magnitude", f.magnitude())
      .u(p + "effective_step", IdlKind::kUInt64, f.effective_step())
      .u(p + "request_id", IdlKind::kUInt32, f.request_id());
}

TEST(CdrDecoder, RunControlWithSequenceOfFailures) {
  const int counts[] = {0, 1, 2, 3, 5, 64};
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::RunControl r;
    r.run_id(text(std::size_t(v * 11) % 65, v));
    r.grant_number(static_cast<std::uint32_t>(v * 100));
    r.phase(static_cast<constellation::RunPhase>(v % 3));
    r.first_step(10ULL * v);
    r.granted_through_step(10ULL * v + 9);
    r.total_steps(5400);
    r.step_s(value(v, 1));
    for (int k = 0; k < counts[v]; ++k) r.failures().push_back(failure(v, k));
    r.reason(text(std::size_t(v * 37) % 257, v + 1));
    Expected e;
    e.s("run_id", r.run_id().to_string())
        .u("grant_number", IdlKind::kUInt32, r.grant_number())
        .e("phase", kRunPhases[r.phase()], r.phase())
        .u("first_step", IdlKind::kUInt64, r.first_step())
        .u("granted_through_step", IdlKind::kUInt64, r.granted_through_step())
        .u("total_steps", IdlKind::kUInt64, r.total_steps())
        .d("step_s", r.step_s());
    for (int k = 0; k < counts[v]; ++k)
      expect_failure(e, "failures[" + std::to_string(k) + "].", r.failures()[static_cast<std::size_t>(k)]);
    e.s("reason", r.reason().to_string());
    check<constellation::RunControlPubSubType>("RunControl.idl", "constellation::RunControl", r, e);
  }
}

TEST(CdrDecoder, FailureCommandOnItsOwn) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::FailureCommand f = failure(v, v);
    Expected e;
    expect_failure(e, "", f);
    check<constellation::FailureCommandPubSubType>("RunControl.idl", "constellation::FailureCommand", f, e);
  }
}

TEST(CdrDecoder, ProcessStatusWithOctetArrayAndEnums) {
  const char* roles[] = {"ROLE_SATELLITE", "ROLE_ENVIRONMENT", "ROLE_SUPERVISOR", "ROLE_RECORDER",
                         "ROLE_TOOL"};
  const char* phases[] = {"PROC_STARTING", "PROC_READY", "PROC_RUNNING", "PROC_FINISHED", "PROC_FAILED"};
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::ProcessStatus p;
    p.name(text(std::size_t(v * 13 + 1) % 65, v));
    p.role(static_cast<constellation::ProcessRole>(v % 5));
    p.phase(static_cast<constellation::ProcessPhase>((v + 2) % 5));
    p.run_id(text(std::size_t(v * 3) % 65, v + 2));
    p.scenario_digest(text(v % 2 ? 64 : 0, v + 3));
    p.step(123456789ULL * v);
    p.t_s(value(v, 2));
    p.wall_s(value(v, 3));
    for (int k = 0; k < 32; ++k)
      p.state_digest()[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(k * 37 + v);
    for (int k = 0; k < 3; ++k) p.r_eci_m()[k] = value(v, 4 + k);
    for (int k = 0; k < 3; ++k) p.v_eci_m_s()[k] = value(v, 7 + k);
    for (int k = 0; k < 4; ++k) p.q_body_to_eci()[k] = value(v, 10 + k);
    for (int k = 0; k < 3; ++k) p.omega_body_rad_s()[k] = value(v, 14 + k);
    p.rhs_evaluations(~0ULL - static_cast<unsigned>(v));
    p.writer_count(static_cast<std::uint32_t>(v * 3));
    p.detail(text(std::size_t(v * 51) % 257, v + 4));
    Expected e;
    e.s("name", p.name().to_string(), true)
        .e("role", roles[p.role()], p.role())
        .e("phase", phases[p.phase()], p.phase())
        .s("run_id", p.run_id().to_string())
        .s("scenario_digest", p.scenario_digest().to_string())
        .u("step", IdlKind::kUInt64, p.step())
        .d("t_s", p.t_s())
        .d("wall_s", p.wall_s());
    for (int k = 0; k < 32; ++k)
      e.u("state_digest[" + std::to_string(k) + "]", IdlKind::kOctet,
          p.state_digest()[static_cast<std::size_t>(k)]);
    e.dv("r_eci_m", p.r_eci_m())
        .dv("v_eci_m_s", p.v_eci_m_s())
        .dv("q_body_to_eci", p.q_body_to_eci())
        .dv("omega_body_rad_s", p.omega_body_rad_s())
        .u("rhs_evaluations", IdlKind::kUInt64, p.rhs_evaluations())
        .u("writer_count", IdlKind::kUInt32, p.writer_count())
        .s("detail", p.detail().to_string());
    check<constellation::ProcessStatusPubSubType>("ProcessStatus.idl", "constellation::ProcessStatus", p, e);
  }
}

// Variant v of an ADCS telemetry sample (sequence lengths 0..8, text lengths 0..32), and its expected fields
// under a prefix ("" for the message itself, "samples[j]." inside a window).
constellation::AdcsTelemetry adcs_telemetry(int v, int j) {
  const std::size_t counts[][3] = {{0, 0, 0}, {1, 0, 8}, {3, 3, 3}, {4, 2, 0}, {8, 8, 8}, {2, 5, 1}};
  const std::size_t n = counts[(v + j) % 6][0], m = counts[(v + j) % 6][1], f = counts[(v + j) % 6][2];
  const int u = v + 7 * j;  // the values of element j differ from those of its neighbours
  constellation::AdcsTelemetry a;
  a.sat_id(text(std::size_t(v * 5 + 2) % 33, v));
  a.step(42ULL + static_cast<unsigned long long>(v + j));
  a.t_s(value(u, 0));
  for (int k = 0; k < 3; ++k) a.attitude_error_rad()[k] = value(u, 1 + k);
  for (int k = 0; k < 3; ++k) a.rate_error_rad_s()[k] = value(u, 4 + k);
  for (std::size_t k = 0; k < m; ++k) a.wheel_speed_rad_s().push_back(value(u, 40 + int(k)));
  for (std::size_t k = 0; k < n; ++k) a.wheel_momentum_Nms().push_back(value(u, 7 + int(k)));
  for (std::size_t k = 0; k < f; ++k) a.wheel_command_Nm().push_back(value(u, 50 + int(k)));
  for (std::size_t k = 0; k < m; ++k) a.wheel_torque_Nm().push_back(value(u, 15 + int(k)));
  for (std::size_t k = 0; k < f; ++k) a.friction_estimate_Nm().push_back(value(u, 23 + int(k)));
  for (int k = 0; k < 3; ++k) a.cluster_momentum_body_Nms()[k] = value(u, 60 + k);
  for (int k = 0; k < 3; ++k) a.required_torque_body_Nm()[k] = value(u, 63 + k);
  for (int k = 0; k < 3; ++k) a.dipole_Am2()[k] = value(u, 31 + k);
  a.mode(text(std::size_t(u * 7) % 33, u + 5));
  a.guidance_phase(text(std::size_t(u * 3) % 33, u + 9));
  for (std::size_t k = 0; k < n; ++k) a.active_wheels().push_back(static_cast<std::uint16_t>(k + 1));
  for (std::size_t k = 0; k < f; ++k) a.detected_wheels().push_back(static_cast<std::uint16_t>(8 - k));
  a.unloading((u % 2) == 1);
  return a;
}

void expect_telemetry(Expected& e, const std::string& p, const constellation::AdcsTelemetry& a) {
  e.s(p + "sat_id", a.sat_id().to_string(), p.empty())
      .u(p + "step", IdlKind::kUInt64, a.step())
      .d(p + "t_s", a.t_s())
      .dv(p + "attitude_error_rad", a.attitude_error_rad())
      .dv(p + "rate_error_rad_s", a.rate_error_rad_s())
      .dv(p + "wheel_speed_rad_s", a.wheel_speed_rad_s())
      .dv(p + "wheel_momentum_Nms", a.wheel_momentum_Nms())
      .dv(p + "wheel_command_Nm", a.wheel_command_Nm())
      .dv(p + "wheel_torque_Nm", a.wheel_torque_Nm())
      .dv(p + "friction_estimate_Nm", a.friction_estimate_Nm())
      .dv(p + "cluster_momentum_body_Nms", a.cluster_momentum_body_Nms())
      .dv(p + "required_torque_body_Nm", a.required_torque_body_Nm())
      .dv(p + "dipole_Am2", a.dipole_Am2())
      .s(p + "mode", a.mode().to_string())
      .s(p + "guidance_phase", a.guidance_phase().to_string());
  for (std::size_t k = 0; k < a.active_wheels().size(); ++k)
    e.u(p + "active_wheels[" + std::to_string(k) + "]", IdlKind::kUInt16, a.active_wheels()[k]);
  for (std::size_t k = 0; k < a.detected_wheels().size(); ++k)
    e.u(p + "detected_wheels[" + std::to_string(k) + "]", IdlKind::kUInt16, a.detected_wheels()[k]);
  e.u(p + "unloading", IdlKind::kBool, a.unloading() ? 1 : 0);
}

TEST(CdrDecoder, AdcsTelemetryWithDoubleSequences) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::AdcsTelemetry a = adcs_telemetry(v, 0);
    Expected e;
    expect_telemetry(e, "", a);
    check<constellation::AdcsTelemetryPubSubType>("AdcsTelemetry.idl", "constellation::AdcsTelemetry", a, e);
  }
}

TEST(CdrDecoder, AdcsTelemetryWindowWithSequenceOfTelemetry) {
  const int counts[] = {0, 1, 2, 3, 10, 50};
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::AdcsTelemetryWindow w;
    w.sat_id(text(std::size_t(v * 5 + 2) % 33, v));
    w.step(42ULL + static_cast<unsigned long long>(v));
    for (int j = 0; j < counts[v % 6]; ++j) w.samples().push_back(adcs_telemetry(v, j));
    Expected e;
    e.s("sat_id", w.sat_id().to_string(), true).u("step", IdlKind::kUInt64, w.step());
    for (std::size_t j = 0; j < w.samples().size(); ++j)
      expect_telemetry(e, "samples[" + std::to_string(j) + "].", w.samples()[j]);
    check<constellation::AdcsTelemetryWindowPubSubType>("AdcsTelemetry.idl",
                                                        "constellation::AdcsTelemetryWindow", w, e);
  }
}

TEST(CdrDecoder, RelativeStateWithTwoKeys) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::RelativeState r;
    r.chief_id(text(std::size_t(v * 3 + 1) % 33, v));
    r.deputy_id(text(std::size_t(v * 5 + 2) % 33, v + 1));
    r.step(77ULL * v);
    r.t_s(value(v, 0));
    for (int k = 0; k < 3; ++k) r.r_lvlh_m()[k] = value(v, 1 + k);
    for (int k = 0; k < 3; ++k) r.v_lvlh_m_s()[k] = value(v, 4 + k);
    for (int k = 0; k < 3; ++k) r.aero_accel_lvlh_m_s2()[k] = value(v, 7 + k);
    Expected e;
    e.s("chief_id", r.chief_id().to_string(), true)
        .s("deputy_id", r.deputy_id().to_string(), true)
        .u("step", IdlKind::kUInt64, r.step())
        .d("t_s", r.t_s())
        .dv("r_lvlh_m", r.r_lvlh_m())
        .dv("v_lvlh_m_s", r.v_lvlh_m_s())
        .dv("aero_accel_lvlh_m_s2", r.aero_accel_lvlh_m_s2());
    check<constellation::RelativeStatePubSubType>("RelativeState.idl", "constellation::RelativeState", r, e);
  }
}

TEST(CdrDecoder, FormationTelemetry) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::FormationTelemetry f;
    f.chief_id(text(std::size_t(v * 3 + 1) % 33, v));
    f.deputy_id(text(std::size_t(v * 7 + 2) % 33, v + 2));
    f.step(13ULL * v);
    f.t_s(value(v, 0));
    for (int k = 0; k < 3; ++k) {
      f.r_measured_lvlh_m()[k] = value(v, 1 + k);
      f.v_measured_lvlh_m_s()[k] = value(v, 4 + k);
      f.r_desired_lvlh_m()[k] = value(v, 7 + k);
      f.v_desired_lvlh_m_s()[k] = value(v, 10 + k);
      f.u_commanded_m_s2()[k] = value(v, 13 + k);
      f.u_allocated_m_s2()[k] = value(v, 16 + k);
      f.delta_f_true_m_s2()[k] = value(v, 19 + k);
    }
    for (int k = 0; k < 6; ++k) f.deviation()[k] = value(v, 22 + k);
    f.theta_deputy_rad(value(v, 28));
    f.phi_deputy_rad(value(v, 29));
    f.theta_chief_rad(value(v, 30));
    f.phi_chief_rad(value(v, 31));
    f.saturated(v % 2 == 0);
    Expected e;
    e.s("chief_id", f.chief_id().to_string(), true)
        .s("deputy_id", f.deputy_id().to_string(), true)
        .u("step", IdlKind::kUInt64, f.step())
        .d("t_s", f.t_s())
        .dv("r_measured_lvlh_m", f.r_measured_lvlh_m())
        .dv("v_measured_lvlh_m_s", f.v_measured_lvlh_m_s())
        .dv("r_desired_lvlh_m", f.r_desired_lvlh_m())
        .dv("v_desired_lvlh_m_s", f.v_desired_lvlh_m_s())
        .dv("deviation", f.deviation())
        .dv("u_commanded_m_s2", f.u_commanded_m_s2())
        .dv("u_allocated_m_s2", f.u_allocated_m_s2())
        .dv("delta_f_true_m_s2", f.delta_f_true_m_s2())
        .d("theta_deputy_rad", f.theta_deputy_rad())
        .d("phi_deputy_rad", f.phi_deputy_rad())
        .d("theta_chief_rad", f.theta_chief_rad())
        .d("phi_chief_rad", f.phi_chief_rad())
        .u("saturated", IdlKind::kBool, f.saturated() ? 1 : 0);
    check<constellation::FormationTelemetryPubSubType>("FormationTelemetry.idl",
                                                       "constellation::FormationTelemetry", f, e);
  }
}

TEST(CdrDecoder, Event) {
  const char* severities[] = {"SEVERITY_INFO", "SEVERITY_WARNING", "SEVERITY_ERROR"};
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::Event ev;
    ev.source(text(std::size_t(v * 9 + 3) % 65, v));
    ev.step(5ULL * v);
    ev.t_s(value(v, 0));
    ev.severity(static_cast<constellation::Severity>(v % 3));
    ev.code(text(std::size_t(v * 4 + 1) % 65, v + 1));
    ev.message(text(std::size_t(v * 97) % 513, v + 2));
    Expected e;
    e.s("source", ev.source().to_string())
        .u("step", IdlKind::kUInt64, ev.step())
        .d("t_s", ev.t_s())
        .e("severity", severities[ev.severity()], ev.severity())
        .s("code", ev.code().to_string())
        .s("message", ev.message().to_string());
    check<constellation::EventPubSubType>("Event.idl", "constellation::Event", ev, e);
  }
}

TEST(CdrDecoder, EnvironmentModel) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::EnvironmentModel m;
    m.run_id(text(std::size_t(v * 11 + 1) % 65, v));
    m.epoch_jd_utc(2460000.5 + v);
    m.mu_m3_s2(3.986004418e14);
    m.j2(1.08262668e-3 * v);
    m.r_e_m(6378137.0);
    m.j2_enabled(v % 2 == 0);
    m.earth_rotation_rad_s(7.2921150e-5);
    m.earth_angle_at_epoch_rad(value(v, 1));
    m.atmosphere_corotates(v % 3 == 0);
    m.atmosphere_model(text(std::size_t(v * 2 + 1) % 33, v + 1));
    m.constant_density_kg_m3(value(v, 2));
    m.magnetic_model(text(std::size_t(v * 6) % 33, v + 2));
    m.dipole_g10_nT(-29404.8);
    m.dipole_g11_nT(-1450.9 * v);
    m.dipole_h11_nT(4652.5);
    m.f107_sfu(150.0 + v);
    m.f107_avg_sfu(value(v, 3));
    m.kp(value(v, 4));
    m.igrf_degree(static_cast<std::uint16_t>(v + 1));
    m.shadow_model(text(std::size_t(v * 3) % 33, v + 3));
    m.space_weather_table(text(std::size_t(v * 41) % 257, v + 4));
    m.description(text(std::size_t(v * 83 + 5) % 513, v + 5));
    Expected e;
    e.s("run_id", m.run_id().to_string())
        .d("epoch_jd_utc", m.epoch_jd_utc())
        .d("mu_m3_s2", m.mu_m3_s2())
        .d("j2", m.j2())
        .d("r_e_m", m.r_e_m())
        .u("j2_enabled", IdlKind::kBool, m.j2_enabled())
        .d("earth_rotation_rad_s", m.earth_rotation_rad_s())
        .d("earth_angle_at_epoch_rad", m.earth_angle_at_epoch_rad())
        .u("atmosphere_corotates", IdlKind::kBool, m.atmosphere_corotates())
        .s("atmosphere_model", m.atmosphere_model().to_string())
        .d("constant_density_kg_m3", m.constant_density_kg_m3())
        .s("magnetic_model", m.magnetic_model().to_string())
        .d("dipole_g10_nT", m.dipole_g10_nT())
        .d("dipole_g11_nT", m.dipole_g11_nT())
        .d("dipole_h11_nT", m.dipole_h11_nT())
        .d("f107_sfu", m.f107_sfu())
        .d("f107_avg_sfu", m.f107_avg_sfu())
        .d("kp", m.kp())
        .u("igrf_degree", IdlKind::kUInt16, m.igrf_degree())
        .s("shadow_model", m.shadow_model().to_string())
        .s("space_weather_table", m.space_weather_table().to_string())
        .s("description", m.description().to_string());
    check<constellation::EnvironmentModelPubSubType>("EnvironmentModel.idl",
                                                     "constellation::EnvironmentModel", m, e);
  }
}

constellation::EnvironmentSample environment_sample(int v, int j) {
  constellation::EnvironmentSample s;
  s.sat_id(text(std::size_t(v * 7 + 1) % 33, v));
  s.step(999ULL * v + static_cast<unsigned>(j));
  s.t_s(value(v, 0 + j));
  s.density_kg_m3(value(v, 1 + j));
  s.density_scale_height_m(value(v, 2 + j));
  s.altitude_m(value(v, 3 + j));
  for (int k = 0; k < 3; ++k) s.b_eci_T()[k] = value(v, 4 + k + j);
  for (int k = 0; k < 3; ++k) s.sun_dir_eci()[k] = value(v, 7 + k + j);
  s.in_eclipse((v + j) % 2 == 1);
  s.illumination(value(v, 10 + j));
  for (int k = 0; k < 3; ++k) s.wind_eci_m_s()[k] = value(v, 11 + k + j);
  s.f107_sfu(value(v, 14 + j));
  s.f81_sfu(value(v, 15 + j));
  s.kp(value(v, 16 + j));
  return s;
}

// prefix: "" for a sample on its own, "samples[3]." inside a window (only the top-level key is a key).
void expect_sample(Expected& e, const std::string& prefix, const constellation::EnvironmentSample& s) {
  e.s(prefix + "sat_id", s.sat_id().to_string(), prefix.empty())
      .u(prefix + "step", IdlKind::kUInt64, s.step())
      .d(prefix + "t_s", s.t_s())
      .d(prefix + "density_kg_m3", s.density_kg_m3())
      .d(prefix + "density_scale_height_m", s.density_scale_height_m())
      .d(prefix + "altitude_m", s.altitude_m())
      .dv(prefix + "b_eci_T", s.b_eci_T())
      .dv(prefix + "sun_dir_eci", s.sun_dir_eci())
      .u(prefix + "in_eclipse", IdlKind::kBool, s.in_eclipse())
      .d(prefix + "illumination", s.illumination())
      .dv(prefix + "wind_eci_m_s", s.wind_eci_m_s())
      .d(prefix + "f107_sfu", s.f107_sfu())
      .d(prefix + "f81_sfu", s.f81_sfu())
      .d(prefix + "kp", s.kp());
}

TEST(CdrDecoder, EnvironmentSample) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::EnvironmentSample s = environment_sample(v, 0);
    Expected e;
    expect_sample(e, "", s);
    check<constellation::EnvironmentSamplePubSubType>("EnvironmentSample.idl",
                                                      "constellation::EnvironmentSample", s, e);
  }
}

TEST(CdrDecoder, EnvironmentSampleWindowWithSequenceOfSamples) {
  const int counts[] = {0, 1, 2, 3, 10, 100};
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::EnvironmentSampleWindow w;
    w.sat_id(text(std::size_t(v * 7 + 1) % 33, v));
    w.step(999ULL * v);
    for (int j = 0; j < counts[v % 6]; ++j) w.samples().push_back(environment_sample(v, j));
    Expected e;
    e.s("sat_id", w.sat_id().to_string(), true).u("step", IdlKind::kUInt64, w.step());
    for (std::size_t j = 0; j < w.samples().size(); ++j)
      expect_sample(e, "samples[" + std::to_string(j) + "].", w.samples()[j]);
    check<constellation::EnvironmentSampleWindowPubSubType>("EnvironmentSample.idl",
                                                            "constellation::EnvironmentSampleWindow", w, e);
  }
}

TEST(CdrDecoder, AttitudeCommand) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::AttitudeCommand c;
    c.target_sat_id(text(std::size_t(v * 3 + 2) % 33, v));
    c.source_sat_id(text(std::size_t(v * 5 + 3) % 33, v + 1));
    c.step(31ULL * v);
    c.t_s(value(v, 0));
    for (int k = 0; k < 3; ++k) c.plate_normal_lvlh()[k] = value(v, 1 + k);
    for (int k = 0; k < 4; ++k) c.q_body_to_lvlh()[k] = value(v, 4 + k);
    c.theta_rad(value(v, 8));
    c.phi_rad(value(v, 9));
    Expected e;
    e.s("target_sat_id", c.target_sat_id().to_string(), true)
        .s("source_sat_id", c.source_sat_id().to_string())
        .u("step", IdlKind::kUInt64, c.step())
        .d("t_s", c.t_s())
        .dv("plate_normal_lvlh", c.plate_normal_lvlh())
        .dv("q_body_to_lvlh", c.q_body_to_lvlh())
        .d("theta_rad", c.theta_rad())
        .d("phi_rad", c.phi_rad());
    check<constellation::AttitudeCommandPubSubType>("AttitudeCommand.idl", "constellation::AttitudeCommand",
                                                    c, e);
  }
}

TEST(CdrDecoder, FailureRequestAndDecision) {
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    constellation::FailureRequest q;
    q.run_id(text(std::size_t(v * 9) % 65, v));
    q.requester(text(std::size_t(v * 7 + 1) % 65, v + 1));
    q.request_id(static_cast<std::uint32_t>(v + 1));
    q.sat_id(text(std::size_t(v * 5 + 2) % 33, v + 2));
    q.wheel(static_cast<std::uint16_t>(v + 1));
    q.mode(text(std::size_t(v * 3 + 1) % 33, v + 3));
    q.magnitude(value(v, 1));
    q.now(v % 2 == 0);
    q.at_t_s(value(v, 2));
    Expected e;
    e.s("run_id", q.run_id().to_string())
        .s("requester", q.requester().to_string())
        .u("request_id", IdlKind::kUInt32, q.request_id())
        .s("sat_id", q.sat_id().to_string())
        .u("wheel", IdlKind::kUInt16, q.wheel())
        .s("mode", q.mode().to_string())
        .d("magnitude", q.magnitude())
        .u("now", IdlKind::kBool, q.now())
        .d("at_t_s", q.at_t_s());
    check<constellation::FailureRequestPubSubType>("FailureRequest.idl", "constellation::FailureRequest", q,
                                                   e);

    constellation::FailureDecision d;
    d.requester(text(std::size_t(v * 11 + 1) % 65, v));
    d.request_id(static_cast<std::uint32_t>(v * 1000));
    d.accepted(v % 2 == 1);
    d.effective_step(1ULL << (v * 10));
    d.reason(text(std::size_t(v * 41) % 257, v + 1));
    Expected f;
    f.s("requester", d.requester().to_string())
        .u("request_id", IdlKind::kUInt32, d.request_id())
        .u("accepted", IdlKind::kBool, d.accepted())
        .u("effective_step", IdlKind::kUInt64, d.effective_step())
        .s("reason", d.reason().to_string());
    check<constellation::FailureDecisionPubSubType>("FailureRequest.idl", "constellation::FailureDecision", d,
                                                    f);
  }
}

// Runs after the per-type tests (gtest keeps the order of a file): a new IDL struct needs a decode test.
// The types the tests above decode (ctest runs every test in its own process, so the list is explicit; a
// new IDL struct fails here until it gets its decode test and its name is added).
const std::set<std::string> kTypesWithDecodeTests = {
    "constellation::SatelliteState",          "constellation::RunControl",
    "constellation::FailureCommand",          "constellation::ProcessStatus",
    "constellation::AdcsTelemetry",           "constellation::AdcsTelemetryWindow",
    "constellation::RelativeState",           "constellation::Event",
    "constellation::EnvironmentModel",        "constellation::EnvironmentSample",
    "constellation::EnvironmentSampleWindow", "constellation::AttitudeCommand",
    "constellation::FailureRequest",          "constellation::FailureDecision",
    "constellation::FormationTelemetry"};

TEST(CdrDecoder, EveryIdlStructHasADecodeTest) {
  for (const auto& name : tested_structs()) EXPECT_TRUE(kTypesWithDecodeTests.count(name)) << name;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(CS_SOURCE_DIR) / "idl")) {
    if (entry.path().extension() != ".idl") continue;
    for (const auto& name : IdlSchema::parse(read_text(entry.path())).struct_names())
      EXPECT_TRUE(kTypesWithDecodeTests.count(name))
          << name << " (" << entry.path().filename() << ") has no decode test";
  }
}

// --- hand-written CDR for constructs our IDL files do not use ---

class Writer {
 public:
  explicit Writer(bool big_endian) : big_(big_endian) {
    out_ = {0x00, static_cast<std::uint8_t>(big_endian ? 0x00 : 0x01), 0x00, 0x00};
  }
  template <typename T>
  Writer& put(T v) {
    align(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_) std::reverse(b, b + sizeof(T));
    out_.insert(out_.end(), b, b + sizeof(T));
    return *this;
  }
  Writer& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
    return *this;
  }
  Writer& raw(std::initializer_list<std::uint8_t> b) {
    out_.insert(out_.end(), b);
    return *this;
  }
  const Bytes& bytes() const { return out_; }

 private:
  void align(std::size_t n) {
    while ((out_.size() - 4) % n) out_.push_back(0xEE);
  }
  bool big_;
  Bytes out_;
};

const char* kSyntheticIdl = R"(
module t {
  enum Color { RED, @value(7) GREEN };
  struct Inner { @key long id; double x; string name; };
  struct Holder {
    @key Inner inner;                       // nested struct as key: only its @key members count
    short m[2][3];
    sequence<sequence<Color>, 3> colors;
    Inner pair[2];
    int8 a; uint8 b; char c; float f; int64 big; boolean flag;
  };
};)";

TEST(CdrDecoder, NestedStructsMultiDimArraysNestedSequencesBothEndians) {
  const IdlSchema schema = IdlSchema::parse(kSyntheticIdl);
  const CdrDecoder decoder(*schema.find_struct("t::Holder"));
  EXPECT_EQ(decoder.sequence_paths(), (std::vector<std::string>{"colors[]", "colors[][]"}));
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "BE" : "LE");
    Writer w(big);
    w.put<std::int32_t>(-5).put<double>(2.5).str("abc");
    for (int k = 0; k < 6; ++k) w.put<std::int16_t>(static_cast<std::int16_t>(k * 1000 - 2500));
    w.put<std::uint32_t>(2)
        .put<std::uint32_t>(0)
        .put<std::uint32_t>(2)
        .put<std::uint32_t>(7)
        .put<std::uint32_t>(9);
    w.put<std::int32_t>(1).put<double>(-1.0).str("").put<std::int32_t>(2).put<double>(1e-300).str("xy");
    w.put<std::int8_t>(-128).put<std::uint8_t>(255).put<char>('Q').put<float>(0.1f).put<std::int64_t>(
        INT64_MIN);
    w.put<std::uint8_t>(1);
    const DecodedMessage m = decoder.decode(w.bytes().data(), w.bytes().size());
    Expected e;
    // Only inner.id is key: Inner has a @key of its own.
    e.i("inner.id", IdlKind::kInt32, -5, true).d("inner.x", 2.5).s("inner.name", "abc");
    for (int k = 0; k < 6; ++k)
      e.i("m[" + std::to_string(k / 3) + "][" + std::to_string(k % 3) + "]", IdlKind::kInt16,
          k * 1000 - 2500);
    e.e("colors[1][0]", "GREEN", 7).e("colors[1][1]", "9", 9);
    e.i("pair[0].id", IdlKind::kInt32, 1).d("pair[0].x", -1.0).s("pair[0].name", "");
    e.i("pair[1].id", IdlKind::kInt32, 2).d("pair[1].x", 1e-300).s("pair[1].name", "xy");
    e.i("a", IdlKind::kInt8, -128).u("b", IdlKind::kUInt8, 255).u("c", IdlKind::kChar, 'Q');
    e.d("f", 0.1f, IdlKind::kFloat).i("big", IdlKind::kInt64, INT64_MIN).u("flag", IdlKind::kBool, 1);
    expect_same(m, e);
    ASSERT_EQ(m.sequences.size(), 3u);
    EXPECT_EQ(m.sequences[0].sequence_id, 0u);
    EXPECT_EQ(m.sequences[0].length, 2u);
    EXPECT_EQ(m.sequences[1].sequence_id, 1u);
    EXPECT_EQ(m.sequences[1].length, 0u);
    EXPECT_EQ(m.sequences[2].length, 2u);
  }
}

TEST(CdrDecoder, EmptyStringWithLengthZeroIsAccepted) {
  const IdlSchema schema = IdlSchema::parse("struct S { string a; long b; };");
  const CdrDecoder decoder(*schema.find_struct("S"));
  Writer w(false);
  w.put<std::uint32_t>(0).put<std::int32_t>(12);
  const DecodedMessage m = decoder.decode(w.bytes().data(), w.bytes().size());
  EXPECT_EQ(m.find("a")->s, "");
  EXPECT_EQ(m.find("b")->i, 12);
  EXPECT_EQ(m.find("c"), nullptr);
}

TEST(CdrDecoder, DecodeCdrCacheFollowsTheSchema) {
  // Schemas parsed and dropped in turn (their structs likely reuse one address): each decode uses its own.
  Writer wl(false), wd(false);
  wl.put<std::int32_t>(-7);
  wd.put<double>(2.5);
  for (int k = 0; k < 40; ++k) {
    const bool as_double = k % 2 == 1;
    const IdlSchema s = IdlSchema::parse(as_double ? "struct S { double a; };" : "struct S { long a; };");
    const Bytes& b = as_double ? wd.bytes() : wl.bytes();
    const DecodedMessage m = decode_cdr(*s.find_struct("S"), b.data(), b.size());
    ASSERT_EQ(m.fields.size(), 1u);
    EXPECT_EQ(m.fields[0].kind, as_double ? IdlKind::kDouble : IdlKind::kInt32);
    EXPECT_EQ(m.fields[0].as_number(), as_double ? 2.5 : -7.0);
    const IdlStruct copy = *s.find_struct("S");  // not owned by a schema: compiled at the call
    EXPECT_EQ(decode_cdr(copy, b.data(), b.size()).fields[0].as_number(), as_double ? 2.5 : -7.0);
  }
}

std::string decode_error(const CdrDecoder& decoder, const Bytes& b) {
  try {
    decoder.decode(b.data(), b.size());
  } catch (const CdrDecodeError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CdrDecoder, Errors) {
  const IdlSchema schema =
      IdlSchema::parse("module m { struct S { string<4> s; sequence<long, 2> q; boolean b; }; };");
  const CdrDecoder decoder(*schema.find_struct("m::S"));
  auto good = [] {
    Writer w(false);
    w.str("abcd").put<std::uint32_t>(2).put<std::int32_t>(1).put<std::int32_t>(2).put<std::uint8_t>(1);
    return w.bytes();
  };
  EXPECT_EQ(decode_error(decoder, good()), "(no error)");
  EXPECT_EQ(decode_error(decoder, Bytes{0x00}), "m::S: payload of 1 byte(s) has no header");
  Bytes pl = good();
  pl[1] = 0x03;  // PL_CDR_LE
  EXPECT_EQ(decode_error(decoder, pl),
            "m::S: unsupported encapsulation 0x0003 (CDR_BE 0x0000 or CDR_LE 0x0001)");
  Bytes xcdr2 = good();
  xcdr2[1] = 0x07;
  EXPECT_THROW(decoder.decode(xcdr2.data(), xcdr2.size()), CdrDecodeError);
  Bytes no_nul = good();
  no_nul[12] = 'e';
  EXPECT_EQ(decode_error(decoder, no_nul), "m::S: string 's' is not NUL-terminated");
  {
    Writer w(false);
    w.str("abcde");
    EXPECT_EQ(decode_error(decoder, w.bytes()), "m::S: string 's' of 5 characters exceeds its bound 4");
  }
  {
    Writer w(false);
    w.str("a").put<std::uint32_t>(3).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int32_t>(3);
    EXPECT_EQ(decode_error(decoder, w.bytes()), "m::S: sequence 'q' of 3 elements exceeds its bound 2");
  }
  {
    Writer w(false);
    w.str("a").put<std::uint32_t>(2).put<std::int32_t>(1).put<std::int32_t>(2).put<std::uint8_t>(2);
    EXPECT_EQ(decode_error(decoder, w.bytes()), "m::S: boolean 'b' holds 2");
  }
  Bytes shortened = good();
  shortened.pop_back();
  EXPECT_EQ(decode_error(decoder, shortened),
            "m::S: payload too short: 'b' needs 1 byte(s) at offset 28 of 28");
  // A huge count is refused before looping.
  const IdlSchema unb = IdlSchema::parse("struct U { sequence<double> q; };");
  Writer w(true);
  w.put<std::uint32_t>(0xFFFFFFFFu).put<double>(1.0);
  EXPECT_THROW(CdrDecoder(*unb.find_struct("U")).decode(w.bytes().data(), w.bytes().size()), CdrDecodeError);
  // Trailing bytes (RTPS pads payloads to 4) are fine.
  Bytes padded = good();
  padded.insert(padded.end(), {0, 0, 0});
  EXPECT_EQ(decode_error(decoder, padded), "(no error)");
}

TEST(CdrDecoder, ToTextAndAsNumber) {
  FieldValue f;
  f.kind = IdlKind::kDouble;
  f.d = 0.1;
  EXPECT_EQ(f.to_text(), "0.10000000000000001");
  EXPECT_EQ(std::strtod(f.to_text().c_str(), nullptr), 0.1);
  f.d = -6778137.5;
  EXPECT_EQ(f.to_text(), "-6778137.5");
  EXPECT_EQ(f.as_number(), -6778137.5);
  f.kind = IdlKind::kFloat;
  f.d = 0.1f;
  EXPECT_EQ(f.to_text(), "0.100000001");
  EXPECT_EQ(std::strtof(f.to_text().c_str(), nullptr), 0.1f);
  f = FieldValue();
  f.kind = IdlKind::kUInt64;
  f.u = 18446744073709551615ULL;
  EXPECT_EQ(f.to_text(), "18446744073709551615");
  f.kind = IdlKind::kInt64;
  f.i = -9223372036854775807LL - 1;
  EXPECT_EQ(f.to_text(), "-9223372036854775808");
  EXPECT_EQ(f.as_number(), -9223372036854775808.0);
  f.kind = IdlKind::kBool;
  f.u = 1;
  EXPECT_EQ(f.to_text(), "true");
  EXPECT_EQ(f.as_number(), 1.0);
  f.kind = IdlKind::kChar;
  f.u = 'x';
  EXPECT_EQ(f.to_text(), "x");
  f.u = 0;
  EXPECT_EQ(f.to_text(), "\\x00");
  f.kind = IdlKind::kOctet;
  f.u = 200;
  EXPECT_EQ(f.to_text(), "200");
  f.kind = IdlKind::kEnum;
  f.s = "PHASE_ABORTED";
  f.enum_value = 2;
  EXPECT_EQ(f.to_text(), "PHASE_ABORTED");
  EXPECT_EQ(f.as_number(), 2.0);
  f.kind = IdlKind::kString;
  f.s = "sat, \"1\"";
  EXPECT_EQ(f.to_text(), "sat, \"1\"");
  EXPECT_TRUE(std::isnan(f.as_number()));
}

TEST(CdrDecoder, CsvLayoutWidensSequencesToTheLongest) {
  const IdlSchema schema = schema_of("RunControl.idl");
  const CdrDecoder decoder(*schema.find_struct("constellation::RunControl"));
  EXPECT_EQ(decoder.sequence_paths(), std::vector<std::string>{"failures[]"});
  std::vector<DecodedMessage> messages;
  for (int count : {0, 2, 1}) {
    constellation::RunControl r;
    r.run_id("run");
    for (int k = 0; k < count; ++k) r.failures().push_back(failure(1, k));
    const Bytes b = serialize_pubsub<constellation::RunControlPubSubType>(r);
    messages.push_back(decoder.decode(b.data(), b.size()));
  }
  CsvLayout layout(decoder);
  layout.observe(messages[0]);
  EXPECT_EQ(layout.paths(),
            (std::vector<std::string>{"run_id", "grant_number", "phase", "first_step", "granted_through_step",
                                      "total_steps", "step_s", "reason"}));
  EXPECT_THROW(layout.row(messages[1]), std::logic_error);
  for (const auto& m : messages) layout.observe(m);
  const std::vector<std::string> header = layout.header();
  ASSERT_EQ(header.size(), 8u + 2 * 6);
  EXPECT_EQ(header[6], "step_s (s)");
  EXPECT_EQ(header[7], "failures[0].sat_id");
  EXPECT_EQ(header[10], "failures[0].magnitude");
  EXPECT_EQ(header[13], "failures[1].sat_id");
  EXPECT_EQ(header[19], "reason");
  const std::vector<std::string> row = layout.row(messages[2]);
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[0], "run");
  EXPECT_EQ(row[2], "PHASE_RUNNING");
  EXPECT_EQ(row[7], messages[2].find("failures[0].sat_id")->s);
  EXPECT_EQ(row[9], "FAILURE_STUCK");
  EXPECT_EQ(row[13], "");  // past the end of this message's sequence
  EXPECT_EQ(row[18], "");

  const IdlSchema sat = schema_of("SatelliteState.idl");
  const CdrDecoder sd(*sat.find_struct("constellation::SatelliteState"));
  CsvLayout sl(sd);
  EXPECT_EQ(sl.header(),
            (std::vector<std::string>{
                "sat_id", "step", "t_s (s)", "r_eci_m[0] (m)", "r_eci_m[1] (m)", "r_eci_m[2] (m)",
                "v_eci_m_s[0] (m/s)", "v_eci_m_s[1] (m/s)", "v_eci_m_s[2] (m/s)", "q_body_to_eci[0]",
                "q_body_to_eci[1]", "q_body_to_eci[2]", "q_body_to_eci[3]", "omega_body_rad_s[0] (rad/s)",
                "omega_body_rad_s[1] (rad/s)", "omega_body_rad_s[2] (rad/s)", "mass_kg (kg)"}));
}

// The unit of every field of idl/*.idl: a new field with an unknown suffix must be added here consciously.
TEST(IdlFieldUnits, EveryIdlField) {
  const std::map<std::string, std::string> kUnits = {
      {"accepted", ""},
      {"active_wheels", ""},
      {"cluster_momentum_body_Nms", "N*m*s"},
      {"detected_wheels", ""},
      {"guidance_phase", ""},
      {"required_torque_body_Nm", "N*m"},
      {"unloading", ""},
      {"wheel_command_Nm", "N*m"},
      {"wheel_speed_rad_s", "rad/s"},
      {"altitude_m", "m"},
      {"at_t_s", "s"},
      {"atmosphere_corotates", ""},
      {"atmosphere_model", ""},
      {"attitude_error_rad", "rad"},
      {"b_eci_T", "T"},
      {"chief_id", ""},
      {"code", ""},
      {"constant_density_kg_m3", "kg/m^3"},
      {"density_kg_m3", "kg/m^3"},
      {"density_scale_height_m", "m"},
      {"deputy_id", ""},
      {"detail", ""},
      {"dipole_Am2", "A*m^2"},
      {"dipole_g10_nT", "nT"},
      {"dipole_g11_nT", "nT"},
      {"dipole_h11_nT", "nT"},
      {"earth_angle_at_epoch_rad", "rad"},
      {"earth_rotation_rad_s", "rad/s"},
      {"effective_step", ""},
      {"epoch_jd_utc", "d (Julian date, UTC)"},
      {"f107_avg_sfu", "sfu"},
      {"f107_sfu", "sfu"},
      {"failures", ""},
      {"first_step", ""},
      {"friction_estimate_Nm", "N*m"},
      {"grant_number", ""},
      {"granted_through_step", ""},
      {"in_eclipse", ""},
      {"illumination", ""},
      {"igrf_degree", ""},
      {"shadow_model", ""},
      {"space_weather_table", ""},
      {"description", ""},
      {"wind_eci_m_s", "m/s"},
      {"f81_sfu", "sfu"},
      {"j2", ""},
      {"j2_enabled", ""},
      {"kp", ""},
      {"magnetic_model", ""},
      {"magnitude", ""},
      {"mass_kg", "kg"},
      {"message", ""},
      {"mode", ""},
      {"mu_m3_s2", "m^3/s^2"},
      {"name", ""},
      {"now", ""},
      {"omega_body_rad_s", "rad/s"},
      {"aero_accel_lvlh_m_s2", "m/s^2"},
      {"theta_rad", "rad"},
      {"phi_rad", "rad"},
      {"r_measured_lvlh_m", "m"},
      {"v_measured_lvlh_m_s", "m/s"},
      {"r_desired_lvlh_m", "m"},
      {"v_desired_lvlh_m_s", "m/s"},
      {"deviation", ""},  // e = x − x_d: m (0..2) and m/s (3..5), the IDL says so
      {"u_allocated_m_s2", "m/s^2"},
      {"delta_f_true_m_s2", "m/s^2"},
      {"theta_deputy_rad", "rad"},
      {"phi_deputy_rad", "rad"},
      {"theta_chief_rad", "rad"},
      {"phi_chief_rad", "rad"},
      {"saturated", ""},
      {"phase", ""},
      {"plate_normal_lvlh", ""},
      {"q_body_to_eci", ""},
      {"q_body_to_lvlh", ""},
      {"r_e_m", "m"},
      {"r_eci_m", "m"},
      {"r_lvlh_m", "m"},
      {"rate_error_rad_s", "rad/s"},
      {"reason", ""},
      {"request_id", ""},
      {"requester", ""},
      {"rhs_evaluations", ""},
      {"role", ""},
      {"run_id", ""},
      {"sat_id", ""},
      {"samples", ""},
      {"scenario_digest", ""},
      {"severity", ""},
      {"source", ""},
      {"source_sat_id", ""},
      {"state_digest", ""},
      {"step", ""},
      {"step_s", "s"},
      {"sun_dir_eci", ""},
      {"t_s", "s"},
      {"target_sat_id", ""},
      {"total_steps", ""},
      {"u_commanded_m_s2", "m/s^2"},
      {"v_eci_m_s", "m/s"},
      {"v_lvlh_m_s", "m/s"},
      {"wall_s", "s"},
      {"wheel", ""},
      {"wheel_momentum_Nms", "N*m*s"},
      {"wheel_torque_Nm", "N*m"},
      {"writer_count", ""},
  };
  for (const auto& [name, unit] : kUnits) EXPECT_EQ(unit_of_field(name), unit) << name;
  int fields = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(CS_SOURCE_DIR) / "idl")) {
    if (entry.path().extension() != ".idl") continue;
    const IdlSchema schema = IdlSchema::parse(read_text(entry.path()));
    for (const auto& s : schema.struct_names())
      for (const auto& f : schema.find_struct(s)->fields) {
        ++fields;
        EXPECT_TRUE(kUnits.count(f.name))
            << s << "." << f.name << " (" << entry.path().filename()
            << "): add it to this table, unit_of_field gives '" << unit_of_field(f.name) << "'";
      }
  }
  EXPECT_GT(fields, 80);
}

TEST(IdlFieldUnits, SuffixesPathsAndColumnNames) {
  EXPECT_EQ(unit_of_field("x_m"), "m");
  EXPECT_EQ(unit_of_field("x_m_s"), "m/s");
  EXPECT_EQ(unit_of_field("x_m_s2"), "m/s^2");
  EXPECT_EQ(unit_of_field("x_m3_s2"), "m^3/s^2");
  EXPECT_EQ(unit_of_field("x_kg"), "kg");
  EXPECT_EQ(unit_of_field("x_kg_m3"), "kg/m^3");
  EXPECT_EQ(unit_of_field("x_s"), "s");
  EXPECT_EQ(unit_of_field("x_rad"), "rad");
  EXPECT_EQ(unit_of_field("x_rad_s"), "rad/s");
  EXPECT_EQ(unit_of_field("x_T"), "T");
  EXPECT_EQ(unit_of_field("x_nT"), "nT");
  EXPECT_EQ(unit_of_field("x_Nm"), "N*m");
  EXPECT_EQ(unit_of_field("x_Nms"), "N*m*s");
  EXPECT_EQ(unit_of_field("x_Am2"), "A*m^2");
  EXPECT_EQ(unit_of_field("x_sfu"), "sfu");
  EXPECT_EQ(unit_of_field("x_jd_utc"), "d (Julian date, UTC)");
  EXPECT_EQ(unit_of_field("x_t"), "");
  EXPECT_EQ(unit_of_field("steps"), "");
  EXPECT_EQ(unit_of_field("_m"), "");
  EXPECT_EQ(unit_of_field("r_eci_m[2]"), "m");
  EXPECT_EQ(unit_of_field("failures[3].effective_step"), "");
  EXPECT_EQ(unit_of_field("failures[3].at_t_s"), "s");
  EXPECT_EQ(unit_of_field("a.b_m[1][2]"), "m");
  EXPECT_EQ(csv_column_name("r_eci_m[0]", "m"), "r_eci_m[0] (m)");
  EXPECT_EQ(csv_column_name("sat_id", ""), "sat_id");
}

TEST(CdrDecoder, SpeedSatelliteState) {
  const IdlSchema schema = schema_of("SatelliteState.idl");
  const CdrDecoder decoder(*schema.find_struct("constellation::SatelliteState"));
  constellation::SatelliteState s;
  s.sat_id("sat-07");
  s.step(1234);
  for (int k = 0; k < 3; ++k) s.r_eci_m()[k] = value(1, k);
  const Bytes b = serialize_pubsub<constellation::SatelliteStatePubSubType>(s);
  constexpr int kMessages = 1000000;
  DecodedMessage m;
  std::uint64_t checksum = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kMessages; ++k) {
    decoder.decode(b.data(), b.size(), m);
    checksum += m.fields[1].u;
  }
  const double reuse_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kMessages / 4; ++k) checksum += decoder.decode(b.data(), b.size()).fields[1].u;
  const double fresh_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 4;
  EXPECT_EQ(checksum, (kMessages + kMessages / 4) * s.step());
  std::printf("SatelliteState decode: %.2f M msg/s reusing the message, %.2f M msg/s into a fresh one\n",
              kMessages / reuse_s / 1e6, kMessages / fresh_s / 1e6);
  RecordProperty("msgs_per_s_reuse", static_cast<int>(kMessages / reuse_s));
  EXPECT_LT(reuse_s, 5.0);  // "10^6 messages in a few seconds", with a wide margin for debug builds
}

}  // namespace
}  // namespace cs::recording

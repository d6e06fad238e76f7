// Tests of the OMG IDL 4.2 subset parser (common/recording/idl_schema.h): every shipped idl/*.idl, the
// constructs of the subset, and "line:col: message" errors.
#include "recording/idl_schema.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace cs::recording {
namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string idl(const std::string& name) {
  return read_text(std::filesystem::path(CS_SOURCE_DIR) / "idl" / name);
}

const IdlField& field(const IdlStruct& s, const std::string& name) {
  for (const auto& f : s.fields)
    if (f.name == name) return f;
  throw std::runtime_error("no field " + name);
}

std::string error_of(const std::string& text) {
  try {
    IdlSchema::parse(text);
  } catch (const IdlParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(IdlSchema, ParsesEveryShippedIdlFile) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(CS_SOURCE_DIR) / "idl")) {
    if (entry.path().extension() != ".idl") continue;
    SCOPED_TRACE(entry.path().string());
    const IdlSchema s = IdlSchema::parse(read_text(entry.path()));
    EXPECT_FALSE(s.struct_names().empty());
    for (const auto& n : s.struct_names()) {
      ASSERT_NE(s.find_struct(n), nullptr);
      EXPECT_EQ(s.find_struct("::" + n), s.find_struct(n));
      EXPECT_EQ(n.rfind("constellation::", 0), 0u) << n;
    }
    ++files;
  }
  EXPECT_GE(files, 10);
}

TEST(IdlSchema, SatelliteStateLayout) {
  const IdlSchema s = IdlSchema::parse(idl("SatelliteState.idl"));
  EXPECT_EQ(s.struct_names(), std::vector<std::string>{"constellation::SatelliteState"});
  const IdlStruct* st = s.find_struct("constellation::SatelliteState");
  ASSERT_NE(st, nullptr);
  EXPECT_EQ(s.find_struct("SatelliteState"), nullptr);  // qualified names only
  std::vector<std::string> names;
  for (const auto& f : st->fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"sat_id", "step", "t_s", "r_eci_m", "v_eci_m_s", "q_body_to_eci",
                                             "omega_body_rad_s", "mass_kg"}));
  const IdlField& id = field(*st, "sat_id");
  EXPECT_TRUE(id.key);
  EXPECT_EQ(id.type->kind, IdlKind::kString);
  EXPECT_EQ(id.type->bound, 32u);
  EXPECT_EQ(field(*st, "step").type->kind, IdlKind::kUInt64);
  EXPECT_FALSE(field(*st, "step").key);
  EXPECT_EQ(field(*st, "step").comment, "k");
  EXPECT_EQ(field(*st, "r_eci_m").type->kind, IdlKind::kDouble);
  EXPECT_EQ(field(*st, "r_eci_m").array_dims, std::vector<std::uint32_t>{3});
  EXPECT_EQ(field(*st, "r_eci_m").comment, "position, ECI, m");
  EXPECT_EQ(field(*st, "q_body_to_eci").array_dims, std::vector<std::uint32_t>{4});
  EXPECT_EQ(field(*st, "mass_kg").comment, "");
  EXPECT_FALSE(s.digest_excluded());
}

TEST(IdlSchema, RunControlSequenceOfStructsWithEnums) {
  const IdlSchema s = IdlSchema::parse(idl("RunControl.idl"));
  EXPECT_EQ(s.struct_names(),
            (std::vector<std::string>{"constellation::FailureCommand", "constellation::RunControl"}));
  const IdlStruct* rc = s.find_struct("constellation::RunControl");
  ASSERT_NE(rc, nullptr);
  const IdlField& failures = field(*rc, "failures");
  ASSERT_EQ(failures.type->kind, IdlKind::kSequence);
  EXPECT_EQ(failures.type->bound, 64u);
  ASSERT_EQ(failures.type->element->kind, IdlKind::kStruct);
  EXPECT_EQ(failures.type->element->struct_type.get(), s.find_struct("constellation::FailureCommand"));
  const IdlField& mode = field(*failures.type->element->struct_type, "mode");
  ASSERT_EQ(mode.type->kind, IdlKind::kEnum);
  EXPECT_EQ(mode.type->name, "constellation::FailureMode");
  ASSERT_EQ(mode.type->enumerators.size(), 5u);
  EXPECT_EQ(mode.type->enumerators[4].name, "FAILURE_RECOVER");
  EXPECT_EQ(mode.type->enumerators[4].value, 4u);
  EXPECT_EQ(field(*rc, "phase").type->enumerator(2)->name, "PHASE_ABORTED");
  EXPECT_EQ(field(*rc, "phase").type->enumerator(3), nullptr);
  EXPECT_EQ(field(*rc, "reason").type->bound, 256u);
  EXPECT_FALSE(rc->has_key());
  EXPECT_NE(s.find_type("constellation::RunPhase"), nullptr);
}

TEST(IdlSchema, KeysOctetArraysAndBoundedDoubleSequences) {
  const IdlSchema rel = IdlSchema::parse(idl("RelativeState.idl"));
  const IdlStruct* r = rel.find_struct("constellation::RelativeState");
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(field(*r, "chief_id").key);
  EXPECT_TRUE(field(*r, "deputy_id").key);
  EXPECT_FALSE(field(*r, "step").key);

  const IdlSchema ps = IdlSchema::parse(idl("ProcessStatus.idl"));
  const IdlStruct* p = ps.find_struct("constellation::ProcessStatus");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(field(*p, "state_digest").type->kind, IdlKind::kOctet);
  EXPECT_EQ(field(*p, "state_digest").array_dims, std::vector<std::uint32_t>{32});
  EXPECT_EQ(field(*p, "role").type->kind, IdlKind::kEnum);

  const IdlSchema adcs = IdlSchema::parse(idl("AdcsTelemetry.idl"));
  const IdlField& w = field(*adcs.find_struct("constellation::AdcsTelemetry"), "wheel_momentum_Nms");
  ASSERT_EQ(w.type->kind, IdlKind::kSequence);
  EXPECT_EQ(w.type->bound, 8u);
  EXPECT_EQ(w.type->element->kind, IdlKind::kDouble);
  EXPECT_EQ(w.type->name, "sequence<double, 8>");
}

TEST(IdlSchema, DigestExcludeMarker) {
  const IdlSchema ps = IdlSchema::parse(idl("ProcessStatus.idl"));
  EXPECT_TRUE(ps.digest_excluded());
  EXPECT_FALSE(ps.digest_exclude_reason().empty());
  EXPECT_TRUE(IdlSchema::parse(idl("RunControl.idl")).digest_excluded());
  for (const char* f : {"SatelliteState.idl", "Event.idl", "RelativeState.idl", "EnvironmentSample.idl",
                        "AdcsTelemetry.idl", "AttitudeCommand.idl", "EnvironmentModel.idl"})
    EXPECT_FALSE(IdlSchema::parse(idl(f)).digest_excluded()) << f;
  const IdlSchema m = IdlSchema::parse("  // @digest exclude: because\nstruct A { long x; };\n");
  EXPECT_TRUE(m.digest_excluded());
  EXPECT_EQ(m.digest_exclude_reason(), "because");
  // Only a comment line of its own counts.
  EXPECT_FALSE(IdlSchema::parse("struct A { long x; }; // @digest exclude: no\n").digest_excluded());
  EXPECT_FALSE(IdlSchema::parse("// about @digest exclude\nstruct A { long x; };\n").digest_excluded());
  const IdlSchema two = IdlSchema::parse("struct A { long x; long y;  // of y\n long z; };");
  EXPECT_EQ(two.find_struct("A")->fields[0].comment, "");
  EXPECT_EQ(two.find_struct("A")->fields[1].comment, "of y");
  EXPECT_EQ(two.find_struct("A")->fields[2].comment, "");
}

TEST(IdlSchema, EveryPrimitiveType) {
  const IdlSchema s = IdlSchema::parse(R"(
    struct P {
      boolean a; octet b; char c; int8 d; uint8 e; int16 f; uint16 g; int32 h; uint32 i; int64 j; uint64 k;
      short l; unsigned short m; long n; unsigned long o; long long p; unsigned long long q; float r;
      double s; string t; string<7> u;
    };)");
  const IdlStruct* p = s.find_struct("P");
  ASSERT_NE(p, nullptr);
  const IdlKind expected[] = {IdlKind::kBool,   IdlKind::kOctet, IdlKind::kChar,   IdlKind::kInt8,
                              IdlKind::kUInt8,  IdlKind::kInt16, IdlKind::kUInt16, IdlKind::kInt32,
                              IdlKind::kUInt32, IdlKind::kInt64, IdlKind::kUInt64, IdlKind::kInt16,
                              IdlKind::kUInt16, IdlKind::kInt32, IdlKind::kUInt32, IdlKind::kInt64,
                              IdlKind::kUInt64, IdlKind::kFloat, IdlKind::kDouble, IdlKind::kString,
                              IdlKind::kString};
  ASSERT_EQ(p->fields.size(), std::size(expected));
  for (std::size_t k = 0; k < p->fields.size(); ++k) EXPECT_EQ(p->fields[k].type->kind, expected[k]) << k;
  EXPECT_EQ(p->fields[19].type->bound, 0u);
  EXPECT_EQ(p->fields[20].type->bound, 7u);
}

TEST(IdlSchema, ModulesTypedefsArraysCommentsAnnotations) {
  const IdlSchema s = IdlSchema::parse(R"(#include "other.idl"
#pragma once
/* a block
   comment */
@annotation_without_args
module outer {
  module inner {
    enum Color { RED, @value(5) GREEN, BLUE, };
    typedef double Vec3[3];
    typedef sequence<long, 4> Longs;
    typedef string<16> Name;
    @final @nested struct Point { double x; double y; };
  };
  @extensibility(FINAL)
  struct Shape {
    @key @id(3) inner::Name name;              // the shape's name
    inner::Point corners[2][3];          /* block trailing */
    ::outer::inner::Point center;
    inner::Vec3 axes[2];
    inner::Longs ids;
    sequence<sequence<inner::Color>, 2> colors;
    @key(FALSE) long a, b[2];            // two at once
    @range(min=0.5, max=1e-3) float f;
  };
  struct Derived : Shape { boolean extra; };
};
module outer { struct Reopened { inner::Color c; }; };
)");
  EXPECT_EQ(s.struct_names(), (std::vector<std::string>{"outer::inner::Point", "outer::Shape",
                                                        "outer::Derived", "outer::Reopened"}));
  const IdlStruct* sh = s.find_struct("::outer::Shape");
  ASSERT_NE(sh, nullptr);
  EXPECT_TRUE(field(*sh, "name").key);
  EXPECT_EQ(field(*sh, "name").type->kind, IdlKind::kString);
  EXPECT_EQ(field(*sh, "name").type->bound, 16u);
  EXPECT_EQ(field(*sh, "name").comment, "the shape's name");
  EXPECT_EQ(field(*sh, "corners").array_dims, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(field(*sh, "corners").type->struct_type.get(), s.find_struct("outer::inner::Point"));
  EXPECT_EQ(field(*sh, "corners").comment, "block trailing");
  EXPECT_EQ(field(*sh, "center").type->kind, IdlKind::kStruct);
  EXPECT_EQ(field(*sh, "axes").array_dims, (std::vector<std::uint32_t>{2, 3}));  // Vec3 axes[2] = [2][3]
  EXPECT_EQ(field(*sh, "axes").type->kind, IdlKind::kDouble);
  EXPECT_EQ(field(*sh, "ids").type->kind, IdlKind::kSequence);
  EXPECT_EQ(field(*sh, "ids").type->bound, 4u);
  const auto& colors = field(*sh, "colors").type;
  EXPECT_EQ(colors->bound, 2u);
  EXPECT_EQ(colors->element->kind, IdlKind::kSequence);
  EXPECT_EQ(colors->element->bound, 0u);
  const auto& color = colors->element->element;
  ASSERT_EQ(color->kind, IdlKind::kEnum);
  EXPECT_EQ(color->enumerators[0].value, 0u);
  EXPECT_EQ(color->enumerators[1].value, 5u);
  EXPECT_EQ(color->enumerators[2].value, 6u);
  EXPECT_FALSE(field(*sh, "a").key);
  EXPECT_EQ(field(*sh, "a").comment, "two at once");
  EXPECT_EQ(field(*sh, "b").array_dims, std::vector<std::uint32_t>{2});
  EXPECT_EQ(field(*sh, "b").comment, "two at once");
  EXPECT_EQ(field(*sh, "f").type->kind, IdlKind::kFloat);
  const IdlStruct* d = s.find_struct("outer::Derived");
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->fields.size(), sh->fields.size() + 1);
  EXPECT_EQ(d->fields.front().name, "name");
  EXPECT_EQ(d->fields.back().name, "extra");
  EXPECT_EQ(s.find_struct("outer::Reopened")->fields[0].type.get(), color.get());
}

TEST(IdlSchema, ErrorsCarryLineAndColumn) {
  EXPECT_EQ(error_of("struct A {\n  Foo x;\n};"), "2:3: unknown type 'Foo'");
  EXPECT_EQ(error_of("struct A {\n  long x\n};"), "3:1: expected ';', found '}'");
  EXPECT_EQ(error_of("struct A { long x[0]; };"),
            "1:19: bad array dimension '0': a positive 32-bit integer is expected");
  EXPECT_EQ(error_of("/* open"), "1:1: unterminated /* comment");
  EXPECT_EQ(error_of("struct A { long x; long x; };"), "1:25: member 'x' appears twice in 'A'");
  EXPECT_EQ(error_of("module m { struct A { long x; };"), "1:8: module 'm' is not closed");
  EXPECT_EQ(error_of("union U switch (long) { case 1: long x; };"),
            "1:1: 'union' is not supported by this IDL parser");
  EXPECT_EQ(error_of("struct A { wstring w; };"), "1:12: type 'wstring' is not supported by this IDL parser");
  EXPECT_EQ(error_of("struct A { long double x; };"), "1:12: 'long double' is not supported");
  EXPECT_EQ(error_of("@mutable struct A { long x; };"),
            "1:1: @mutable types are not supported (PL_CDR encoding)");
  EXPECT_EQ(error_of("struct A { @optional long x; };"), "1:12: @optional members are not supported");
  EXPECT_EQ(error_of("struct A; struct B { A a; };"),
            "1:22: struct 'A' is used before it is defined (recursive types are not supported)");
  EXPECT_EQ(error_of("enum E { X, X };"), "1:13: enumerator 'X' appears twice");
  EXPECT_EQ(error_of("struct A { string<> s; };"),
            "1:19: expected string bound (an integer literal), found '>'");
  EXPECT_EQ(error_of("struct A { sequence<long, 99999999999> s; };"),
            "1:27: bad sequence bound '99999999999': a positive 32-bit integer is expected");
  EXPECT_EQ(error_of("struct A { long x; }"), "1:21: expected ';', found end of input");
  EXPECT_EQ(error_of("module m { struct A { long x; }; };\nstruct B { m::A a; A b; };"),
            "2:20: unknown type 'A'");
  EXPECT_THROW(IdlSchema::parse("struct A { long x; };\nstruct A { long y; };"), IdlParseError);
  try {
    IdlSchema::parse("\n\n   struct {");
    FAIL();
  } catch (const IdlParseError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 11);
  }
}

}  // namespace
}  // namespace cs::recording

// Unit suffixes of our IDL field names (see field_units.h). The table is the naming convention: a new suffix
// is added here and to the table of every IDL field in tests/recording/cdr_decoder_test.cpp.
#include "recording/field_units.h"

#include <cstddef>

namespace cs::recording {
namespace {

struct Suffix {
  const char* suffix;
  const char* unit;
};

// First match wins: a suffix that ends with another one comes before it ("_rad_s" and "_m_s" before "_s").
constexpr Suffix kSuffixes[] = {
    {"_jd_utc", "d (Julian date, UTC)"},
    {"_m3_s2", "m^3/s^2"},
    {"_kg_m3", "kg/m^3"},
    {"_rad_s", "rad/s"},
    {"_m_s2", "m/s^2"},
    {"_m_s", "m/s"},
    {"_Nms", "N*m*s"},
    {"_Am2", "A*m^2"},
    {"_sfu", "sfu"},
    {"_rad", "rad"},
    {"_kg", "kg"},
    {"_nT", "nT"},
    {"_Nm", "N*m"},
    {"_T", "T"},
    {"_m", "m"},
    {"_s", "s"},
};

bool ends_with(const std::string& s, const char* suffix) {
  std::size_t n = 0;
  while (suffix[n] != '\0') ++n;
  return s.size() > n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

std::string unit_of_field(const std::string& field_name) {
  // Last member of a path, without indices.
  std::string name = field_name;
  const std::size_t dot = name.rfind('.');
  if (dot != std::string::npos) name.erase(0, dot + 1);
  const std::size_t bracket = name.find('[');
  if (bracket != std::string::npos) name.erase(bracket);
  for (const auto& s : kSuffixes)
    if (ends_with(name, s.suffix)) return s.unit;
  return {};
}

std::string csv_column_name(const std::string& path, const std::string& unit) {
  return unit.empty() ? path : path + " (" + unit + ")";
}

}  // namespace cs::recording

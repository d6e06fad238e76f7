// Physical units of topic fields from our IDL naming convention: the suffix after the last quantity word
// ("r_eci_m" -> "m", "v_eci_m_s" -> "m/s", "epoch_jd_utc" -> Julian date), and CSV column names carrying
// them.
#pragma once

#include <string>

namespace cs::recording {

// Unit of a field name, or of a decoded path ("failures[1].magnitude", "r_eci_m[0]": the last member name,
// array and sequence indices ignored). "" when the name carries no unit suffix (step, sat_id, q_body_to_eci,
// ...).
std::string unit_of_field(const std::string& field_name);

// "path" when unit is empty, else "path (unit)", e.g. "r_eci_m[0] (m)".
std::string csv_column_name(const std::string& path, const std::string& unit);

}  // namespace cs::recording

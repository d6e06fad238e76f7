// The IDL text of every topic type, embedded at build time: the recorder stores it as each channel's schema
// (MCAP "omgidl" encoding), so a recording describes itself and a new IDL file needs no change elsewhere.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace cs {

struct EmbeddedIdl {
  std::string file_name;  // e.g. "SatelliteState.idl"
  std::string text;       // the whole file: self-contained (no #include)
};

const std::vector<EmbeddedIdl>& embedded_idl_files();

// The IDL text that declares a type given by its DDS type name ("constellation::SatelliteState"), or nothing.
std::optional<std::string> idl_text_for_type(const std::string& dds_type_name);

}  // namespace cs

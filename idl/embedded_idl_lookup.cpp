// Finds the embedded IDL file that declares a struct, by the last component of its DDS type name.
#include <regex>

#include "embedded_idl.h"

namespace cs {

std::optional<std::string> idl_text_for_type(const std::string& dds_type_name) {
  const auto pos = dds_type_name.rfind("::");
  const std::string simple = pos == std::string::npos ? dds_type_name : dds_type_name.substr(pos + 2);
  const std::regex declares("\\bstruct\\s+" + simple + "\\b");
  for (const auto& f : embedded_idl_files()) {
    if (std::regex_search(f.text, declares)) return f.text;
  }
  return std::nullopt;
}

}  // namespace cs

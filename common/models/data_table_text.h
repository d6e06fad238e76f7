// Text helpers of the data-table loaders (GOST coefficient tables, space-weather tables): errors that name
// the file and line, trimmed comma-separated cells.
#pragma once
#include <string>
#include <vector>

namespace cs::data_table {

// Throws std::runtime_error "path:line: what".
[[noreturn]] void fail(const std::string& path, int line, const std::string& what);
std::string trim(const std::string& s);
// The cells of one CSV line (no quoting in our tables), each trimmed.
std::vector<std::string> split_csv(const std::string& line);

}  // namespace cs::data_table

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

// The rows that matter in a CSV table: blank lines and '#' comments skipped, each row's line number kept for
// errors; last_line is the file's line count. Throws std::runtime_error "path: <cannot_open>" if unreadable.
struct CsvRow {
  int line = 0;
  std::vector<std::string> cells;
};
struct CsvTable {
  std::vector<CsvRow> rows;
  int last_line = 0;
};
CsvTable read_csv_table(const std::string& path, const std::string& cannot_open);

}  // namespace cs::data_table

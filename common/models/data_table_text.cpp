// Text helpers of the data-table loaders.
#include "models/data_table_text.h"

#include <fstream>
#include <stdexcept>

namespace cs::data_table {

void fail(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

CsvTable read_csv_table(const std::string& path, const std::string& cannot_open) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": " + cannot_open);
  CsvTable t;
  std::string line;
  while (std::getline(in, line)) {
    ++t.last_line;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    t.rows.push_back(CsvRow{t.last_line, split_csv(s)});
  }
  return t;
}

}  // namespace cs::data_table

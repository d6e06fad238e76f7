// CSV export of every decodable topic of a recording (columns in IDL declaration order, with units).
#include "recording/csv_export.h"

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "recording/field_units.h"

namespace cs::recording {
namespace {

// One CSV row: (column path, value) in declaration order.
using Row = std::vector<std::pair<std::string, const FieldValue*>>;

// The rows of a message. One, with every field — except for a message that carries the samples of several
// steps: a top-level sequence of structs whose elements have their own `step` (EnvironmentSampleWindow's
// `samples`). It gives a row per element with the element's fields (which carry their own key and step), so
// that such a topic reads as one row per step whatever its window.
std::vector<Row> rows_of(const DecodedMessage& m) {
  std::string seq;  // "samples" when the message is written a row per element
  for (const auto& f : m.fields) {
    const auto open = f.path.find('[');
    if (open == std::string::npos || open == 0 || f.path.find('.') < open) continue;
    const auto close = f.path.find(']', open);
    if (close != std::string::npos && f.path.compare(close + 1, std::string::npos, ".step") == 0) {
      seq = f.path.substr(0, open);
      break;
    }
  }
  if (seq.empty()) {
    Row r;
    for (const auto& f : m.fields) r.emplace_back(f.path, &f);
    return {r};
  }
  std::vector<Row> rows;
  const std::string prefix = seq + "[";
  for (const auto& f : m.fields) {
    if (f.path.compare(0, prefix.size(), prefix) != 0) continue;  // the window's own key and step
    const auto close = f.path.find(']', prefix.size());
    const auto i = static_cast<std::size_t>(std::stoul(f.path.substr(prefix.size(), close - prefix.size())));
    if (rows.size() <= i) rows.resize(i + 1);
    rows[i].emplace_back(f.path.substr(close + 2), &f);
  }
  return rows;
}

// Ordered column list that grows as longer sequences appear, keeping declaration order.
class ColumnSet {
 public:
  void add(const Row& row) {
    std::size_t pos = 0;
    for (const auto& [path, value] : row) {
      auto it = index_.find(path);
      if (it == index_.end()) {
        cols_.insert(cols_.begin() + static_cast<long>(pos), path);
        reindex();
        ++pos;
      } else {
        pos = it->second + 1;
      }
    }
  }
  const std::vector<std::string>& columns() const { return cols_; }
  std::size_t index_of(const std::string& path) const { return index_.at(path); }

 private:
  void reindex() {
    index_.clear();
    for (std::size_t i = 0; i < cols_.size(); ++i) index_[cols_[i]] = i;
  }
  std::vector<std::string> cols_;
  std::unordered_map<std::string, std::size_t> index_;
};

// The field name that carries the unit: the last member name of a path, without array indices.
std::string leaf_name(const std::string& path) {
  std::string leaf = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  return leaf.substr(0, leaf.find('['));
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

std::string csv_file_name(const std::string& topic) {
  std::string n = topic;
  for (char& c : n) {
    if (c == '/' || c == '\\' || c == ':' || c == ' ') c = '_';
  }
  return n + ".csv";
}

CsvExportResult export_csv(const std::string& recording, const std::string& dir,
                           const std::set<std::string>& topics) {
  CsvExportResult result;
  std::map<std::string, ColumnSet> columns;
  {
    RecordingFile file(recording);
    file.for_each(
        [&](const ChannelType& t, const McapMessageView&, const DecodedMessage* d) {
          if (t.channel == nullptr) return;
          if (d == nullptr) {
            result.skipped_topics[t.channel->topic] = t.problem;
            return;
          }
          for (const Row& r : rows_of(*d)) columns[t.channel->topic].add(r);
        },
        topics);
  }
  std::filesystem::create_directories(dir);
  std::map<std::string, std::unique_ptr<std::ofstream>> out;
  for (const auto& [topic, cols] : columns) {
    const std::string path = (std::filesystem::path(dir) / csv_file_name(topic)).string();
    auto f = std::make_unique<std::ofstream>(path);
    if (!*f) throw std::runtime_error("cannot write " + path);
    *f << "log_time_ns";
    for (const auto& c : cols.columns())
      *f << ',' << csv_cell(csv_column_name(c, unit_of_field(leaf_name(c))));
    *f << '\n';
    result.file_of_topic[topic] = path;
    result.rows_of_topic[topic] = 0;
    out[topic] = std::move(f);
  }
  RecordingFile file(recording);
  std::vector<std::string> row;
  result.report = file.for_each(
      [&](const ChannelType& t, const McapMessageView& m, const DecodedMessage* d) {
        if (d == nullptr || t.channel == nullptr) return;
        const std::string& topic = t.channel->topic;
        const ColumnSet& cols = columns.at(topic);
        std::ofstream& o = *out.at(topic);
        for (const Row& r : rows_of(*d)) {
          row.assign(cols.columns().size(), std::string());
          for (const auto& [path, value] : r) row[cols.index_of(path)] = csv_cell(value->to_text());
          o << m.log_time_ns;
          for (const auto& c : row) o << ',' << c;
          o << '\n';
          ++result.rows_of_topic[topic];
        }
      },
      topics);
  for (auto& [topic, f] : out) {
    f->close();
    if (!*f) throw std::runtime_error("write error on " + result.file_of_topic[topic]);
  }
  return result;
}

}  // namespace cs::recording

// CSV export of every decodable topic of a recording (columns in IDL declaration order, with units).
#include "recording/csv_export.h"

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "recording/field_units.h"

namespace cs::recording {
namespace {

// Ordered column list that grows as longer sequences appear, keeping declaration order.
class ColumnSet {
 public:
  void add(const DecodedMessage& m) {
    std::size_t pos = 0;
    for (const auto& f : m.fields) {
      auto it = index_.find(f.path);
      if (it == index_.end()) {
        cols_.insert(cols_.begin() + static_cast<long>(pos), f.path);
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
          columns[t.channel->topic].add(*d);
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
        row.assign(cols.columns().size(), std::string());
        for (const auto& f : d->fields) row[cols.index_of(f.path)] = csv_cell(f.to_text());
        std::ofstream& o = *out.at(topic);
        o << m.log_time_ns;
        for (const auto& c : row) o << ',' << c;
        o << '\n';
        ++result.rows_of_topic[topic];
      },
      topics);
  for (auto& [topic, f] : out) {
    f->close();
    if (!*f) throw std::runtime_error("write error on " + result.file_of_topic[topic]);
  }
  return result;
}

}  // namespace cs::recording

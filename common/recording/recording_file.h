// A recording opened for the tools (info, export, digest, replay, plot): the MCAP reader plus, per channel,
// the IDL type parsed from the channel's schema, so that every message can be decoded with no code per topic.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "recording/cdr_decoder.h"
#include "recording/idl_schema.h"
#include "recording/mcap_reader.h"

namespace cs::recording {

struct ChannelType {
  const McapChannel* channel = nullptr;
  const McapSchema* schema = nullptr;  // null: the channel has no schema
  const IdlStruct* type = nullptr;     // null: the schema is not omgidl or does not parse (see problem)
  bool digest_excluded = false;        // the type's IDL says its content is not reproducible
  std::string problem;
};

class RecordingFile {
 public:
  explicit RecordingFile(const std::string& path);

  // Visits every message in file order (optionally only those of some topics); decoded is null when the
  // channel's type is unknown. A message that does not decode throws CdrDecodeError naming topic and offset.
  using Visitor = std::function<void(const ChannelType&, const McapMessageView&, const DecodedMessage*)>;
  McapReadReport for_each(const Visitor& visit, const std::set<std::string>& topics = {}, bool decode = true);

  const McapReader& reader() const { return reader_; }
  // The entries of the first metadata record with this name (empty when there is none).
  std::map<std::string, std::string> metadata(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  const ChannelType& channel_type(std::uint16_t channel_id);

  std::string path_;
  McapReader reader_;
  std::map<std::uint16_t, ChannelType> types_;
  std::map<std::uint16_t, std::unique_ptr<IdlSchema>> parsed_;  // by schema id
};

}  // namespace cs::recording

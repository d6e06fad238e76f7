// Decoding view over an MCAP recording: schemas parsed once, channels typed as they appear.
#include "recording/recording_file.h"

namespace cs::recording {

RecordingFile::RecordingFile(const std::string& path) : path_(path), reader_(path) {}

const ChannelType& RecordingFile::channel_type(std::uint16_t channel_id) {
  auto it = types_.find(channel_id);
  if (it != types_.end()) return it->second;
  ChannelType t;
  const auto& channels = reader_.channels();
  auto ch = channels.find(channel_id);
  if (ch == channels.end()) {
    t.problem = "message on unknown channel " + std::to_string(channel_id);
    return types_[channel_id] = t;
  }
  t.channel = &ch->second;
  const auto& schemas = reader_.schemas();
  auto sc = schemas.find(ch->second.schema_id);
  if (sc == schemas.end()) {
    t.problem = "no schema";
    return types_[channel_id] = t;
  }
  t.schema = &sc->second;
  if (sc->second.encoding != "omgidl") {
    t.problem = "schema encoding '" + sc->second.encoding + "' is not omgidl";
    return types_[channel_id] = t;
  }
  auto parsed = parsed_.find(sc->first);
  if (parsed == parsed_.end()) {
    try {
      parsed =
          parsed_.emplace(sc->first, std::make_unique<IdlSchema>(IdlSchema::parse(sc->second.data))).first;
    } catch (const std::exception& e) {
      t.problem = std::string("schema does not parse: ") + e.what();
      return types_[channel_id] = t;
    }
  }
  t.type = parsed->second->find_struct(sc->second.name);
  t.digest_excluded = parsed->second->digest_excluded();
  if (t.type == nullptr) t.problem = "schema declares no struct " + sc->second.name;
  return types_[channel_id] = t;
}

McapReadReport RecordingFile::for_each(const Visitor& visit, const std::set<std::string>& topics,
                                       bool decode) {
  // Each pass reads the channels and schemas again (McapReader::read starts afresh): what was cached of the
  // last pass points into the reader's old records.
  types_.clear();
  return reader_.read([&](const McapMessageView& m) {
    const ChannelType& t = channel_type(m.channel_id);
    if (!topics.empty() && (t.channel == nullptr || topics.count(t.channel->topic) == 0)) return;
    if (!decode || t.type == nullptr) {
      visit(t, m, nullptr);
      return;
    }
    DecodedMessage d;
    try {
      d = decode_cdr(*t.type, m.data, m.size);
    } catch (const CdrDecodeError& e) {
      throw CdrDecodeError(t.channel->topic + " message " + std::to_string(m.sequence) + ": " + e.what());
    }
    visit(t, m, &d);
  });
}

std::map<std::string, std::string> RecordingFile::metadata(const std::string& name) const {
  for (const auto& m : reader_.metadata()) {
    if (m.name == name) return m.entries;
  }
  return {};
}

}  // namespace cs::recording

// A message of the run as its CDR bytes and back (the satellite's checkpoint journal keeps the samples it
// used this way): the generated PubSubType's own serialisation, the bytes DDS sends.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace cs::dds {

template <class PubSubType, class Message>
std::vector<std::uint8_t> to_cdr(const Message& m) {
  PubSubType type;
  auto* data = const_cast<Message*>(&m);  // the Fast DDS API takes void*; it only reads
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("cannot serialise a sample");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

template <class PubSubType, class Message>
Message from_cdr(const std::vector<std::uint8_t>& bytes) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  Message m;
  if (!type.deserialize(&payload, &m)) throw std::runtime_error("cannot read a serialised sample");
  return m;
}

}  // namespace cs::dds

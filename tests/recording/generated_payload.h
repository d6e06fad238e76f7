// Test helper: a sample serialized by its generated PubSubType, as a DataWriter sends it (encapsulation
// header included) — the independent reference the recording code is checked against.
#pragma once
#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

namespace cs::recording {

template <typename PubSub, typename T>
std::vector<std::uint8_t> serialize_pubsub(T& v) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&v)());
  EXPECT_TRUE(type.serialize(&v, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace cs::recording

// The sizes in common/dds/qos_profiles.h that keep a recorded run lossless: the recorder's lead against its
// port, the writers' history and the satellites' shared-memory buffers; the window writers' repair horizon.
#include <gtest/gtest.h>

#include "dds/qos_profiles.h"

namespace cs::dds {
namespace {

TEST(QosProfiles, TheRecordersLeadFitsEveryBufferItCanFill) {
  for (std::size_t n : {1u, 2u, 10u, 16u, 20u, 50u, 64u, 100u, 256u, 1000u}) {
    SCOPED_TRACE(n);
    const long lead = recorder_lead_steps(n);
    EXPECT_GE(lead, kRecorderMinLeadSteps);
    EXPECT_LE(lead, kRecorderMaxLeadSteps);
    // Two leads behind at most: every stream writer still holds what the recorder has not acknowledged.
    EXPECT_LT(2 * lead, kStreamDepth);
    if (lead > kRecorderMinLeadSteps) {
      // What the recorder may have unread fills at most half its port ...
      EXPECT_LE(2 * lead * kRecorderMessagesPerSatelliteStep * static_cast<long>(n),
                static_cast<long>(kRecorderPortQueueCapacity) / 2);
    }
    // ... and a satellite's unread messages take at most 3/4 of its segment's buffers (toolchain.md §10).
    EXPECT_LE(2 * lead * kRecorderMessagesPerSatelliteStep,
              static_cast<long>(kSatellitePortQueueCapacity) * 3 / 4);
  }
  EXPECT_EQ(recorder_lead_steps(2), 192);  // bounded by the satellites' buffers, not the recorder's port
  EXPECT_EQ(recorder_lead_steps(64), 64);  // bounded by the recorder's port
  EXPECT_EQ(recorder_lead_steps(256), 16);
}

TEST(QosProfiles, WindowWritersKeepAsManyStepsAsAStream) {
  const std::pair<int, int> cases[] = {{1, 1000}, {7, 143}, {10, 100}, {100, 10}};
  for (const auto& [window, depth] : cases) {
    const auto q = window_writer_qos(window);
    EXPECT_EQ(q.history().depth, depth) << window;
    EXPECT_EQ(q.resource_limits().max_samples_per_instance, depth) << window;
    EXPECT_GE(q.history().depth * window, kStreamDepth) << window;
    EXPECT_EQ(q.endpoint().history_memory_policy, eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE);
  }
  EXPECT_EQ(stream_writer_qos().history().depth, kStreamDepth);
  EXPECT_EQ(window_reader_qos(3).endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE);
}

}  // namespace
}  // namespace cs::dds

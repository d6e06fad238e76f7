// ParticipantOwners (common/dds/participant_owners.h): the first participant under a process name owns it,
// also when discovered again; a second one is an impostor; with restarts allowed a satellite's participant
// of a higher generation takes the name over (its predecessor then counts as an impostor, and its leaving
// loses nothing); never a lower or equal generation, never a non-satellite, never without restarts.
// Participant names carry the generation ("<process>~<n>@<run>").
#include "dds/participant_owners.h"

#include <gtest/gtest.h>

#include "dds/topic_names.h"

namespace cs::dds {
namespace {

GuidPrefix_t prefix(std::uint8_t n) {
  GuidPrefix_t p;
  p.value[11] = n;
  return p;
}

TEST(ParticipantOwners, SatelliteProcessNames) {
  EXPECT_TRUE(is_satellite_process(satellite_process_name("sat-001")));
  EXPECT_EQ(satellite_id_of_process(satellite_process_name("sat-001")), "sat-001");
  EXPECT_FALSE(is_satellite_process("supervisor"));
  EXPECT_EQ(satellite_id_of_process("sup"), "");
  EXPECT_FALSE(is_satellite_process("satellites"));
  EXPECT_FALSE(is_satellite_process("environment/satellite/a"));
}

TEST(ParticipantOwners, NamesCarryTheGeneration) {
  EXPECT_EQ(participant_name("satellite/a", "r1"), "satellite/a@r1");
  EXPECT_EQ(participant_name("satellite/a", "r1", 2), "satellite/a~2@r1");
  int g = -1;
  EXPECT_EQ(process_of_participant("satellite/a~2@r1", "r1", &g), "satellite/a");
  EXPECT_EQ(g, 2);
  EXPECT_EQ(process_of_participant("satellite/a@r1", "r1", &g), "satellite/a");
  EXPECT_EQ(g, 0);
  EXPECT_EQ(process_of_participant("satellite/a~2@r2", "r1", &g), "");
  EXPECT_EQ(process_of_participant("satellite/a~x@r1", "r1", &g), "satellite/a~x");  // not a generation
  EXPECT_EQ(g, 0);
}

TEST(ParticipantOwners, FirstClaimOwnsAndASecondIsAnImpostor) {
  ParticipantOwners o(false);
  EXPECT_EQ(o.discovered("satellite/a", 0, prefix(1)), ParticipantOwners::Claim::kOwner);
  EXPECT_EQ(o.discovered("satellite/a", 0, prefix(1)), ParticipantOwners::Claim::kOwner);  // again
  EXPECT_EQ(o.discovered("satellite/a", 0, prefix(2)), ParticipantOwners::Claim::kImpostor);
  EXPECT_EQ(o.discovered("satellite/a", 1, prefix(3)), ParticipantOwners::Claim::kImpostor);  // no restarts
  EXPECT_TRUE(o.impostor(prefix(2)));
  EXPECT_EQ(o.process_of(prefix(1)), "satellite/a");
  EXPECT_EQ(o.process_of(prefix(2)), "");
  EXPECT_EQ(o.removed(prefix(2)), "");  // an impostor leaving loses nothing
  EXPECT_EQ(o.removed(prefix(1)), "satellite/a");
  EXPECT_FALSE(o.restarted("satellite/a"));
}

TEST(ParticipantOwners, ARestartOfAHigherGenerationTakesTheNameOver) {
  ParticipantOwners o(true);
  ASSERT_EQ(o.discovered("satellite/a", 0, prefix(1)), ParticipantOwners::Claim::kOwner);
  EXPECT_EQ(o.discovered("satellite/a", 0, prefix(2)), ParticipantOwners::Claim::kImpostor);
  EXPECT_EQ(o.discovered("satellite/a", 1, prefix(3)), ParticipantOwners::Claim::kRestart);
  EXPECT_TRUE(o.restarted("satellite/a"));
  EXPECT_TRUE(o.owns(prefix(3)));
  EXPECT_FALSE(o.owns(prefix(1)));
  EXPECT_TRUE(o.impostor(prefix(1)));                 // the predecessor speaks for nobody any more
  EXPECT_EQ(o.removed(prefix(1)), "");                // ... and its lease expiring is no loss
  EXPECT_EQ(o.process_of(prefix(1)), "satellite/a");  // in-flight samples keep their sender
  EXPECT_EQ(o.discovered("satellite/a", 1, prefix(4)), ParticipantOwners::Claim::kImpostor);  // same gen.
  EXPECT_EQ(o.discovered("satellite/a", 2, prefix(5)), ParticipantOwners::Claim::kRestart);
  EXPECT_EQ(o.removed(prefix(5)), "satellite/a");
}

TEST(ParticipantOwners, OnlySatellitesRestart) {
  ParticipantOwners o(true);
  ASSERT_EQ(o.discovered("environment", 0, prefix(1)), ParticipantOwners::Claim::kOwner);
  EXPECT_EQ(o.discovered("environment", 1, prefix(2)), ParticipantOwners::Claim::kImpostor);
  ASSERT_EQ(o.discovered("supervisor", 0, prefix(3)), ParticipantOwners::Claim::kOwner);
  EXPECT_EQ(o.discovered("supervisor", 5, prefix(4)), ParticipantOwners::Claim::kImpostor);
}

}  // namespace
}  // namespace cs::dds

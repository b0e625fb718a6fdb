// Which of the swarm's readers a writer matched (app::ReaderSeats): each known by its
// participant's GUID, so that a bystander's reader (the launcher's fault watcher, a monitor)
// never stands in for a missing one. GUIDs are written as Fast DDS prints them.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/app/role.hpp"
#include "skein/security/pki.hpp"

namespace skein::app {
namespace {

// A reader GUID of the participant with this RTPS participant id (bytes 8..11 of the prefix).
std::string reader_of(int participant_id) {
  char text[64];
  std::snprintf(text, sizeof text, "01.0f.78.fd.47.67.4c.a2.%02x.%02x.00.00|0.0.1.7",
                participant_id & 0xFF, (participant_id >> 8) & 0xFF);
  return text;
}

// A reader GUID of a participant authenticated as `identity` (PKI-DH: its prefix starts with
// the identity's 47 bits), with this participant id after them (hashed away: anything).
std::string secure_reader_of(std::string_view identity, int participant_id) {
  const security::PrefixBits b = security::guid_prefix_bits(identity);
  char text[64];
  std::snprintf(text, sizeof text, "%02x.%02x.%02x.%02x.%02x.%02x.4c.a2.%02x.00.00.00|0.0.1.7",
                b[0], b[1], b[2], b[3], b[4], b[5], participant_id & 0xFF);
  return text;
}

scenario::Scenario three_agents() {
  scenario::Scenario s;
  for (guidance::AgentId id : {1U, 2U, 3U}) {
    guidance::AgentSpec a;
    a.id = id;
    s.agents.push_back(a);
  }
  return s;
}

TEST(ReaderSeats, GivenABystanderInsteadOfTheSupervisorThenItsSeatStaysEmpty) {
  const ReaderSeats seats(three_agents(), false, {});
  ASSERT_EQ(seats.size(), 5U);  // agents 1..3, radar, supervisor
  // The port plan: supervisor 0, radar 1, agent k 1 + k; the launcher's watcher above them.
  std::vector<std::string> readers{reader_of(2), reader_of(3), reader_of(4), reader_of(1),
                                   reader_of(watcher_participant_id(three_agents()))};
  EXPECT_EQ(seats.empty(readers), std::vector<std::string>{"supervisor"});
  EXPECT_EQ(seats.describe(readers, "state readers"),
            "4 of 5 state readers matched (not yet the supervisor's)");
  readers.push_back(reader_of(0));
  EXPECT_TRUE(seats.empty(readers).empty());
  EXPECT_EQ(seats.describe(readers, "state readers"), "5 of 5 state readers matched");
}

TEST(ReaderSeats, GivenOnlyAgentsSeatsEmptyThenTheirIdsElseNone) {
  const ReaderSeats seats(three_agents(), false, {});
  // Agent 2's seat and the supervisor's empty: not only agents'.
  std::vector<std::string> readers{reader_of(2), reader_of(4), reader_of(1)};
  EXPECT_FALSE(seats.empty_agent_seats(readers).has_value());
  readers.push_back(reader_of(0));
  EXPECT_EQ(seats.empty_agent_seats(readers), std::vector<guidance::AgentId>{2});
  readers.push_back(reader_of(3));
  EXPECT_EQ(seats.empty_agent_seats(readers), std::vector<guidance::AgentId>{});
}

TEST(ReaderSeats, GivenTwoReadersOfOneParticipantThenTheyTakeOneSeat) {
  const ReaderSeats seats(three_agents(), false, {.supervisor = false});
  ASSERT_EQ(seats.size(), 4U);
  const std::vector<std::string> readers{
      reader_of(2), "01.0f.78.fd.47.67.4c.a2.02.00.00.00|0.0.2.7", reader_of(1), reader_of(4)};
  EXPECT_EQ(seats.empty(readers), std::vector<std::string>{"agent 2"});
  EXPECT_EQ(seats.describe(readers, "state readers"),
            "3 of 4 state readers matched (not yet the agent 2's)");
}

TEST(ReaderSeats, GivenOnlyTheAgentsThenTheRadarAndSupervisorNeedNoSeat) {
  const ReaderSeats seats(three_agents(), false, {.radar = false, .supervisor = false});
  EXPECT_EQ(seats.empty({reader_of(0), reader_of(1)}),
            (std::vector<std::string>{"agent 1", "agent 2", "agent 3"}));
  EXPECT_EQ(seats.describe({reader_of(0), reader_of(1)}, "track readers"),
            "0 of 3 track readers matched (not yet the agent 1's, the agent 2's and the agent "
            "3's)");
  EXPECT_TRUE(seats.empty({reader_of(4), reader_of(3), reader_of(2)}).empty());
}

TEST(ReaderSeats, GivenManyEmptySeatsThenOnlyTheCountIsSaid) {
  const ReaderSeats seats(three_agents(), false, {});
  EXPECT_EQ(seats.describe({"not a guid"}, "state readers"), "0 of 5 state readers matched");
}

TEST(ReaderSeats, GivenSecurityThenTheIdentityTakesTheSeatNotTheParticipantId) {
  const ReaderSeats seats(three_agents(), true, {});
  // The supervisor's participant id without its identity: an impostor, not the supervisor.
  std::vector<std::string> readers{secure_reader_of(security::agent_identity(1), 9),
                                   secure_reader_of(security::agent_identity(2), 9),
                                   secure_reader_of(security::agent_identity(3), 9),
                                   secure_reader_of(security::kRadar, 9), reader_of(0)};
  EXPECT_EQ(seats.empty(readers), std::vector<std::string>{"supervisor"});
  readers.push_back(secure_reader_of(security::kSupervisor, 3));
  EXPECT_TRUE(seats.empty(readers).empty());
}

}  // namespace
}  // namespace skein::app

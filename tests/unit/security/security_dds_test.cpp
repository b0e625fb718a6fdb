// DDS Security with Fast DDS 2.9 itself, in one process: participants with the identities of a
// PKI that skein pki init made (security::init_pki) on the loopback profile, a domain per test
// process and topics per test (dds_test_util.hpp). Every wait has a hard timeout. What must not
// arrive is checked once what must arrive did, from the same writer, on the same topic.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../transport/dds_test_util.hpp"

#include "skein/security/pki.hpp"
#include "skein/transport/participant.hpp"
#include "skein/transport/wire.hpp"

namespace skein::security {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using transport::MailboxView;
using transport::Participant;
using transport::ParticipantOptions;

constexpr auto kMatchTimeout = 15s;
// How long a participant that must not match is given after the ones that must have matched:
// discovery of the others took far less on this machine (tens of ms).
constexpr auto kNoMatchGrace = 2s;

msg::AgentState state_of(std::uint32_t id, std::uint64_t tick) {
  membership::PeerState v;
  v.tick = tick;
  v.t = 0.01 * static_cast<double>(tick);
  v.incarnation = 7;
  v.id = id;
  v.state.p_W = Eigen::Vector3d(10.0 * id, 0.0, 0.0);
  v.state.V = 20.0;
  v.group = 1;
  v.leader = 1;
  return transport::to_msg(v, 0x1234);
}

class SecureDdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("skein-secure-dds-" + std::to_string(::getpid())));
    init_pki(*dir_, {.agents = 5});
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  std::string tag() const {
    return ::testing::UnitTest::GetInstance()->current_test_info()->name();
  }
  ParticipantOptions plain(const std::string& role, std::uint32_t id) const {
    return transport::test::loopback(role, id, tag());
  }
  ParticipantOptions secure(const std::string& identity, const fs::path& dir = *dir_) const {
    ParticipantOptions o = plain(identity, 0);
    const Files f = files_of(dir, identity);
    o.security_properties = dds_properties(f);
    return o;
  }
  // A copy of the PKI in which `edit` changed something.
  fs::path edited_copy(const std::string& name,
                       const std::function<void(const fs::path&)>& edit) const {
    const fs::path copy =
        fs::temp_directory_path() / ("skein-secure-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(copy);
    fs::copy(*dir_, copy, fs::copy_options::recursive);
    edit(copy);
    return copy;
  }
  static fs::path* dir_;
};
fs::path* SecureDdsTest::dir_ = nullptr;

void replace_in(const fs::path& p, const std::string& from, const std::string& to) {
  std::ifstream in(p);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << p;
  s.replace(at, from.size(), to);
  std::ofstream(p, std::ios::trunc) << s;
}

TEST_F(SecureDdsTest, GivenTwoAgentsOfThePkiThenTheyAuthenticateAndAStateArrives) {
  Participant a1(secure("agent-1"));
  Participant a2(secure("agent-2"));
  EXPECT_TRUE(a1.secure());
  auto w = a1.make_writer<msg::AgentState>({.max_instances = 1});
  auto r = a2.make_reader<msg::AgentState>({.max_instances = 4});
  ASSERT_TRUE(w.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(w.write(state_of(1, 0)));
  ASSERT_TRUE(r.wait_for([](const MailboxView<msg::AgentState>& v) { return !v.samples.empty(); },
                         kMatchTimeout));
  std::vector<transport::Sample<msg::AgentState>> got;
  r.drain(got);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_TRUE(got[0].msg == state_of(1, 0));
  // PKI-DH named the writer's participant after agent-1's certificate: the gate's identity rule.
  const PrefixBits bits = guid_prefix_bits("agent-1");
  char first[8];
  std::snprintf(first, sizeof first, "%x.%x", bits[0], bits[1]);
  EXPECT_EQ(got[0].writer_guid.rfind(first, 0), 0U) << got[0].writer_guid << " vs " << first;
}

TEST_F(SecureDdsTest, GivenAParticipantWithoutACertificateThenItSeesNothingAndInjectsNothing) {
  Participant a1(secure("agent-1"));
  Participant a2(secure("agent-2"));
  Participant rogue(plain("rogue", 9));
  auto w = a1.make_writer<msg::AgentState>({.max_instances = 1});
  auto r = a2.make_reader<msg::AgentState>({.max_instances = 4});
  auto rogue_r = rogue.make_reader<msg::AgentState>({.max_instances = 4});
  auto rogue_w = rogue.make_writer<msg::AgentState>({.max_instances = 4});
  ASSERT_TRUE(r.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(w.wait_matched(1, kMatchTimeout));
  for (std::uint64_t t = 0; t < 20; ++t) {
    ASSERT_TRUE(w.write(state_of(1, t)));
    rogue_w.write(state_of(3, t));  // a state of agent 3, from nobody the CA knows
  }
  ASSERT_TRUE(r.wait_for(
      [](const MailboxView<msg::AgentState>& v) { return v.samples.size() >= 20; }, kMatchTimeout));
  std::this_thread::sleep_for(kNoMatchGrace);  // a match that should not come, given time to
  std::vector<transport::Sample<msg::AgentState>> got;
  r.drain(got);
  for (const auto& s : got) {
    EXPECT_EQ(s.msg.agent_id(), 1U) << "a sample of the participant without a certificate";
  }
  EXPECT_EQ(got.size(), 20U);
  // The rogue's reader and writer match each other (one participant), and nothing else.
  EXPECT_EQ(rogue_r.matched(), 1);
  EXPECT_EQ(rogue_w.matched(), 1);
  EXPECT_EQ(w.matched(), 1);  // agent-2 only
  EXPECT_EQ(r.matched(), 1);  // agent-1 only
  std::vector<transport::Sample<msg::AgentState>> heard;
  rogue_r.drain(heard);
  for (const auto& s : heard) {
    EXPECT_EQ(s.msg.agent_id(), 3U)
        << "the participant without a certificate heard agent " << s.msg.agent_id();
  }
}

TEST_F(SecureDdsTest, GivenEachIdentitysPermissionsThenOnlyWhatItsRoleWritesCanBeCreated) {
  Participant agent(secure("agent-2"));
  Participant radar(secure("radar"));
  Participant sup(secure("supervisor"));
  Participant watcher(secure("watcher"));
  EXPECT_NO_THROW(agent.make_writer<msg::AgentState>({.max_instances = 1}));
  EXPECT_NO_THROW(agent.make_writer<msg::Event>({}));
  EXPECT_NO_THROW(agent.make_writer<msg::GroupDecision>({.max_instances = 4}));
  EXPECT_THROW(agent.make_writer<msg::RadarTrack>({}), std::runtime_error);  // only the radar
  EXPECT_NO_THROW(radar.make_writer<msg::RadarTrack>({}));
  EXPECT_NO_THROW(radar.make_reader<msg::AgentState>({.max_instances = 4}));
  EXPECT_THROW(radar.make_writer<msg::AgentState>({.max_instances = 1}), std::runtime_error);
  EXPECT_THROW(radar.make_writer<msg::Event>({}), std::runtime_error);
  EXPECT_THROW(radar.make_reader<msg::GroupDecision>({.max_instances = 4}), std::runtime_error);
  for (Participant* p : {&sup, &watcher}) {  // they subscribe only
    EXPECT_THROW(p->make_writer<msg::AgentState>({.max_instances = 1}), std::runtime_error);
    EXPECT_THROW(p->make_writer<msg::Event>({}), std::runtime_error);
    EXPECT_NO_THROW(p->make_reader<msg::AgentState>({.max_instances = 4}));
    EXPECT_NO_THROW(p->make_reader<msg::Event>({}));
  }
  EXPECT_NO_THROW(sup.make_reader<msg::RadarTrack>({}));
  EXPECT_NO_THROW(sup.make_reader<msg::GroupDecision>({.max_instances = 4}));
  EXPECT_THROW(watcher.make_reader<msg::RadarTrack>({}), std::runtime_error);
}

TEST_F(SecureDdsTest, GivenARadarAndAnAgentThenTracksArrive) {
  Participant radar(secure("radar"));
  Participant agent(secure("agent-3"));
  auto w = radar.make_writer<msg::RadarTrack>({});
  auto r = agent.make_reader<msg::RadarTrack>({});
  ASSERT_TRUE(w.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_matched(1, kMatchTimeout));
  msg::RadarTrack t;
  t.tick(5);
  ASSERT_TRUE(w.write(t));
  ASSERT_TRUE(r.wait_for([](const MailboxView<msg::RadarTrack>& v) { return !v.samples.empty(); },
                         kMatchTimeout));
}

TEST_F(SecureDdsTest, GivenAnAgentThenItsStatesReachTheRadarSupervisorAndWatcher) {
  Participant agent(secure("agent-1"));
  Participant radar(secure("radar"));
  Participant sup(secure("supervisor"));
  Participant watcher(secure("watcher"));
  auto w = agent.make_writer<msg::AgentState>({.max_instances = 1});
  std::vector<transport::Reader<msg::AgentState>> readers;
  for (Participant* p : {&radar, &sup, &watcher}) {
    readers.push_back(p->make_reader<msg::AgentState>({.max_instances = 4}));
  }
  ASSERT_TRUE(w.wait_matched(3, kMatchTimeout)) << w.matched() << " of 3 readers matched";
  for (std::uint64_t t = 0; t < 5; ++t) {
    ASSERT_TRUE(w.write(state_of(1, t)));
  }
  for (auto& r : readers) {
    EXPECT_TRUE(
        r.wait_for([](const MailboxView<msg::AgentState>& v) { return v.samples.size() >= 5; },
                   kMatchTimeout));
  }
  EXPECT_TRUE(w.wait_for_acknowledgments(kMatchTimeout));
}

// Fast DDS itself, without Skein's own check (security::verify) in front: each is refused.
TEST_F(SecureDdsTest, GivenTamperedGovernanceThenFastDdsRefusesTheParticipant) {
  const fs::path copy = edited_copy("gov", [](const fs::path& d) {
    replace_in(d / "governance.p7s", "<allow_unauthenticated_participants>false",
               "<allow_unauthenticated_participants>true");
  });
  EXPECT_THROW(Participant(secure("agent-1", copy)), std::runtime_error);
  EXPECT_THROW(verify(files_of(copy, "agent-1")), SecurityError);
  fs::remove_all(copy);
}

TEST_F(SecureDdsTest, GivenTamperedPermissionsThenFastDdsRefusesTheParticipant) {
  const fs::path copy = edited_copy("perm", [](const fs::path& d) {
    replace_in(d / "radar" / "permissions.p7s", "<topic>skein/radar_track*</topic>",
               "<topic>*</topic>");
  });
  EXPECT_THROW(Participant(secure("radar", copy)), std::runtime_error);
  fs::remove_all(copy);
}

TEST_F(SecureDdsTest, GivenAnExpiredCertificateThenFastDdsRefusesTheParticipant) {
  const fs::path old =
      fs::temp_directory_path() / ("skein-secure-old-" + std::to_string(::getpid()));
  fs::remove_all(old);
  init_pki(old, {.agents = 1, .days = 1, .start_offset_s = -3 * 86400});
  EXPECT_THROW(Participant(secure("agent-1", old)), std::runtime_error);
  fs::remove_all(old);
}

}  // namespace
}  // namespace skein::security

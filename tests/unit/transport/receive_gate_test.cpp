// The receive gate: validation, reject counting and logging, and the link emulation.
#include "skein/transport/receive_gate.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "skein/transport/wire.hpp"

namespace skein::transport {
namespace {

constexpr std::uint64_t kOurHash = 0x0123456789abcdefULL;
constexpr std::uint64_t kOtherHash = 0xfedcba9876543210ULL;

GateConfig config(int n_agents = 5) {
  GateConfig c;
  c.scenario_hash = kOurHash;
  for (int i = 1; i <= n_agents; ++i) {
    guidance::AgentSpec a;
    a.id = static_cast<guidance::AgentId>(i);
    a.limits.v_max = 25.0;
    c.agents.push_back(a);
  }
  c.obstacles = {1, 2};
  c.position_bound_m = 1.0e5;
  return c;
}

msg::AgentState state(std::uint32_t id, std::uint64_t tick, std::uint64_t incarnation = 1) {
  membership::PeerState v;
  v.tick = tick;
  v.t = 0.01 * static_cast<double>(tick);
  v.incarnation = incarnation;
  v.id = id;
  v.state.p_W = Eigen::Vector3d(100.0, -50.0, 10.0);
  v.state.V = 20.0;
  v.state.gamma = 0.1;
  v.state.psi = 3.0;
  v.command.V_c = 21.0;
  v.group = 1;
  v.leader = 1;
  return to_msg(v, kOurHash);
}

msg::Event event(std::uint64_t hash = kOurHash) {
  msg::Event e;
  EXPECT_TRUE(to_msg(sim::EventRecord{}, hash, "test", 0, e));
  return e;
}

// A radar frame of tick with the tracks of the agents ids (one obstacle each).
msg::RadarTrack frame(std::vector<std::uint32_t> ids, std::uint64_t tick) {
  RadarTrackValues v;
  v.tick = tick;
  v.scenario_hash = kOurHash;
  v.incarnation = 9;
  for (std::uint32_t id : ids) {
    guidance::TrackSet set;
    set.agent_id = id;
    guidance::ObstacleTrack t;
    t.obstacle_id = 1;
    t.p_W = Eigen::Vector3d(800.0, 0.0, 0.0);
    t.safety_radius = 40.0;
    t.range = 700.0;
    set.tracks.push_back(t);
    v.agents.push_back(set);
  }
  msg::RadarTrack m;
  EXPECT_TRUE(to_msg(v, m));
  return m;
}

msg::RadarTrack radar(std::uint32_t id, std::uint64_t tick) { return frame({id}, tick); }

msg::GroupDecision decision(std::uint32_t group, std::uint64_t tick) {
  GroupDecisionValues v;
  v.tick = tick;
  v.scenario_hash = kOurHash;
  v.group.id = group;
  v.group.leader = 1;
  v.group.members = {1, 3, 5};
  v.group.omega_lim = std::numeric_limits<double>::infinity();
  v.group.goal_W = Eigen::Vector3d(1500.0, 0.0, 0.0);
  v.publisher = 1;
  msg::GroupDecision m;
  EXPECT_TRUE(to_msg(v, m));
  return m;
}

struct Logged {
  std::vector<Rejection> rejections;
  RejectLog sink() {
    return [this](const Rejection& r) { rejections.push_back(r); };
  }
};

TEST(ReceiveGate, GivenInRangeSamplesWhenAcceptedThenReleasedAtOnceInOrder) {
  ReceiveGate gate(config());
  const GateTime now{0.1};
  EXPECT_TRUE(gate.accept(state(1, 9), now).accepted());
  EXPECT_TRUE(gate.accept(state(2, 9), now).accepted());
  EXPECT_TRUE(gate.accept(radar(1, 9), now).accepted());
  EXPECT_TRUE(gate.accept(decision(1, 9), now).accepted());
  EXPECT_EQ(gate.pending(), 4U);
  const Released r = gate.release(now);
  ASSERT_EQ(r.agent_states.size(), 2U);
  EXPECT_EQ(r.agent_states[0].agent_id(), 1U);
  EXPECT_EQ(r.agent_states[1].agent_id(), 2U);
  EXPECT_EQ(r.radar_tracks.size(), 1U);
  EXPECT_EQ(r.group_decisions.size(), 1U);
  EXPECT_EQ(gate.pending(), 0U);
  EXPECT_EQ(gate.rejected_total(), 0U);
  EXPECT_EQ(gate.accepted(TopicId::kAgentState), 2U);
}

TEST(ReceiveGate, GivenNaNWhenAcceptedThenRejectedAsNonFiniteAndNeverReleased) {
  Logged log;
  ReceiveGate gate(config(), log.sink());
  msg::AgentState m = state(1, 1);
  m.v_mps(std::numeric_limits<double>::quiet_NaN());
  const Verdict v = gate.accept(m, {});
  EXPECT_EQ(v.kind, Verdict::Kind::kRejected);
  EXPECT_EQ(v.reason, RejectReason::kNonFinite);
  EXPECT_EQ(gate.rejected(RejectReason::kNonFinite), 1U);
  EXPECT_TRUE(gate.release({}).empty());
  ASSERT_EQ(log.rejections.size(), 1U);
  EXPECT_NE(log.rejections[0].message.find("v_mps"), std::string::npos);

  msg::RadarTrack r = radar(1, 1);
  r.agents()[0].tracks()[0].range_m(std::numeric_limits<double>::infinity());
  EXPECT_EQ(gate.accept(r, {}).reason, RejectReason::kNonFinite);
  msg::GroupDecision d = decision(1, 1);
  d.omega_lim_radps(std::numeric_limits<double>::quiet_NaN());  // +inf is fine, NaN is not
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kNonFinite);
}

TEST(ReceiveGate, GivenUnknownAgentIdWhenAcceptedThenRejected) {
  ReceiveGate gate(config(5));
  EXPECT_EQ(gate.accept(state(6, 1), {}).reason, RejectReason::kUnknownAgent);
  EXPECT_EQ(gate.accept(state(0, 1), {}).reason, RejectReason::kUnknownAgent);
  EXPECT_EQ(gate.accept(radar(42, 1), {}).reason, RejectReason::kUnknownAgent);
  msg::GroupDecision d = decision(1, 1);
  d.members({1, 3, 9});
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kUnknownAgent);
  msg::AgentState s = state(2, 1);
  s.leader_id(77);
  EXPECT_EQ(gate.accept(s, {}).reason, RejectReason::kUnknownAgent);
  EXPECT_EQ(gate.rejected(RejectReason::kUnknownAgent), 5U);
}

TEST(ReceiveGate, GivenTickGoingBackwardsWhenAcceptedThenRejectedPerAgentAndIncarnation) {
  ReceiveGate gate(config());
  EXPECT_TRUE(gate.accept(state(1, 10), {}).accepted());
  EXPECT_EQ(gate.accept(state(1, 9), {}).reason, RejectReason::kTickBackwards);
  EXPECT_EQ(gate.accept(state(1, 10), {}).reason, RejectReason::kTickRepeated);
  EXPECT_TRUE(gate.accept(state(1, 11), {}).accepted());
  // Another agent has its own tick history.
  EXPECT_TRUE(gate.accept(state(2, 3), {}).accepted());
  // A restarted agent (new incarnation) starts over at tick 0.
  EXPECT_TRUE(gate.accept(state(1, 0, /*incarnation=*/2), {}).accepted());
  // Group decisions: backwards rejected, a repeat at the same tick accepted (new leader).
  EXPECT_TRUE(gate.accept(decision(1, 5), {}).accepted());
  EXPECT_TRUE(gate.accept(decision(1, 5), {}).accepted());
  EXPECT_EQ(gate.accept(decision(1, 4), {}).reason, RejectReason::kTickBackwards);
  EXPECT_EQ(gate.accept(radar(1, 4), {}).kind, Verdict::Kind::kAccepted);
  EXPECT_EQ(gate.accept(radar(1, 3), {}).reason, RejectReason::kTickBackwards);
}

TEST(ReceiveGate, GivenAnotherScenarioHashWhenAcceptedThenRejectedNamingBothHashes) {
  Logged log;
  ReceiveGate gate(config(), log.sink());
  msg::AgentState m = state(3, 1);
  m.scenario_hash(kOtherHash);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kScenarioHash);
  ASSERT_EQ(log.rejections.size(), 1U);
  const std::string& text = log.rejections[0].message;
  EXPECT_NE(text.find("fedcba9876543210"), std::string::npos) << text;
  EXPECT_NE(text.find("0123456789abcdef"), std::string::npos) << text;
  EXPECT_NE(text.find("agent 3"), std::string::npos) << text;

  EXPECT_EQ(gate.accept(event(kOtherHash), {}).reason, RejectReason::kScenarioHash);
  EXPECT_EQ(gate.rejected(RejectReason::kScenarioHash), 2U);
  EXPECT_EQ(gate.rejects()[static_cast<std::size_t>(RejectReason::kScenarioHash)], 2U);
}

TEST(ReceiveGate, GivenOutOfRangePhysicsWhenAcceptedThenRejectedPerReason) {
  ReceiveGate gate(config());
  msg::AgentState m = state(1, 1);
  m.v_mps(50.000001);  // > 2 v_max
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kSpeedRange);
  m = state(1, 2);
  m.v_mps(-0.1);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kSpeedRange);
  m = state(1, 3);
  m.gamma_rad(1.6);  // > π/2
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kAngleRange);
  m = state(1, 4);
  m.psi_rad(3.2);  // > π
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kAngleRange);
  m = state(1, 5);
  m.y_m(-1.0e5 - 1.0);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kPositionRange);
  m = state(1, 6);
  m.mode(3);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kEnumRange);
  m = state(1, 7);
  m.version(msg::AGENT_STATE_VERSION + 1);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kVersion);
  // Boundary values are accepted: V = 2 v_max, γ = π/2, ψ = π.
  m = state(1, 8);
  m.v_mps(50.0);
  m.gamma_rad(guidance::kPi / 2.0);
  m.psi_rad(guidance::kPi);
  EXPECT_TRUE(gate.accept(m, {}).accepted());
  EXPECT_EQ(gate.rejected_total(), 7U);
}

TEST(ReceiveGate, GivenMalformedDecisionsAndTracksWhenAcceptedThenRejected) {
  ReceiveGate gate(config());
  msg::GroupDecision d = decision(1, 1);
  d.members({3, 1, 5});  // unsorted
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kBadMembers);
  d = decision(1, 1);
  d.members({3, 5});  // without its leader 1
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kBadMembers);
  d = decision(0, 1);
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kBadValue);
  d = decision(1, 1);
  d.side(2);
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kEnumRange);
  d = decision(1, 1);
  d.publisher_id(9);  // the scenario has agents 1..5
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kUnknownAgent);
  msg::RadarTrack r = radar(2, 1);
  r.agents()[0].tracks()[0].obstacle_id(3);  // scenario has obstacles 1, 2
  EXPECT_EQ(gate.accept(r, {}).reason, RejectReason::kUnknownObstacle);
  r = radar(2, 2);
  r.agents()[0].tracks().resize(msg::RADAR_TRACK_MAX_TRACKS + 1,
                                r.agents()[0].tracks()[0]);  // a peer ignoring the bound
  EXPECT_EQ(gate.accept(r, {}).reason, RejectReason::kTooManyTracks);
  r = radar(2, 3);
  r.agents().resize(msg::RADAR_TRACK_MAX_AGENTS + 1, r.agents()[0]);
  EXPECT_EQ(gate.accept(r, {}).reason, RejectReason::kTooManyTracks);
}

TEST(ReceiveGate, GivenAStateCarryingABadDecisionWhenAcceptedThenTheStateIsRejected) {
  ReceiveGate gate(config());
  msg::AgentState m = state(1, 5);
  m.decisions().push_back(decision(1, 4));
  EXPECT_EQ(gate.accept(m, {}).kind, Verdict::Kind::kAccepted);
  m = state(1, 6);
  m.decisions().push_back(decision(1, 4));  // not of the tick before
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kBadValue);
  m = state(1, 7);
  m.decisions().push_back(decision(1, 6));
  m.decisions()[0].members({3, 5});  // without its leader
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kBadMembers);
  m = state(1, 8);
  m.decisions().push_back(decision(1, 7));
  m.decisions()[0].scenario_hash(kOtherHash);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kBadValue);
  m = state(1, 9);
  m.decisions().push_back(decision(1, 8));
  m.decisions()[0].goal_x_m(std::nan(""));
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kNonFinite);
  m = state(1, 10);
  m.decisions().push_back(decision(1, 9));
  m.decisions()[0].publisher_id(2);  // a state carries only its writer's decisions
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kBadValue);
  EXPECT_EQ(gate.accepted(TopicId::kAgentState), 1U);
}

TEST(ReceiveGate, GivenAFrameWithOneBadAgentThenTheWholeFrameIsRejected) {
  Logged log;
  ReceiveGate gate(config(5), log.sink());
  EXPECT_EQ(gate.accept(frame({1, 9, 3}, 1), {}).reason, RejectReason::kUnknownAgent);
  ASSERT_EQ(log.rejections.size(), 1U);
  EXPECT_NE(log.rejections[0].message.find("agent 9"), std::string::npos);
  msg::RadarTrack r = frame({1, 2, 3}, 1);
  r.agents()[1].tracks()[0].x_m(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(gate.accept(r, {}).reason, RejectReason::kNonFinite);
  EXPECT_EQ(gate.accept(frame({1, 2, 1}, 1), {}).reason, RejectReason::kBadValue);  // twice
  EXPECT_TRUE(gate.release({}).empty());
  // None of the refused frames moved an agent's tick on: the good frame of tick 1 still passes.
  EXPECT_TRUE(gate.accept(frame({1, 2, 3}, 1), {}).accepted());
  EXPECT_EQ(gate.release({}).radar_tracks.size(), 1U);
}

TEST(ReceiveGate, GivenFramesThenTicksGoForwardPerAgent) {
  ReceiveGate gate(config(5));
  // Real time: frames of one tick for different agents (a straggler's frame of its own).
  EXPECT_TRUE(gate.accept(frame({1, 2}, 4), {}).accepted());
  EXPECT_TRUE(gate.accept(frame({3}, 4), {}).accepted());
  // The radar renewing its liveliness: the last frame again.
  EXPECT_EQ(gate.accept(frame({3}, 4), {}).reason, RejectReason::kTickRepeated);
  // A frame going back for one of its agents is refused whole.
  EXPECT_TRUE(gate.accept(frame({1, 2, 3}, 6), {}).accepted());
  EXPECT_EQ(gate.accept(frame({4, 1}, 5), {}).reason, RejectReason::kTickBackwards);
  EXPECT_TRUE(gate.accept(frame({4}, 5), {}).accepted());
}

TEST(ReceiveGate, GivenManyRejectsWhenLoggedThenOnlyTheFirstFewPerReasonAreReported) {
  Logged log;
  GateConfig c = config();
  c.log_first = 3;
  ReceiveGate gate(c, log.sink());
  for (int i = 0; i < 10; ++i) {
    gate.accept(state(99, static_cast<std::uint64_t>(i)), {});
  }
  msg::AgentState m = state(1, 1);
  m.scenario_hash(kOtherHash);
  gate.accept(m, {});
  EXPECT_EQ(gate.rejected(RejectReason::kUnknownAgent), 10U);
  ASSERT_EQ(log.rejections.size(), 4U);  // 3 unknown-agent + 1 hash
  EXPECT_EQ(log.rejections[2].count, 3U);
  EXPECT_EQ(log.rejections[3].reason, RejectReason::kScenarioHash);
}

TEST(ReceiveGate, GivenBadConfigWhenConstructedThenThrows) {
  GateConfig c = config();
  c.agents.clear();
  EXPECT_THROW(ReceiveGate{c}, std::invalid_argument);
  c = config();
  c.agents.push_back(c.agents.front());  // duplicate id
  EXPECT_FALSE(validate(c).empty());
}

// A link whose draw delays agent 1 by 0.05 s, loses agent 2's samples and every odd tick of the
// radar's, and remembers what it was asked.
struct FakeLink {
  std::vector<std::tuple<TopicId, std::uint32_t, std::uint64_t>> asked;
  LinkEmulation emulation() {
    return {[this](TopicId t, std::uint32_t sender, std::uint64_t tick) -> std::optional<double> {
      asked.emplace_back(t, sender, tick);
      if (sender == 2 || (t == TopicId::kRadarTrack && tick % 2 == 1)) {
        return std::nullopt;
      }
      return sender == 1 ? 0.05 : 0.0;
    }};
  }
};

TEST(ReceiveGateLink, GivenADelayWhenReleasedThenDueItsDelayAfterArrival) {
  FakeLink link;
  GateConfig c = config();
  c.link = link.emulation();
  ReceiveGate gate(c);
  ASSERT_TRUE(gate.accept(state(1, 1), {1.00}).accepted());
  ASSERT_TRUE(gate.accept(state(3, 1), {1.01}).accepted());
  EXPECT_EQ(gate.release({1.04}).agent_states.size(), 1U);  // agent 3's, undelayed
  EXPECT_EQ(gate.pending(), 1U);
  const Released r = gate.release({1.05});
  ASSERT_EQ(r.agent_states.size(), 1U);
  EXPECT_EQ(r.agent_states[0].agent_id(), 1U);
}

TEST(ReceiveGateLink, GivenALossWhenAcceptedThenDroppedCountedAndNeverReleased) {
  FakeLink link;
  GateConfig c = config();
  c.link = link.emulation();
  ReceiveGate gate(c);
  EXPECT_EQ(gate.accept(state(2, 5), {}).kind, Verdict::Kind::kDropped);
  EXPECT_EQ(gate.accept(radar(1, 5), {}).kind, Verdict::Kind::kDropped);
  EXPECT_TRUE(gate.accept(radar(1, 6), {}).accepted());
  EXPECT_EQ(gate.dropped(TopicId::kAgentState), 1U);
  EXPECT_EQ(gate.dropped(TopicId::kRadarTrack), 1U);
  EXPECT_EQ(gate.rejected_total(), 0U);
  const Released r = gate.release({100.0});
  EXPECT_TRUE(r.agent_states.empty());
  EXPECT_EQ(r.radar_tracks.size(), 1U);
}

TEST(ReceiveGateLink, GivenTheStartOrALastSampleWhenAcceptedThenTheLinkIsNotAsked) {
  FakeLink link;
  GateConfig c = config();
  c.link = link.emulation();
  ReceiveGate gate(c);
  EXPECT_TRUE(gate.accept(state(2, 0), {}).accepted());  // tick 0: the start's handshake
  msg::AgentState last = state(2, 7);
  last.last_sample(true);
  EXPECT_TRUE(gate.accept(last, {}).accepted());  // the end of the run
  EXPECT_TRUE(link.asked.empty());
  EXPECT_EQ(gate.release({}).agent_states.size(), 2U);
}

TEST(ReceiveGateLink, GivenEachTopicWhenAcceptedThenTheDrawNamesTopicSenderAndTick) {
  FakeLink link;
  GateConfig c = config();
  c.link = link.emulation();
  ReceiveGate gate(c);
  gate.accept(state(3, 4), {});
  gate.accept(radar(1, 4), {});
  gate.accept(decision(2, 4), {});  // sender: its leader (1), not the group id
  using A = std::tuple<TopicId, std::uint32_t, std::uint64_t>;
  EXPECT_EQ(link.asked,
            (std::vector<A>{A{TopicId::kAgentState, 3, 4}, A{TopicId::kRadarTrack, 0, 4},
                            A{TopicId::kGroupDecision, 1, 4}}));
}

// Every real-number field the wire list names is checked: a NaN in any of them is rejected as
// non-finite (kAny fields excepted: they may carry NaN for "none"). RealFields.* in wire_test
// shows that the lists name every double of the IDL.
template <class Msg>
void expect_nan_rejected_in_every_field(const Msg& valid, const GateConfig& c) {
  for (const RealField<Msg>& f : real_fields<Msg>()) {
    ReceiveGate gate(c);
    Msg m = valid;
    f.set(m, std::numeric_limits<double>::quiet_NaN());
    const Verdict v = gate.accept(m, {});
    if (f.check == RealCheck::kAny) {
      EXPECT_TRUE(v.accepted()) << f.name;
    } else {
      EXPECT_EQ(v.reason, RejectReason::kNonFinite) << f.name;
    }
  }
}

TEST(ReceiveGate, GivenNaNInAnyListedFieldWhenAcceptedThenRejectedAsNonFinite) {
  const GateConfig c = config();
  ASSERT_TRUE(ReceiveGate(c).accept(state(1, 1), {}).accepted());
  expect_nan_rejected_in_every_field(state(1, 1), c);
  expect_nan_rejected_in_every_field(event(), c);
  GroupDecisionValues d;
  d.scenario_hash = kOurHash;
  d.group.id = 1;
  d.group.leader = 1;
  d.group.members = {1, 2};
  d.publisher = 1;
  msg::GroupDecision gd;
  ASSERT_TRUE(to_msg(d, gd));
  ASSERT_TRUE(ReceiveGate(c).accept(gd, {}).accepted());
  expect_nan_rejected_in_every_field(gd, c);
}

// ---- Who may say what, and what is physically possible ---------------------------------------

// Writer GUIDs as transport::guid_string prints them: participant prefix | entity.
constexpr const char* kAgent1 = "01.0f.00.00.00.00.00.01.00.00.00.01|0.0.1.3";
constexpr const char* kAgent2 = "01.0f.00.00.00.00.00.02.00.00.00.01|0.0.1.3";
constexpr const char* kAgent2Decisions = "01.0f.00.00.00.00.00.02.00.00.00.01|0.0.3.3";
constexpr const char* kRogue = "01.0f.00.00.00.00.00.99.00.00.00.01|0.0.1.3";
constexpr const char* kRestarted = "01.0f.00.00.00.00.00.12.00.00.00.01|0.0.1.3";
constexpr const char* kRadar = "01.0f.00.00.00.00.00.50.00.00.00.01|0.0.2.3";

GateConfig physical_config() {
  GateConfig c = config();
  c.dt_s = 0.01;
  return c;
}

TEST(ReceiveGateWriters,
     GivenACopiedStateFromAnotherParticipantWhenAcceptedThenForeignAndHarmless) {
  // The forgery of issue 15: agent 1's sample copied (its incarnation too), one tick later, 400 m
  // off, from the rogue's own participant. Rejected, and the real agent's next tick still in order.
  ReceiveGate gate(physical_config());
  ASSERT_TRUE(gate.accept(state(1, 10), {}, kAgent1).accepted());
  msg::AgentState forged = state(1, 11);
  forged.x_m(forged.x_m() + 400.0);
  Verdict v = gate.accept(forged, {}, kRogue);
  EXPECT_EQ(v.kind, Verdict::Kind::kRejected);
  EXPECT_EQ(v.reason, RejectReason::kForeignWriter);
  msg::AgentState future = state(1, 12);  // the "tick k+2" forgery
  EXPECT_EQ(gate.accept(future, {}, kRogue).reason, RejectReason::kForeignWriter);
  msg::AgentState last = state(1, 11);  // a forged last sample
  last.last_sample(true);
  EXPECT_EQ(gate.accept(last, {}, kRogue).reason, RejectReason::kForeignWriter);
  EXPECT_TRUE(gate.accept(state(1, 11), {}, kAgent1).accepted()) << "its tick log was untouched";
  EXPECT_EQ(gate.rejected(RejectReason::kForeignWriter), 3U);
  EXPECT_EQ(gate.rejected(RejectReason::kTickBackwards), 0U);
}

TEST(ReceiveGateWriters, GivenAgent2sParticipantWhenItSpeaksForAgent3ThenForeign) {
  ReceiveGate gate(physical_config());
  ASSERT_TRUE(gate.accept(state(2, 5), {}, kAgent2).accepted());
  EXPECT_EQ(gate.accept(state(3, 5), {}, kAgent2).reason, RejectReason::kForeignWriter);
  // Another writer of the same participant (its decisions) is the same speaker.
  msg::AgentState other_entity = state(3, 6);
  EXPECT_EQ(gate.accept(other_entity, {}, kAgent2Decisions).reason, RejectReason::kForeignWriter);
  // Agent 3 itself is still free to speak first, from a participant of its own.
  EXPECT_TRUE(gate.accept(state(3, 5), {}, kAgent1).accepted());
  EXPECT_EQ(gate.accept(state(1, 5), {}, kAgent1).reason, RejectReason::kForeignWriter)
      << "that participant speaks for agent 3 now";
}

TEST(ReceiveGateWriters, GivenARestartedAgentWhenItAskedAndTheOldWriterIsLostThenItTakesOver) {
  ReceiveGate g(physical_config());
  ASSERT_TRUE(g.accept(state(3, 100, 1), {}, kAgent2).accepted());  // kAgent2 speaks for 3 here
  msg::AgentState request = state(3, 0, 7);  // the restarted process: a new incarnation
  request.rejoin_request(true);
  request.x_m(0.0);  // its initial state: far from the last one, and no continuity for a request
  EXPECT_TRUE(g.accept(request, {}, kRestarted).accepted()) << "heard, so that it is answered";
  // Its first state at the rejoin tick, before this receiver saw the old writer's lease expire:
  // held, then admitted when it does.
  const Verdict held = g.accept(state(3, 103, 7), {}, kRestarted);
  EXPECT_EQ(held.kind, Verdict::Kind::kHeld);
  EXPECT_EQ(g.release({}).agent_states.size(), 2U);  // the old one and the request
  EXPECT_EQ(g.on_writer_lost(kRogue, {}), 0U) << "not the agent's writer";
  EXPECT_EQ(g.on_writer_lost(kAgent2, {}), 1U);
  const Released r = g.release({});
  ASSERT_EQ(r.agent_states.size(), 1U);
  EXPECT_EQ(r.agent_states[0].tick(), 103U);
  EXPECT_TRUE(g.accept(state(3, 104, 7), {}, kRestarted).accepted());
  EXPECT_EQ(g.accept(state(3, 105, 1), {}, kAgent2).reason, RejectReason::kForeignWriter)
      << "the dead predecessor's late samples";
}

TEST(ReceiveGateWriters, GivenALostAgentWhenAParticipantThatNeverAskedSpeaksThenForeign) {
  ReceiveGate gate(physical_config());
  ASSERT_TRUE(gate.accept(state(3, 100), {}, kAgent2).accepted());
  EXPECT_EQ(gate.on_writer_lost(kAgent2, {}), 0U);
  EXPECT_EQ(gate.accept(state(3, 101), {}, kRogue).reason, RejectReason::kForeignWriter);
  // Its own participant may come back (a frozen agent resumed, a false loss).
  EXPECT_TRUE(gate.accept(state(3, 101), {}, kAgent2).accepted());
  // One that asked while the agent was lost takes over at its first state.
  ASSERT_EQ(gate.on_writer_lost(kAgent2, {}), 0U);
  msg::AgentState request = state(3, 0, 7);
  request.rejoin_request(true);
  ASSERT_TRUE(gate.accept(request, {}, kRestarted).accepted());
  EXPECT_TRUE(gate.accept(state(3, 104, 7), {}, kRestarted).accepted());
  EXPECT_EQ(gate.accept(state(3, 105), {}, kAgent2).reason, RejectReason::kForeignWriter);
}

TEST(ReceiveGateWriters, GivenDecisionsEventsAndTracksThenOnlyFromTheirRightfulParticipants) {
  ReceiveGate gate(config());
  ASSERT_TRUE(gate.accept(state(1, 9), {}, kAgent1).accepted());
  ASSERT_TRUE(gate.accept(state(2, 9), {}, kAgent2).accepted());
  EXPECT_TRUE(gate.accept(decision(1, 9), {}, kAgent1).accepted());  // publisher 1
  EXPECT_EQ(gate.accept(decision(2, 9), {}, kAgent2Decisions).reason,
            RejectReason::kForeignWriter);  // agent 2's participant, publisher 1
  EXPECT_EQ(gate.accept(decision(3, 9), {}, kRogue).reason, RejectReason::kForeignWriter);
  msg::Event e;
  sim::EventRecord rec;
  ASSERT_TRUE(to_msg(rec, kOurHash, "agent 2", 0, e));
  EXPECT_TRUE(gate.accept(e, {}, kAgent2).accepted());
  EXPECT_EQ(gate.accept(e, {}, kAgent1).reason, RejectReason::kForeignWriter);
  EXPECT_EQ(gate.accept(e, {}, kRogue).reason, RejectReason::kForeignWriter);
  EXPECT_EQ(gate.accept(radar(1, 9), {}, kAgent1).reason, RejectReason::kForeignWriter)
      << "an agent publishes no tracks";
  EXPECT_TRUE(gate.accept(radar(1, 9), {}, kRadar).accepted()) << "the first to send tracks";
  EXPECT_EQ(gate.accept(radar(1, 10), {}, kRogue).reason, RejectReason::kForeignWriter);
  EXPECT_TRUE(gate.accept(radar(1, 10), {}, kRadar).accepted());
  EXPECT_EQ(gate.accept(state(4, 9), {}, kRadar).reason, RejectReason::kForeignWriter)
      << "the radar speaks for no agent";
}

// The port plan: agent k's participant has RTPS id 1 + k, the radar's 1, in bytes 8..11 of the
// GUID prefix (little endian).
TEST(ReceiveGateWriters, GivenThePortPlanThenOnlyTheAgentsOwnParticipantIdSpeaksForIt) {
  GateConfig c = config();
  c.agent_participant_id = [](std::uint32_t agent) { return 1 + agent; };
  c.radar_participant_id = 1;
  ReceiveGate gate(c);
  constexpr const char* kId3 = "01.0f.aa.bb.cc.dd.ee.ff.03.00.00.00|0.0.1.3";  // agent 2's
  constexpr const char* kId7 = "01.0f.aa.bb.cc.dd.ee.99.07.00.00.00|0.0.1.3";  // a forger's
  constexpr const char* kId1 = "01.0f.aa.bb.cc.dd.ee.ff.01.00.00.00|0.0.2.3";  // the radar's
  constexpr const char* kId259 = "01.0f.aa.bb.cc.dd.ee.ff.03.01.00.00|0.0.1.3";
  // The forger speaks first for agent 2 (it copied the sample before agent 2's own reached this
  // reader): still refused, and agent 2's own participant is not locked out.
  const Verdict first = gate.accept(state(2, 1), {}, kId7);
  EXPECT_EQ(first.reason, RejectReason::kForeignWriter);
  EXPECT_TRUE(gate.accept(state(2, 0), {}, kId3).accepted());
  EXPECT_EQ(gate.accept(state(2, 1), {}, kId259).reason, RejectReason::kForeignWriter)
      << "id 259 is not 3";
  EXPECT_EQ(gate.accept(state(2, 1), {}, "not a guid").reason, RejectReason::kForeignWriter);
  EXPECT_TRUE(gate.accept(radar(1, 0), {}, kId1).accepted());
  EXPECT_EQ(gate.accept(radar(1, 1), {}, kId3).reason, RejectReason::kForeignWriter);
  EXPECT_EQ(gate.accept(decision(1, 0), {}, kId3).reason, RejectReason::kForeignWriter)
      << "publisher 1's participant is id 2";
}

// A forgery that comes after the agent's own later states (skein inject --forge copies a state
// as the next tick, and may lag): refused as foreign_writer, its participant being another's,
// not as tick_backwards, which says the agent's own writer went back. Its decision likewise.
TEST(ReceiveGateWriters, GivenTheAgentAheadWhenALateForgeryComesThenForeignNotBackwards) {
  GateConfig c = config();
  c.agent_participant_id = [](std::uint32_t agent) { return 1 + agent; };
  ReceiveGate gate(c);
  constexpr const char* kId2 = "01.0f.aa.bb.cc.dd.ee.ff.02.00.00.00|0.0.1.3";  // agent 1's
  constexpr const char* kId3 = "01.0f.aa.bb.cc.dd.ee.ff.03.00.00.00|0.0.1.3";  // agent 2's
  constexpr const char* kId7 = "01.0f.aa.bb.cc.dd.ee.99.07.00.00.00|0.0.1.3";  // a forger's
  ASSERT_TRUE(gate.accept(state(2, 9), {}, kId3).accepted());
  EXPECT_EQ(gate.accept(state(2, 8), {}, kId7).reason, RejectReason::kForeignWriter);
  ASSERT_TRUE(gate.accept(state(1, 9), {}, kId2).accepted());
  ASSERT_TRUE(gate.accept(decision(1, 9), {}, kId2).accepted());  // publisher 1
  EXPECT_EQ(gate.accept(decision(1, 8), {}, kId7).reason, RejectReason::kForeignWriter);
  EXPECT_EQ(gate.rejected(RejectReason::kTickBackwards), 0U);
  EXPECT_EQ(gate.accept(state(2, 8), {}, kId3).reason, RejectReason::kTickBackwards)
      << "the agent's own participant going back";
}

// With DDS Security the first 47 bits of the prefix name the certificate (PKI-DH), the participant
// id is hashed away: the identity rule replaces the port plan's, which must not apply any more.
TEST(ReceiveGateWriters,
     GivenIdentitiesThenOnlyTheAuthenticatedAgentSpeaksForItAndThePortPlanIsOff) {
  GateConfig c = config();
  c.agent_participant_id = [](std::uint32_t agent) { return 1 + agent; };
  c.radar_participant_id = 1;
  c.agent_identity[2] = {0x9a, 0x11, 0x22, 0x33, 0x44, 0x55};
  c.agent_identity[3] = {0x81, 0x01, 0x02, 0x03, 0x04, 0x06};
  c.radar_identity = GateConfig::IdentityBits{0xc0, 0xee, 0xee, 0xee, 0xee, 0xee};
  Logged log;
  ReceiveGate gate(c, log.sink());
  // agent-2's certificate, any participant id (here not the port plan's 3), any candidate bytes.
  constexpr const char* kAgent2Cert = "9a.11.22.33.44.55.de.ad.be.ef.07.00|0.0.1.3";
  constexpr const char* kAgent2Other = "9a.11.22.33.44.54.00.00.00.00.00.00|0.0.1.3";  // bit 48
  constexpr const char* kAgent3Cert = "81.01.02.03.04.06.12.34.56.78.9a.bc|0.0.1.3";
  constexpr const char* kRadarCert = "c0.ee.ee.ee.ee.ee.01.02.03.04.05.06|0.0.2.3";
  constexpr const char* kPortPlan3 =
      "01.0f.aa.bb.cc.dd.ee.ff.03.00.00.00|0.0.1.3";  // id 3, no cert
  EXPECT_TRUE(gate.accept(state(2, 0), {}, kAgent2Cert).accepted());
  const Verdict forged = gate.accept(state(3, 0), {}, kAgent2Cert);
  EXPECT_EQ(forged.reason, RejectReason::kForeignWriter) << "agent 2 speaking for agent 3";
  ASSERT_FALSE(log.rejections.empty());
  EXPECT_NE(log.rejections.back().message.find("is not authenticated as agent 3"),
            std::string::npos)
      << log.rejections.back().message;
  EXPECT_TRUE(gate.accept(state(3, 0), {}, kAgent3Cert).accepted());
  EXPECT_EQ(gate.accept(state(2, 1), {}, kPortPlan3).reason, RejectReason::kForeignWriter)
      << "the port plan's id says nothing with security";
  EXPECT_EQ(gate.accept(state(2, 1), {}, kAgent2Other).reason, RejectReason::kForeignWriter)
      << "a second participant with agent-2's identity: agent 2 is bound to the first";
  ReceiveGate fresh(c);
  EXPECT_TRUE(fresh.accept(state(2, 0), {}, kAgent2Other).accepted())
      << "PKI-DH authenticates 47 bits: the 48th is the candidate's";
  EXPECT_EQ(gate.accept(state(4, 0), {}, kAgent3Cert).reason, RejectReason::kForeignWriter)
      << "an agent without an identity";
  EXPECT_TRUE(gate.accept(radar(1, 0), {}, kRadarCert).accepted());
  EXPECT_EQ(gate.accept(radar(1, 1), {}, kAgent2Cert).reason, RejectReason::kForeignWriter);
  EXPECT_EQ(gate.accept(decision(3, 0), {}, kAgent2Cert).reason, RejectReason::kForeignWriter);
}

// Whose a writer is, without a sample of it (a writer a reader matched, never heard, and saw go
// away): the agent of its participant's port-plan id, or with security of its identity.
TEST(ReceiveGateWriters, GivenAWritersGuidThenItsOwnerByThePortPlanOrTheIdentity) {
  GateConfig c = config();
  EXPECT_EQ(ReceiveGate(c).agent_of(kAgent1), std::nullopt) << "nothing configured to tell";
  c.agent_participant_id = [](std::uint32_t agent) { return 1 + agent; };
  c.radar_participant_id = 1;
  const ReceiveGate plain(c);
  EXPECT_EQ(plain.agent_of("01.0f.aa.bb.cc.dd.ee.ff.03.00.00.00|0.0.1.3"), 2U);
  EXPECT_EQ(plain.agent_of("01.0f.aa.bb.cc.dd.ee.77.04.00.00.00|0.0.3.3"), 3U) << "any entity";
  EXPECT_EQ(plain.agent_of("01.0f.aa.bb.cc.dd.ee.ff.01.00.00.00|0.0.2.3"), std::nullopt)
      << "the radar's";
  EXPECT_EQ(plain.agent_of("01.0f.aa.bb.cc.dd.ee.ff.63.00.00.00|0.0.1.3"), std::nullopt)
      << "id 99: no agent of the scenario";
  EXPECT_EQ(plain.agent_of("not a guid"), std::nullopt);
  c.agent_identity[2] = {0x9a, 0x11, 0x22, 0x33, 0x44, 0x55};
  const ReceiveGate secure(c);
  EXPECT_EQ(secure.agent_of("9a.11.22.33.44.55.de.ad.be.ef.07.00|0.0.1.3"), 2U);
  EXPECT_EQ(secure.agent_of("01.0f.aa.bb.cc.dd.ee.ff.03.00.00.00|0.0.1.3"), std::nullopt)
      << "the port plan's id says nothing with security";
}

TEST(ReceiveGatePhysics, GivenATeleportWhenAcceptedThenDiscontinuousAndTheLastFixKept) {
  ReceiveGate gate(physical_config());  // v_max 25 m/s, dt 0.01 s: 0.5 m per tick, + 1 m
  ASSERT_TRUE(gate.accept(state(1, 10), {}).accepted());
  msg::AgentState jump = state(1, 11);
  jump.x_m(jump.x_m() + 400.0);
  EXPECT_EQ(gate.accept(jump, {}).reason, RejectReason::kDiscontinuous);
  msg::AgentState edge = state(1, 11);
  edge.x_m(edge.x_m() + 1.49);  // within 2 v_max dt + the slack
  EXPECT_TRUE(gate.accept(edge, {}).accepted());
  msg::AgentState far = state(1, 111);  // 100 ticks later: 50 m + 1 m reachable
  far.x_m(edge.x_m() + 50.9);
  EXPECT_TRUE(gate.accept(far, {}).accepted());
  msg::AgentState beyond = state(1, 112);
  beyond.x_m(far.x_m() + 1.6);
  EXPECT_EQ(gate.accept(beyond, {}).reason, RejectReason::kDiscontinuous);
  msg::AgentState request = state(1, 112);  // a rejoin request is exempt (a restart's start)
  request.x_m(0.0);
  request.rejoin_request(true);
  request.incarnation(2);
  EXPECT_TRUE(gate.accept(request, {}).accepted());
}

TEST(ReceiveGatePhysics, GivenATimeThatIsNotTickTimesDtThenTimeMismatch) {
  ReceiveGate gate(physical_config());
  msg::AgentState m = state(1, 10);
  m.t_s(0.2);
  EXPECT_EQ(gate.accept(m, {}).reason, RejectReason::kTimeMismatch);
  msg::GroupDecision d = decision(1, 10);
  d.t_s(5.0);
  EXPECT_EQ(gate.accept(d, {}).reason, RejectReason::kTimeMismatch);
  EXPECT_TRUE(gate.accept(state(1, 10), {}).accepted());
}

TEST(ReceiveGatePhysics, GivenATickTooFarAheadInLockstepThenHeldUntilTheReceiverIsClose) {
  ReceiveGate gate(physical_config());  // max_ticks_ahead 3, hold_ahead (lockstep)
  EXPECT_TRUE(gate.accept(state(1, 13), {0.0, 10}).accepted());
  const Verdict v = gate.accept(state(2, 14), {0.0, 10});
  EXPECT_EQ(v.kind, Verdict::Kind::kAhead);
  EXPECT_EQ(gate.held_ahead(), 1U);
  Released r = gate.release({0.0, 10});
  ASSERT_EQ(r.agent_states.size(), 1U) << "agent 1's only: agent 2's is not used yet";
  EXPECT_EQ(r.agent_states[0].agent_id(), 1U);
  r = gate.release({0.0, 11});  // the receiver got there: checked again, admitted
  ASSERT_EQ(r.agent_states.size(), 1U);
  EXPECT_EQ(r.agent_states[0].tick(), 14U);
  EXPECT_EQ(gate.held_ahead(), 0U);
  EXPECT_TRUE(gate.accept(state(3, 14), {0.0, std::nullopt}).accepted()) << "no tick: unchecked";
  EXPECT_EQ(gate.accept(radar(1, 20), {0.0, 10}).reason, RejectReason::kTickAhead);
}

TEST(ReceiveGatePhysics, GivenATickTooFarAheadInRealTimeThenRejected) {
  ReceiveGate gate(physical_config());
  gate.set_ahead_policy(100, /*hold=*/false);
  EXPECT_TRUE(gate.accept(state(3, 110), {0.0, 10}).accepted());
  EXPECT_EQ(gate.accept(state(2, 111), {0.0, 10}).reason, RejectReason::kTickAhead);
  EXPECT_EQ(gate.held_ahead(), 0U);
}

TEST(ReceiveGatePhysics, GivenAPublishTimeFarAheadOfTheReceiversClockThenClockAhead) {
  ReceiveGate gate(physical_config());
  const std::int64_t now_ns = 1'700'000'000'000'000'000;
  msg::AgentState m = state(1, 10);
  m.publish_time_ns(now_ns + kMaxClockAheadNs + 1);
  EXPECT_EQ(gate.accept(m, {0.0, std::nullopt, now_ns}).reason, RejectReason::kClockAhead);
  m.publish_time_ns(now_ns + 1'000'000);
  EXPECT_TRUE(gate.accept(m, {0.0, std::nullopt, now_ns}).accepted());
}

TEST(ReceiveGate, EveryReasonHasItsOwnName) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    names.insert(to_string(static_cast<RejectReason>(i)));
  }
  EXPECT_EQ(names.size(), kRejectReasonCount);
  EXPECT_EQ(names.count("unknown"), 0U);
  EXPECT_STREQ(to_string(RejectReason::kForeignWriter), "foreign_writer");
}

}  // namespace
}  // namespace skein::transport

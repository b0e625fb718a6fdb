// The wire mapping, through CDR and back, with no network: every double bit-exact; and the
// real-number field lists checked against the .idl files.
#include "skein/transport/wire.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "cdr_roundtrip.hpp"

#include "skein/membership/decision_check.hpp"

namespace skein::transport {
namespace {

using test::cdr_roundtrip;

// Awkward doubles: not representable in float, signed zero, subnormal, extremes.
constexpr double kA = 0.1 + 0.2;                                // 0.30000000000000004
const double kB = std::nextafter(1.0, 2.0);                     // 1 + ulp
const double kSub = std::numeric_limits<double>::denorm_min();  // subnormal
const double kNegZero = -0.0;
const double kBig = 1.0e300;
const double kPi = 3.14159265358979311599796346854;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

#define EXPECT_BITS(a, b) EXPECT_TRUE(same_bits((a), (b))) << #a << " = " << (a) << " vs " << (b)

membership::PeerState sample_peer_state() {
  membership::PeerState v;
  v.id = 7;
  v.tick = 123456789012ULL;
  v.t = kA * 1000.0;
  v.incarnation = 0x0123456789abcdefULL;
  v.state.p_W = Eigen::Vector3d(kA, -kB, kSub);
  v.state.V = 19.999999999999996;
  v.state.gamma = kNegZero;
  v.state.psi = -kPi;
  v.arrived = true;
  v.final = true;
  v.command.V_c = kB * 20.0;
  v.command.gamma_c = 1e-17;
  v.command.psi_c = std::nextafter(kPi, 0.0);
  v.omega_cmd = -0.35000000000000003;
  v.mode = guidance::GroupMode::kAvoid;
  v.group = 3;
  v.leader = 2;
  v.group_epoch = 4;
  v.zeta = true;
  v.event_count = 6;
  v.dg.obstacle = 2;
  v.dg.omega_left = 0.123456789012345678;
  v.dg.omega_right = -kBig * 1e-300;
  v.dg.valid = true;
  v.publish_ns = 1734080000123456789LL;
  v.timing.state_age_us = {1, 2, 4000000000U};
  v.timing.track_age_us = 17;
  v.timing.stale_states = 2;
  v.timing.lateness_us = -5;
  v.timing.deadline_missed = true;
  v.timing.decision_mismatches = 9;
  v.gate_rejects = {0, 3, 0, 0, 1};
  v.rejoin_request = true;
  v.rejoin_agent = 4;
  v.rejoin_tick = 77;
  v.rejoin_group = 8;
  v.rejoin_state.p_W = Eigen::Vector3d(-kA, kB, 100.0);
  v.rejoin_state.V = 18.000000000000004;
  v.rejoin_state.gamma = 1e-300;
  v.rejoin_state.psi = kPi;
  v.rejoin_arrived = true;
  guidance::Group d;  // the fields a decision carries (membership::decision_fields)
  d.id = 9;
  d.epoch = 3;
  d.leader = 7;
  d.members = {2, 7};
  d.mode = guidance::GroupMode::kAvoid;
  d.side = guidance::Side::kRight;
  d.commanding = 2;
  d.obstacle = 1;
  d.omega_lim = std::numeric_limits<double>::infinity();
  d.goal_W = Eigen::Vector3d(kA, kB, -kSub);
  v.decisions = {d, d};
  v.decisions[1].id = 10;
  v.decisions[1].leader = 2;
  v.decisions[1].members = {2};
  return v;
}

void expect_equal(const membership::PeerState& a, const membership::PeerState& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_BITS(a.t, b.t);
  EXPECT_EQ(a.incarnation, b.incarnation);
  for (int i = 0; i < 3; ++i) {
    EXPECT_BITS(a.state.p_W[i], b.state.p_W[i]);
    EXPECT_BITS(a.rejoin_state.p_W[i], b.rejoin_state.p_W[i]);
  }
  EXPECT_BITS(a.state.V, b.state.V);
  EXPECT_BITS(a.state.gamma, b.state.gamma);
  EXPECT_BITS(a.state.psi, b.state.psi);
  EXPECT_EQ(a.arrived, b.arrived);
  EXPECT_EQ(a.final, b.final);
  EXPECT_BITS(a.command.V_c, b.command.V_c);
  EXPECT_BITS(a.command.gamma_c, b.command.gamma_c);
  EXPECT_BITS(a.command.psi_c, b.command.psi_c);
  EXPECT_BITS(a.omega_cmd, b.omega_cmd);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.leader, b.leader);
  EXPECT_EQ(a.group_epoch, b.group_epoch);
  EXPECT_EQ(a.zeta, b.zeta);
  EXPECT_EQ(a.event_count, b.event_count);
  EXPECT_EQ(a.dg.obstacle, b.dg.obstacle);
  EXPECT_EQ(a.dg.valid, b.dg.valid);
  EXPECT_BITS(a.dg.omega_left, b.dg.omega_left);
  EXPECT_BITS(a.dg.omega_right, b.dg.omega_right);
  EXPECT_EQ(a.publish_ns, b.publish_ns);
  EXPECT_EQ(a.timing.state_age_us, b.timing.state_age_us);
  EXPECT_EQ(a.timing.track_age_us, b.timing.track_age_us);
  EXPECT_EQ(a.timing.stale_states, b.timing.stale_states);
  EXPECT_EQ(a.timing.lateness_us, b.timing.lateness_us);
  EXPECT_EQ(a.timing.deadline_missed, b.timing.deadline_missed);
  EXPECT_EQ(a.timing.decision_mismatches, b.timing.decision_mismatches);
  EXPECT_EQ(a.gate_rejects, b.gate_rejects);
  EXPECT_EQ(a.rejoin_request, b.rejoin_request);
  EXPECT_EQ(a.rejoin_agent, b.rejoin_agent);
  EXPECT_EQ(a.rejoin_tick, b.rejoin_tick);
  EXPECT_EQ(a.rejoin_group, b.rejoin_group);
  EXPECT_BITS(a.rejoin_state.V, b.rejoin_state.V);
  EXPECT_BITS(a.rejoin_state.gamma, b.rejoin_state.gamma);
  EXPECT_BITS(a.rejoin_state.psi, b.rejoin_state.psi);
  EXPECT_EQ(a.rejoin_arrived, b.rejoin_arrived);
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  for (std::size_t i = 0; i < a.decisions.size(); ++i) {
    const guidance::Group& x = a.decisions[i];
    const guidance::Group& y = b.decisions[i];
    EXPECT_EQ(membership::key_of(x), membership::key_of(y)) << "decision " << i;
    EXPECT_BITS(x.omega_lim, y.omega_lim);
    for (int j = 0; j < 3; ++j) {
      EXPECT_BITS(x.goal_W[j], y.goal_W[j]);
    }
  }
}

TEST(ScenarioHash, GivenSixteenHexDigitsWhenParsedAndFormattedThenRoundTrips) {
  EXPECT_EQ(parse_scenario_hash("0123456789abcdef"), 0x0123456789abcdefULL);
  EXPECT_EQ(parse_scenario_hash("FEDCBA9876543210"), 0xfedcba9876543210ULL);
  EXPECT_EQ(format_scenario_hash(0x0123456789abcdefULL), "0123456789abcdef");
  EXPECT_EQ(format_scenario_hash(0), "0000000000000000");
  EXPECT_EQ(format_scenario_hash(*parse_scenario_hash("ffffffffffffffff")), "ffffffffffffffff");
}

TEST(ScenarioHash, GivenMalformedTextWhenParsedThenNullopt) {
  EXPECT_FALSE(parse_scenario_hash(""));
  EXPECT_FALSE(parse_scenario_hash("0123456789abcde"));    // 15 digits
  EXPECT_FALSE(parse_scenario_hash("0123456789abcdef0"));  // 17 digits
  EXPECT_FALSE(parse_scenario_hash("0123456789abcdeg"));
  EXPECT_FALSE(parse_scenario_hash("0x23456789abcdef"));
}

TEST(AgentStateWire, GivenEveryFieldSetWhenSentThroughCdrThenEveryFieldIsBitExact) {
  const membership::PeerState in = sample_peer_state();
  const msg::AgentState m = to_msg(in, 0xfedcba9876543210ULL);
  EXPECT_EQ(m.version(), msg::AGENT_STATE_VERSION);
  EXPECT_EQ(m.agent_id(), 7U);
  EXPECT_EQ(m.scenario_hash(), 0xfedcba9876543210ULL);
  const std::optional<msg::AgentState> wire = cdr_roundtrip(m);
  ASSERT_TRUE(wire.has_value());
  EXPECT_TRUE(*wire == m);
  expect_equal(in, from_msg(*wire));
  // And the other way: a message mapped in and out again is the same message (a wire field that
  // the mapping forgot would come back at its default).
  EXPECT_TRUE(to_msg(from_msg(*wire), 0xfedcba9876543210ULL) == m);
}

TEST(AgentStateWire, GivenDecisionsWhenSentThenEachIsTheSampleTicksPredecessorsAndOfThisScenario) {
  const msg::AgentState m = to_msg(sample_peer_state(), 0xfedcba9876543210ULL);
  ASSERT_EQ(m.decisions().size(), 2U);
  for (const msg::GroupDecision& d : m.decisions()) {
    EXPECT_EQ(d.tick() + 1, m.tick());
    EXPECT_EQ(d.version(), msg::GROUP_DECISION_VERSION);
    EXPECT_EQ(d.scenario_hash(), m.scenario_hash());
  }
  // What skein sim hands a core (decision_fields) is what a lockstep core gets over the wire.
  guidance::Group full = sample_peer_state().decisions[0];
  full.zeta_seen = true;
  full.mode_since = 3.5;
  full.latched_side = true;
  full.cruise_limit = 0.2;
  full.track_time = 2.0;
  membership::PeerState p = sample_peer_state();
  p.decisions = {membership::decision_fields(full)};
  const guidance::Group back = from_msg(to_msg(p, 1)).decisions.at(0);
  EXPECT_EQ(back.zeta_seen, guidance::Group{}.zeta_seen);
  EXPECT_EQ(back.mode_since, guidance::Group{}.mode_since);
  EXPECT_EQ(back.latched_side, guidance::Group{}.latched_side);
  EXPECT_EQ(back.cruise_limit, guidance::Group{}.cruise_limit);
  EXPECT_EQ(back.track_time, guidance::Group{}.track_time);
  EXPECT_EQ(membership::key_of(back), membership::key_of(full));
  p.decisions.assign(msg::AGENT_STATE_MAX_DECISIONS + 1, full);
  EXPECT_THROW((void)to_msg(p, 1), std::length_error);
}

TEST(AgentStateWire, GivenInvalidDgCommandsWhenConvertedThenWireCarriesNoObstacleAndNoNaN) {
  membership::PeerState in = sample_peer_state();
  in.dg.valid = false;
  in.dg.omega_left = std::numeric_limits<double>::quiet_NaN();
  const msg::AgentState m = to_msg(in, 1);
  EXPECT_EQ(m.dg_obstacle_id(), guidance::kNoObstacle);
  EXPECT_EQ(m.dg_omega_left_radps(), 0.0);
  EXPECT_EQ(m.dg_omega_right_radps(), 0.0);
  EXPECT_FALSE(from_msg(m).dg.valid);
}

TEST(AgentStateWire, GivenMoreAgesThanTheBoundWhenConvertedThenCut) {
  membership::PeerState in = sample_peer_state();
  in.timing.state_age_us.assign(msg::AGENT_STATE_MAX_PEERS + 3, 5);
  EXPECT_EQ(to_msg(in, 1).state_age_us().size(), msg::AGENT_STATE_MAX_PEERS);
  EXPECT_TRUE(cdr_roundtrip(to_msg(in, 1)).has_value());
}

TEST(RadarTrackConvert, GivenAFrameOfTwoAgentsWhenSentThroughCdrThenBitExact) {
  RadarTrackValues in;
  in.tick = 42;
  in.t = kA;
  in.scenario_hash = 0xabcULL;
  in.incarnation = 99;
  for (guidance::AgentId id : {5U, 2U}) {
    guidance::TrackSet set;
    set.agent_id = id;
    for (int i = 0; i < 3; ++i) {
      guidance::ObstacleTrack t;
      t.obstacle_id = static_cast<guidance::ObstacleId>(i + 1);
      t.p_W = Eigen::Vector3d(kA * i * static_cast<double>(id), -kB, kSub);
      t.v_W = Eigen::Vector3d(kNegZero, kBig, -kA);
      t.safety_radius = 40.000000000000007;
      t.range = 299.99999999999994 + static_cast<double>(id);
      t.zeta = (static_cast<guidance::AgentId>(i) + id) % 2 == 0;
      set.tracks.push_back(t);
    }
    in.agents.push_back(set);
  }
  in.publish_time_ns = -1;
  msg::RadarTrack m;
  ASSERT_TRUE(to_msg(in, m));
  const std::optional<msg::RadarTrack> wire = cdr_roundtrip(m);
  ASSERT_TRUE(wire.has_value());
  const RadarTrackValues out = from_msg(*wire);
  EXPECT_EQ(out.tick, in.tick);
  EXPECT_BITS(out.t, in.t);
  EXPECT_EQ(out.scenario_hash, in.scenario_hash);
  EXPECT_EQ(out.incarnation, in.incarnation);
  EXPECT_EQ(out.publish_time_ns, in.publish_time_ns);
  ASSERT_EQ(out.agents.size(), 2U);
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_EQ(out.agents[a].agent_id, in.agents[a].agent_id);  // order kept
    ASSERT_EQ(out.agents[a].tracks.size(), 3U);
    for (std::size_t i = 0; i < 3; ++i) {
      const guidance::ObstacleTrack& x = in.agents[a].tracks[i];
      const guidance::ObstacleTrack& y = out.agents[a].tracks[i];
      EXPECT_EQ(x.obstacle_id, y.obstacle_id);
      for (int k = 0; k < 3; ++k) {
        EXPECT_BITS(x.p_W[k], y.p_W[k]);
        EXPECT_BITS(x.v_W[k], y.v_W[k]);
      }
      EXPECT_BITS(x.safety_radius, y.safety_radius);
      EXPECT_BITS(x.range, y.range);
      EXPECT_EQ(x.zeta, y.zeta);
    }
  }
}

TEST(RadarTrackConvert, GivenMoreTracksThanTheBoundWhenConvertedThenFalseAndTruncated) {
  RadarTrackValues in;
  in.agents.resize(1);
  in.agents[0].agent_id = 1;
  in.agents[0].tracks.resize(msg::RADAR_TRACK_MAX_TRACKS + 1);
  msg::RadarTrack m;
  EXPECT_FALSE(to_msg(in, m));
  ASSERT_EQ(m.agents().size(), 1U);
  EXPECT_EQ(m.agents()[0].tracks().size(), msg::RADAR_TRACK_MAX_TRACKS);
  EXPECT_TRUE(cdr_roundtrip(m).has_value());
}

TEST(RadarTrackConvert, GivenMoreAgentsThanTheBoundWhenConvertedThenFalseAndTruncated) {
  RadarTrackValues in;
  in.agents.resize(msg::RADAR_TRACK_MAX_AGENTS + 1);
  msg::RadarTrack m;
  EXPECT_FALSE(to_msg(in, m));
  EXPECT_EQ(m.agents().size(), msg::RADAR_TRACK_MAX_AGENTS);
  EXPECT_TRUE(cdr_roundtrip(m).has_value());
}

TEST(GroupDecisionConvert, GivenGroupWhenSentThroughCdrThenWireFieldsBitExact) {
  GroupDecisionValues in;
  in.tick = 500;
  in.t = 5.0000000000000009;
  in.scenario_hash = 1;
  guidance::Group& g = in.group;
  g.id = 2;
  g.epoch = 3;
  g.leader = 2;
  g.members = {2, 4, 6};
  g.mode = guidance::GroupMode::kAvoid;
  g.side = guidance::Side::kRight;
  g.plane = guidance::AvoidPlane::kVertical;
  g.commanding = 6;
  g.obstacle = 1;
  g.omega_lim = std::numeric_limits<double>::infinity();  // kNoLimit travels as +inf
  g.goal_W = Eigen::Vector3d(1500.0 + kA, -kB, kNegZero);
  g.zeta_seen = true;  // not on the wire
  in.publisher = 4;
  msg::GroupDecision m;
  ASSERT_TRUE(to_msg(in, m));
  const std::optional<msg::GroupDecision> wire = cdr_roundtrip(m);
  ASSERT_TRUE(wire.has_value());
  const GroupDecisionValues out = from_msg(*wire);
  EXPECT_EQ(out.tick, in.tick);
  EXPECT_BITS(out.t, in.t);
  EXPECT_EQ(out.group.id, 2U);
  EXPECT_EQ(out.group.epoch, 3U);
  EXPECT_EQ(out.group.leader, 2U);
  EXPECT_EQ(out.group.members, g.members);
  EXPECT_EQ(out.group.mode, g.mode);
  EXPECT_EQ(out.group.side, guidance::Side::kRight);
  EXPECT_EQ(out.group.plane, g.plane);
  EXPECT_EQ(out.group.commanding, 6U);
  EXPECT_EQ(out.group.obstacle, 1U);
  EXPECT_BITS(out.group.omega_lim, g.omega_lim);
  for (int k = 0; k < 3; ++k) {
    EXPECT_BITS(out.group.goal_W[k], g.goal_W[k]);
  }
  EXPECT_FALSE(out.group.zeta_seen);
  EXPECT_EQ(out.publisher, 4U);
}

TEST(GroupDecisionConvert, GivenTooManyMembersWhenConvertedThenFalse) {
  GroupDecisionValues in;
  in.group.members.resize(msg::GROUP_DECISION_MAX_MEMBERS + 1, 1);
  msg::GroupDecision m;
  EXPECT_FALSE(to_msg(in, m));
  EXPECT_EQ(m.members().size(), msg::GROUP_DECISION_MAX_MEMBERS);
}

TEST(EventWire, GivenEventWhenSentThroughCdrThenRoundTrips) {
  sim::EventRecord in;
  in.tick = 9;
  in.t = kA;
  in.type = "member_lost";
  in.group = 2;
  in.agent = 4;
  in.leader = 2;
  in.members = {2, 6};
  in.side = guidance::Side::kRight;
  in.plane = "vertical";
  in.commanding = 6;
  in.omega_c = std::numeric_limits<double>::quiet_NaN();
  in.omega_lim = -kB;
  in.parent = 1;
  in.detail = "lease expired";
  msg::Event m;
  ASSERT_TRUE(to_msg(in, 5, "supervisor", 17, m));
  const std::optional<msg::Event> wire = cdr_roundtrip(m);
  ASSERT_TRUE(wire.has_value());
  EXPECT_EQ(wire->source().to_string(), "supervisor");
  EXPECT_EQ(wire->scenario_hash(), 5U);
  std::uint32_t index = 0;
  const sim::EventRecord out = from_msg(*wire, &index);
  EXPECT_EQ(index, 17U);
  EXPECT_EQ(out.tick, 9U);
  EXPECT_BITS(out.t, in.t);
  EXPECT_EQ(out.type, in.type);
  EXPECT_EQ(out.group, 2U);
  EXPECT_EQ(out.agent, 4U);
  EXPECT_EQ(out.leader, 2U);
  EXPECT_EQ(out.members, in.members);
  EXPECT_EQ(out.side, guidance::Side::kRight);
  EXPECT_EQ(out.plane, "vertical");
  EXPECT_EQ(out.commanding, 6U);
  EXPECT_BITS(out.omega_c, in.omega_c);  // NaN payload kept
  EXPECT_BITS(out.omega_lim, in.omega_lim);
  EXPECT_EQ(out.parent, 1U);
  EXPECT_EQ(out.detail, in.detail);
  // And back: the same message (compared with a finite omega_c: NaN equals nothing).
  msg::Event again;
  ASSERT_TRUE(to_msg(out, 5, "supervisor", index, again));
  again.omega_c_radps(1.5);
  msg::Event expected = *wire;
  expected.omega_c_radps(1.5);
  EXPECT_TRUE(again == expected);
}

TEST(EventWire, GivenTooLongStringsWhenConvertedThenFalseAndCutWithoutAStaleTail) {
  sim::EventRecord in;
  in.detail = std::string(300, 'd');
  msg::Event m;
  EXPECT_FALSE(to_msg(in, 0, std::string(40, 's'), 0, m));
  EXPECT_EQ(m.source().to_string(), std::string(32, 's'));
  EXPECT_EQ(m.detail().to_string(), std::string(256, 'd'));
  // A shorter string into the same message must not keep the longer one's tail.
  in.detail = "ok";
  EXPECT_TRUE(to_msg(in, 0, "radar", 0, m));
  EXPECT_EQ(m.source().to_string(), "radar");
  EXPECT_EQ(cdr_roundtrip(m)->detail().to_string(), "ok");
}

// ---- the real-number field lists against the .idl files ---------------------------------------

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The double fields of `struct name { ... };` in IDL text, in order.
std::vector<std::string> idl_doubles(const std::string& idl, const std::string& name) {
  const std::size_t at = idl.find("struct " + name + " {");
  if (at == std::string::npos) {
    return {};
  }
  const std::string body = idl.substr(at, idl.find("};", at) - at);
  std::vector<std::string> out;
  const std::regex field(R"(\bdouble\s+(\w+)\s*;)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), field);
       it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

template <class Msg>
std::vector<std::string> listed() {
  std::vector<std::string> out;
  for (const RealField<Msg>& f : real_fields<Msg>()) {
    out.emplace_back(f.name);
  }
  return out;
}

std::string idl(const std::string& file) {
  return read_text(std::string(SKEIN_IDL_DIR) + "/" + file);
}

TEST(RealFields, ListEveryDoubleFieldOfEveryWireTypeInIdlOrder) {
  EXPECT_EQ(listed<msg::AgentState>(), idl_doubles(idl("AgentState.idl"), "AgentState"));
  EXPECT_EQ(listed<msg::ObstacleTrackMsg>(),
            idl_doubles(idl("RadarTrack.idl"), "ObstacleTrackMsg"));
  EXPECT_EQ(listed<msg::RadarTrack>(), idl_doubles(idl("RadarTrack.idl"), "RadarTrack"));
  EXPECT_EQ(listed<msg::GroupDecision>(), idl_doubles(idl("GroupDecision.idl"), "GroupDecision"));
  EXPECT_EQ(listed<msg::Event>(), idl_doubles(idl("Event.idl"), "Event"));
  EXPECT_EQ(idl_doubles(idl("AgentState.idl"), "AgentState").size(), 19U);  // the parse works
}

TEST(RealFields, ANewDoubleFieldInTheIdlIsCaught) {
  // The fixture: AgentState.idl with one more real number. The list no longer matches it.
  std::string text = idl("AgentState.idl");
  const std::size_t at = text.find("  boolean rejoin_arrived;");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  double wind_mps;  // a new field\n");
  const std::vector<std::string> doubles = idl_doubles(text, "AgentState");
  EXPECT_NE(listed<msg::AgentState>(), doubles);
  EXPECT_EQ(doubles[doubles.size() - 1], "wind_mps");
}

TEST(RealFields, GettersAndSettersReachTheNamedField) {
  msg::AgentState m;
  for (const RealField<msg::AgentState>& f : real_fields<msg::AgentState>()) {
    f.set(m, 0.25);
    EXPECT_EQ(f.get(m), 0.25) << f.name;
  }
  EXPECT_EQ(m.rejoin_psi_rad(), 0.25);
  EXPECT_EQ(m.x_m(), 0.25);
}

}  // namespace
}  // namespace skein::transport

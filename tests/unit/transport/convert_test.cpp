// IDL ⇄ core conversions, through CDR and back, with no network: every double bit-exact.
#include "skein/transport/convert.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "cdr_roundtrip.hpp"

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

AgentStateValues sample_agent_state() {
  AgentStateValues v;
  v.tick = 123456789012ULL;
  v.t = kA * 1000.0;
  v.scenario_hash = 0xfedcba9876543210ULL;
  v.incarnation = 0x0123456789abcdefULL;
  v.snapshot.id = 7;
  v.snapshot.state.p_W = Eigen::Vector3d(kA, -kB, kSub);
  v.snapshot.state.V = 19.999999999999996;
  v.snapshot.state.gamma = kNegZero;
  v.snapshot.state.psi = -kPi;
  v.snapshot.arrived = true;
  v.command.V_c = kB * 20.0;
  v.command.gamma_c = 1e-17;
  v.command.psi_c = std::nextafter(kPi, 0.0);
  v.omega_cmd = -0.35000000000000003;
  v.mode = guidance::GroupMode::kAvoid;
  v.group = 3;
  v.leader = 2;
  v.group_epoch = 4;
  v.zeta = true;
  v.dg.obstacle = 2;
  v.dg.omega_left = 0.123456789012345678;
  v.dg.omega_right = -kBig * 1e-300;
  v.dg.valid = true;
  v.publish_time_ns = 1734080000123456789LL;
  return v;
}

void expect_equal(const AgentStateValues& a, const AgentStateValues& b) {
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_BITS(a.t, b.t);
  EXPECT_EQ(a.scenario_hash, b.scenario_hash);
  EXPECT_EQ(a.incarnation, b.incarnation);
  EXPECT_EQ(a.snapshot.id, b.snapshot.id);
  for (int i = 0; i < 3; ++i) {
    EXPECT_BITS(a.snapshot.state.p_W[i], b.snapshot.state.p_W[i]);
  }
  EXPECT_BITS(a.snapshot.state.V, b.snapshot.state.V);
  EXPECT_BITS(a.snapshot.state.gamma, b.snapshot.state.gamma);
  EXPECT_BITS(a.snapshot.state.psi, b.snapshot.state.psi);
  EXPECT_EQ(a.snapshot.arrived, b.snapshot.arrived);
  EXPECT_BITS(a.command.V_c, b.command.V_c);
  EXPECT_BITS(a.command.gamma_c, b.command.gamma_c);
  EXPECT_BITS(a.command.psi_c, b.command.psi_c);
  EXPECT_BITS(a.omega_cmd, b.omega_cmd);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.leader, b.leader);
  EXPECT_EQ(a.group_epoch, b.group_epoch);
  EXPECT_EQ(a.zeta, b.zeta);
  EXPECT_EQ(a.dg.obstacle, b.dg.obstacle);
  EXPECT_EQ(a.dg.valid, b.dg.valid);
  EXPECT_BITS(a.dg.omega_left, b.dg.omega_left);
  EXPECT_BITS(a.dg.omega_right, b.dg.omega_right);
  EXPECT_EQ(a.publish_time_ns, b.publish_time_ns);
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

TEST(AgentStateConvert, GivenValuesWhenSentThroughCdrThenEveryFieldIsBitExact) {
  const AgentStateValues in = sample_agent_state();
  const msg::AgentState m = to_msg(in);
  EXPECT_EQ(m.version(), msg::AGENT_STATE_VERSION);
  EXPECT_EQ(m.agent_id(), 7U);
  const std::optional<msg::AgentState> wire = cdr_roundtrip(m);
  ASSERT_TRUE(wire.has_value());
  EXPECT_TRUE(*wire == m);
  const AgentStateValues out = from_msg(*wire);
  EXPECT_TRUE(out.snapshot.alive);
  expect_equal(in, out);
}

TEST(AgentStateConvert, GivenInvalidDgCommandsWhenConvertedThenWireCarriesNoObstacleAndNoNaN) {
  AgentStateValues in = sample_agent_state();
  in.dg.valid = false;
  in.dg.omega_left = std::numeric_limits<double>::quiet_NaN();
  const msg::AgentState m = to_msg(in);
  EXPECT_EQ(m.dg_obstacle_id(), guidance::kNoObstacle);
  EXPECT_EQ(m.dg_omega_left_radps(), 0.0);
  EXPECT_EQ(m.dg_omega_right_radps(), 0.0);
  EXPECT_FALSE(from_msg(m).dg.valid);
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
}

TEST(GroupDecisionConvert, GivenTooManyMembersWhenConvertedThenFalse) {
  GroupDecisionValues in;
  in.group.members.resize(msg::GROUP_DECISION_MAX_MEMBERS + 1, 1);
  msg::GroupDecision m;
  EXPECT_FALSE(to_msg(in, m));
  EXPECT_EQ(m.members().size(), msg::GROUP_DECISION_MAX_MEMBERS);
}

TEST(EventConvert, GivenEventWhenSentThroughCdrThenRoundTrips) {
  EventValues in;
  in.tick = 9;
  in.t = kA;
  in.scenario_hash = 5;
  in.source = "supervisor";
  in.type = "member_lost";
  in.group = 2;
  in.agent = 4;
  in.leader = 2;
  in.members = {2, 6};
  in.side = -1;
  in.plane = "vertical";
  in.commanding = 6;
  in.omega_c = std::numeric_limits<double>::quiet_NaN();
  in.omega_lim = -kB;
  in.parent = 1;
  in.detail = "lease expired";
  msg::Event m;
  ASSERT_TRUE(to_msg(in, m));
  const std::optional<msg::Event> wire = cdr_roundtrip(m);
  ASSERT_TRUE(wire.has_value());
  const EventValues out = from_msg(*wire);
  EXPECT_EQ(out.tick, 9U);
  EXPECT_BITS(out.t, in.t);
  EXPECT_EQ(out.source, in.source);
  EXPECT_EQ(out.type, in.type);
  EXPECT_EQ(out.group, 2U);
  EXPECT_EQ(out.agent, 4U);
  EXPECT_EQ(out.members, in.members);
  EXPECT_EQ(out.side, -1);
  EXPECT_EQ(out.plane, "vertical");
  EXPECT_BITS(out.omega_c, in.omega_c);  // NaN payload kept
  EXPECT_BITS(out.omega_lim, in.omega_lim);
  EXPECT_EQ(out.parent, 1U);
  EXPECT_EQ(out.detail, in.detail);
}

TEST(EventConvert, GivenTooLongStringsWhenConvertedThenFalseAndCutWithoutAStaleTail) {
  EventValues in;
  in.source = std::string(40, 's');
  in.detail = std::string(300, 'd');
  msg::Event m;
  EXPECT_FALSE(to_msg(in, m));
  EXPECT_EQ(m.source().to_string(), std::string(32, 's'));
  EXPECT_EQ(m.detail().to_string(), std::string(256, 'd'));
  // A shorter string into the same message must not keep the longer one's tail.
  in.source = "radar";
  in.detail = "ok";
  EXPECT_TRUE(to_msg(in, m));
  EXPECT_EQ(m.source().to_string(), "radar");
  EXPECT_EQ(cdr_roundtrip(m)->detail().to_string(), "ok");
}

TEST(ControlConvert, GivenControlWhenSentThroughCdrThenRoundTrips) {
  ControlValues in;
  in.command = ControlCommand::kStop;
  in.start_epoch_ns = 1734080000000000000LL;
  in.scenario_hash = 0xdeadbeefULL;
  in.mode = RunMode::kRealtime;
  in.rate_hz = 100.00000000000001;
  in.speedup = kA;
  const std::optional<msg::Control> wire = cdr_roundtrip(to_msg(in));
  ASSERT_TRUE(wire.has_value());
  const std::optional<ControlValues> out = from_msg(*wire);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->command, ControlCommand::kStop);
  EXPECT_EQ(out->start_epoch_ns, in.start_epoch_ns);
  EXPECT_EQ(out->scenario_hash, in.scenario_hash);
  EXPECT_EQ(out->mode, RunMode::kRealtime);
  EXPECT_BITS(out->rate_hz, in.rate_hz);
  EXPECT_BITS(out->speedup, in.speedup);

  msg::Control bad = to_msg(in);
  bad.command(7);
  EXPECT_FALSE(from_msg(bad).has_value());
}

}  // namespace
}  // namespace skein::transport

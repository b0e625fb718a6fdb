#include "skein/app/app_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace skein::app {

const char* to_string(TimeMode m) { return m == TimeMode::kRealtime ? "realtime" : "lockstep"; }

LoadedScenario load(const CommonOptions& o) {
  LoadedScenario ls;
  std::vector<std::string> sets = o.sets;
  if (o.rate_hz > 0.0) {
    char dt[64];
    std::snprintf(dt, sizeof dt, "time.dt_s=%.17g", 1.0 / o.rate_hz);
    sets.emplace_back(dt);
  }
  if (!(o.speedup > 0.0) || !std::isfinite(o.speedup)) {
    throw std::invalid_argument("--speedup must be a positive number");
  }
  // Checked before anything starts: a zero or negative wait would end every run at once.
  for (const auto& [flag, v] : {std::pair{"--startup-timeout", o.startup_timeout_s},
                                std::pair{"--stall-timeout", o.stall_timeout_s}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      char text[128];
      std::snprintf(text, sizeof text, "%s %g: must be a positive number of seconds", flag, v);
      throw std::invalid_argument(text);
    }
  }
  ls.s = scenario::load_scenario(o.scenario_path, sets);
  ls.hash_text = scenario::scenario_hash(ls.s);
  const std::optional<std::uint64_t> h = transport::parse_scenario_hash(ls.hash_text);
  if (!h) {
    throw std::runtime_error("cannot parse scenario hash " + ls.hash_text);
  }
  ls.hash = *h;
  return ls;
}

transport::Participant make_participant(const CommonOptions& o, const std::string& role,
                                        std::uint32_t id) {
  transport::ParticipantOptions po;
  po.domain_id = o.domain_id;
  if (o.shm) {
    po.profile = o.loopback ? std::string(transport::kLoopbackShmProfile)
                            : std::string(transport::kParticipantShmProfile);
  } else {
    po.profile = o.loopback ? std::string(transport::kLoopbackProfile)
                            : std::string(transport::kParticipantProfile);
  }
  po.role = role;
  po.id = id;
  return transport::Participant(po);
}

transport::GateConfig gate_config(const LoadedScenario& ls) {
  transport::GateConfig c;
  c.scenario_hash = ls.hash;
  c.agents = ls.s.agents;
  for (const guidance::Obstacle& ob : ls.s.obstacles) {
    c.obstacles.push_back(ob.id);
  }
  return c;
}

std::vector<guidance::AgentId> agent_ids(const scenario::Scenario& s) {
  std::vector<guidance::AgentId> ids;
  for (const guidance::AgentSpec& a : s.agents) {
    ids.push_back(a.id);
  }
  return ids;
}

transport::Reader<msg::AgentState> make_state_reader(const transport::Participant& part,
                                                     const LoadedScenario& ls,
                                                     std::shared_ptr<transport::WakeSignal> wake) {
  return part.make_reader<msg::AgentState>(
      {.max_instances = ls.s.agents.size() + kUnknownInstanceHeadroom,
       .liveliness_lease_s = ls.s.faults.lease_s,
       .wake = std::move(wake)});
}

std::string ReaderTally::describe() const {
  return std::to_string(writers_matched) + " writers matched, " + std::to_string(samples_lost) +
         " samples lost, " + std::to_string(samples_rejected) + " rejected, " +
         std::to_string(incompatible_qos) + " with incompatible QoS";
}

std::vector<agent::Loss> take_losses(transport::Reader<msg::AgentState>& r, agent::PeerWatch& watch,
                                     ReaderTally* tally) {
  std::vector<transport::ReaderEvent> events;
  r.drain_events(events);
  std::vector<agent::Loss> out;
  const std::int64_t now = realtime_ns();
  for (const transport::ReaderEvent& e : events) {
    if (tally != nullptr) {
      switch (e.kind) {
        case transport::ReaderEventKind::kWriterMatched:
        case transport::ReaderEventKind::kWriterUnmatched:
          tally->writers_matched = e.count;
          break;
        case transport::ReaderEventKind::kSampleLost:
          tally->samples_lost = e.count;
          break;
        case transport::ReaderEventKind::kSampleRejected:
          tally->samples_rejected = e.count;
          break;
        case transport::ReaderEventKind::kIncompatibleQos:
          tally->incompatible_qos = e.count;
          break;
        default:
          break;
      }
    }
    if (e.kind == transport::ReaderEventKind::kWriterLost) {
      if (const std::optional<agent::Loss> l = watch.on_writer_lost(e.key, e.writer_guid, now)) {
        out.push_back(*l);
      }
    }
  }
  return out;
}

transport::RejectLog reject_logger(const std::string& who) {
  return [who](const transport::Rejection& r) {
    if (r.reason == transport::RejectReason::kTickRepeated) {
      return;  // a waiting process writes its last sample again to stay alive: expected, counted
    }
    std::fprintf(stderr, "%s: rejected %s (%s, %llu so far): %s\n", who.c_str(),
                 transport::to_string(r.stream), transport::to_string(r.reason),
                 static_cast<unsigned long long>(r.count), r.message.c_str());
  };
}

TickTiming timing_of(const agent::StepResult& r, std::int64_t now_ns, std::uint64_t tick) {
  auto micros = [now_ns](std::int64_t published) {
    const double us = std::max(0.0, static_cast<double>(now_ns - published) / 1e3);
    return static_cast<std::uint32_t>(std::min(us, 4.0e9));
  };
  TickTiming t;
  for (std::size_t i = 0; i < r.state_publish_ns.size(); ++i) {
    if (r.state_publish_ns[i] > 0) {
      t.state_age_us.push_back(micros(r.state_publish_ns[i]));
      t.stale_states += i < r.state_tick.size() && r.state_tick[i] < tick ? 1U : 0U;
    }
  }
  if (r.track_publish_ns > 0) {
    t.track_age_us = micros(r.track_publish_ns);
  }
  return t;
}

msg::AgentState to_msg(const agent::PeerState& p, const LoadedScenario& ls,
                       std::uint64_t incarnation, const TickTiming& timing) {
  transport::AgentStateValues v;
  v.tick = p.tick;
  v.t = p.t;
  v.scenario_hash = ls.hash;
  v.incarnation = incarnation;
  v.snapshot.id = p.id;
  v.snapshot.state = p.state;
  v.snapshot.alive = true;
  v.snapshot.arrived = p.arrived;
  v.command = p.command;
  v.omega_cmd = p.omega_cmd;
  v.mode = p.mode;
  v.group = p.group;
  v.leader = p.leader;
  v.group_epoch = p.group_epoch;
  v.zeta = p.zeta;
  v.dg = p.dg;
  v.publish_time_ns = realtime_ns();
  msg::AgentState m = transport::to_msg(v);
  m.last_sample(p.final);
  m.event_count(p.event_count);
  const std::size_t n_ages =
      std::min<std::size_t>(timing.state_age_us.size(), msg::AGENT_STATE_MAX_PEERS);
  m.state_age_us().assign(timing.state_age_us.begin(),
                          timing.state_age_us.begin() + static_cast<std::ptrdiff_t>(n_ages));
  m.track_age_us(timing.track_age_us);
  m.stale_states(timing.stale_states);
  m.tick_lateness_us(timing.lateness_us);
  m.deadline_missed(timing.deadline_missed);
  m.decision_mismatches(timing.decision_mismatches);
  m.rejoin_request(p.rejoin_request);
  m.rejoin_agent(p.rejoin_agent);
  m.rejoin_tick(p.rejoin_tick);
  m.rejoin_group(p.rejoin_group);
  m.rejoin_x_m(p.rejoin_state.p_W.x());
  m.rejoin_y_m(p.rejoin_state.p_W.y());
  m.rejoin_z_m(p.rejoin_state.p_W.z());
  m.rejoin_v_mps(p.rejoin_state.V);
  m.rejoin_gamma_rad(p.rejoin_state.gamma);
  m.rejoin_psi_rad(p.rejoin_state.psi);
  m.rejoin_arrived(p.rejoin_arrived);
  return m;
}

agent::PeerState peer_from_msg(const msg::AgentState& m) {
  const transport::AgentStateValues v = transport::from_msg(m);
  agent::PeerState p;
  p.id = v.snapshot.id;
  p.tick = v.tick;
  p.t = v.t;
  p.state = v.snapshot.state;
  p.command = v.command;
  p.omega_cmd = v.omega_cmd;
  p.mode = v.mode;
  p.group = v.group;
  p.leader = v.leader;
  p.group_epoch = v.group_epoch;
  p.arrived = v.snapshot.arrived;
  p.final = m.last_sample();
  p.event_count = m.event_count();
  p.dg = v.dg;
  p.zeta = v.zeta;
  p.publish_ns = m.publish_time_ns();
  p.rejoin_request = m.rejoin_request();
  p.rejoin_agent = m.rejoin_agent();
  p.rejoin_tick = m.rejoin_tick();
  p.rejoin_group = m.rejoin_group();
  p.rejoin_state.p_W = Eigen::Vector3d(m.rejoin_x_m(), m.rejoin_y_m(), m.rejoin_z_m());
  p.rejoin_state.V = m.rejoin_v_mps();
  p.rejoin_state.gamma = m.rejoin_gamma_rad();
  p.rejoin_state.psi = m.rejoin_psi_rad();
  p.rejoin_arrived = m.rejoin_arrived();
  return p;
}

msg::Event to_msg(const sim::EventRecord& e, const LoadedScenario& ls, const std::string& source,
                  std::uint32_t index) {
  transport::EventValues v;
  v.tick = e.tick;
  v.t = e.t;
  v.scenario_hash = ls.hash;
  v.source = source;
  v.type = e.type;
  v.group = e.group;
  v.agent = e.agent;
  v.leader = e.leader;
  v.members = e.members;
  v.side = static_cast<int>(e.side);
  v.plane = e.plane;
  v.commanding = e.commanding;
  v.omega_c = e.omega_c;
  v.omega_lim = e.omega_lim;
  v.parent = e.parent;
  v.detail = e.detail;
  msg::Event m;
  if (!transport::to_msg(v, m)) {
    throw std::runtime_error("event " + e.type + " does not fit the Event type's bounds");
  }
  m.index_in_tick(index);
  return m;
}

sim::EventRecord event_from_msg(const msg::Event& m, std::uint32_t* index) {
  const transport::EventValues v = transport::from_msg(m);
  sim::EventRecord e;
  e.t = v.t;
  e.tick = v.tick;
  e.type = v.type;
  e.group = v.group;
  e.agent = v.agent;
  e.leader = v.leader;
  e.members = v.members;
  e.side = static_cast<guidance::Side>(v.side);
  e.plane = v.plane;
  e.commanding = v.commanding;
  e.omega_c = v.omega_c;
  e.omega_lim = v.omega_lim;
  e.parent = v.parent;
  e.detail = v.detail;
  if (index != nullptr) {
    *index = m.index_in_tick();
  }
  return e;
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::uint64_t random_incarnation() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32U) ^ rd() ^
         static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
}

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace skein::app

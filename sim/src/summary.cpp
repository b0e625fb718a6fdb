#include "skein/sim/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace skein::sim {
namespace {

using guidance::AgentId;
using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 180.0 / guidance::kPi;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json number_or_null(const std::optional<double>& v) {
  return v ? number_or_null(*v) : json(nullptr);
}

double wrap_deg(double deg) {
  double w = std::remainder(deg, 360.0);  // [-180, 180]
  if (w <= -180.0) w += 360.0;
  return w;
}

struct AgentStats {
  double min_obstacle = kInf;
  std::optional<std::size_t> closest_obstacle;  // index
  std::uint64_t violations = 0;
  double max_slot_error = 0.0;
  std::optional<double> time_to_goal;
  double v_min = kInf;
  double v_max = -kInf;
  std::optional<double> final_heading_deg;
  // Slot-error bookkeeping.
  bool seen = false;
  AgentId last_leader = guidance::kNoAgent;
  double leader_since = -kInf;
};

// Slot errors, speeds, arrival and heading from the per-tick states (tick-major).
void scan_states(const RunRecord& rec, const std::unordered_map<AgentId, std::size_t>& index,
                 std::vector<AgentStats>& stats) {
  std::unordered_map<AgentId, Eigen::Vector3d> slot;
  for (const guidance::AgentSpec& a : rec.scenario.agents) slot[a.id] = a.slot_B;

  std::unordered_map<AgentId, const AgentTickRecord*> in_tick;
  std::size_t begin = 0;
  while (begin < rec.states.size()) {
    std::size_t end = begin;
    in_tick.clear();
    while (end < rec.states.size() && rec.states[end].tick == rec.states[begin].tick) {
      in_tick[rec.states[end].id] = &rec.states[end];
      ++end;
    }
    for (std::size_t k = begin; k < end; ++k) {
      const AgentTickRecord& r = rec.states[k];
      const auto it = index.find(r.id);
      if (it == index.end()) continue;
      AgentStats& st = stats[it->second];

      if (!st.seen) {
        st.seen = true;
        st.last_leader = r.leader;
      } else if (r.leader != st.last_leader) {
        st.last_leader = r.leader;
        st.leader_since = r.t;
      }
      if (!r.alive) continue;

      st.final_heading_deg = wrap_deg(r.state.psi * kRadToDeg);
      if (r.arrived) {
        if (!st.time_to_goal) st.time_to_goal = r.t;
        continue;
      }
      st.v_min = std::min(st.v_min, r.state.V);
      st.v_max = std::max(st.v_max, r.state.V);

      if (r.leader == guidance::kNoAgent || r.leader == r.id) continue;
      if (r.t < kSlotErrorSettling || r.t < st.leader_since + kSlotErrorSettling) continue;
      const auto lit = in_tick.find(r.leader);
      if (lit == in_tick.end() || !lit->second->alive) continue;
      const auto sj = slot.find(r.id);
      const auto sl = slot.find(r.leader);
      if (sj == slot.end() || sl == slot.end()) continue;
      const AgentTickRecord& leader = *lit->second;
      const Eigen::Vector3d rel = sj->second - sl->second;  // (a, b, c) relative to the leader
      const Eigen::Vector3d offset = Eigen::AngleAxisd(leader.state.psi, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Vector3d(rel.x(), rel.y(), 0.0);
      const Eigen::Vector3d target = leader.state.p_W + offset + Eigen::Vector3d(0.0, 0.0, rel.z());
      st.max_slot_error = std::max(st.max_slot_error, (r.state.p_W - target).norm());
    }
    begin = end;
  }
}

struct SeparationTotals {
  std::uint64_t violations = 0;             // agent-ticks inside some R_p
  std::uint64_t separation_violations = 0;  // ticks with two agents too close
  double min_inter_agent = kInf;
};

// Each agent's closest obstacle and violation ticks, and the totals, from the separations.
SeparationTotals scan_separations(const RunRecord& rec, std::vector<AgentStats>& stats) {
  const scenario::Scenario& sc = rec.scenario;
  const std::size_t n_a = stats.size();
  const std::size_t n_o = sc.obstacles.size();
  SeparationTotals tot;
  for (const SeparationRecord& sep : rec.separations) {
    if (sep.obstacle_distance.size() != n_a * n_o) {
      throw std::invalid_argument("separation record of tick " + std::to_string(sep.tick) +
                                  " has " + std::to_string(sep.obstacle_distance.size()) +
                                  " distances, expected " + std::to_string(n_a) + " agents x " +
                                  std::to_string(n_o) + " obstacles");
    }
    for (std::size_t a = 0; a < n_a; ++a) {
      bool inside = false;
      for (std::size_t o = 0; o < n_o; ++o) {
        const double d = sep.obstacle_distance[a * n_o + o];
        if (std::isnan(d)) continue;
        if (d < stats[a].min_obstacle) {
          stats[a].min_obstacle = d;
          stats[a].closest_obstacle = o;
        }
        if (d < sc.obstacles[o].safety_radius) inside = true;
      }
      if (inside) {
        ++stats[a].violations;
        ++tot.violations;
      }
    }
    if (!std::isnan(sep.min_inter_agent)) {
      tot.min_inter_agent = std::min(tot.min_inter_agent, sep.min_inter_agent);
      if (sep.min_inter_agent < sc.min_inter_agent) ++tot.separation_violations;
    }
  }
  return tot;
}

struct AgentTotals {
  json agents = json::array();
  json lost_agents = json::array();
  double min_obstacle = kInf;
  double max_slot_error = 0.0;
  bool all_reached = false;  // every agent that was not lost reached its goal
  double last_arrival = -kInf;
};

// summary.json's agents. An agent whose rows end before the run's last tick was lost (a fault:
// the supervisor stops logging it at its last sample); the goal is judged on the agents that were
// not.
AgentTotals agents_json(const RunRecord& rec, const std::vector<AgentId>& ids,
                        const std::vector<AgentStats>& stats) {
  const scenario::Scenario& sc = rec.scenario;
  std::map<guidance::AgentId, std::uint64_t> last_row;
  for (const AgentTickRecord& r : rec.states) {
    last_row[r.id] = std::max(last_row[r.id], r.tick);
  }
  const std::uint64_t last_tick = rec.ticks > 0 ? rec.ticks - 1 : 0;
  AgentTotals tot;
  tot.all_reached = !ids.empty();
  for (std::size_t a = 0; a < ids.size(); ++a) {
    const AgentStats& st = stats[a];
    const auto lr = last_row.find(ids[a]);
    const bool lost = lr == last_row.end() || lr->second < last_tick;
    tot.min_obstacle = std::min(tot.min_obstacle, st.min_obstacle);
    tot.max_slot_error = std::max(tot.max_slot_error, st.max_slot_error);
    if (st.time_to_goal) {
      tot.last_arrival = std::max(tot.last_arrival, *st.time_to_goal);
    } else if (!lost) {
      tot.all_reached = false;
    }
    if (lost) {
      tot.lost_agents.push_back(ids[a]);
    }
    tot.agents.push_back(
        {{"id", ids[a]},
         {"min_obstacle_distance_m", number_or_null(st.min_obstacle)},
         {"closest_obstacle",
          st.closest_obstacle ? json(sc.obstacles[*st.closest_obstacle].id) : json(nullptr)},
         {"violations", st.violations},
         {"max_slot_error_m", st.max_slot_error},
         {"reached_goal", st.time_to_goal.has_value()},
         {"time_to_goal_s", number_or_null(st.time_to_goal)},
         {"v_min_mps", number_or_null(st.v_min)},
         {"v_max_mps", number_or_null(st.v_max)},
         {"final_heading_deg", number_or_null(st.final_heading_deg)},
         {"lost", lost},
         {"last_row_s",
          lr == last_row.end() ? json(nullptr) : json(static_cast<double>(lr->second) * sc.dt)}});
  }
  return tot;
}

// Splits: one "split" event per new group; the events of one split share (tick, parent).
json splits_json(const std::vector<EventRecord>& events) {
  json splits = json::array();
  std::map<std::pair<std::uint64_t, guidance::GroupId>, std::size_t> split_index;
  for (const EventRecord& e : events) {
    if (e.type != "split") continue;
    const auto key = std::make_pair(e.tick, e.parent);
    auto it = split_index.find(key);
    if (it == split_index.end()) {
      it = split_index.emplace(key, splits.size()).first;
      splits.push_back({{"time_s", e.t}, {"parent", e.parent}, {"groups", json::array()}});
    }
    splits[it->second]["groups"].push_back({{"id", e.group},
                                            {"leader", e.leader},
                                            {"members", e.members},
                                            {"side", static_cast<int>(e.side)}});
  }
  return splits;
}

// Avoidance episodes: avoid_start paired with the next avoid_end of the same group.
json avoidance_json(const std::vector<EventRecord>& events) {
  json avoidance = json::array();
  std::vector<bool> used(events.size(), false);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const EventRecord& s = events[i];
    if (s.type != "avoid_start") continue;
    json row = {{"group", s.group},
                {"start_s", s.t},
                {"end_s", nullptr},
                {"side", static_cast<int>(s.side)},
                {"plane", s.plane},
                {"commanding", s.commanding},
                {"omega_c_radps", number_or_null(s.omega_c)},
                {"omega_lim_radps", number_or_null(s.omega_lim)},
                {"decision", s.detail},
                {"end_reason", nullptr}};
    for (std::size_t k = i + 1; k < events.size(); ++k) {
      const EventRecord& e = events[k];
      if (e.group != s.group) continue;
      if (e.type == "avoid_start") break;  // a new episode began without an end
      if (e.type == "avoid_end" && !used[k]) {
        used[k] = true;
        row["end_s"] = e.t;
        row["end_reason"] = e.detail;
        break;
      }
    }
    avoidance.push_back(std::move(row));
  }
  return avoidance;
}

// The groups at the end.
json groups_json(const guidance::GroupTable& table) {
  json groups = json::array();
  for (const guidance::Group& g : table.groups) {
    groups.push_back({{"id", g.id},
                      {"leader", g.leader},
                      {"members", g.members},
                      {"mode", guidance::to_string(g.mode)}});
  }
  return groups;
}

// The holes in a distributed run's record.
json missing_json(const RunRecord& rec) {
  json missing = json::array();
  for (const MissingTicks& m : rec.missing) {
    missing.push_back({{"first_tick", m.first_tick},
                       {"last_tick", m.last_tick},
                       {"from_s", static_cast<double>(m.first_tick) * rec.scenario.dt},
                       {"to_s", static_cast<double>(m.last_tick) * rec.scenario.dt},
                       {"why", m.why}});
  }
  return missing;
}

}  // namespace

json summarize(const RunRecord& rec) {
  const scenario::Scenario& sc = rec.scenario;
  const std::vector<AgentId> ids = agent_ids(rec);
  std::unordered_map<AgentId, std::size_t> index;
  for (std::size_t a = 0; a < ids.size(); ++a) index[ids[a]] = a;
  std::vector<AgentStats> stats(ids.size());
  const SeparationTotals sep = scan_separations(rec, stats);
  scan_states(rec, index, stats);
  AgentTotals agents = agents_json(rec, ids, stats);

  json out;
  out["schema_version"] = kSummarySchemaVersion;
  out["producer"] = rec.producer.empty() ? std::string("sim") : rec.producer;
  out["scenario"] = {{"name", sc.name}, {"hash", rec.scenario_hash}, {"source", sc.source_path}};
  out["ticks"] = rec.ticks;
  out["end_time_s"] = rec.end_time;
  out["dt_s"] = sc.dt;
  double safety_radius = kInf;
  for (const guidance::Obstacle& o : sc.obstacles) {
    safety_radius = std::min(safety_radius, o.safety_radius);
  }
  json splits = splits_json(rec.events);
  json overall;
  overall["min_obstacle_distance_m"] = number_or_null(agents.min_obstacle);
  overall["safety_radius_m"] = number_or_null(safety_radius);
  overall["violations"] = sep.violations;
  overall["separation_violations"] = sep.separation_violations;
  overall["min_inter_agent_distance_m"] = number_or_null(sep.min_inter_agent);
  overall["max_slot_error_m"] = agents.max_slot_error;
  // Only a complete record can say that everyone arrived, and only if someone was not lost.
  const bool all_reached =
      agents.all_reached && rec.missing.empty() && agents.lost_agents.size() < ids.size();
  overall["all_reached_goal"] = all_reached;
  overall["time_to_goal_s"] = all_reached ? number_or_null(agents.last_arrival) : json(nullptr);
  overall["splits"] = splits.size();
  overall["lost_agents"] = std::move(agents.lost_agents);
  overall["complete"] = rec.missing.empty();

  out["overall"] = std::move(overall);
  out["agents"] = std::move(agents.agents);
  out["groups"] = groups_json(rec.final_groups);
  out["splits"] = std::move(splits);
  out["avoidance"] = avoidance_json(rec.events);
  out["events"] = rec.events.size();
  if (!rec.timing.is_null()) {
    out["timing"] = rec.timing;
  }
  if (!rec.rejects.is_null()) {
    out["rejects"] = rec.rejects;
  }
  out["missing"] = missing_json(rec);
  return out;
}

json read_json(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) {
    throw std::runtime_error("cannot read " + p.string());
  }
  try {
    return json::parse(f);
  } catch (const json::exception& e) {
    throw std::runtime_error(p.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace skein::sim

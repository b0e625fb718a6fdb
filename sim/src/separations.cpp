#include "skein/sim/separations.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace skein::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One number formatted with a printf format holding one conversion.
std::string num(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

SeparationRecord measure_separations(std::uint64_t tick, double t,
                                     const std::vector<guidance::AgentSnapshot>& agents,
                                     const std::vector<guidance::Obstacle>& obstacles) {
  SeparationRecord rec;
  rec.tick = tick;
  rec.t = t;
  const std::size_t n_o = obstacles.size();
  rec.obstacle_distance.assign(agents.size() * n_o, kNaN);

  std::vector<Eigen::Vector3d> centres;
  centres.reserve(n_o);
  for (const guidance::Obstacle& o : obstacles) centres.push_back(o.position_at(t));

  for (std::size_t a = 0; a < agents.size(); ++a) {
    if (!agents[a].alive) continue;
    for (std::size_t o = 0; o < n_o; ++o) {
      rec.obstacle_distance[a * n_o + o] = (agents[a].state.p_W - centres[o]).norm();
    }
  }

  rec.min_inter_agent = kNaN;
  double best = std::numeric_limits<double>::infinity();
  double best_sq = best;  // best * best: a pair further than that cannot be closer (no sqrt)
  for (std::size_t a = 0; a < agents.size(); ++a) {
    if (!agents[a].alive) continue;
    for (std::size_t b = a + 1; b < agents.size(); ++b) {
      if (!agents[b].alive) continue;
      const Eigen::Vector3d diff = agents[a].state.p_W - agents[b].state.p_W;
      if (diff.squaredNorm() > best_sq) continue;  // sqrt is monotonic: not below best
      const double d = diff.norm();
      if (d < best) {
        best = d;
        best_sq = diff.squaredNorm();
        rec.min_inter_agent = d;
        rec.closest_a = agents[a].id;
        rec.closest_b = agents[b].id;
      }
    }
  }
  return rec;
}

ViolationMonitor::ViolationMonitor(const scenario::Scenario& s)
    : min_inter_agent_(s.min_inter_agent) {
  agent_ids_.reserve(s.agents.size());
  for (const guidance::AgentSpec& a : s.agents) agent_ids_.push_back(a.id);
  for (const guidance::Obstacle& o : s.obstacles) {
    obstacle_ids_.push_back(o.id);
    safety_radii_.push_back(o.safety_radius);
  }
  obstacle_episodes_.resize(agent_ids_.size() * obstacle_ids_.size());
}

std::vector<EventRecord> ViolationMonitor::update(const SeparationRecord& sep) {
  const std::size_t n_o = obstacle_ids_.size();
  if (sep.obstacle_distance.size() != agent_ids_.size() * n_o) {
    throw std::invalid_argument("ViolationMonitor: tick " + std::to_string(sep.tick) + " has " +
                                std::to_string(sep.obstacle_distance.size()) +
                                " obstacle distances, expected " +
                                std::to_string(agent_ids_.size() * n_o));
  }
  std::vector<EventRecord> events;
  auto make_event = [&sep](const char* type, guidance::AgentId agent, std::string detail) {
    EventRecord e;
    e.t = sep.t;
    e.tick = sep.tick;
    e.type = type;
    e.agent = agent;
    e.detail = std::move(detail);
    return e;
  };

  for (std::size_t a = 0; a < agent_ids_.size(); ++a) {
    for (std::size_t o = 0; o < n_o; ++o) {
      Episode& ep = obstacle_episodes_[a * n_o + o];
      const double d = sep.obstacle_distance[a * n_o + o];
      const double r = safety_radii_[o];
      const bool inside = d < r;  // false for NaN (agent lost)
      const std::string who = "obstacle=" + std::to_string(obstacle_ids_[o]);
      if (inside && !ep.inside) {
        ep = Episode{true, sep.t, d};
        events.push_back(
            make_event("violation", agent_ids_[a],
                       who + " distance_m=" + num("%.1f", d) + " safety_radius_m=" + num("%g", r)));
      } else if (inside) {
        if (d < ep.min_distance) ep.min_distance = d;
      } else if (ep.inside) {
        ep.inside = false;
        std::string detail = who + " min_distance_m=" + num("%.1f", ep.min_distance) +
                             " safety_radius_m=" + num("%g", r) +
                             " duration_s=" + num("%.2f", sep.t - ep.start_t);
        if (std::isnan(d)) detail += " agent_lost";
        events.push_back(make_event("violation_end", agent_ids_[a], std::move(detail)));
      }
    }
  }

  const double d = sep.min_inter_agent;
  const bool below = d < min_inter_agent_;  // false for NaN
  if (below && !separation_episode_.inside) {
    separation_episode_ = Episode{true, sep.t, d};
    separation_a_ = sep.closest_a;
    separation_b_ = sep.closest_b;
    events.push_back(make_event("separation_violation", sep.closest_a,
                                "other=" + std::to_string(sep.closest_b) +
                                    " distance_m=" + num("%.1f", d) +
                                    " min_inter_agent_m=" + num("%g", min_inter_agent_)));
  } else if (below) {
    if (d < separation_episode_.min_distance) {
      separation_episode_.min_distance = d;
      separation_a_ = sep.closest_a;
      separation_b_ = sep.closest_b;
    }
  } else if (separation_episode_.inside) {
    separation_episode_.inside = false;
    events.push_back(
        make_event("separation_violation_end", separation_a_,
                   "other=" + std::to_string(separation_b_) +
                       " min_distance_m=" + num("%.1f", separation_episode_.min_distance) +
                       " min_inter_agent_m=" + num("%g", min_inter_agent_) +
                       " duration_s=" + num("%.2f", sep.t - separation_episode_.start_t)));
  }
  return events;
}

}  // namespace skein::sim

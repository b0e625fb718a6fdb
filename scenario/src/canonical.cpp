// The canonical form of a resolved scenario and its hash.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "sections.hpp"
#include "yaml_io.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {

std::string to_yaml(const Scenario& s) {
  using internal::Writer;
  std::string out;
  Writer top(out, 0);
  top.integer("schema_version", s.schema_version, kSchemaVersion, kSchemaVersion);
  top.text("name", s.name, false);
  top.text("description", s.description, true);
  {
    Writer w = top.section("time");
    internal::visit_time(w, s);
  }
  {
    Writer w = top.section("vehicle");
    internal::visit_vehicle(w, s.vehicle);
  }
  if (s.formations.empty()) {
    Writer w = top.section("formation");
    internal::visit_formation(w, s.formation);
  } else {
    Writer w = top.list("formations");
    for (const ListedFormation& f : s.formations) {
      w.begin_item();
      internal::visit_listed_formation(w, f);
    }
  }
  {
    Writer w = top.section("goal");
    internal::visit_goal(w, s, s.formations.empty());
  }
  if (s.obstacles.empty()) {
    top.empty_list("obstacles");
  } else {
    Writer w = top.list("obstacles");
    for (const guidance::Obstacle& o : s.obstacles) {
      w.begin_item();
      internal::visit_obstacle(w, o);
    }
  }
  {
    Writer w = top.section("avoidance");
    internal::visit_avoidance(w, s.guidance.avoidance);
  }
  {
    Writer w = top.section("formation_keeping");
    internal::visit_formation_keeping(w, s.guidance.formation);
  }
  {
    Writer w = top.section("radar");
    internal::visit_radar(w, s.radar);
  }
  {
    Writer w = top.section("safety");
    internal::visit_safety(w, s);
  }
  if (!(s.guidance.separation == guidance::SeparationParams{})) {
    // At its defaults: left out, the file (and its hash) as before separation existed.
    Writer w = top.section("separation");
    internal::visit_separation(w, s.guidance.separation);
  }
  if (s.agents.empty()) {
    top.empty_list("agents");
  } else {
    Writer w = top.list("agents");
    for (const guidance::AgentSpec& a : s.agents) {
      w.begin_item();
      w.unsigned64("id", a.id);
      w.vector3("slot_m", a.slot_B, kMaxCoordinate);
      Writer v = w.section("vehicle");
      internal::visit_vehicle(v, a.limits);
    }
  }
  {
    Writer w = top.section("faults");
    internal::visit_faults(w, s.faults, static_cast<int>(s.agents.size()));
  }
  if (s.network.enabled) {  // absent: the file (and its hash) as before the link model existed
    Writer w = top.section("network");
    w.unsigned64("seed", s.network.seed);
    internal::visit_link(w, s.network.defaults);
    for (std::size_t i = 0; i < kStreamCount; ++i) {
      Writer sw = w.section(kStreamNames[i]);
      internal::visit_link(sw, s.network.streams[i]);
    }
    if (s.network.pairs.empty()) {
      w.empty_list("pairs");
    } else {
      Writer pw = w.list("pairs");
      for (const PairLink& p : s.network.pairs) {
        pw.begin_item();
        pw.text("from", p.from == kRadarSender ? std::string("radar") : std::to_string(p.from),
                false);
        pw.integer("to", static_cast<int>(p.to), 1, internal::kMaxAgents);
        pw.choice("stream", p.all_streams ? -1 : static_cast<int>(p.stream),
                  internal::pair_stream_options());
        internal::visit_link(pw, p.link);
      }
    }
  }
  return out;
}

std::string scenario_hash(const Scenario& s) {
  // FNV-1a, 64 bits.
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : to_yaml(s)) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(h));
  return {buf.data()};
}

}  // namespace skein::scenario

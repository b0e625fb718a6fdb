// Loading: YAML text → overrides → typed sections → cross-checks → resolved agents → guidance
// validate() → warnings.
#include "skein/scenario/scenario.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "overrides.hpp"
#include "sections.hpp"
#include "yaml_io.hpp"

#include "skein/guidance/params.hpp"
#include "skein/scenario/faults.hpp"
#include "skein/scenario/feasibility.hpp"

namespace skein::scenario {
namespace {

using internal::Context;
using internal::format_number;
using internal::Reader;

std::string format_error(const std::string& file, const std::string& where, const std::string& key,
                         const std::string& message) {
  std::string out = file;
  if (!where.empty()) out += where;
  out += ": ";
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

// One entry of the file's agents: list, before it is merged into the resolved agents.
struct AgentEntry {
  std::string path;  // "agents[2]"
  int id = 0;
  YAML::Mark id_mark;
  bool has_slot = false;
  Eigen::Vector3d slot = Eigen::Vector3d::Zero();
  bool has_vehicle = false;
  guidance::VehicleLimits limits;  // the defaults with this entry's overrides
};

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

void check_speeds(const Context& ctx, const std::string& section,
                  const guidance::VehicleLimits& v) {
  if (v.v_min <= v.v_cruise && v.v_cruise <= v.v_max) return;
  ctx.fail_at(section, "speeds must satisfy v_min_mps <= v_cruise_mps <= v_max_mps, got " +
                           format_number(v.v_min) + ", " + format_number(v.v_cruise) + ", " +
                           format_number(v.v_max));
}

void report_first(const Context& ctx, const std::string& section,
                  const std::vector<std::string>& problems) {
  if (!problems.empty()) ctx.fail_at(section, problems.front());
}

AgentEntry read_agent(Context& ctx, Reader& item, const guidance::VehicleLimits& defaults) {
  AgentEntry e;
  e.path = item.path();
  if (!item.has("id")) ctx.fail_at(e.path, "id is required (the agent's number, 1..count)");
  item.integer("id", e.id, INT_MIN, INT_MAX);
  e.id_mark = item.key_mark("id");
  e.has_slot = item.has("slot_m");
  item.vector3("slot_m", e.slot, kMaxCoordinate);
  e.has_vehicle = item.has("vehicle");
  e.limits = defaults;
  Reader vehicle = item.section("vehicle");
  internal::visit_vehicle(vehicle, e.limits);
  vehicle.finish();
  item.finish();
  return e;
}

// The agents: entries by id (1..n; nullptr where no entry names an id). An id out of range
// (`whence` says where n comes from) or given twice is an error at that entry's id.
std::vector<const AgentEntry*> index_by_id(const Context& ctx,
                                           const std::vector<AgentEntry>& entries, int n,
                                           const std::string& whence) {
  std::vector<const AgentEntry*> by_id(static_cast<std::size_t>(n), nullptr);
  for (const AgentEntry& e : entries) {
    const std::string id_key = e.path + ".id";
    if (e.id < 1 || e.id > n) {
      ctx.fail(id_key, e.id_mark,
               "agent id " + std::to_string(e.id) + " is out of range: must be in 1.." +
                   std::to_string(n) + whence);
    }
    const AgentEntry*& slot = by_id[static_cast<std::size_t>(e.id - 1)];
    if (slot != nullptr) {
      ctx.fail(id_key, e.id_mark,
               "duplicate agent id " + std::to_string(e.id) + " (also in " + slot->path + ")");
    }
    slot = &e;
  }
  return by_id;
}

// Scenario::agents from the formation and the agents: entries.
void resolve_agents(const Context& ctx, Scenario& s, bool count_given,
                    const std::vector<AgentEntry>& entries) {
  const bool custom = s.formation.shape == "custom";
  if (custom) {
    if (entries.empty()) {
      ctx.fail_at("formation.shape",
                  "shape custom needs an agents: list giving every agent's id and slot_m");
    }
    if (entries.size() > static_cast<std::size_t>(internal::kMaxAgents)) {
      ctx.fail_at("agents", "at most " + std::to_string(internal::kMaxAgents) + " agents, got " +
                                std::to_string(entries.size()));
    }
    const int n = static_cast<int>(entries.size());
    if (count_given && s.formation.count != n) {
      ctx.fail_at("formation.count",
                  "count " + std::to_string(s.formation.count) + " does not match the " +
                      std::to_string(n) +
                      " entries of agents: (with shape custom the agents: list sets the count; "
                      "leave count out)");
    }
    s.formation.count = n;
  }
  const int n = s.formation.count;

  const std::vector<const AgentEntry*> by_id = index_by_id(
      ctx, entries, n, custom ? " (the number of agents: entries)" : " (formation.count)");
  for (const AgentEntry& e : entries) {
    if (custom && !e.has_slot) {
      ctx.fail_at(e.path, "slot_m is required for every agent with formation.shape custom");
    }
  }

  std::vector<Eigen::Vector3d> slots(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  if (!custom) {
    slots = guidance::v_formation_slots(n, s.formation.half_angle, s.formation.spacing);
    if (slots.size() != static_cast<std::size_t>(n)) {
      throw std::logic_error("guidance::v_formation_slots returned " +
                             std::to_string(slots.size()) + " slots for " + std::to_string(n));
    }
  }
  s.agents.clear();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    guidance::AgentSpec a;
    a.id = static_cast<guidance::AgentId>(i + 1);
    a.slot_B = slots[k];
    a.limits = s.vehicle;
    if (const AgentEntry* e = by_id[k]) {
      if (e->has_slot) a.slot_B = e->slot;
      a.limits = e->limits;
    }
    s.agents.push_back(a);
  }
}

// Scenario::agents from the formations: list and the agents: entries: agents numbered 1..N
// across the formations in list order, each formation's slots relative to its own leader.
void resolve_listed_agents(const Context& ctx, Scenario& s, const std::vector<bool>& count_given,
                           const std::vector<AgentEntry>& entries) {
  int n = 0;
  std::vector<std::size_t> formation_of;  // per agent index
  for (std::size_t f = 0; f < s.formations.size(); ++f) {
    const FormationConfig& c = s.formations[f].formation;
    if (c.shape == "custom" && !count_given[f]) {
      ctx.fail_at("formations[" + std::to_string(f) + "]",
                  "count is required with shape custom in a formations: entry (its agents are "
                  "the next count ids; agents: gives their slot_m)");
    }
    n += c.count;
    formation_of.insert(formation_of.end(), static_cast<std::size_t>(c.count), f);
  }
  if (n > internal::kMaxAgents) {
    ctx.fail_at("formations", "at most " + std::to_string(internal::kMaxAgents) +
                                  " agents in all, got " + std::to_string(n) +
                                  " (the sum of the formations' count)");
  }
  const std::vector<const AgentEntry*> by_id =
      index_by_id(ctx, entries, n, " (the sum of the formations' count)");
  s.agents.clear();
  std::size_t i = 0;
  for (std::size_t f = 0; f < s.formations.size(); ++f) {
    const FormationConfig& c = s.formations[f].formation;
    const bool custom = c.shape == "custom";
    std::vector<Eigen::Vector3d> slots(static_cast<std::size_t>(c.count), Eigen::Vector3d::Zero());
    if (!custom) slots = guidance::v_formation_slots(c.count, c.half_angle, c.spacing);
    for (std::size_t k = 0; k < slots.size(); ++k, ++i) {
      guidance::AgentSpec a;
      a.id = static_cast<guidance::AgentId>(i + 1);
      a.slot_B = slots[k];
      a.limits = s.vehicle;
      const AgentEntry* e = by_id[i];
      if (custom && (e == nullptr || !e->has_slot)) {
        ctx.fail_at(e != nullptr ? e->path : "formations[" + std::to_string(f) + "]",
                    "slot_m is required for agent " + std::to_string(i + 1) + ": formations[" +
                        std::to_string(f) +
                        "] has shape custom (give it an agents: entry with id and slot_m)");
      }
      if (e != nullptr) {
        if (e->has_slot) a.slot_B = e->slot;
        a.limits = e->limits;
      }
      s.agents.push_back(a);
    }
  }
  s.formation = s.formations.front().formation;
  s.goal_W = s.formations.front().goal_W;
}

std::string fixed1(double x) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.1f", x);
  return buf.data();
}

// The plan read in file order: the order rules (reported at the item that breaks one), then the
// sort by time.
void resolve_fault_plan(const Context& ctx, FaultConfig& faults) {
  if (const std::optional<FaultPlanProblem> p = check_fault_plan(faults.plan)) {
    std::string key = "faults.plan[";
    key += std::to_string(p->index);
    key += ']';
    ctx.fail_at(key, p->message);
  }
  faults.plan = sorted_fault_plan(std::move(faults.plan));
}

void add_warnings(const Scenario& s, std::vector<std::string>& warnings) {
  for (const Fault& f : s.faults.plan) {
    if (f.at_s < s.duration) continue;
    std::string w = "faults.plan: fault '";
    w += f.text;
    w += "' is at or after the end of the run (time.duration_s = ";
    w += format_number(s.duration);
    w += " s): it never happens";
    warnings.push_back(w);
  }
  if (s.agents.empty()) return;
  const double v = s.agents.front().limits.v_cruise;
  const std::vector<ResolvedFormation> formations = formations_of(s);
  double omega = available_turn_rate(s.agents);
  if (formations.size() > 1) {  // the most constrained formation
    omega = std::numeric_limits<double>::infinity();
    for (const ResolvedFormation& f : formations) {
      const auto first = s.agents.begin() + static_cast<std::ptrdiff_t>(f.first);
      omega = std::min(omega, available_turn_rate(std::vector<guidance::AgentSpec>(
                                  first, first + static_cast<std::ptrdiff_t>(f.count))));
    }
  }
  const guidance::AvoidanceParams& avoidance = s.guidance.avoidance;
  const bool can_split = s.agents.size() > 1 && avoidance.split_enabled;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const guidance::Obstacle& o = s.obstacles[i];
    const std::string name = "obstacle " + std::to_string(o.id);
    const double speed = o.v_W.norm();
    if (speed >= v) {
      warnings.push_back("obstacles[" + std::to_string(i) + "].velocity_mps: " + name +
                         " moves at " + format_number(speed) + " m/s, not slower than v_cruise " +
                         format_number(v) +
                         " m/s (beta >= 1): the DG law has no guarantee (GUIDANCE.md §10)");
    }
    const double d_req =
        feasibility_range(guidance::guidance_radius(avoidance, o.safety_radius), speed, v, omega);
    if (!std::isfinite(d_req)) {
      warnings.push_back("no feasible recognition range for " + name +
                         ": a member cannot hold its slot at the leader's cruise speed "
                         "(omega_avail = 0, GUIDANCE.md §5.3): expect a violation");
    } else if (avoidance.recognition_range < d_req) {
      warnings.push_back(
          "avoidance.recognition_range_m = " + format_number(avoidance.recognition_range) +
          " m is below the feasibility bound d_req = " + fixed1(d_req) + " m for " + name +
          " (GUIDANCE.md §4.4): expect " + (can_split ? "a split or a violation" : "a violation"));
    }
  }
  for (const guidance::AgentSpec& a : s.agents) {
    if (a.limits.v_min <= v && v <= a.limits.v_max) continue;
    warnings.push_back("agent " + std::to_string(a.id) + " cannot fly at the leader's v_cruise " +
                       format_number(v) + " m/s (its speeds are " + format_number(a.limits.v_min) +
                       ".." + format_number(a.limits.v_max) +
                       " m/s): it cannot hold its slot even in straight flight");
  }
  // Within a formation the slots; between formations the initial positions.
  std::vector<std::size_t> formation_index(s.agents.size(), 0);
  for (std::size_t f = 0; f < formations.size(); ++f) {
    for (std::size_t i = formations[f].first;
         i < formations[f].first + formations[f].count && i < s.agents.size(); ++i) {
      formation_index[i] = f;
    }
  }
  const std::vector<guidance::AgentSnapshot> start =
      formations.size() > 1 ? initial_snapshot(s) : std::vector<guidance::AgentSnapshot>{};
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    for (std::size_t j = i + 1; j < s.agents.size(); ++j) {
      const double d = formation_index[i] == formation_index[j]
                           ? (s.agents[i].slot_B - s.agents[j].slot_B).norm()
                           : (start[i].state.p_W - start[j].state.p_W).norm();
      if (d < s.min_inter_agent) {
        warnings.push_back("agents " + std::to_string(s.agents[i].id) + " and " +
                           std::to_string(s.agents[j].id) + " start " + fixed1(d) +
                           " m apart, closer than safety.min_inter_agent_m = " +
                           format_number(s.min_inter_agent) + " m");
      }
    }
  }
}

// The network: section (docs/network.md), once the agents are known (pairs name them).
void read_network(Context& ctx, Reader& net, NetworkConfig& n, int agent_count) {
  net.unsigned64("seed", n.seed);
  Link& base = n.defaults;
  internal::visit_link(net, base);
  auto check = [&](const std::string& path, const Link& l) {
    if (l.range_loss() && !(l.range_d0_m < l.range_dmax_m)) {
      ctx.fail_at(path, "range_d0_m (" + format_number(l.range_d0_m) +
                            ") must be below range_dmax_m (" + format_number(l.range_dmax_m) + ")");
    }
  };
  check(net.path(), base);
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    n.streams[i] = base;
    Reader r = net.section(kStreamNames[i]);
    internal::visit_link(r, n.streams[i]);
    r.finish();
    check(r.path(), n.streams[i]);
  }
  for (Reader& item : net.list("pairs")) {
    PairLink p;
    std::string from = "radar";
    if (!item.has("from") || !item.has("to")) {
      ctx.fail_at(item.path(),
                  "a pairs: item needs from: (an agent id or radar) and to: (an "
                  "agent id)");
    }
    item.text("from", from, false);
    if (from != "radar") {
      char* end = nullptr;
      const unsigned long id = std::strtoul(from.c_str(), &end, 10);
      if (from.empty() || *end != '\0' || id < 1 || id > static_cast<unsigned long>(agent_count)) {
        ctx.fail(item.key_path("from"), item.key_mark("from"),
                 "'" + from + "' is not a sender: use an agent id 1.." +
                     std::to_string(agent_count) + " or radar");
      }
      p.from = static_cast<guidance::AgentId>(id);
    }
    int to = 1;
    item.integer("to", to, 1, agent_count);
    p.to = static_cast<guidance::AgentId>(to);
    int stream = -1;
    item.choice("stream", stream, internal::pair_stream_options());
    p.all_streams = stream < 0;
    p.stream = static_cast<Stream>(std::max(stream, 0));
    p.link = p.all_streams ? base : n.streams[static_cast<std::size_t>(std::max(stream, 0))];
    internal::visit_link(item, p.link);
    item.finish();
    check(item.path(), p.link);
    n.pairs.push_back(p);
  }
}

Scenario read_tree(Context& ctx, const YAML::Node& root) {
  Scenario s;
  Reader top(ctx, "", root, root.Mark());

  // The version first: a file of another version is not judged by this version's keys.
  if (!top.has("schema_version")) {
    ctx.fail_at("schema_version",
                "required key missing: a scenario file starts with 'schema_version: 1'");
  }
  int version = 0;
  top.integer("schema_version", version, INT_MIN, INT_MAX);
  if (version != kSchemaVersion) {
    ctx.fail("schema_version", top.key_mark("schema_version"),
             "unsupported schema version " + std::to_string(version) +
                 ": this build reads schema_version " + std::to_string(kSchemaVersion));
  }
  s.schema_version = version;

  if (!top.has("name")) ctx.fail_at("name", "required key missing (e.g. name: paper_split)");
  top.text("name", s.name, false);
  if (!valid_name(s.name)) {
    ctx.fail("name", top.key_mark("name"),
             "'" + s.name +
                 "' is not a valid name: use letters, digits, '_', '.' and '-' only "
                 "(it names run folders)");
  }
  top.text("description", s.description, true);

  {
    Reader r = top.section("time");
    internal::visit_time(r, s);
    r.finish();
    // Every process keeps per-tick state up to last_tick(): bounded, and far from overflow.
    const double ticks = std::floor(s.duration / s.dt + 1e-9);
    if (ticks > static_cast<double>(kMaxTicks)) {
      ctx.fail_at("time.duration_s",
                  "duration_s / dt_s = " + format_number(s.duration) + " / " + format_number(s.dt) +
                      " is " + std::to_string(static_cast<std::uint64_t>(ticks)) +
                      " ticks, more than the " + std::to_string(kMaxTicks) + " a run may have");
    }
  }
  {
    Reader r = top.section("vehicle");
    internal::visit_vehicle(r, s.vehicle);
    r.finish();
  }
  bool count_given = false;
  const bool listed = top.has("formations");
  if (listed && top.has("formation")) {
    ctx.fail("formation", top.key_mark("formation"),
             "formation: and formations: (line " +
                 std::to_string(top.key_mark("formations").line + 1) +
                 ") are alternatives: give one formation with formation: and goal:, or a list "
                 "with formations:");
  }
  {
    Reader r = top.section("formation");
    internal::visit_formation(r, s.formation);
    r.finish();
    count_given = r.has("count");
  }
  std::vector<bool> listed_count_given;
  {
    std::vector<Reader> items = top.list("formations");
    if (listed && items.empty()) {
      ctx.fail("formations", top.key_mark("formations"),
               "the list is empty: give at least one formation (or formation: and goal:)");
    }
    for (Reader& item : items) {
      ListedFormation f;
      if (!item.has("goal_m")) {
        ctx.fail_at(item.path(),
                    "goal_m is required: the goal [x, y, z] of this formation's leader");
      }
      internal::visit_listed_formation(item, f);
      item.finish();
      listed_count_given.push_back(item.has("count"));
      s.formations.push_back(f);
    }
  }
  {
    Reader r = top.section("goal");
    if (listed && r.has("position_m")) {
      ctx.fail(r.key_path("position_m"), r.key_mark("position_m"),
               "with formations: each formation has its own goal_m: leave goal.position_m out");
    }
    internal::visit_goal(r, s);
    r.finish();
  }
  std::vector<Reader> obstacles = top.list("obstacles");
  if (obstacles.size() > static_cast<std::size_t>(kMaxObstacles)) {
    ctx.fail_at("obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles, got " +
                                 std::to_string(obstacles.size()));
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    guidance::Obstacle o;
    o.id = static_cast<guidance::ObstacleId>(i + 1);
    internal::visit_obstacle(obstacles[i], o);
    obstacles[i].finish();
    s.obstacles.push_back(o);
  }
  {
    Reader r = top.section("avoidance");
    internal::visit_avoidance(r, s.guidance.avoidance);
    r.finish();
  }
  {
    Reader r = top.section("formation_keeping");
    internal::visit_formation_keeping(r, s.guidance.formation);
    r.finish();
  }
  {
    Reader r = top.section("radar");
    internal::visit_radar(r, s.radar);
    r.finish();
  }
  {
    Reader r = top.section("safety");
    internal::visit_safety(r, s);
    r.finish();
  }
  {
    Reader r = top.section("separation");
    internal::visit_separation(r, s.guidance.separation);
    r.finish();
  }
  std::vector<AgentEntry> entries;
  for (Reader& item : top.list("agents")) entries.push_back(read_agent(ctx, item, s.vehicle));
  Reader faults = top.section("faults");  // read once the agents are known
  s.network.enabled = top.has("network");
  Reader network = top.section("network");
  top.finish();

  check_speeds(ctx, "vehicle", s.vehicle);
  for (const AgentEntry& e : entries) {
    if (e.has_vehicle) check_speeds(ctx, e.path + ".vehicle", e.limits);
  }
  if (s.formations.empty()) {
    resolve_agents(ctx, s, count_given, entries);
  } else {
    resolve_listed_agents(ctx, s, listed_count_given, entries);
  }
  const int agent_count = static_cast<int>(s.agents.size());
  if (const std::uint64_t ticks = last_tick(s) + 1;
      static_cast<std::uint64_t>(agent_count) * ticks > kMaxAgentTicks) {
    ctx.fail_at("time.duration_s", std::to_string(agent_count) + " agents × " +
                                       std::to_string(ticks) + " ticks (" +
                                       format_number(s.duration) + " s / " + format_number(s.dt) +
                                       " s) is more than the " + std::to_string(kMaxAgentTicks) +
                                       " agent-ticks a run record may hold");
  }
  internal::visit_faults(faults, s.faults, agent_count);
  faults.finish();
  resolve_fault_plan(ctx, s.faults);
  read_network(ctx, network, s.network, agent_count);
  network.finish();

  report_first(ctx, "vehicle", guidance::validate(s.vehicle));
  for (const AgentEntry& e : entries) {
    if (e.has_vehicle) report_first(ctx, e.path + ".vehicle", guidance::validate(e.limits));
  }
  report_first(ctx, "avoidance", guidance::validate(s.guidance.avoidance));
  report_first(ctx, "goal", guidance::validate(s.guidance.goal));
  report_first(ctx, "formation_keeping", guidance::validate(s.guidance.formation));
  report_first(ctx, "separation", guidance::validate(s.guidance.separation));
  const std::vector<std::string> swarm_problems = guidance::validate(to_swarm_spec(s));
  if (!swarm_problems.empty()) throw ScenarioError(ctx.file(), 0, "", swarm_problems.front());

  add_warnings(s, ctx.warnings());
  s.warnings = ctx.warnings();
  return s;
}

// Where each of the first two documents of text starts (fewer when it has fewer): the mark of
// its start, and of its first node (the start's when it has none). Not YAML::LoadAll: in
// yaml-cpp 0.7 it never returns on a document that starts with a stray ',' (the parser stops
// consuming and yields empty documents without end, gigabytes in seconds).
struct DocumentStart {
  YAML::Mark start;
  YAML::Mark first_node;
  bool has_node = false;
};

class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<DocumentStart> documents;
  void OnDocumentStart(const YAML::Mark& mark) override { documents.push_back({mark, mark}); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& /*value*/) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                  YAML::EmitterStyle::value /*style*/) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (documents.empty() || documents.back().has_node) return;
    documents.back().first_node = mark;
    documents.back().has_node = true;
  }
};

std::vector<DocumentStart> document_starts(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts handler;
  while (handler.documents.size() < 2 && parser.HandleNextDocument(handler)) {
  }
  return handler.documents;
}

// A key given twice in one map of the file, at the line of its second occurrence. One pass over
// the tree (a hash set per map), without recursion: the nesting depth is the file's choice. A
// collection reached again through an alias (*a) is not walked again (aliases of aliases would
// make the walk exponential in the file's size); its position in the text identifies it.
void check_duplicate_keys(const std::string& file, const YAML::Node& root) {
  std::vector<std::pair<YAML::Node, std::string>> todo = {{root, ""}};
  std::unordered_set<int> walked;  // Mark::pos of the collections walked
  while (!todo.empty()) {
    const YAML::Node node = todo.back().first;
    const std::string path = std::move(todo.back().second);
    todo.pop_back();
    if (!node.IsSequence() && !node.IsMap()) continue;
    if (!node.Mark().is_null() && !walked.insert(node.Mark().pos).second) continue;
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        todo.emplace_back(node[i], path + "[" + std::to_string(i) + "]");
      }
      continue;
    }
    std::unordered_map<std::string, int> lines;  // key -> 1-based line of its first occurrence
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;  // by value: the iterator's pair is a temporary
      if (!key.IsScalar()) continue;     // refused by the reader, naming the key's place
      const std::string key_path = path.empty() ? key.Scalar() : path + "." + key.Scalar();
      const int line = key.Mark().is_null() ? 0 : key.Mark().line + 1;
      const auto [first, inserted] = lines.emplace(key.Scalar(), line);
      if (!inserted) {
        throw ScenarioError(
            file, line, key_path,
            "duplicate key (first given at line " + std::to_string(first->second) + ")");
      }
      todo.emplace_back(it->second, key_path);
    }
  }
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key,
                             const std::string& message)
    : std::runtime_error(
          format_error(file, line > 0 ? ":" + std::to_string(line) : std::string(), key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

ScenarioError::ScenarioError(std::string file, std::string override_text, std::string key,
                             const std::string& message)
    : std::runtime_error(format_error(file, ": --set " + override_text, key, message)),
      file_(std::move(file)),
      key_(std::move(key)),
      override_text_(std::move(override_text)) {}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, 0, "", "cannot read the scenario file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) {
    const int error = errno;
    throw ScenarioError(path, 0, "",
                        "cannot open the scenario file: " +
                            std::error_code(error, std::generic_category()).message());
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, 0, "", "cannot read the scenario file");
  return load_scenario_text(text.str(), path, overrides);
}

Scenario load_scenario_text(const std::string& text, const std::string& path,
                            const std::vector<std::string>& overrides) {
  Context ctx(path);
  YAML::Node root;
  std::vector<DocumentStart> documents;
  try {
    documents = document_starts(text);
    if (documents.size() == 2 && documents[1].start.pos == documents[0].start.pos) {
      // The parser did not move (a stray ',' where a document should start).
      throw YAML::ParserException(documents[0].start,
                                  "unexpected ',' or ']' where a document starts");
    }
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(
        path, e.mark.is_null() ? 0 : e.mark.line + 1, "",
        "YAML syntax error: " + e.msg +
            (e.mark.is_null() ? std::string()
                              : " (column " + std::to_string(e.mark.column + 1) + ")"));
  }
  if (documents.size() > 1) {
    const YAML::Mark mark = documents[1].first_node;
    throw ScenarioError(path, mark.is_null() ? 0 : mark.line + 1, "",
                        "more than one YAML document (---): a scenario file holds one");
  }
  if (documents.empty() || root.IsNull()) {
    throw ScenarioError(path, 0, "",
                        "the file is empty: a scenario needs at least schema_version and name");
  }
  if (!root.IsMap()) {
    ctx.fail("", root.Mark(),
             "a scenario file is a map of sections (key: value lines, starting with "
             "'schema_version: 1')");
  }

  // Before the overrides, which would take the blame for what they did not write.
  check_duplicate_keys(path, root);
  try {
    for (const std::string& o : overrides) internal::apply_override(ctx, root, o);
    Scenario s = read_tree(ctx, root);
    s.source_path = path;
    return s;
  } catch (const YAML::Exception& e) {
    // Not expected (the reader checks node types first); reported rather than leaked.
    throw ScenarioError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                        "unexpected YAML error: " + e.msg);
  }
}

}  // namespace skein::scenario

#include "skein/sim/run_folder.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/summary.hpp"

namespace skein::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Doubles with 17 significant digits: parsing the text gives back the same bits. The text of
// printf's "%.17g" (to_chars with a precision is specified as that), several times faster: with
// hundreds of agents, formatting states.csv took longer than the flight.
void put_double(std::string& out, double v) {
  char buf[40];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

void put_uint(std::string& out, std::uint64_t v) { out += std::to_string(v); }

// A comma and each value, for the columns after the first.
void add_doubles(std::string& out, std::initializer_list<double> values) {
  for (double v : values) {
    out += ',';
    put_double(out, v);
  }
}

void add_uints(std::string& out, std::initializer_list<std::uint64_t> values) {
  for (std::uint64_t v : values) {
    out += ',';
    put_uint(out, v);
  }
}

// A CSV field, quoted (with doubled quotes) when it holds a comma, quote or line break.
std::string csv_field(const std::string& s, bool always_quote = false) {
  if (!always_quote && s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

std::string states_csv(const RunRecord& rec) {
  std::string out;
  out.reserve(rec.states.size() * 220 + 256);
  out += kStatesHeader;
  out += '\n';
  for (const AgentTickRecord& r : rec.states) {
    put_uint(out, r.tick);
    add_doubles(out, {r.t});
    add_uints(out, {r.id});
    add_doubles(out, {r.state.p_W.x(), r.state.p_W.y(), r.state.p_W.z(), r.state.V, r.state.gamma,
                      r.state.psi});
    out += ',';
    out += guidance::to_string(r.mode);
    add_uints(out, {r.group, r.leader});
    add_doubles(out, {r.command.V_c, r.command.gamma_c, r.command.psi_c, r.omega_cmd});
    out += r.alive ? ",1" : ",0";
    out += r.arrived ? ",1\n" : ",0\n";
  }
  return out;
}

std::string separations_csv(const RunRecord& rec) {
  const std::vector<guidance::AgentId> ids = agent_ids(rec);
  const std::size_t n_o = rec.scenario.obstacles.size();
  std::string out = "tick,t_s";
  for (guidance::AgentId a : ids) {
    for (const guidance::Obstacle& o : rec.scenario.obstacles) {
      out += ",d_" + std::to_string(a) + "_" + std::to_string(o.id) + "_m";
    }
  }
  out += ",min_inter_agent_m,closest_a,closest_b\n";
  for (const SeparationRecord& s : rec.separations) {
    if (s.obstacle_distance.size() != ids.size() * n_o) {
      throw std::runtime_error("separations of tick " + std::to_string(s.tick) + ": " +
                               std::to_string(s.obstacle_distance.size()) +
                               " distances, expected " + std::to_string(ids.size() * n_o));
    }
    put_uint(out, s.tick);
    add_doubles(out, {s.t});
    for (double d : s.obstacle_distance) {
      out += ',';
      put_double(out, d);
    }
    add_doubles(out, {s.min_inter_agent});
    add_uints(out, {s.closest_a, s.closest_b});
    out += '\n';
  }
  return out;
}

std::string events_csv(const RunRecord& rec) {
  std::string out = kEventsHeader;
  out += '\n';
  for (const EventRecord& e : rec.events) {
    put_double(out, e.t);
    add_uints(out, {e.tick});
    out += ',' + csv_field(e.type);
    add_uints(out, {e.group, e.agent, e.leader});
    out += ',';
    for (std::size_t i = 0; i < e.members.size(); ++i) {
      if (i > 0) out += ' ';
      put_uint(out, e.members[i]);
    }
    out += ',' + std::to_string(static_cast<int>(e.side)) + ',' + csv_field(e.plane);
    add_uints(out, {e.commanding});
    add_doubles(out, {e.omega_c, e.omega_lim});
    add_uints(out, {e.parent});
    out += ',' + csv_field(e.detail, true) + '\n';
  }
  return out;
}

}  // namespace

void write_folder_atomically(const std::string& dir, FolderKind kind, bool overwrite,
                             const std::function<void(const std::string&)>& fill) {
  const fs::path target = normalized_path(dir);
  if (target.empty() || !target.has_filename()) {
    throw std::runtime_error("folder '" + dir + "': not a usable folder name");
  }
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(target, ec));
  if (exists) {
    if (!fs::is_directory(target)) {
      throw std::runtime_error("folder '" + dir + "' exists and is not a directory");
    }
    if (!fs::is_empty(target) && !overwrite) {
      throw std::runtime_error("folder '" + dir +
                               "' exists and is not empty (choose another folder or overwrite)");
    }
    if (!fs::is_empty(target)) {
      // Checked again here (prepare_output_folder() did before the work): replaced only if it
      // still holds nothing but what Skein wrote.
      const std::string why = why_not_ours(target.string());
      if (!why.empty()) {
        throw std::runtime_error("folder '" + dir + "' is not replaced: " + why);
      }
    }
  }

  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  const fs::path partial = target.string() + ".partial-" + pid;
  try {
    if (target.has_parent_path()) fs::create_directories(target.parent_path());
    fs::remove_all(partial);  // a leftover of an earlier process with the same pid
    fs::create_directory(partial);

    fill(partial.string());
    write_manifest(partial.string(), kind);

    if (!fs::exists(fs::symlink_status(target, ec))) {
      fs::rename(partial, target);
    } else if (fs::is_empty(target)) {
      fs::remove(target);
      fs::rename(partial, target);
    } else {
      // overwrite: move the old folder aside, put the new one in place, then drop the old one.
      const fs::path old = target.string() + ".old-" + pid;
      fs::remove_all(old);
      fs::rename(target, old);
      try {
        fs::rename(partial, target);
      } catch (...) {
        std::error_code restore_ec;
        fs::rename(old, target, restore_ec);
        throw;
      }
      fs::remove_all(old, ec);
    }
  } catch (const std::exception& e) {
    fs::remove_all(partial, ec);
    throw std::runtime_error("writing folder '" + dir + "' failed: " + e.what());
  }
}

void write_run_folder(const std::string& dir, const RunRecord& rec,
                      const std::string& scenario_yaml, const WriteOptions& opts) {
  write_folder_atomically(
      dir, FolderKind::kRun, opts.overwrite, [&](const std::string& partial_dir) {
        const fs::path partial(partial_dir);
        write_file((partial / "scenario.yaml").string(), scenario_yaml);
        write_file((partial / "states.csv").string(), states_csv(rec));
        write_file((partial / "separations.csv").string(), separations_csv(rec));
        write_file((partial / "events.csv").string(), events_csv(rec));
        write_file((partial / "summary.json").string(), summarize(rec).dump(2) + "\n");
        if (opts.plots) render_plots(partial.string(), rec);
      });
}

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A JSON number with a printf format, or "-" for null/missing.
std::string num(const json& j, const char* f = "%.1f") {
  return j.is_number() ? fmt(f, j.get<double>()) : std::string("-");
}

json abs_of(const json& j) { return j.is_number() ? json(std::fabs(j.get<double>())) : j; }

std::string members_text(const json& m) {
  std::string s = "{";
  if (m.is_array()) {
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (i > 0) s += ",";
      s += std::to_string(m[i].get<long long>());
    }
  }
  return s + "}";
}

std::string side_text(const json& side, const json& plane) {
  const int s = side.is_number() ? side.get<int>() : 0;
  const bool vertical = plane.is_string() && plane.get<std::string>() == "vertical";
  if (s == 0) return "none";
  if (vertical) return s > 0 ? "up" : "down";
  return s > 0 ? "left" : "right";
}

std::string str(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_null()) return "-";
  return j.dump();
}

}  // namespace

std::string text_summary(const json& s) {
  std::string out;
  const json sc = s.value("scenario", json::object());
  const json ov = s.value("overall", json::object());
  out += "scenario    " + str(sc.value("name", json())) + "  (hash " +
         str(sc.value("hash", json())) + ", " + str(sc.value("source", json())) + ")\n";
  out += "run         " + str(s.value("ticks", json())) + " ticks, " +
         num(s.value("end_time_s", json()), "%.2f") + " s at dt " +
         num(s.value("dt_s", json()), "%g") + " s, producer " + str(s.value("producer", json())) +
         "\n";

  const json avoidance = s.value("avoidance", json::array());
  if (avoidance.empty()) out += "decision    no avoidance\n";
  for (const json& a : avoidance) {
    out += "decision    t=" + num(a.value("start_s", json()), "%.2f") + " s group " +
           str(a.value("group", json())) + ": " + str(a.value("decision", json())) + ", side " +
           side_text(a.value("side", json()), a.value("plane", json())) + ", commanding UAV " +
           str(a.value("commanding", json())) + ", |omega_c| " +
           num(abs_of(a.value("omega_c_radps", json())), "%.4f") + " vs omega_lim " +
           num(a.value("omega_lim_radps", json()), "%.4f") + " rad/s, until " +
           (a.value("end_s", json()).is_number() ? num(a["end_s"], "%.2f") + " s"
                                                 : std::string("the end")) +
           "\n";
  }
  for (const json& sp : s.value("splits", json::array())) {
    out += "split       t=" + num(sp.value("time_s", json()), "%.2f") + " s group " +
           str(sp.value("parent", json())) + " ->";
    bool first = true;
    for (const json& g : sp.value("groups", json::array())) {
      out += first ? " " : "; ";
      first = false;
      out += "group " + str(g.value("id", json())) + " " +
             members_text(g.value("members", json())) + " leader " +
             str(g.value("leader", json())) + " " +
             side_text(g.value("side", json()), json("horizontal"));
    }
    out += "\n";
  }
  std::string groups;
  for (const json& g : s.value("groups", json::array())) {
    if (!groups.empty()) groups += "; ";
    groups += "group " + str(g.value("id", json())) + " " +
              members_text(g.value("members", json())) + " leader " +
              str(g.value("leader", json())) + " " + str(g.value("mode", json()));
  }
  out += "groups      " + (groups.empty() ? std::string("-") : groups) + "\n";

  const json rp = ov.value("safety_radius_m", json());
  std::string dists;
  for (const json& a : s.value("agents", json::array())) {
    const json d = a.value("min_obstacle_distance_m", json());
    if (!dists.empty()) dists += ", ";
    dists += "UAV " + str(a.value("id", json())) + " " + num(d);
    const json v = a.value("violations", json());
    if (v.is_number() && v.get<double>() > 0.0) dists += " (!)";  // inside some obstacle's R_p
  }
  out += "min dist    " + (dists.empty() ? std::string("-") : dists) + " m  (R_p " + num(rp, "%g") +
         " m)\n";
  out += "violations  " + str(ov.value("violations", json())) + " agent-ticks inside R_p, " +
         str(ov.value("separation_violations", json())) +
         " ticks below the inter-agent minimum (closest pair " +
         num(ov.value("min_inter_agent_distance_m", json())) + " m)\n";
  out += "slot error  max " + num(ov.value("max_slot_error_m", json()), "%.2f") + " m\n";

  int reached = 0;
  int total = 0;
  for (const json& a : s.value("agents", json::array())) {
    ++total;
    if (a.value("reached_goal", false)) ++reached;
  }
  const std::size_t n_lost = ov.value("lost_agents", json::array()).size();
  if (ov.value("all_reached_goal", false)) {
    out += "goal        all " + std::to_string(total - static_cast<int>(n_lost)) +
           (n_lost > 0 ? " not lost" : "") +
           " reached, the last at t=" + num(ov.value("time_to_goal_s", json()), "%.2f") + " s\n";
  } else {
    out += "goal        " + std::to_string(reached) + " of " + std::to_string(total) + " reached\n";
  }
  std::string lost;
  for (const json& a : s.value("agents", json::array())) {
    if (a.value("lost", false)) {
      if (!lost.empty()) lost += ", ";
      lost += "UAV " + str(a.value("id", json())) +
              " (last logged at t=" + num(a.value("last_row_s", json()), "%.2f") + " s)";
    }
  }
  if (!lost.empty()) {
    out += "lost        " + lost + "; the goal line counts the others\n";
  }
  if (!ov.value("complete", true)) {
    out += "INCOMPLETE  the record does not cover the whole run (see missing)\n";
  }
  for (const json& m : s.value("missing", json::array())) {
    out += "missing     ticks " + str(m.value("first_tick", json())) + ".." +
           str(m.value("last_tick", json())) + " (t " + num(m.value("from_s", json()), "%.2f") +
           "–" + num(m.value("to_s", json()), "%.2f") +
           " s) are not in the record: " + m.value("why", std::string()) + "\n";
  }
  const json tm = s.value("timing", json());
  if (tm.is_object()) {
    const json age = tm.value("state_age_ms", json::object());
    out += "timing      " + str(tm.value("mode", json())) + " at " +
           num(tm.value("rate_hz", json()), "%g") + " Hz" +
           (tm.value("speedup", json()).is_number() ? " x" + num(tm["speedup"], "%g") : "") +
           ": state age p50 " + num(age.value("p50", json()), "%.2f") + " / p99 " +
           num(age.value("p99", json()), "%.2f") + " ms, " +
           str(tm.value("missed_deadlines", json())) + " missed deadlines, " +
           str(tm.value("decision_mismatches", json())) + " decision mismatches\n";
    out += "pace        " + num(tm.value("ticks_per_s", json()), "%.0f") + " ticks/s over " +
           num(tm.value("wall_s", json()), "%.2f") + " s wall; launch -> first tick " +
           num(tm.value("launch_to_first_tick_s", json()), "%.2f") + " s\n";
  }
  return out;
}

}  // namespace skein::sim

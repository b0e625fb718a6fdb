#include "skein/sim/plots.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "skein/sim/output_paths.hpp"
#include "skein/sim/summary.hpp"

namespace skein::sim {
namespace {

namespace fs = std::filesystem;
using guidance::AgentId;

constexpr std::size_t kMaxPointsPerAgent = 2000;
constexpr int kCirclePoints = 180;

// The full path of gnuplot on PATH, or empty.
std::string find_gnuplot() {
  const char* env = std::getenv("PATH");
  const std::string path = env != nullptr ? env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    const std::string d = end > begin ? path.substr(begin, end - begin) : std::string(".");
    const std::string candidate = d + "/gnuplot";
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    begin = end + 1;
  }
  return {};
}

std::string required_gnuplot() {
  std::string path = find_gnuplot();
  if (path.empty()) {
    throw std::runtime_error(
        "gnuplot not found: install the Debian package gnuplot-nox (or pass --no-plots)");
  }
  return path;
}

// Runs `gnuplot script` with dir as working directory; throws with gnuplot's output on failure.
void run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script) {
  int fds[2];
  if (::pipe(fds) != 0) {
    throw std::runtime_error(std::string("gnuplot: pipe failed: ") + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("gnuplot: fork failed: ") + std::strerror(err));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::close(fds[0]);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[1]);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) {
      ::dup2(null_fd, STDIN_FILENO);
      ::close(null_fd);
    }
    if (::chdir(dir.c_str()) != 0) {
      static const char kMsg[] = "gnuplot: cannot enter the run folder\n";
      ssize_t ignored = ::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
      (void)ignored;
      ::_exit(126);
    }
    char* const argv[] = {const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script.c_str()),
                          nullptr};
    ::execv(gnuplot.c_str(), argv);
    static const char kMsg[] = "gnuplot: exec failed\n";
    ssize_t ignored = ::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
    (void)ignored;
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string output;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("gnuplot: waitpid failed: ") + std::strerror(errno));
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error("gnuplot failed on " + script + " in " + dir + " (" + how + "):\n" +
                             output);
  }
}

std::string g(double v) {
  if (!std::isfinite(v)) return "?";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string g1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// A gnuplot single-quoted string (no escapes inside; a quote is doubled).
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += '\'';
    if (c == '\n' || c == '\r') {
      q += ' ';
      continue;
    }
    q += c;
  }
  return q + "'";
}

// A gnuplot double-quoted string: backslash and quote escaped, line breaks as \n.
std::string dquoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') {
      q += '\\';
      q += c;
    } else if (c == '\n') {
      q += "\\n";
    } else if (c != '\r') {
      q += c;
    }
  }
  return q + "\"";
}

// 1, 2 or 5 times a power of ten, at least x (x > 0; 1 otherwise).
double nice_step(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= x) return m * p;
  }
  return 10.0 * p;
}

// Indices 0, stride, 2·stride, … and the last one: at most about max_points of n.
std::vector<std::size_t> decimate(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  for (std::size_t i = 0; i < n; i += stride) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

std::vector<AgentId> agent_ids(const RunRecord& rec) {
  std::vector<AgentId> ids;
  for (const guidance::AgentSpec& a : rec.scenario.agents) ids.push_back(a.id);
  if (ids.empty()) {
    for (const AgentTickRecord& r : rec.states) {
      if (std::find(ids.begin(), ids.end(), r.id) == ids.end()) ids.push_back(r.id);
    }
  }
  return ids;
}

// The state record of agent id at tick, or nullptr (states are tick-major).
const AgentTickRecord* find_state(const RunRecord& rec, std::uint64_t tick, AgentId id) {
  const auto first =
      std::lower_bound(rec.states.begin(), rec.states.end(), tick,
                       [](const AgentTickRecord& r, std::uint64_t t) { return r.tick < t; });
  for (auto it = first; it != rec.states.end() && it->tick == tick; ++it) {
    if (it->id == id) return &*it;
  }
  for (const AgentTickRecord& r : rec.states) {  // not sorted after all
    if (r.tick == tick && r.id == id) return &r;
  }
  return nullptr;
}

// Where an event happened: the position of its leader (else its agent, else its commanding
// vehicle) at its tick.
const AgentTickRecord* event_position(const RunRecord& rec, const EventRecord& e) {
  for (AgentId id : {e.leader, e.agent, e.commanding}) {
    if (id == guidance::kNoAgent) continue;
    if (const AgentTickRecord* r = find_state(rec, e.tick, id)) return r;
  }
  return nullptr;
}

std::string outcome(const nlohmann::json& s) {
  const nlohmann::json& ov = s["overall"];
  std::string out;
  const std::size_t n_splits = s["splits"].size();
  if (n_splits == 1) {
    out = "split into " + std::to_string(s["splits"][0]["groups"].size()) + " groups";
  } else if (n_splits > 1) {
    out = std::to_string(n_splits) + " splits";
  } else if (!s["avoidance"].empty()) {
    out = "formation preserved";
  } else {
    out = "no avoidance";
  }
  if (ov["min_obstacle_distance_m"].is_number()) {
    out += ", min distance " + g1(ov["min_obstacle_distance_m"].get<double>()) + " m";
    if (ov["safety_radius_m"].is_number()) {
      out += " (R_p " + g(ov["safety_radius_m"].get<double>()) + " m)";
    }
  }
  const auto violations = ov["violations"].get<std::uint64_t>();
  if (violations > 0) out += ", " + std::to_string(violations) + " violation ticks";
  if (ov["all_reached_goal"].get<bool>()) {
    out += ", all reached the goal";
    if (ov["time_to_goal_s"].is_number()) {
      out += " at " + g1(ov["time_to_goal_s"].get<double>()) + " s";
    }
  } else {
    std::size_t reached = 0;
    for (const nlohmann::json& a : s["agents"]) {
      if (a["reached_goal"].get<bool>()) ++reached;
    }
    out += ", " + std::to_string(reached) + " of " + std::to_string(s["agents"].size()) +
           " reached the goal";
  }
  return out;
}

constexpr char kTerminal[] = "set terminal pngcairo size 1200,800 noenhanced font 'Sans,11'\n";

}  // namespace

bool gnuplot_available() { return !find_gnuplot().empty(); }

void run_gnuplot_script(const std::string& dir, const std::string& script) {
  run_gnuplot(required_gnuplot(), dir, script);
}

void render_plots(const std::string& dir, const RunRecord& rec) {
  const std::string gnuplot = required_gnuplot();
  const fs::path out(dir);
  const scenario::Scenario& sc = rec.scenario;
  const nlohmann::json summary = summarize(rec);
  const std::string name = sc.name.empty() ? std::string("run") : sc.name;
  const std::vector<AgentId> ids = agent_ids(rec);
  const std::size_t n_a = ids.size();
  const std::size_t n_o = sc.obstacles.size();

  // --- trajectories (decimated), one gnuplot index block per agent with data.
  std::vector<std::vector<const AgentTickRecord*>> per_agent(n_a);
  for (const AgentTickRecord& r : rec.states) {
    if (!r.alive) continue;
    const auto it = std::find(ids.begin(), ids.end(), r.id);
    if (it == ids.end()) continue;
    per_agent[static_cast<std::size_t>(it - ids.begin())].push_back(&r);
  }
  std::string traj = "# t_s x_m y_m z_m, one block per agent\n";
  std::vector<std::pair<AgentId, int>> blocks;  // agent id, gnuplot index
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // x extent of the whole flight, and of the encounter (obstacles at closest approach and the
  // guidance transition points): the encounter gets a zoomed panel when it is much smaller.
  double full_x_lo = sc.goal_W.x();
  double full_x_hi = sc.goal_W.x();
  double full_y_lo = sc.goal_W.y();
  double full_y_hi = sc.goal_W.y();
  double zoom_x_lo = kInf;
  double zoom_x_hi = -kInf;
  double z_lo = std::numeric_limits<double>::infinity();
  double z_hi = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < n_a; ++a) {
    if (per_agent[a].empty()) continue;
    if (!blocks.empty()) traj += "\n\n";
    blocks.emplace_back(ids[a], static_cast<int>(blocks.size()));
    traj += "# UAV " + std::to_string(ids[a]) + "\n";
    for (std::size_t i : decimate(per_agent[a].size(), kMaxPointsPerAgent)) {
      const AgentTickRecord& r = *per_agent[a][i];
      traj += g(r.t) + " " + g(r.state.p_W.x()) + " " + g(r.state.p_W.y()) + " " +
              g(r.state.p_W.z()) + "\n";
    }
    for (const AgentTickRecord* r : per_agent[a]) {
      z_lo = std::min(z_lo, r->state.p_W.z());
      z_hi = std::max(z_hi, r->state.p_W.z());
      full_x_lo = std::min(full_x_lo, r->state.p_W.x());
      full_y_lo = std::min(full_y_lo, r->state.p_W.y());
      full_y_hi = std::max(full_y_hi, r->state.p_W.y());
      full_x_hi = std::max(full_x_hi, r->state.p_W.x());
    }
  }
  write_file((out / "trajectory.dat").string(), traj);

  // --- obstacles: at the time of closest approach to any agent.
  std::string obstacles = "# x_m y_m R_p_m R_g_m id (at the time of closest approach)\n";
  std::string guard = "# R_g circles\n";
  std::string tracks =
      "# moving obstacles: the track while some UAV is within the recognition range\n";
  bool any_moving = false;
  const double eps_g = sc.guidance.avoidance.eps_g;
  std::string labels;
  for (std::size_t o = 0; o < n_o; ++o) {
    const guidance::Obstacle& ob = sc.obstacles[o];
    double best = std::numeric_limits<double>::infinity();
    double t_best = 0.0;
    const double track_range =
        std::max(sc.guidance.avoidance.recognition_range, 3.0 * (1.0 + eps_g) * ob.safety_radius);
    double t_near_first = kInf;  // the span in which some UAV is within track_range
    double t_near_last = -kInf;
    for (const SeparationRecord& s : rec.separations) {
      if (s.obstacle_distance.size() != n_a * n_o) continue;
      for (std::size_t a = 0; a < n_a; ++a) {
        const double d = s.obstacle_distance[a * n_o + o];
        if (d < best) {
          best = d;
          t_best = s.t;
        }
        if (d <= track_range) {
          t_near_first = std::min(t_near_first, s.t);
          t_near_last = std::max(t_near_last, s.t);
        }
      }
    }
    const Eigen::Vector3d c = ob.position_at(t_best);
    const double r_g = (1.0 + eps_g) * ob.safety_radius;
    zoom_x_lo = std::min(zoom_x_lo, c.x() - r_g);
    zoom_x_hi = std::max(zoom_x_hi, c.x() + r_g);
    obstacles += g(c.x()) + " " + g(c.y()) + " " + g(ob.safety_radius) + " " + g(r_g) + " " +
                 std::to_string(ob.id) + "\n";
    if (o > 0) guard += "\n";
    for (int k = 0; k <= kCirclePoints; ++k) {
      const double a = 2.0 * guidance::kPi * k / kCirclePoints;
      guard += g(c.x() + r_g * std::cos(a)) + " " + g(c.y() + r_g * std::sin(a)) + "\n";
    }
    labels += "set label " + quoted("obstacle " + std::to_string(ob.id)) + " at " + g(c.x()) + "," +
              g(c.y()) + " center front font 'Sans,9'\n";
    if (ob.v_W.norm() > 0.0 && t_near_first < t_near_last) {
      if (any_moving) tracks += "\n";
      any_moving = true;
      const Eigen::Vector3d p0 = ob.position_at(t_near_first);
      const Eigen::Vector3d p1 = ob.position_at(t_near_last);
      tracks += g(p0.x()) + " " + g(p0.y()) + "\n" + g(p1.x()) + " " + g(p1.y()) + "\n";
    }
  }
  write_file((out / "obstacles.dat").string(), obstacles);
  write_file((out / "guard_circles.dat").string(), guard);
  if (any_moving) write_file((out / "obstacle_tracks.dat").string(), tracks);
  write_file((out / "goal.dat").string(),
             "# goal x_m y_m\n" + g(sc.goal_W.x()) + " " + g(sc.goal_W.y()) + "\n");

  // --- guidance transition points and splits.
  std::string starts = "# x_m y_m t_s group: leader at avoid_start\n";
  std::string ends = "# x_m y_m t_s group: leader at avoid_end\n";
  std::string splits = "# x_m y_m t_s group: new leader at split\n";
  std::size_t n_starts = 0;
  std::size_t n_ends = 0;
  std::size_t n_splits = 0;
  for (const EventRecord& e : rec.events) {
    std::string* target = nullptr;
    if (e.type == "avoid_start") {
      target = &starts;
      ++n_starts;
    } else if (e.type == "avoid_end") {
      target = &ends;
      ++n_ends;
    } else if (e.type == "split") {
      target = &splits;
      ++n_splits;
    } else {
      continue;
    }
    const AgentTickRecord* r = event_position(rec, e);
    if (r == nullptr) continue;
    zoom_x_lo = std::min(zoom_x_lo, r->state.p_W.x());
    zoom_x_hi = std::max(zoom_x_hi, r->state.p_W.x());
    *target += g(r->state.p_W.x()) + " " + g(r->state.p_W.y()) + " " + g(e.t) + " " +
               std::to_string(e.group) + "\n";
  }
  if (n_starts > 0) write_file((out / "avoid_start.dat").string(), starts);
  if (n_ends > 0) write_file((out / "avoid_end.dat").string(), ends);
  if (n_splits > 0) write_file((out / "splits.dat").string(), splits);

  // --- trajectory.png
  std::vector<std::string> series;
  if (n_o > 0) {
    series.push_back(
        "'obstacles.dat' using 1:2:3 with circles lc rgb '#cc3333' "
        "title 'safety circle R_p'");
    series.push_back(
        "'guard_circles.dat' using 1:2 with lines dt 2 lw 1.5 lc rgb '#cc3333' "
        "title " +
        quoted("guidance circle R_g = (1+eps_g) R_p, eps_g = " + g(eps_g)));
  }
  if (any_moving) {
    series.push_back(
        "'obstacle_tracks.dat' using 1:2 with lines lw 0.5 lc rgb '#cc3333' "
        "title 'obstacle track (within R_rcg of a UAV)'");
  }
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    series.push_back("'trajectory.dat' index " + std::to_string(blocks[b].second) +
                     " using 2:3 with lines lw 1.5 lt " + std::to_string(b + 1) + " title " +
                     quoted("UAV " + std::to_string(blocks[b].first)));
  }
  series.push_back("'goal.dat' using 1:2 with points pt 3 ps 2.5 lc rgb 'black' title 'goal'");
  if (n_starts > 0) {
    series.push_back(
        "'avoid_start.dat' using 1:2 with points pt 9 ps 1.8 lc rgb '#202020' "
        "title 'avoid start (leader)'");
  }
  if (n_ends > 0) {
    series.push_back(
        "'avoid_end.dat' using 1:2 with points pt 7 ps 1.5 lc rgb '#202020' "
        "title 'avoid end (leader)'");
  }
  if (n_splits > 0) {
    series.push_back(
        "'splits.dat' using 1:2 with points pt 13 ps 2 lc rgb '#7030a0' "
        "title 'split (new leaders)'");
  }
  auto plot_command = [](const std::vector<std::string>& s) {
    std::string p = "plot \\\n";
    for (std::size_t i = 0; i < s.size(); ++i) {
      p += "  " + s[i] + (i + 1 < s.size() ? ", \\\n" : "\n");
    }
    return p;
  };
  const std::string common =
      "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset grid\nset datafile missing '?'\n"
      "set style fill transparent solid 0.25 border\n" +
      labels;
  const std::string full_title = dquoted(name + "\n" + outcome(summary));
  std::string script = std::string(kTerminal) + "set output 'trajectory.png'\n";
  // A long flight past a small obstacle is a thin strip at equal scaling: then the whole flight
  // goes on top and a zoom on the encounter (same scaling) below.
  const double margin = std::max(150.0, 0.15 * (zoom_x_hi - zoom_x_lo));
  const bool zoom = zoom_x_lo <= zoom_x_hi && full_x_lo < full_x_hi &&
                    (zoom_x_hi - zoom_x_lo + 2.0 * margin) < 0.7 * (full_x_hi - full_x_lo);
  if (zoom) {
    script += "set multiplot title " + full_title + "\n" + common +
              "unset key\nset title 'whole flight'\nset origin 0,0.66\nset ytics " +
              g(nice_step(0.5 * (full_y_hi - full_y_lo))) +
              "\n"
              "set size ratio -1 1,0.27\n" +
              plot_command(series) +
              "set title 'encounter (zoom, same scale in x and y)'\nset origin 0,0\n"
              "set size ratio -1 1,0.66\nset ytics autofreq\nset key below box opaque maxrows "
              "4\nset xrange [" +
              g(zoom_x_lo - margin) + ":" + g(zoom_x_hi + margin) + "]\n" + plot_command(series) +
              "unset multiplot\n";
  } else {
    script += "set title " + full_title + "\n" + common +
              "set size ratio -1\nset key below box opaque maxrows 4\n" + plot_command(series);
  }
  write_file((out / "plot_trajectory.gp").string(), script);

  // --- distance.png: each agent's distance to its nearest obstacle against time.
  std::string dist;
  series.clear();
  double d_max = 0.0;
  const std::size_t n_sep = rec.separations.size();
  std::set<std::size_t> rows;
  for (std::size_t i : decimate(n_sep, kMaxPointsPerAgent)) rows.insert(i);
  if (n_o > 0) {
    // Nearest-obstacle distance per agent and row; keep each agent's closest approach.
    std::vector<double> best(n_a, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> best_row(n_a, 0);
    auto nearest = [&](std::size_t row, std::size_t a) {
      const SeparationRecord& s = rec.separations[row];
      double m = std::numeric_limits<double>::infinity();
      if (s.obstacle_distance.size() != n_a * n_o) return m;
      for (std::size_t o = 0; o < n_o; ++o) {
        const double d = s.obstacle_distance[a * n_o + o];
        if (!std::isnan(d)) m = std::min(m, d);
      }
      return m;
    };
    for (std::size_t row = 0; row < n_sep; ++row) {
      for (std::size_t a = 0; a < n_a; ++a) {
        const double m = nearest(row, a);
        if (m < best[a]) {
          best[a] = m;
          best_row[a] = row;
        }
        if (std::isfinite(m)) d_max = std::max(d_max, m);
      }
    }
    for (std::size_t a = 0; a < n_a; ++a) {
      if (std::isfinite(best[a])) rows.insert(best_row[a]);
    }
    dist = "# t_s then the distance of each agent to its nearest obstacle [m]:";
    for (AgentId id : ids) {
      dist += " UAV";  // += piece by piece: GCC 12 -Wrestrict misfires on "literal" + string
      dist += std::to_string(id);
    }
    dist += "\n";
    for (std::size_t row : rows) {
      dist += g(rec.separations[row].t);
      for (std::size_t a = 0; a < n_a; ++a) {
        dist += ' ';
        dist += g(nearest(row, a));
      }
      dist += "\n";
    }
    for (std::size_t a = 0; a < n_a; ++a) {
      series.push_back("'distance.dat' using 1:" + std::to_string(a + 2) +
                       " with lines lw 1.5 lt " + std::to_string(a + 1) + " title " +
                       quoted("UAV " + std::to_string(ids[a])));
    }
  } else {
    dist = "# t_s min_inter_agent_m (no obstacles)\n";
    for (std::size_t row : rows) {
      const SeparationRecord& s = rec.separations[row];
      dist += g(s.t) + " " + g(s.min_inter_agent) + "\n";
      if (std::isfinite(s.min_inter_agent)) d_max = std::max(d_max, s.min_inter_agent);
    }
    series.push_back(
        "'distance.dat' using 1:2 with lines lw 1.5 lt 1 "
        "title 'closest pair of UAVs'");
  }
  if (rows.empty()) dist += "0 ?\n";
  write_file((out / "distance.dat").string(), dist);

  // One R_p line (and R_g line) per distinct safety radius, naming its obstacles when they
  // differ.
  std::vector<std::pair<double, std::string>> radii;  // R_p, obstacle ids
  for (const guidance::Obstacle& o : sc.obstacles) {
    auto it = std::find_if(radii.begin(), radii.end(),
                           [&o](const auto& r) { return r.first == o.safety_radius; });
    if (it == radii.end()) {
      radii.emplace_back(o.safety_radius, std::to_string(o.id));
    } else {
      it->second += "," + std::to_string(o.id);
    }
  }
  double r_g_max = 0.0;
  for (const auto& [r, which] : radii) {
    const double r_g = (1.0 + eps_g) * r;
    r_g_max = std::max(r_g_max, r_g);
    const std::string of = radii.size() > 1 ? " (obstacle " + which + ")" : std::string();
    series.push_back(g(r) + " with lines lw 2 lc rgb '#cc3333' title " +
                     quoted("R_p = " + g(r) + " m" + of));
    series.push_back(g(r_g) + " with lines dt 2 lw 1.5 lc rgb '#cc3333' title " +
                     quoted("R_g = " + g(r_g) + " m" + of));
  }
  if (n_o == 0) {
    r_g_max = sc.min_inter_agent;
    series.push_back(g(sc.min_inter_agent) + " with lines lw 2 lc rgb '#cc3333' title " +
                     quoted("minimum inter-agent distance = " + g(sc.min_inter_agent) + " m"));
  }
  // Up to the recognition range (where avoidance starts), or the data if it stays closer.
  const double window = std::max(sc.guidance.avoidance.recognition_range, 3.0 * r_g_max);
  double y_max = std::max(1.2 * r_g_max, 1.05 * std::min(d_max, window));
  if (!(y_max > 0.0)) y_max = 1.0;
  const double t_end = rec.end_time > 0.0 ? rec.end_time : 1.0;
  const std::string title =
      n_o > 0 ? name + ": distance of each UAV to its nearest obstacle"
              : name + ": distance between the closest pair of UAVs (no obstacles)";
  script = std::string(kTerminal) + "set output 'distance.png'\nset title " + quoted(title) +
           "\nset xlabel 't [s]'\nset ylabel 'distance [m]'\nset xrange [0:" + g(t_end) +
           "]\nset yrange [0:" + g(y_max) +
           "]\nset grid\nset key outside right top box opaque\n"
           "set datafile missing '?'\n" +
           plot_command(series);
  write_file((out / "plot_distance.gp").string(), script);

  // --- altitude.png for runs that change altitude.
  const bool three_d = z_hi - z_lo > 1e-6;
  if (three_d) {
    series.clear();
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      series.push_back("'trajectory.dat' index " + std::to_string(blocks[b].second) +
                       " using 1:4 with lines lw 1.5 lt " + std::to_string(b + 1) + " title " +
                       quoted("UAV " + std::to_string(blocks[b].first)));
    }
    script = std::string(kTerminal) + "set output 'altitude.png'\nset title " +
             quoted(name + ": altitude") +
             "\nset xlabel 't [s]'\nset ylabel 'z [m]'\nset grid\n"
             "set key outside right top box opaque\nset datafile missing '?'\n" +
             plot_command(series);
    write_file((out / "plot_altitude.gp").string(), script);
  }

  run_gnuplot(gnuplot, dir, "plot_trajectory.gp");
  run_gnuplot(gnuplot, dir, "plot_distance.gp");
  if (three_d) run_gnuplot(gnuplot, dir, "plot_altitude.gp");
  for (const char* png : {"trajectory.png", "distance.png"}) {
    if (!fs::exists(out / png)) {
      throw std::runtime_error("gnuplot did not write " + (out / png).string());
    }
  }
}

}  // namespace skein::sim

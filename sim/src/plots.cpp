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
// Above this many agents the key names no UAV (one entry for them all): a key of hundreds of
// entries would cover the plot.
constexpr std::size_t kMaxKeyAgents = 16;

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
      (void)!::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
      ::_exit(126);
    }
    char* const argv[] = {const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script.c_str()),
                          nullptr};
    ::execv(gnuplot.c_str(), argv);
    static const char kMsg[] = "gnuplot: exec failed\n";
    (void)!::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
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

// The title of the series of the a-th of n agents (id): "UAV id", or with more than
// kMaxKeyAgents one "n UAVs" entry on the first series and none on the others.
std::string agent_title(std::size_t a, std::size_t n, AgentId id) {
  if (n <= kMaxKeyAgents) return "title " + quoted("UAV " + std::to_string(id));
  return a == 0 ? "title " + quoted(std::to_string(n) + " UAVs (one line each)") : "notitle";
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
constexpr double kInf = std::numeric_limits<double>::infinity();

// What the data files hold that the plot scripts need.
struct PlotData {
  explicit PlotData(const Eigen::Vector3d& goal_W)
      : full_x_lo(goal_W.x()),
        full_x_hi(goal_W.x()),
        full_y_lo(goal_W.y()),
        full_y_hi(goal_W.y()) {}
  std::vector<std::pair<AgentId, int>> blocks;  // agent id, gnuplot index in trajectory.dat
  // x extent of the whole flight, and of the encounter (obstacles at closest approach and the
  // guidance transition points): the encounter gets a zoomed panel when it is much smaller.
  double full_x_lo, full_x_hi, full_y_lo, full_y_hi;
  double zoom_x_lo = kInf;
  double zoom_x_hi = -kInf;
  double z_lo = kInf;
  double z_hi = -kInf;
  std::string labels;       // gnuplot labels of the obstacles
  bool any_moving = false;  // obstacle_tracks.dat was written
  std::size_t n_starts = 0;
  std::size_t n_ends = 0;
  std::size_t n_splits = 0;
};

std::string plot_command(const std::vector<std::string>& s) {
  std::string p = "plot \\\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    p += "  " + s[i] + (i + 1 < s.size() ? ", \\\n" : "\n");
  }
  return p;
}

// One series per agent block of trajectory.dat, plotting the given columns ("2:3" or "1:4").
std::vector<std::string> trajectory_series(const PlotData& d, const std::string& columns) {
  std::vector<std::string> series;
  for (std::size_t b = 0; b < d.blocks.size(); ++b) {
    series.push_back("'trajectory.dat' index " + std::to_string(d.blocks[b].second) + " using " +
                     columns + " with lines lw 1.5 lt " + std::to_string(b + 1) + " " +
                     agent_title(b, d.blocks.size(), d.blocks[b].first));
  }
  return series;
}

// trajectory.dat (decimated): one gnuplot index block per agent with data.
void write_trajectories(const fs::path& out, const RunRecord& rec, const std::vector<AgentId>& ids,
                        PlotData& d) {
  std::vector<std::vector<const AgentTickRecord*>> per_agent(ids.size());
  for (const AgentTickRecord& r : rec.states) {
    if (!r.alive) continue;
    const auto it = std::find(ids.begin(), ids.end(), r.id);
    if (it == ids.end()) continue;
    per_agent[static_cast<std::size_t>(it - ids.begin())].push_back(&r);
  }
  std::string traj = "# t_s x_m y_m z_m, one block per agent\n";
  for (std::size_t a = 0; a < ids.size(); ++a) {
    if (per_agent[a].empty()) continue;
    if (!d.blocks.empty()) traj += "\n\n";
    d.blocks.emplace_back(ids[a], static_cast<int>(d.blocks.size()));
    traj += "# UAV " + std::to_string(ids[a]) + "\n";
    for (std::size_t i : decimate(per_agent[a].size(), kMaxPointsPerAgent)) {
      const AgentTickRecord& r = *per_agent[a][i];
      traj += g(r.t) + " " + g(r.state.p_W.x()) + " " + g(r.state.p_W.y()) + " " +
              g(r.state.p_W.z()) + "\n";
    }
    for (const AgentTickRecord* r : per_agent[a]) {
      d.z_lo = std::min(d.z_lo, r->state.p_W.z());
      d.z_hi = std::max(d.z_hi, r->state.p_W.z());
      d.full_x_lo = std::min(d.full_x_lo, r->state.p_W.x());
      d.full_y_lo = std::min(d.full_y_lo, r->state.p_W.y());
      d.full_y_hi = std::max(d.full_y_hi, r->state.p_W.y());
      d.full_x_hi = std::max(d.full_x_hi, r->state.p_W.x());
    }
  }
  write_file((out / "trajectory.dat").string(), traj);
}

// When obstacle o came closest to any agent, and the span in which some agent was within range.
struct Approach {
  double t_closest = 0.0;
  double t_near_first = kInf;
  double t_near_last = -kInf;
};

Approach closest_approach(const RunRecord& rec, std::size_t n_a, std::size_t o, double range) {
  const std::size_t n_o = rec.scenario.obstacles.size();
  Approach ap;
  double best = kInf;
  for (const SeparationRecord& s : rec.separations) {
    if (s.obstacle_distance.size() != n_a * n_o) continue;
    for (std::size_t a = 0; a < n_a; ++a) {
      const double d = s.obstacle_distance[a * n_o + o];
      if (d < best) {
        best = d;
        ap.t_closest = s.t;
      }
      if (d <= range) {
        ap.t_near_first = std::min(ap.t_near_first, s.t);
        ap.t_near_last = std::max(ap.t_near_last, s.t);
      }
    }
  }
  return ap;
}

// obstacles.dat, guard_circles.dat and obstacle_tracks.dat (moving obstacles, the track while some
// UAV is near): every obstacle at the time of its closest approach to any agent; then goal.dat.
void write_obstacles(const fs::path& out, const RunRecord& rec, std::size_t n_a, PlotData& d) {
  const scenario::Scenario& sc = rec.scenario;
  const guidance::AvoidanceParams& av = sc.guidance.avoidance;
  std::string obstacles = "# x_m y_m R_p_m R_g_m id (at the time of closest approach)\n";
  std::string guard = "# R_g circles\n";
  std::string tracks =
      "# moving obstacles: the track while some UAV is within the recognition range\n";
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
    const guidance::Obstacle& ob = sc.obstacles[o];
    const double r_g = guidance::guidance_radius(av, ob.safety_radius);
    const Approach ap = closest_approach(rec, n_a, o, std::max(av.recognition_range, 3.0 * r_g));
    const Eigen::Vector3d c = ob.position_at(ap.t_closest);
    d.zoom_x_lo = std::min(d.zoom_x_lo, c.x() - r_g);
    d.zoom_x_hi = std::max(d.zoom_x_hi, c.x() + r_g);
    obstacles += g(c.x()) + " " + g(c.y()) + " " + g(ob.safety_radius) + " " + g(r_g) + " " +
                 std::to_string(ob.id) + "\n";
    if (o > 0) guard += "\n";
    for (int k = 0; k <= kCirclePoints; ++k) {
      const double a = 2.0 * guidance::kPi * k / kCirclePoints;
      guard += g(c.x() + r_g * std::cos(a)) + " " + g(c.y() + r_g * std::sin(a)) + "\n";
    }
    d.labels += "set label " + quoted("obstacle " + std::to_string(ob.id)) + " at " + g(c.x()) +
                "," + g(c.y()) + " center front font 'Sans,9'\n";
    if (ob.v_W.norm() > 0.0 && ap.t_near_first < ap.t_near_last) {
      if (d.any_moving) tracks += "\n";
      d.any_moving = true;
      const Eigen::Vector3d p0 = ob.position_at(ap.t_near_first);
      const Eigen::Vector3d p1 = ob.position_at(ap.t_near_last);
      tracks += g(p0.x()) + " " + g(p0.y()) + "\n" + g(p1.x()) + " " + g(p1.y()) + "\n";
    }
  }
  write_file((out / "obstacles.dat").string(), obstacles);
  write_file((out / "guard_circles.dat").string(), guard);
  if (d.any_moving) write_file((out / "obstacle_tracks.dat").string(), tracks);
  std::string goals = "# goal x_m y_m\n";  // one line per formation
  for (const scenario::ResolvedFormation& f : scenario::formations_of(sc)) {
    goals += g(f.goal_W.x()) + " " + g(f.goal_W.y()) + "\n";
  }
  write_file((out / "goal.dat").string(), goals);
}

// avoid_start.dat, avoid_end.dat and splits.dat: where the guidance changed mode.
void write_transitions(const fs::path& out, const RunRecord& rec, PlotData& d) {
  std::string starts = "# x_m y_m t_s group: leader at avoid_start\n";
  std::string ends = "# x_m y_m t_s group: leader at avoid_end\n";
  std::string splits = "# x_m y_m t_s group: new leader at split\n";
  for (const EventRecord& e : rec.events) {
    std::string* target = nullptr;
    if (e.type == "avoid_start") {
      target = &starts;
      ++d.n_starts;
    } else if (e.type == "avoid_end") {
      target = &ends;
      ++d.n_ends;
    } else if (e.type == "split") {
      target = &splits;
      ++d.n_splits;
    } else {
      continue;
    }
    const AgentTickRecord* r = event_position(rec, e);
    if (r == nullptr) continue;
    d.zoom_x_lo = std::min(d.zoom_x_lo, r->state.p_W.x());
    d.zoom_x_hi = std::max(d.zoom_x_hi, r->state.p_W.x());
    *target += g(r->state.p_W.x()) + " " + g(r->state.p_W.y()) + " " + g(e.t) + " " +
               std::to_string(e.group) + "\n";
  }
  if (d.n_starts > 0) write_file((out / "avoid_start.dat").string(), starts);
  if (d.n_ends > 0) write_file((out / "avoid_end.dat").string(), ends);
  if (d.n_splits > 0) write_file((out / "splits.dat").string(), splits);
}

// The series of trajectory.png: obstacles, tracks, UAVs, goal, transition points.
std::vector<std::string> map_series(const RunRecord& rec, const PlotData& d) {
  std::vector<std::string> series;
  if (!rec.scenario.obstacles.empty()) {
    series.push_back(
        "'obstacles.dat' using 1:2:3 with circles lc rgb '#cc3333' "
        "title 'safety circle R_p'");
    series.push_back(
        "'guard_circles.dat' using 1:2 with lines dt 2 lw 1.5 lc rgb '#cc3333' "
        "title " +
        quoted("guidance circle R_g = (1+eps_g) R_p, eps_g = " +
               g(rec.scenario.guidance.avoidance.eps_g)));
  }
  if (d.any_moving) {
    series.push_back(
        "'obstacle_tracks.dat' using 1:2 with lines lw 0.5 lc rgb '#cc3333' "
        "title 'obstacle track (within R_rcg of a UAV)'");
  }
  const std::vector<std::string> uavs = trajectory_series(d, "2:3");
  series.insert(series.end(), uavs.begin(), uavs.end());
  series.push_back("'goal.dat' using 1:2 with points pt 3 ps 2.5 lc rgb 'black' title 'goal'");
  if (d.n_starts > 0) {
    series.push_back(
        "'avoid_start.dat' using 1:2 with points pt 9 ps 1.8 lc rgb '#202020' "
        "title 'avoid start (leader)'");
  }
  if (d.n_ends > 0) {
    series.push_back(
        "'avoid_end.dat' using 1:2 with points pt 7 ps 1.5 lc rgb '#202020' "
        "title 'avoid end (leader)'");
  }
  if (d.n_splits > 0) {
    series.push_back(
        "'splits.dat' using 1:2 with points pt 13 ps 2 lc rgb '#7030a0' "
        "title 'split (new leaders)'");
  }
  return series;
}

// plot_trajectory.gp. A long flight past a small obstacle is a thin strip at equal scaling: then
// the whole flight goes on top and a zoom on the encounter (same scaling) below.
std::string trajectory_script(const PlotData& d, const std::vector<std::string>& series,
                              const std::string& title) {
  const std::string common =
      "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset grid\nset datafile missing '?'\n"
      "set style fill transparent solid 0.25 border\n" +
      d.labels;
  const std::string full_title = dquoted(title);
  std::string script = std::string(kTerminal) + "set output 'trajectory.png'\n";
  const double margin = std::max(150.0, 0.15 * (d.zoom_x_hi - d.zoom_x_lo));
  const bool zoom = d.zoom_x_lo <= d.zoom_x_hi && d.full_x_lo < d.full_x_hi &&
                    (d.zoom_x_hi - d.zoom_x_lo + 2.0 * margin) < 0.7 * (d.full_x_hi - d.full_x_lo);
  if (!zoom) {
    return script + "set title " + full_title + "\n" + common +
           "set size ratio -1\nset key below box opaque maxrows 4\n" + plot_command(series);
  }
  return script + "set multiplot title " + full_title + "\n" + common +
         "unset key\nset title 'whole flight'\nset origin 0,0.66\nset ytics " +
         g(nice_step(0.5 * (d.full_y_hi - d.full_y_lo))) +
         "\n"
         "set size ratio -1 1,0.27\n" +
         plot_command(series) +
         "set title 'encounter (zoom, same scale in x and y)'\nset origin 0,0\n"
         "set size ratio -1 1,0.66\nset ytics autofreq\nset key below box opaque maxrows "
         "4\nset xrange [" +
         g(d.zoom_x_lo - margin) + ":" + g(d.zoom_x_hi + margin) + "]\n" + plot_command(series) +
         "unset multiplot\n";
}

// Agent a's distance to its nearest obstacle in one separation row [m]; infinity if unknown.
double nearest_obstacle(const SeparationRecord& s, std::size_t a, std::size_t n_a,
                        std::size_t n_o) {
  double m = kInf;
  if (s.obstacle_distance.size() != n_a * n_o) return m;
  for (std::size_t o = 0; o < n_o; ++o) {
    const double d = s.obstacle_distance[a * n_o + o];
    if (!std::isnan(d)) m = std::min(m, d);
  }
  return m;
}

// distance.dat with obstacles: t and each agent's distance to its nearest obstacle, on rows and on
// each agent's closest approach (added to rows). d_max grows to the largest finite distance.
std::string nearest_obstacle_table(const RunRecord& rec, const std::vector<AgentId>& ids,
                                   std::set<std::size_t>& rows, double& d_max) {
  const std::size_t n_a = ids.size();
  const std::size_t n_o = rec.scenario.obstacles.size();
  std::vector<double> best(n_a, kInf);
  std::vector<std::size_t> best_row(n_a, 0);
  for (std::size_t row = 0; row < rec.separations.size(); ++row) {
    for (std::size_t a = 0; a < n_a; ++a) {
      const double m = nearest_obstacle(rec.separations[row], a, n_a, n_o);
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
  std::string dist = "# t_s then the distance of each agent to its nearest obstacle [m]:";
  for (AgentId id : ids) {
    dist += " UAV";  // += piece by piece: GCC 12 -Wrestrict misfires on "literal" + string
    dist += std::to_string(id);
  }
  dist += "\n";
  for (std::size_t row : rows) {
    dist += g(rec.separations[row].t);
    for (std::size_t a = 0; a < n_a; ++a) {
      dist += ' ';
      dist += g(nearest_obstacle(rec.separations[row], a, n_a, n_o));
    }
    dist += "\n";
  }
  return dist;
}

// distance.dat: each agent's distance to its nearest obstacle against time, or (no obstacles) the
// closest pair of UAVs. Appends its series; returns the largest distance in it.
double write_distances(const fs::path& out, const RunRecord& rec, const std::vector<AgentId>& ids,
                       std::vector<std::string>& series) {
  double d_max = 0.0;
  std::set<std::size_t> rows;
  for (std::size_t i : decimate(rec.separations.size(), kMaxPointsPerAgent)) rows.insert(i);
  std::string dist;
  if (!rec.scenario.obstacles.empty()) {
    dist = nearest_obstacle_table(rec, ids, rows, d_max);
    for (std::size_t a = 0; a < ids.size(); ++a) {
      series.push_back("'distance.dat' using 1:" + std::to_string(a + 2) +
                       " with lines lw 1.5 lt " + std::to_string(a + 1) + " " +
                       agent_title(a, ids.size(), ids[a]));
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
  return d_max;
}

// The limit lines of distance.png: one R_p line (and R_g line) per distinct safety radius, naming
// its obstacles when they differ, or the minimum inter-agent distance. Returns the largest R_g.
double limit_series(const scenario::Scenario& sc, std::vector<std::string>& series) {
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
    const double r_g = guidance::guidance_radius(sc.guidance.avoidance, r);
    r_g_max = std::max(r_g_max, r_g);
    const std::string of = radii.size() > 1 ? " (obstacle " + which + ")" : std::string();
    series.push_back(g(r) + " with lines lw 2 lc rgb '#cc3333' title " +
                     quoted("R_p = " + g(r) + " m" + of));
    series.push_back(g(r_g) + " with lines dt 2 lw 1.5 lc rgb '#cc3333' title " +
                     quoted("R_g = " + g(r_g) + " m" + of));
  }
  if (sc.obstacles.empty()) {
    r_g_max = sc.min_inter_agent;
    series.push_back(g(sc.min_inter_agent) + " with lines lw 2 lc rgb '#cc3333' title " +
                     quoted("minimum inter-agent distance = " + g(sc.min_inter_agent) + " m"));
  }
  return r_g_max;
}

// plot_distance.gp: up to the recognition range (where avoidance starts), or the data if it stays
// closer.
std::string distance_script(const RunRecord& rec, const std::string& name, double d_max,
                            std::vector<std::string> series) {
  const scenario::Scenario& sc = rec.scenario;
  const double r_g_max = limit_series(sc, series);
  const double window = std::max(sc.guidance.avoidance.recognition_range, 3.0 * r_g_max);
  double y_max = std::max(1.2 * r_g_max, 1.05 * std::min(d_max, window));
  if (!(y_max > 0.0)) y_max = 1.0;
  const double t_end = rec.end_time > 0.0 ? rec.end_time : 1.0;
  const std::string title =
      !sc.obstacles.empty() ? name + ": distance of each UAV to its nearest obstacle"
                            : name + ": distance between the closest pair of UAVs (no obstacles)";
  return std::string(kTerminal) + "set output 'distance.png'\nset title " + quoted(title) +
         "\nset xlabel 't [s]'\nset ylabel 'distance [m]'\nset xrange [0:" + g(t_end) +
         "]\nset yrange [0:" + g(y_max) +
         "]\nset grid\nset key outside right top box opaque\n"
         "set datafile missing '?'\n" +
         plot_command(series);
}

}  // namespace

bool gnuplot_available() { return !find_gnuplot().empty(); }

void run_gnuplot_script(const std::string& dir, const std::string& script) {
  run_gnuplot(required_gnuplot(), dir, script);
}

void render_plots(const std::string& dir, const RunRecord& rec) {
  const std::string gnuplot = required_gnuplot();
  const fs::path out(dir);
  const std::string result = outcome(summarize(rec));
  const std::string name = rec.scenario.name.empty() ? std::string("run") : rec.scenario.name;
  const std::vector<AgentId> ids = agent_ids(rec);
  PlotData d(rec.scenario.goal_W);
  for (const scenario::ResolvedFormation& f : scenario::formations_of(rec.scenario)) {
    d.full_x_lo = std::min(d.full_x_lo, f.goal_W.x());
    d.full_x_hi = std::max(d.full_x_hi, f.goal_W.x());
    d.full_y_lo = std::min(d.full_y_lo, f.goal_W.y());
    d.full_y_hi = std::max(d.full_y_hi, f.goal_W.y());
  }
  write_trajectories(out, rec, ids, d);
  write_obstacles(out, rec, ids.size(), d);
  write_transitions(out, rec, d);
  write_file((out / "plot_trajectory.gp").string(),
             trajectory_script(d, map_series(rec, d), name + "\n" + result));
  std::vector<std::string> series;
  const double d_max = write_distances(out, rec, ids, series);
  write_file((out / "plot_distance.gp").string(), distance_script(rec, name, d_max, series));
  // altitude.png for runs that change altitude.
  const bool three_d = d.z_hi - d.z_lo > 1e-6;
  if (three_d) {
    write_file((out / "plot_altitude.gp").string(),
               std::string(kTerminal) + "set output 'altitude.png'\nset title " +
                   quoted(name + ": altitude") +
                   "\nset xlabel 't [s]'\nset ylabel 'z [m]'\nset grid\n"
                   "set key outside right top box opaque\nset datafile missing '?'\n" +
                   plot_command(trajectory_series(d, "1:4")));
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

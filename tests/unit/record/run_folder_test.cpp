#include "skein/sim/run_folder.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_record.hpp"

#include "skein/sim/summary.hpp"

namespace skein::sim {
namespace {

namespace fs = std::filesystem;
using testing::fresh_path;
using testing::make_record;
using testing::siblings_with;

constexpr char kYaml[] = "name: synthetic\n# a scenario text\n";

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream f(p);
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  return lines;
}

// Splits a CSV line with RFC 4180 quotes.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      q = !q;
    } else if (c == ',' && !q) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

WriteOptions no_plots() {
  WriteOptions o;
  o.plots = false;
  return o;
}

TEST(RunFolder, WritesEveryFile) {
  const std::string dir = fresh_path("every_file");
  const RunRecord rec = make_record();
  write_run_folder(dir, rec, kYaml, no_plots());

  EXPECT_EQ(read_all(fs::path(dir) / "scenario.yaml"), kYaml);

  const std::vector<std::string> states = lines_of(fs::path(dir) / "states.csv");
  ASSERT_EQ(states.size(), rec.states.size() + 1);
  EXPECT_EQ(states[0],
            "tick,t_s,id,x_m,y_m,z_m,V_mps,gamma_rad,psi_rad,mode,group,leader,V_c_mps,"
            "gamma_c_rad,psi_c_rad,omega_cmd_radps,alive,arrived");
  // Tick 150, agent 2: avoiding, own group 3, leader 2.
  const std::vector<std::string> row = cells(states[1 + 150 * 3 + 1]);
  ASSERT_EQ(row.size(), 18u);
  EXPECT_EQ(row[0], "150");
  EXPECT_EQ(row[1], "15");
  EXPECT_EQ(row[2], "2");
  EXPECT_EQ(row[3], "280");
  EXPECT_EQ(row[4], "20");
  EXPECT_EQ(row[9], "avoid");
  EXPECT_EQ(row[10], "3");
  EXPECT_EQ(row[11], "2");
  EXPECT_EQ(row[16], "1");
  EXPECT_EQ(row[17], "0");
  EXPECT_EQ(cells(states.back())[9], "arrived");

  const std::vector<std::string> seps = lines_of(fs::path(dir) / "separations.csv");
  ASSERT_EQ(seps.size(), rec.separations.size() + 1);
  EXPECT_EQ(seps[0],
            "tick,t_s,d_1_1_m,d_1_2_m,d_2_1_m,d_2_2_m,d_3_1_m,d_3_2_m,min_inter_agent_m,"
            "closest_a,closest_b");
  const std::vector<std::string> s160 = cells(seps[1 + 160]);
  EXPECT_NEAR(std::strtod(s160[4].c_str(), nullptr), 30.0, 1e-9);
  const std::vector<std::string> s30 = cells(seps[1 + 30]);
  EXPECT_EQ(s30[9], "1");
  EXPECT_EQ(s30[10], "3");

  const std::vector<std::string> events = lines_of(fs::path(dir) / "events.csv");
  ASSERT_EQ(events.size(), rec.events.size() + 1);
  EXPECT_EQ(events[0],
            "t_s,tick,event,group,agent,leader,members,side,plane,commanding,omega_c_radps,"
            "omega_lim_radps,parent,detail");
  const std::vector<std::string> split = cells(events[3]);
  ASSERT_EQ(split.size(), 14u);
  EXPECT_EQ(split[2], "split");
  EXPECT_EQ(split[3], "2");
  EXPECT_EQ(split[6], "1 3");
  EXPECT_EQ(split[7], "-1");
  EXPECT_EQ(split[12], "1");
  const std::vector<std::string> quoted = cells(events[6]);  // detail with a comma and quotes
  ASSERT_EQ(quoted.size(), 14u);
  EXPECT_EQ(quoted[13], "preserve, \"latched\" side");
  EXPECT_EQ(quoted[8], "horizontal");

  const nlohmann::json summary = nlohmann::json::parse(read_all(fs::path(dir) / "summary.json"));
  EXPECT_EQ(summary, summarize(rec));
  EXPECT_NE(read_all(fs::path(dir) / "summary.json").find("\n  \"agents\""), std::string::npos);

  EXPECT_FALSE(fs::exists(fs::path(dir) / "trajectory.png"));
  EXPECT_TRUE(siblings_with(dir, ".partial-").empty());
}

TEST(RunFolder, CsvRoundTripIsBitExact) {
  RunRecord rec = make_record();
  const std::vector<double> tricky = {1.0 / 3.0,
                                      0.1 + 0.2,
                                      -1234567.891011121314,
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::max(),
                                      std::nextafter(1.0, 2.0),
                                      -0.0,
                                      6.02214076e23,
                                      std::numeric_limits<double>::quiet_NaN(),
                                      -std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < tricky.size(); ++i) {
    AgentTickRecord& r = rec.states[i];
    r.state.p_W = Eigen::Vector3d(tricky[i], tricky[(i + 1) % tricky.size()],
                                  tricky[(i + 2) % tricky.size()]);
    r.state.gamma = tricky[(i + 3) % tricky.size()];
    r.omega_cmd = tricky[(i + 4) % tricky.size()];
  }
  const std::string dir = fresh_path("round_trip");
  write_run_folder(dir, rec, kYaml, no_plots());
  const std::vector<std::string> states = lines_of(fs::path(dir) / "states.csv");
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (std::size_t i = 0; i < tricky.size(); ++i) {
    SCOPED_TRACE(i);
    const std::vector<std::string> c = cells(states[i + 1]);
    const AgentTickRecord& r = rec.states[i];
    const double parsed_x = std::strtod(c[3].c_str(), nullptr);
    const double parsed_y = std::strtod(c[4].c_str(), nullptr);
    const double parsed_z = std::strtod(c[5].c_str(), nullptr);
    const double parsed_gamma = std::strtod(c[7].c_str(), nullptr);
    const double parsed_omega = std::strtod(c[15].c_str(), nullptr);
    if (std::isnan(r.state.p_W.x())) {
      EXPECT_TRUE(std::isnan(parsed_x));
    } else {
      EXPECT_TRUE(same_bits(parsed_x, r.state.p_W.x())) << c[3];
    }
    if (!std::isnan(r.state.p_W.y())) {
      EXPECT_TRUE(same_bits(parsed_y, r.state.p_W.y())) << c[4];
    }
    if (!std::isnan(r.state.p_W.z())) {
      EXPECT_TRUE(same_bits(parsed_z, r.state.p_W.z())) << c[5];
    }
    if (!std::isnan(r.state.gamma)) {
      EXPECT_TRUE(same_bits(parsed_gamma, r.state.gamma)) << c[7];
    }
    if (!std::isnan(r.omega_cmd)) {
      EXPECT_TRUE(same_bits(parsed_omega, r.omega_cmd)) << c[15];
    }
  }
  // And the ordinary rows: every t_s parses back to the recorded time.
  for (std::size_t i = 0; i < rec.states.size(); i += 97) {
    EXPECT_TRUE(same_bits(std::strtod(cells(states[i + 1])[1].c_str(), nullptr), rec.states[i].t));
  }
}

TEST(RunFolder, RefusesNonEmptyFolderAndLeavesItAlone) {
  const std::string dir = fresh_path("refuse");
  fs::create_directories(dir);
  { std::ofstream(fs::path(dir) / "keep.txt") << "precious"; }
  try {
    write_run_folder(dir, make_record(), kYaml, no_plots());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"keep.txt"});
  EXPECT_EQ(read_all(fs::path(dir) / "keep.txt"), "precious");
  EXPECT_TRUE(siblings_with(dir, ".partial-").empty());
}

TEST(RunFolder, RefusesAFile) {
  const std::string path = fresh_path("a_file");
  std::ofstream(path) << "x";
  EXPECT_THROW(write_run_folder(path, make_record(), kYaml, no_plots()), std::runtime_error);
  EXPECT_EQ(read_all(path), "x");
}

// Overwrite replaces a run folder Skein wrote; one with a file Skein did not write in it is
// refused and left as it was (docs/output-folders.md).
TEST(RunFolder, AcceptsEmptyFolderAndOverwritesOnlyItsOwn) {
  const std::string dir = fresh_path("overwrite");
  fs::create_directories(dir);
  write_run_folder(dir + "/", make_record(), kYaml, no_plots());  // empty: fine, trailing slash
  EXPECT_TRUE(fs::exists(fs::path(dir) / "states.csv"));
  WriteOptions o = no_plots();
  o.overwrite = true;
  write_run_folder(dir, make_record(), "name: second\n", o);
  EXPECT_EQ(read_all(fs::path(dir) / "scenario.yaml"), "name: second\n");
  { std::ofstream(fs::path(dir) / "notes.txt") << "mine"; }
  EXPECT_THROW(write_run_folder(dir, make_record(), "name: third\n", o), std::runtime_error);
  EXPECT_EQ(read_all(fs::path(dir) / "notes.txt"), "mine");
  EXPECT_EQ(read_all(fs::path(dir) / "scenario.yaml"), "name: second\n");
  EXPECT_TRUE(siblings_with(dir, ".partial-").empty());
  EXPECT_TRUE(siblings_with(dir, ".old-").empty());
}

TEST(RunFolder, FailureRemovesPartialFolder) {
  const std::string dir = fresh_path("failure");
  RunRecord rec = make_record();
  rec.separations[200].obstacle_distance.push_back(1.0);  // inconsistent record
  try {
    write_run_folder(dir, rec, kYaml, no_plots());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tick 200"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(siblings_with(dir, ".partial-").empty());
}

TEST(RunFolder, FailureOnOverwriteKeepsOldFolder) {
  const std::string dir = fresh_path("failure_overwrite");
  write_run_folder(dir, make_record(), "name: first\n", no_plots());
  RunRecord bad = make_record();
  bad.separations[0].obstacle_distance.clear();
  WriteOptions o = no_plots();
  o.overwrite = true;
  EXPECT_THROW(write_run_folder(dir, bad, "name: second\n", o), std::runtime_error);
  EXPECT_EQ(read_all(fs::path(dir) / "scenario.yaml"), "name: first\n");
  EXPECT_TRUE(siblings_with(dir, ".partial-").empty());
}

TEST(RunFolder, MissingGnuplotFailsCleanly) {
  const char* old = std::getenv("PATH");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("PATH", "/nonexistent-skein-test", 1);
  const std::string dir = fresh_path("no_gnuplot");
  std::string message;
  try {
    write_run_folder(dir, make_record(), kYaml);  // plots on
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_NE(message.find("gnuplot not found"), std::string::npos) << message;
  EXPECT_NE(message.find("gnuplot-nox"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(siblings_with(dir, ".partial-").empty());
}

TEST(TextSummary, MentionsTheEssentials) {
  const std::string text = text_summary(summarize(make_record()));
  EXPECT_NE(text.find("synthetic"), std::string::npos) << text;
  EXPECT_NE(text.find("split"), std::string::npos) << text;
  EXPECT_NE(text.find("group 3 {2} leader 2 left"), std::string::npos) << text;
  EXPECT_NE(text.find("UAV 2 30.0 (!)"), std::string::npos) << text;
  EXPECT_NE(text.find("R_p 30"), std::string::npos) << text;
  EXPECT_NE(text.find("27 agent-ticks"), std::string::npos) << text;
  EXPECT_NE(text.find("all 3 reached"), std::string::npos) << text;
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  EXPECT_LE(lines, 16u) << text;
}

}  // namespace
}  // namespace skein::sim

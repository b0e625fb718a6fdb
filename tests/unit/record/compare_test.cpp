#include "skein/sim/compare.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "test_record.hpp"

#include "skein/sim/run_folder.hpp"

namespace skein::sim {
namespace {

namespace fs = std::filesystem;
using testing::fresh_path;
using testing::make_record;

WriteOptions no_plots() {
  WriteOptions o;
  o.plots = false;
  return o;
}

const ColumnDiff& column(const CompareResult& r, const std::string& name) {
  for (const ColumnDiff& c : r.columns) {
    if (c.column == name) return c;
  }
  throw std::runtime_error("no column " + name);
}

TEST(CompareRuns, IdenticalRunsAreAllZero) {
  const std::string a = fresh_path("cmp_same_a");
  const std::string b = fresh_path("cmp_same_b");
  write_run_folder(a, make_record(), "x", no_plots());
  write_run_folder(b, make_record(), "x", no_plots());
  const CompareResult r = compare_runs(a, b);
  EXPECT_TRUE(r.same_shape) << r.message;
  EXPECT_TRUE(r.message.empty());
  EXPECT_TRUE(r.identical());
  EXPECT_EQ(r.rows_a, 900u);
  EXPECT_EQ(r.rows_b, 900u);
  ASSERT_EQ(r.columns.size(), 18u);
  for (const ColumnDiff& c : r.columns) {
    EXPECT_EQ(c.max_abs_diff, 0.0) << c.column;
    EXPECT_EQ(c.at_row, 0u) << c.column;
  }
  EXPECT_FALSE(column(r, "mode").numeric);
  EXPECT_TRUE(column(r, "x_m").numeric);
  EXPECT_NE(format_compare(r).find("identical"), std::string::npos);
}

TEST(CompareRuns, PerturbedValueShowsColumnAndRow) {
  RunRecord perturbed = make_record();
  perturbed.states[137].state.p_W.y() += 0.5;
  perturbed.states[400].state.p_W.y() += 0.25;  // smaller: not the maximum
  perturbed.states[10].mode = guidance::GroupMode::kAvoid;
  perturbed.states[11].mode = guidance::GroupMode::kAvoid;
  perturbed.states[12].omega_cmd += 1e-15;  // the smallest difference still shows
  const std::string a = fresh_path("cmp_pert_a");
  const std::string b = fresh_path("cmp_pert_b");
  write_run_folder(a, make_record(), "x", no_plots());
  write_run_folder(b, perturbed, "x", no_plots());
  const CompareResult r = compare_runs(a, b);
  EXPECT_TRUE(r.same_shape);
  EXPECT_FALSE(r.identical());
  const ColumnDiff& y = column(r, "y_m");
  EXPECT_NEAR(y.max_abs_diff, 0.5, 1e-12);
  EXPECT_EQ(y.at_row, 138u);
  const ColumnDiff& mode = column(r, "mode");
  EXPECT_EQ(mode.max_abs_diff, 2.0);  // rows that differ
  EXPECT_EQ(mode.at_row, 11u);        // the first of them
  const ColumnDiff& omega = column(r, "omega_cmd_radps");
  EXPECT_GT(omega.max_abs_diff, 0.0);
  EXPECT_LT(omega.max_abs_diff, 1e-14);
  EXPECT_EQ(omega.at_row, 13u);
  for (const char* same : {"x_m", "z_m", "t_s", "tick", "psi_rad"}) {
    EXPECT_EQ(column(r, same).max_abs_diff, 0.0) << same;
  }
  const std::string table = format_compare(r);
  EXPECT_NE(table.find("y_m"), std::string::npos) << table;
  EXPECT_NE(table.find("0.5"), std::string::npos) << table;
  EXPECT_NE(table.find("138"), std::string::npos) << table;
  EXPECT_NE(table.find("2 rows differ"), std::string::npos) << table;
  EXPECT_NE(table.find("3 of 18 columns differ"), std::string::npos) << table;
}

TEST(CompareRuns, DifferentRowCount) {
  RunRecord shorter = make_record();
  shorter.states.pop_back();
  const std::string a = fresh_path("cmp_rows_a");
  const std::string b = fresh_path("cmp_rows_b");
  write_run_folder(a, make_record(), "x", no_plots());
  write_run_folder(b, shorter, "x", no_plots());
  const CompareResult r = compare_runs(a, b);
  EXPECT_FALSE(r.same_shape);
  EXPECT_FALSE(r.identical());
  EXPECT_NE(r.message.find("row counts differ"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("row 900"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("only in A"), std::string::npos) << r.message;
  // The common rows still compare equal.
  EXPECT_EQ(column(r, "x_m").max_abs_diff, 0.0);
}

TEST(CompareRuns, DifferentHeaderAndRaggedRow) {
  const std::string a = fresh_path("cmp_hdr_a");
  const std::string b = fresh_path("cmp_hdr_b");
  fs::create_directories(a);
  fs::create_directories(b);
  std::ofstream(fs::path(a) / "states.csv") << "tick,t_s,x_m\n0,0,1\n1,0.1,2\n";
  std::ofstream(fs::path(b) / "states.csv") << "tick,t_s,y_m\n0,0,1\n1,0.1,2\n";
  CompareResult r = compare_runs(a, b);
  EXPECT_FALSE(r.same_shape);
  EXPECT_NE(r.message.find("column 3"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("x_m"), std::string::npos) << r.message;
  EXPECT_TRUE(r.columns.empty());

  std::ofstream(fs::path(b) / "states.csv", std::ios::trunc) << "tick,t_s,x_m\n0,0,1\n1,0.1\n";
  r = compare_runs(a, b);
  EXPECT_FALSE(r.same_shape);
  EXPECT_NE(r.message.find("row 2"), std::string::npos) << r.message;
}

TEST(CompareRuns, MissingFileThrows) {
  const std::string a = fresh_path("cmp_missing");
  EXPECT_THROW(compare_runs(a, a), std::runtime_error);
}

// Decisions from summary.json: same structure passes whatever the times; another side, another
// split or other final groups are named.
void write_summary(const std::string& dir, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir + "/summary.json") << text;
}

const char* kSummary = R"({
  "avoidance": [{"group": 1, "start_s": 25.0, "side": -1, "plane": "horizontal",
                 "commanding": 4, "decision": "split", "end_reason": "split"}],
  "splits": [{"time_s": 25.0, "parent": 1,
              "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5], "side": -1}]}],
  "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5], "mode": "arrived"}]
})";

TEST(CompareDecisions, SameDecisionsOtherTimes) {
  const std::string a = fresh_path("dec_a");
  const std::string b = fresh_path("dec_b");
  write_summary(a, kSummary);
  std::string later = kSummary;
  later.replace(later.find("25.0"), 4, "25.1");
  later.replace(later.find("\"arrived\""), 9, "\"cruise\"");  // mode is not a decision
  write_summary(b, later);
  const DecisionCompare d = compare_decisions(a, b);
  EXPECT_TRUE(d.differences.empty()) << format_decisions(d);
  EXPECT_NEAR(d.max_time_diff_s, 0.1, 1e-9);
  EXPECT_EQ(d.decisions, 2U);
}

// Real time, as seen in CI: the new group {2,4} took its split a tick before {1,3,5}, so the
// split came in two events and the avoidance episodes in another order. Same decisions.
TEST(CompareDecisions, ASplitTakenATickApartIsTheSameSplit) {
  const std::string a = fresh_path("dec_e");
  const std::string b = fresh_path("dec_f");
  write_summary(a, R"({
    "avoidance": [{"group": 1, "start_s": 25.04, "decision": "split", "side": -1},
                  {"group": 2, "start_s": 25.04, "decision": "preserve", "side": -1},
                  {"group": 3, "start_s": 25.04, "decision": "preserve", "side": 1}],
    "splits": [{"time_s": 25.04, "parent": 1,
                "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5], "side": -1},
                           {"id": 3, "leader": 2, "members": [2, 4], "side": 1}]}],
    "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5]},
               {"id": 3, "leader": 2, "members": [2, 4]}]})");
  write_summary(b, R"({
    "avoidance": [{"group": 3, "start_s": 25.02, "decision": "preserve", "side": 1},
                  {"group": 1, "start_s": 25.04, "decision": "split", "side": -1},
                  {"group": 2, "start_s": 25.04, "decision": "preserve", "side": -1}],
    "splits": [{"time_s": 25.02, "parent": 1,
                "groups": [{"id": 3, "leader": 2, "members": [2, 4], "side": 1}]},
               {"time_s": 25.04, "parent": 1,
                "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5], "side": -1}]}],
    "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5]},
               {"id": 3, "leader": 2, "members": [2, 4]}]})");
  const DecisionCompare d = compare_decisions(a, b);
  EXPECT_TRUE(d.differences.empty()) << format_decisions(d);
  EXPECT_NEAR(d.max_time_diff_s, 0.02, 1e-9);
  EXPECT_EQ(d.decisions, 4U);
  // Half a split is not the split.
  write_summary(b, R"({
    "avoidance": [{"group": 1, "start_s": 25.04, "decision": "split", "side": -1},
                  {"group": 2, "start_s": 25.04, "decision": "preserve", "side": -1},
                  {"group": 3, "start_s": 25.04, "decision": "preserve", "side": 1}],
    "splits": [{"time_s": 25.02, "parent": 1,
                "groups": [{"id": 3, "leader": 2, "members": [2, 4], "side": 1}]}],
    "groups": [{"id": 2, "leader": 1, "members": [1, 3, 5]},
               {"id": 3, "leader": 2, "members": [2, 4]}]})");
  const DecisionCompare half = compare_decisions(a, b);
  ASSERT_EQ(half.differences.size(), 1U) << format_decisions(half);
  EXPECT_EQ(half.differences[0].rfind("split 1:", 0), 0U) << half.differences[0];
}

TEST(CompareDecisions, OtherSideAndOtherGroupsAreNamed) {
  const std::string a = fresh_path("dec_c");
  const std::string b = fresh_path("dec_d");
  write_summary(a, kSummary);
  std::string other = kSummary;
  other.replace(other.find("\"side\": -1"), 10, "\"side\": 1");
  other.replace(other.find("[1, 3, 5]"), 9, "[1, 3]");
  write_summary(b, other);
  const DecisionCompare d = compare_decisions(a, b);
  ASSERT_EQ(d.differences.size(), 2U) << format_decisions(d);
  EXPECT_EQ(d.differences[0].rfind("avoidance 1:", 0), 0U) << d.differences[0];
  EXPECT_EQ(d.differences[1].rfind("split 1:", 0), 0U) << d.differences[1];
  EXPECT_THROW(compare_decisions(a, fresh_path("dec_none")), std::runtime_error);
}

}  // namespace
}  // namespace skein::sim

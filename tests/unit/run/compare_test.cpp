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

}  // namespace
}  // namespace skein::sim

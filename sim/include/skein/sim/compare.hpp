// Column-by-column comparison of the states.csv of two run folders (e.g. the reference
// simulator against the distributed system, or two runs that must be bit-identical).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skein::sim {

struct ColumnDiff {
  std::string column;
  // Numeric column: max |a − b| over the rows (NaN against NaN counts as equal, NaN against a
  // number as infinity). Text column: the number of rows that differ.
  double max_abs_diff = 0.0;
  // 1-based data row (the header is row 0) of the largest difference (text: the first
  // differing row); 0 when the column does not differ.
  std::uint64_t at_row = 0;
  bool numeric = true;
};

struct CompareResult {
  bool same_shape = false;  // same header and the same number of rows and cells
  std::string message;      // what differs in shape (first differing row/column), or empty
  // One entry per column of the header, in header order, over the rows both files have (empty
  // when the headers differ).
  std::vector<ColumnDiff> columns;
  std::uint64_t rows_a = 0;
  std::uint64_t rows_b = 0;
  std::uint64_t rows_skipped = 0;  // skip_missing: rows of both files left out

  // Same shape and no column differs.
  bool identical() const;
};

// Compares run_a/states.csv with run_b/states.csv. With skip_missing, the rows of the ticks that
// either run folder names missing (summary.json "missing": a supervisor that was down) are left
// out of both, so that the rest can be checked complete. Throws std::runtime_error when a file
// cannot be read.
CompareResult compare_runs(const std::string& run_a, const std::string& run_b,
                           bool skip_missing = false);

// The result as a table for the command line.
std::string format_compare(const CompareResult& r);

// Whether two runs took the same decisions, from their summary.json: every avoidance episode
// (group, preserve or split, side, plane, commanding vehicle, end reason), every split (parent,
// new groups with members, leaders and sides) and the groups at the end. Decisions are matched
// by content, not by position: in real time two groups may take theirs a tick apart, in either
// order, and the new groups of one split may be reported in one event per new leader (they are
// merged per parent). Times may differ (real time against lockstep); the largest difference of
// a decision time (avoidance start, new group creation) is reported.
struct DecisionCompare {
  std::vector<std::string> differences;  // empty: the same decisions
  double max_time_diff_s = 0.0;          // over the matched avoidance starts and splits
  std::size_t decisions = 0;             // avoidance episodes + splits compared
};
DecisionCompare compare_decisions(const std::string& run_a, const std::string& run_b);
std::string format_decisions(const DecisionCompare& d);

}  // namespace skein::sim

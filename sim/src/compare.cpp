#include "skein/sim/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skein/sim/summary.hpp"

namespace skein::sim {
namespace {

using Row = std::vector<std::string>;

// Splits one CSV line (RFC 4180 quoting; no line breaks inside fields).
Row split_csv(const std::string& line) {
  Row cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(std::move(cell));
  return cells;
}

struct Table {
  Row header;
  std::vector<Row> rows;
};

Table read_csv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path);
  Table t;
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      t.header = split_csv(line);
      first = false;
    } else if (!line.empty()) {
      t.rows.push_back(split_csv(line));
    }
  }
  if (f.bad()) throw std::runtime_error("error reading " + path);
  if (first) throw std::runtime_error(path + " is empty (no header)");
  return t;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

std::string join(const Row& r) {
  std::string s;
  for (std::size_t i = 0; i < r.size(); ++i) s += (i > 0 ? "," : "") + r[i];
  return s;
}

// The intervals a run folder names missing (summary.json "missing"; none without a summary).
nlohmann::json missing_of(const std::string& run) {
  if (!std::filesystem::exists(run + "/summary.json")) {
    return nlohmann::json::array();
  }
  const nlohmann::json s = read_json(run + "/summary.json");
  return s.value("missing", nlohmann::json::array());
}

// Drops the rows whose tick lies in one of the holes; returns how many.
std::uint64_t drop_ticks(Table& t,
                         const std::vector<std::pair<std::uint64_t, std::uint64_t>>& holes,
                         const std::string& path) {
  if (holes.empty()) {
    return 0;
  }
  const auto col = std::find(t.header.begin(), t.header.end(), "tick");
  if (col == t.header.end()) {
    throw std::runtime_error(path + ": no tick column to skip missing ticks by");
  }
  const auto c = static_cast<std::size_t>(col - t.header.begin());
  const std::size_t before = t.rows.size();
  std::erase_if(t.rows, [&](const Row& row) {
    double k = 0.0;
    if (c >= row.size() || !parse_double(row[c], k)) {
      return false;
    }
    return std::any_of(holes.begin(), holes.end(), [&](const auto& h) {
      return k >= static_cast<double>(h.first) && k <= static_cast<double>(h.second);
    });
  });
  return before - t.rows.size();
}

}  // namespace

bool CompareResult::identical() const {
  return same_shape && std::all_of(columns.begin(), columns.end(),
                                   [](const ColumnDiff& c) { return c.max_abs_diff == 0.0; });
}

CompareResult compare_runs(const std::string& run_a, const std::string& run_b, bool skip_missing) {
  const std::string path_a = run_a + "/states.csv";
  const std::string path_b = run_b + "/states.csv";
  Table a = read_csv(path_a);
  Table b = read_csv(path_b);

  CompareResult r;
  if (skip_missing) {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> holes;
    for (const std::string& run : {run_a, run_b}) {
      for (const nlohmann::json& m : missing_of(run)) {
        holes.emplace_back(m.at("first_tick").get<std::uint64_t>(),
                           m.at("last_tick").get<std::uint64_t>());
      }
    }
    r.rows_skipped = drop_ticks(a, holes, path_a) + drop_ticks(b, holes, path_b);
  }
  r.rows_a = a.rows.size();
  r.rows_b = b.rows.size();
  r.same_shape = true;

  if (a.header != b.header) {
    r.same_shape = false;
    std::size_t k = 0;
    while (k < a.header.size() && k < b.header.size() && a.header[k] == b.header[k]) ++k;
    const std::string ca = k < a.header.size() ? a.header[k] : "(none)";
    const std::string cb = k < b.header.size() ? b.header[k] : "(none)";
    r.message =
        "headers differ at column " + std::to_string(k + 1) + ": '" + ca + "' vs '" + cb + "'";
    return r;
  }

  const std::size_t n_cols = a.header.size();
  const std::size_t n_rows = std::min(a.rows.size(), b.rows.size());
  // Cell-count check first: a ragged row makes the comparison meaningless from there on.
  std::size_t usable = n_rows;
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (a.rows[i].size() != n_cols || b.rows[i].size() != n_cols) {
      r.same_shape = false;
      r.message = "row " + std::to_string(i + 1) + " has " + std::to_string(a.rows[i].size()) +
                  " cells in A and " + std::to_string(b.rows[i].size()) + " in B, header has " +
                  std::to_string(n_cols);
      usable = i;
      break;
    }
  }
  if (r.same_shape && a.rows.size() != b.rows.size()) {
    r.same_shape = false;
    const bool a_longer = a.rows.size() > b.rows.size();
    const Row& extra = a_longer ? a.rows[n_rows] : b.rows[n_rows];
    r.message = "row counts differ: A has " + std::to_string(a.rows.size()) + ", B has " +
                std::to_string(b.rows.size()) + "; first row only in " + (a_longer ? "A" : "B") +
                ": row " + std::to_string(n_rows + 1) + " (" + join(extra) + ")";
  }

  // A column is numeric when every cell of it, in both files, parses as a number.
  r.columns.resize(n_cols);
  for (std::size_t c = 0; c < n_cols; ++c) {
    ColumnDiff& d = r.columns[c];
    d.column = a.header[c];
    d.numeric = true;
    for (std::size_t i = 0; i < usable && d.numeric; ++i) {
      double x = 0.0;
      d.numeric = parse_double(a.rows[i][c], x) && parse_double(b.rows[i][c], x);
    }
    for (std::size_t i = 0; i < usable; ++i) {
      const std::string& sa = a.rows[i][c];
      const std::string& sb = b.rows[i][c];
      if (d.numeric) {
        double x = 0.0;
        double y = 0.0;
        parse_double(sa, x);
        parse_double(sb, y);
        double diff = 0.0;
        if (std::isnan(x) || std::isnan(y)) {
          diff = std::isnan(x) && std::isnan(y) ? 0.0 : std::numeric_limits<double>::infinity();
        } else if (x != y) {
          diff = std::fabs(x - y);  // inf - inf of equal sign is handled by x != y
          if (std::isnan(diff)) diff = std::numeric_limits<double>::infinity();
        }
        if (diff > d.max_abs_diff) {
          d.max_abs_diff = diff;
          d.at_row = i + 1;
        }
      } else if (sa != sb) {
        d.max_abs_diff += 1.0;
        if (d.at_row == 0) d.at_row = i + 1;
      }
    }
  }
  return r;
}

std::string format_compare(const CompareResult& r) {
  std::ostringstream out;
  out << "rows: A " << r.rows_a << ", B " << r.rows_b;
  if (r.rows_skipped > 0) {
    out << " (" << r.rows_skipped << " rows of ticks named missing left out)";
  }
  out << "\n";
  if (!r.same_shape) out << "shape differs: " << r.message << "\n";
  if (r.columns.empty()) return out.str();

  std::size_t width = 6;
  for (const ColumnDiff& c : r.columns) width = std::max(width, c.column.size());
  char line[256];
  std::snprintf(line, sizeof line, "%-*s  %-22s  %s\n", static_cast<int>(width), "column",
                "max |a-b|", "at row");
  out << line;
  std::size_t differing = 0;
  for (const ColumnDiff& c : r.columns) {
    char value[64];
    if (c.numeric) {
      std::snprintf(value, sizeof value, "%.6g", c.max_abs_diff);
    } else {
      std::snprintf(value, sizeof value, "%.0f rows differ", c.max_abs_diff);
    }
    const std::string at = c.at_row > 0 ? std::to_string(c.at_row) : std::string("-");
    std::snprintf(line, sizeof line, "%-*s  %-22s  %s\n", static_cast<int>(width), c.column.c_str(),
                  value, at.c_str());
    out << line;
    if (c.max_abs_diff != 0.0) ++differing;
  }
  if (r.identical()) {
    out << "identical\n";
  } else {
    out << differing << " of " << r.columns.size() << " columns differ\n";
  }
  return out.str();
}

namespace {

// One decision as text (its decision-relevant fields) and the time it was taken.
struct Decision {
  std::string line;
  double time_s = std::numeric_limits<double>::quiet_NaN();
};

std::string decision_line(const nlohmann::json& r, const std::vector<std::string>& keys) {
  std::string line;
  for (const std::string& k : keys) {
    if (!line.empty()) {
      line += ' ';
    }
    line += k;
    line += '=';
    line += r.contains(k) ? r.at(k).dump() : std::string("-");
  }
  return line;
}

double number_or_nan(const nlohmann::json& r, const char* key) {
  const auto it = r.find(key);
  return it != r.end() && it->is_number() ? it->get<double>()
                                          : std::numeric_limits<double>::quiet_NaN();
}

std::vector<Decision> decisions_of(const nlohmann::json& rows, const std::vector<std::string>& keys,
                                   const char* time_key) {
  std::vector<Decision> out;
  if (!rows.is_array()) {
    return out;
  }
  for (const nlohmann::json& r : rows) {
    out.push_back(Decision{decision_line(r, keys), number_or_nan(r, time_key)});
  }
  return out;
}

// The splits, one per parent group: in real time the agents of one split may take it a tick
// apart, so that each new group's leader reports its part in an event of its own. The new groups
// of a parent are merged (ordered by id); the time is the earliest part's. Each new group's
// creation time is kept for the time difference.
struct Splits {
  std::vector<Decision> merged;
  std::map<long long, double> created_s;  // new group id -> time
};

Splits splits_of(const nlohmann::json& rows) {
  Splits out;
  if (!rows.is_array()) {
    return out;
  }
  std::map<std::string, std::pair<nlohmann::json, double>> by_parent;  // in order of parent
  std::vector<std::string> order;
  for (const nlohmann::json& r : rows) {
    const std::string parent = r.contains("parent") ? r.at("parent").dump() : std::string("-");
    const double t = number_or_nan(r, "time_s");
    auto [it, fresh] = by_parent.try_emplace(parent, nlohmann::json::array(), t);
    if (fresh) {
      order.push_back(parent);
    } else if (t < it->second.second) {
      it->second.second = t;
    }
    for (const nlohmann::json& g : r.value("groups", nlohmann::json::array())) {
      it->second.first.push_back(g);
      if (g.contains("id") && g["id"].is_number_integer()) {
        out.created_s[g["id"].get<long long>()] = t;
      }
    }
  }
  for (const std::string& parent : order) {
    nlohmann::json& groups = by_parent[parent].first;
    std::stable_sort(groups.begin(), groups.end(),
                     [](const nlohmann::json& x, const nlohmann::json& y) {
                       return x.value("id", 0LL) < y.value("id", 0LL);
                     });
    nlohmann::json row{{"parent", nlohmann::json::parse(parent)}, {"groups", groups}};
    out.merged.push_back(
        Decision{decision_line(row, {"parent", "groups"}), by_parent[parent].second});
  }
  return out;
}

void note_time_diff(double a, double b, DecisionCompare& d) {
  if (std::isfinite(a) && std::isfinite(b)) {
    d.max_time_diff_s = std::max(d.max_time_diff_s, std::abs(a - b));
  }
}

// Pairs equal decisions whatever their order (each with the nearest-in-time equal one still
// free) and names the rest: the i-th unmatched decision of A against the i-th of B.
void compare_decisions_of(const std::string& what, const std::vector<Decision>& a,
                          const std::vector<Decision>& b, bool time_diffs, DecisionCompare& d) {
  std::vector<bool> used(b.size(), false);
  std::vector<std::string> only_a;
  for (const Decision& x : a) {
    std::size_t best = b.size();
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (used[j] || b[j].line != x.line) {
        continue;
      }
      if (best == b.size() ||
          std::abs(b[j].time_s - x.time_s) < std::abs(b[best].time_s - x.time_s)) {
        best = j;
      }
    }
    if (best == b.size()) {
      only_a.push_back(x.line);
      continue;
    }
    used[best] = true;
    if (time_diffs) {
      note_time_diff(x.time_s, b[best].time_s, d);
    }
  }
  std::vector<std::string> only_b;
  for (std::size_t j = 0; j < b.size(); ++j) {
    if (!used[j]) {
      only_b.push_back(b[j].line);
    }
  }
  for (std::size_t i = 0; i < std::max(only_a.size(), only_b.size()); ++i) {
    const std::string la = i < only_a.size() ? only_a[i] : "(none)";
    const std::string lb = i < only_b.size() ? only_b[i] : "(none)";
    d.differences.push_back(what + " " + std::to_string(i + 1) + ": A " + la + " | B " + lb);
  }
}

}  // namespace

DecisionCompare compare_decisions(const std::string& run_a, const std::string& run_b) {
  const nlohmann::json a = read_json(run_a + "/summary.json");
  const nlohmann::json b = read_json(run_b + "/summary.json");
  DecisionCompare d;
  const nlohmann::json empty = nlohmann::json::array();
  const std::vector<std::string> avoid_keys{"group", "decision",   "side",
                                            "plane", "commanding", "end_reason"};
  const std::vector<Decision> av_a =
      decisions_of(a.value("avoidance", empty), avoid_keys, "start_s");
  const std::vector<Decision> av_b =
      decisions_of(b.value("avoidance", empty), avoid_keys, "start_s");
  const Splits sp_a = splits_of(a.value("splits", empty));
  const Splits sp_b = splits_of(b.value("splits", empty));
  compare_decisions_of("avoidance", av_a, av_b, true, d);
  compare_decisions_of("split", sp_a.merged, sp_b.merged, false, d);
  for (const auto& [id, t] : sp_a.created_s) {
    const auto it = sp_b.created_s.find(id);
    if (it != sp_b.created_s.end()) {
      note_time_diff(t, it->second, d);
    }
  }
  compare_decisions_of(
      "final group", decisions_of(a.value("groups", empty), {"id", "leader", "members"}, "-"),
      decisions_of(b.value("groups", empty), {"id", "leader", "members"}, "-"), false, d);
  d.decisions =
      std::max(av_a.size(), av_b.size()) + std::max(sp_a.merged.size(), sp_b.merged.size());
  return d;
}

std::string format_decisions(const DecisionCompare& d) {
  std::string out = std::to_string(d.decisions) + " decisions compared";
  char buf[64];
  std::snprintf(buf, sizeof buf, "; largest decision time difference %.3f s\n", d.max_time_diff_s);
  out += buf;
  for (const std::string& s : d.differences) {
    out += "differs: " + s + "\n";
  }
  out += d.differences.empty() ? "same decisions\n"
                               : std::to_string(d.differences.size()) + " differences\n";
  return out;
}

}  // namespace skein::sim

#include "skein/scenario/faults.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace skein::scenario {
namespace {

constexpr std::string_view kForm =
    "expected ACTION:TARGET@TIME[s][+DURATION[s]], e.g. kill:4@30s or stop:1@25s+5s";

std::string_view trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// The shortest fixed-point text that reads back as exactly x ("30", "2.5", "0.00001"): never an
// exponent, whose '+' would read as a duration.
std::string seconds_text(double x) {
  if (x == 0.0) return "0";
  std::array<char, 400> buf{};
  const auto [end, ec] =
      std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::fixed);
  if (ec != std::errc()) return "?";
  return {buf.data(), end};
}

[[noreturn]] void fail(std::string_view item, std::string_view what) {
  std::string message = "fault '";
  message += item;
  message += "': ";
  message += what;
  throw std::invalid_argument(message);
}

// A "+DURATION" given to an action that takes none (kill, restart).
[[noreturn]] void fail_duration(std::string_view item, std::string_view action,
                                std::string_view duration) {
  std::string what(action);
  what += " takes no duration '+";
  what += duration;
  what += "' (only stop has one)";
  fail(item, what);
}

// "30s", "30", "2.5s": a number of seconds with an optional unit s. name is "time" or
// "duration", for messages.
double parse_seconds(std::string_view item, std::string_view text, std::string_view name) {
  std::string_view number = text;
  if (!number.empty() && number.back() == 's') number.remove_suffix(1);
  std::string what(name);
  if (number.empty()) {
    if (text.empty()) {
      what += " is missing";
    } else {
      what += " '";
      what += text;
      what += "' has no number";
    }
    fail(item, what);
  }
  double x = 0.0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), x);
  if (ec == std::errc::result_out_of_range) {
    what += " '";
    what += text;
    what += "' is out of range";
    fail(item, what);
  }
  if (ec != std::errc() || end != number.data() + number.size()) {
    what += " '";
    what += text;
    what += "' is not a number of seconds (e.g. 30s or 2.5)";
    fail(item, what);
  }
  if (!std::isfinite(x)) {
    what += " '";
    what += text;
    what += "' must be finite";
    fail(item, what);
  }
  return x;
}

// Where the duration starts: the first '+' that is not an exponent sign ("1e+3").
std::size_t duration_sign(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+' && !(i > 0 && (s[i - 1] == 'e' || s[i - 1] == 'E'))) return i;
  }
  return std::string_view::npos;
}

std::string describe_target(const Fault& f) {
  std::string out = f.agent != 0 ? "agent " : "";
  out += f.target;
  return out;
}

std::string at_text(double t) {
  std::string out = seconds_text(t);
  out += " s";
  return out;
}

}  // namespace

const char* to_string(FaultAction a) {
  switch (a) {
    case FaultAction::kKill:
      return "kill";
    case FaultAction::kStop:
      return "stop";
    case FaultAction::kRestart:
      return "restart";
  }
  return "?";
}

std::string to_string(const Fault& f) {
  std::string out = to_string(f.action);
  out += ':';
  out += f.target;
  out += '@';
  if (f.at_start) {
    out += "start";
    return out;
  }
  out += seconds_text(f.at_s);
  out += 's';
  if (f.action == FaultAction::kStop) {
    out += '+';
    out += seconds_text(f.duration_s);
    out += 's';
  }
  return out;
}

Fault parse_fault(const std::string& item_text, int agent_count) {
  const std::string_view item = trim(item_text);
  if (item.empty()) {
    std::string what = "the fault is empty: ";
    what += kForm;
    fail(item_text, what);
  }
  const std::size_t colon = item.find(':');
  if (colon == std::string_view::npos) fail(item, kForm);

  Fault f;
  const std::string_view action = item.substr(0, colon);
  if (action == "kill") {
    f.action = FaultAction::kKill;
  } else if (action == "stop") {
    f.action = FaultAction::kStop;
  } else if (action == "restart") {
    f.action = FaultAction::kRestart;
  } else {
    std::string what = "unknown action '";
    what += action;
    what += "' (kill, stop, restart)";
    fail(item, what);
  }

  const std::string_view rest = item.substr(colon + 1);
  const std::size_t at = rest.find('@');
  if (at == std::string_view::npos) {
    std::string what = "missing '@TIME' after the target (e.g. ";
    what += action;
    what += ":4@30s)";
    fail(item, what);
  }
  const std::string_view target = rest.substr(0, at);
  std::string targets = "an agent id 1..";
  targets += std::to_string(agent_count);
  targets += ", radar or supervisor";
  if (target.empty()) {
    std::string what = "missing target (";
    what += targets;
    what += ")";
    fail(item, what);
  }
  if (target == "radar" || target == "supervisor") {
    f.target = target;
  } else if (std::all_of(target.begin(), target.end(),
                         [](char c) { return c >= '0' && c <= '9'; })) {
    long long id = 0;
    const auto [end, ec] = std::from_chars(target.data(), target.data() + target.size(), id);
    if (ec != std::errc() || end != target.data() + target.size() || id < 1 || id > agent_count) {
      std::string what = "agent id ";
      what += target;
      what += " is out of range: must be in 1..";
      what += std::to_string(agent_count);
      fail(item, what);
    }
    f.agent = static_cast<guidance::AgentId>(id);
    f.target = std::to_string(id);
  } else {
    std::string what = "unknown target '";
    what += target;
    what += "' (";
    what += targets;
    what += ")";
    fail(item, what);
  }

  const std::string_view when = rest.substr(at + 1);
  const std::size_t plus = duration_sign(when);
  const std::string_view time = when.substr(0, plus);
  if (time == "start") {
    if (f.action != FaultAction::kKill || f.agent == 0) {
      fail(item,
           "@start is for killing an agent only (kill:ID@start: SIGKILL once every agent's "
           "state of tick 0 is heard)");
    }
    if (plus != std::string_view::npos) {
      fail_duration(item, action, when.substr(plus + 1));
    }
    f.at_start = true;
    f.text = to_string(f);
    return f;
  }
  f.at_s = parse_seconds(item, time, "time");
  if (f.at_s < 0.0) {
    std::string what = "time '";
    what += time;
    what += "' must be >= 0 s";
    fail(item, what);
  }
  if (f.action == FaultAction::kStop) {
    if (plus == std::string_view::npos) {
      fail(item,
           "stop needs a duration: stop:TARGET@TIME+DURATION, e.g. stop:1@25s+5s (SIGCONT 5 s "
           "later)");
    }
    const std::string_view duration = when.substr(plus + 1);
    f.duration_s = parse_seconds(item, duration, "duration");
    if (!(f.duration_s > 0.0)) {
      std::string what = "duration '";
      what += duration;
      what += "' must be > 0 s";
      fail(item, what);
    }
  } else if (plus != std::string_view::npos) {
    fail_duration(item, action, when.substr(plus + 1));
  }
  f.text = to_string(f);
  return f;
}

std::optional<FaultPlanProblem> check_fault_plan(const std::vector<Fault>& plan) {
  struct TargetState {
    bool killed = false;
    double killed_at = 0.0;
    bool restarted = false;  // restarted since the last kill
    double restarted_at = 0.0;
    bool stopped = false;
    double stopped_at = 0.0;
    double stopped_until = 0.0;
  };
  std::vector<std::size_t> order(plan.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return plan[a].at_s < plan[b].at_s; });

  std::map<std::string, TargetState> states;
  for (const std::size_t i : order) {
    const Fault& f = plan[i];
    TargetState& st = states[f.target];
    const std::string who = describe_target(f);
    std::string problem;
    switch (f.action) {
      case FaultAction::kKill:
        if (st.killed) {
          problem = who + " is already killed at " + at_text(st.killed_at) +
                    " (restart it before killing it again)";
          break;
        }
        st.killed = true;
        st.killed_at = f.at_s;
        st.restarted = false;
        st.stopped = false;  // the kill ends the stop
        break;
      case FaultAction::kRestart:
        if (st.killed && st.killed_at == f.at_s) {
          problem = who + " is killed at the same time, " + at_text(f.at_s) +
                    ": a restart must come after its kill";
        } else if (!st.killed && st.restarted) {
          problem = who + " is already restarted at " + at_text(st.restarted_at) +
                    " and not killed since (a restart needs an earlier kill)";
        } else if (!st.killed) {
          problem = who + " is not killed before " + at_text(f.at_s) +
                    " (a restart needs a kill:" + f.target + " at an earlier time)";
        }
        if (!problem.empty()) break;
        st.killed = false;
        st.restarted = true;
        st.restarted_at = f.at_s;
        break;
      case FaultAction::kStop:
        if (st.killed) {
          problem = who + " is killed at " + at_text(st.killed_at) + " and not restarted by " +
                    at_text(f.at_s) + ": a killed process cannot be stopped";
        } else if (st.stopped && f.at_s <= st.stopped_until) {
          problem = who + " is already stopped from " + at_text(st.stopped_at) + " until " +
                    at_text(st.stopped_until) + ": a second stop must start after its SIGCONT";
        }
        if (!problem.empty()) break;
        st.stopped = true;
        st.stopped_at = f.at_s;
        st.stopped_until = f.at_s + f.duration_s;
        break;
    }
    if (!problem.empty()) {
      std::string message = "fault '";
      message += f.text.empty() ? to_string(f) : f.text;
      message += "': ";
      message += problem;
      return FaultPlanProblem{i, message};
    }
  }
  return std::nullopt;
}

std::vector<Fault> sorted_fault_plan(std::vector<Fault> plan) {
  std::stable_sort(plan.begin(), plan.end(),
                   [](const Fault& a, const Fault& b) { return a.at_s < b.at_s; });
  return plan;
}

std::vector<Fault> parse_fault_plan(const std::string& text, int agent_count) {
  std::vector<Fault> plan;
  if (trim(text).empty()) return plan;
  std::size_t start = 0;
  std::size_t number = 1;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (trim(item).empty()) {
      std::string message = "fault list '";
      message += text;
      message += "': item ";
      message += std::to_string(number);
      message += " is empty (separate the faults with single commas)";
      throw std::invalid_argument(message);
    }
    plan.push_back(parse_fault(item, agent_count));
    if (comma == std::string::npos) break;
    start = comma + 1;
    ++number;
  }
  if (const std::optional<FaultPlanProblem> p = check_fault_plan(plan)) {
    throw std::invalid_argument(p->message);
  }
  return sorted_fault_plan(std::move(plan));
}

}  // namespace skein::scenario

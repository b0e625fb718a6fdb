#include "yaml_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "text_util.hpp"

#include "skein/guidance/params.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::scenario::internal {
namespace {

bool is_under(const std::string& child, const std::string& parent) {
  if (parent.empty()) return !child.empty();
  return child.size() > parent.size() && child.compare(0, parent.size(), parent) == 0 &&
         (child[parent.size()] == '.' || child[parent.size()] == '[');
}

bool is_at_or_under(const std::string& child, const std::string& parent) {
  return child == parent || is_under(child, parent);
}

// The parent of "a.b[2].c" is "a.b[2]", of "a.b[2]" is "a.b", of "a" is "".
std::string parent_path(const std::string& key) {
  const std::size_t cut = key.find_last_of(".[");
  return cut == std::string::npos ? std::string() : key.substr(0, cut);
}

// The unit named by the end of a key, for messages.
std::string unit_of(std::string_view key) {
  struct Suffix {
    std::string_view suffix;
    std::string_view unit;
  };
  static constexpr std::array<Suffix, 8> kSuffixes = {{{"_per_s", " 1/s"},
                                                       {"_mps2", " m/s^2"},
                                                       {"_radps", " rad/s"},
                                                       {"_mps", " m/s"},
                                                       {"_deg", " deg"},
                                                       {"_rad", " rad"},
                                                       {"_m", " m"},
                                                       {"_s", " s"}}};
  for (const Suffix& s : kSuffixes) {
    if (key.size() > s.suffix.size() && key.substr(key.size() - s.suffix.size()) == s.suffix) {
      return std::string(s.unit);
    }
  }
  return "";
}

// How a YAML value looks, for "expected X, got Y" messages.
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return "null (no value)";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      break;
  }
  if (node.Tag() == "!") return "the quoted string \"" + node.Scalar() + "\"";
  return "'" + node.Scalar() + "'";
}

// A plain (unquoted, untagged) scalar, or one explicitly tagged as a number.
bool is_plain_number_candidate(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

bool is_plain(const YAML::Node& node) { return node.Tag() == "?"; }

// YAML 1.2 core-schema number: decimal integer or float, .inf, -.inf, .nan.
bool parse_number(const std::string& text, double& out) {
  std::string_view t = text;
  bool negative = false;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    negative = t.front() == '-';
    t.remove_prefix(1);
  }
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    out = negative ? -std::numeric_limits<double>::infinity()
                   : std::numeric_limits<double>::infinity();
    return true;
  }
  if (t == ".nan" || t == ".NaN" || t == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return text.size() == t.size();  // no sign on .nan
  }
  if (t.empty() || !(std::isdigit(static_cast<unsigned char>(t.front())) || t.front() == '.')) {
    return false;
  }
  double x = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec != std::errc() || end != t.data() + t.size()) return false;
  out = negative ? -x : x;
  return true;
}

template <typename I>
bool parse_integer(const std::string& text, I& out) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && end == t.data() + t.size();
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          std::array<char, 8> buf{};
          std::snprintf(buf.data(), buf.size(), "\\x%02x", static_cast<unsigned>(c));
          out += buf.data();
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

// The text to print for a struct field stored as file_value · scale: the shortest text of a
// double that reads back as exactly field. One exists for every value that was read from a file
// (it is that value); for other values the nearest is printed.
std::string file_text(double field, double scale) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (field == 0.0) return "0";  // also -0: equal values print alike
  if (scale == 1.0 || !std::isfinite(field)) return format_number(field);
  const double guess = field / scale;
  std::string best;
  double candidate = guess;
  for (int i = 0; i < 8; ++i) candidate = std::nextafter(candidate, -kInf);
  for (int i = 0; i <= 16; ++i, candidate = std::nextafter(candidate, kInf)) {
    if (candidate * scale != field) continue;
    const std::string text = format_number(candidate);
    if (best.empty() || text.size() < best.size()) best = text;
  }
  return best.empty() ? format_number(guess) : best;
}

}  // namespace

bool Range::contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::describe() const {
  const bool no_lo = std::isinf(lo);
  const bool no_hi = std::isinf(hi);
  if (no_lo && no_hi) return "any finite value";
  if (no_hi) return (lo_open ? "> " : ">= ") + format_number(lo);
  if (no_lo) return (hi_open ? "< " : "<= ") + format_number(hi);
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

std::string format_number(double x) {
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  if (ec != std::errc()) return "?";
  return {buf.data(), end};
}

// ---------------------------------------------------------------------------------------------
// Context

void Context::record(const std::string& key, const YAML::Mark& mark) {
  if (mark.is_null()) return;
  lines_[key] = mark.line + 1;
}

const Override* Context::covering(const std::string& key) const {
  // Newest first. (Reverse iterators, not std::views::reverse: clang 14, the fuzz preset's
  // compiler, cannot compile libstdc++ 12's <ranges>.)
  for (auto o = overrides_.rbegin(); o != overrides_.rend(); ++o) {
    if (is_at_or_under(key, o->root)) return &*o;
  }
  return nullptr;
}

const Override* Context::last_below(const std::string& key) const {
  for (auto o = overrides_.rbegin(); o != overrides_.rend(); ++o) {
    if (is_under(o->path, key)) return &*o;
  }
  return nullptr;
}

int Context::recorded_line(const std::string& key) const {
  std::string k = key;
  while (true) {
    if (const auto it = lines_.find(k); it != lines_.end()) return it->second;
    if (k.empty()) return 0;
    k = parent_path(k);
  }
}

void Context::fail(const std::string& key, const YAML::Mark& mark,
                   const std::string& message) const {
  if (const Override* o = covering(key)) throw ScenarioError(file_, o->text, key, message);
  if (mark.is_null()) fail_at(key, message);
  const Override* below = last_below(key);
  throw ScenarioError(file_, mark.line + 1, key,
                      below == nullptr ? message : message + " (with --set " + below->text + ")");
}

void Context::fail_at(const std::string& key, const std::string& message) const {
  if (const Override* o = covering(key)) throw ScenarioError(file_, o->text, key, message);
  const int line = recorded_line(key);
  const Override* below = last_below(key);
  if (below == nullptr) throw ScenarioError(file_, line, key, message);
  if (line == 0) throw ScenarioError(file_, below->text, key, message);
  throw ScenarioError(file_, line, key, message + " (with --set " + below->text + ")");
}

// ---------------------------------------------------------------------------------------------
// Reader

Reader::Reader(Context& ctx, std::string path, const YAML::Node& node, const YAML::Mark& mark)
    : ctx_(&ctx), path_(std::move(path)), mark_(mark) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    ctx_->fail(path_, mark_,
               (path_.empty() ? std::string("a scenario file is a map of sections (key: value)")
                              : std::string("expected a map of keys")) +
                   ", got " + describe(node));
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    // yaml-cpp's iterator returns its key/value pair by value: copy the nodes (they are handles),
    // a reference to it->first would dangle (ASan: stack-use-after-scope).
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    if (!key.IsScalar()) {
      ctx_->fail(path_, key.Mark(), "keys must be plain names, got " + describe(key));
    }
    const std::string name = key.Scalar();
    const auto [at, inserted] = index_.emplace(name, entries_.size());
    if (!inserted) {
      ctx_->fail(key_path(name), key.Mark(),
                 "duplicate key (first given at line " +
                     std::to_string(entries_[at->second].mark.line + 1) + ")");
    }
    entries_.push_back({name, value, key.Mark(), false});
    ctx_->record(key_path(name), key.Mark());
  }
}

bool Reader::has(std::string_view key) const { return index_.count(std::string(key)) > 0; }

std::string Reader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

YAML::Mark Reader::key_mark(std::string_view key) const {
  const auto it = index_.find(std::string(key));
  return it == index_.end() ? mark_ : entries_[it->second].mark;
}

const Reader::Entry* Reader::find(std::string_view key) {
  if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
    allowed_.emplace_back(key);
  }
  const auto it = index_.find(std::string(key));
  if (it == index_.end()) return nullptr;
  Entry& e = entries_[it->second];
  e.used = true;
  return &e;
}

double Reader::scalar_number(const std::string& key, const YAML::Node& value,
                             const YAML::Mark& mark, bool allow_non_finite) const {
  double x = 0.0;
  if (!value.IsScalar() || !is_plain_number_candidate(value) || !parse_number(value.Scalar(), x)) {
    ctx_->fail(key, mark, "expected a number" + unit_of(key) + ", got " + describe(value));
  }
  if (!allow_non_finite && !std::isfinite(x)) {
    ctx_->fail(key, mark, "expected a finite number, got " + value.Scalar());
  }
  return x;
}

void Reader::number(std::string_view key, double& field, const Range& range, double scale) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  const std::string kp = key_path(key);
  const double x = scalar_number(kp, e->value, e->mark, false);
  if (!range.contains(x)) {
    ctx_->fail(kp, e->mark,
               "value " + format_number(x) + " is out of range: must be " + range.describe() +
                   unit_of(key));
  }
  field = x * scale;
}

void Reader::angle_deg(std::string_view key, double& field, const Range& range_deg) {
  number(key, field, range_deg, guidance::kDegToRad);
}

void Reader::number_or_null(std::string_view key, double& field, double null_value,
                            const Range& range) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  if (e->value.IsNull()) {
    field = null_value;
    return;
  }
  const std::string kp = key_path(key);
  const double x = scalar_number(kp, e->value, e->mark, true);
  if (std::isinf(x) && x == null_value) {
    field = null_value;
    return;
  }
  if (!std::isfinite(x)) {
    ctx_->fail(kp, e->mark, "expected a finite number or null, got " + e->value.Scalar());
  }
  if (!range.contains(x)) {
    ctx_->fail(kp, e->mark,
               "value " + format_number(x) + " is out of range: must be " + range.describe() +
                   unit_of(key) + " or null");
  }
  field = x;
}

void Reader::integer(std::string_view key, int& field, int lo, int hi) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  const std::string kp = key_path(key);
  long long x = 0;
  if (!e->value.IsScalar() || !is_plain_number_candidate(e->value) ||
      !parse_integer(e->value.Scalar(), x)) {
    ctx_->fail(kp, e->mark, "expected an integer, got " + describe(e->value));
  }
  if (x < lo || x > hi) {
    ctx_->fail(kp, e->mark,
               "value " + std::to_string(x) + " is out of range: must be in " + std::to_string(lo) +
                   ".." + std::to_string(hi));
  }
  field = static_cast<int>(x);
}

void Reader::unsigned64(std::string_view key, std::uint64_t& field) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  const std::string kp = key_path(key);
  std::uint64_t x = 0;
  if (!e->value.IsScalar() || !is_plain_number_candidate(e->value) ||
      !parse_integer(e->value.Scalar(), x)) {
    ctx_->fail(kp, e->mark,
               "expected an integer in 0..18446744073709551615, got " + describe(e->value));
  }
  field = x;
}

void Reader::boolean(std::string_view key, bool& field) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  const std::string& s = e->value.IsScalar() ? e->value.Scalar() : std::string();
  const bool plain = e->value.IsScalar() && is_plain(e->value);
  if (plain && (s == "true" || s == "True" || s == "TRUE")) {
    field = true;
  } else if (plain && (s == "false" || s == "False" || s == "FALSE")) {
    field = false;
  } else {
    ctx_->fail(key_path(key), e->mark, "expected true or false, got " + describe(e->value));
  }
}

void Reader::vector3(std::string_view key, Eigen::Vector3d& field, double bound) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  const std::string kp = key_path(key);
  if (!e->value.IsSequence() || e->value.size() != 3) {
    ctx_->fail(
        kp, e->mark,
        "expected a list of 3 numbers [x, y, z]" + unit_of(key) + ", got " + describe(e->value));
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node element = e->value[i];
    const YAML::Mark mark = element.Mark().is_null() ? e->mark : element.Mark();
    const std::string component = kp + "[" + std::to_string(i) + "]";
    const double x = scalar_number(component, element, mark, false);
    if (!(std::abs(x) <= bound)) {
      ctx_->fail(component, mark,
                 "value " + format_number(x) + " is out of range: must be in [" +
                     format_number(-bound) + ", " + format_number(bound) + "]" + unit_of(key));
    }
    v[static_cast<Eigen::Index>(i)] = x;
  }
  field = v;
}

void Reader::text(std::string_view key, std::string& field, bool allow_null) {
  const Entry* e = find(key);
  if (e == nullptr) return;
  if (e->value.IsNull() && allow_null) {
    field.clear();
    return;
  }
  if (!e->value.IsScalar()) {
    ctx_->fail(key_path(key), e->mark, "expected text, got " + describe(e->value));
  }
  field = e->value.Scalar();
}

int Reader::choice_index(std::string_view key, const std::vector<std::string_view>& names) {
  const Entry* e = find(key);
  if (e == nullptr) return -1;
  if (e->value.IsScalar()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == e->value.Scalar()) return static_cast<int>(i);
    }
  }
  std::string message = "expected one of " + join(names, " | ") + ", got " + describe(e->value);
  if (e->value.IsScalar()) {
    const std::string guess = nearest(e->value.Scalar(), names);
    if (!guess.empty()) message += "; did you mean '" + guess + "'?";
  }
  ctx_->fail(key_path(key), e->mark, message);
}

std::string Reader::item_path(std::string_view key, std::size_t index) const {
  std::string out = key_path(key);
  out += '[';
  out += std::to_string(index);
  out += ']';
  return out;
}

bool Reader::read_texts(std::string_view key, std::vector<std::string>& texts,
                        std::vector<YAML::Mark>& marks) {
  const Entry* e = find(key);
  if (e == nullptr) return false;
  texts.clear();
  marks.clear();
  if (e->value.IsNull()) return true;
  if (!e->value.IsSequence()) {
    ctx_->fail(
        key_path(key), e->mark,
        "expected a list of text items ([a, b] or \"- a\" lines), got " + describe(e->value));
  }
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    const YAML::Node item = e->value[i];
    const std::string path = item_path(key, i);
    const YAML::Mark mark = item.Mark().is_null() ? e->mark : item.Mark();
    ctx_->record(path, mark);
    if (!item.IsScalar()) ctx_->fail(path, mark, "expected text, got " + describe(item));
    texts.push_back(item.Scalar());
    marks.push_back(mark);
  }
  return true;
}

Reader Reader::section(std::string_view key) {
  const Entry* e = find(key);
  if (e == nullptr) return {*ctx_, key_path(key), YAML::Node(), YAML::Mark::null_mark()};
  return {*ctx_, key_path(key), e->value, e->mark};
}

std::vector<Reader> Reader::list(std::string_view key) {
  const Entry* e = find(key);
  std::vector<Reader> items;
  if (e == nullptr || e->value.IsNull()) return items;
  const std::string kp = key_path(key);
  if (!e->value.IsSequence()) {
    ctx_->fail(kp, e->mark,
               "expected a list (\"- key: value\" entries), got " + describe(e->value));
  }
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    const YAML::Node item = e->value[i];
    const std::string item_path = kp + "[" + std::to_string(i) + "]";
    const YAML::Mark mark = item.Mark().is_null() ? e->mark : item.Mark();
    ctx_->record(item_path, mark);
    if (item.IsNull()) {
      ctx_->fail(item_path, mark, "empty list entry: expected a map of keys");
    }
    items.emplace_back(*ctx_, item_path, item, mark);
  }
  return items;
}

void Reader::finish() const {
  for (const Entry& e : entries_) {
    if (e.used) continue;
    std::vector<std::string_view> names(allowed_.begin(), allowed_.end());
    std::string message = "unknown key '" + e.key + "'";
    const std::string guess = nearest(e.key, names);
    if (!guess.empty()) message += "; did you mean '" + guess + "'?";
    message += " Allowed keys" + (path_.empty() ? std::string() : " in " + path_) + ": " +
               join(names, ", ");
    ctx_->fail(key_path(e.key), e.mark, message);
  }
}

// ---------------------------------------------------------------------------------------------
// Writer

void Writer::line(std::string_view key, const std::string& value) {
  std::string prefix(static_cast<std::size_t>(indent_), ' ');
  if (item_pending_) {
    prefix.replace(prefix.size() - 2, 2, "- ");
    item_pending_ = false;
  }
  *out_ += prefix;
  *out_ += key;
  *out_ += ':';
  if (!value.empty()) {
    *out_ += ' ';
    *out_ += value;
  }
  *out_ += '\n';
}

void Writer::number(std::string_view key, double field, const Range& /*range*/, double scale) {
  line(key, file_text(field, scale));
}

void Writer::angle_deg(std::string_view key, double field, const Range& range_deg) {
  number(key, field, range_deg, guidance::kDegToRad);
}

void Writer::number_or_null(std::string_view key, double field, double null_value,
                            const Range& /*range*/) {
  line(key, field == null_value ? std::string("null") : file_text(field, 1.0));
}

void Writer::integer(std::string_view key, int field, int /*lo*/, int /*hi*/) {
  line(key, std::to_string(field));
}

void Writer::unsigned64(std::string_view key, std::uint64_t field) {
  line(key, std::to_string(field));
}

void Writer::boolean(std::string_view key, bool field) { line(key, field ? "true" : "false"); }

void Writer::vector3(std::string_view key, const Eigen::Vector3d& field, double /*bound*/) {
  line(key, "[" + file_text(field.x(), 1.0) + ", " + file_text(field.y(), 1.0) + ", " +
                file_text(field.z(), 1.0) + "]");
}

void Writer::text(std::string_view key, const std::string& field, bool /*allow_null*/) {
  line(key, quote(field));
}

void Writer::write_texts(std::string_view key, const std::vector<std::string>& texts) {
  if (texts.empty()) {
    line(key, "[]");
    return;
  }
  line(key, "");
  const std::string prefix(static_cast<std::size_t>(indent_ + 2), ' ');
  for (const std::string& item : texts) {
    *out_ += prefix;
    *out_ += "- ";
    *out_ += quote(item);
    *out_ += '\n';
  }
}

Writer Writer::section(std::string_view key) {
  line(key, "");
  return {*out_, indent_ + 2};
}

Writer Writer::list(std::string_view key) {
  line(key, "");
  return {*out_, indent_ + 4};
}

}  // namespace skein::scenario::internal

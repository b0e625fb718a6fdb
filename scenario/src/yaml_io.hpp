// Internal to skein_scenario: the two halves of the file format.
//
// Reader pulls the keys of one YAML map into struct fields, checking type and range, and reports
// any problem through Context with file, line and key. Writer prints the same keys in canonical
// form. Both have the same member functions, so one visit_*() template per section (sections.hpp)
// is the single list of keys, units and ranges that loading and to_yaml() share.
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace skein::scenario::internal {

// A closed, open or half-open interval of allowed values, in the file's units.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }

  bool contains(double x) const;
  std::string describe() const;  // "(0, 0.1]", "> 0", ">= 1", "any finite value"
};

// Shortest text that reads back as exactly x ("0.1", "20", "1e-05"); "nan", "inf", "-inf".
std::string format_number(double x);

// One --set override after it was applied. Paths are in message form ("obstacles[0].x").
struct Override {
  std::string text;  // as given, without "--set "
  std::string root;  // the topmost node it created or replaced: everything below is its doing
  std::string path;  // the key it set
};

// Where the file came from and which overrides were applied; turns problems into ScenarioError.
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }
  void add_override(Override o) { overrides_.push_back(std::move(o)); }

  // Remembers the line of a key (for problems found later that involve several keys).
  void record(const std::string& key, const YAML::Mark& mark);

  // A problem with the value of key, found at mark. Names the override instead of the line when
  // the key was set (or created) by one, and adds "(with --set ...)" when an override changed
  // something below key (an element appended to a list).
  [[noreturn]] void fail(const std::string& key, const YAML::Mark& mark,
                         const std::string& message) const;
  // A problem involving key and possibly several keys below it (a section-level check): reported
  // at the recorded line of key (or of its nearest recorded parent), naming any override below.
  [[noreturn]] void fail_at(const std::string& key, const std::string& message) const;

  std::vector<std::string>& warnings() { return warnings_; }

 private:
  const Override* covering(const std::string& key) const;    // an override at or above key
  const Override* last_below(const std::string& key) const;  // the last override below key
  int recorded_line(const std::string& key) const;           // 0 when none

  std::string file_;
  std::vector<Override> overrides_;
  std::unordered_map<std::string, int> lines_;  // key path -> 1-based line
  std::vector<std::string> warnings_;
};

// Reads the keys of one YAML map (a section, a list element). Keys that are absent leave the
// field as it is (its default). finish() rejects keys that no reader asked for.
class Reader {
 public:
  // node may be undefined or null: a missing or empty section, read as "all defaults".
  Reader(Context& ctx, std::string path, const YAML::Node& node, const YAML::Mark& mark);

  const std::string& path() const { return path_; }
  bool has(std::string_view key) const;
  std::string key_path(std::string_view key) const;
  YAML::Mark key_mark(std::string_view key) const;  // the section's mark when key is absent

  void number(std::string_view key, double& field, const Range& range, double scale = 1.0);
  // Degrees in the file, radians in the struct; range in degrees.
  void angle_deg(std::string_view key, double& field, const Range& range_deg);
  // A number or null (null, or -.inf, reads as null_value); range applies to numbers.
  void number_or_null(std::string_view key, double& field, double null_value, const Range& range);
  void integer(std::string_view key, int& field, int lo, int hi);
  void unsigned64(std::string_view key, std::uint64_t& field);
  void boolean(std::string_view key, bool& field);
  // Each component finite and within [-bound, bound].
  void vector3(std::string_view key, Eigen::Vector3d& field, double bound);
  void text(std::string_view key, std::string& field, bool allow_null);

  // One of a fixed set of names.
  template <typename E>
  void choice(std::string_view key, E& field,
              const std::vector<std::pair<std::string_view, E>>& options) {
    std::vector<std::string_view> names;
    names.reserve(options.size());
    for (const auto& [name, value] : options) names.push_back(name);
    const int index = choice_index(key, names);
    if (index >= 0) field = options[static_cast<std::size_t>(index)].second;
  }

  // A list of strings ([a, "b"] or "- a" lines), each converted with codec.parse(text) -> T,
  // which throws std::invalid_argument with the message for a bad item; it is reported at that
  // item ("key[i]: message"). Absent: field unchanged; null or []: empty. Each item's line is
  // recorded under "key[i]", for later checks over the whole list (Context::fail_at).
  template <typename T, typename Codec>
  void text_list(std::string_view key, std::vector<T>& field, const Codec& codec) {
    std::vector<std::string> texts;
    std::vector<YAML::Mark> marks;
    if (!read_texts(key, texts, marks)) return;
    std::vector<T> items;
    items.reserve(texts.size());
    for (std::size_t i = 0; i < texts.size(); ++i) {
      try {
        items.push_back(codec.parse(texts[i]));
      } catch (const std::invalid_argument& e) {
        ctx_->fail(item_path(key, i), marks[i], e.what());
      }
    }
    field = std::move(items);
  }

  // A sub-map (empty reader when absent or null).
  Reader section(std::string_view key);
  // A list of maps (empty when absent or null).
  std::vector<Reader> list(std::string_view key);

  // Throws on the first key of the map that no call above asked for.
  void finish() const;

 private:
  struct Entry {
    std::string key;
    YAML::Node value;
    YAML::Mark mark;  // of the key
    bool used = false;
  };

  const Entry* find(std::string_view key);  // registers key as allowed; marks the entry used
  int choice_index(std::string_view key, const std::vector<std::string_view>& names);
  std::string item_path(std::string_view key, std::size_t index) const;  // "path.key[index]"
  // The items of a list of strings and their marks; false when key is absent.
  bool read_texts(std::string_view key, std::vector<std::string>& texts,
                  std::vector<YAML::Mark>& marks);
  double scalar_number(const std::string& key, const YAML::Node& value, const YAML::Mark& mark,
                       bool allow_non_finite) const;

  Context* ctx_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;                          // in file order
  std::unordered_map<std::string, std::size_t> index_;  // key -> its entry
  std::vector<std::string> allowed_;
};

// Writes keys in canonical form: "key: value" lines at a fixed indentation, in call order.
class Writer {
 public:
  Writer(std::string& out, int indent) : out_(&out), indent_(indent) {}

  // The next key opens a list element ("- key: value").
  void begin_item() { item_pending_ = true; }

  void number(std::string_view key, double field, const Range& range, double scale = 1.0);
  void angle_deg(std::string_view key, double field, const Range& range_deg);
  void number_or_null(std::string_view key, double field, double null_value, const Range& range);
  void integer(std::string_view key, int field, int lo, int hi);
  void unsigned64(std::string_view key, std::uint64_t field);
  void boolean(std::string_view key, bool field);
  void vector3(std::string_view key, const Eigen::Vector3d& field, double bound);
  void text(std::string_view key, const std::string& field, bool allow_null);
  // "key: []", or "key:" followed by one "- \"text\"" line per item, text = codec.format(item).
  template <typename T, typename Codec>
  void text_list(std::string_view key, const std::vector<T>& field, const Codec& codec) {
    std::vector<std::string> texts;
    texts.reserve(field.size());
    for (const T& item : field) texts.push_back(codec.format(item));
    write_texts(key, texts);
  }

  template <typename E>
  void choice(std::string_view key, const E& field,
              const std::vector<std::pair<std::string_view, E>>& options) {
    for (const auto& [name, value] : options) {
      if (value == field) {
        line(key, std::string(name));
        return;
      }
    }
    line(key, "null");  // not one of the options: reading it back fails loudly
  }

  // "key:" followed by the body written through the returned writer.
  Writer section(std::string_view key);
  // "key:" followed by list elements: call begin_item() on the returned writer before the first
  // key of each element.
  Writer list(std::string_view key);
  // "key: []".
  void empty_list(std::string_view key) { line(key, "[]"); }

 private:
  void line(std::string_view key, const std::string& value);
  void write_texts(std::string_view key, const std::vector<std::string>& texts);

  std::string* out_;
  int indent_;
  bool item_pending_ = false;
};

}  // namespace skein::scenario::internal

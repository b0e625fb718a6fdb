#include "overrides.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <string>
#include <vector>

#include "skein/scenario/scenario.hpp"

namespace skein::scenario::internal {
namespace {

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

void apply_override(Context& ctx, YAML::Node& root, const std::string& text) {
  const std::string& file = ctx.file();
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError(file, text, "",
                        "expected KEY=VALUE, e.g. avoidance.recognition_range_m=150");
  }
  const std::string key = trim(text.substr(0, eq));
  const std::vector<std::string> parts = split_key(key);
  for (const std::string& p : parts) {
    if (p.empty()) {
      throw ScenarioError(file, text, key,
                          "empty key component; write KEY=VALUE with a dotted KEY such as "
                          "obstacles.0.position_m");
    }
  }

  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file, text, key, "the value is not valid YAML: " + e.msg);
  }

  std::string path;       // the key in message form, "obstacles[0].position_m"
  std::string root_path;  // the topmost node this override created or replaced
  YAML::Node cur = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      if (!is_index(part)) {
        throw ScenarioError(
            file, text, path,
            path + " is a list: address an element by its 0-based index, e.g. " + path + ".0");
      }
      const auto index = static_cast<std::size_t>(std::stoul(part));
      path += "[" + part + "]";
      if (index > cur.size()) {
        throw ScenarioError(file, text, path,
                            "index " + part + " is past the end: the list has " +
                                std::to_string(cur.size()) + " elements (index " +
                                std::to_string(cur.size()) + " appends one)");
      }
      if (index == cur.size()) {
        cur.push_back(last ? value : YAML::Node(YAML::NodeType::Map));
        if (root_path.empty()) root_path = path;
        if (last) break;
      } else if (last) {
        cur[index] = value;
        break;
      }
      YAML::Node next = cur[index];
      cur.reset(next);
      continue;
    }
    if (!cur.IsMap() && !cur.IsNull()) {
      throw ScenarioError(
          file, text, path,
          path + " is a value, not a section: set it as a whole (" + path + "=...)");
    }
    path += (path.empty() ? "" : ".") + part;
    if (last) {
      cur[part] = value;
      break;
    }
    YAML::Node next = cur[part];
    if (!next.IsDefined() || next.IsNull()) {
      // Create the missing section: a list when the next component is an index.
      const bool list = is_index(parts[i + 1]);
      if (list && parts[i + 1] != "0") {
        throw ScenarioError(file, text, path + "[" + parts[i + 1] + "]",
                            "index " + parts[i + 1] + " is past the end: " + path +
                                " is empty (index 0 adds its first element)");
      }
      cur[part] = YAML::Node(list ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      next.reset(cur[part]);
      if (root_path.empty()) root_path = path;
    }
    cur.reset(next);
  }
  if (root_path.empty()) root_path = path;
  ctx.add_override({text, root_path, path});
}

}  // namespace skein::scenario::internal

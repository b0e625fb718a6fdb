// docs/scenario-reference.md lists exactly the keys the loader accepts.
//
// The loader's keys are asked of the loader itself: a probe key put into a section of a valid
// file is refused with "Allowed keys in SECTION: a, b, c", the list of every key the scenario
// visitor (scenario/src/sections.hpp) read there. The sections to probe are those of the
// canonical form (to_yaml) of a file that sets every key. The documented keys are the first
// cells of the table under "### Keys" in the reference.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "test_support.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

constexpr const char* kProbe = "zz_probe_key";
constexpr const char* kReference = "docs/scenario-reference.md";

using KeySet = std::set<std::string>;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The keys the loader allows in the map `node` of the file `root` (node is part of root).
std::vector<std::string> allowed_keys(const YAML::Node& root, YAML::Node node) {
  node[kProbe] = 0;
  std::string message;
  try {
    load_scenario_text(YAML::Dump(root), "probe.yaml");
  } catch (const ScenarioError& e) {
    message = e.what();
  }
  node.remove(kProbe);
  const std::string marker = "Allowed keys";
  const std::size_t at = message.find(marker);
  EXPECT_NE(message.find(std::string("unknown key '") + kProbe + "'"), std::string::npos)
      << "the loader did not refuse the probe key: " << message;
  if (at == std::string::npos) return {};
  std::vector<std::string> keys;
  std::istringstream list(message.substr(message.find(": ", at) + 2));
  for (std::string key; std::getline(list, key, ',');) {
    keys.push_back(key.substr(key.find_first_not_of(' ')));
  }
  return keys;
}

// Every key path below `node` ("time.dt_s", "obstacles[].position_m"), sections included.
void collect_loader_keys(const YAML::Node& root, const YAML::Node& node, const std::string& path,
                         KeySet& keys) {
  for (const std::string& key : allowed_keys(root, node)) {
    const std::string key_path = path.empty() ? key : path + "." + key;
    keys.insert(key_path);
    const YAML::Node child = node[key];
    if (!child.IsDefined()) continue;  // an alternative this file does not use (formations:)
    if (child.IsMap()) {
      collect_loader_keys(root, child, key_path, keys);
    } else if (child.IsSequence() && child.size() > 0 && child[0].IsMap()) {
      keys.erase(key_path);
      keys.insert(key_path + "[]");
      collect_loader_keys(root, child[0], key_path + "[]", keys);
    }
  }
}

// The keys of the full file, and those of the formations: list (the alternative to formation:,
// so in a file of its own).
KeySet loader_keys() {
  KeySet keys;
  const std::string listed = testing::minimal_yaml() +
                             "formations:\n  - goal_m: [1000, 0, 0]\n  - goal_m: [1000, 500, 0]\n"
                             "    leader_start_m: [0, 500, 0]\n"
                             "obstacles:\n  - position_m: [500, 250, 0]\n";
  for (const std::string& text : {testing::full_yaml(), listed}) {
    const Scenario s = load_scenario_text(text, "full.yaml");
    const YAML::Node root = YAML::Load(to_yaml(s));
    collect_loader_keys(root, root, "", keys);
  }
  return keys;
}

// The cells of one table row "| a | b |".
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::istringstream in(row.substr(1));
  for (std::string cell; std::getline(in, cell, '|');) out.push_back(cell);
  return out;
}

// The text between the first pair of backticks of s, or "".
std::string first_code(const std::string& s) {
  const std::size_t open = s.find('`');
  const std::size_t close = open == std::string::npos ? open : s.find('`', open + 1);
  return close == std::string::npos ? "" : s.substr(open + 1, close - open - 1);
}

// The keys of the reference's table. A row whose range reads "any `S.*` key" stands for the keys
// of section S below it (agents[].vehicle takes every vehicle.* key).
KeySet documented_keys(const std::string& doc) {
  KeySet keys;
  struct Mirror {
    std::string key;     // the row's key
    std::string prefix;  // "vehicle.": the section it mirrors
    bool links_only;     // only the keys of one link ("any `network.*` link key")
  };
  auto link_keys_only = [](const std::string& range) {
    return range.find(".*` link key") != std::string::npos;
  };
  std::vector<Mirror> mirrors;
  std::istringstream in(doc);
  bool in_table = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("### ", 0) == 0) in_table = line == "### Keys";
    if (!in_table || line.rfind("| ", 0) != 0) continue;
    const std::vector<std::string> row = cells(line);
    const std::string key = first_code(row[0]);
    if (key.empty()) continue;
    keys.insert(key);
    const std::string range = row.size() > 3 ? row[3] : "";
    const std::size_t any = range.find("any `");
    const std::string mirrored = any == std::string::npos ? "" : first_code(range.substr(any));
    if (mirrored.size() > 2 && mirrored.compare(mirrored.size() - 2, 2, ".*") == 0) {
      mirrors.push_back({key, mirrored.substr(0, mirrored.size() - 1), link_keys_only(range)});
    }
  }
  for (const Mirror& m : mirrors) {
    for (const std::string& k : KeySet(keys)) {
      if (k.rfind(m.prefix, 0) != 0) continue;
      const std::string rest = k.substr(m.prefix.size());
      // "any `network.*` link key": the keys of one link, not the section's own (seed, the
      // streams, pairs) nor what lies below those.
      const bool mirror_row =
          std::any_of(mirrors.begin(), mirrors.end(), [&](const Mirror& o) { return o.key == k; });
      if (m.links_only && (rest.find_first_of(".[") != std::string::npos || rest == "seed" ||
                           rest == "pairs" || mirror_row)) {
        continue;
      }
      keys.insert(m.key + "." + rest);
    }
  }
  return keys;
}

// What differs between the loader's keys and the reference's, one line a key.
std::vector<std::string> differences(const KeySet& loader, const KeySet& documented) {
  std::vector<std::string> out;
  for (const std::string& k : loader) {
    if (documented.count(k) == 0) {
      out.push_back(k + ": the loader accepts it, " + kReference + " does not list it");
    }
  }
  for (const std::string& k : documented) {
    if (loader.count(k) == 0) {
      out.push_back(k + ": " + kReference + " lists it, the loader does not know it");
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

std::string reference_text() { return read_text(SKEIN_SCENARIO_REFERENCE_MD); }

TEST(ScenarioReference, ListsExactlyTheKeysTheLoaderAccepts) {
  const KeySet loader = loader_keys();
  ASSERT_GT(loader.size(), 60U) << "the probe found too few keys: " << loader.size();
  const std::vector<std::string> diff = differences(loader, documented_keys(reference_text()));
  EXPECT_TRUE(diff.empty()) << joined(diff);
}

// The check can fail: a reference without one row, or with a row the loader does not know.
TEST(ScenarioReference, CheckFailsWhenTheReferenceMissesAKey) {
  std::string doc = reference_text();
  const std::size_t row = doc.find("| `avoidance.dwell_s` |");
  ASSERT_NE(row, std::string::npos);
  doc.erase(row, doc.find('\n', row) + 1 - row);
  EXPECT_EQ(differences(loader_keys(), documented_keys(doc)),
            std::vector<std::string>{std::string("avoidance.dwell_s: the loader accepts it, ") +
                                     kReference + " does not list it"});
}

TEST(ScenarioReference, CheckFailsWhenTheReferenceListsAnUnknownKey) {
  std::string doc = reference_text();
  const std::size_t row = doc.find("| `time.duration_s` |");
  ASSERT_NE(row, std::string::npos);
  doc.insert(row, "| `time.tick_hz` | Hz | 100 | > 0 | not a key |\n");
  EXPECT_EQ(differences(loader_keys(), documented_keys(doc)),
            std::vector<std::string>{std::string("time.tick_hz: ") + kReference +
                                     " lists it, the loader does not know it"});
}

}  // namespace
}  // namespace skein::scenario

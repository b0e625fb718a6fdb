// The transport's targets: the journal reader, and CDR decoding of each wire type followed by
// the receive gate (its public API only).
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "fuzz_fail.hpp"

#include "skein/fuzz/targets.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/transport/journal.hpp"
#include "skein/transport/receive_gate.hpp"
#include "skein/transport/topic_traits.hpp"
#include "skein/transport/wire.hpp"

namespace skein::fuzz {
namespace {

using internal::fuzz_fail;

constexpr const char* kGateScenario = R"(schema_version: 1
name: fuzz_gate
formation:
  count: 5
goal:
  position_m: [1000, 0, 0]
obstacles:
  - position_m: [500, 5, 0]
    safety_radius_m: 20
  - position_m: [700, -50, 0]
    velocity_mps: [0, 2, 0]
    safety_radius_m: 15
)";

const transport::GateConfig& gate_config() {
  static const transport::GateConfig kConfig = [] {
    const scenario::Scenario s = scenario::load_scenario_text(kGateScenario, "fuzz_gate.yaml");
    transport::GateConfig c;
    const std::optional<std::uint64_t> hash =
        transport::parse_scenario_hash(scenario::scenario_hash(s));
    if (!hash) fuzz_fail("wire_gate", "the scenario hash does not parse");
    c.scenario_hash = *hash;
    c.agents = s.agents;
    for (const guidance::Obstacle& o : s.obstacles) c.obstacles.push_back(o.id);
    return c;
  }();
  return kConfig;
}

// Decodes bytes as Msg; false when the type support refuses them. The generated deserialize()
// returns false for a payload cut short but lets Fast CDR's other exceptions through (a boolean
// byte other than 0 or 1: BadParamException); in a process the reader's listener catches them
// (transport/include/skein/transport/reader.hpp, guarded()), so here they are a refusal too.
// Any other exception is a finding.
template <class Msg>
bool decode_cdr(const std::uint8_t* data, std::size_t size, Msg& out) {
  typename transport::TopicTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::exception& e) {
    fuzz_fail("wire_gate", std::string("deserialize threw: ") + e.what());
  }
}

template <class Msg>
void set_origin(Msg& m, std::uint32_t version, std::uint64_t hash) {
  m.version(version);
  m.scenario_hash(hash);
}

struct GateRun {
  transport::ReceiveGate gate{gate_config()};
  transport::GateTime now;
  std::uint64_t accepted = 0;

  template <class Msg>
  void offer(const std::uint8_t* data, std::size_t size, bool ours, std::uint32_t version) {
    Msg m;
    if (!decode_cdr(data, size, m)) return;
    if (ours) set_origin(m, version, gate_config().scenario_hash);
    const transport::Verdict v = gate.accept(m, now);
    if (v.accepted()) ++accepted;
    now.time_s += 0.01;
  }
};

}  // namespace

int journal_one(const std::uint8_t* data, std::size_t size) {
  constexpr const char* kTarget = "journal";
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") +
                           "/skein_fuzz_journal_" + std::to_string(::getpid()) + ".bin";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) fuzz_fail(kTarget, "cannot write " + path);
    const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
    if (std::fclose(f) != 0 || !written) fuzz_fail(kTarget, "cannot write " + path);
  }
  try {
    const transport::JournalContents c = transport::read_journal(path);
    if (c.truncated_bytes > size) fuzz_fail(kTarget, "more bytes truncated than the file has");
  } catch (const std::runtime_error&) {
    // not a journal: refused, as documented
  } catch (const std::exception& e) {
    std::remove(path.c_str());
    fuzz_fail(kTarget, std::string("an exception other than runtime_error: ") + e.what());
  }
  std::remove(path.c_str());
  return 0;
}

int wire_gate_one(const std::uint8_t* data, std::size_t size) {
  GateRun run;
  std::size_t at = 0;
  while (at + 3 <= size) {
    const std::uint8_t kind = data[at];
    const std::size_t length = std::min<std::size_t>(
        static_cast<std::size_t>(data[at + 1]) | (static_cast<std::size_t>(data[at + 2]) << 8U),
        size - at - 3);
    const std::uint8_t* payload = data + at + 3;
    at += 3 + length;
    const bool ours = (kind & 4U) != 0;
    switch (kind & 3U) {
      case 0:
        run.offer<msg::AgentState>(payload, length, ours, msg::AGENT_STATE_VERSION);
        break;
      case 1:
        run.offer<msg::RadarTrack>(payload, length, ours, msg::RADAR_TRACK_VERSION);
        break;
      case 2:
        run.offer<msg::GroupDecision>(payload, length, ours, msg::GROUP_DECISION_VERSION);
        break;
      default:
        run.offer<msg::Event>(payload, length, ours, msg::EVENT_VERSION);
        break;
    }
  }
  transport::GateTime later = run.now;
  later.time_s += 1.0e6;
  transport::Released out;
  const std::size_t released = run.gate.release(later, out);
  if (released != run.accepted || run.gate.pending() != 0) {
    fuzz_fail("wire_gate", "accepted " + std::to_string(run.accepted) + " samples, released " +
                               std::to_string(released) + ", pending " +
                               std::to_string(run.gate.pending()));
  }
  return 0;
}

}  // namespace skein::fuzz

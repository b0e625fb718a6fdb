#include "skein/membership/peer_state.hpp"

namespace skein::membership {

std::string_view to_string(FaultEvent e) {
  return e == FaultEvent::kAgentLost ? "agent_lost" : "radar_silent";
}

std::optional<FaultEvent> parse_fault_event(std::string_view type) {
  for (const FaultEvent e : {FaultEvent::kAgentLost, FaultEvent::kRadarSilent}) {
    if (type == to_string(e)) {
      return e;
    }
  }
  return std::nullopt;
}

}  // namespace skein::membership

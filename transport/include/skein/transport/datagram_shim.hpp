// The DDS-level link (docs/network.md#three-layers): a Fast DDS transport on top of the
// participant's UDP transport (ChainingTransport, installed by Debian's Fast DDS 2.9.1) that
// drops or holds every RTPS datagram the participant receives, user data and DDS's own traffic
// alike (discovery, heartbeats, acknowledgements, repairs). So DDS's own repair shows in the
// state age, where the receive gate's emulation drops a sample after DDS delivered it.
//
// The caller supplies the draws (app::dds_link: the scenario's link model), a function of
// (sender, n): sender names the remote locator (its address and port), n counts the datagrams
// from it. Repeatable for the same datagram order, which DDS does not fix. Off when empty.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

namespace skein::transport {

// nullopt: the datagram is lost; else its delay from arrival [s] (0: at once).
using DatagramDraw = std::function<std::optional<double>(std::uint32_t sender, std::uint64_t n)>;

// What the shim did, for the process's report.
struct DatagramCounts {
  std::uint64_t received = 0;
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;
};

// The descriptor that wraps a participant's transport (ParticipantOptions::datagram_draw). The
// counts are shared with every transport it creates.
struct DatagramShimDescriptor : eprosima::fastdds::rtps::ChainingTransportDescriptor {
  DatagramShimDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      DatagramDraw draw);
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;
  DatagramCounts counts() const;

  DatagramDraw draw;
  struct Shared;
  std::shared_ptr<Shared> shared;
};

// The key of a remote locator (FNV-1a of its address and port): the draws' `sender`.
std::uint32_t locator_key(const eprosima::fastrtps::rtps::Locator_t& remote);

}  // namespace skein::transport
